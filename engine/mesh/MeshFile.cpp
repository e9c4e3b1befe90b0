#include "mesh/MeshFile.hpp"

#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <algorithm>
#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <cmath>
#include <memory>
#include <sstream>

#include "core/AtomicFile.hpp"
#include "mesh/IfcModel.hpp"

namespace traverse::mesh {
namespace {

std::string lowerExtension(const std::string& path) {
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || path.find('/', dot) != std::string::npos) return {};
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

aiMesh* toAssimp(const TriangleMesh& m) {
  auto* a = new aiMesh;
  a->mName = aiString(m.name);
  a->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  a->mMaterialIndex = 0;
  a->mNumVertices = static_cast<unsigned>(m.vertices.size());
  a->mVertices = new aiVector3D[a->mNumVertices];
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    const auto& v = m.vertices[i];
    a->mVertices[i] =
        aiVector3D(static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z()));
  }
  a->mNumFaces = static_cast<unsigned>(m.triangles.size());
  a->mFaces = new aiFace[a->mNumFaces];
  for (std::size_t i = 0; i < m.triangles.size(); ++i) {
    aiFace& f = a->mFaces[i];
    f.mNumIndices = 3;
    f.mIndices = new unsigned[3];
    for (int k = 0; k < 3; ++k) f.mIndices[k] = static_cast<unsigned>(m.triangles[i][k]);
  }
  return a;
}

// One node and one mesh per element under a root node (`yUp`: turned for glTF); STL and PLY
// get the elements joined into one mesh, as those formats hold one anyway.
std::unique_ptr<aiScene> sceneOf(const std::vector<TriangleMesh>& meshes, bool join, bool yUp) {
  auto scene = std::make_unique<aiScene>();
  scene->mRootNode = new aiNode("Building");
  if (yUp) {  // (x, y, z) z-up -> (x, z, -y) y-up
    scene->mRootNode->mTransformation =
        aiMatrix4x4(1, 0, 0, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 0, 0, 1);
  }
  scene->mNumMaterials = 1;
  scene->mMaterials = new aiMaterial*[1];
  scene->mMaterials[0] = new aiMaterial;
  const aiString material("Surface");
  scene->mMaterials[0]->AddProperty(&material, AI_MATKEY_NAME);
  const aiColor4D grey(0.8f, 0.8f, 0.78f, 1.0f);
  scene->mMaterials[0]->AddProperty(&grey, 1, AI_MATKEY_COLOR_DIFFUSE);
  std::vector<TriangleMesh> parts = meshes;
  if (join) {
    TriangleMesh all;
    all.name = "Building";
    for (const auto& m : meshes) all.append(m);
    parts = {all};
  }
  scene->mNumMeshes = static_cast<unsigned>(parts.size());
  scene->mMeshes = new aiMesh*[parts.size()];
  auto* root = scene->mRootNode;
  root->mNumChildren = static_cast<unsigned>(parts.size());
  root->mChildren = new aiNode*[parts.size()];
  for (std::size_t i = 0; i < parts.size(); ++i) {
    scene->mMeshes[i] = toAssimp(parts[i]);
    auto* node = new aiNode(parts[i].name);
    node->mParent = root;
    node->mNumMeshes = 1;
    node->mMeshes = new unsigned[1]{static_cast<unsigned>(i)};
    root->mChildren[i] = node;
  }
  return scene;
}

void collect(const aiScene& s, const aiNode& node, const aiMatrix4x4& parent,
             std::vector<TriangleMesh>& out) {
  const aiMatrix4x4 T = parent * node.mTransformation;
  for (unsigned k = 0; k < node.mNumMeshes; ++k) {
    const aiMesh& a = *s.mMeshes[node.mMeshes[k]];
    TriangleMesh m;
    m.name = node.mName.length > 0 ? node.mName.C_Str() : a.mName.C_Str();
    for (unsigned i = 0; i < a.mNumVertices; ++i) {
      const aiVector3D v = T * a.mVertices[i];
      m.vertices.emplace_back(v.x, v.y, v.z);
    }
    for (unsigned i = 0; i < a.mNumFaces; ++i) {
      const aiFace& f = a.mFaces[i];
      if (f.mNumIndices != 3) continue;
      m.triangles.emplace_back(static_cast<int>(f.mIndices[0]), static_cast<int>(f.mIndices[1]),
                               static_cast<int>(f.mIndices[2]));
    }
    out.push_back(std::move(m));
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) collect(s, *node.mChildren[c], T, out);
}

}  // namespace

