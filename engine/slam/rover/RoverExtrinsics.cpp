#include "slam/rover/RoverExtrinsics.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

namespace traverse::slam::rover::internal {
namespace {

using nlohmann::json;

// tf2 frame ids carry no leading slash; tf1-era bags wrote "/base_link".
std::string frameId(const std::string& id) {
  return id.rfind('/', 0) == 0 ? id.substr(1) : id;
}

Eigen::Isometry3d isometry(const Eigen::Vector3d& t, const Eigen::Quaterniond& q) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translate(t);
  T.rotate(q.normalized());
  return T;
}

bool same(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  const Eigen::Quaterniond qa(a.linear()), qb(b.linear());
  return (a.translation() - b.translation()).norm() < 1e-6 && qa.angularDistance(qb) < 1e-6;
}

// `j` as n finite numbers, or nothing.
std::optional<std::vector<double>> numbers(const json& j, std::size_t n) {
  if (!j.is_array() || j.size() != n) return std::nullopt;
  std::vector<double> out;
  for (const auto& v : j) {
    if (!v.is_number() || !std::isfinite(v.get<double>())) return std::nullopt;
    out.push_back(v.get<double>());
  }
  return out;
}

// One entry of a rig file's "frames" list; the error is the reason, not a sentence.
Result<FrameLink> frameLink(const json& f) {
  if (!f.is_object() || !f.contains("frame") || !f["frame"].is_string() || !f.contains("parent") ||
      !f["parent"].is_string()) {
    return Error::format("a frame needs the strings \"frame\" and \"parent\"");
  }
  FrameLink link{frameId(f["parent"].get<std::string>()), frameId(f["frame"].get<std::string>())};
  const json p = f.value("parentFromFrame", json());
  const auto t = numbers(p.value("translation", json()), 3);
  const auto q = numbers(p.value("quaternion", json()), 4);
  if (!p.is_object() || !t || !q) {
    return Error::format("frame " + link.child +
                         " needs \"parentFromFrame\": {\"translation\": "
                         "[x, y, z], \"quaternion\": [x, y, z, w]}");
  }
  const Eigen::Quaterniond rotation((*q)[3], (*q)[0], (*q)[1], (*q)[2]);
  if (std::abs(rotation.norm() - 1.0) > 1e-3) {
    return Error::format("frame " + link.child + "'s quaternion is not of unit length");
  }
  link.parentFromChild = isometry({(*t)[0], (*t)[1], (*t)[2]}, rotation);
  return link;
}

// The frame and its ancestors up to the root, each with T_ancestor_frame (itself first).
std::vector<std::pair<std::string, Eigen::Isometry3d>> ancestry(
    const std::map<std::string, const FrameLink*>& up, const std::string& frame) {
  std::vector<std::pair<std::string, Eigen::Isometry3d>> out{
      {frame, Eigen::Isometry3d::Identity()}};
  for (std::size_t guard = 0; guard < up.size(); ++guard) {  // a cycle ends the walk
    const auto it = up.find(out.back().first);
    if (it == up.end()) break;
    out.emplace_back(it->second->parent, it->second->parentFromChild * out.back().second);
  }
  return out;
}

std::string describe(const Eigen::Isometry3d& T) {
  const Eigen::AngleAxisd r(T.linear());
  const Eigen::Vector3d& t = T.translation();
  char buf[160];
  std::snprintf(buf, sizeof buf, "T_h_v = (%.3f, %.3f, %.3f) m, %.1f deg about (%.2f, %.2f, %.2f)",
                t.x(), t.y(), t.z(), r.angle() * 180 / M_PI, r.axis().x(), r.axis().y(),
                r.axis().z());
  return buf;
}

struct Found {
  Eigen::Isometry3d T;
  std::string source;
};

// The chain through /tf_static, else through /tf_static and the unchanging /tf links.
Result<Found> fromTf(const StaticTransforms& tf, const ScannerFrames& f) {
  if (auto T = chainBetween(tf.tfStatic(), f.horizontal, f.vertical)) {
    return Found{*T, "/tf_static in the bag"};
  }
  auto links = tf.tfStatic();
  const auto more = tf.unchangingTf();
  links.insert(links.end(), more.begin(), more.end());
  auto T = chainBetween(links, f.horizontal, f.vertical);
  if (!T) return T.error();
  return Found{
      *T, tf.tfStatic().empty() ? "static /tf in the bag" : "/tf_static and static /tf in the bag"};
}

// rig.json beside the bag: nothing when there is none, else its chain or why it has none.
std::optional<Result<Eigen::Isometry3d>> besideRig(const std::string& path,
                                                   const ScannerFrames& f) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return std::nullopt;
  auto links = readRigFile(path);
  if (!links) return Result<Eigen::Isometry3d>(links.error());
  auto T = chainBetween(*links, f.horizontal, f.vertical);
  if (T) return T;
  const std::string why = T.error().message;
  return Result<Eigen::Isometry3d>(
      Error::format("rig file " + path + " is not a Traverse rig of this recording (" + why + ")"));
}

void warn(Extrinsics& e, const Progress& progress, const std::string& message) {
  e.warnings.push_back(message);
  progress.warn(message);
}

