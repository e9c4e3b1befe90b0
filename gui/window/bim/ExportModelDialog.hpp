#pragma once
// File > Export Model…: a floor plan and the building model a BIM tool opens, from a layer of
// the view or from a plan.json, without the command line. The source is a layer (its floor
// plan is extracted first, with the pose tree of the SLAM result it came from so that
// openings are seen through; the plan is written too, as NAME.plan.json) or a plan file. The
// formats are those of `traverse export`: IFC4 or IFC2X3 (checked before it is written), DXF, SVG at
// 1:scale, OBJ, glTF (.glb), STL and a watertight 3-D print STL. Export runs on a worker
// thread with a progress bar and Cancel; the result lists each file with what it holds, or
// one sentence saying what went wrong (the files written before it stay).
// Threading: UI thread; the job reads a shared copy of the layer's cloud.
#include <QDialog>
#include <QString>
#include <QStringList>
#include <memory>
#include <vector>

#include "bim/PlanExport.hpp"
#include "core/Result.hpp"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLineEdit;
class QRadioButton;

namespace traverse::gui {

class BackgroundJob;
class CloudView;
class JobControls;
class SlamWorkspace;

class ExportModelDialog : public QDialog {
  Q_OBJECT

 public:
  // `slam` (may be null) tells which layer is a SLAM result's cloud and where its pose tree is.
  ExportModelDialog(CloudView* view, SlamWorkspace* slam, QWidget* parent);
  ~ExportModelDialog() override;  // the running job is cancelled and waited for

  void refreshLayers();  // lists the view's visible layers; fills the pose tree for a result's

  enum class Format { Ifc, Dxf, Svg, Obj, Glb, Stl, Print };
  // Test hooks: the widgets a person uses.
  QRadioButton* fromLayerButton() const { return fromLayer_; }
  QRadioButton* fromPlanButton() const { return fromPlan_; }
  QComboBox* layerBox() const { return layer_; }
  QLineEdit* poseTreeEdit() const { return poseTree_; }
  QLineEdit* planEdit() const { return plan_; }
  QLineEdit* folderEdit() const { return folder_; }
  QLineEdit* nameEdit() const { return name_; }
  QCheckBox* formatBox(Format f) const;
  QDoubleSpinBox* scaleBox() const { return scale_; }
  QComboBox* ifcSchemaBox() const { return ifcSchema_; }
  QCheckBox* showModelBox() const { return showModel_; }
  // The plan of the last export that succeeded (null before one).
  std::shared_ptr<const bim::FloorPlan> lastPlan() const { return lastPlan_; }
  JobControls* controls() const { return controls_; }
  bool busy() const;
  // The files the checked formats give under the chosen folder and name.
  bim::PlanExport request() const;

 signals:
  // An export ended: the files written (path and summary), or the error (cancelled included).
  void exported(const QStringList& files, const QString& summary);
  void failed(const QString& message);

 private:
  struct Outcome {
    std::shared_ptr<const bim::FloorPlan> plan;
    std::vector<bim::ExportedFile> files;
    std::string planPath;  // NAME.plan.json when the plan was extracted from a layer
  };
  void start();
  void done(const Status& status);
  void browseFolder();
  void browsePlan();
  void browsePoseTree();
  void fillPoseTree();

  CloudView* view_;
  SlamWorkspace* slam_;
  QRadioButton* fromLayer_;
  QRadioButton* fromPlan_;
  QComboBox* layer_;
  QLineEdit* poseTree_;
  QLineEdit* plan_;
  QLineEdit* folder_;
  QLineEdit* name_;
  std::vector<std::pair<Format, QCheckBox*>> formats_;
  QDoubleSpinBox* scale_;
  QDoubleSpinBox* minWall_;
  QComboBox* ifcSchema_;
  QCheckBox* showModel_;
  std::shared_ptr<const bim::FloorPlan> lastPlan_;
  BackgroundJob* job_;
  JobControls* controls_;
  std::shared_ptr<Result<Outcome>> outcome_;
};

}  // namespace traverse::gui
