#pragma once
// Tools > Filter…: the engine's cloud filters (filters/CloudFilters.hpp) on one layer of the
// view. The dialog lists the steps a surveyor cleans a cloud with, in the order they run —
// statistical outliers, radius outliers, MLS smoothing, voxel grid, minimum spacing — each
// with a check box and its parameters. Preview runs the checked steps on a worker thread
// and shows how many points each keeps, without touching the layer; Apply runs them (or
// takes the preview when nothing changed since) and hands the result to FilterFeature,
// which swaps it into the layer as one undoable step (Edit > Undo gives the original back).
// Cancel stops a running job between steps and at the filters' cancellation points.
// Threading: UI thread; the job reads a shared copy of the layer's cloud.
#include <QDialog>
#include <memory>
#include <vector>

#include "core/PointCloud.hpp"
#include "core/Progress.hpp"
#include "core/Result.hpp"
#include "filters/CloudFilters.hpp"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QPushButton;

namespace traverse::gui {

class BackgroundJob;
class CloudView;

struct FilterOutcome {
  std::shared_ptr<const PointCloud> cloud;
  std::vector<filters::StepReport> steps;
};

class FilterDialog : public QDialog {
  Q_OBJECT

 public:
  FilterDialog(CloudView* view, QWidget* parent);
  ~FilterDialog() override;  // the running job (a child) is cancelled and waited for

  void refreshLayers();  // the layer chooser lists the view's visible layers
  // The checked steps with their values (what Preview and Apply run).
  std::vector<filters::FilterStep> steps() const;
  // Test hooks: the widgets a person uses.
  QCheckBox* stepBox(filters::FilterStep::Kind kind) const;
  QDoubleSpinBox* value(filters::FilterStep::Kind kind, int index) const;
  QPushButton* previewButton() const { return preview_; }
  QPushButton* applyButton() const { return apply_; }
  QLabel* resultLabel() const { return result_; }
  bool busy() const;

 signals:
  void previewed(const QString& summary);  // also when a job failed or was cancelled
  // Apply's result for layer `layerId` (FilterFeature makes it an undo step).
  void applied(int layerId, std::shared_ptr<const traverse::PointCloud> before,
               std::shared_ptr<const traverse::PointCloud> after, const QString& summary);

 private:
  struct Row;
  using Outcome = std::shared_ptr<Result<FilterOutcome>>;
  void addRow(filters::FilterStep::Kind kind, const QString& label,
              const std::vector<std::pair<QString, double>>& values, double step,
              bool checked);
  void start(bool apply);
  void done(const Status& status);
  void invalidate();
  int layerId() const;

  CloudView* view_;
  QComboBox* layer_;
  QPushButton* preview_;
  QPushButton* apply_;
  QPushButton* cancel_;
  QLabel* result_;
  std::vector<std::unique_ptr<Row>> rows_;
  BackgroundJob* job_;
  Outcome jobOutcome_;
  bool applyWhenDone_ = false;
  int jobLayer_ = -1;
  std::shared_ptr<const PointCloud> jobInput_;
  // The last preview's result, reused by Apply while its steps and layer are unchanged.
  Outcome previewOutcome_;
  int previewLayer_ = -1;
};

}  // namespace traverse::gui
