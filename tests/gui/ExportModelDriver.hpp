#pragma once
// Drives File > Export Model…'s dialog as a person does: clicks Export and waits for the
// answer (the files' summary or the one-sentence error), for the export and plan view tests.
#include <QSignalSpy>
#include <QString>
#include <QTest>
#include <utility>

#include "window/JobControls.hpp"
#include "window/bim/ExportModelDialog.hpp"

namespace traverse::gui::test {

// (true, the exported files' summary) or (false, the error); at most 240 s.
inline std::pair<bool, QString> exportAndWait(ExportModelDialog* dialog) {
  QSignalSpy exported(dialog, &ExportModelDialog::exported);
  QSignalSpy failed(dialog, &ExportModelDialog::failed);
  QTest::mouseClick(dialog->controls()->startButton(), Qt::LeftButton);
  for (int i = 0; i < 2400 && exported.isEmpty() && failed.isEmpty(); ++i) QTest::qWait(100);
  if (!exported.isEmpty()) return {true, exported.takeFirst().at(1).toString()};
  if (!failed.isEmpty()) return {false, failed.takeFirst().at(0).toString()};
  return {false, QStringLiteral("(no answer in 240 s)")};
}

}  // namespace traverse::gui::test
