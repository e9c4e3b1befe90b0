#include "CompareDock.hpp"

#include <QCheckBox>
#include <QComboBox>
#include <QFormLayout>
#include <QLabel>
#include <QLocale>
#include <QPushButton>
#include <QVBoxLayout>
#include <cmath>

#include "HistogramChart.hpp"
#include "window/JobControls.hpp"
#include "window/LayerChooser.hpp"

namespace traverse::gui {
QString distanceText(double metres) {
  if (std::abs(metres) < 1.0) return QString::number(metres * 1000, 'f', 1) + QStringLiteral(" mm");
  return QString::number(metres, 'f', 3) + QStringLiteral(" m");
}

namespace {

QString count(std::size_t n) {
  return QLocale().toString(static_cast<qulonglong>(n));
}

QLabel* textLabel(QWidget* parent, const QString& name) {
  auto* label = new QLabel(parent);
  label->setObjectName(name);
  label->setWordWrap(true);
  label->setTextInteractionFlags(Qt::TextSelectableByMouse);
  return label;
}

}  // namespace

CompareDock::CompareDock(CloudView* view, BackgroundJob* job, QWidget* parent)
    : QDockWidget(tr("Compare"), parent),
      view_(view),
      reference_(new QComboBox(this)),
      compared_(new QComboBox(this)),
      register_(new QCheckBox(tr("&Register B onto A first (coarse + ICP)"), this)),
      model_(new QComboBox(this)),
      controls_(new JobControls(tr("C&ompare"), job, this)),
      registration_(textLabel(this, QStringLiteral("compareRegistration"))),
      histogram_(new HistogramChart(this)),
      stats_(textLabel(this, QStringLiteral("compareStats"))),
      save_(new QPushButton(tr("&Save stats.json…"), this)) {
  setObjectName(QStringLiteral("compareDock"));
  for (auto m : {compare::DistanceModel::Nearest, compare::DistanceModel::Plane,
                 compare::DistanceModel::Quadric}) {
    model_->addItem(QString::fromLatin1(compare::distanceModelName(m)), static_cast<int>(m));
  }
  auto* body = new QWidget(this);
  auto* layout = new QVBoxLayout(body);
  auto* form = new QFormLayout;
  form->addRow(tr("&Reference A:"), reference_);
  form->addRow(tr("Com&pared B:"), compared_);
  form->addRow(QString(), register_);
  form->addRow(tr("Distance &model:"), model_);
  layout->addLayout(form);
  layout->addWidget(controls_);
  layout->addWidget(registration_);
  layout->addWidget(histogram_, 1);
  layout->addWidget(stats_);
  layout->addWidget(save_);
  layout->addStretch();
  save_->setEnabled(false);
  setWidget(body);
  connect(controls_, &JobControls::startClicked, this, &CompareDock::compareRequested);
  connect(save_, &QPushButton::clicked, this, &CompareDock::saveRequested);
}

void CompareDock::refreshLayers() {
  fillLayerChooser(reference_, *view_);
  const bool fresh = compared_->count() == 0;
  fillLayerChooser(compared_, *view_);
  // A first look compares the second layer with the first.
  if (fresh && compared_->count() > 1) compared_->setCurrentIndex(1);
}

int CompareDock::referenceLayer() const {
  return chosenLayer(reference_);
}
int CompareDock::comparedLayer() const {
  return chosenLayer(compared_);
}
bool CompareDock::registerFirst() const {
  return register_->isChecked();
}

compare::DistanceModel CompareDock::model() const {
  return static_cast<compare::DistanceModel>(model_->currentData().toInt());
}

void CompareDock::showResult(const std::optional<compare::Registration>& r,
                             const compare::DistanceStats& s, std::size_t beyond) {
  if (r) {
    const Eigen::Vector3d t = r->T_a_b.translation();
    const Eigen::AngleAxisd turn(r->T_a_b.linear());
    registration_->setText(
        tr("Registration: RMSE %1, overlap %2 %, %3 ICP iterations%4\n"
           "B → A: translation (%5, %6, %7) m, rotation %8° about (%9, %10, %11)")
            .arg(distanceText(r->rmse))
            .arg(r->overlap * 100, 0, 'f', 1)
            .arg(r->iterations)
            .arg(r->converged ? QString() : tr(" (not converged)"))
            .arg(t.x(), 0, 'f', 4)
            .arg(t.y(), 0, 'f', 4)
            .arg(t.z(), 0, 'f', 4)
            .arg(turn.angle() * 180 / M_PI, 0, 'f', 3)
            .arg(turn.axis().x(), 0, 'f', 2)
            .arg(turn.axis().y(), 0, 'f', 2)
            .arg(turn.axis().z(), 0, 'f', 2));
  } else {
    registration_->setText(tr("No registration: B as it lies."));
  }
  histogram_->setStats(s);
  stats_->setText(
      tr("%1 points of B (%2 beyond reach of A)\nmean %3, std %4, median %5, rms %6\n"
         "min %7, max %8\nmost populated < %9 (%10 points), greatest < %11 (%12 points)")
          .arg(count(s.count), count(beyond), distanceText(s.mean), distanceText(s.std),
               distanceText(s.median), distanceText(s.rms), distanceText(s.min),
               distanceText(s.max), distanceText(s.mostPopulated.distance))
          .arg(count(s.mostPopulated.count), distanceText(s.greatest.distance),
               count(s.greatest.count)));
  save_->setEnabled(true);
}

void CompareDock::clearResult() {
  registration_->clear();
  histogram_->clear();
  stats_->clear();
  save_->setEnabled(false);
}

}  // namespace traverse::gui
