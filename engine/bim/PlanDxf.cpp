#include "bim/PlanDxf.hpp"

#include <iomanip>
#include <sstream>

namespace traverse::bim {
namespace {

class Dxf {
 public:
  Dxf() { s_ << std::fixed << std::setprecision(4); }
  template <class T>
  void pair(int code, const T& value) {
    s_ << code << '\n' << value << '\n';
  }
  void line(const char* layer, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    pair(0, "LINE"), pair(8, layer);
    pair(10, a.x()), pair(20, a.y()), pair(30, 0.0);
    pair(11, b.x()), pair(21, b.y()), pair(31, 0.0);
  }
  void text(const char* layer, const Eigen::Vector2d& at, double height, const std::string& t) {
    pair(0, "TEXT"), pair(8, layer);
    pair(10, at.x()), pair(20, at.y()), pair(30, 0.0), pair(40, height), pair(1, t);
  }
  std::string str() const { return s_.str(); }

 private:
  std::ostringstream s_;
};

const char* const kLayers[] = {"WALLS", "OPENINGS", "ROOMS", "DIMENSIONS", "TEXT"};

void header(Dxf& d) {
  d.pair(0, "SECTION"), d.pair(2, "HEADER"), d.pair(9, "$ACADVER"), d.pair(1, "AC1009");
  d.pair(9, "$INSUNITS"), d.pair(70, 6);  // metres
  d.pair(0, "ENDSEC");
  d.pair(0, "SECTION"), d.pair(2, "TABLES");
  d.pair(0, "TABLE"), d.pair(2, "LTYPE"), d.pair(70, 1);
  d.pair(0, "LTYPE"), d.pair(2, "CONTINUOUS"), d.pair(70, 0), d.pair(3, "Solid line");
  d.pair(72, 65), d.pair(73, 0), d.pair(40, 0.0);
  d.pair(0, "ENDTAB");
  d.pair(0, "TABLE"), d.pair(2, "LAYER"), d.pair(70, 5);
  int colour = 1;
  for (const char* l : kLayers) {
    d.pair(0, "LAYER"), d.pair(2, l), d.pair(70, 0), d.pair(62, colour++), d.pair(6, "CONTINUOUS");
  }
  d.pair(0, "ENDTAB");
  d.pair(0, "ENDSEC");
}

std::string number(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

}  // namespace

std::string planToDxf(const FloorPlan& plan, DxfSummary* summary) {
  Dxf d;
  DxfSummary n;
  header(d);
  d.pair(0, "SECTION"), d.pair(2, "ENTITIES");
  for (const auto& w : plan.walls) {
    const Eigen::Vector2d u = w.direction(), v(-u.y(), u.x());
    const Eigen::Vector2d h = v * (w.thickness / 2);
    const Eigen::Vector2d c[4] = {w.start - h, w.end - h, w.end + h, w.start + h};
    for (int k = 0; k < 4; ++k) d.line("WALLS", c[k], c[(k + 1) % 4]);
    n.walls += 4;
    for (const auto& o : w.openings) {
      const Eigen::Vector2d a = w.start + u * o.offset, b = w.start + u * (o.offset + o.width);
      d.line("OPENINGS", a, b);
      d.line("OPENINGS", a - h, a + h);
      d.line("OPENINGS", b - h, b + h);
      n.openings += 3;
    }
    const Eigen::Vector2d off = v * (w.thickness / 2 + 0.5);
    d.line("DIMENSIONS", w.start + off, w.end + off);
    d.text("DIMENSIONS", (w.start + w.end) / 2 + off + v * 0.05, 0.15, number(w.length(), 3));
    n.dimensions += 2;
  }
  for (const auto& r : plan.rooms) {
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    for (std::size_t k = 0; k < r.polygon.size(); ++k) {
      d.line("ROOMS", r.polygon[k], r.polygon[(k + 1) % r.polygon.size()]);
      centre += r.polygon[k];
    }
    n.rooms += r.polygon.size();
    centre /= static_cast<double>(std::max<std::size_t>(1, r.polygon.size()));
    d.text("TEXT", centre, 0.25, r.name + " " + number(r.area, 2) + " m2");
    ++n.texts;
  }
  d.pair(0, "ENDSEC");
  d.pair(0, "EOF");
  if (summary != nullptr) *summary = n;
  return d.str();
}

}  // namespace traverse::bim
