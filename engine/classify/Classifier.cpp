#include "classify/Classifier.hpp"

#include <cmath>
#include <iomanip>
#include <limits>
#include <random>
#include <sstream>

#include "classify/internal/Forest.hpp"
#include "core/AtomicFile.hpp"
#include "core/Fnv1a.hpp"
#include "core/TextFile.hpp"

namespace traverse::classify {
namespace {

constexpr double kMaxGridCells = 4e7;  // the finest scale's xy grid (CGAL keeps a list per cell)
constexpr std::size_t kMinClassPoints = 10;
constexpr const char* kMagic = "traverse-classify-model 1";

bool within(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }

std::string number(double v) {
  std::ostringstream s;
  s << std::setprecision(17) << v;
  return s.str();
}

// Enough points, all finite, and an xy extent the finest grid can hold.
Status checkPoints(const std::vector<Eigen::Vector3f>& points, const FeatureSettings& s) {
  if (points.size() < internal::kMinPoints) {
    return Error::invalid("the cloud has " + std::to_string(points.size()) +
                          " points, too few to classify (at least " +
                          std::to_string(internal::kMinPoints) + ")");
  }
  Eigen::Vector3f lo = points.front(), hi = points.front();
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) {
      return Error::invalid("point " + std::to_string(i) + " has a non-finite coordinate");
    }
    lo = lo.cwiseMin(points[i]);
    hi = hi.cwiseMax(points[i]);
  }
  const Eigen::Vector3d size = (hi - lo).cast<double>();
  const double cells = (size.x() / s.voxelSize + 1) * (size.y() / s.voxelSize + 1);
  if (cells > kMaxGridCells) {
    std::ostringstream m;
    m << std::fixed << std::setprecision(0) << "the cloud spans " << size.x() << " m x "
      << size.y() << " m, too wide for a " << std::setprecision(3) << s.voxelSize
      << " m feature grid (at most 4e7 cells): use a coarser voxel size";
    return Error::invalid(m.str());
  }
  return {};
}

// The model file's check that the forest bytes are whole.
std::uint64_t fnv1a(const std::string& bytes) {
  Fnv1a f;
  f.add(bytes);
  return f.value();
}

// Per point the index of its class in `classes`, or -1; at most maxPerClass per class, taken
// at an even stride through the class's points.
std::vector<int> trainingTruth(const std::vector<std::uint16_t>& codes,
                               const std::vector<std::uint16_t>& classes,
                               const std::vector<std::size_t>& counts, std::size_t maxPerClass,
                               std::vector<std::size_t>& used) {
  std::vector<int> index(65536, -1);
  for (std::size_t k = 0; k < classes.size(); ++k) index[classes[k]] = int(k);
  std::vector<std::size_t> seen(classes.size(), 0);
  used.assign(classes.size(), 0);
  std::vector<int> truth(codes.size(), -1);
  for (std::size_t i = 0; i < codes.size(); ++i) {
    const int k = codes[i] ? index[codes[i]] : -1;
    if (k < 0) continue;
    // Point number seen[k] of counts[k] is taken when it crosses the next stride mark.
    const std::size_t want = counts[k] <= maxPerClass ? counts[k] : maxPerClass;
    const std::size_t before = seen[k] * want / counts[k];
    const std::size_t after = (seen[k] + 1) * want / counts[k];
    ++seen[k];
    if (after == before) continue;
    truth[i] = k;
    ++used[k];
  }
  return truth;
}

// `points` with Gaussian noise of `sigma` on each coordinate: Box-Muller on a fixed-seed
// mt19937_64 (the standard's distributions are not the same on every library).
std::vector<Eigen::Vector3f> jittered(const std::vector<Eigen::Vector3f>& points, double sigma) {
  if (sigma <= 0) return points;
  std::mt19937_64 rng(20261221);
  const auto uniform = [&] { return (double(rng() >> 11) + 0.5) * 0x1.0p-53; };
  std::vector<Eigen::Vector3f> out(points);
  for (auto& p : out) {
    for (int a = 0; a < 3; ++a) {
      const double g = std::sqrt(-2.0 * std::log(uniform())) * std::cos(6.283185307179586 * uniform());
      p[a] += static_cast<float>(sigma * g);
    }
  }
  return out;
}

}  // namespace

Status FeatureSettings::validate() const {
  if (!within(voxelSize, 0.01, 2.0)) {
    return Error::invalid("the voxel size must be between 0.01 and 2 m");
  }
  if (scales < 1 || scales > 8) return Error::invalid("the scales must be between 1 and 8");
  return {};
}

Status TrainSettings::validate() const {
  TRAVERSE_TRY(features.validate());
  if (trees < 1 || trees > 500) return Error::invalid("the trees must be between 1 and 500");
  if (maxDepth < 1 || maxDepth > 60) {
    return Error::invalid("the tree depth must be between 1 and 60");
  }
  if (!within(jitter, 0.0, 0.2)) return Error::invalid("the jitter must be between 0 and 0.2 m");
  if (maxPerClass < kMinClassPoints || maxPerClass > 10000000) {
    return Error::invalid("the training points per class must be between 10 and 10^7");
  }
  return {};
}

Status PredictSettings::validate() const {
  if (!within(smoothRadius, 0.0, 1.0)) {
    return Error::invalid("the smoothing radius must be between 0 and 1 m");
  }
  if (threads < 1 || threads > 64) return Error::invalid("the threads must be between 1 and 64");
  return {};
}

