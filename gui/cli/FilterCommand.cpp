// traverse filter IN --out OUT [--range ...] [--box ...] [--voxel ...] ... | --reflections:
// filters applied to a cloud file, in the order given.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <sstream>
#include <nlohmann/json.hpp>
#include <ostream>

#include "cli/Command.hpp"
#include "cli/InputCloud.hpp"
#include "filters/CloudFilters.hpp"
#include "filters/Normals.hpp"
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

// "1,2.5,3" -> {1, 2.5, 3}; words (nearest, quadric) go to `words`.
Result<std::vector<double>> numbers(const std::string& flag, const std::string& text,
                                    std::vector<std::string>* words = nullptr) {
  std::vector<double> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    double v = 0;
    if (parseNumber(item, v)) {
      out.push_back(v);
    } else if (words && !item.empty() && std::isalpha(static_cast<unsigned char>(item[0]))) {
      words->push_back(item);
    } else {
      return Error::invalid("--" + flag + " " + text + ": '" + item + "' is not a number");
    }
  }
  return out;
}

const std::map<std::string, filters::FilterStep::Kind>& stepFlags() {
  using K = filters::FilterStep::Kind;
  static const std::map<std::string, K> flags = {
      {"range", K::kRange},   {"box", K::kBox},       {"voxel", K::kVoxel},
      {"sor", K::kStatistical}, {"radius", K::kRadius}, {"mls", K::kMls},
      {"spacing", K::kSpacing}, {"random", K::kRandom}};
  return flags;
}

// The filter steps in the order of the command line.
Result<std::vector<filters::FilterStep>> parseSteps(const Args& args) {
  std::vector<filters::FilterStep> steps;
  Eigen::Vector3d gridOrigin = Eigen::Vector3d::Zero();
  if (const auto g = args.value("grid-origin")) {
    auto v = numbers("grid-origin", *g);
    if (!v) return v.error();
    if (v->size() != 3) return Error::invalid("--grid-origin takes X,Y,Z in metres");
    gridOrigin = {(*v)[0], (*v)[1], (*v)[2]};
  }
  std::uint64_t seed = 1;
  if (const auto sd = args.value("seed")) {
    double v = 0;
    if (!parseNumber(*sd, v) || v < 0 || v != std::floor(v))
      return Error::invalid("--seed takes a whole number");
    seed = static_cast<std::uint64_t>(v);
  }
  for (const auto& [flag, text] : args.ordered()) {
    const auto kind = stepFlags().find(flag);
    if (kind == stepFlags().end()) continue;
    filters::FilterStep step;
    step.kind = kind->second;
    std::vector<std::string> words;
    auto v = numbers(flag, text, &words);
    if (!v) return v.error();
    step.values = *v;
    step.gridOrigin = gridOrigin;
    step.seed = seed;
    for (const auto& w : words) {
      if (step.kind == filters::FilterStep::Kind::kVoxel && w == "nearest") {
        step.voxelPoint = filters::VoxelPoint::kNearestReal;
      } else if (step.kind == filters::FilterStep::Kind::kVoxel && w == "centroid") {
        step.voxelPoint = filters::VoxelPoint::kCentroid;
      } else if (step.kind == filters::FilterStep::Kind::kMls && w == "quadric") {
        step.quadric = true;
      } else if (step.kind == filters::FilterStep::Kind::kMls && w == "plane") {
        step.quadric = false;
      } else {
        return Error::invalid("--" + flag + " " + text + ": '" + w + "' is not an option of it");
      }
    }
    if (auto st = step.validate(); !st) return Error::invalid("--" + flag + ": " + st.error().message);
    steps.push_back(step);
  }
  return steps;
}

std::string thousands(std::size_t n) {
  std::string s = std::to_string(n);
  for (int i = static_cast<int>(s.size()) - 3; i > 0; i -= 3) s.insert(static_cast<std::size_t>(i), ",");
  return s;
}

