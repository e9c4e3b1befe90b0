#include "HistogramChart.hpp"

#include <QLocale>
#include <QPainter>
#include <algorithm>

namespace traverse::gui {

HistogramChart::HistogramChart(QWidget* parent) : QWidget(parent) {
  setObjectName(QStringLiteral("distanceHistogram"));
  setMinimumHeight(140);
}

void HistogramChart::setStats(const compare::DistanceStats& stats) {
  stats_ = stats;
  update();
}

void HistogramChart::clear() {
  setStats({});
}

std::size_t HistogramChart::totalCount() const {
  std::size_t total = 0;
  for (const auto& b : stats_.histogram) total += b.count;
  return total;
}

void HistogramChart::paintEvent(QPaintEvent*) {
  QPainter painter(this);
  painter.fillRect(rect(), palette().base());
  const auto& bins = stats_.histogram;
  if (bins.empty()) {
    painter.drawText(rect(), Qt::AlignCenter, tr("Compare two layers for their distances."));
    return;
  }
  const QFontMetrics fm = painter.fontMetrics();
  const QRect plot = rect().adjusted(8, fm.height() + 6, -8, -(fm.height() + 8));
  std::size_t highest = 1;
  for (const auto& b : bins) highest = std::max(highest, b.count);
  const double top = bins.back().to > 0 ? bins.back().to : 1.0;
  auto xOf = [&](double distance) {
    return plot.left() + static_cast<int>(distance / top * plot.width());
  };
  painter.setPen(Qt::NoPen);
  painter.setBrush(QColor(70, 130, 200));
  for (const auto& b : bins) {
    const int h = static_cast<int>(static_cast<double>(b.count) / double(highest) * plot.height());
    const int x0 = xOf(b.from), x1 = std::max(xOf(b.to), x0 + 1);
    painter.drawRect(QRect(x0, plot.bottom() - h, x1 - x0, h));
  }
  painter.setPen(palette().text().color());
  painter.drawLine(plot.bottomLeft(), plot.bottomRight());
  const bool mm = top < 1.0;      // millimetres below a metre, like the dock's text
  for (int k = 0; k <= 4; ++k) {  // five distance ticks from 0 to the top class's edge
    const double d = top * k / 4;
    const int x = xOf(d);
    painter.drawLine(x, plot.bottom(), x, plot.bottom() + 3);
    const QString label = QString::number(mm ? d * 1000 : d, 'g', 3);
    const int w = fm.horizontalAdvance(label);
    painter.drawText(std::clamp(x - w / 2, 0, width() - w), plot.bottom() + 4 + fm.ascent(), label);
  }
  painter.drawText(
      plot.left(), fm.ascent() + 2,
      tr("%1 points in the fullest class; distance [%2]")
          .arg(QLocale().toString(static_cast<qulonglong>(highest)), mm ? tr("mm") : tr("m")));
  for (const auto& [value, colour, name] :
       {std::tuple{stats_.mean, QColor(220, 60, 50), tr("mean")},
        std::tuple{stats_.median, QColor(40, 160, 80), tr("median")}}) {
    painter.setPen(QPen(colour, 2, Qt::DashLine));
    const int x = xOf(value);
    painter.drawLine(x, plot.top(), x, plot.bottom());
    const int w = fm.horizontalAdvance(name);  // left of the line near the right edge
    painter.drawText(x + 3 + w > plot.right() ? x - 3 - w : x + 3,
                     plot.top() + fm.ascent() + (name == tr("mean") ? 0 : fm.height()), name);
  }
}

}  // namespace traverse::gui
