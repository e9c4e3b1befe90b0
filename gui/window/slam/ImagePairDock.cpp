#include "ImagePairDock.hpp"

#include <QFileInfo>
#include <QImageReader>
#include <QLabel>
#include <QPixmap>
#include <QVBoxLayout>

namespace traverse::gui {

ImagePairDock::ImagePairDock(QWidget* parent) : QDockWidget(tr("Image Pair"), parent) {
  setObjectName(QStringLiteral("imagePairDock"));
  auto* body = new QWidget(this);
  auto* layout = new QVBoxLayout(body);
  layout->setContentsMargins(4, 4, 4, 4);
  message_ = new QLabel(tr("Select a pose in the composition tree"), body);
  message_->setWordWrap(true);
  layout->addWidget(message_);
  for (Slot& slot : slots_) {
    slot.picture = new QLabel(body);
    slot.picture->setAlignment(Qt::AlignCenter);
    slot.picture->setMinimumSize(160, 90);
    slot.picture->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Ignored);
    slot.caption = new QLabel(body);
    slot.caption->setWordWrap(true);
    layout->addWidget(slot.picture, 1);
    layout->addWidget(slot.caption);
    slot.picture->hide();
    slot.caption->hide();
  }
  layout->addStretch(0);
  setWidget(body);
}

void ImagePairDock::showPose(const PoseNode* node, double start) {
  const PoseImage* front = nullptr;
  const PoseImage* back = nullptr;
  if (node != nullptr) {
    for (const PoseImage& image : node->images) {
      if (image.camera == QLatin1String("back")) {
        back = &image;
      } else if (front == nullptr) {
        front = &image;
      }
    }
  }
  fill(slots_[0], front, start);
  fill(slots_[1], back, start);
  if (node == nullptr) {
    message_->setText(tr("Select a pose in the composition tree"));
  } else if (front == nullptr && back == nullptr) {
    message_->setText(tr("Pose %1: no images for this pose").arg(node->id));
  } else {
    message_->setText(tr("<b>Pose %1</b> at %2 s").arg(node->id).arg(node->time - start, 0, 'f', 2));
  }
  rescale();
}

void ImagePairDock::fill(Slot& slot, const PoseImage* image, double start) {
  slot.image = QImage();
  slot.picture->setVisible(image != nullptr);
  slot.caption->setVisible(image != nullptr);
  if (image == nullptr) return;
  QString problem;
  if (image->file.isEmpty()) {
    problem = tr("(the frame was scored but not saved)");
  } else {
    QImageReader reader(image->file);
    slot.image = reader.read();
    if (slot.image.isNull()) {
      problem = tr("%1 could not be read (%2)")
                    .arg(QFileInfo(image->file).fileName(), reader.errorString());
    }
  }
  slot.picture->setText(problem);
  const QString among = image->candidates == 1
                           ? tr("the only frame")
                           : tr("sharpest of %1 frames").arg(image->candidates);
  slot.caption->setText(tr("%1 at %2 s — focus %3, %4")
                            .arg(image->camera)
                            .arg(image->stamp - start, 0, 'f', 2)
                            .arg(image->score, 0, 'f', 1)
                            .arg(among));
}

void ImagePairDock::rescale() {
  for (Slot& slot : slots_) {
    if (slot.image.isNull()) continue;  // fill() left the reason as text
    const QSize box = slot.picture->size().expandedTo(QSize(160, 90));
    slot.picture->setPixmap(QPixmap::fromImage(
        slot.image.scaled(box, Qt::KeepAspectRatio, Qt::SmoothTransformation)));
  }
}

void ImagePairDock::resizeEvent(QResizeEvent* event) {
  QDockWidget::resizeEvent(event);
  rescale();
}

int ImagePairDock::shownImageCount() const {
  int shown = 0;
  for (const Slot& slot : slots_) shown += slot.image.isNull() ? 0 : 1;
  return shown;
}

QImage ImagePairDock::shownImage(int slot) const {
  return slot == 0 || slot == 1 ? slots_[slot].image : QImage();
}

QString ImagePairDock::captionText(int slot) const {
  return slot == 0 || slot == 1 ? slots_[slot].caption->text() : QString();
}

QString ImagePairDock::messageText() const { return message_->text(); }

}  // namespace traverse::gui
