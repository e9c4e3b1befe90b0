#pragma once
// The window tests' simulated building: the reference cloud of seed 003's lab (lab-13m,
// 13.0 x 5.5 x 2.3 m, what a backpack-vlp16 walk with seed 3 could see) and its truth.
#include <QString>
#include <memory>
#include <vector>

#include "core/PointCloud.hpp"
#include "core/Result.hpp"
#include "sim/Simulator.hpp"

namespace traverse::gui {
class MainWindow;
}

namespace traverse::gui::test {

struct LabReference {
  PointCloud cloud;
  std::vector<sim::MeasuredDimension> truth;
};

Result<LabReference> simulateLabReference();

// The reference written to DIR/lab.ply and opened in a shown main window (WindowFixture):
// `cloud` is the reference as the window holds it (float positions, read back).
struct OpenedLab {
  std::unique_ptr<MainWindow> window;
  PointCloud cloud;
  std::vector<sim::MeasuredDimension> truth;
};
Result<OpenedLab> openLabReference(const QString& dir);

}  // namespace traverse::gui::test
