// traverse mesh IN --out OUT.(obj|ply|stl|gltf|glb) [--voxel M] [--max-edge M] [--target-faces N]
#include <iomanip>
#include <ostream>

#include "cli/Command.hpp"
#include "cli/InputCloud.hpp"
#include "mesh/CloudMesh.hpp"
#include "mesh/MeshFile.hpp"

namespace traverse::cli {
namespace {

constexpr const char* kName = "mesh";

int runMesh(const Args& args, Context& ctx) {
  if (args.positional().size() != 1) return fail(ctx, kName, "give one cloud file IN", kExitUsage);
  const std::string out = args.value("out").value_or(std::string());
  if (out.empty()) return fail(ctx, kName, "give --out OUT.obj|.ply|.stl|.gltf|.glb", kExitUsage);
  if (mesh::meshFormatFromPath(out) == mesh::MeshFormat::Unknown) {
    return fail(ctx, kName, out + ": give a .obj, .ply, .stl, .gltf or .glb file", kExitUsage);
  }
  mesh::CloudMeshSettings s;
  double faces = 0;
  if (!numberOption(args, "voxel", s.voxel, ctx, kName)) return kExitUsage;
  if (!numberOption(args, "max-edge", s.maxEdge, ctx, kName)) return kExitUsage;
  if (!numberOption(args, "target-faces", faces, ctx, kName)) return kExitUsage;
  s.targetFaces = static_cast<std::size_t>(faces);
  if (auto st = s.validate(); !st) return fail(ctx, kName, st.error().message, kExitUsage);
  auto cloud = readInputCloud(args.positional().front(), "to mesh", ctx.progress);
  if (!cloud) return fail(ctx, kName, cloud.error());
  auto r = mesh::meshCloud(*cloud, s, ctx.progress);
  if (!r) return fail(ctx, kName, r.error());
  if (auto st = mesh::writeMeshes(out, {r->mesh}); !st) return fail(ctx, kName, st.error());
  ctx.out << "mesh: " << r->points << " points (voxel " << s.voxel << " m), " << r->reconstructed
          << " triangles reconstructed, " << r->mesh.triangles.size() << " written to " << out
          << '\n';
  return kExitOk;
}

}  // namespace

std::vector<Command> meshCommands() {
  Command c;
  c.name = "mesh";
  c.summary = "a triangle mesh of a cloud (advancing front reconstruction, decimated)";
  c.help =
      "Usage: traverse mesh IN --out OUT.obj|.ply|.stl|.gltf|.glb [--voxel M]\n"
      "         [--max-edge M] [--target-faces N]\n\n"
      "Thins the cloud to one point per voxel, meshes it by CGAL's advancing front surface\n"
      "reconstruction (what was not measured, such as doorways, stays open) and decimates it\n"
      "by edge collapse (docs/mesh.md). World frame, metres.\n\n"
      "  --out FILE          the mesh to write (format by extension)\n"
      "  --voxel M           the thinning voxel (default 0.05 m; 0: every point)\n"
      "  --max-edge M        no triangle edge longer (default 0.2 m): wider gaps stay open\n"
      "  --target-faces N    decimate to about N triangles (default: not decimated)\n";
  c.flags.options = {"out", "voxel", "max-edge", "target-faces"};
  c.run = runMesh;
  return {c};
}

}  // namespace traverse::cli
