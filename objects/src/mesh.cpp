// Mesh loading/saving with assimp (the only translation unit including it).
#include "graspx/objects/mesh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <unordered_map>

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/DefaultLogger.hpp>
#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>

#include "isolated.h"

namespace graspx::objects {

using geometry::TriangleMesh;
namespace {

using Eigen::Vector3d;
using Eigen::Vector3i;

void CollectNode(const aiScene* scene, const aiNode* node, const aiMatrix4x4& parent, double scale,
                 TriangleMesh* out, MeshLoadReport* rep) {
  const aiMatrix4x4 X = parent * node->mTransformation;
  for (unsigned mi = 0; mi < node->mNumMeshes; ++mi) {
    const aiMesh* mesh = scene->mMeshes[node->mMeshes[mi]];
    ++rep->num_meshes;
    const int base = static_cast<int>(out->vertices.size());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D p = X * mesh->mVertices[v];
      out->vertices.emplace_back(scale * p.x, scale * p.y, scale * p.z);
    }
    rep->input_vertices += mesh->mNumVertices;
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices < 3) {
        ++rep->dropped_non_triangles;
        continue;
      }
      // aiProcess_Triangulate leaves only triangles; fan any remaining polygon.
      for (unsigned k = 1; k + 1 < face.mNumIndices; ++k) {
        const unsigned a = face.mIndices[0], b = face.mIndices[k], c = face.mIndices[k + 1];
        if (a >= mesh->mNumVertices || b >= mesh->mNumVertices || c >= mesh->mNumVertices) {
          throw std::out_of_range("face index out of range");
        }
        out->triangles.emplace_back(base + static_cast<int>(a), base + static_cast<int>(b),
                                    base + static_cast<int>(c));
        ++rep->input_triangles;
      }
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c) {
    CollectNode(scene, node->mChildren[c], X, scale, out, rep);
  }
}

/// Recovers the OBJ file's own vertex indices for a single-mesh, per-corner
/// assimp import (assimp's OBJ importer creates one vertex per face corner).
/// Reads the `v` and `f` records; returns false (and leaves `*out` alone)
/// unless every assimp corner matches the file's corner sequence exactly
/// (same count, same float position), so the caller can fall back to a
/// position weld.
bool ObjIndices(const std::filesystem::path& path, const aiMesh* mesh,
                std::vector<int>* corner_to_record) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::vector<std::array<float, 3>> v;
  std::vector<int> corners;
  std::string line;
  while (std::getline(in, line)) {
    if (line.size() < 2) continue;
    if (line[0] == 'v' && (line[1] == ' ' || line[1] == '\t')) {
      std::array<float, 3> p{};
      if (std::sscanf(line.c_str() + 2, "%f %f %f", &p[0], &p[1], &p[2]) != 3) return false;
      v.push_back(p);
    } else if (line[0] == 'f' && (line[1] == ' ' || line[1] == '\t')) {
      std::istringstream ss(line.substr(2));
      std::string tok;
      std::vector<int> face;
      while (ss >> tok) {
        const long idx = std::strtol(tok.c_str(), nullptr, 10);
        if (idx == 0) return false;
        face.push_back(idx > 0 ? static_cast<int>(idx - 1) : static_cast<int>(v.size() + idx));
      }
      if (face.size() != 3) return false;  // polygons: assimp re-orders, fall back
      corners.insert(corners.end(), face.begin(), face.end());
    }
  }
  if (corners.size() != mesh->mNumVertices || corners.size() != 3u * mesh->mNumFaces) {
    return false;
  }
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const int r = corners[i];
    if (r < 0 || r >= static_cast<int>(v.size())) return false;
    const aiVector3D& a = mesh->mVertices[i];
    if (a.x != v[r][0] || a.y != v[r][1] || a.z != v[r][2]) return false;
  }
  for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
    const aiFace& face = mesh->mFaces[f];
    if (face.mNumIndices != 3) return false;
    for (int k = 0; k < 3; ++k) {
      if (face.mIndices[k] != 3 * f + k) return false;
    }
  }
  *corner_to_record = std::move(corners);
  return true;
}

