#pragma once
// The "Layers" dock: one tree item per loaded file and, for a bag, one child per cloud.
// Check boxes toggle visibility; every leaf carries the CloudView layer id it stands for.
// A SLAM result's cloud is one more top-level item (addLayer).
#include <QDockWidget>
#include <cstddef>
#include <functional>
#include <vector>

#include "LoadedFile.hpp"

class QTreeWidget;
class QTreeWidgetItem;

namespace traverse::gui {

class LayersDock : public QDockWidget {
  Q_OBJECT

 public:
  explicit LayersDock(QWidget* parent = nullptr);

  // `layerIds[i]` is the view layer of file.clouds[i].
  void addFile(const LoadedFile& file, const std::vector<int>& layerIds);
  // One top-level item for view layer `layerId` (e.g. a SLAM result's cloud.ply).
  void addLayer(const QString& name, const QString& tip, int layerId, std::size_t points);
  // Sets every item's check box to the view's visibility of its layer (no signals).
  void syncVisibility(const std::function<bool(int layerId)>& visible);
  QTreeWidgetItem* itemForLayer(int layerId) const;  // null when no item stands for it
  void clear();
  QTreeWidget* tree() const { return tree_; }

 signals:
  void layerVisibilityChanged(int layerId, bool visible);

 private:
  void onItemChanged(QTreeWidgetItem* item, int column);
  QTreeWidget* tree_;
};

}  // namespace traverse::gui
