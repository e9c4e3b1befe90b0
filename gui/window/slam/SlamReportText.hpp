#pragma once
// The run report of a SLAM Post-process (what report.json holds) as HTML for the dialog:
// sweeps and timings, sweeps/s and real-time factor, every loss with its time, reason and
// whether it was recovered, the step-2 residuals and the outputs.
#include <QString>

#include "slam/Slam.hpp"

namespace traverse::gui {

QString slamReportHtml(const slam::SlamReport& report, const QString& outDir);

}  // namespace traverse::gui