int runSteps(const Args& args, PointCloud cloud, const std::vector<filters::FilterStep>& steps,
             const std::string& out, Context& ctx) {
  const std::string in = args.positional().front();
  filters::SensorOrigins sensors;
  const bool ranged = std::any_of(steps.begin(), steps.end(), [](const auto& s) {
    return s.kind == filters::FilterStep::Kind::kRange;
  });
  if (ranged) {
    const std::string besideIn =
        (std::filesystem::path(in).parent_path() / "posetree.json").string();
    const auto posesPath = args.value("poses");
    if (posesPath || (cloud.has(kPoseId) && std::filesystem::exists(besideIn))) {
      if (!cloud.has(kPoseId)) {
        return fail(ctx, kName, in + " has no pose_id field: the range from --poses needs the "
                                     "pose that measured each point");
      }
      auto poses = readPoses(posesPath.value_or(besideIn));
      if (!poses) return fail(ctx, kName, poses.error().message);
      for (const auto& [id, p] : *poses) sensors.byPose[id] = p.cast<double>();
      ctx.out << "range: measured from the sensor positions of "
              << posesPath.value_or(besideIn) << "\n";
    } else {
      ctx.out << "range: measured from the origin (0, 0, 0): the cloud has no pose tree\n";
    }
  }
  std::vector<filters::StepReport> report;
  auto result = filters::runFilters(std::move(cloud), steps, sensors, &report, ctx.progress);
  if (!result) return fail(ctx, kName, result.error());
  for (const auto& r : report) {
    ctx.out << r.step << ": kept " << thousands(r.kept) << " of " << thousands(r.in)
            << " points\n";
  }
  if (auto st = writeCloudFile(out, *result, {}, ctx.progress); !st) {
    return fail(ctx, kName, st.error());
  }
  ctx.out << "wrote " << thousands(result->size()) << " points: " << out << "\n";
  return kExitOk;
}

int runFilter(const Args& args, Context& ctx) {
  if (args.positional().size() != 1) return fail(ctx, kName, "give one cloud file IN", kExitUsage);
  const auto out = args.value("out");
  if (!out || out->empty()) return fail(ctx, kName, "give --out FILE", kExitUsage);
  auto steps = parseSteps(args);
  if (!steps) return fail(ctx, kName, steps.error().message, kExitUsage);
  const bool reflections = args.has("reflections");
  if (steps->empty() && !reflections) {
    return fail(ctx, kName,
                "name a filter: --range, --box, --voxel, --sor, --radius, --mls, --spacing, "
                "--random or --reflections",
                kExitUsage);
  }
  if (!steps->empty() && reflections) {
    return fail(ctx, kName, "run --reflections on its own (it writes two clouds)", kExitUsage);
  }
  auto cloud = readInputCloud(args.positional().front(), "to filter", ctx.progress);
  if (!cloud) return fail(ctx, kName, cloud.error().message);
  if (reflections) return runReflections(args, *cloud, *out, ctx);
  return runSteps(args, std::move(*cloud), *steps, *out, ctx);
}

// traverse normals IN --out OUT [--poses posetree.json] [--voxel M] [--scales N]
int runNormals(const Args& args, Context& ctx) {
  constexpr const char* kNormals = "normals";
  if (args.positional().size() != 1) return fail(ctx, kNormals, "give one cloud file IN", kExitUsage);
  const auto out = args.value("out");
  if (!out || out->empty()) return fail(ctx, kNormals, "give --out FILE", kExitUsage);
  filters::NormalSettings settings;
  double scales = settings.scales;
  if (!numberOption(args, "voxel", settings.finestVoxel, ctx, kNormals) ||
      !numberOption(args, "scales", scales, ctx, kNormals)) {
    return kExitUsage;
  }
  settings.scales = static_cast<int>(scales);
  const auto resolved = cloudPathOf(args.positional().front());  // a cloud or a SLAM folder
  if (!resolved) return fail(ctx, kNormals, resolved.error().message);
  const std::string in = *resolved;  // the poses beside it are the SLAM run's
  auto cloud = readInputCloud(in, "to estimate normals of", ctx.progress);
  if (!cloud) return fail(ctx, kNormals, cloud.error().message);
  std::map<std::uint32_t, Eigen::Vector3d> sensors;
  const std::string besideIn = (std::filesystem::path(in).parent_path() / "posetree.json").string();
  const auto posesPath = args.value("poses");
  if (posesPath || (cloud->has(kPoseId) && std::filesystem::exists(besideIn))) {
    if (!cloud->has(kPoseId)) {
      return fail(ctx, kNormals, in + " has no pose_id field: orienting by --poses needs the "
                                      "pose that measured each point");
    }
    auto poses = readPoses(posesPath.value_or(besideIn));
    if (!poses) return fail(ctx, kNormals, poses.error().message);
    for (const auto& [id, p] : *poses) sensors[id] = p.cast<double>();
  }
  auto report = filters::estimateNormals(*cloud, sensors, settings, ctx.progress);
  if (!report) return fail(ctx, kNormals, report.error());
  if (auto st = writeCloudFile(*out, *cloud, {}, ctx.progress); !st) {
    return fail(ctx, kNormals, st.error());
  }
  std::size_t with = 0;
  for (auto c : report->pointsPerScale) with += c;
  ctx.out << "normals: " << thousands(with) << " of " << thousands(cloud->size())
          << " points, oriented "
          << (report->towardsSensors ? "towards the sensor that measured each"
                                     : "away from the centre of the cloud's box")
          << "\n  points per scale (voxel):";
  double voxel = settings.finestVoxel;
  for (auto c : report->pointsPerScale) {
    ctx.out << " " << voxel * 100 << " cm " << thousands(c) << ";";
    voxel *= 2;
  }
  ctx.out << " less certain than " << settings.angleError << " rad: " << thousands(report->unflat)
          << "\n  wrote " << *out << " (nx ny nz per point)\n";
  return kExitOk;
}

}  // namespace

