#pragma once
// What the Acquire window tests do with the dock: its widgets found by object name, its
// buttons clicked, its device table read. A test class derives from it beside QObject and
// hands it the window it owns (held by reference: the window may be made and reset later).
#include <QPushButton>
#include <QString>
#include <QTableWidget>
#include <QTest>
#include <memory>

#include "window/MainWindow.hpp"
#include "window/acquire/AcquireDock.hpp"
#include "window/acquire/AcquireFeature.hpp"
#include "window/acquire/AcquireSession.hpp"

namespace traverse::gui::test {

class AcquireDockDriver {
 public:
  explicit AcquireDockDriver(const std::unique_ptr<MainWindow>& window) : window_(window) {}

  AcquireFeature* acquire() const { return window_->acquire(); }
  AcquireDock* dock() const { return acquire()->dock(); }
  AcquireSession* session() const { return acquire()->session(); }
  template <class W>
  W* child(const char* name) const {
    return dock()->findChild<W*>(QLatin1String(name));
  }
  void click(const char* button) const {
    auto* b = child<QPushButton>(button);
    QVERIFY2(b != nullptr && b->isEnabled(), button);
    QTest::mouseClick(b, Qt::LeftButton);
  }
  // The device table's cell (row: a device, column 0 its name, 1 its state); empty when absent.
  QString cell(int row, int col) const {
    const auto* table = dock()->findChild<QTableWidget*>(QStringLiteral("acquireDevices"));
    return table->rowCount() > row && table->item(row, col) ? table->item(row, col)->text()
                                                            : QString();
  }

 private:
  const std::unique_ptr<MainWindow>& window_;
};

}  // namespace traverse::gui::test
