#pragma once
// The "Layers" dock: one tree item per loaded file and, for a bag, one child per cloud.
// Check boxes toggle visibility; every leaf carries the CloudView layer id it stands for.
#include <QDockWidget>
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
  void clear();
  QTreeWidget* tree() const { return tree_; }

 signals:
  void layerVisibilityChanged(int layerId, bool visible);

 private:
  void onItemChanged(QTreeWidgetItem* item, int column);
  QTreeWidget* tree_;
};

}  // namespace traverse::gui