/// Silences assimp once per process (its default is a NullLogger unless
/// someone created a logger; the YCB OBJs make it log missing materials).
void SilenceAssimp() {
  static std::once_flag once;
  std::call_once(once, [] { Assimp::DefaultLogger::kill(); });
}

/// The import itself (assimp, weld, compact): run in a child process by
/// LoadMesh.
TriangleMesh ImportMesh(const std::filesystem::path& path, double scale_to_m,
                        MeshLoadReport* report) {
  const std::string file = path.string();
  SilenceAssimp();
  Assimp::Importer importer;
  // No aiProcess_JoinIdenticalVertices (see mesh.h: we weld exact positions).
  const aiScene* scene = nullptr;
  try {
    scene = importer.ReadFile(file, aiProcess_Triangulate);
  } catch (const std::exception& e) {
    throw std::invalid_argument("mesh file '" + file + "' could not be read: " + e.what());
  }
  if (scene == nullptr) {
    throw std::invalid_argument("mesh file '" + file +
                                "' could not be read: " + importer.GetErrorString());
  }
  if ((scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0 || scene->mRootNode == nullptr) {
    throw std::invalid_argument("mesh file '" + file + "' is incomplete (no mesh data)");
  }
  MeshLoadReport rep;
  TriangleMesh raw;
  try {
    CollectNode(scene, scene->mRootNode, aiMatrix4x4(), scale_to_m, &raw, &rep);
  } catch (const std::out_of_range& e) {
    throw std::invalid_argument("mesh file '" + file + "' is corrupt: " + e.what());
  }
  geometry::ValidateMesh(raw, "mesh file '" + file + "'");
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  std::vector<int> records;
  TriangleMesh welded;
  if (ext == ".obj" && scene->mNumMeshes == 1 && ObjIndices(path, scene->mMeshes[0], &records)) {
    // Join corners by (exact position, OBJ vertex index): keeps distinct but
    // coincident `v` records apart, as in the file.
    std::unordered_map<int, int> first;  // OBJ record -> vertex
    std::vector<int> remap(raw.vertices.size());
    for (std::size_t i = 0; i < raw.vertices.size(); ++i) {
      auto [it, inserted] = first.try_emplace(records[i], static_cast<int>(welded.vertices.size()));
      if (inserted) welded.vertices.push_back(raw.vertices[i]);
      remap[i] = it->second;
    }
    for (const Vector3i& t : raw.triangles) {
      welded.triangles.emplace_back(remap[t[0]], remap[t[1]], remap[t[2]]);
    }
    rep.index_preserving = true;
  } else {
    welded = geometry::WeldExactDuplicates(raw);
  }
  TriangleMesh out;
  out.vertices = std::move(welded.vertices);
  out.triangles.reserve(welded.triangles.size());
  for (const Vector3i& t : welded.triangles) {
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
      ++rep.dropped_degenerate;
      continue;
    }
    if ((out.vertices[t[1]] - out.vertices[t[0]])
            .cross(out.vertices[t[2]] - out.vertices[t[0]])
            .squaredNorm() == 0.0) {
      ++rep.zero_area_triangles;  // kept: dropping it would open a closed surface
    }
    out.triangles.push_back(t);
  }
  if (out.triangles.empty()) {
    throw std::invalid_argument("mesh file '" + file + "' has no (non-degenerate) triangles");
  }
  // Drop unreferenced vertices (e.g. points only used by degenerate faces).
  std::vector<int> remap(out.vertices.size(), -1);
  TriangleMesh compact;
  for (Vector3i& t : out.triangles) {
    for (int k = 0; k < 3; ++k) {
      int& r = remap[t[k]];
      if (r < 0) {
        r = static_cast<int>(compact.vertices.size());
        compact.vertices.push_back(out.vertices[t[k]]);
      }
      t[k] = r;
    }
  }
  compact.triangles = std::move(out.triangles);
  rep.watertight = geometry::IsWatertight(compact);
  if (!rep.watertight) rep.warnings.push_back("mesh '" + file + "' is not watertight");
  if (rep.dropped_degenerate > 0) {
    rep.warnings.push_back("dropped " + std::to_string(rep.dropped_degenerate) +
                           " degenerate triangle(s) of '" + file + "'");
  }
  if (report != nullptr) *report = std::move(rep);
  return compact;
}

