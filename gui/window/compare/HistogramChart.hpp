#pragma once
// The histogram of a comparison's distances, drawn with QPainter: one bar per class of
// compare::DistanceStats' histogram (equal widths from 0 to the largest distance), the
// distance axis below (millimetres below a metre), the largest class's count at the top left, and
// the mean and median as vertical lines. Empty until setStats(). Threading: UI thread only.
#include <QWidget>
#include <vector>

#include "compare/DistanceStats.hpp"

namespace traverse::gui {

class HistogramChart : public QWidget {
  Q_OBJECT

 public:
  explicit HistogramChart(QWidget* parent = nullptr);

  void setStats(const compare::DistanceStats& stats);
  void clear();
  const std::vector<compare::HistogramBin>& bins() const { return stats_.histogram; }
  std::size_t totalCount() const;  // the bars' counts summed
  QSize sizeHint() const override { return {360, 180}; }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  compare::DistanceStats stats_;
};

}  // namespace traverse::gui
