#include "OctreeLayer.hpp"

#include <vtkFloatArray.h>
#include <vtkPlane.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkRenderer.h>
#include <vtkScalarsToColors.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <utility>

#include "SplatProp.hpp"
#include "TileLoader.hpp"
#include "octree/EptReader.hpp"
#include "window/ColourRange.hpp"

namespace traverse::gui {
namespace {

constexpr std::uint32_t kPlainGrey = 0xffccccccu;  // RGBA 0.8 grey, opaque: no colouring field

// Memory of a resident tile: its decoded fields, the VTK arrays (height and the colouring
// fields as floats, 4-byte ids) and its mapped RGBA colours (SplatProp draws from these; no
// GL copy is kept).
std::size_t tileBytes(const PointCloud& cloud, vtkPolyData* poly) {
  const std::size_t n = cloud.size();
  std::size_t bytes = n * (sizeof(Eigen::Vector3f) + 4 /* ids */ + 4 /* RGBA */);
  bytes += cloud.intensity.size() * 4 + cloud.time.size() * 4 + cloud.label.size() * 2 +
           cloud.color.size() * 3;
  vtkPointData* data = poly->GetPointData();
  for (int a = 0; a < data->GetNumberOfArrays(); ++a) {
    if (auto* array = data->GetArray(a))
      bytes += static_cast<std::size_t>(array->GetDataSize()) * 4;
  }
  return bytes;
}

}  // namespace

struct OctreeLayer::Tile {
  std::shared_ptr<const PointCloud> cloud;
  vtkSmartPointer<vtkPolyData> poly;
  vtkSmartPointer<vtkUnsignedCharArray> rgba;  // null: plain grey
  // What `rgba` was mapped from: the table, its modification time after mapping, the array.
  const vtkScalarsToColors* colouredWith = nullptr;
  vtkMTimeType colouredAt = 0;
  const vtkDataArray* colouredFrom = nullptr;
  bool shown = false;
  std::size_t bytes = 0;
  std::uint64_t lastUsed = 0;
};

OctreeLayer::OctreeLayer(std::shared_ptr<const octree::EptReader> reader, vtkRenderer* renderer,
                         const Eigen::Vector3d& shift)
    : reader_(std::move(reader)),
      renderer_(renderer),
      shift_(shift),
      tree_(reader_->nodes(), reader_->info().span),
      prop_(SplatProp::New()) {
  const Bounds b = sceneBounds();
  const double bounds[6] = {b.min.x(), b.max.x(), b.min.y(), b.max.y(), b.min.z(), b.max.z()};
  prop_->setSceneBounds(bounds);
  prop_->setPlainColour(kPlainGrey);
  prop_->setPointSize(style_.pointSize);
  renderer_->AddViewProp(prop_);
  // The worker's results come back through this object's event queue (dropped if it is gone).
  loader_ = std::make_unique<TileLoader>(reader_, shift_.z(), [this](LoadedTile tile) {
    QMetaObject::invokeMethod(
        this, [this, t = std::move(tile)]() mutable { receive(std::move(t)); },
        Qt::QueuedConnection);
  });
}

OctreeLayer::~OctreeLayer() {
  loader_.reset();  // joins the worker before the tiles go
  renderer_->RemoveViewProp(prop_);
  prop_->Delete();
}

std::uint64_t OctreeLayer::totalPoints() const {
  return reader_->hierarchyPoints();
}

Bounds OctreeLayer::sceneBounds() const {
  const Eigen::Vector3d centre = 0.5 * (reader_->info().bounds.min + reader_->info().bounds.max);
  const Eigen::Vector3d origin = centre - shift_;  // the scene origin
  Bounds b = reader_->info().boundsConforming;
  if (b.empty()) b = reader_->info().bounds;
  b.min -= origin;
  b.max -= origin;
  return b;
}

bool OctreeLayer::hasArray(const char* name) const {
  const std::string n = name;
  if (n == "height") return true;
  // The tile polygons carry makeCloudPoly's arrays of the fields the tiles decode to.
  const std::uint32_t fields = octree::tileFields(reader_->info());
  if (n == "intensity") return (fields & kIntensity) != 0;
  if (n == "label") return (fields & kLabel) != 0;
  return false;
}

void OctreeLayer::setBudget(const PointBudget& budget) {
  budget_ = budget;
  evict();
}

void OctreeLayer::update(const octree::ViewVolume& view, bool moving) {
  ++frame_;
  if (!visible_) return;
  const std::uint64_t points = moving ? budget_.moving : budget_.still;
  octree::NodeSelectionSettings settings;
  settings.pointBudget = std::max<std::uint64_t>(1, points);
  chosen_ = tree_.select(view, settings).nodes;
  std::vector<TileLoader::Request> missing;
  for (std::size_t node : chosen_) {
    if (needsRead(node)) missing.push_back({node, tree_.nodes()[node].key});
  }
  loader_->request(std::move(missing));
  showChosen();
}

// The chosen tiles that are resident go to the prop, coloured by the current style.
void OctreeLayer::showChosen() {
  for (auto& [node, tile] : tiles_) tile->shown = false;
  drawn_ = 0;
  std::vector<SplatProp::Set> sets;
  if (visible_) {
    for (std::size_t node : chosen_) {
      auto it = tiles_.find(node);
      if (it == tiles_.end()) continue;
      Tile& tile = *it->second;
      tile.shown = true;
      tile.lastUsed = frame_;
      drawn_ += tile.cloud->size();
      colourTile(tile);
      const auto* rgba = tile.rgba != nullptr
                             ? reinterpret_cast<const std::uint32_t*>(tile.rgba->GetPointer(0))
                             : nullptr;
      sets.push_back({tile.cloud->positions.data(), rgba, tile.cloud->size()});
    }
  }
  prop_->setSets(std::move(sets), shift_);
  prop_->SetVisibility(visible_);
}

void OctreeLayer::setVisible(bool visible) {
  visible_ = visible;
  if (!visible) loader_->request({});
  showChosen();
}

void OctreeLayer::setStyle(const TileStyle& style) {
  style_ = style;
  prop_->setPointSize(style_.pointSize);
  prop_->setHidePlane(style_.clip);
  showChosen();
}

// The tile's colours from the style's array and table (the mapping VTK's mapper would do),
// mapped again only when the array, the table or the table's range changed.
void OctreeLayer::colourTile(Tile& tile) const {
  vtkDataArray* values = style_.array != nullptr && style_.lut != nullptr
                             ? tile.poly->GetPointData()->GetArray(style_.array)
                             : nullptr;
  if (values == nullptr) {
    tile.rgba = nullptr;
    tile.colouredWith = nullptr;
    return;
  }
  if (tile.rgba != nullptr && tile.colouredWith == style_.lut && tile.colouredFrom == values &&
      tile.colouredAt == style_.lut->GetMTime()) {
    return;
  }
  tile.rgba.TakeReference(style_.lut->MapScalars(values, VTK_COLOR_MODE_DEFAULT, -1, VTK_RGBA));
  tile.colouredWith = style_.lut;
  tile.colouredFrom = values;
  tile.colouredAt = style_.lut->GetMTime();
}

void OctreeLayer::addRange(ColourRange& range, const char* array) const {
  for (const auto& [node, tile] : tiles_) {
    if (!tile->shown && tree_.nodes()[node].key.d > 0) continue;
    auto* values = vtkFloatArray::SafeDownCast(tile->poly->GetPointData()->GetArray(array));
    if (values != nullptr) {
      range.add(values->GetPointer(0), static_cast<std::size_t>(values->GetNumberOfValues()));
    }
  }
}

std::size_t OctreeLayer::pendingTiles() const {
  return static_cast<std::size_t>(std::count_if(chosen_.begin(), chosen_.end(),
                                                [this](std::size_t n) { return needsRead(n); }));
}

std::vector<std::shared_ptr<const PointCloud>> OctreeLayer::shownTiles() const {
  std::vector<std::shared_ptr<const PointCloud>> shown;
  for (std::size_t node : chosen_) {
    auto it = tiles_.find(node);
    if (it != tiles_.end() && it->second->shown) shown.push_back(it->second->cloud);
  }
  return shown;
}

bool OctreeLayer::needsRead(std::size_t node) const {
  return tiles_.count(node) == 0 && failed_.count(node) == 0;
}

void OctreeLayer::receive(LoadedTile loaded) {
  if (!loaded.cloud) {
    if (failed_.insert(loaded.node).second) {
      emit problem(QString::fromStdString(loaded.error) + tr(" The rest of the cloud is shown."));
    }
    return;
  }
  if (tiles_.count(loaded.node) != 0) return;
  auto owned = std::make_unique<Tile>();
  Tile& tile = *owned;
  tile.cloud = std::move(loaded.cloud);
  tile.poly = std::move(loaded.poly);
  tile.bytes = tileBytes(*tile.cloud, tile.poly);
  tile.lastUsed = frame_;
  bytes_ += tile.bytes;
  tiles_.emplace(loaded.node, std::move(owned));
  showChosen();
  evict();
  emit tileArrived(tree_.nodes()[loaded.node].key == octree::EptKey{});
}

void OctreeLayer::evict() {
  const std::size_t limit = budget_.memoryMb * std::size_t{1024 * 1024};
  if (bytes_ <= limit) return;
  std::vector<std::pair<std::uint64_t, std::size_t>> order;  // last use, node
  for (const auto& [node, tile] : tiles_) {
    if (tree_.nodes()[node].key.d > 0 && !tile->shown) {
      order.emplace_back(tile->lastUsed, node);
    }
  }
  std::sort(order.begin(), order.end());
  for (const auto& [used, node] : order) {
    if (bytes_ <= limit) break;
    auto it = tiles_.find(node);
    bytes_ -= it->second->bytes;
    tiles_.erase(it);
  }
}

std::vector<std::shared_ptr<const PointCloud>> OctreeLayer::tilesWhere(
    const std::function<bool(const Bounds& worldCube)>& meets) const {
  std::vector<std::shared_ptr<const PointCloud>> result;
  std::vector<std::size_t> stack = tree_.roots();  // as select() starts
  while (!stack.empty()) {
    const std::size_t node = stack.back();
    stack.pop_back();
    if (!meets(tree_.nodes()[node].bounds)) continue;  // nor do its children (inside its cube)
    for (std::size_t child : tree_.children(node)) stack.push_back(child);
    if (auto it = tiles_.find(node); it != tiles_.end()) {
      result.push_back(it->second->cloud);
    } else if (failed_.count(node) == 0) {
      auto cloud = reader_->readNode(tree_.nodes()[node].key);
      if (cloud.ok())
        result.push_back(std::make_shared<const PointCloud>(std::move(cloud).value()));
    }
  }
  return result;
}

}  // namespace traverse::gui
