#include "labels/LabelScore.hpp"

#include <algorithm>
#include <cmath>

#include "spatial/PointGrid.hpp"

namespace traverse::labels {

Label labelOfSurface(std::uint16_t surfaceClass) {
  // The simulator's SurfaceClass codes (sim/Scene.hpp); a test checks they still agree.
  switch (surfaceClass) {
    case 1:
      return Label::Floor;
    case 2:
      return Label::Ceiling;
    case 3:  // wall
    case 5:  // door: a closed leaf in the wall
    case 6:  // window
    case 7:  // glass wall
      return Label::Wall;
    case 4:
      return Label::Pillar;
    case 8:  // furniture
    case 9:  // person
      return Label::Clutter;
    default:
      return Label::Unknown;
  }
}

Result<Transferred> transferLabels(const PointCloud& reference, const PointCloud& cloud,
                                   double maxDistance) {
  return transferLabels(reference, cloud, maxDistance, [](std::uint16_t c) {
    return static_cast<std::uint16_t>(labelOfSurface(c));
  });
}

Result<Transferred> transferLabels(const PointCloud& reference, const PointCloud& cloud,
                                   double maxDistance,
                                   const std::function<std::uint16_t(std::uint16_t)>& codeOf) {
  if (!(maxDistance > 0) || !std::isfinite(maxDistance)) {
    return Error::invalid("the label transfer distance must be a finite number > 0");
  }
  if (reference.empty() || !reference.has(kLabel)) {
    return Error::invalid("the reference cloud has no labelled points");
  }
  // The reference in the cloud's local frame (float offsets from the cloud's origin).
  const Eigen::Vector3f shift = (reference.origin - cloud.origin).cast<float>();
  std::vector<Eigen::Vector3f> ref(reference.size());
  for (std::size_t i = 0; i < ref.size(); ++i) ref[i] = reference.positions[i] + shift;
  const spatial::PointGrid grid(ref, static_cast<float>(maxDistance));
  Transferred t;
  t.truth.assign(cloud.size(), static_cast<std::uint16_t>(Label::Unknown));
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const std::int64_t j = grid.nearest(cloud.positions[i], static_cast<float>(maxDistance));
    if (j >= 0) t.truth[i] = codeOf(reference.label[j]);
    t.unknown += t.truth[i] == static_cast<std::uint16_t>(Label::Unknown);
  }
  return t;
}

Result<LabelScore> scoreLabels(const std::vector<std::uint16_t>& truth,
                               const std::vector<std::uint16_t>& label) {
  std::vector<std::uint16_t> codes;
  for (const Label l : kLabels) codes.push_back(static_cast<std::uint16_t>(l));
  auto c = scoreCodes(truth, label, codes);
  if (!c) return c.error();
  LabelScore s;
  std::copy(c->classes.begin(), c->classes.end(), s.classes.begin());
  s.meanIou = c->meanIou;
  s.scored = c->scored;
  s.unknown = c->unknown;
  s.accuracy = c->accuracy;
  return s;
}

Result<CodeScore> scoreCodes(const std::vector<std::uint16_t>& truth,
                             const std::vector<std::uint16_t>& label,
                             const std::vector<std::uint16_t>& codes) {
  if (truth.size() != label.size()) {
    return Error::invalid("the truth and the labels differ in their number of points");
  }
  std::vector<int> index(65536, -1);  // code -> position in `codes`
  CodeScore s;
  s.classes.resize(codes.size());
  for (std::size_t k = 0; k < codes.size(); ++k) {
    s.classes[k].label = static_cast<Label>(codes[k]);
    index[codes[k]] = static_cast<int>(k);
  }
  std::size_t right = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const int t = truth[i] == 0 ? -1 : index[truth[i]];
    if (t < 0) {
      ++s.unknown;
      continue;
    }
    ++s.scored;
    const int l = label[i] == 0 ? -1 : index[label[i]];
    if (l == t) {
      ++s.classes[t].truePositive;
      ++right;
      continue;
    }
    ++s.classes[t].falseNegative;
    if (l >= 0) ++s.classes[l].falsePositive;
  }
  if (s.scored == 0) return Error::invalid("no point has a known truth label to score");
  double sum = 0;
  int present = 0;
  for (auto& c : s.classes) {
    const std::size_t all = c.truePositive + c.falsePositive + c.falseNegative;
    c.present = c.truePositive + c.falseNegative > 0;
    if (all > 0) c.iou = double(c.truePositive) / double(all);
    if (!c.present) continue;
    sum += c.iou;
    ++present;
  }
  s.meanIou = present ? sum / present : 0.0;
  s.accuracy = double(right) / double(s.scored);
  return s;
}

}  // namespace traverse::labels
