#pragma once
// The 3-D view: a QVTKOpenGLNativeWidget showing point clouds as coloured points.
//
// Each added cloud becomes one actor (a layer). Points are stored as float offsets from the
// cloud's own origin; the actor is placed at (cloud origin - scene origin), where the scene
// origin is the origin of the first cloud added, so georeferenced clouds keep their precision.
// Colouring maps height (world z), intensity or ring through one shared lookup table whose
// range is the 2nd-98th percentile over the visible clouds. Points are 2 px (3-4 px for
// sparse clouds under 200 k points). Threading: UI thread only.
#include <QImage>
#include <QWidget>
#include <cstddef>
#include <memory>

namespace traverse {
struct PointCloud;
}

namespace traverse::gui {

enum class ColourMode { Height, Intensity, Ring };
enum class ViewDirection { Top, Front, Side, Iso };

class CloudView : public QWidget {
  Q_OBJECT

 public:
  explicit CloudView(QWidget* parent = nullptr);
  ~CloudView() override;

  // Adds `cloud` as a new layer and returns its id (>= 0). The data is copied; the caller may
  // drop the cloud afterwards. The camera is reset when it is the first visible layer.
  int addCloud(const PointCloud& cloud);
  void removeAll();
  void setLayerVisible(int id, bool visible);

  void setColourMode(ColourMode mode);
  ColourMode colourMode() const;
  bool anyLayerHas(ColourMode mode) const;  // some layer carries that field

  void resetView();
  void setViewDirection(ViewDirection direction);

  std::size_t layerCount() const;
  std::size_t layerPointCount(int id) const;  // points held by the layer's actor
  std::size_t renderedPointCount() const;     // points of the visible layers
  QImage grabImage();                         // renders and reads back the 3-D view
  static QColor backgroundColour();

 private:
  struct Impl;
  void render();
  void updateColours();
  std::unique_ptr<Impl> impl_;
};

}  // namespace traverse::gui
