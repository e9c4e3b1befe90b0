#include "PoseTreeDock.hpp"

#include <QCheckBox>
#include <QHeaderView>
#include <QLabel>
#include <QLocale>
#include <QSignalBlocker>
#include <QTreeWidget>
#include <QVBoxLayout>
#include <algorithm>

namespace traverse::gui {
namespace {

constexpr int kNodeRole = Qt::UserRole;

QString count(std::size_t n) { return QLocale().toString(static_cast<qulonglong>(n)); }

QTreeWidgetItem* makeItem(const PoseNode& node, int index, double start) {
  const Eigen::Vector3d& p = node.position;
  auto* item = new QTreeWidgetItem(QStringList{
      PoseTreeDock::tr("Pose %1").arg(node.id),
      QStringLiteral("%1 s").arg(node.time - start, 0, 'f', 2),
      QStringLiteral("%1, %2, %3").arg(p.x(), 0, 'f', 2).arg(p.y(), 0, 'f', 2).arg(p.z(), 0, 'f', 2),
      count(node.pointCount)});
  item->setData(0, kNodeRole, index);
  for (int c = 1; c < 4; ++c) item->setTextAlignment(c, Qt::AlignRight | Qt::AlignVCenter);
  const QString images = node.images.empty()
                             ? PoseTreeDock::tr("no images")
                             : PoseTreeDock::tr("%1 images").arg(node.images.size());
  item->setToolTip(0, PoseTreeDock::tr("Keyframe %1: points %2 to %3 of cloud.ply; %4")
                          .arg(node.id)
                          .arg(count(node.firstPoint))
                          .arg(count(node.firstPoint + node.pointCount))
                          .arg(images));
  return item;
}

}  // namespace

PoseTreeDock::PoseTreeDock(QWidget* parent) : QDockWidget(tr("Composition"), parent) {
  setObjectName(QStringLiteral("poseTreeDock"));
  auto* body = new QWidget(this);
  auto* layout = new QVBoxLayout(body);
  layout->setContentsMargins(4, 4, 4, 4);
  summary_ = new QLabel(tr("No SLAM result open"), body);
  summary_->setWordWrap(true);
  tree_ = new QTreeWidget(body);
  tree_->setHeaderLabels({tr("Pose"), tr("Time"), tr("Position [m]"), tr("Points")});
  tree_->setRootIsDecorated(false);
  tree_->setUniformRowHeights(true);
  tree_->setSelectionMode(QAbstractItemView::ExtendedSelection);
  tree_->header()->setSectionResizeMode(QHeaderView::ResizeToContents);
  selectedOnly_ = new QCheckBox(tr("Show selected only"), body);
  layout->addWidget(summary_);
  layout->addWidget(tree_, 1);
  layout->addWidget(selectedOnly_);
  setWidget(body);
  connect(tree_, &QTreeWidget::itemSelectionChanged, this, &PoseTreeDock::emitSelection);
  connect(tree_, &QTreeWidget::currentItemChanged, this, &PoseTreeDock::emitSelection);
  connect(selectedOnly_, &QCheckBox::toggled, this, &PoseTreeDock::selectedOnlyToggled);
}

void PoseTreeDock::showResult(const SlamResultData& result) {
  {
    const QSignalBlocker block(tree_);
    tree_->clear();
    QList<QTreeWidgetItem*> items;
    for (std::size_t i = 0; i < result.nodes.size(); ++i) {
      items << makeItem(result.nodes[i], static_cast<int>(i), result.recordingStart);
    }
    tree_->addTopLevelItems(items);
  }
  summary_->setText(tr("<b>%1</b><br>%2 poses, %3 points")
                        .arg(result.name.toHtmlEscaped())
                        .arg(result.nodes.size())
                        .arg(count(result.cloud.size())));
  emitSelection();
}

void PoseTreeDock::clear() {
  tree_->clear();
  summary_->setText(tr("No SLAM result open"));
}

QString PoseTreeDock::summaryText() const { return summary_->text(); }

std::vector<int> PoseTreeDock::selectedNodes() const {
  std::vector<int> nodes;
  for (const QTreeWidgetItem* item : tree_->selectedItems()) {
    nodes.push_back(item->data(0, kNodeRole).toInt());
  }
  std::sort(nodes.begin(), nodes.end());
  return nodes;
}

int PoseTreeDock::currentNode() const {
  const QTreeWidgetItem* item = tree_->currentItem();
  return item != nullptr && item->isSelected() ? item->data(0, kNodeRole).toInt() : -1;
}

void PoseTreeDock::selectNodes(const std::vector<int>& nodes) {
  {
    const QSignalBlocker block(tree_);
    tree_->clearSelection();
    for (int index : nodes) {
      QTreeWidgetItem* item = tree_->topLevelItem(index);
      if (item == nullptr) continue;
      item->setSelected(true);
      tree_->setCurrentItem(item, 0, QItemSelectionModel::Select);
    }
  }
  emitSelection();
}

void PoseTreeDock::emitSelection() { emit selectionChanged(selectedNodes(), currentNode()); }

}  // namespace traverse::gui
