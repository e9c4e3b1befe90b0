#pragma once
// The floor plan drawn in 2-D (the Plan dock's view): walls filled at their thickness,
// openings as gaps with their symbol (a door's leaf and swing, a window's panes, a passage's
// dashed line), rooms tinted with their name and area ("Lab 71.50 m²") at the centroid, per
// wall a dimension line with its length 0.5 m off the face away from the plan's centre, a
// scale bar and north (the plan's +y) up. The wheel zooms about the cursor, a drag pans, a
// click selects the opening, wall or room under it (in that order), a drag that starts on the
// selected wall moves it across its axis (drawn as it goes, in whole centimetres; asked for
// on release through wallDragged) and a double click on a room asks for its rename
// (roomDoubleClicked). The view shows a copy of the plan it is given
// and never edits it. Threading: UI thread only.
#include <Eigen/Core>
#include <QPointF>
#include <QString>
#include <QWidget>
#include <cstddef>

#include "bim/FloorPlan.hpp"

namespace traverse::gui {

class PlanView : public QWidget {
  Q_OBJECT

 public:
  enum class Pick { None, Wall, Opening, Room };
  struct Selection {
    Pick kind = Pick::None;
    std::size_t wall = 0, opening = 0, room = 0;   // indices in the plan, by kind
    Eigen::Vector2d at = Eigen::Vector2d::Zero();  // [m] the clicked plan point
    double along = 0.0;  // [m] for a wall or an opening: the click along its wall from its start
  };

  explicit PlanView(QWidget* parent = nullptr);

  // Shows `plan`; keeps the zoom unless `fit`; a selection that no longer exists is cleared.
  void setPlan(const bim::FloorPlan& plan, bool fit);
  const bim::FloorPlan& plan() const { return plan_; }
  const Selection& selection() const { return selection_; }
  void select(const Selection& s);
  void fitToPlan();

  // What the drawing says, for a person reading it and for tests: a room's label
  // ("Lab 71.50 m²") and a wall's dimension text ("13.400").
  static QString roomText(const bim::Room& room);
  static QString lengthText(const bim::Wall& wall);

  // The plan point under a widget pixel and back; the pick at a plan point.
  Eigen::Vector2d toPlan(const QPointF& pixel) const;
  QPointF toPixel(const Eigen::Vector2d& p) const;
  Selection pickAt(const Eigen::Vector2d& p) const;
  double pixelsPerMetre() const { return scale_; }

 signals:
  void selectionChanged();
  void roomDoubleClicked(int room);
  void wallDragged(int wall, double dx, double dy);  // [m] across the wall

 protected:
  void paintEvent(QPaintEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void mouseDoubleClickEvent(QMouseEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;

 private:
  class Painter;
  bim::FloorPlan plan_;
  Selection selection_;
  double scale_ = 40.0;                               // [px/m]
  Eigen::Vector2d centre_ = Eigen::Vector2d::Zero();  // [m] the plan point at the middle
  QPointF pressAt_;
  Eigen::Vector2d pressCentre_ = Eigen::Vector2d::Zero();
  bool pressed_ = false, dragged_ = false, fitted_ = false, movingWall_ = false;
  Eigen::Vector2d wallShift_ = Eigen::Vector2d::Zero();  // [m] the dragged wall's preview
};

}  // namespace traverse::gui
