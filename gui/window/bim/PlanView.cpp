#include "PlanView.hpp"

#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

namespace traverse::gui {
namespace {

constexpr double kDimensionOff = 0.5;  // [m] a dimension line's distance from the wall face
const QColor kWall(70, 70, 78), kSelected(230, 120, 20), kRoom(214, 232, 246),
    kRoomSelected(250, 222, 180), kDimension(40, 90, 160);

Eigen::Vector2d normalOf(const bim::Wall& w) {
  const Eigen::Vector2d u = w.direction();
  return {-u.y(), u.x()};
}

Eigen::Vector2d centroidOf(const std::vector<Eigen::Vector2d>& poly) {
  double a = 0;
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d& p = poly[i];
    const Eigen::Vector2d& q = poly[(i + 1) % poly.size()];
    const double cross = p.x() * q.y() - q.x() * p.y();
    a += cross;
    c += (p + q) * cross;
  }
  if (std::abs(a) < 1e-12) return poly.empty() ? c : poly.front();
  return c / (3 * a);
}

bool inside(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& p) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const auto &a = poly[i], &b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      in = !in;
    }
  }
  return in;
}

Eigen::Vector2d planCentre(const bim::FloorPlan& plan) {
  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  for (const auto& w : plan.walls) {
    lo = lo.cwiseMin(w.start).cwiseMin(w.end);
    hi = hi.cwiseMax(w.start).cwiseMax(w.end);
  }
  return plan.walls.empty() ? Eigen::Vector2d::Zero() : Eigen::Vector2d((lo + hi) / 2);
}

}  // namespace

// One paint of the plan: each layer a function, all in pixels through the view's transform.
class PlanView::Painter {
 public:
  Painter(const PlanView& v, QPainter& p) : v_(v), p_(p), centre_(planCentre(v.plan_)) {}

  void rooms() {
    for (std::size_t i = 0; i < v_.plan_.rooms.size(); ++i) {
      const auto& r = v_.plan_.rooms[i];
      const bool sel = v_.selection_.kind == Pick::Room && v_.selection_.room == i;
      p_.setPen(Qt::NoPen);
      p_.setBrush(sel ? kRoomSelected : kRoom);
      p_.drawPolygon(polygon(r.polygon));
    }
  }

  void walls() {
    for (std::size_t i = 0; i < v_.plan_.walls.size(); ++i) {
      const auto& w = v_.plan_.walls[i];
      const bool sel = v_.selection_.kind == Pick::Wall && v_.selection_.wall == i;
      const Eigen::Vector2d h = normalOf(w) * (w.thickness / 2);
      p_.setPen(QPen(sel ? kSelected : kWall, sel ? 2.5 : 1.0));
      p_.setBrush(sel ? kSelected.lighter(130) : kWall);
      p_.drawPolygon(polygon({w.start - h, w.end - h, w.end + h, w.start + h}));
      if (sel && v_.movingWall_) {  // where the drag puts it
        const Eigen::Vector2d d = v_.wallShift_;
        p_.setPen(QPen(kSelected, 1.5, Qt::DashLine));
        p_.setBrush(Qt::NoBrush);
        p_.drawPolygon(polygon({w.start - h + d, w.end - h + d, w.end + h + d, w.start + h + d}));
      }
      for (std::size_t k = 0; k < w.openings.size(); ++k) {
        const bool on = v_.selection_.kind == Pick::Opening && v_.selection_.wall == i &&
                        v_.selection_.opening == k;
        opening(w, w.openings[k], on);
      }
    }
  }

  void columns() {
    p_.setPen(QPen(kWall, 1.0));
    p_.setBrush(QBrush(kWall, Qt::BDiagPattern));
    for (const auto& c : v_.plan_.columns) p_.drawPolygon(polygon(c.polygon));
  }

