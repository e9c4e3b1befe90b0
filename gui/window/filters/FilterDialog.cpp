#include "FilterDialog.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLocale>
#include <QPushButton>
#include <QVBoxLayout>

#include "window/BackgroundJob.hpp"
#include "window/CloudView.hpp"
#include "window/LayerChooser.hpp"

namespace traverse::gui {

using Kind = filters::FilterStep::Kind;

struct FilterDialog::Row {
  Kind kind;
  QCheckBox* box = nullptr;
  std::vector<QDoubleSpinBox*> values;
};

namespace {

QString count(std::size_t n) { return QLocale().toString(static_cast<qulonglong>(n)); }

QString summaryOf(const FilterOutcome& o) {
  QStringList lines;
  for (const auto& s : o.steps) {
    lines << QObject::tr("%1: %2 → %3 points")
                 .arg(QString::fromStdString(s.step), count(s.in), count(s.kept));
  }
  return lines.join(QLatin1Char('\n'));
}

}  // namespace

FilterDialog::FilterDialog(CloudView* view, QWidget* parent)
    : QDialog(parent),
      view_(view),
      layer_(new QComboBox(this)),
      preview_(new QPushButton(tr("&Preview"), this)),
      apply_(new QPushButton(tr("&Apply"), this)),
      cancel_(new QPushButton(tr("&Cancel"), this)),
      result_(new QLabel(this)),
      job_(new BackgroundJob(this)) {
  setObjectName(QStringLiteral("filterDialog"));
  setWindowTitle(tr("Filter Cloud"));
  auto* layout = new QVBoxLayout(this);
  auto* top = new QFormLayout;
  top->addRow(tr("&Layer:"), layer_);
  layout->addLayout(top);
  auto* grid = new QGridLayout;
  layout->addLayout(grid);
  // Defaults a surveyor starts from on an indoor SLAM cloud (1-2 cm noise).
  addRow(Kind::kStatistical, tr("Statistical outliers"), {{tr("k"), 16}, {tr("sigma"), 2.0}}, 1,
         true);
  addRow(Kind::kRadius, tr("Radius outliers"), {{tr("radius [m]"), 0.10}, {tr("min. neighbours"), 4}},
         0.01, false);
  addRow(Kind::kMls, tr("MLS smoothing"), {{tr("radius [m]"), 0.08}}, 0.01, false);
  addRow(Kind::kVoxel, tr("Voxel grid"), {{tr("cell [m]"), 0.05}}, 0.01, false);
  addRow(Kind::kSpacing, tr("Minimum spacing"), {{tr("distance [m]"), 0.02}}, 0.005, false);
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    const int row = static_cast<int>(r);
    grid->addWidget(rows_[r]->box, row, 0);
    for (std::size_t v = 0; v < rows_[r]->values.size(); ++v) {
      grid->addWidget(rows_[r]->values[v], row, 1 + static_cast<int>(v));
    }
  }
  result_->setObjectName(QStringLiteral("filterResult"));
  result_->setText(tr("Preview shows how many points each step keeps."));
  result_->setWordWrap(true);
  layout->addWidget(result_);
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(preview_);
  buttons->addWidget(apply_);
  buttons->addWidget(cancel_);
  auto* close = new QPushButton(tr("Close"), this);
  buttons->addWidget(close);
  layout->addLayout(buttons);
  cancel_->setEnabled(false);
  connect(preview_, &QPushButton::clicked, this, [this] { start(false); });
  connect(apply_, &QPushButton::clicked, this, [this] { start(true); });
  connect(cancel_, &QPushButton::clicked, job_, &BackgroundJob::cancel);
  connect(close, &QPushButton::clicked, this, &QDialog::hide);
  connect(layer_, QOverload<int>::of(&QComboBox::currentIndexChanged), this,
          &FilterDialog::invalidate);
  connect(job_, &BackgroundJob::finished, this, &FilterDialog::done);
}

FilterDialog::~FilterDialog() = default;

bool FilterDialog::busy() const { return job_->busy(); }

