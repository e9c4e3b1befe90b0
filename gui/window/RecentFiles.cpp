#include "RecentFiles.hpp"

#include <QAction>
#include <QDir>
#include <QFileInfo>
#include <QMenu>
#include <QSettings>

namespace traverse::gui {
namespace {

const char* const kKey = "recentFiles";

QSettings settings() { return QSettings(QStringLiteral("Traverse"), QStringLiteral("traverse")); }

}  // namespace

RecentFiles::RecentFiles(QMenu* menu, QObject* parent) : QObject(parent), menu_(menu) {
  connect(menu_, &QMenu::aboutToShow, this, &RecentFiles::rebuild);
  rebuild();
}

QStringList RecentFiles::paths() const {
  QStringList out;
  for (const QString& p : settings().value(kKey).toStringList()) {
    if (QFileInfo::exists(p)) out << p;
  }
  return out;
}

void RecentFiles::add(const QString& path) {
  const QString absolute = QDir::cleanPath(QFileInfo(path).absoluteFilePath());
  QStringList list = settings().value(kKey).toStringList();
  list.removeAll(absolute);
  list.prepend(absolute);
  while (list.size() > kMax) list.removeLast();
  settings().setValue(kKey, list);
  rebuild();
}

void RecentFiles::rebuild() {
  menu_->clear();
  const QStringList list = paths();
  for (int i = 0; i < list.size(); ++i) {
    const QString& path = list[i];
    const QString text = QStringLiteral("&%1 %2").arg(i + 1 < 10 ? QString::number(i + 1)
                                                                  : QStringLiteral("0"),
                                                       QFileInfo(path).fileName());
    QAction* action = menu_->addAction(text, this, [this, path] { emit openRequested(path); });
    action->setToolTip(path);
    action->setData(path);
  }
  if (list.isEmpty()) menu_->addAction(tr("(none yet)"))->setEnabled(false);
  menu_->addSeparator();
  menu_->addAction(tr("&Clear List"), this, [this] {
    settings().remove(kKey);
    rebuild();
  });
}

}  // namespace traverse::gui
