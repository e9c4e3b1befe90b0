#pragma once
// An indexed cloud (an EPT folder) in CloudView: the octree nodes the view needs within a
// point budget, read off the UI thread, kept under a memory budget.
//
// update() chooses the nodes for the camera (octree::NodeTree::select: screen size within the
// still or the moving budget), shows those already read and asks the TileLoader for the others
// in coarse-to-fine order (stale requests are dropped). Tiles arrive through the event loop
// and tileArrived() asks for a new frame. The shown tiles are drawn by one SplatProp (splatted
// on the CPU, ~0.1 us of CPU a point against ~0.5 us for a GL point in software GL), their
// colours mapped through the style's table once per tile and again only when the table or
// its range or the array changes.
// Tiles not chosen are kept while the resident ones fit in the memory budget, then dropped
// least recently used first (the root is kept). A tile that cannot be read (truncated,
// missing) is reported once through problem() and skipped; the rest of the cloud is shown.
// Coordinates: tiles are placed at their origin (the octree cube's centre) minus the scene
// origin, like CloudView's layers. Threading: UI thread.
#include <QObject>
#include <QString>

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <set>
#include <unordered_map>
#include <vector>

#include "core/PointCloud.hpp"
#include "octree/NodeSelection.hpp"
#include "window/octree/PointBudget.hpp"

class vtkPlane;
class vtkRenderer;
class vtkScalarsToColors;

namespace traverse::octree {
class EptReader;
}

namespace traverse::gui {

class ColourRange;
class SplatProp;
class TileLoader;
struct LoadedTile;

// What the layer's tiles are coloured and drawn with (CloudView's current settings).
struct TileStyle {
  vtkScalarsToColors* lut = nullptr;
  const char* array = nullptr;  // point array to colour by; null: plain grey
  float pointSize = 2.0f;
  vtkPlane* clip = nullptr;  // hides the points above it; null: none
};

class OctreeLayer : public QObject {
  Q_OBJECT

 public:
  // `shift`: the octree cube's centre minus the scene origin [m].
  OctreeLayer(std::shared_ptr<const octree::EptReader> reader, vtkRenderer* renderer,
              const Eigen::Vector3d& shift);
  ~OctreeLayer() override;

  std::uint64_t totalPoints() const;
  Bounds sceneBounds() const;  // the points' box in VTK coordinates (world - scene origin)
  bool hasArray(const char* name) const;  // the colouring arrays its tiles carry

  void setBudget(const PointBudget& budget);
  // `view` in world coordinates.
  void update(const octree::ViewVolume& view, bool moving);
  void setVisible(bool visible);
  void setStyle(const TileStyle& style);
  // Adds the values of `array` of the tiles shown (the root's at least) to `range`.
  void addRange(ColourRange& range, const char* array) const;

  std::size_t drawnPoints() const { return drawn_; }  // of the last update
  std::size_t residentTiles() const { return tiles_.size(); }
  std::size_t residentBytes() const { return bytes_; }
  std::size_t pendingTiles() const;  // chosen, not read yet (queued or being read)
  // The tiles drawn in the last update (their points are what the view shows of the layer).
  std::vector<std::shared_ptr<const PointCloud>> shownTiles() const;
  // The tiles whose cube `meets` returns true for, read now when not resident (the picker
  // needs every point near its ray, at full resolution). Unreadable tiles are left out.
  std::vector<std::shared_ptr<const PointCloud>> tilesWhere(
      const std::function<bool(const Bounds& worldCube)>& meets) const;

 signals:
  void tileArrived(bool root);  // root: the tile is the octree's root (0-0-0-0)
  void problem(const QString& sentence);

 private:
  struct Tile;  // a resident tile: its points, VTK arrays and colours
  void receive(LoadedTile tile);
  void colourTile(Tile& tile) const;
  void showChosen();
  void evict();
  bool needsRead(std::size_t node) const;  // neither resident nor failed

  std::shared_ptr<const octree::EptReader> reader_;
  vtkRenderer* renderer_;
  Eigen::Vector3d shift_;
  octree::NodeTree tree_;
  PointBudget budget_;
  TileStyle style_;
  bool visible_ = true;
  std::unordered_map<std::size_t, std::unique_ptr<Tile>> tiles_;
  std::set<std::size_t> failed_;
  std::vector<std::size_t> chosen_;
  std::uint64_t frame_ = 0;
  std::size_t bytes_ = 0;
  std::size_t drawn_ = 0;
  SplatProp* prop_;  // draws the shown tiles; owned (New in the constructor, Delete after use)
  std::unique_ptr<TileLoader> loader_;
};

}  // namespace traverse::gui
