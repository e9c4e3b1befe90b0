#pragma once
// Actors drawn over the CloudView's layers in its main renderer (highlights, outlines, boxes):
// shown and hidden one by one, all taken out when the overlay goes. The view is held weakly:
// it may go first, and while it is destroyed its QPointer may still be set when its renderer
// is already gone, so the renderer is held by a VTK weak pointer as well.
// Threading: UI thread only. No VTK header here: the tests include the features' headers.
#include <memory>

class vtkActor;

namespace traverse::gui {

class CloudView;

class ViewOverlay {
 public:
  explicit ViewOverlay(CloudView* view);
  ~ViewOverlay();  // the actors shown taken out of the renderer, if it still exists
  ViewOverlay(const ViewOverlay&) = delete;
  ViewOverlay& operator=(const ViewOverlay&) = delete;

  // The view while it and its renderer exist; null after.
  CloudView* view() const;
  void show(vtkActor* actor);  // added to the renderer (once); held while shown
  void hide(vtkActor* actor);
  void hideAll();

 private:
  struct Held;
  std::unique_ptr<Held> held_;
};

// The colour selected points are highlighted in (RGB 0..1).
inline constexpr double kHighlightColour[3] = {1.0, 0.85, 0.1};

}  // namespace traverse::gui
