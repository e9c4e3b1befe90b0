#include "JobControls.hpp"

#include <QGridLayout>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>

#include "BackgroundJob.hpp"

namespace traverse::gui {

JobControls::JobControls(const QString& startText, BackgroundJob* job, QWidget* parent)
    : QWidget(parent),
      start_(new QPushButton(startText, this)),
      cancel_(new QPushButton(tr("&Cancel"), this)),
      bar_(new QProgressBar(this)),
      status_(new QLabel(this)) {
  auto* layout = new QGridLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(start_, 0, 0);
  layout->addWidget(bar_, 0, 1);
  layout->addWidget(cancel_, 0, 2);
  layout->addWidget(status_, 1, 0, 1, 3);
  bar_->setRange(0, 1000);
  bar_->setTextVisible(false);
  status_->setWordWrap(true);
  // Two lines always: a wrapped label in a grid otherwise gets the height of one.
  status_->setMinimumHeight(2 * status_->fontMetrics().lineSpacing() + 4);
  status_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  setRunning(false);
  connect(start_, &QPushButton::clicked, this, &JobControls::startClicked);
  connect(cancel_, &QPushButton::clicked, job, &BackgroundJob::cancel);
  connect(job, &BackgroundJob::progressed, this, [this](double fraction, const QString& stage) {
    bar_->setValue(static_cast<int>(fraction * 1000));
    if (!stage.isEmpty()) status_->setText(stage);
  });
}

void JobControls::setStatus(const QString& text) {
  status_->setText(text);
}

void JobControls::setRunning(bool running) {
  start_->setEnabled(!running);
  cancel_->setEnabled(running);
  bar_->setValue(0);
  bar_->setVisible(running);
}

}  // namespace traverse::gui
