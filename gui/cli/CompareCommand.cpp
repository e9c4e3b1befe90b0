// traverse compare A B --out stats.json [--register] [--model nearest|plane|quadric]
//                      [--cloud OUT.ply] [--max-distance M] [--bins N]
//                      [--m3c2 NORMAL_R,PROJ_R,DEPTH [--m3c2-cloud OUT.ply]]
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>

#include "cli/Command.hpp"
#include "cli/InputCloud.hpp"
#include "compare/CompareJson.hpp"
#include "compare/DistanceStats.hpp"
#include "compare/M3c2.hpp"
#include "compare/Distances.hpp"
#include "compare/Registration.hpp"
#include "core/AtomicFile.hpp"
#include "io/cloud/CloudFile.hpp"

namespace traverse::cli {
namespace {

constexpr const char* kName = "compare";

// --m3c2 NORMAL_R,PROJ_R,DEPTH: three radii/lengths in metres.
bool m3c2Option(const Args& args, Context& ctx, compare::M3c2Settings& m) {
  const auto text = args.value("m3c2");
  if (!text) return true;
  double v[3] = {0, 0, 0};
  std::stringstream in(*text);
  std::string part;
  int k = 0;
  while (std::getline(in, part, ',')) {
    if (k == 3 || !parseNumber(part, v[k])) k = 4;
    if (k == 4) break;
    ++k;
  }
  if (k != 3) {
    return fail(ctx, kName, "--m3c2 needs NORMAL_R,PROJ_R,DEPTH in metres, not '" + *text + "'",
                kExitUsage), false;
  }
  m.normalRadius = v[0];
  m.projectionRadius = v[1];
  m.maxDepth = v[2];
  if (!numberOption(args, "core-spacing", m.coreSpacing, ctx, kName) ||
      !numberOption(args, "registration-error", m.registrationError, ctx, kName)) {
    return false;
  }
  if (auto st = m.validate(); !st) return fail(ctx, kName, st.error().message, kExitUsage), false;
  return true;
}

nlohmann::json m3c2Json(const compare::M3c2Result& r, const compare::M3c2Settings& s) {
  std::vector<float> d;
  double lod = 0.0;
  for (std::size_t c = 0; c < r.cores.size(); ++c) {
    if (std::isnan(r.cores.scalar[c])) continue;
    d.push_back(r.cores.scalar[c]);
    lod += r.lod[c];
  }
  nlohmann::json j = {{"normal_radius", s.normalRadius}, {"projection_radius", s.projectionRadius},
                      {"max_depth", s.maxDepth},         {"core_spacing", s.coreSpacing},
                      {"registration_error", s.registrationError},
                      {"cores", r.cores.size()},         {"measured", r.measured},
                      {"significant", r.significantCount}};
  if (d.empty()) return j;
  double mean = 0.0;
  for (const float v : d) mean += v;
  mean /= double(d.size());
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  j["mean"] = mean;
  j["median"] = d[d.size() / 2];
  j["mean_lod95"] = lod / double(r.measured);
  return j;
}

bool readSettings(const Args& args, Context& ctx, compare::DistanceSettings& d,
                  compare::StatsSettings& st, compare::RegistrationSettings& r) {
  if (const auto m = args.value("model")) {
    auto model = compare::parseDistanceModel(*m);
    if (!model) return fail(ctx, kName, model.error().message, kExitUsage), false;
    d.model = *model;
  }
  double maxDistance = -1, bins = st.bins, neighbours = d.neighbours;
  if (!numberOption(args, "max-distance", maxDistance, ctx, kName, false) ||
      !numberOption(args, "bins", bins, ctx, kName) ||
      !numberOption(args, "neighbours", neighbours, ctx, kName) ||
      !numberOption(args, "max-correspondence", r.maxCorrespondence, ctx, kName, false)) {
    return false;
  }
  if (args.has("max-distance")) d.maxDistance = maxDistance;
  st.bins = static_cast<int>(bins);
  d.neighbours = static_cast<int>(neighbours);
  if (args.has("neighbours") && d.model == compare::DistanceModel::Nearest) {
    return fail(ctx, kName, "--neighbours needs --model plane or quadric", kExitUsage), false;
  }
  if (r.minCorrespondence > r.maxCorrespondence) r.minCorrespondence = r.maxCorrespondence;
  for (const Status& s : {d.validate(), st.validate(), r.validate()}) {
    if (!s) return fail(ctx, kName, s.error().message, kExitUsage), false;
  }
  return true;
}

Result<PointCloud> readInput(const std::string& path, const Progress& progress) {
  auto cloud = readInputCloud(path, "", progress);
  if (!cloud) return cloud.error();
  if (auto st = compare::checkCloud(*cloud, path); !st) return st.error();
  return cloud;
}

int runCompare(const Args& args, Context& ctx) {
  if (args.positional().size() != 2) {
    return fail(ctx, kName, "give two cloud files: the reference A and the compared B", kExitUsage);
  }
  const auto out = args.value("out");
  if (!out || out->empty()) return fail(ctx, kName, "give --out stats.json", kExitUsage);
  compare::DistanceSettings ds;
  compare::StatsSettings ss;
  compare::RegistrationSettings rs;
  compare::M3c2Settings ms;
  if (!readSettings(args, ctx, ds, ss, rs) || !m3c2Option(args, ctx, ms)) return kExitUsage;
  if (args.has("no-coarse") && !args.has("register")) {
    return fail(ctx, kName, "--no-coarse needs --register", kExitUsage);
  }
  if (args.has("m3c2-cloud") && !args.has("m3c2")) {
    return fail(ctx, kName, "--m3c2-cloud needs --m3c2", kExitUsage);
  }
  auto a = readInput(args.positional()[0], ctx.progress);
  if (!a) return fail(ctx, kName, a.error().message);
  auto b = readInput(args.positional()[1], ctx.progress);
  if (!b) return fail(ctx, kName, b.error().message);
  compare::CompareReport report;
  report.a = args.positional()[0];
  report.b = args.positional()[1];
  report.model = ds.model;
  std::ostringstream summary;
  if (args.has("register")) {
    auto r = args.has("no-coarse")
                 ? compare::registerClouds(*a, *b, Eigen::Isometry3d::Identity(), rs,
                                           ctx.progress.child(0.0, 0.5))
                 : compare::registerClouds(*a, *b, rs, ctx.progress.child(0.0, 0.5));
    if (!r) return fail(ctx, kName, r.error().message);
    compare::moveCloud(*b, r->T_a_b);
    report.registration = *r;
    summary << "registration: rmse " << r->rmse << " m, overlap " << r->overlap * 100 << " %, "
            << r->iterations << " ICP iterations" << (r->converged ? "" : " (not converged)")
            << "\n";
  }
  auto d = compare::cloudToCloud(*a, *b, ds, ctx.progress.child(0.5, 1.0));
  if (!d) return fail(ctx, kName, d.error().message);
  auto s = compare::distanceStatistics(d->distance, ss);
  if (!s) return fail(ctx, kName, "no point of B lies within --max-distance of A");
  report.beyond = d->beyond;
  report.modelFallbacks = d->modelFallbacks;
  report.stats = *s;
  auto j = nlohmann::json::parse(compare::compareJson(report));
  if (args.has("m3c2")) {
    auto m = compare::m3c2(*a, *b, ms, ctx.progress);
    if (!m) return fail(ctx, kName, m.error().message);
    j["m3c2"] = m3c2Json(*m, ms);
    summary << "M3C2: " << m->measured << " of " << m->cores.size() << " cores measured, "
            << m->significantCount << " significant at 95 %\n";
    if (const auto mOut = args.value("m3c2-cloud")) {
      if (auto st = writeCloudFile(*mOut, m->cores, {}, ctx.progress); !st) {
        return fail(ctx, kName, st.error().message);
      }
    }
  }
  if (auto st = writeFileAtomically(*out, j.dump(1) + "\n"); !st) {
    return fail(ctx, kName, st.error().message);
  }
  if (const auto cloudOut = args.value("cloud")) {
    b->setFields(b->fields() | kScalar);
    b->scalar = std::move(d->distance);
    b->scalarName = "distance";
    if (auto st = writeCloudFile(*cloudOut, *b, {}, ctx.progress); !st) {
      return fail(ctx, kName, st.error().message);
    }
  }
  ctx.out << summary.str() << "distances (" << compare::distanceModelName(ds.model) << ") of "
          << s->count << " points of B to A: mean " << s->mean << " m, std " << s->std
          << " m, median " << s->median << " m, rms " << s->rms << " m; most populated < "
          << s->mostPopulated.distance << " m (" << s->mostPopulated.count
          << " points), greatest < " << s->greatest.distance << " m (" << s->greatest.count
          << " points)\n";
  return kExitOk;
}

}  // namespace

std::vector<Command> compareCommands() {
  Command c;
  c.name = kName;
  c.summary = "distances of cloud B to cloud A (C2C) with statistics, optional registration";
  c.help =
      "Usage: traverse compare A B --out stats.json [--register] [--model M]\n"
      "                        [--cloud OUT.ply] [--max-distance M] [--bins N]\n"
      "                        [--m3c2 NORMAL_R,PROJ_R,DEPTH [--m3c2-cloud OUT.ply]]\n\n"
      "Distances of B's points to the reference A, in metres, with the statistics of\n"
      "seed 000 (docs/compare.md): mean, std, median, rms, most populated and significant\n"
      "greatest distance with their counts, and the histogram.\n\n"
      "  --out FILE            stats.json: {\"distances\": {...}, \"registration\": {\"rmse\",\n"
      "                        \"T_a_b\": 4x4 rows mapping B into A's frame} or null}\n"
      "  --register            align B to A first: plane-based coarse alignment, then\n"
      "                        point-to-plane ICP (trimmed, Geman-McClure); distances after it\n"
      "  --no-coarse           ICP from B as it lies (clouds already roughly aligned)\n"
      "  --max-correspondence M  ICP pairs at most this far apart at first [m] (default 0.5)\n"
      "  --model M             nearest (default), plane or quadric: the distance to A's\n"
      "                        nearest point, or to the local plane / quadric of A's neighbours\n"
      "  --neighbours K        A's points in a local model (default 12)\n"
      "  --max-distance M      B's points farther than this from A are left out [m]\n"
      "  --bins N              histogram classes (default 100)\n"
      "  --cloud OUT           B (registered when --register) with each point's distance\n"
      "                        (the scalar field 'distance')\n"
      "  --m3c2 N,P,D          also M3C2 (Lague et al. 2013) at A's points: normal radius N,\n"
      "                        projection cylinder radius P, half depth D [m]; mean, median,\n"
      "                        significant cores at the 95 % level of detection\n"
      "  --core-spacing M      M3C2 core points: A thinned to one per M voxel (default all)\n"
      "  --registration-error M  added to every M3C2 level of detection [m] (default 0)\n"
      "  --m3c2-cloud OUT      the core points with their M3C2 distance (m3c2_distance)\n";
  c.flags.switches = {"register", "no-coarse"};
  c.flags.options = {"out", "model", "neighbours", "max-distance", "bins", "cloud",
                     "max-correspondence", "m3c2", "core-spacing", "registration-error",
                     "m3c2-cloud"};
  c.run = runCompare;
  return {c};
}

}  // namespace traverse::cli
