#include "ChangesDock.hpp"

#include <QFileInfo>
#include <QHeaderView>
#include <QLabel>
#include <QLocale>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

#include "ChangeBoxes.hpp"

namespace traverse::gui {
namespace {

QTableWidgetItem* cell(const QString& text, bool number) {
  auto* item = new QTableWidgetItem(text);
  item->setFlags(Qt::ItemIsSelectable | Qt::ItemIsEnabled);
  if (number) item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
  return item;
}

QString triple(const Eigen::Vector3d& v) {
  return QStringLiteral("%1, %2, %3")
      .arg(v.x(), 0, 'f', 2)
      .arg(v.y(), 0, 'f', 2)
      .arg(v.z(), 0, 'f', 2);
}

}  // namespace

ChangesDock::ChangesDock(QWidget* parent)
    : QDockWidget(tr("Changes"), parent),
      open_(new QPushButton(tr("&Open changes.json…"), this)),
      summary_(new QLabel(this)),
      table_(new QTableWidget(0, 5, this)) {
  setObjectName(QStringLiteral("changesDock"));
  auto* body = new QWidget(this);
  auto* layout = new QVBoxLayout(body);
  layout->addWidget(open_);
  summary_->setWordWrap(true);
  summary_->setObjectName(QStringLiteral("changesSummary"));
  layout->addWidget(summary_);
  table_->setHorizontalHeaderLabels(
      {tr("Class"), tr("Points"), tr("Volume [m³]"), tr("Centre [m]"), tr("Size [m]")});
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  table_->verticalHeader()->hide();
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  layout->addWidget(table_, 1);
  setWidget(body);
  connect(open_, &QPushButton::clicked, this, &ChangesDock::openRequested);
  connect(table_, &QTableWidget::itemSelectionChanged, this, [this] {
    const auto rows = table_->selectionModel()->selectedRows();
    emit changeSelected(rows.isEmpty() ? -1 : rows.front().row());
  });
}

void ChangesDock::showFile(const QString& path, const changes::ChangesFile& file) {
  const bool blocked = table_->blockSignals(true);
  table_->clearContents();
  table_->setRowCount(static_cast<int>(file.changes.size()));
  int counts[4] = {};
  for (int row = 0; row < table_->rowCount(); ++row) {
    const auto& c = file.changes[static_cast<std::size_t>(row)];
    ++counts[static_cast<int>(c.changeClass)];
    auto* name = cell(QString::fromLatin1(changes::changeClassName(c.changeClass)), false);
    name->setForeground(ChangeBoxes::colourOf(c.changeClass));
    table_->setItem(row, 0, name);
    table_->setItem(row, 1, cell(QLocale().toString(static_cast<qulonglong>(c.points)), true));
    table_->setItem(row, 2, cell(QString::number(c.volume, 'f', 3), true));
    table_->setItem(row, 3, cell(triple(0.5 * (c.min + c.max)), false));
    table_->setItem(row, 4, cell(triple(c.max - c.min), false));
  }
  table_->blockSignals(blocked);
  setStatus(tr("%1: %2 added, %3 removed, %4 moved, %5 unobserved; registration RMSE %6 mm, "
               "level of detection %7 mm")
                .arg(QFileInfo(path).fileName())
                .arg(counts[0])
                .arg(counts[1])
                .arg(counts[2])
                .arg(counts[3])
                .arg(file.registration.rmse * 1000, 0, 'f', 1)
                .arg(file.levelOfDetection * 1000, 0, 'f', 1));
}

void ChangesDock::setStatus(const QString& text) {
  summary_->setText(text);
}

}  // namespace traverse::gui
