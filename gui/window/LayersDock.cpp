#include "LayersDock.hpp"

#include <QFileInfo>
#include <QHeaderView>
#include <QLocale>
#include <QSignalBlocker>
#include <QTreeWidget>
#include <QTreeWidgetItemIterator>

namespace traverse::gui {
namespace {

constexpr int kLayerRole = Qt::UserRole;

QTreeWidgetItem* makeItem(const QString& text, const QString& tip, int layerId) {
  auto* item = new QTreeWidgetItem(QStringList{text});
  item->setToolTip(0, tip);
  item->setData(0, kLayerRole, layerId);
  item->setFlags(item->flags() | Qt::ItemIsUserCheckable);
  item->setCheckState(0, Qt::Checked);
  return item;
}

QString bagCloudText(const StampedCloud& cloud) {
  return QStringLiteral("%1  t=%2 s  (%3 points)")
      .arg(QString::fromStdString(cloud.topic))
      .arg(cloud.stamp, 0, 'f', 3)
      .arg(QLocale().toString(static_cast<qulonglong>(cloud.cloud.size())));
}

QString bagCloudTip(const StampedCloud& cloud) {
  return LayersDock::tr("Shown in its own sensor frame '%1' (no trajectory yet, so the clouds "
                        "of a bag overlap)")
      .arg(QString::fromStdString(cloud.frameId));
}

}  // namespace

LayersDock::LayersDock(QWidget* parent) : QDockWidget(tr("Layers"), parent) {
  setObjectName(QStringLiteral("layersDock"));
  tree_ = new QTreeWidget(this);
  tree_->setHeaderHidden(true);
  tree_->header()->setStretchLastSection(true);
  setWidget(tree_);
  connect(tree_, &QTreeWidget::itemChanged, this, &LayersDock::onItemChanged);
}

void LayersDock::addFile(const LoadedFile& file, const std::vector<int>& layerIds) {
  const QString name = QFileInfo(file.path).fileName();
  const bool single = file.kind == LoadedFile::Kind::CloudFile && layerIds.size() == 1;
  QString fileTip = file.path;
  if (file.moreInFile) fileTip += tr("\nOnly the first %1 clouds are shown.").arg(layerIds.size());
  auto* top = makeItem(name, fileTip, single ? layerIds.front() : -1);
  if (!single) {
    top->setFlags(top->flags() | Qt::ItemIsAutoTristate);
    for (std::size_t i = 0; i < layerIds.size() && i < file.clouds.size(); ++i) {
      top->addChild(makeItem(bagCloudText(file.clouds[i]), bagCloudTip(file.clouds[i]),
                             layerIds[i]));
    }
  }
  tree_->addTopLevelItem(top);
  top->setExpanded(layerIds.size() <= 10);
}

void LayersDock::addLayer(const QString& name, const QString& tip, int layerId,
                          std::size_t points) {
  const QString text = tr("%1  (%2 points)")
                           .arg(name, QLocale().toString(static_cast<qulonglong>(points)));
  tree_->addTopLevelItem(makeItem(text, tip, layerId));
}

void LayersDock::syncVisibility(const std::function<bool(int layerId)>& visible) {
  const QSignalBlocker block(tree_);
  for (QTreeWidgetItemIterator it(tree_); *it != nullptr; ++it) {
    const int id = (*it)->data(0, kLayerRole).toInt();
    if (id >= 0) (*it)->setCheckState(0, visible(id) ? Qt::Checked : Qt::Unchecked);
  }
}

QTreeWidgetItem* LayersDock::itemForLayer(int layerId) const {
  for (QTreeWidgetItemIterator it(tree_); *it != nullptr; ++it) {
    if ((*it)->data(0, kLayerRole).toInt() == layerId) return *it;
  }
  return nullptr;
}

void LayersDock::clear() { tree_->clear(); }

void LayersDock::onItemChanged(QTreeWidgetItem* item, int column) {
  const int id = item->data(column, kLayerRole).toInt();
  if (id >= 0) emit layerVisibilityChanged(id, item->checkState(column) == Qt::Checked);
}

}  // namespace traverse::gui
