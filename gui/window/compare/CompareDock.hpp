#pragma once
// The Compare dock (Tools > Compare…): the reference layer A and the compared layer B, an
// optional registration of B onto A first, the distance model (nearest, plane, quadric),
// Compare with progress and Cancel; then the registration's transform and RMSE, the
// histogram (HistogramChart) and the statistics of seed 000 as text, and Save stats.json.
// The dock shows; CompareFeature runs the job. Threading: UI thread only.
#include <QDockWidget>
#include <QString>
#include <optional>

#include "compare/DistanceStats.hpp"
#include "compare/Distances.hpp"
#include "compare/Registration.hpp"

class QCheckBox;
class QComboBox;
class QLabel;
class QPushButton;

namespace traverse::gui {

// A distance as the dock writes it: millimetres below a metre ("49.2 mm"), else metres
// ("1.234 m").
QString distanceText(double metres);

class BackgroundJob;
class CloudView;
class HistogramChart;
class JobControls;

class CompareDock : public QDockWidget {
  Q_OBJECT

 public:
  CompareDock(CloudView* view, BackgroundJob* job, QWidget* parent);

  void refreshLayers();
  int referenceLayer() const;  // -1 when none is listed
  int comparedLayer() const;
  bool registerFirst() const;
  compare::DistanceModel model() const;
  void showResult(const std::optional<compare::Registration>& registration,
                  const compare::DistanceStats& stats, std::size_t beyond);
  void clearResult();

  // Test hooks: the widgets a person uses.
  QComboBox* referenceBox() const { return reference_; }
  QComboBox* comparedBox() const { return compared_; }
  QCheckBox* registerBox() const { return register_; }
  QComboBox* modelBox() const { return model_; }
  JobControls* controls() const { return controls_; }
  QLabel* registrationLabel() const { return registration_; }
  HistogramChart* histogram() const { return histogram_; }
  QLabel* statsLabel() const { return stats_; }
  QPushButton* saveButton() const { return save_; }

 signals:
  void compareRequested();
  void saveRequested();

 private:
  CloudView* view_;
  QComboBox* reference_;
  QComboBox* compared_;
  QCheckBox* register_;
  QComboBox* model_;
  JobControls* controls_;
  QLabel* registration_;
  HistogramChart* histogram_;
  QLabel* stats_;
  QPushButton* save_;
};

}  // namespace traverse::gui
