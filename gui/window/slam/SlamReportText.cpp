#include "SlamReportText.hpp"

#include <QCoreApplication>
#include <QLocale>
#include <QStringList>

namespace traverse::gui {
namespace {

QString tr(const char* text) { return QCoreApplication::translate("SlamReport", text); }
QString num(double v, int decimals) { return QString::number(v, 'f', decimals); }
QString esc(const std::string& s) { return QString::fromStdString(s).toHtmlEscaped(); }
QString row(const QString& a, const QString& b) {
  return QStringLiteral("<tr><td>%1</td><td>%2</td></tr>").arg(a, b);
}

QString lossesHtml(const slam::SlamReport& r) {
  if (r.losses.empty()) return tr("<p>No losses detected.</p>");
  QString html = tr("<p><b>Losses</b> (%1)%2</p><table>")
                     .arg(r.losses.size())
                     .arg(r.lostTrack ? tr(" — the track was lost") : QString());
  for (const slam::SlamLoss& loss : r.losses) {
    html += QStringLiteral("<tr><td>%1 s</td><td>%2</td><td>%3</td><td>%4</td></tr>")
                .arg(num(loss.time, 2), esc(loss.step), esc(loss.reason),
                     loss.recovered ? tr("recovered") : tr("<b>not recovered</b>"));
  }
  return html + QStringLiteral("</table>");
}

}  // namespace

QString slamReportHtml(const slam::SlamReport& r, const QString& outDir) {
  QStringList timings;
  for (const slam::SlamStepTime& t : r.timings) {
    timings << QStringLiteral("%1 %2 s").arg(esc(t.step), num(t.seconds, 1));
  }
  QStringList intervals;
  for (const slam::SlamInterval& i : r.intervals) {
    intervals << QStringLiteral("%1–%2 s").arg(num(i.from, 1), num(i.to, 1));
  }
  QString html = QStringLiteral("<p><b>%1</b></p><table>").arg(tr("SLAM finished"));
  html += row(tr("Topic"), esc(r.topic));
  html += row(tr("Intervals"), intervals.isEmpty() ? tr("whole recording")
                                                   : intervals.join(QStringLiteral(", ")));
  html += row(tr("Sweeps"), tr("%1 processed (%2 s of %3 s recorded)")
                                .arg(r.sweepsProcessed)
                                .arg(num(r.processedDuration, 1), num(r.recordingDuration, 1)));
  html += row(tr("Time"), tr("%1 s: %2").arg(num(r.totalSeconds, 1),
                                             timings.join(QStringLiteral(", "))));
  html += row(tr("Speed"), tr("%1 sweeps/s, %2× real time")
                               .arg(num(r.sweepsPerSecond, 1), num(r.realTimeFactor, 2)));
  html += row(tr("Residuals"), tr("RMSE mean %1 m, max %2 m; fitness %3")
                                   .arg(num(r.meanRmse, 4), num(r.maxRmse, 4),
                                        num(r.meanFitness, 3)));
  html += row(tr("Cloud"), tr("%1 points")
                               .arg(QLocale().toString(static_cast<qulonglong>(r.cloudPoints))));
  html += row(tr("Folder"), outDir.toHtmlEscaped());
  html += QStringLiteral("</table>");
  return html + lossesHtml(r);
}

}  // namespace traverse::gui