Result<Model> train(const PointCloud& labelled, const TrainSettings& settings,
                    const Progress& progress) {
  TRAVERSE_TRY(settings.validate());
  if (labelled.empty()) return Error::invalid("the training cloud has no points");
  if (!labelled.has(kLabel)) return Error::invalid("the training cloud has no label field");
  TRAVERSE_TRY(checkPoints(labelled.positions, settings.features));
  std::vector<std::uint16_t> codes(labelled.size());
  std::vector<std::size_t> perCode(65536, 0);
  for (std::size_t i = 0; i < codes.size(); ++i) ++perCode[codes[i] = classOfSurface(labelled.label[i])];
  Model m;
  m.features = settings.features;
  std::vector<std::size_t> counts;
  for (const SemanticClass c : kClasses) {
    const auto code = static_cast<std::uint16_t>(c);
    if (perCode[code] < kMinClassPoints) continue;
    m.classes.push_back(code);
    counts.push_back(perCode[code]);
  }
  if (m.classes.size() < 2) {
    return Error::invalid("the training cloud holds fewer than two classes with " +
                          std::to_string(kMinClassPoints) + " points each");
  }
  // A class under kMinClassPoints is not learned: its points are not trained on.
  const auto truth = trainingTruth(codes, m.classes, counts, settings.maxPerClass, m.trainedOn);
  auto t = internal::trainForest(jittered(labelled.positions, settings.jitter), truth,
                                 m.classes.size(), settings, progress);
  if (!t) return t.error();
  m.featureCount = t->featureCount;
  m.forest = std::move(t->forest);
  return m;
}

Result<Prediction> predict(const Model& model, const std::vector<Eigen::Vector3f>& points,
                           const PredictSettings& settings, const Progress& progress) {
  TRAVERSE_TRY(settings.validate());
  if (model.classes.size() < 2 || model.forest.empty()) {
    return Error::format("the model holds no trained forest");
  }
  if (!model.features.validate()) return Error::format("the model's feature settings are out of range");
  TRAVERSE_TRY(checkPoints(points, model.features));
  auto best = internal::predictForest(points, model, settings, progress);
  if (!best) return best.error();
  Prediction p;
  p.label.resize(points.size());
  p.counts.assign(model.classes.size(), 0);
  for (std::size_t i = 0; i < points.size(); ++i) {
    p.label[i] = model.classes[std::size_t((*best)[i])];
    ++p.counts[std::size_t((*best)[i])];
  }
  return p;
}

std::string modelBytes(const Model& m) {
  std::ostringstream s;
  s << kMagic << "\nvoxel " << number(m.features.voxelSize) << "\nscales " << m.features.scales
    << "\nfeatures " << m.featureCount << "\nclasses";
  for (const auto c : m.classes) s << ' ' << c;
  s << "\ntrained";
  for (const auto n : m.trainedOn) s << ' ' << n;
  s << "\nforest " << m.forest.size() << ' ' << std::hex << fnv1a(m.forest) << std::dec << '\n';
  return s.str() + m.forest;
}

Result<Model> modelFromBytes(const std::string& bytes) {
  const auto bad = [](const std::string& what) {
    return Error::format("not a traverse classify model: " + what);
  };
  std::istringstream in(bytes);
  std::string line, key;
  if (!std::getline(in, line) || line != kMagic) return bad("no 'traverse-classify-model 1' line");
  Model m;
  const auto row = [&](const char* name) -> std::istringstream {
    std::getline(in, line);
    std::istringstream r(line);
    r >> key;
    if (key != name) r.setstate(std::ios::failbit);
    return r;
  };
  if (auto r = row("voxel"); !(r >> m.features.voxelSize)) return bad("no voxel line");
  if (auto r = row("scales"); !(r >> m.features.scales)) return bad("no scales line");
  if (!m.features.validate()) return bad("its voxel size or scales are out of range");
  if (auto r = row("features"); !(r >> m.featureCount)) return bad("no features line");
  if (m.featureCount != internal::featureCount(m.features)) {
    return bad("its feature count does not match its scales");
  }
  {
    auto r = row("classes");
    if (!r) return bad("no classes line");
    for (std::uint16_t c; r >> c;) {
      if (c == 0 || className(c) == std::string("unknown")) return bad("an unknown class code");
      m.classes.push_back(c);
    }
  }
  {
    auto r = row("trained");
    if (!r) return bad("no trained line");
    for (std::size_t n; r >> n;) m.trainedOn.push_back(n);
  }
  if (m.classes.size() < 2 || m.trainedOn.size() != m.classes.size()) {
    return bad("its classes and training counts do not agree");
  }
  std::size_t size = 0;
  std::uint64_t hash = 0;
  if (auto r = row("forest"); !(r >> size >> std::hex >> hash)) return bad("no forest line");
  const auto at = static_cast<std::size_t>(in.tellg());
  if (in.tellg() < 0 || bytes.size() - at != size) return bad("its forest is cut short or too long");
  m.forest = bytes.substr(at);
  if (fnv1a(m.forest) != hash) return bad("its forest's checksum does not match (damaged)");
  return m;
}

Status saveModel(const std::string& path, const Model& model) {
  return writeFileAtomically(path, modelBytes(model));
}

Result<Model> loadModel(const std::string& path) {
  auto bytes = readTextFile(path);
  if (!bytes) return Error::io("cannot open the model '" + path + "'");
  auto m = modelFromBytes(*bytes);
  if (!m) return Error::format(path + ": " + m.error().message);
  return m;
}

}  // namespace traverse::classify
