#pragma once
// The 3-D view: a QVTKOpenGLNativeWidget showing point clouds as coloured points.
//
// Each added cloud becomes one actor (a layer). The view keeps the cloud (shared, read-only)
// and VTK reads its float positions in place; the actor is placed at (cloud origin - scene
// origin), where the scene origin is the origin of the first cloud added, so georeferenced
// clouds keep their precision. "VTK coordinates" below are world minus the scene origin.
// Colouring maps height (world z), intensity or ring through one shared lookup table whose
// range is the 2nd-98th percentile over the visible clouds; pose, plane and label are
// categories (one colour per id, cycling through 64; none grey). Distance (a comparison's,
// set per layer by setLayerDistances) has its own scale with a colour bar. Points are 2 px (3-4 px for sparse
// clouds under 200 k points) unless a size is set.
// Level of detail: when the visible layers hold more than `lodThreshold` points, a random
// subset of about `lodThreshold` points is drawn while the camera moves; the full cloud is
// drawn when it stops. Eye-dome lighting (vtkEDLShading) shades depth edges when on.
// Indexed clouds (EPT folders, addOctree) are layers too: window/octree/OctreeLayer draws the
// nodes chosen for the camera within the point budget (setPointBudget), coarse while the
// camera moves, and reads the others off the UI thread; their tiles take the same colouring,
// point size, clipping and eye-dome lighting, and picking reads every tile near the ray so
// that it returns the full-resolution point.
// Threading: UI thread only.
#include <QImage>
#include <QPointF>
#include <QWidget>
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

class vtkRenderer;
class vtkRenderWindow;

#include "window/octree/PointBudget.hpp"

namespace traverse {
struct PointCloud;
}
namespace traverse::octree {
class EptReader;
}

namespace traverse::gui {

class OctreeLayer;

enum class ColourMode { Height, Intensity, Ring, Pose, Plane, Label, Distance };
enum class ViewDirection { Top, Front, Side, Iso };

// A picked point of a layer: the cloud point nearest the click's ray on the nearest surface.
struct CloudPick {
  int layer = -1;
  std::size_t index = 0;                          // in the layer's cloud (indexed: in its tile)
  Eigen::Vector3d world = Eigen::Vector3d::Zero();  // [m] world (cloud origin added)
  double rayDistance = 0.0;                       // [m] of the point from the ray
};

class CloudView : public QWidget {
  Q_OBJECT

 public:
  explicit CloudView(QWidget* parent = nullptr);
  ~CloudView() override;

  // Adds `cloud` as a new layer and returns its id (>= 0). The data is copied once; the
  // caller may drop the cloud afterwards. The camera is reset when it is the first visible
  // layer.
  int addCloud(const PointCloud& cloud);
  // Adds an indexed cloud as a new layer (its id); tiles load in the background.
  int addOctree(std::shared_ptr<const octree::EptReader> reader);
  void setPointBudget(const PointBudget& budget);  // for every indexed layer
  PointBudget pointBudget() const;
  OctreeLayer* octreeLayer(int id) const;  // null unless layer `id` is indexed
  void removeAll();
  // Gives layer `id` new points (a filter's result, or its undo): the layer keeps its place,
  // visibility and colouring; the data is copied once. False for an unknown id.
  bool replaceCloud(int id, const PointCloud& cloud);
  void setLayerVisible(int id, bool visible);
  bool layerVisible(int id) const;
  // Null for an unknown id; an indexed layer gives an empty cloud (its points stay on disk).
  const PointCloud* layerCloud(int id) const;

  // Values a tool shows on a layer instead of its cloud's own field: a view mode, not an
  // edit (the cloud is untouched; the mode's colouring comes back when it is chosen again).
  // Plane ids (-1 none) for ColourMode::Plane; distances [m] (NaN: none, grey) for
  // ColourMode::Distance on the scale [low, high] (shared by every layer, shown by the colour
  // bar). False for an unknown id or a wrong length. replaceCloud() drops them. The
  // level-of-detail subset drawn while the camera moves shows them in the layer's plain grey.
  bool setLayerPlanes(int id, const std::vector<std::int32_t>& planeId);
  bool setLayerDistances(int id, const std::vector<float>& distance, double low, double high);
  // The colour bar's [low, high] [m] while it is shown (Distance mode with distances).
  std::optional<std::pair<double, double>> colourBarRange() const;

  void setColourMode(ColourMode mode);
  ColourMode colourMode() const;
  bool anyLayerHas(ColourMode mode) const;  // some layer carries that field

  void setPointSize(float pixels);  // 0: automatic (by the layer's point count)
  float pointSize() const;
  void setEyeDomeLighting(bool on);
  bool eyeDomeLighting() const;
  // Hides the points above world height z (e.g. the ceiling, to look into a room from
  // above); nullopt shows everything. Picking ignores the hidden points too.
  void setClipAbove(std::optional<double> z);
  std::optional<double> clipAbove() const;

  // Level of detail: the subset size drawn while interacting (0 disables the scheme).
  void setLodThreshold(std::size_t points);
  std::size_t lodThreshold() const;
  void setInteracting(bool interacting);  // what camera interaction does; for tests/benchmarks
  std::size_t drawnPointCount() const;    // points the next frame draws (subset or full)

  void resetView();
  void setViewDirection(ViewDirection direction);

  std::size_t layerCount() const;
  std::size_t layerPointCount(int id) const;  // points held by the layer's actor
  std::size_t renderedPointCount() const;     // points of the visible layers
  QImage grabImage();                         // renders and reads back the 3-D view
  static QColor backgroundColour();

  // Picking: the visible point under widget position `pos` (logical pixels of
  // renderWidget()): of the points within `pixelTolerance` px of the click's ray, the
  // front-most of the innermost ring (1/4, 1/2 or all of the tolerance) holding any. None
  // when no point is that near.
  std::optional<CloudPick> pick(const QPoint& pos, double pixelTolerance = 6.0) const;
  // Where world point `world` [m] appears in renderWidget() (logical pixels), if in front
  // of the camera.
  std::optional<QPointF> worldToWidget(const Eigen::Vector3d& world) const;
  Eigen::Vector3d sceneOrigin() const;  // world position of VTK (0, 0, 0)

  QWidget* renderWidget() const;  // the widget receiving the mouse (for tools' filters)
  vtkRenderer* renderer() const;  // for overlays (VTK coordinates)
  void render();

 signals:
  void statusMessage(const QString& sentence);  // e.g. a tile of an indexed cloud is damaged

 private:
  struct Impl;
  // After a layer was appended: colours, then the first visible layer framed from above at an
  // angle (the top view of a room shows its ceiling), another one rendered. The layer's id.
  int shownLastLayer(bool firstVisible);
  void updateColours();
  void applyLod();
  void startInteraction();
  void endInteraction();
  void refreshOctrees();
  void applyOctreeStyle();
  void resetCameraToScene();
  std::unique_ptr<Impl> impl_;
};

}  // namespace traverse::gui
