#include "SlamDialog.hpp"

#include <QCheckBox>
#include <QDir>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFontDatabase>
#include <QGridLayout>
#include <QKeySequence>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QPlainTextEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QRegularExpression>
#include <QShortcut>
#include <QTextBrowser>
#include <QTimer>
#include <QVBoxLayout>
#include <QtConcurrent/QtConcurrentRun>
#include <algorithm>

#include "SlamReportText.hpp"
#include "SlamRunner.hpp"
#include "io/bag/BagInfoFormat.hpp"
#include "io/bag/BagReader.hpp"
#include "io/recording/Recording.hpp"
#include "io/recording/RecordingInfoFormat.hpp"
#include "io/rosbag2/Rosbag2Info.hpp"
#include "sensors/PcapInfo.hpp"

namespace traverse::gui {

struct SlamDialog::BagSummary {
  QString text;
  double duration = 0.0;
};

namespace {

constexpr int kSteps = 1000;

QString clockText(qint64 ms) {
  const qint64 s = (ms + 500) / 1000;
  return QStringLiteral("%1:%2").arg(s / 60).arg(s % 60, 2, 10, QLatin1Char('0'));
}

QString intervalText(const slam::SlamInterval& i) {
  return SlamDialog::tr("%1 s to %2 s").arg(i.from, 0, 'f', 1).arg(i.to, 0, 'f', 1);
}

template <class W>
W* named(W* widget, const char* name) {
  widget->setObjectName(QLatin1String(name));
  return widget;
}

}  // namespace

SlamDialog::SlamDialog(QWidget* parent)
    : QDialog(parent), ticker_(new QTimer(this)), runner_(new SlamRunner(this)) {
  setWindowTitle(tr("SLAM Post-Process"));
  setObjectName(QStringLiteral("slamDialog"));
  auto* layout = new QVBoxLayout(this);
  buildForm();
  buildProgress();
  ticker_->setInterval(250);
  connect(ticker_, &QTimer::timeout, this, &SlamDialog::updateTimes);
  connect(&summaryWatcher_, &QFutureWatcher<SummaryOutcome>::finished, this,
          &SlamDialog::onSummary);
  connect(runner_, &SlamRunner::progressed, this, [this](double fraction, const QString& stage) {
    bar_->setValue(static_cast<int>(fraction * kSteps));
    stage_->setText(stage);
  });
  connect(runner_, &SlamRunner::succeeded, this, &SlamDialog::onSucceeded);
  connect(runner_, &SlamRunner::failed, this, [this](const QString& message) {
    setRunning(false);
    showError(message);
  });
  connect(runner_, &SlamRunner::cancelled, this, [this] {
    setRunning(false);
    showError(tr("The SLAM run was cancelled; nothing was written."));
  });
  Q_UNUSED(layout);
  setRunning(false);
  resize(760, 720);
}

SlamDialog::~SlamDialog() { summaryWatcher_.waitForFinished(); }

void SlamDialog::buildForm() {
  auto* grid = new QGridLayout;
  processName_ = named(new QLineEdit(this), "processName");
  bagSummary_ = named(new QPlainTextEdit(this), "bagSummary");
  bagSummary_->setReadOnly(true);
  bagSummary_->setLineWrapMode(QPlainTextEdit::NoWrap);  // laid out as `rosbag info` prints
  bagSummary_->setPlaceholderText(tr("No recording loaded"));
  bagSummary_->setFont(QFontDatabase::systemFont(QFontDatabase::FixedFont));
  loadBag_ = named(new QPushButton(tr("Load file from Backpack"), this), "loadBag");
  rigFile_ = named(new QLineEdit(this), "rigFile");
  rigFile_->setPlaceholderText(
      tr("rover-2d only; empty: the bag's /tf_static or rig.json beside it"));
  rigFile_->setToolTip(tr("A Traverse rig file (docs/rig.md) with the rover's scanner extrinsics; "
                          "it overrides the recording's own. Other profiles ignore it."));
  chooseRig_ = named(new QPushButton(tr("Choose Rig…"), this), "chooseRig");
  seconds_ = named(new QLineEdit(this), "secondsFromInit");
  seconds_->setPlaceholderText(tr("FROM:TO, e.g. 12.5:40 (or FROM to the end)"));
  addInterval_ = named(new QPushButton(tr("Add Interval"), this), "addInterval");
  intervalList_ = named(new QListWidget(this), "intervalList");
  intervalList_->setSelectionMode(QAbstractItemView::ExtendedSelection);
  intervalList_->setMaximumHeight(110);
  removeInterval_ = named(new QPushButton(tr("Remove"), this), "removeInterval");
  skipFirst_ = named(new QCheckBox(tr("Skip First Interval"), this), "skipFirst");
  fixedInterval_ = named(new QDoubleSpinBox(this), "fixedInterval");
  fixedInterval_->setRange(0.0, 36000.0);
  fixedInterval_->setDecimals(1);
  fixedInterval_->setSuffix(tr(" s"));
  useFixed_ = named(new QCheckBox(tr("USE"), this), "useFixed");
  lossDetection_ = named(new QCheckBox(tr("Automatic Lost Detection"), this), "lossDetection");
  processButton_ = named(new QPushButton(tr("Process"), this), "process");
  processButton_->setDefault(true);

  grid->addWidget(new QLabel(tr("Process Name"), this), 0, 0);
  grid->addWidget(processName_, 0, 1);
  grid->addWidget(new QLabel(tr("BackPack File"), this), 1, 0, Qt::AlignTop);
  grid->addWidget(bagSummary_, 1, 1);
  grid->addWidget(loadBag_, 1, 2, Qt::AlignTop);
  grid->addWidget(new QLabel(tr("Rig File"), this), 2, 0);
  grid->addWidget(rigFile_, 2, 1);
  grid->addWidget(chooseRig_, 2, 2);
  grid->addWidget(new QLabel(tr("Seconds from Init"), this), 3, 0);
  grid->addWidget(seconds_, 3, 1);
  grid->addWidget(addInterval_, 3, 2);
  grid->addWidget(new QLabel(tr("List Intervals"), this), 4, 0, Qt::AlignTop);
  grid->addWidget(intervalList_, 4, 1);
  auto* listButtons = new QVBoxLayout;
  listButtons->addWidget(skipFirst_);
  listButtons->addWidget(removeInterval_);
  listButtons->addStretch(1);
  grid->addLayout(listButtons, 4, 2);
  grid->addWidget(new QLabel(tr("Time Fixed Interval"), this), 5, 0);
  grid->addWidget(fixedInterval_, 5, 1);
  grid->addWidget(useFixed_, 5, 2);
  grid->addWidget(lossDetection_, 6, 1);
  grid->addWidget(processButton_, 7, 1);
  grid->setColumnStretch(1, 1);
  static_cast<QVBoxLayout*>(layout())->addLayout(grid);

  connect(loadBag_, &QPushButton::clicked, this, &SlamDialog::chooseBag);
  connect(chooseRig_, &QPushButton::clicked, this, &SlamDialog::chooseRig);
  connect(addInterval_, &QPushButton::clicked, this, &SlamDialog::addInterval);
  connect(seconds_, &QLineEdit::returnPressed, this, &SlamDialog::addInterval);
  connect(removeInterval_, &QPushButton::clicked, this, &SlamDialog::removeIntervals);
  auto* del = new QShortcut(QKeySequence::Delete, intervalList_);
  del->setContext(Qt::WidgetShortcut);
  connect(del, &QShortcut::activated, this, &SlamDialog::removeIntervals);
  connect(useFixed_, &QCheckBox::toggled, fixedInterval_, &QWidget::setEnabled);
  fixedInterval_->setEnabled(false);
  connect(processButton_, &QPushButton::clicked, this, &SlamDialog::process);
}

void SlamDialog::buildProgress() {
  error_ = named(new QLabel(this), "error");
  error_->setWordWrap(true);
  error_->setStyleSheet(QStringLiteral("color: #d04040;"));
  error_->hide();
  bar_ = named(new QProgressBar(this), "progress");
  bar_->setRange(0, kSteps);
  stage_ = named(new QLabel(this), "stage");
  times_ = named(new QLabel(this), "times");
  cancel_ = named(new QPushButton(tr("Cancel"), this), "cancel");
  report_ = named(new QTextBrowser(this), "report");
  report_->setPlaceholderText(tr("The run report appears here when the SLAM has finished."));
  auto* row = new QGridLayout;
  row->addWidget(bar_, 0, 0, 1, 2);
  row->addWidget(cancel_, 0, 2);
  row->addWidget(stage_, 1, 0);
  row->addWidget(times_, 1, 1, Qt::AlignRight);
  row->setColumnStretch(0, 1);
  auto* main = static_cast<QVBoxLayout*>(layout());
  main->addWidget(error_);
  main->addLayout(row);
  main->addWidget(report_, 1);
  connect(cancel_, &QPushButton::clicked, runner_, &SlamRunner::cancel);
}

void SlamDialog::chooseBag() {
  const QString path = QFileDialog::getOpenFileName(
      this, tr("Load file from Backpack"), QFileInfo(bagPath_).absolutePath(),
      tr("Recordings (*.bag *.mcap *.db3 *.pcap metadata.yaml);;ROS 1 bags (*.bag);;"
         "ROS 2 bags (metadata.yaml *.db3 *.mcap);;VeloView captures (*.pcap);;All files (*)"));
  if (!path.isEmpty()) setBagFile(path);
}

void SlamDialog::chooseRig() {
  const QString start = rigFile_->text().isEmpty() ? QFileInfo(bagPath_).absolutePath()
                                                   : QFileInfo(rigFile_->text()).absolutePath();
  const QString path = QFileDialog::getOpenFileName(this, tr("Choose Rig File"), start,
                                                    tr("Rig files (*.json);;All files (*)"));
  if (!path.isEmpty()) rigFile_->setText(path);
}

void SlamDialog::setBagFile(const QString& path) {
  summaryWatcher_.waitForFinished();
  bagPath_ = QFileInfo(path).absoluteFilePath();
  bagDuration_ = 0.0;
  bagSummary_->setPlainText(tr("Reading %1 …").arg(QFileInfo(path).fileName()));
  loadBag_->setEnabled(false);
  const std::string file = bagPath_.toStdString();
  summaryWatcher_.setFuture(QtConcurrent::run([file]() -> SummaryOutcome {
    // The summary as `traverse info` prints it, for each kind the SLAM reads.
    auto recording = Recording::open(file);
    if (!recording) return std::make_shared<Result<BagSummary>>(recording.error());
    const Recording& r = **recording;
    Result<std::string> text = std::string();
    switch (r.info().kind) {
      case RecordingKind::RosBag1: text = formatBagInfo(r.rosBag1()->info()); break;
      case RecordingKind::Rosbag2Sqlite: text = describeRosbag2(file); break;
      case RecordingKind::Rosbag2Mcap:
      case RecordingKind::Mcap: text = describeMcap(file); break;
      case RecordingKind::Pcap: text = describePcap(file); break;
    }
    if (!text) return std::make_shared<Result<BagSummary>>(text.error());
    BagSummary summary{QString::fromStdString(*text), r.info().duration()};
    return std::make_shared<Result<BagSummary>>(summary);
  }));
}

void SlamDialog::onSummary() {
  const SummaryOutcome outcome = summaryWatcher_.result();
  loadBag_->setEnabled(!runner_->busy());
  if (!outcome->ok()) {
    bagSummary_->setPlainText(QString::fromStdString(outcome->error().message));
    bagPath_.clear();
    showError(QString::fromStdString(outcome->error().message));
    emit bagLoaded(false);
    return;
  }
  bagSummary_->setPlainText(outcome->value().text);
  bagDuration_ = outcome->value().duration;
  if (processName_->text().isEmpty()) processName_->setText(QFileInfo(bagPath_).baseName());
  showError({});
  emit bagLoaded(true);
}

bool SlamDialog::addInterval() {
  const QString text = seconds_->text().trimmed();
  Result<slam::SlamInterval> interval = slam::parseInterval(text.toStdString());
  bool isNumber = false;
  const double from = text.toDouble(&isNumber);
  if (!text.contains(QLatin1Char(':')) && isNumber && from >= 0 && bagDuration_ > from) {
    interval = slam::SlamInterval{from, bagDuration_};  // FROM alone: to the end
  }
  if (!interval) {
    showError(QString::fromStdString(interval.error().message));
    return false;
  }
  if (bagDuration_ > 0 && interval->from >= bagDuration_) {
    showError(tr("The interval %1 starts after the recording ends at %2 s.")
                  .arg(text).arg(bagDuration_, 0, 'f', 1));
    return false;
  }
  slam::SlamConfig check;
  check.intervals = intervals_;
  check.intervals.push_back(*interval);
  std::sort(check.intervals.begin(), check.intervals.end(),
            [](const auto& a, const auto& b) { return a.from < b.from; });
  if (const Status valid = check.validate(); !valid) {
    showError(QString::fromStdString(valid.error().message));
    return false;
  }
  intervals_ = check.intervals;
  showIntervals();
  seconds_->clear();
  showError({});
  return true;
}

void SlamDialog::removeIntervals() {
  std::vector<slam::SlamInterval> kept;
  for (int row = 0; row < intervalList_->count(); ++row) {
    if (!intervalList_->item(row)->isSelected()) kept.push_back(intervals_[row]);
  }
  intervals_ = kept;
  showIntervals();
}

void SlamDialog::showIntervals() {
  intervalList_->clear();
  for (const slam::SlamInterval& i : intervals_) intervalList_->addItem(intervalText(i));
}

QString SlamDialog::outputFolder() const {
  if (bagPath_.isEmpty()) return {};
  const QFileInfo bag(bagPath_);
  QString name = processName_->text().trimmed();
  name.replace(QRegularExpression(QStringLiteral("[^A-Za-z0-9._-]+")), QStringLiteral("_"));
  if (name.isEmpty()) name = QStringLiteral("slam");
  return QDir(bag.absolutePath()).filePath(bag.completeBaseName() + QLatin1Char('_') + name);
}

Result<slam::SlamConfig> SlamDialog::config() const {
  if (bagPath_.isEmpty() || bagDuration_ <= 0.0) {
    return Error::invalid("Load the BackPack file (a ROS bag) before processing.");
  }
  slam::SlamConfig c;
  c.processName = processName_->text().trimmed().toStdString();
  c.bagPath = bagPath_.toStdString();
  c.rigPath = rigFile_->text().trimmed().toStdString();
  c.intervals = intervals_;
  c.skipFirstInterval = skipFirst_->isChecked();
  c.fixedInterval = useFixed_->isChecked() ? fixedInterval_->value() : 0.0;
  c.lossDetection = lossDetection_->isChecked();
  if (useFixed_->isChecked() && c.fixedInterval <= 0.0) {
    return Error::invalid("Time Fixed Interval must be more than 0 s when USE is ticked.");
  }
  TRAVERSE_TRY(c.validate());
  return c;
}

void SlamDialog::process() {
  if (runner_->busy()) return;
  const auto c = config();
  if (!c) {
    showError(QString::fromStdString(c.error().message));
    return;
  }
  showError({});
  report_->clear();
  bar_->setValue(0);
  if (runner_->start(*c, outputFolder())) setRunning(true);
}

void SlamDialog::setRunning(bool running) {
  for (QWidget* w : std::initializer_list<QWidget*>{
           processName_, loadBag_, rigFile_, chooseRig_, seconds_, addInterval_, intervalList_,
           removeInterval_, skipFirst_, useFixed_, lossDetection_, processButton_}) {
    w->setEnabled(!running);
  }
  fixedInterval_->setEnabled(!running && useFixed_->isChecked());
  cancel_->setEnabled(running);
  if (running) {
    ticker_->start();
  } else {
    ticker_->stop();
  }
  updateTimes();
}

void SlamDialog::updateTimes() {
  if (!runner_->busy()) {
    times_->setText(runner_->elapsedMs() > 0
                        ? tr("took %1").arg(clockText(runner_->elapsedMs()))
                        : QString());
    return;
  }
  const auto remaining = runner_->remainingMs();
  times_->setText(tr("elapsed %1 · remaining %2")
                      .arg(clockText(runner_->elapsedMs()),
                           remaining ? clockText(*remaining) : tr("…")));
}

void SlamDialog::onSucceeded(const QString& outDir, const slam::SlamReport& report) {
  setRunning(false);
  bar_->setValue(kSteps);
  stage_->setText(tr("done"));
  report_->setHtml(slamReportHtml(report, outDir));
  emit resultReady(outDir);
}

void SlamDialog::showError(const QString& message) {
  error_->setText(message);
  error_->setVisible(!message.isEmpty());
}

QString SlamDialog::errorText() const { return error_->text(); }
QString SlamDialog::reportText() const { return report_->toPlainText(); }

void SlamDialog::reject() {
  runner_->cancel();
  QDialog::reject();
}

}  // namespace traverse::gui
