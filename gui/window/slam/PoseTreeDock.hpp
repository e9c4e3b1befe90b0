#pragma once
// The composition tree of a SLAM result (seed 000 Figure 5): one node per pose-tree keyframe,
// labelled with its id, time (seconds from the recording start) and position, each owning
// its points of cloud.ply. Several nodes may be selected; "Show selected only" asks the view
// to show the selected scenes alone instead of highlighted in the full cloud.
// Threading: UI thread only.
#include <QDockWidget>
#include <vector>

#include "SlamResult.hpp"

class QCheckBox;
class QLabel;
class QTreeWidget;

namespace traverse::gui {

class PoseTreeDock : public QDockWidget {
  Q_OBJECT

 public:
  explicit PoseTreeDock(QWidget* parent = nullptr);

  void showResult(const SlamResultData& result);  // replaces the tree
  void clear();

  std::vector<int> selectedNodes() const;  // indexes into result.nodes, ascending
  int currentNode() const;                 // the node last clicked, -1 for none
  void selectNodes(const std::vector<int>& nodes);

  QTreeWidget* tree() const { return tree_; }
  QCheckBox* selectedOnlyBox() const { return selectedOnly_; }
  QString summaryText() const;

 signals:
  void selectionChanged(const std::vector<int>& nodes, int current);
  void selectedOnlyToggled(bool on);

 private:
  void emitSelection();

  QLabel* summary_;
  QTreeWidget* tree_;
  QCheckBox* selectedOnly_;
};

}  // namespace traverse::gui
