#include "PointBudgetMenu.hpp"

#include <QActionGroup>
#include <QMenu>

#include "window/CloudView.hpp"

namespace traverse::gui {

void addPointBudgetMenu(QMenu* viewMenu, CloudView* view) {
  QMenu* menu = viewMenu->addMenu(QMenu::tr("Level of &Detail (Indexed Clouds)"));
  auto* group = new QActionGroup(menu);
  struct Choice {
    std::uint64_t still, moving;
  };
  const PointBudget defaults;
  for (const Choice c : {Choice{300000, 40000}, Choice{defaults.still, defaults.moving},
                         Choice{2000000, 300000}, Choice{5000000, 500000}}) {
    QAction* a = menu->addAction(
        QMenu::tr("%1 k points, %2 k while moving").arg(c.still / 1000).arg(c.moving / 1000));
    a->setObjectName(QStringLiteral("pointBudget%1").arg(c.still));
    a->setCheckable(true);
    group->addAction(a);
    QObject::connect(a, &QAction::triggered, view, [view, c] {
      PointBudget budget = view->pointBudget();
      budget.still = c.still;
      budget.moving = c.moving;
      view->setPointBudget(budget);
    });
  }
  QObject::connect(menu, &QMenu::aboutToShow, menu, [view, group] {
    const QString current = QStringLiteral("pointBudget%1").arg(view->pointBudget().still);
    for (QAction* a : group->actions()) a->setChecked(a->objectName() == current);
  });
}

}  // namespace traverse::gui
