#pragma once
// What CloudLoader hands to the window: the clouds of one file, read off the UI thread.
#include <QString>
#include <QStringList>
#include <memory>
#include <vector>

#include "io/bag/BagClouds.hpp"

namespace traverse::octree {
class EptReader;
}

namespace traverse::gui {

struct LoadedFile {
  enum class Kind { CloudFile, Bag };
  QString path;
  Kind kind = Kind::CloudFile;
  // A cloud file gives one entry (topic and frame empty); a bag one per PointCloud2 message,
  // each in its own sensor frame.
  std::vector<StampedCloud> clouds;
  bool moreInFile = false;  // a bag held more clouds than the loader's limit
  QStringList warnings;     // recoverable problems the reader reported
  // An EPT folder (indexed cloud): its reader, opened; `clouds` stays empty.
  std::shared_ptr<const octree::EptReader> octree;
};

}  // namespace traverse::gui
