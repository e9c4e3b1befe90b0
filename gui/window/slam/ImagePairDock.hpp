#pragma once
// The image pair of the selected pose (seed 000 Figure 5): the front and back webcam frames
// the SLAM run chose for the keyframe (the least blurred among its candidates), each with its
// focus score and how many frames it was chosen among. A pose without images says so.
// Threading: UI thread only (the JPEGs are small webcam frames, read when a pose is shown).
#include <QDockWidget>
#include <QImage>

#include "SlamResult.hpp"

class QLabel;

namespace traverse::gui {

class ImagePairDock : public QDockWidget {
  Q_OBJECT

 public:
  explicit ImagePairDock(QWidget* parent = nullptr);

  // `start` is the ROS time stamps are shown from. Null `node`: nothing selected.
  void showPose(const PoseNode* node, double start);

  int shownImageCount() const;           // frames read and shown (0..2)
  QImage shownImage(int slot) const;     // 0 front, 1 back; null when none
  QString captionText(int slot) const;
  QString messageText() const;           // "no images for this pose", ...

 protected:
  void resizeEvent(QResizeEvent* event) override;

 private:
  struct Slot {
    QLabel* picture = nullptr;
    QLabel* caption = nullptr;
    QImage image;
  };
  void fill(Slot& slot, const PoseImage* image, double start);
  void rescale();

  QLabel* message_;
  Slot slots_[2];
};

}  // namespace traverse::gui
