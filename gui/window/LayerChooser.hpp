#pragma once
// The layer combo box of the Tools dialogs and docks: the view's visible layers as
// "Layer N (P points)", the layer id as item data; the chosen layer is kept when it is
// still listed. Threading: UI thread only.
class QComboBox;

namespace traverse::gui {

class CloudView;

void fillLayerChooser(QComboBox* box, const CloudView& view);
int chosenLayer(const QComboBox* box);  // -1 when the box is empty

}  // namespace traverse::gui
