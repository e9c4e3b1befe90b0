#pragma once
// Reads and decodes an indexed cloud's tiles on one worker thread, off the UI thread.
//
// request() replaces the queue: tiles asked for before and not started yet are dropped (the
// camera moved on), the new ones are read in the order given (coarse to fine). Each finished
// tile — its decoded points and the VTK data built from them, or the reader's one-sentence
// error — is handed to `done` on the worker thread; the caller posts it to its own thread.
// Threading: construct, request() and destroy on one thread; the destructor stops the worker
// after the tile it is reading.
#include <vtkSmartPointer.h>

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/PointCloud.hpp"
#include "octree/EptFormat.hpp"

class vtkPolyData;

namespace traverse::octree {
class EptReader;
}

namespace traverse::gui {

struct LoadedTile {
  std::size_t node = 0;                     // the caller's node index
  std::shared_ptr<const PointCloud> cloud;  // null when it could not be read
  vtkSmartPointer<vtkPolyData> poly;        // reads cloud's positions in place
  std::string error;                        // why not, one sentence
};

class TileLoader {
 public:
  using Done = std::function<void(LoadedTile)>;
  struct Request {
    std::size_t node;
    octree::EptKey key;
  };

  // `zShift`: added to the tiles' z for the height colouring (cloud origin - scene origin).
  TileLoader(std::shared_ptr<const octree::EptReader> reader, double zShift, Done done);
  ~TileLoader();
  TileLoader(const TileLoader&) = delete;
  TileLoader& operator=(const TileLoader&) = delete;

  void request(std::vector<Request> tiles);

 private:
  void run();

  std::shared_ptr<const octree::EptReader> reader_;
  double zShift_;
  Done done_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Request> queue_;
  std::size_t reading_ = static_cast<std::size_t>(-1);  // the node being read, if any
  bool stop_ = false;
  std::thread worker_;
};

}  // namespace traverse::gui