  void dimensions() {
    QFont f = p_.font();
    f.setPointSizeF(8);
    p_.setFont(f);
    for (const auto& w : v_.plan_.walls) {
      Eigen::Vector2d n = normalOf(w);
      if (n.dot((w.start + w.end) / 2 - centre_) < 0) n = -n;  // away from the plan's centre
      const Eigen::Vector2d off = n * (w.thickness / 2 + kDimensionOff);
      const QPointF a = v_.toPixel(w.start + off), b = v_.toPixel(w.end + off);
      p_.setPen(QPen(kDimension, 1.0));
      p_.drawLine(a, b);
      const Eigen::Vector2d tick = n * (4.0 / v_.scale_);
      for (const auto& e : {w.start, w.end}) {
        p_.drawLine(v_.toPixel(e + off - tick), v_.toPixel(e + off + tick));
      }
      text((w.start + w.end) / 2 + off + n * (8.0 / v_.scale_), lengthText(w), kDimension, w);
    }
  }

  void roomLabels() {
    QFont f = p_.font();
    f.setPointSizeF(10);
    f.setBold(true);
    p_.setFont(f);
    for (const auto& r : v_.plan_.rooms) {
      if (r.polygon.size() < 3) continue;
      const QPointF c = v_.toPixel(centroidOf(r.polygon));
      const QString s = roomText(r);
      const QRectF box = p_.fontMetrics().boundingRect(s);
      p_.setPen(Qt::black);
      p_.drawText(c - QPointF(box.width() / 2, -box.height() / 4), s);
    }
  }

  void scaleBar() {
    // The longest 1-2-5 x 10^k metres under 150 pixels.
    double bar = 1.0;
    for (double m : {0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0}) {
      if (m * v_.scale_ <= 150) bar = m;
    }
    const double px = bar * v_.scale_;
    const QPointF o(16, v_.height() - 20);
    p_.setPen(QPen(Qt::black, 2));
    p_.drawLine(o, o + QPointF(px, 0));
    p_.drawLine(o, o - QPointF(0, 6));
    p_.drawLine(o + QPointF(px, 0), o + QPointF(px, -6));
    QFont f = p_.font();
    f.setPointSizeF(8);
    f.setBold(false);
    p_.setFont(f);
    p_.drawText(o + QPointF(px + 6, 4), QStringLiteral("%1 m").arg(bar));
    p_.drawText(QPointF(v_.width() - 24, 22), QStringLiteral("N ↑"));
  }

 private:
  QPolygonF polygon(const std::vector<Eigen::Vector2d>& pts) const {
    QPolygonF q;
    for (const auto& p : pts) q << v_.toPixel(p);
    return q;
  }

  void text(const Eigen::Vector2d& at, const QString& s, const QColor& c, const bim::Wall& w) {
    const Eigen::Vector2d u = w.direction();
    double deg = std::atan2(-u.y(), u.x()) * 180 / M_PI;  // pixels have y down
    if (deg > 90) deg -= 180;
    if (deg < -90) deg += 180;
    p_.save();
    p_.translate(v_.toPixel(at));
    p_.rotate(deg);
    p_.setPen(c);
    const QRectF box = p_.fontMetrics().boundingRect(s);
    p_.drawText(QPointF(-box.width() / 2, box.height() / 3), s);
    p_.restore();
  }

