#include "SectionView.hpp"

#include <QMouseEvent>
#include <QPainter>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

namespace traverse::gui {
namespace {

constexpr double kClickSlop = 4.0;       // [px]
constexpr double kPickPixels = 14.0;     // [px] a click this near a wall picks it
constexpr double kMinPickMetres = 0.05;  // [m] ... and never less than this

QColor wallColour(std::size_t i) {
  return QColor::fromHsvF(std::fmod(0.08 + static_cast<double>(i) * 0.618034, 1.0), 0.8, 1.0);
}

// 1, 2 or 5 times a power of ten, near `target` [m].
double roundLength(double target) {
  const double p = std::pow(10.0, std::floor(std::log10(std::max(target, 1e-6))));
  for (double m : {1.0, 2.0, 5.0}) {
    if (m * p >= target * 0.7) return m * p;
  }
  return 10.0 * p;
}

}  // namespace

SectionView::SectionView(QWidget* parent) : QWidget(parent) {
  setObjectName(QStringLiteral("SectionView"));
  setMouseTracking(false);
  setMinimumSize(200, 160);
  setAutoFillBackground(true);
  QPalette p = palette();
  p.setColor(QPalette::Window, QColor(250, 250, 247));
  setPalette(p);
}

void SectionView::setSection(std::shared_ptr<const measure::Section> section,
                             std::vector<measure::WallLine> walls) {
  section_ = std::move(section);
  walls_ = std::move(walls);
  distances_.clear();
  cancelPick();
  fit();
}

void SectionView::fit() {
  fitted_ = true;
  if (!section_ || section_->points.empty()) {
    update();
    return;
  }
  Eigen::Vector2d lo = section_->points.front(), hi = lo;
  for (const auto& p : section_->points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  centre_ = (lo + hi) / 2.0;
  const Eigen::Vector2d span = (hi - lo).cwiseMax(Eigen::Vector2d::Constant(0.1));
  const double margin = 0.9;
  scale_ = margin * std::min(width() / span.x(), height() / span.y());
  update();
}

QPointF SectionView::toWidget(const Eigen::Vector2d& uv) const {
  return {width() / 2.0 + (uv.x() - centre_.x()) * scale_,
          height() / 2.0 - (uv.y() - centre_.y()) * scale_};
}

Eigen::Vector2d SectionView::toSection(const QPointF& pos) const {
  return {centre_.x() + (pos.x() - width() / 2.0) / scale_,
          centre_.y() - (pos.y() - height() / 2.0) / scale_};
}

void SectionView::cancelPick() {
  firstPick_.reset();
  firstWall_.reset();
  update();
}

void SectionView::clickAt(const QPointF& pos) {
  if (!section_) return;
  const Eigen::Vector2d uv = toSection(pos);
  const double reach = std::max(kMinPickMetres, kPickPixels / scale_);
  const auto wall = measure::nearestWallLine(walls_, uv, reach);
  if (!wall) {
    emit message(tr("No wall line near the click: click on a coloured wall line."));
    return;
  }
  if (!firstPick_) {
    firstPick_ = uv;
    firstWall_ = wall;
    emit message(tr("Wall picked: click a second wall to measure the distance."));
    update();
    return;
  }
  auto result = measure::wallToWall(walls_, *firstPick_, uv, reach);
  cancelPick();
  if (!result) {
    emit message(QString::fromStdString(result.error().message));
    return;
  }
  distances_.push_back(*result);
  update();
  emit wallDistanceMeasured(*result);
}

void SectionView::paintEvent(QPaintEvent*) {
  QPainter painter(this);
  if (!section_) {
    painter.setPen(Qt::darkGray);
    painter.drawText(rect(), Qt::AlignCenter, tr("No section yet: Measure > New Section..."));
    return;
  }
  std::vector<QPointF> pixels;
  pixels.reserve(section_->points.size());
  const QRectF area = QRectF(rect()).adjusted(-2, -2, 2, 2);
  for (const auto& p : section_->points) {
    const QPointF q = toWidget(p);
    if (area.contains(q)) pixels.push_back(q);
  }
  painter.setPen(QPen(QColor(90, 90, 90), 1.5));
  painter.drawPoints(pixels.data(), static_cast<int>(pixels.size()));
  painter.setRenderHint(QPainter::Antialiasing);
  for (std::size_t i = 0; i < walls_.size(); ++i) {
    const bool picked = firstWall_ && *firstWall_ == i;
    painter.setPen(QPen(wallColour(i), picked ? 5.0 : 2.5, Qt::SolidLine, Qt::RoundCap));
    painter.drawLine(toWidget(walls_[i].from), toWidget(walls_[i].to));
  }
  QFont font = painter.font();
  font.setBold(true);
  painter.setFont(font);
  for (const auto& d : distances_) {
    const QPointF a = toWidget(d.footA), b = toWidget(d.footB);
    painter.setPen(QPen(QColor(200, 0, 120), 2.0, Qt::DashLine));
    painter.drawLine(a, b);
    painter.setBrush(QColor(200, 0, 120));
    painter.drawEllipse(a, 4, 4);
    painter.drawEllipse(b, 4, 4);
    painter.setPen(QColor(120, 0, 70));
    painter.drawText((a + b) / 2.0 + QPointF(6, -6), QStringLiteral("%1 m").arg(d.distance, 0, 'f', 3));
  }
  if (firstPick_) {
    painter.setPen(QPen(QColor(0, 150, 220), 2.0));
    painter.setBrush(Qt::NoBrush);
    painter.drawEllipse(toWidget(*firstPick_), 6, 6);
  }
  paintScaleBar(painter);
}

void SectionView::paintScaleBar(QPainter& painter) const {
  const double metres = roundLength(width() * 0.2 / scale_);
  const double pixels = metres * scale_;
  const QPointF start(16, height() - 18.0);
  painter.setPen(QPen(Qt::black, 2.0));
  painter.drawLine(start, start + QPointF(pixels, 0));
  painter.drawLine(start + QPointF(0, -5), start + QPointF(0, 5));
  painter.drawLine(start + QPointF(pixels, -5), start + QPointF(pixels, 5));
  painter.drawText(start + QPointF(4, -7),
                   metres >= 1.0 ? QStringLiteral("%1 m").arg(metres)
                                 : QStringLiteral("%1 cm").arg(metres * 100.0));
}

void SectionView::mousePressEvent(QMouseEvent* event) {
  pressed_ = true;
  dragging_ = false;
  pressAt_ = lastMove_ = event->localPos();
}

void SectionView::mouseMoveEvent(QMouseEvent* event) {
  if (!pressed_) return;
  const QPointF pos = event->localPos();
  if (!dragging_ && (pos - pressAt_).manhattanLength() > kClickSlop) dragging_ = true;
  if (dragging_) {
    const QPointF delta = pos - lastMove_;
    centre_ -= Eigen::Vector2d(delta.x() / scale_, -delta.y() / scale_);
    fitted_ = false;  // the user placed the drawing: a resize keeps it
    update();
  }
  lastMove_ = pos;
}

void SectionView::mouseReleaseEvent(QMouseEvent* event) {
  const bool click = pressed_ && !dragging_ && event->button() == Qt::LeftButton;
  pressed_ = dragging_ = false;
  if (click) clickAt(event->localPos());
}

void SectionView::mouseDoubleClickEvent(QMouseEvent*) {
  pressed_ = false;
  fit();
}

void SectionView::wheelEvent(QWheelEvent* event) {
  const Eigen::Vector2d anchor = toSection(event->position());
  const double factor = std::pow(1.0015, event->angleDelta().y());
  scale_ = std::clamp(scale_ * factor, 0.5, 20000.0);
  const Eigen::Vector2d moved = toSection(event->position());
  centre_ += anchor - moved;  // the point under the cursor stays put
  fitted_ = false;
  update();
}

void SectionView::resizeEvent(QResizeEvent*) {
  if (fitted_) fit();
}

}  // namespace traverse::gui
