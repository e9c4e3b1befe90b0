#pragma once
// Change clusters drawn over the cloud as wireframe boxes, one colour per class: added green,
// removed red, moved orange (with its old box and a line from there), unobserved grey; the
// selected change's box is drawn again, wider and white. One overlay of lines in the
// CloudView, in A's world frame. Threading: UI thread only; holds the view weakly
// (ViewOverlay).
#include <QColor>
#include <memory>
#include <vector>

#include "changes/Changes.hpp"
#include "window/ViewOverlay.hpp"

namespace traverse::gui {

class CloudView;

class ChangeBoxes {
 public:
  explicit ChangeBoxes(CloudView* view);
  ~ChangeBoxes();
  ChangeBoxes(const ChangeBoxes&) = delete;
  ChangeBoxes& operator=(const ChangeBoxes&) = delete;

  void show(const std::vector<changes::Change>& changes);  // renders
  void select(int index);                                  // -1: none; renders
  void clear();
  std::size_t boxCount() const { return boxes_; }  // drawn boxes (a moved change has two)
  static QColor colourOf(changes::ChangeClass c);

 private:
  struct Vtk;
  ViewOverlay overlay_;
  std::unique_ptr<Vtk> vtk_;
  std::vector<changes::Change> changes_;
  std::size_t boxes_ = 0;
};

}  // namespace traverse::gui
