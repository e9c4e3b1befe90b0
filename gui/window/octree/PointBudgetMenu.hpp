#pragma once
// View > Level of Detail: the point budget of indexed clouds (points drawn still / moving).
class QMenu;

namespace traverse::gui {

class CloudView;

// Adds the submenu to `viewMenu`; its choices apply at once to every indexed layer.
void addPointBudgetMenu(QMenu* viewMenu, CloudView* view);

}  // namespace traverse::gui