Result<Extrinsics> fromRigFlag(const std::string& path, const std::vector<FrameLink>& links,
                               const ScannerFrames& f) {
  auto T = chainBetween(links, f.horizontal, f.vertical);
  if (!T) {
    return Error::format("rig file " + path + " does not give the scanners' extrinsics (" +
                         T.error().message + ", the LaserScans' frames)");
  }
  return Extrinsics{*T, "--rig " + path, {}};
}

// The bag's transforms, with a word on a rig.json beside it that is foreign or disagrees.
Extrinsics fromBag(const Found& found, const std::optional<Result<Eigen::Isometry3d>>& beside,
                   const Progress& progress) {
  Extrinsics e{found.T, found.source, {}};
  if (beside && !*beside) {
    const std::string used = "the vertical scanner's extrinsics are from " + e.source;
    warn(e, progress,
         beside->error().message + " and is ignored: " + used + ", " + describe(found.T));
  } else if (beside && !same(**beside, found.T)) {
    warn(e, progress,
         "rig.json beside the bag (" + describe(**beside) + ") differs from " + e.source +
             ", which is used (" + describe(found.T) + ")");
  }
  return e;
}

Extrinsics fallback(const std::string& bagName, const ScannerFrames& f,
                    const std::optional<Result<Eigen::Isometry3d>>& beside,
                    const Progress& progress) {
  const Eigen::Isometry3d T =
      isometry({0.10, 0.0, -0.05},
               Eigen::Quaterniond(Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitY())));
  Extrinsics e{T, "seed-003 build default", {}};
  const std::string noTf =
      bagName + " has no /tf_static chain from " + f.horizontal + " to " + f.vertical;
  const std::string used =
      "the vertical scanner's extrinsics are the seed-003 build default, " + describe(T);
  warn(e, progress,
       beside ? beside->error().message + " and is ignored, and " + noTf + ": " + used
              : noTf + " and no rig.json beside it: " + used);
  return e;
}

}  // namespace

void StaticTransforms::add(const msg::TFMessage& message, bool fromTfStatic) {
  for (const auto& t : message.transforms) {
    const auto& p = t.transform.translation;
    const auto& o = t.transform.rotation;
    const Eigen::Quaterniond q(o.w, o.x, o.y, o.z);
    if (!(q.norm() > 1e-6) || !std::isfinite(p.x + p.y + p.z)) continue;  // not a transform
    FrameLink link{frameId(t.header.frameId), frameId(t.childFrameId),
                   isometry({p.x, p.y, p.z}, q)};
    if (fromTfStatic) {
      static_.push_back(std::move(link));
      continue;
    }
    auto [it, inserted] = tf_.try_emplace({link.parent, link.child}, Seen{link});
    if (!inserted)
      it->second.changed |= !same(it->second.link.parentFromChild, link.parentFromChild);
  }
}

std::vector<FrameLink> StaticTransforms::unchangingTf() const {
  std::vector<FrameLink> out;
  for (const auto& [key, seen] : tf_) {
    if (!seen.changed) out.push_back(seen.link);
  }
  return out;
}

Result<std::vector<FrameLink>> readRigFile(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    return Error::io("rig file " + path + " does not exist");
  }
  std::ifstream in(path);
  if (!in) return Error::io("rig file " + path + " cannot be read");
  const json rig = json::parse(in, nullptr, false);
  if (rig.is_discarded()) return Error::format("rig file " + path + " is not JSON");
  if (!rig.is_object() || !rig.contains("frames") || !rig["frames"].is_array()) {
    return Error::format("rig file " + path +
                         " is not a Traverse rig (it has no \"frames\" "
                         "list; see docs/rig.md)");
  }
  std::vector<FrameLink> links;
  for (const auto& f : rig["frames"]) {
    auto link = frameLink(f);
    if (!link) {
      return Error::format("rig file " + path + " is not a Traverse rig (" + link.error().message +
                           ")");
    }
    links.push_back(std::move(*link));
  }
  return links;
}

Result<Eigen::Isometry3d> chainBetween(const std::vector<FrameLink>& links, const std::string& from,
                                       const std::string& to) {
  std::map<std::string, const FrameLink*> up;  // child -> its link; a later one replaces
  for (const auto& l : links) up[l.child] = &l;
  const auto a = ancestry(up, from), b = ancestry(up, to);
  for (const auto& [ancestor, T_ancestor_to] : b) {
    for (const auto& [other, T_ancestor_from] : a) {
      if (other == ancestor) return T_ancestor_from.inverse() * T_ancestor_to;
    }
  }
  return Error::format("no chain of frames joins " + from + " and " + to);
}

Result<Extrinsics> chooseExtrinsics(const SlamConfig& c,
                                    const std::optional<std::vector<FrameLink>>& explicitRig,
                                    const ScannerFrames& scans, const StaticTransforms& tf,
                                    const Progress& progress) {
  const ScannerFrames frames{frameId(scans.horizontal), frameId(scans.vertical)};
  if (explicitRig) return fromRigFlag(c.rigPath, *explicitRig, frames);
  const auto path = (std::filesystem::path(c.bagPath).parent_path() / "rig.json").string();
  const auto beside = besideRig(path, frames);
  if (auto found = fromTf(tf, frames)) return fromBag(*found, beside, progress);
  if (beside && *beside) return Extrinsics{**beside, "rig.json beside the bag (" + path + ")", {}};
  const std::string name = std::filesystem::path(c.bagPath).filename().string();
  return fallback(name, frames, beside, progress);
}

}  // namespace traverse::slam::rover::internal