// --- The child's answer: the mesh and the report as bytes. ------------------
template <typename T>
void Put(std::string* out, const T& value) {
  out->append(reinterpret_cast<const char*>(&value), sizeof(T));
}
void PutString(std::string* out, const std::string& s) {
  Put<std::uint64_t>(out, s.size());
  out->append(s);
}

class Reader {
 public:
  explicit Reader(const std::string& bytes) : bytes_(bytes) {}
  template <typename T>
  T Get() {
    T value;
    Take(&value, sizeof(T));
    return value;
  }
  std::string GetString() {
    std::string s(Count(1), '\0');
    Take(s.data(), s.size());
    return s;
  }
  /// A count of items of `item_bytes` each, checked against what is left.
  std::size_t Count(std::size_t item_bytes) {
    const auto n = Get<std::uint64_t>();
    if (n > (bytes_.size() - at_) / item_bytes)
      throw std::runtime_error("mesh import: short answer");
    return static_cast<std::size_t>(n);
  }
  void Take(void* to, std::size_t n) {
    if (n > bytes_.size() - at_) throw std::runtime_error("mesh import: short answer");
    std::memcpy(to, bytes_.data() + at_, n);
    at_ += n;
  }

 private:
  const std::string& bytes_;
  std::size_t at_ = 0;
};

std::string Serialize(const TriangleMesh& mesh, const MeshLoadReport& rep) {
  std::string out;
  Put<std::uint64_t>(&out, mesh.vertices.size());
  out.append(reinterpret_cast<const char*>(mesh.vertices.data()),
             mesh.vertices.size() * sizeof(Vector3d));
  Put<std::uint64_t>(&out, mesh.triangles.size());
  out.append(reinterpret_cast<const char*>(mesh.triangles.data()),
             mesh.triangles.size() * sizeof(Vector3i));
  for (std::size_t n : {rep.input_triangles, rep.input_vertices, rep.dropped_degenerate,
                        rep.zero_area_triangles, rep.dropped_non_triangles, rep.num_meshes}) {
    Put<std::uint64_t>(&out, n);
  }
  Put<std::uint8_t>(&out, rep.index_preserving);
  Put<std::uint8_t>(&out, rep.watertight);
  Put<std::uint64_t>(&out, rep.warnings.size());
  for (const std::string& w : rep.warnings) PutString(&out, w);
  return out;
}

TriangleMesh Deserialize(const std::string& bytes, MeshLoadReport* rep) {
  Reader in(bytes);
  TriangleMesh mesh;
  mesh.vertices.resize(in.Count(sizeof(Vector3d)));
  in.Take(mesh.vertices.data(), mesh.vertices.size() * sizeof(Vector3d));
  mesh.triangles.resize(in.Count(sizeof(Vector3i)));
  in.Take(mesh.triangles.data(), mesh.triangles.size() * sizeof(Vector3i));
  for (std::size_t* n :
       {&rep->input_triangles, &rep->input_vertices, &rep->dropped_degenerate,
        &rep->zero_area_triangles, &rep->dropped_non_triangles, &rep->num_meshes}) {
    *n = static_cast<std::size_t>(in.Get<std::uint64_t>());
  }
  rep->index_preserving = in.Get<std::uint8_t>() != 0;
  rep->watertight = in.Get<std::uint8_t>() != 0;
  rep->warnings.resize(in.Count(sizeof(std::uint64_t)));
  for (std::string& w : rep->warnings) w = in.GetString();
  return mesh;
}

}  // namespace

