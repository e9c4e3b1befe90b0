#pragma once
// Section > New Section...: horizontal at a height (default z = 1.5 +- 0.1 m, seed 000) or
// vertical along a line the user then draws on the cloud with two picks.
// Threading: UI thread only.
#include <QDialog>

class QDoubleSpinBox;
class QRadioButton;

namespace traverse::gui {

class SectionDialog : public QDialog {
  Q_OBJECT

 public:
  explicit SectionDialog(QWidget* parent = nullptr);

  bool vertical() const;
  double z() const;          // [m] world height of a horizontal section
  double halfWidth() const;  // [m] half thickness (horizontal dz, vertical half width)

  void setVertical(bool vertical);
  void setZ(double z);
  void setHalfWidth(double halfWidth);

 private:
  void updateEnabled();
  QRadioButton* horizontal_;
  QRadioButton* vertical_;
  QDoubleSpinBox* z_;
  QDoubleSpinBox* half_;
};

}  // namespace traverse::gui
