#pragma once
// The Section dock: the SectionView of the current section, a line saying what it is (kind,
// height or line, point and wall counts) and Export (SVG, DXF or PLY by the file's
// extension, engine/measure SectionExport). Threading: UI thread only.
#include <QDockWidget>
#include <memory>
#include <vector>

#include "core/Result.hpp"
#include "measure/Section.hpp"
#include "measure/SectionExport.hpp"
#include "measure/WallLines.hpp"

class QLabel;
class QPushButton;

namespace traverse::gui {

class SectionView;

class SectionDock : public QDockWidget {
  Q_OBJECT

 public:
  explicit SectionDock(QWidget* parent = nullptr);

  SectionView* view() const { return view_; }
  void setSection(std::shared_ptr<const measure::Section> section,
                  std::vector<measure::WallLine> walls);
  QString summary() const;  // the dock's description line

  // Writes the section to `path` (.svg, .dxf, .ply); SVG and DXF include the wall lines.
  // Emits exported() on success.
  Result<measure::DrawingSummary> exportTo(const QString& path);
  void showExportDialog();

 signals:
  void exported(const QString& path, const QString& kind);  // kind "section-dxf" etc.

 private:
  SectionView* view_;
  QLabel* summary_;
  QLabel* status_;
  QPushButton* export_;
};

}  // namespace traverse::gui
