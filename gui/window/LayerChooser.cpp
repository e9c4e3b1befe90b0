#include "LayerChooser.hpp"

#include <QComboBox>
#include <QLocale>

#include "CloudView.hpp"

namespace traverse::gui {

void fillLayerChooser(QComboBox* box, const CloudView& view) {
  const int current = chosenLayer(box);
  const bool blocked = box->blockSignals(true);
  box->clear();
  for (std::size_t id = 0; id < view.layerCount(); ++id) {
    const int layer = static_cast<int>(id);
    if (!view.layerVisible(layer)) continue;
    const auto points = static_cast<qulonglong>(view.layerPointCount(layer));
    box->addItem(QObject::tr("Layer %1 (%2 points)").arg(layer + 1).arg(QLocale().toString(points)),
                 layer);
  }
  const int index = box->findData(current);
  box->setCurrentIndex(index >= 0 ? index : 0);
  box->blockSignals(blocked);
}

int chosenLayer(const QComboBox* box) {
  return box->currentIndex() >= 0 ? box->currentData().toInt() : -1;
}

}  // namespace traverse::gui
