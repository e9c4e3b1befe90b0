#include "MeasurementsDock.hpp"

#include <QAction>
#include <QHeaderView>
#include <QTableWidget>
#include <QToolBar>
#include <QVBoxLayout>
#include <algorithm>

#include "MeasurementStore.hpp"

namespace traverse::gui {
namespace {

enum Column { kName, kKind, kValue, kPoints, kColumns };

QString valueText(const measure::Measurement& m) {
  const QString sign = m.kind == measure::MeasurementKind::HeightDifference && m.value > 0
                           ? QStringLiteral("+")
                           : QString();
  return sign + QString::number(m.value, 'f', 3) + QLatin1Char(' ') +
         QString::fromStdString(m.unit);
}

QTableWidgetItem* readOnly(const QString& text) {
  auto* item = new QTableWidgetItem(text);
  item->setFlags(item->flags() & ~Qt::ItemIsEditable);
  return item;
}

}  // namespace

MeasurementsDock::MeasurementsDock(MeasurementStore* store, const QList<QAction*>& actions,
                                   QWidget* parent)
    : QDockWidget(tr("Measurements"), parent), store_(store), table_(new QTableWidget(this)) {
  setObjectName(QStringLiteral("MeasurementsDock"));
  auto* body = new QWidget(this);
  auto* layout = new QVBoxLayout(body);
  layout->setContentsMargins(2, 2, 2, 2);
  auto* bar = new QToolBar(body);
  bar->setToolButtonStyle(Qt::ToolButtonTextOnly);
  bar->addActions(actions);
  QAction* remove = bar->addAction(tr("Delete"), this, &MeasurementsDock::deleteSelected);
  remove->setShortcut(QKeySequence::Delete);
  remove->setShortcutContext(Qt::WidgetWithChildrenShortcut);
  layout->addWidget(bar);
  table_->setColumnCount(kColumns);
  table_->setHorizontalHeaderLabels({tr("Name"), tr("Kind"), tr("Value"), tr("Points")});
  table_->horizontalHeader()->setSectionResizeMode(kName, QHeaderView::Stretch);
  table_->verticalHeader()->hide();
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  layout->addWidget(table_);
  setWidget(body);
  connect(store_, &MeasurementStore::changed, this, &MeasurementsDock::refresh);
  connect(table_, &QTableWidget::cellChanged, this, &MeasurementsDock::onItemChanged);
  refresh();
}

void MeasurementsDock::refresh() {
  refreshing_ = true;
  const auto& items = store_->list().items();
  table_->setRowCount(static_cast<int>(items.size()));
  for (std::size_t i = 0; i < items.size(); ++i) {
    const auto& m = items[i];
    const int row = static_cast<int>(i);
    table_->setItem(row, kName, new QTableWidgetItem(QString::fromStdString(m.name)));
    table_->setItem(row, kKind, readOnly(kindTitle(m.kind)));
    table_->setItem(row, kValue, readOnly(valueText(m)));
    table_->setItem(row, kPoints, readOnly(QString::number(m.points.size())));
  }
  refreshing_ = false;
}

void MeasurementsDock::onItemChanged(int row, int column) {
  if (refreshing_ || column != kName || row < 0) return;
  const QString name = table_->item(row, column)->text().trimmed();
  if (name.isEmpty()) {
    refresh();  // a measurement keeps a name
    return;
  }
  store_->rename(static_cast<std::size_t>(row), name);
}

void MeasurementsDock::deleteSelected() {
  std::vector<int> rows;
  for (const QModelIndex& index : table_->selectionModel()->selectedRows()) {
    rows.push_back(index.row());
  }
  std::sort(rows.rbegin(), rows.rend());  // from the bottom, so indices stay valid
  for (int row : rows) store_->remove(static_cast<std::size_t>(row));
}

}  // namespace traverse::gui