TriangleMesh LoadMesh(const std::filesystem::path& path, double scale_to_m,
                      MeshLoadReport* report) {
  const std::string file = path.string();
  if (!(std::isfinite(scale_to_m) && scale_to_m > 0)) {
    throw std::invalid_argument("mesh '" + file + "': scale must be finite and > 0");
  }
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    throw std::invalid_argument("mesh file '" + file + "' does not exist");
  }
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw std::invalid_argument("mesh file '" + file + "' is not a regular file");
  }
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec || size == 0) {
    throw std::invalid_argument("mesh file '" + file + "' is empty");
  }
  // assimp crashes, hangs or allocates without bound on some malformed
  // files: import in a child process (isolated.h).
  const std::string bytes = internal::RunIsolated(
      [&] {
        MeshLoadReport rep;
        const TriangleMesh mesh = ImportMesh(path, scale_to_m, &rep);
        return Serialize(mesh, rep);
      },
      internal::ImportLimits(static_cast<std::size_t>(size)), "mesh file '" + file + "'");
  MeshLoadReport rep;
  TriangleMesh mesh = Deserialize(bytes, &rep);
  if (report != nullptr) *report = std::move(rep);
  return mesh;
}

void SaveMesh(const TriangleMesh& mesh, const std::filesystem::path& path) {
  geometry::ValidateMesh(mesh, "SaveMesh('" + path.string() + "')");
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  std::string format;
  if (ext == ".obj") {
    format = "obj";
  } else if (ext == ".ply") {
    format = "ply";
  } else if (ext == ".stl") {
    format = "stl";
  } else if (ext == ".glb") {
    format = "glb2";
  } else if (ext == ".gltf") {
    format = "gltf2";
  } else {
    throw std::invalid_argument("SaveMesh: unsupported extension '" + ext + "' of '" +
                                path.string() + "' (use .obj, .ply, .stl, .glb or .gltf)");
  }
  aiScene scene;
  scene.mRootNode = new aiNode();
  scene.mMaterials = new aiMaterial*[1];
  scene.mMaterials[0] = new aiMaterial();
  scene.mNumMaterials = 1;
  scene.mMeshes = new aiMesh*[1];
  scene.mNumMeshes = 1;
  aiMesh* m = new aiMesh();
  scene.mMeshes[0] = m;
  m->mMaterialIndex = 0;
  m->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  m->mNumVertices = static_cast<unsigned>(mesh.vertices.size());
  m->mVertices = new aiVector3D[m->mNumVertices];
  for (unsigned i = 0; i < m->mNumVertices; ++i) {
    const Vector3d& v = mesh.vertices[i];
    m->mVertices[i] = aiVector3D(static_cast<ai_real>(v.x()), static_cast<ai_real>(v.y()),
                                 static_cast<ai_real>(v.z()));
  }
  m->mNumFaces = static_cast<unsigned>(mesh.triangles.size());
  m->mFaces = new aiFace[m->mNumFaces];
  for (unsigned f = 0; f < m->mNumFaces; ++f) {
    aiFace& face = m->mFaces[f];
    face.mNumIndices = 3;
    face.mIndices = new unsigned[3];
    for (int k = 0; k < 3; ++k) face.mIndices[k] = static_cast<unsigned>(mesh.triangles[f][k]);
  }
  scene.mRootNode->mMeshes = new unsigned[1];
  scene.mRootNode->mMeshes[0] = 0;
  scene.mRootNode->mNumMeshes = 1;
  SilenceAssimp();
  Assimp::Exporter exporter;
  if (exporter.Export(&scene, format, path.string()) != AI_SUCCESS) {
    throw std::invalid_argument("SaveMesh: could not write '" + path.string() +
                                "': " + exporter.GetErrorString());
  }
}

}  // namespace graspx::objects