  // The gap over the opening's width, then its symbol.
  void opening(const bim::Wall& w, const bim::Opening& o, bool selected) {
    const Eigen::Vector2d u = w.direction(), n = normalOf(w), h = n * (w.thickness / 2);
    const Eigen::Vector2d a = w.start + u * o.offset, b = a + u * o.width;
    p_.setPen(Qt::NoPen);
    p_.setBrush(selected ? kSelected.lighter(160) : QColor(Qt::white));
    p_.drawPolygon(polygon({a - h, b - h, b + h, a + h}));
    p_.setBrush(Qt::NoBrush);
    const QColor ink = selected ? kSelected : QColor(Qt::black);
    switch (o.kind) {
      case bim::Opening::Kind::Door: {
        // The leaf open at 90 degrees into the side of the plan's centre, hinged at the
        // opening's start, and its swing.
        const Eigen::Vector2d in = n.dot(centre_ - a) > 0 ? n : Eigen::Vector2d(-n);
        const Eigen::Vector2d hinge = a + in * (w.thickness / 2);
        p_.setPen(QPen(ink, 1.6));
        p_.drawLine(v_.toPixel(hinge), v_.toPixel(hinge + in * o.width));
        QPainterPath swing;
        swing.moveTo(v_.toPixel(hinge + in * o.width));
        for (int k = 1; k <= 16; ++k) {
          const double t = M_PI / 2 * k / 16;
          swing.lineTo(v_.toPixel(hinge + o.width * (std::cos(t) * in + std::sin(t) * u)));
        }
        p_.setPen(QPen(ink, 0.8, Qt::DashLine));
        p_.drawPath(swing);
        break;
      }
      case bim::Opening::Kind::Window:
        p_.setPen(QPen(ink, 1.2));
        p_.drawLine(v_.toPixel(a - h), v_.toPixel(b - h));
        p_.drawLine(v_.toPixel(a), v_.toPixel(b));
        p_.drawLine(v_.toPixel(a + h), v_.toPixel(b + h));
        p_.drawLine(v_.toPixel(a - h), v_.toPixel(a + h));
        p_.drawLine(v_.toPixel(b - h), v_.toPixel(b + h));
        break;
      case bim::Opening::Kind::Passage:
        p_.setPen(QPen(ink, 1.0, Qt::DashLine));
        p_.drawLine(v_.toPixel(a - h), v_.toPixel(b - h));
        p_.drawLine(v_.toPixel(a + h), v_.toPixel(b + h));
        break;
    }
  }

  const PlanView& v_;
  QPainter& p_;
  Eigen::Vector2d centre_;
};

PlanView::PlanView(QWidget* parent) : QWidget(parent) {
  setObjectName(QStringLiteral("planView"));
  setMinimumSize(320, 240);
  setMouseTracking(false);
  setFocusPolicy(Qt::ClickFocus);
  setAutoFillBackground(true);
  QPalette pal = palette();
  pal.setColor(QPalette::Window, Qt::white);
  setPalette(pal);
}

QString PlanView::roomText(const bim::Room& room) {
  return QStringLiteral("%1 %2 m²")
      .arg(QString::fromStdString(room.name))
      .arg(room.area, 0, 'f', 2);
}

QString PlanView::lengthText(const bim::Wall& wall) {
  return QString::number(wall.length(), 'f', 3);
}

void PlanView::setPlan(const bim::FloorPlan& plan, bool fit) {
  plan_ = plan;
  const Selection& s = selection_;
  const bool gone =
      (s.kind == Pick::Wall && s.wall >= plan_.walls.size()) ||
      (s.kind == Pick::Opening &&
       (s.wall >= plan_.walls.size() || s.opening >= plan_.walls[s.wall].openings.size())) ||
      (s.kind == Pick::Room && s.room >= plan_.rooms.size());
  if (gone) selection_ = {};
  if (fit) fitToPlan();
  update();
  if (gone) emit selectionChanged();
}

void PlanView::select(const Selection& s) {
  selection_ = s;
  update();
  emit selectionChanged();
}

void PlanView::fitToPlan() {
  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  for (const auto& w : plan_.walls) {
    lo = lo.cwiseMin(w.start).cwiseMin(w.end);
    hi = hi.cwiseMax(w.start).cwiseMax(w.end);
  }
  if (plan_.walls.empty()) return;
  const Eigen::Vector2d size = (hi - lo).array() + 2 * (kDimensionOff + 1.0);  // dimensions in view
  centre_ = (lo + hi) / 2;
  scale_ = std::max(1.0, std::min(width() / size.x(), height() / size.y()));
  fitted_ = width() > 0;
  update();
}

Eigen::Vector2d PlanView::toPlan(const QPointF& pixel) const {
  return {centre_.x() + (pixel.x() - width() / 2.0) / scale_,
          centre_.y() - (pixel.y() - height() / 2.0) / scale_};
}

QPointF PlanView::toPixel(const Eigen::Vector2d& p) const {
  return {width() / 2.0 + (p.x() - centre_.x()) * scale_,
          height() / 2.0 - (p.y() - centre_.y()) * scale_};
}