void FilterDialog::addRow(Kind kind, const QString& label,
                          const std::vector<std::pair<QString, double>>& values, double step,
                          bool checked) {
  auto row = std::make_unique<Row>();
  row->kind = kind;
  row->box = new QCheckBox(label, this);
  row->box->setChecked(checked);
  connect(row->box, &QCheckBox::toggled, this, &FilterDialog::invalidate);
  for (const auto& [name, initial] : values) {
    auto* spin = new QDoubleSpinBox(this);
    const bool whole = name == tr("k") || name == tr("min. neighbours");
    spin->setDecimals(whole ? 0 : 3);
    spin->setRange(whole ? 1 : 0.001, whole ? 1000 : 100);
    spin->setSingleStep(whole ? 1 : step);
    spin->setPrefix(name + QStringLiteral(" "));
    spin->setValue(initial);
    connect(spin, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this,
            &FilterDialog::invalidate);
    row->values.push_back(spin);
  }
  rows_.push_back(std::move(row));
}

void FilterDialog::refreshLayers() {
  fillLayerChooser(layer_, *view_);
  invalidate();
}

int FilterDialog::layerId() const { return chosenLayer(layer_); }

std::vector<filters::FilterStep> FilterDialog::steps() const {
  std::vector<filters::FilterStep> out;
  for (const auto& row : rows_) {
    if (!row->box->isChecked()) continue;
    filters::FilterStep s;
    s.kind = row->kind;
    for (const auto* v : row->values) s.values.push_back(v->value());
    out.push_back(s);
  }
  return out;
}

QCheckBox* FilterDialog::stepBox(Kind kind) const {
  for (const auto& row : rows_) {
    if (row->kind == kind) return row->box;
  }
  return nullptr;
}

QDoubleSpinBox* FilterDialog::value(Kind kind, int index) const {
  for (const auto& row : rows_) {
    if (row->kind == kind && index >= 0 && static_cast<std::size_t>(index) < row->values.size()) {
      return row->values[static_cast<std::size_t>(index)];
    }
  }
  return nullptr;
}

void FilterDialog::invalidate() { previewOutcome_.reset(); }

void FilterDialog::start(bool apply) {
  if (job_->busy()) return;
  const int layer = layerId();
  const PointCloud* cloud = view_->layerCloud(layer);
  const auto chosen = steps();
  if (cloud == nullptr || chosen.empty()) {
    result_->setText(cloud == nullptr ? tr("Open a cloud first.") : tr("Check at least one step."));
    emit previewed(result_->text());
    return;
  }
  if (apply && previewOutcome_ != nullptr && previewLayer_ == layer && previewOutcome_->ok()) {
    const auto& o = previewOutcome_->value();
    emit applied(layer, std::make_shared<const PointCloud>(*cloud), o.cloud, summaryOf(o));
    invalidate();
    return;
  }
  applyWhenDone_ = apply;
  jobLayer_ = layer;
  jobInput_ = std::make_shared<const PointCloud>(*cloud);
  preview_->setEnabled(false);
  apply_->setEnabled(false);
  cancel_->setEnabled(true);
  result_->setText(tr("Filtering %1 points…").arg(count(cloud->size())));
  const auto input = jobInput_;
  jobOutcome_ = std::make_shared<Result<FilterOutcome>>(Error::invalid("not run"));
  job_->start([input, chosen, out = jobOutcome_](const Progress& progress) -> Status {
    for (const auto& s : chosen) {
      if (Status valid = s.validate(); !valid.ok()) return valid;
    }
    FilterOutcome o;
    auto filtered = filters::runFilters(*input, chosen, {}, &o.steps, progress);
    if (!filtered) return filtered.error();
    o.cloud = std::make_shared<const PointCloud>(std::move(*filtered));
    *out = std::move(o);
    return {};
  });
}

void FilterDialog::done(const Status& status) {
  preview_->setEnabled(true);
  apply_->setEnabled(true);
  cancel_->setEnabled(false);
  const Outcome outcome = std::move(jobOutcome_);
  if (!status.ok()) {
    result_->setText(status.error().kind == ErrorKind::Cancelled
                         ? tr("Cancelled; the layer is unchanged.")
                         : QString::fromStdString(status.error().message));
    emit previewed(result_->text());
    return;
  }
  const QString summary = summaryOf(outcome->value());
  result_->setText(summary);
  adjustSize();  // one line per step
  if (applyWhenDone_) {
    emit applied(jobLayer_, jobInput_, outcome->value().cloud, summary);
    invalidate();
  } else {
    previewOutcome_ = outcome;
    previewLayer_ = jobLayer_;
    emit previewed(summary);
  }
  jobInput_.reset();
}

}  // namespace traverse::gui
