// traverse filter IN --out OUT --reflections: filters applied to a cloud file.
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <ostream>

#include "cli/Command.hpp"
#include "filters/Reflections.hpp"
#include "io/cloud/CloudFile.hpp"

namespace traverse::cli {
namespace {

constexpr const char* kName = "filter";

// Pose id -> sensor position, from a SLAM result's posetree.json.
Result<std::map<std::uint32_t, Eigen::Vector3f>> readPoses(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Error::io(path + ": cannot be read (the pose tree names each point's pose)");
  const auto j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.contains("keyframes") || !j["keyframes"].is_array()) {
    return Error::format(path + ": not a pose tree (JSON with a keyframes list)");
  }
  std::map<std::uint32_t, Eigen::Vector3f> out;
  for (const auto& k : j["keyframes"]) {
    const auto id = k.find("id");
    const auto p = k.find("position");
    if (id == k.end() || p == k.end() || !id->is_number_unsigned() || !p->is_array() ||
        p->size() != 3 || !(*p)[0].is_number()) {
      return Error::format(path + ": a keyframe lacks its id or position");
    }
    out[id->get<std::uint32_t>()] = {(*p)[0].get<float>(), (*p)[1].get<float>(),
                                     (*p)[2].get<float>()};
  }
  return out;
}

// The reflections' file beside OUT: dir/name_reflections.ext.
std::string reflectionsPath(const std::string& out) {
  const std::filesystem::path p(out);
  return (p.parent_path() / (p.stem().string() + "_reflections" + p.extension().string())).string();
}

int runReflections(const Args& args, const PointCloud& cloud, const std::string& out,
                   Context& ctx) {
  const std::string in = args.positional().front();
  if (!cloud.has(kPoseId)) {
    return fail(ctx, kName,
                in + " has no pose_id field: --reflections needs the pose that "
                     "measured each point (a SLAM result's cloud.ply)");
  }
  const std::string posesPath = args.value("poses").value_or(
      (std::filesystem::path(in).parent_path() / "posetree.json").string());
  auto poses = readPoses(posesPath);
  if (!poses) return fail(ctx, kName, poses.error().message);
  std::vector<Eigen::Vector3f> origins;
  std::map<std::uint32_t, std::uint32_t> slot;
  for (const auto& [id, p] : *poses) {
    slot[id] = static_cast<std::uint32_t>(origins.size());
    origins.push_back((p.cast<double>() - cloud.origin).cast<float>());
  }
  std::vector<std::uint32_t> originOf(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto it = slot.find(cloud.poseId[i]);
    if (it == slot.end()) {
      return fail(ctx, kName,
                  in + ": point " + std::to_string(i) + " names pose " +
                      std::to_string(cloud.poseId[i]) + ", which " + posesPath + " lacks");
    }
    originOf[i] = it->second;
  }
  filters::ReflectionSettings rs;
  rs.minOriginSpan = 2;  // origins are keyframes here (about 1 s or 1 m apart), not sweeps
  auto found = filters::findReflections(cloud.positions, origins, originOf, rs, ctx.progress);
  if (!found) return fail(ctx, kName, found.error());
  PointCloud kept, moved;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    (found->reflection[i] ? moved : kept).pushFrom(cloud, i);
  }
  kept.origin = moved.origin = cloud.origin;
  const std::string movedPath = reflectionsPath(out);
  if (auto st = writeCloudFile(out, kept, {}, ctx.progress); !st)
    return fail(ctx, kName, st.error());
  if (auto st = writeCloudFile(movedPath, moved); !st) return fail(ctx, kName, st.error());
  ctx.out << "reflections: " << found->reflections << " of " << cloud.size()
          << " points are mirror images behind " << found->panes.size() << " glass panes\n";
  for (const auto& g : found->panes) {
    ctx.out << "  pane: normal (" << g.normal.x() << ", " << g.normal.y() << ", " << g.normal.z()
            << "), d " << g.d << " m, " << g.area << " m2, " << g.reflections << " of "
            << g.seenThrough << " points behind it moved\n";
  }
  ctx.out << "  kept " << kept.size() << " points: " << out << "\n  moved " << moved.size()
          << " points: " << movedPath << "\n";
  return kExitOk;
}

int runFilter(const Args& args, Context& ctx) {
  if (args.positional().size() != 1) return fail(ctx, kName, "give one cloud file IN", kExitUsage);
  const auto out = args.value("out");
  if (!out || out->empty()) return fail(ctx, kName, "give --out FILE", kExitUsage);
  if (!args.has("reflections")) {
    return fail(ctx, kName, "name a filter: --reflections", kExitUsage);
  }
  auto cloud = readCloudFile(args.positional().front(), ctx.progress);
  if (!cloud) return fail(ctx, kName, cloud.error().message);
  return runReflections(args, *cloud, *out, ctx);
}

}  // namespace

std::vector<Command> filterCommands() {
  Command c;
  c.name = kName;
  c.summary = "filter a cloud: reflection ghosts behind glass";
  c.help =
      "Usage: traverse filter IN --out OUT --reflections [--poses posetree.json]\n\n"
      "  --reflections  find glass and mirror panes (surfaces the sensor's beams pass) and\n"
      "                 move every point that is only the mirror image of a surface seen\n"
      "                 directly into OUT's sibling NAME_reflections.EXT; the panes' own\n"
      "                 returns and what was seen through them stay in OUT. IN needs the\n"
      "                 pose that measured each point (pose_id: a SLAM result's cloud.ply)\n"
      "  --poses FILE   the pose tree with each pose's position (default: posetree.json\n"
      "                 beside IN)\n"
      "  --out OUT      the filtered cloud (.ply .pcd .las .xyz .csv)\n";
  c.flags.switches = {"reflections"};
  c.flags.options = {"out", "poses"};
  c.run = runFilter;
  return {c};
}

}  // namespace traverse::cli
