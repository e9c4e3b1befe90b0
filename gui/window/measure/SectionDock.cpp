#include "SectionDock.hpp"

#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QLabel>
#include <QLocale>
#include <QMessageBox>
#include <QPushButton>
#include <QVBoxLayout>

#include "SectionView.hpp"
#include "measure/SectionExport.hpp"

namespace traverse::gui {

SectionDock::SectionDock(QWidget* parent)
    : QDockWidget(tr("Section"), parent),
      view_(new SectionView(this)),
      summary_(new QLabel(this)),
      status_(new QLabel(this)),
      export_(new QPushButton(tr("&Export..."), this)) {
  setObjectName(QStringLiteral("SectionDock"));
  auto* body = new QWidget(this);
  auto* layout = new QVBoxLayout(body);
  layout->setContentsMargins(2, 2, 2, 2);
  auto* top = new QHBoxLayout;
  summary_->setWordWrap(true);
  top->addWidget(summary_, 1);
  top->addWidget(export_);
  layout->addLayout(top);
  layout->addWidget(view_, 1);
  status_->setWordWrap(true);
  layout->addWidget(status_);
  setWidget(body);
  export_->setEnabled(false);
  connect(export_, &QPushButton::clicked, this, &SectionDock::showExportDialog);
  connect(view_, &SectionView::message, status_, &QLabel::setText);
  connect(view_, &SectionView::wallDistanceMeasured, this, [this](const measure::WallDistance& d) {
    status_->setText(tr("Wall to wall: %1 m (walls %2° apart)")
                         .arg(d.distance, 0, 'f', 3)
                         .arg(d.angleDeg, 0, 'f', 1));
  });
  summary_->setText(tr("No section yet."));
}

void SectionDock::setSection(std::shared_ptr<const measure::Section> section,
                             std::vector<measure::WallLine> walls) {
  const auto& s = *section;
  const QString what =
      s.kind == measure::SectionKind::Horizontal
          ? tr("Horizontal section at z = %1 ± %2 m").arg(s.z, 0, 'f', 2).arg(s.dz, 0, 'f', 2)
          : tr("Vertical section along %1 m (± %2 m)")
                .arg(measure::polylineLength2d(s.polyline), 0, 'f', 2)
                .arg(s.halfWidth, 0, 'f', 2);
  summary_->setText(tr("%1: %2 points, %3 wall lines")
                        .arg(what)
                        .arg(QLocale().toString(qulonglong(s.size())))
                        .arg(walls.size()));
  status_->setText(tr("Click two wall lines to measure the distance between them."));
  export_->setEnabled(true);
  view_->setSection(std::move(section), std::move(walls));
}

QString SectionDock::summary() const { return summary_->text(); }

Result<measure::DrawingSummary> SectionDock::exportTo(const QString& path) {
  if (view_->section() == nullptr) return Error::invalid("there is no section to export");
  measure::DrawingOptions options;
  options.cell = 0.005;  // one point per 5 mm square keeps a dense slice a usable drawing
  auto written =
      measure::writeSection(path.toStdString(), *view_->section(), view_->walls(), options);
  if (written) {
    emit exported(
        path, QStringLiteral("section-") + QFileInfo(path).suffix().toLower());
  }
  return written;
}

void SectionDock::showExportDialog() {
  const QString path = QFileDialog::getSaveFileName(
      this, tr("Export section"), QStringLiteral("section.dxf"),
      tr("DXF drawing (*.dxf);;SVG drawing (*.svg);;PLY points (*.ply)"));
  if (path.isEmpty()) return;
  const auto written = exportTo(path);
  if (!written) {
    QMessageBox::warning(this, tr("Export section"),
                         QString::fromStdString(written.error().message));
    return;
  }
  status_->setText(tr("Exported %1: %2 points, %3 walls")
                       .arg(QFileInfo(path).fileName())
                       .arg(written->points)
                       .arg(written->walls));
}

}  // namespace traverse::gui
