#include "SectionRunner.hpp"

#include <QProgressDialog>
#include <algorithm>

#include "window/BackgroundJob.hpp"

namespace traverse::gui {
namespace {

constexpr int kSteps = 1000;

Status runJob(const SectionRunner::Job& job, const Progress& progress, SectionOutcome& out) {
  auto section = job(progress.child(0.0, 0.7));
  if (!section) return section.error();
  if (progress.cancelled()) return Error::cancelled();
  if (section->size() == 0) {
    return Error::invalid("the section holds no points: try another height or line");
  }
  progress.report(0.7, "fitting wall lines");
  auto walls = measure::extractWallLines(section->points);
  if (!walls) return walls.error();
  if (progress.cancelled()) return Error::cancelled();
  progress.report(1.0, "done");
  out = {std::make_shared<const measure::Section>(std::move(*section)), std::move(*walls)};
  return {};
}

}  // namespace

SectionRunner::SectionRunner(QWidget* dialogParent)
    : dialogParent_(dialogParent), job_(new BackgroundJob(this)) {
  connect(job_, &BackgroundJob::finished, this, &SectionRunner::done);
  connect(job_, &BackgroundJob::progressed, this, [this](double fraction, const QString& stage) {
    if (dialog_ == nullptr || dialog_->wasCanceled()) return;
    dialog_->setValue(std::min(static_cast<int>(fraction * kSteps), kSteps - 1));
    if (!stage.isEmpty() && stage != QLatin1String("section")) dialog_->setLabelText(stage);
  });
}

SectionRunner::~SectionRunner() = default;  // the job (a child) cancels and waits

bool SectionRunner::busy() const { return job_->busy(); }

bool SectionRunner::start(const QString& label, Job job) {
  if (job_->busy()) return false;
  if (dialog_ == nullptr) {
    dialog_ = new QProgressDialog(dialogParent_);
    dialog_->setObjectName(QStringLiteral("sectionProgress"));
    dialog_->setWindowTitle(tr("Section"));
    dialog_->setRange(0, kSteps);
    dialog_->setMinimumDuration(300);
    dialog_->setAutoReset(false);
    dialog_->setAutoClose(false);
    connect(dialog_, &QProgressDialog::canceled, this, &SectionRunner::cancel);
  }
  dialog_->reset();
  dialog_->setLabelText(label);
  dialog_->setValue(0);
  outcome_ = std::make_shared<SectionOutcome>();
  job_->start([job = std::move(job), out = outcome_](const Progress& progress) {
    return runJob(job, progress, *out);
  });
  return true;
}

void SectionRunner::cancel() { job_->cancel(); }

void SectionRunner::cancelAndWait() {
  if (!job_->busy()) return;
  job_->cancelAndWait();
  dialog_->reset();
  dialog_->hide();
}

void SectionRunner::done(const Status& status) {
  dialog_->reset();
  dialog_->hide();
  const auto outcome = std::move(outcome_);
  if (!status.ok() && status.error().kind == ErrorKind::Cancelled) {
    emit cancelled();
  } else if (!status.ok()) {
    emit failed(QString::fromStdString(status.error().message));
  } else {
    emit finished(*outcome);
  }
}

}  // namespace traverse::gui