std::vector<Command> filterCommands() {
  Command c;
  c.name = kName;
  c.summary = "filter a cloud: range, box, voxel, outliers, MLS, subsampling, reflections";
  c.help =
      "Usage: traverse filter IN --out OUT [STEP...]   (steps run in the order given)\n"
      "       traverse filter IN --out OUT --reflections [--poses posetree.json]\n\n"
      "Steps (stdout says how many points each kept):\n"
      "  --range MIN,MAX       keep points MIN..MAX metres from the sensor: from each point's\n"
      "                        pose when the cloud has pose ids and a pose tree (--poses, or\n"
      "                        posetree.json beside IN), else from the origin\n"
      "  --box X0,Y0,Z0,X1,Y1,Z1  keep points inside the box (world coordinates, metres)\n"
      "  --voxel M[,nearest]   one point per M-metre cell: the centroid of its points, or with\n"
      "                        ',nearest' the real point nearest it; cells are counted from\n"
      "                        --grid-origin X,Y,Z (default 0,0,0)\n"
      "  --sor K,SIGMA         statistical outliers: drop points whose mean distance to their K\n"
      "                        nearest neighbours exceeds the mean by SIGMA standard deviations\n"
      "  --radius R,MIN        drop points with fewer than MIN other points within R metres\n"
      "  --mls R[,quadric]     moving least squares: project each point onto the plane (or the\n"
      "                        quadric) fitted to its neighbours within R metres\n"
      "  --spacing M           keep a point only if no kept point lies within M metres\n"
      "  --random N|F          keep N points, or the fraction F (0 < F < 1), drawn at random\n"
      "                        (--seed S, default 1)\n\n"
      "  --reflections  find glass and mirror panes (surfaces the sensor's beams pass) and\n"
      "                 move every point that is only the mirror image of a surface seen\n"
      "                 directly into OUT's sibling NAME_reflections.EXT; the panes' own\n"
      "                 returns and what was seen through them stay in OUT. IN needs the\n"
      "                 pose that measured each point (pose_id: a SLAM result's cloud.ply)\n"
      "  --poses FILE   the pose tree with each pose's position (default: posetree.json\n"
      "                 beside IN)\n"
      "  --out OUT      the filtered cloud (.ply .pcd .las .xyz .csv)\n";
  c.flags.switches = {"reflections"};
  c.flags.options = {"out",    "poses",  "range",   "box",    "voxel",       "sor",
                     "radius", "mls",    "spacing", "random", "grid-origin", "seed"};
  c.run = runFilter;
  Command nc;
  nc.name = "normals";
  nc.summary = "surface normals with a neighbourhood chosen per point, oriented";
  nc.help =
      "Usage: traverse normals IN --out OUT [--poses posetree.json] [--voxel M] [--scales N]\n\n"
      "Each point's normal comes from the finest neighbourhood (voxel blocks of M, 2M, 4M ...\n"
      "metres) that is plane-like and whose normal is certain against the local noise\n"
      "(docs/filters.md). Oriented towards the sensor that measured each point when IN has\n"
      "pose ids and a pose tree (--poses, or posetree.json beside IN), else away from the\n"
      "centre of the cloud's box. OUT (.ply .pcd .xyz .csv) gets nx ny nz per point.\n\n"
      "  --voxel M    the finest voxel (default 0.02 m)\n"
      "  --scales N   how many scales, each twice the last (default 5)\n";
  nc.flags.options = {"out", "poses", "voxel", "scales"};
  nc.run = runNormals;
  return {c, nc};
}

}  // namespace traverse::cli
