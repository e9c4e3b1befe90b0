#include "bim/PlanSvg.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace traverse::bim {
namespace {

std::string escaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string number(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

// Plan metres -> paper millimetres, y mirrored (SVG's y runs down).
class Paper {
 public:
  Paper(const Eigen::AlignedBox2d& box, double scale, double margin)
      : lo_(box.min() - Eigen::Vector2d::Constant(margin)),
        hi_(box.max() + Eigen::Vector2d::Constant(margin)),
        mm_(1000.0 / scale) {}
  Eigen::Vector2d operator()(const Eigen::Vector2d& p) const {
    return {(p.x() - lo_.x()) * mm_, (hi_.y() - p.y()) * mm_};
  }
  double width() const { return (hi_.x() - lo_.x()) * mm_; }
  double height() const { return (hi_.y() - lo_.y()) * mm_; }
  double mm() const { return mm_; }
  std::string points(std::initializer_list<Eigen::Vector2d> ps) const {
    return points(std::vector<Eigen::Vector2d>(ps));
  }
  std::string points(const std::vector<Eigen::Vector2d>& ps) const {
    std::string s;
    for (const auto& p : ps) {
      const Eigen::Vector2d q = (*this)(p);
      s += (s.empty() ? "" : " ") + number(q.x(), 3) + "," + number(q.y(), 3);
    }
    return s;
  }
  std::string xy(const char* x, const char* y, const Eigen::Vector2d& p) const {
    const Eigen::Vector2d q = (*this)(p);
    return std::string(" ") + x + "=\"" + number(q.x(), 3) + "\" " + y + "=\"" + number(q.y(), 3) +
           "\"";
  }

 private:
  Eigen::Vector2d lo_, hi_;
  double mm_;
};

Eigen::AlignedBox2d planBox(const FloorPlan& plan) {
  Eigen::AlignedBox2d box;
  for (const auto& w : plan.walls) {
    const Eigen::Vector2d u = w.direction(), h = Eigen::Vector2d(-u.y(), u.x()) * (w.thickness / 2);
    const Eigen::Vector2d corners[] = {w.start - h, w.start + h, w.end - h, w.end + h};
    for (const auto& p : corners) box.extend(p);
  }
  for (const auto& r : plan.rooms) {
    for (const auto& p : r.polygon) box.extend(p);
  }
  for (const auto& c : plan.columns) {
    for (const auto& p : c.polygon) box.extend(p);
  }
  return box;
}

void line(std::ostream& s, const Paper& P, const char* cls, const Eigen::Vector2d& a,
          const Eigen::Vector2d& b) {
  s << "    <line class=\"" << cls << "\"" << P.xy("x1", "y1", a) << P.xy("x2", "y2", b) << "/>\n";
}

void opening(std::ostream& s, const Paper& P, const Wall& w, const Opening& o) {
  const Eigen::Vector2d u = w.direction(), n(-u.y(), u.x()), h = n * (w.thickness / 2);
  const Eigen::Vector2d a = w.start + u * o.offset, b = a + u * o.width;
  s << "    <polygon class=\"opening\" data-kind=\"" << openingKindName(o.kind)
    << "\" data-width=\"" << number(o.width, 3) << "\" points=\""
    << P.points({a - h, b - h, b + h, a + h}) << "\"/>\n";
  if (o.kind == Opening::Kind::Window) line(s, P, "pane", a, b);
  if (o.kind != Opening::Kind::Door) return;
  // The leaf open at right angles on the +normal side, hinged at the near jamb, and its swing.
  const Eigen::Vector2d hinge = a + h, tip = hinge + n * o.width, end = b + h;
  line(s, P, "leaf", hinge, tip);
  const double r = o.width * P.mm();
  const Eigen::Vector2d t = P(tip), e = P(end);
  // Paper's y is mirrored, so the turn from +normal to +u flips its sense: sweep flag 1 when
  // u, n is clockwise on paper.
  const Eigen::Vector2d pu = P(hinge + u) - P(hinge), pn = P(hinge + n) - P(hinge);
  const int sweep = pn.x() * pu.y() - pn.y() * pu.x() > 0 ? 1 : 0;
  s << "    <path class=\"swing\" d=\"M " << number(t.x(), 3) << ' ' << number(t.y(), 3) << " A "
    << number(r, 3) << ' ' << number(r, 3) << " 0 0 " << sweep << ' ' << number(e.x(), 3) << ' '
    << number(e.y(), 3) << "\"/>\n";
}

// On the wall's side away from `centre` (the plan's middle): outer walls are dimensioned
// outside the building.
void dimension(std::ostream& s, const Paper& P, const Wall& w, const Eigen::Vector2d& centre) {
  const Eigen::Vector2d u = w.direction();
  Eigen::Vector2d n(-u.y(), u.x());
  if (n.dot((w.start + w.end) / 2 - centre) < 0) n = -n;
  const Eigen::Vector2d off = n * (w.thickness / 2 + 0.5), tick = n * 0.1;
  const Eigen::Vector2d a = w.start + off, b = w.end + off;
  line(s, P, "dimension", a, b);
  line(s, P, "tick", a - tick, a + tick);
  line(s, P, "tick", b - tick, b + tick);
  const Eigen::Vector2d at = P((a + b) / 2 + n * 0.08);
  const Eigen::Vector2d d = P(b) - P(a);
  double deg = std::atan2(d.y(), d.x()) * 180.0 / M_PI;
  if (deg > 90) deg -= 180;  // text reads left to right or bottom to top
  if (deg <= -90) deg += 180;
  s << "    <text class=\"dimension\" stroke=\"none\" fill=\"black\" x=\"" << number(at.x(), 3)
    << "\" y=\"" << number(at.y(), 3) << "\" transform=\"rotate(" << number(deg, 3) << ' '
    << number(at.x(), 3) << ' ' << number(at.y(), 3) << ")\">" << number(w.length(), 3)
    << "</text>\n";
}

}  // namespace

Result<std::string> planToSvg(const FloorPlan& plan, const SvgSettings& settings,
                              SvgSummary* summary) {
  if (!(settings.scale > 0)) return Error::invalid("the drawing scale must be above 0");
  if (plan.walls.empty()) return Error::invalid("the plan has no wall to draw");
  const Eigen::AlignedBox2d box = planBox(plan);
  const Paper P(box, settings.scale, 1.5);
  SvgSummary n;
  n.width = P.width(), n.height = P.height();
  std::ostringstream s;
  s << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" << number(n.width, 3)
    << "mm\" height=\"" << number(n.height, 3) << "mm\" viewBox=\"0 0 " << number(n.width, 3) << ' '
    << number(n.height, 3) << "\" data-scale=\"" << settings.scale << "\">\n"
    << "  <title>floor plan, 1 unit = 1 mm on paper, drawn at 1:" << settings.scale << "</title>\n";
  s << "  <g id=\"rooms\" fill=\"#eef3f8\" stroke=\"#7f9fbf\" stroke-width=\"0.18\">\n";
  for (const auto& r : plan.rooms) {
    s << "    <polygon class=\"room\" data-area=\"" << number(r.area, 3) << "\" points=\""
      << P.points(r.polygon) << "\"/>\n";
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (const auto& p : r.polygon) c += p;
    c /= static_cast<double>(std::max<std::size_t>(1, r.polygon.size()));
    s << "    <text class=\"room-name\" text-anchor=\"middle\" font-size=\"2.5\" fill=\"black\" "
         "stroke=\"none\""
      << P.xy("x", "y", c) << ">" << escaped(r.name) << ' ' << number(r.area, 2)
      << " m\u00b2</text>\n";
    ++n.rooms;
  }
  s << "  </g>\n  <g id=\"walls\" fill=\"#404040\" stroke=\"black\" stroke-width=\"0.35\">\n";
  for (std::size_t k = 0; k < plan.walls.size(); ++k) {
    const auto& w = plan.walls[k];
    const Eigen::Vector2d u = w.direction(), h = Eigen::Vector2d(-u.y(), u.x()) * (w.thickness / 2);
    s << "    <polygon class=\"wall\" id=\"wall-" << k + 1 << "\" data-length=\""
      << number(w.length(), 3) << "\" data-thickness=\"" << number(w.thickness, 3) << "\" points=\""
      << P.points({w.start - h, w.end - h, w.end + h, w.start + h}) << "\"/>\n";
    ++n.walls;
  }
  s << "  </g>\n  <g id=\"openings\" fill=\"white\" stroke=\"black\" stroke-width=\"0.18\">\n";
  for (const auto& w : plan.walls) {
    for (const auto& o : w.openings) {
      opening(s, P, w, o);
      ++n.openings;
    }
  }
  s << "  </g>\n  <g id=\"dimensions\" stroke=\"black\" stroke-width=\"0.13\" font-size=\"1.8\" "
       "text-anchor=\"middle\">\n";
  for (const auto& w : plan.walls) {
    dimension(s, P, w, box.center());
    ++n.dimensions;
  }
  s << "  </g>\n</svg>\n";
  if (summary != nullptr) *summary = n;
  return s.str();
}

}  // namespace traverse::bim