MeshFormat meshFormatFromPath(const std::string& path) {
  const std::string ext = lowerExtension(path);
  if (ext == "obj") return MeshFormat::Obj;
  if (ext == "gltf") return MeshFormat::Gltf;
  if (ext == "glb") return MeshFormat::Glb;
  if (ext == "stl") return MeshFormat::Stl;
  if (ext == "ply") return MeshFormat::Ply;
  return MeshFormat::Unknown;
}

const char* meshFormatName(MeshFormat f) {
  switch (f) {
    case MeshFormat::Obj:
      return "OBJ";
    case MeshFormat::Gltf:
      return "glTF";
    case MeshFormat::Glb:
      return "GLB";
    case MeshFormat::Stl:
      return "STL";
    case MeshFormat::Ply:
      return "PLY";
    case MeshFormat::Unknown:
      break;
  }
  return "unknown";
}

Status writeMeshes(const std::string& path, const std::vector<TriangleMesh>& meshes) {
  const MeshFormat f = meshFormatFromPath(path);
  if (f == MeshFormat::Unknown) {
    return Error::invalid(path +
                          ": the mesh format is chosen by the extension: .obj, .gltf, "
                          ".glb, .stl or .ply");
  }
  std::size_t triangles = 0;
  for (const auto& m : meshes) triangles += m.triangles.size();
  if (triangles == 0) return Error::invalid(path + ": there is no triangle to write");
  const bool join = f == MeshFormat::Stl || f == MeshFormat::Ply;
  const bool gltf = f == MeshFormat::Gltf || f == MeshFormat::Glb;
  const auto scene = sceneOf(meshes, join, gltf);
  Assimp::Exporter exporter;
  if (f == MeshFormat::Gltf) {
    if (exporter.Export(scene.get(), "gltf2", path) != aiReturn_SUCCESS) {
      return Error::io(path + ": " + exporter.GetErrorString());
    }
    return {};
  }
  const char* id = f == MeshFormat::Obj   ? "objnomtl"
                   : f == MeshFormat::Glb ? "glb2"
                   : f == MeshFormat::Stl ? "stlb"
                                          : "plyb";
  const aiExportDataBlob* blob = exporter.ExportToBlob(scene.get(), id);
  if (blob == nullptr) return Error::io(path + ": " + exporter.GetErrorString());
  return writeFileAtomically(path, std::string(static_cast<const char*>(blob->data), blob->size));
}

Result<std::vector<TriangleMesh>> readMeshes(const std::string& path) {
  Assimp::Importer importer;
  const aiScene* s = importer.ReadFile(path, aiProcess_Triangulate);
  if (s == nullptr || s->mRootNode == nullptr) {
    return Error::format(path + ": " + importer.GetErrorString());
  }
  std::vector<TriangleMesh> out;
  collect(*s, *s->mRootNode, aiMatrix4x4(), out);
  return out;
}

Result<DesignModel> readDesignModel(const std::string& path, double scale) {
  if (lowerExtension(path) == "ifc") {
    auto ifc = readIfc(path, scale);
    if (!ifc) return ifc.error();
    DesignModel out;
    for (auto& e : ifc->elements) out.meshes.push_back(std::move(e.mesh));
    out.warnings = std::move(ifc->warnings);
    return out;
  }
  if (meshFormatFromPath(path) == MeshFormat::Unknown) {
    return Error::invalid(path +
                          ": is no design model (give an IFC, OBJ, glTF, GLB, STL or "
                          "PLY file)");
  }
  if (!(scale > 0) || !std::isfinite(scale)) return Error::invalid("the model scale must be > 0");
  auto meshes = readMeshes(path);
  if (!meshes) return meshes.error();
  DesignModel out;
  for (auto& m : *meshes) {
    if (m.triangles.empty()) continue;
    for (auto& v : m.vertices) v *= scale;
    out.meshes.push_back(std::move(m));
  }
  if (out.meshes.empty()) return Error::invalid(path + ": holds no triangle (an empty mesh)");
  return out;
}

Result<std::vector<TriangleMesh>> readModel(const std::string& path, double scale) {
  auto model = readDesignModel(path, scale);
  if (!model) return model.error();
  return std::move(model->meshes);
}

std::string metreWarning(const Eigen::AlignedBox3d& box, const std::string& what,
                         const std::string& fix) {
  if (box.isEmpty()) return {};
  const Eigen::Vector3d size = box.sizes();
  if (size.maxCoeff() <= 500.0) return {};
  std::ostringstream out;
  out.precision(4);
  out << what << " is " << size.x() << " x " << size.y() << " x " << size.z()
      << " units: if it is in millimetres, give " << fix << " 0.001";
  return out.str();
}

}  // namespace traverse::mesh
