#include "TileLoader.hpp"

#include <vtkPolyData.h>

#include <utility>

#include "octree/EptReader.hpp"
#include "window/CloudPoly.hpp"

namespace traverse::gui {

TileLoader::TileLoader(std::shared_ptr<const octree::EptReader> reader, double zShift, Done done)
    : reader_(std::move(reader)),
      zShift_(zShift),
      done_(std::move(done)),
      worker_([this] { run(); }) {}

TileLoader::~TileLoader() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
    queue_.clear();
  }
  wake_.notify_all();
  worker_.join();
}

void TileLoader::request(std::vector<Request> tiles) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    queue_.clear();
    for (const Request& r : tiles) {
      if (r.node != reading_) queue_.push_back(r);  // the one being read arrives anyway
    }
  }
  wake_.notify_all();
}

void TileLoader::run() {
  for (;;) {
    Request next{};
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this] { return stop_ || !queue_.empty(); });
      if (stop_) return;
      next = queue_.front();
      queue_.pop_front();
      reading_ = next.node;
    }
    LoadedTile tile;
    tile.node = next.node;
    auto cloud = reader_->readNode(next.key);
    if (cloud.ok()) {
      auto points = std::make_shared<const PointCloud>(std::move(cloud).value());
      tile.poly = makeCloudPoly(*points, zShift_);
      tile.cloud = std::move(points);
    } else {
      tile.error = cloud.error().message;
    }
    done_(std::move(tile));
    std::lock_guard<std::mutex> lock(mutex_);
    reading_ = static_cast<std::size_t>(-1);
  }
}

}  // namespace traverse::gui
