#pragma once
// The 2-D orthographic drawing of a section: its points (grey), the wall lines found on it
// (one colour each) and the wall-to-wall distances measured on it, with a scale bar.
//
// Section coordinates (u, v) are metres: world (x, y) for a horizontal section, (along the
// line, z) for a vertical one; v is drawn upwards. Mouse: two left clicks near two walls
// measure the wall-to-wall distance (measure::wallToWall); a left or right drag pans, the
// wheel zooms about the cursor, a double click fits the drawing. Threading: UI thread only.
#include <QWidget>
#include <Eigen/Core>
#include <memory>
#include <optional>
#include <vector>

#include "measure/Distances.hpp"
#include "measure/Section.hpp"
#include "measure/WallLines.hpp"

namespace traverse::gui {

class SectionView : public QWidget {
  Q_OBJECT

 public:
  explicit SectionView(QWidget* parent = nullptr);

  void setSection(std::shared_ptr<const measure::Section> section,
                  std::vector<measure::WallLine> walls);
  const measure::Section* section() const { return section_.get(); }
  const std::vector<measure::WallLine>& walls() const { return walls_; }
  const std::vector<measure::WallDistance>& distances() const { return distances_; }

  QPointF toWidget(const Eigen::Vector2d& uv) const;  // logical pixels of this widget
  Eigen::Vector2d toSection(const QPointF& pos) const;
  void fit();  // the whole section in view

  // A click at `pos`: the first picks a wall, the second measures to another one.
  void clickAt(const QPointF& pos);
  void cancelPick();

  QSize sizeHint() const override { return {520, 420}; }

 signals:
  void wallDistanceMeasured(const traverse::measure::WallDistance& distance);
  void message(const QString& text);

 protected:
  void paintEvent(QPaintEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void mouseDoubleClickEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;

 private:
  void paintScaleBar(class QPainter& painter) const;
  std::shared_ptr<const measure::Section> section_;
  std::vector<measure::WallLine> walls_;
  std::vector<measure::WallDistance> distances_;
  std::optional<Eigen::Vector2d> firstPick_;
  std::optional<std::size_t> firstWall_;
  Eigen::Vector2d centre_ = Eigen::Vector2d::Zero();  // section coordinates at the middle
  double scale_ = 50.0;                               // [px/m]
  QPointF pressAt_, lastMove_;
  bool dragging_ = false, pressed_ = false;
  bool fitted_ = false;
};

}  // namespace traverse::gui
