#include "SectionDialog.hpp"

#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QRadioButton>
#include <QVBoxLayout>

namespace traverse::gui {

SectionDialog::SectionDialog(QWidget* parent)
    : QDialog(parent),
      horizontal_(new QRadioButton(tr("&Horizontal, at a height"), this)),
      vertical_(new QRadioButton(tr("&Vertical, along a line drawn with two picks"), this)),
      z_(new QDoubleSpinBox(this)),
      half_(new QDoubleSpinBox(this)) {
  setWindowTitle(tr("New Section"));
  setObjectName(QStringLiteral("SectionDialog"));
  horizontal_->setChecked(true);
  z_->setRange(-10000.0, 10000.0);
  z_->setDecimals(3);
  z_->setSingleStep(0.1);
  z_->setSuffix(tr(" m"));
  z_->setValue(1.5);
  half_->setRange(0.001, 10.0);
  half_->setDecimals(3);
  half_->setSingleStep(0.01);
  half_->setPrefix(QStringLiteral("± "));
  half_->setSuffix(tr(" m"));
  half_->setValue(0.1);
  auto* form = new QFormLayout;
  form->addRow(tr("Height z:"), z_);
  form->addRow(tr("Half thickness:"), half_);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
  connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  connect(horizontal_, &QRadioButton::toggled, this, &SectionDialog::updateEnabled);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(horizontal_);
  layout->addWidget(vertical_);
  layout->addLayout(form);
  layout->addWidget(buttons);
  updateEnabled();
}

bool SectionDialog::vertical() const { return vertical_->isChecked(); }
double SectionDialog::z() const { return z_->value(); }
double SectionDialog::halfWidth() const { return half_->value(); }
void SectionDialog::setVertical(bool vertical) {
  (vertical ? vertical_ : horizontal_)->setChecked(true);
}
void SectionDialog::setZ(double z) { z_->setValue(z); }
void SectionDialog::setHalfWidth(double halfWidth) { half_->setValue(halfWidth); }

void SectionDialog::updateEnabled() { z_->setEnabled(!vertical()); }

}  // namespace traverse::gui
