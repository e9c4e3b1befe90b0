// traverse asbuilt SURVEY DESIGN --out deviations.csv [--json F] [--cloud OUT.ply]
//                  [--register [--no-coarse]] [--max-distance M] [--threshold M]
//                  [--model-scale S] [--threads N]
#include <iomanip>
#include <ostream>

#include "asbuilt/Deviations.hpp"
#include "cli/Command.hpp"
#include "cli/InputCloud.hpp"
#include "core/AtomicFile.hpp"
#include "io/cloud/CloudFile.hpp"
#include "mesh/MeshFile.hpp"

namespace traverse::cli {
namespace {

constexpr const char* kName = "asbuilt";

bool readSettings(const Args& args, Context& ctx, asbuilt::DeviationSettings& s, double& scale) {
  double threads = s.threads;
  if (!numberOption(args, "max-distance", s.maxDistance, ctx, kName) ||
      !numberOption(args, "threshold", s.threshold, ctx, kName) ||
      !numberOption(args, "model-scale", scale, ctx, kName) ||
      !numberOption(args, "threads", threads, ctx, kName) ||
      !numberOption(args, "max-correspondence", s.registration.maxCorrespondence, ctx, kName)) {
    return false;
  }
  s.threads = static_cast<int>(threads);
  s.registerSurvey = args.has("register");
  s.coarse = !args.has("no-coarse");
  if (s.registration.minCorrespondence > s.registration.maxCorrespondence) {
    s.registration.minCorrespondence = s.registration.maxCorrespondence;
  }
  if (args.has("no-coarse") && !s.registerSurvey) {
    return fail(ctx, kName, "--no-coarse needs --register", kExitUsage), false;
  }
  if (!(scale > 0)) return fail(ctx, kName, "--model-scale must be > 0", kExitUsage), false;
  if (auto st = s.validate(); !st) return fail(ctx, kName, st.error().message, kExitUsage), false;
  return true;
}

void summarise(const asbuilt::DeviationResult& r, Context& ctx) {
  if (r.registration) {
    ctx.out << "registration: rmse " << r.registration->rmse << " m, overlap "
            << r.registration->overlap * 100 << " %, " << r.registration->iterations
            << " ICP iterations" << (r.registration->converged ? "" : " (not converged)") << '\n';
  }
  std::size_t off = 0;
  for (const auto& e : r.elements) off += e.off ? 1 : 0;
  ctx.out << r.distance.size() - r.beyond << " of " << r.distance.size() << " points on "
          << r.elements.size() << " design elements (" << r.beyond
          << " farther than --max-distance); " << off << " elements off their design\n";
  ctx.out << std::fixed << std::setprecision(1);
  for (const auto& e : r.elements) {
    ctx.out << "  " << std::left << std::setw(24) << e.name << std::right << std::setw(9)
            << e.points << " points";
    if (e.offsetPoints > 0) {
      ctx.out << ", offset " << std::showpos << e.medianOffset * 100 << std::noshowpos
              << " cm, rms " << e.rms * 100 << " cm";
    }
    ctx.out << '\n';
  }
  ctx.out << std::defaultfloat;
  for (const auto& e : r.elements) {
    if (e.off) ctx.out << e.sentence << '\n';
  }
}

int runAsbuilt(const Args& args, Context& ctx) {
  if (args.positional().size() != 2) {
    return fail(ctx, kName, "give a SURVEY cloud and a DESIGN model", kExitUsage);
  }
  const auto out = args.value("out");
  if (!out || out->empty()) return fail(ctx, kName, "give --out deviations.csv", kExitUsage);
  asbuilt::DeviationSettings s;
  double scale = 1.0;
  if (!readSettings(args, ctx, s, scale)) return kExitUsage;
  const auto surveyFile = cloudPathOf(args.positional()[0]);  // a cloud or a SLAM folder
  if (!surveyFile) return fail(ctx, kName, surveyFile.error().message);
  const std::string surveyPath = *surveyFile;
  const std::string designPath = args.positional()[1];
  auto model = mesh::readDesignModel(designPath, scale);
  if (!model) return fail(ctx, kName, model.error().message);
  for (const auto& w : model->warnings) ctx.err << "traverse asbuilt: warning: " << w << '\n';
  const auto& design = model->meshes;
  Eigen::AlignedBox3d box;
  for (const auto& m : design) box.extend(mesh::bounds(m));
  if (auto w = mesh::metreWarning(box, "the design " + designPath, "--model-scale"); !w.empty()) {
    ctx.err << "traverse asbuilt: warning: " << w << '\n';
  }
  auto survey = readInputCloud(surveyPath, "to compare", ctx.progress.child(0.0, 0.1));
  if (!survey) return fail(ctx, kName, survey.error().message);
  auto r = asbuilt::compareToDesign(*survey, design, s, ctx.progress.child(0.1, 0.9));
  if (!r) return fail(ctx, kName, r.error().message);
  for (const auto& w : r->warnings) ctx.err << "traverse asbuilt: warning: " << w << '\n';
  if (auto st = writeFileAtomically(*out, asbuilt::deviationsCsv(*r)); !st) {
    return fail(ctx, kName, st.error().message);
  }
  if (const auto json = args.value("json")) {
    const auto text = asbuilt::deviationsJson(*r, s, surveyPath, designPath);
    if (auto st = writeFileAtomically(*json, text); !st)
      return fail(ctx, kName, st.error().message);
  }
  if (const auto cloud = args.value("cloud")) {
    const auto coloured = asbuilt::deviationCloud(*survey, *r, s);
    if (auto st = writeCloudFile(*cloud, coloured, {}, ctx.progress.child(0.9, 1.0)); !st) {
      return fail(ctx, kName, st.error().message);
    }
  }
  summarise(*r, ctx);
  return kExitOk;
}

}  // namespace

std::vector<Command> asbuiltCommands() {
  Command c;
  c.name = kName;
  c.summary = "design versus as-built: each design element's offset from the survey";
  c.help =
      "Usage: traverse asbuilt SURVEY DESIGN --out deviations.csv [--json F] [--cloud OUT.ply]\n"
      "                        [--register [--no-coarse]] [--max-distance M] [--threshold M]\n"
      "                        [--model-scale S] [--threads N]\n\n"
      "How far the surveyed points lie from a design model, per point and per element\n"
      "(docs/asbuilt.md). SURVEY is a cloud (PLY, PCD, LAS, XYZ) or a SLAM result folder\n"
      "(its cloud.ply); DESIGN an IFC model (read through IFC++: one element per wall, slab,\n"
      "door, window..., openings cut, in metres by the file's unit) or an OBJ, glTF, GLB, STL\n"
      "or PLY mesh whose named parts are the elements (`traverse export --obj` names them as\n"
      "the IFC does). Both in metres, in the same frame unless --register.\n"
      "Every point gets its signed distance to the nearest design triangle (+ in front of the\n"
      "face, - behind it) and that triangle's element; per element: the offset of its points\n"
      "along its design normal (mean, median), the rms of their distances, and a sentence\n"
      "such as \"Wall 2 is 5.0 cm off its design face (towards +y)\" when the median offset\n"
      "is beyond --threshold.\n"
      "  --out FILE          the per-element table (CSV): element, name, points,\n"
      "                      offset_points, normal_x/y/z, mean_offset_m, median_offset_m,\n"
      "                      rms_m, mean_distance_m, off, sentence\n"
      "  --json FILE         the same with the registration and the sentences (JSON)\n"
      "  --cloud OUT         the survey (registered when --register) with 'distance' (signed,\n"
      "                      m), plane_id = the element index (-1: none) and a colour by\n"
      "                      distance (blue behind, white on, red in front of the design)\n"
      "  --register          register the survey onto the design first: the design sampled\n"
      "                      every 5 cm, plane-based coarse alignment, point-to-plane ICP\n"
      "                      (ICP from the survey as it lies, with a warning, when the\n"
      "                      coarse alignment finds no planes both share)\n"
      "  --no-coarse         ICP from the survey as it lies (already roughly aligned)\n"
      "  --max-correspondence M  ICP pairs at most this far apart at first [m] (default 0.5)\n"
      "  --max-distance M    points farther from the design belong to no element [m]\n"
      "                      (furniture, clutter; default 0.3)\n"
      "  --threshold M       an element is off beyond this median offset [m] (default 0.02)\n"
      "  --model-scale S     design units to metres (0.001 for millimetres; a design wider\n"
      "                      than 500 units is warned as looking like millimetres; an IFC's\n"
      "                      own unit is applied first)\n"
      "  --threads N         worker threads (default 2)\n";
  c.flags.switches = {"register", "no-coarse"};
  c.flags.options = {"out",       "json",        "cloud",   "max-distance",
                     "threshold", "model-scale", "threads", "max-correspondence"};
  c.run = runAsbuilt;
  return {c};
}

}  // namespace traverse::cli
