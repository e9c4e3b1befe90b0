#pragma once
// File > Open Recent: the files and SLAM results opened last, newest first, kept in the
// user's settings (QSettings "Traverse"/"traverse", key recentFiles, at most kMax) so they
// survive a restart. Entries whose file or folder is gone are dropped when the menu is shown.
// UI thread only.
#include <QObject>
#include <QStringList>

class QMenu;

namespace traverse::gui {

class RecentFiles : public QObject {
  Q_OBJECT

 public:
  static constexpr int kMax = 10;

  RecentFiles(QMenu* menu, QObject* parent);

  void add(const QString& path);  // moves it to the top
  QStringList paths() const;      // newest first, existing only
  QMenu* menu() const { return menu_; }

 signals:
  void openRequested(const QString& path);

 private:
  void rebuild();

  QMenu* menu_;
};

}  // namespace traverse::gui
