#include "ExportModelDialog.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QDateTime>
#include <QDir>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QRadioButton>
#include <QVBoxLayout>

#include "bim/FloorPlan.hpp"
#include "bim/PlanJson.hpp"
#include "core/AtomicFile.hpp"
#include "window/BackgroundJob.hpp"
#include "window/CloudView.hpp"
#include "window/JobControls.hpp"
#include "window/LayerChooser.hpp"
#include "window/slam/SlamResult.hpp"
#include "window/slam/SlamWorkspace.hpp"

namespace traverse::gui {
namespace {

struct FormatInfo {
  ExportModelDialog::Format format;
  const char* label;
  const char* suffix;  // after NAME
  bool checked;
};

// The suffixes keep every file of one export apart: NAME.ifc, NAME.plan.svg, NAME.stl and
// NAME.print.stl can sit in one folder.
constexpr FormatInfo kFormats[] = {
    {ExportModelDialog::Format::Ifc, "IFC building model (.ifc)", ".ifc", true},
    {ExportModelDialog::Format::Dxf, "DXF plan (.dxf)", ".dxf", true},
    {ExportModelDialog::Format::Svg, "SVG plan at 1:scale (.svg)", ".svg", true},
    {ExportModelDialog::Format::Obj, "OBJ meshes (.obj)", ".obj", false},
    {ExportModelDialog::Format::Glb, "glTF binary (.glb)", ".glb", false},
    {ExportModelDialog::Format::Stl, "STL mesh (.stl)", ".stl", false},
    {ExportModelDialog::Format::Print, "3-D print at 1:scale (.print.stl)", ".print.stl", false},
};

}  // namespace

ExportModelDialog::ExportModelDialog(CloudView* view, SlamWorkspace* slam, QWidget* parent)
    : QDialog(parent),
      view_(view),
      slam_(slam),
      fromLayer_(new QRadioButton(tr("Floor plan of a &layer"), this)),
      fromPlan_(new QRadioButton(tr("A floor plan &file (plan.json)"), this)),
      layer_(new QComboBox(this)),
      poseTree_(new QLineEdit(this)),
      plan_(new QLineEdit(this)),
      folder_(new QLineEdit(QDir::homePath(), this)),
      name_(new QLineEdit(QStringLiteral("model"), this)),
      scale_(new QDoubleSpinBox(this)),
      minWall_(new QDoubleSpinBox(this)),
      ifcSchema_(new QComboBox(this)),
      showModel_(new QCheckBox(tr("Show the &model over the cloud"), this)),
      job_(new BackgroundJob(this)),
      controls_(new JobControls(tr("&Export"), job_, this)) {
  setObjectName(QStringLiteral("exportModelDialog"));
  setWindowTitle(tr("Export Model"));
  setMinimumWidth(620);
  auto* layout = new QVBoxLayout(this);

  auto* source = new QGridLayout;
  const auto browse = [this](const QString& name, void (ExportModelDialog::*slot)()) {
    auto* b = new QPushButton(tr("Browse…"), this);
    b->setObjectName(name);
    connect(b, &QPushButton::clicked, this, slot);
    return b;
  };
  fromLayer_->setChecked(true);
  poseTree_->setPlaceholderText(tr("posetree.json (optional: openings are seen through with it)"));
  plan_->setPlaceholderText(tr("plan.json written by traverse floorplan"));
  source->addWidget(fromLayer_, 0, 0, 1, 3);
  source->addWidget(new QLabel(tr("Layer:"), this), 1, 0);
  source->addWidget(layer_, 1, 1, 1, 2);
  source->addWidget(new QLabel(tr("Pose tree:"), this), 2, 0);
  source->addWidget(poseTree_, 2, 1);
  source->addWidget(browse(QStringLiteral("browsePoseTree"), &ExportModelDialog::browsePoseTree), 2, 2);
  source->addWidget(fromPlan_, 3, 0, 1, 3);
  source->addWidget(new QLabel(tr("Plan:"), this), 4, 0);
  source->addWidget(plan_, 4, 1);
  source->addWidget(browse(QStringLiteral("browsePlan"), &ExportModelDialog::browsePlan), 4, 2);
  layout->addLayout(source);
  const auto sourceChanged = [this] {
    const bool layer = fromLayer_->isChecked();
    layer_->setEnabled(layer);
    poseTree_->setEnabled(layer);
    plan_->setEnabled(!layer);
  };
  connect(fromLayer_, &QRadioButton::toggled, this, sourceChanged);
  sourceChanged();
  connect(layer_, qOverload<int>(&QComboBox::currentIndexChanged), this,
          &ExportModelDialog::fillPoseTree);

  auto* output = new QFormLayout;
  auto* folderRow = new QHBoxLayout;
  folderRow->addWidget(folder_);
  folderRow->addWidget(browse(QStringLiteral("browseFolder"), &ExportModelDialog::browseFolder));
  output->addRow(tr("Folder:"), folderRow);
  output->addRow(tr("&Name:"), name_);
  layout->addLayout(output);

  auto* formats = new QGridLayout;
  int i = 0;
  for (const auto& f : kFormats) {
    auto* box = new QCheckBox(tr(f.label), this);
    box->setChecked(f.checked);
    formats_.emplace_back(f.format, box);
    formats->addWidget(box, i / 2, i % 2);
    ++i;
  }
  layout->addLayout(formats);
  auto* numbers = new QFormLayout;
  scale_->setRange(1, 10000);
  scale_->setDecimals(0);
  scale_->setValue(100);
  scale_->setPrefix(QStringLiteral("1:"));
  numbers->addRow(tr("&Scale (SVG, print):"), scale_);
  minWall_->setRange(0.1, 20);
  minWall_->setSingleStep(0.1);
  minWall_->setValue(bim::PrintSettings{}.minWall);
  minWall_->setSuffix(tr(" mm"));
  numbers->addRow(tr("Printer's thinnest &wall:"), minWall_);
  ifcSchema_->setObjectName(QStringLiteral("ifcSchema"));
  ifcSchema_->addItem(tr("IFC4"), static_cast<int>(bim::IfcSchema::Ifc4));
  ifcSchema_->addItem(tr("IFC2X3 (older Revit and other tools without IFC4)"),
                      static_cast<int>(bim::IfcSchema::Ifc2x3));
  numbers->addRow(tr("IFC &schema:"), ifcSchema_);
  layout->addLayout(numbers);
  showModel_->setObjectName(QStringLiteral("showModel"));
  showModel_->setChecked(true);
  layout->addWidget(showModel_);
  layout->addWidget(controls_);
  controls_->setStatus(tr("Export writes the checked files into the folder."));
  auto* close = new QPushButton(tr("Close"), this);
  connect(close, &QPushButton::clicked, this, &QDialog::close);
  layout->addWidget(close, 0, Qt::AlignRight);

  connect(controls_, &JobControls::startClicked, this, &ExportModelDialog::start);
  connect(job_, &BackgroundJob::finished, this, &ExportModelDialog::done);
}

ExportModelDialog::~ExportModelDialog() { job_->cancelAndWait(); }

void ExportModelDialog::refreshLayers() {
  fillLayerChooser(layer_, *view_);
  if (slam_ != nullptr && slam_->cloudLayer() >= 0) {  // a SLAM result's cloud first
    const int at = layer_->findData(slam_->cloudLayer());
    if (at >= 0) layer_->setCurrentIndex(at);
  }
  fillPoseTree();
}

void ExportModelDialog::fillPoseTree() {
  // The pose tree of the SLAM result whose cloud the layer is; another layer has none.
  const bool result = slam_ != nullptr && slam_->result() != nullptr &&
                      chosenLayer(layer_) == slam_->cloudLayer();
  poseTree_->setText(result ? QDir(slam_->result()->folder).filePath(QStringLiteral("posetree.json"))
                            : QString());
}

QCheckBox* ExportModelDialog::formatBox(Format f) const {
  for (const auto& [format, box] : formats_) {
    if (format == f) return box;
  }
  return nullptr;
}

bool ExportModelDialog::busy() const { return job_->busy(); }

bim::PlanExport ExportModelDialog::request() const {
  bim::PlanExport e;
  const QDir dir(folder_->text());
  const QString name = name_->text().trimmed();
  for (const auto& f : kFormats) {
    if (!formatBox(f.format)->isChecked()) continue;
    const std::string path = dir.filePath(name + QLatin1String(f.suffix)).toStdString();
    switch (f.format) {
      case Format::Ifc: e.ifc = path; break;
      case Format::Dxf: e.dxf = path; break;
      case Format::Svg: e.svg = path; break;
      case Format::Print: e.print = path; break;
      default: e.meshes.push_back(path); break;
    }
  }
  e.scale = scale_->value();
  e.printSettings.minWall = minWall_->value();
  e.ifcSettings.schema = static_cast<bim::IfcSchema>(ifcSchema_->currentData().toInt());
  e.ifcSettings.projectName = name.toStdString();
  e.ifcSettings.timestamp =
      QDateTime::currentDateTimeUtc().toString(Qt::ISODate).remove(QLatin1Char('Z')).toStdString();
  return e;
}

void ExportModelDialog::start() {
  if (job_->busy()) return;
  const auto fail = [this](const QString& message) {
    controls_->setStatus(message);
    emit failed(message);
  };
  const QString name = name_->text().trimmed();
  if (name.isEmpty() || name.contains(QLatin1Char('/'))) return fail(tr("Give a file name without a folder."));
  if (!QFileInfo(folder_->text()).isDir()) {
    return fail(tr("The folder %1 does not exist.").arg(folder_->text()));
  }
  const bim::PlanExport e = request();
  if (auto st = e.validate(); !st) return fail(QString::fromStdString(st.error().message) + '.');
  std::shared_ptr<const PointCloud> cloud;
  std::string planFile, poseTree, planOut;
  if (fromLayer_->isChecked()) {
    const PointCloud* c = view_->layerCloud(chosenLayer(layer_));
    if (c == nullptr || c->size() == 0) {
      return fail(view_->octreeLayer(chosenLayer(layer_)) != nullptr
                      ? tr("An indexed layer's points stay on disk: export its source cloud.")
                      : tr("Open a cloud first."));
    }
    cloud = std::make_shared<const PointCloud>(*c);
    poseTree = poseTree_->text().trimmed().toStdString();
    planOut = QDir(folder_->text()).filePath(name + QStringLiteral(".plan.json")).toStdString();
  } else {
    planFile = plan_->text().trimmed().toStdString();
    if (planFile.empty()) return fail(tr("Choose a plan file."));
  }
  controls_->setRunning(true);
  controls_->setStatus(cloud ? tr("Extracting the floor plan…") : tr("Reading the plan…"));
  outcome_ = std::make_shared<Result<Outcome>>(Error::invalid("not run"));
  job_->start([cloud, planFile, poseTree, planOut, e, out = outcome_](const Progress& progress) -> Status {
    Outcome o;
    bim::FloorPlan plan;
    const Progress exportPart = cloud ? progress.child(0.8, 1.0) : progress;
    if (cloud) {
      std::vector<Eigen::Vector3f> viewpoints;
      if (!poseTree.empty()) {
        auto v = bim::viewpointsOf(*cloud, poseTree);
        if (!v) return v.error();
        viewpoints = std::move(*v);
      }
      auto extracted = bim::extractFloorPlan(*cloud, viewpoints, {}, progress.child(0.0, 0.8));
      if (!extracted) return extracted.error();
      plan = std::move(*extracted);
      TRAVERSE_TRY(writeFileAtomically(planOut, bim::planToJson(plan)));
      o.planPath = planOut;
    } else {
      auto read = bim::readPlanFile(planFile);
      if (!read) return read.error();
      plan = std::move(*read);
    }
    auto written = bim::exportPlan(plan, e, exportPart);
    if (!written) return written.error();
    o.files = std::move(*written);
    o.plan = std::make_shared<const bim::FloorPlan>(std::move(plan));
    *out = std::move(o);
    return {};
  });
}

void ExportModelDialog::done(const Status& status) {
  controls_->setRunning(false);
  if (!status.ok()) {
    const QString message = status.error().kind == ErrorKind::Cancelled
                                ? tr("Cancelled; the files written before stay.")
                                : QString::fromStdString(status.error().message);
    controls_->setStatus(message);
    emit failed(message);
    return;
  }
  const Outcome& o = outcome_->value();
  lastPlan_ = o.plan;
  QStringList files, lines;
  if (!o.planPath.empty()) {
    files << QString::fromStdString(o.planPath);
    lines << tr("plan: %1").arg(QFileInfo(files.back()).fileName());
  }
  for (const auto& f : o.files) {
    files << QString::fromStdString(f.path);
    lines << QStringLiteral("%1 — %2").arg(QFileInfo(files.back()).fileName(),
                                           QString::fromStdString(f.summary));
  }
  const QString summary = lines.join(QLatin1Char('\n'));
  controls_->setStatus(summary);
  adjustSize();  // every file's line shown
  emit exported(files, summary);
}

void ExportModelDialog::browseFolder() {
  const QString dir = QFileDialog::getExistingDirectory(this, tr("Export Into"), folder_->text());
  if (!dir.isEmpty()) folder_->setText(dir);
}

void ExportModelDialog::browsePlan() {
  const QString f = QFileDialog::getOpenFileName(this, tr("Floor Plan"), folder_->text(),
                                                 tr("Floor plans (*.json)"));
  if (!f.isEmpty()) {
    plan_->setText(f);
    fromPlan_->setChecked(true);
  }
}

void ExportModelDialog::browsePoseTree() {
  const QString f = QFileDialog::getOpenFileName(this, tr("Pose Tree"), folder_->text(),
                                                 tr("Pose trees (posetree.json)"));
  if (!f.isEmpty()) poseTree_->setText(f);
}

}  // namespace traverse::gui
