#include "PlanesDock.hpp"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLocale>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

#include "window/JobControls.hpp"
#include "window/LayerChooser.hpp"

namespace traverse::gui {
namespace {

enum Column { kId, kClass, kNormal, kD, kInliers, kRms, kArea, kColumns };

QDoubleSpinBox* spin(QWidget* parent, double value, double low, double high, double step,
                     const QString& suffix) {
  auto* box = new QDoubleSpinBox(parent);
  box->setDecimals(2);
  box->setRange(low, high);
  box->setSingleStep(step);
  box->setValue(value);
  box->setSuffix(suffix);
  return box;
}

QTableWidgetItem* cell(const QString& text, bool number) {
  auto* item = new QTableWidgetItem(text);
  item->setFlags(Qt::ItemIsSelectable | Qt::ItemIsEnabled);
  if (number) item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
  return item;
}

}  // namespace

PlanesDock::PlanesDock(CloudView* view, BackgroundJob* job, QWidget* parent)
    : QDockWidget(tr("Planes"), parent),
      view_(view),
      layer_(new QComboBox(this)),
      controls_(new JobControls(tr("&Find Planes"), job, this)),
      table_(new QTableWidget(0, kColumns, this)),
      selection_(new QLabel(this)),
      export_(new QPushButton(tr("&Export planes.json…"), this)) {
  setObjectName(QStringLiteral("planesDock"));
  const segment::PlaneSettings defaults;
  threshold_ = spin(this, defaults.threshold, 0.01, 1.0, 0.01, tr(" m"));
  minArea_ = spin(this, defaults.minArea, 0.0, 100.0, 0.1, tr(" m²"));
  auto* body = new QWidget(this);
  auto* layout = new QVBoxLayout(body);
  auto* form = new QFormLayout;
  form->addRow(tr("&Layer:"), layer_);
  form->addRow(tr("Consensus &band:"), threshold_);
  form->addRow(tr("Least &area:"), minArea_);
  layout->addLayout(form);
  layout->addWidget(controls_);
  table_->setHorizontalHeaderLabels({tr("Id"), tr("Class"), tr("Normal"), tr("d [m]"),
                                     tr("Inliers"), tr("RMS [mm]"), tr("Area [m²]")});
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::ExtendedSelection);
  table_->verticalHeader()->hide();
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  layout->addWidget(table_, 1);
  selection_->setObjectName(QStringLiteral("planesSelection"));
  selection_->setWordWrap(true);
  selection_->setText(tr("Select a plane for its numbers, two for their distance."));
  layout->addWidget(selection_);
  layout->addWidget(export_);
  export_->setEnabled(false);
  setWidget(body);
  connect(controls_, &JobControls::startClicked, this, &PlanesDock::findRequested);
  connect(export_, &QPushButton::clicked, this, &PlanesDock::exportRequested);
  connect(table_, &QTableWidget::itemSelectionChanged, this, &PlanesDock::selectionChanged);
}

void PlanesDock::refreshLayers() {
  fillLayerChooser(layer_, *view_);
}
int PlanesDock::layer() const {
  return chosenLayer(layer_);
}

segment::PlaneSettings PlanesDock::settings() const {
  segment::PlaneSettings s;
  s.threshold = threshold_->value();
  s.minArea = minArea_->value();
  return s;
}

void PlanesDock::showPlanes(const std::vector<segment::Plane>& planes,
                            const Eigen::Vector3d& origin) {
  const bool blocked = table_->blockSignals(true);
  table_->clearContents();
  table_->setRowCount(static_cast<int>(planes.size()));
  const QLocale locale;
  for (int row = 0; row < static_cast<int>(planes.size()); ++row) {
    const segment::Plane& p = planes[static_cast<std::size_t>(row)];
    const Eigen::Vector3d& n = p.normal;
    table_->setItem(row, kId, cell(QString::number(p.id), true));
    table_->item(row, kId)->setData(Qt::UserRole, p.id);
    table_->setItem(row, kClass,
                    cell(QString::fromLatin1(segment::planeClassName(p.planeClass)), false));
    table_->setItem(row, kNormal,
                    cell(QStringLiteral("%1, %2, %3")
                             .arg(n.x(), 0, 'f', 3)
                             .arg(n.y(), 0, 'f', 3)
                             .arg(n.z(), 0, 'f', 3),
                         false));
    table_->setItem(row, kD, cell(QString::number(p.d + n.dot(origin), 'f', 3), true));
    table_->setItem(row, kInliers, cell(locale.toString(static_cast<qulonglong>(p.inliers)), true));
    table_->setItem(row, kRms, cell(QString::number(p.rms * 1000, 'f', 1), true));
    table_->setItem(row, kArea, cell(QString::number(p.area, 'f', 2), true));
  }
  table_->blockSignals(blocked);
  export_->setEnabled(!planes.empty());
  setSelectionText(tr("Select a plane for its numbers, two for their distance."));
}

void PlanesDock::clearPlanes() {
  showPlanes({}, Eigen::Vector3d::Zero());
}

std::vector<int> PlanesDock::selectedPlanes() const {
  std::vector<int> ids;
  for (const QModelIndex& index : table_->selectionModel()->selectedRows(kId)) {
    ids.push_back(table_->item(index.row(), kId)->data(Qt::UserRole).toInt());
  }
  return ids;
}

void PlanesDock::setSelectionText(const QString& text) {
  selection_->setText(text);
}

}  // namespace traverse::gui
