#pragma once
// The Planes dock (Tools > Planes…): the layer to search, the consensus band and the least
// area, Find Planes with progress and Cancel, then one row per plane — id, class, normal, d,
// inliers, rms, area, in the layer's world frame — and a line about the selected rows (one
// plane's numbers, or two planes' distance or angle). Export writes planes.json.
// The dock shows; PlanesFeature runs the job and reacts to the selection.
// Threading: UI thread only.
#include <QDockWidget>
#include <vector>

#include "segment/Planes.hpp"

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QPushButton;
class QTableWidget;

namespace traverse::gui {

class BackgroundJob;
class CloudView;
class JobControls;

class PlanesDock : public QDockWidget {
  Q_OBJECT

 public:
  PlanesDock(CloudView* view, BackgroundJob* job, QWidget* parent);

  void refreshLayers();
  int layer() const;                        // -1 when no layer is listed
  segment::PlaneSettings settings() const;  // the engine's defaults with the dock's two values
  // Fills the table (world frame: d + normal . origin); clears the selection line.
  void showPlanes(const std::vector<segment::Plane>& planes, const Eigen::Vector3d& origin);
  void clearPlanes();
  std::vector<int> selectedPlanes() const;  // plane ids of the selected rows
  void setSelectionText(const QString& text);

  // Test hooks: the widgets a person uses.
  QComboBox* layerBox() const { return layer_; }
  QDoubleSpinBox* thresholdBox() const { return threshold_; }
  QDoubleSpinBox* minAreaBox() const { return minArea_; }
  JobControls* controls() const { return controls_; }
  QTableWidget* table() const { return table_; }
  QLabel* selectionLabel() const { return selection_; }
  QPushButton* exportButton() const { return export_; }

 signals:
  void findRequested();
  void exportRequested();
  void selectionChanged();

 private:
  CloudView* view_;
  QComboBox* layer_;
  QDoubleSpinBox* threshold_;
  QDoubleSpinBox* minArea_;
  JobControls* controls_;
  QTableWidget* table_;
  QLabel* selection_;
  QPushButton* export_;
};

}  // namespace traverse::gui
