// Pure functions of triangle meshes (no file I/O).
#include "graspx/geometry/triangle_mesh.h"

#include <array>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <unordered_map>

namespace graspx::geometry {
namespace {

using Eigen::Vector3d;
using Eigen::Vector3i;

struct PositionKey {
  std::array<std::uint64_t, 3> bits;
  bool operator==(const PositionKey& o) const { return bits == o.bits; }
};
struct PositionHash {
  std::size_t operator()(const PositionKey& k) const {
    std::uint64_t h = 1469598103934665603ull;
    for (std::uint64_t b : k.bits) h = (h ^ b) * 1099511628211ull + (b >> 29);
    return static_cast<std::size_t>(h);
  }
};
PositionKey KeyOf(const Vector3d& v) {
  PositionKey k;
  for (int i = 0; i < 3; ++i) {
    const double x = v[i] + 0.0;  // maps -0 to +0 so that equal values share a key
    std::memcpy(&k.bits[i], &x, sizeof(double));
  }
  return k;
}
std::uint64_t EdgeKey(int a, int b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint32_t>(b);
}

}  // namespace

TriangleMesh WeldExactDuplicates(const TriangleMesh& mesh) {
  TriangleMesh out;
  std::unordered_map<PositionKey, int, PositionHash> index;
  index.reserve(mesh.vertices.size());
  std::vector<int> remap(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    auto [it, inserted] =
        index.try_emplace(KeyOf(mesh.vertices[i]), static_cast<int>(out.vertices.size()));
    if (inserted) out.vertices.push_back(mesh.vertices[i]);
    remap[i] = it->second;
  }
  out.triangles.reserve(mesh.triangles.size());
  for (const Vector3i& t : mesh.triangles) {
    out.triangles.emplace_back(remap.at(t[0]), remap.at(t[1]), remap.at(t[2]));
  }
  return out;
}

namespace {

bool ClosedByIndex(const TriangleMesh& w) {
  std::unordered_map<std::uint64_t, int> directed;
  directed.reserve(3 * w.triangles.size());
  for (const Vector3i& t : w.triangles) {
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return false;
    for (int k = 0; k < 3; ++k) {
      if (++directed[EdgeKey(t[k], t[(k + 1) % 3])] > 1) return false;  // orientation/manifold
    }
  }
  for (const auto& [key, count] : directed) {
    const int a = static_cast<int>(key >> 32), b = static_cast<int>(key & 0xffffffffu);
    if (directed.find(EdgeKey(b, a)) == directed.end()) return false;  // boundary edge
  }
  return true;
}

}  // namespace

bool IsWatertight(const TriangleMesh& mesh) {
  if (mesh.triangles.empty()) return false;
  for (const Vector3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      if (t[k] < 0 || t[k] >= static_cast<int>(mesh.vertices.size())) return false;
    }
  }
  return ClosedByIndex(mesh) || ClosedByIndex(WeldExactDuplicates(mesh));
}

void ValidateMesh(const TriangleMesh& mesh, const std::string& what) {
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    if (!mesh.vertices[i].allFinite()) {
      throw std::invalid_argument(what + ": vertex " + std::to_string(i) +
                                  " is not finite (NaN or Inf)");
    }
  }
  const int n = static_cast<int>(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      if (mesh.triangles[i][k] < 0 || mesh.triangles[i][k] >= n) {
        throw std::invalid_argument(what + ": triangle " + std::to_string(i) +
                                    " has a vertex index out of range");
      }
    }
  }
}

TriangleMesh Transformed(const TriangleMesh& mesh_A, const Eigen::Isometry3d& X_BA) {
  TriangleMesh out = mesh_A;
  for (Vector3d& v : out.vertices) v = X_BA * v;
  return out;
}

void Append(const TriangleMesh& src, TriangleMesh* dst) {
  const int base = static_cast<int>(dst->vertices.size());
  dst->vertices.insert(dst->vertices.end(), src.vertices.begin(), src.vertices.end());
  for (const Vector3i& t : src.triangles) dst->triangles.push_back(t + Vector3i::Constant(base));
}

void BoundingBox(const TriangleMesh& mesh, Vector3d* min, Vector3d* max) {
  if (mesh.vertices.empty()) throw std::invalid_argument("BoundingBox: empty mesh");
  *min = *max = mesh.vertices.front();
  for (const Vector3d& v : mesh.vertices) {
    *min = min->cwiseMin(v);
    *max = max->cwiseMax(v);
  }
}

double SurfaceArea(const TriangleMesh& mesh) {
  double area = 0.0;
  for (const Vector3i& t : mesh.triangles) {
    area += 0.5 * (mesh.vertices[t[1]] - mesh.vertices[t[0]])
                      .cross(mesh.vertices[t[2]] - mesh.vertices[t[0]])
                      .norm();
  }
  return area;
}

double SignedVolume(const TriangleMesh& mesh) {
  if (mesh.vertices.empty()) return 0.0;
  const Vector3d r = mesh.vertices.front();
  double v6 = 0.0;
  for (const auto& t : mesh.triangles) {
    const Vector3d a = mesh.vertices[t[0]] - r, b = mesh.vertices[t[1]] - r,
                   c = mesh.vertices[t[2]] - r;
    v6 += a.dot(b.cross(c));
  }
  return v6 / 6.0;
}

Vector3d TriangleNormal(const TriangleMesh& mesh, int t) {
  const Vector3i& f = mesh.triangles.at(t);
  const Vector3d n =
      (mesh.vertices[f[1]] - mesh.vertices[f[0]]).cross(mesh.vertices[f[2]] - mesh.vertices[f[0]]);
  const double len = n.norm();
  return len > 0 ? Vector3d(n / len) : Vector3d::Zero();
}

}  // namespace graspx::geometry