PlanView::Selection PlanView::pickAt(const Eigen::Vector2d& p) const {
  Selection s;
  s.at = p;
  const double slack = 3.0 / scale_;  // a thin wall is still hit within 3 pixels
  for (std::size_t i = 0; i < plan_.walls.size(); ++i) {
    const auto& w = plan_.walls[i];
    const double along = (p - w.start).dot(w.direction());
    const double across = std::abs((p - w.start).dot(normalOf(w)));
    if (along < 0 || along > w.length() || across > w.thickness / 2 + slack) continue;
    s.wall = i;
    s.along = along;
    for (std::size_t k = 0; k < w.openings.size(); ++k) {
      const auto& o = w.openings[k];
      if (along >= o.offset && along <= o.offset + o.width) {
        s.kind = Pick::Opening;
        s.opening = k;
        return s;
      }
    }
    s.kind = Pick::Wall;
    return s;
  }
  for (std::size_t i = 0; i < plan_.rooms.size(); ++i) {
    if (plan_.rooms[i].polygon.size() >= 3 && inside(plan_.rooms[i].polygon, p)) {
      s.kind = Pick::Room;
      s.room = i;
      return s;
    }
  }
  return s;
}

void PlanView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing);
  Painter draw(*this, p);
  draw.rooms();
  draw.columns();
  draw.walls();
  draw.dimensions();
  draw.roomLabels();
  draw.scaleBar();
}

void PlanView::wheelEvent(QWheelEvent* event) {
  const Eigen::Vector2d under = toPlan(event->position());
  const double factor = std::pow(1.0015, event->angleDelta().y());
  scale_ = std::clamp(scale_ * factor, 1.0, 5000.0);
  // Keep the plan point under the cursor where it was.
  const Eigen::Vector2d now = toPlan(event->position());
  centre_ += under - now;
  update();
  event->accept();
}

void PlanView::mousePressEvent(QMouseEvent* event) {
  if (event->button() != Qt::LeftButton) return;
  pressed_ = true;
  dragged_ = false;
  pressAt_ = event->localPos();
  pressCentre_ = centre_;
  const Selection under = pickAt(toPlan(pressAt_));
  movingWall_ =
      selection_.kind == Pick::Wall && under.kind == Pick::Wall && under.wall == selection_.wall;
  wallShift_.setZero();
}

void PlanView::mouseMoveEvent(QMouseEvent* event) {
  if (!pressed_) return;
  const QPointF d = event->localPos() - pressAt_;
  if (!dragged_ && std::hypot(d.x(), d.y()) < 4) return;
  dragged_ = true;
  const Eigen::Vector2d moved = Eigen::Vector2d(d.x(), -d.y()) / scale_;
  if (movingWall_) {
    const Eigen::Vector2d n = normalOf(plan_.walls[selection_.wall]);
    wallShift_ = n * (std::round(moved.dot(n) * 100) / 100);  // whole centimetres across
  } else {
    centre_ = pressCentre_ - moved;
  }
  update();
}

void PlanView::mouseReleaseEvent(QMouseEvent* event) {
  if (event->button() != Qt::LeftButton || !pressed_) return;
  pressed_ = false;
  const bool moving = movingWall_;
  movingWall_ = false;
  update();
  if (!dragged_) {
    select(pickAt(toPlan(event->localPos())));
  } else if (moving && wallShift_.norm() > 0) {
    emit wallDragged(static_cast<int>(selection_.wall), wallShift_.x(), wallShift_.y());
  }
}

void PlanView::mouseDoubleClickEvent(QMouseEvent* event) {
  const Selection s = pickAt(toPlan(event->localPos()));
  if (s.kind == Pick::Room) {
    select(s);
    emit roomDoubleClicked(static_cast<int>(s.room));
  }
}

void PlanView::resizeEvent(QResizeEvent* event) {
  QWidget::resizeEvent(event);
  if (!fitted_) fitToPlan();
}

}  // namespace traverse::gui
