#pragma once
// The picking tool of the 3-D view: clicks on the cloud become measurement points.
//
// A left click (press and release within 4 px, so a drag still turns the camera) picks the
// visible cloud point nearest the click's ray (CloudView::pick). Distance and Height take two
// picks, Polyline takes picks until a double click, Enter or a right click (2+ points),
// SectionLine takes two picks and reports the line. Escape drops the picks of the current
// measurement. The measurements of the store and the pending picks are drawn on top of the
// cloud (an overlay renderer sharing the view's camera). Threading: UI thread only.
#include <QObject>
#include <QPoint>
#include <Eigen/Core>
#include <memory>
#include <vector>

namespace traverse::gui {

class CloudView;
class MeasurementStore;

class MeasureTool : public QObject {
  Q_OBJECT

 public:
  enum class Mode { None, Distance, Polyline, Height, SectionLine };

  MeasureTool(CloudView* view, MeasurementStore* store, QObject* parent = nullptr);
  ~MeasureTool() override;

  void setMode(Mode mode);  // drops pending picks
  Mode mode() const { return mode_; }
  const std::vector<Eigen::Vector3d>& pending() const { return pending_; }  // [m] world

  // What a click at `pos` (renderWidget() logical pixels) does; false when nothing was picked.
  bool clickAt(const QPoint& pos);
  void finish();  // completes a polyline of 2+ points
  void cancel();  // drops the pending picks
  void redraw();  // rebuilds the overlay from the store and the pending picks

 signals:
  void modeChanged(traverse::gui::MeasureTool::Mode mode);
  void picked(const Eigen::Vector3d& world);
  void missed();  // a click found no point near it
  // Two picks made in SectionLine mode (world); the tool returns to Mode::None.
  void sectionLineDrawn(const Eigen::Vector3d& from, const Eigen::Vector3d& to);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  void complete();
  struct Overlay;
  CloudView* view_;
  MeasurementStore* store_;
  Mode mode_ = Mode::None;
  std::vector<Eigen::Vector3d> pending_;
  QPoint pressAt_;
  bool pressed_ = false;
  std::unique_ptr<Overlay> overlay_;
};

}  // namespace traverse::gui
