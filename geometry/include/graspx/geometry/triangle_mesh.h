#pragma once
/// @file
/// Indexed triangle meshes and their pure functions (no file I/O: loading
/// and saving live in objects/mesh.h).
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace graspx::geometry {

/// An indexed triangle mesh. Vertices in metres, in whatever frame the owner
/// documents (for an object: the object frame O). Triangles are vertex index
/// triples, counter-clockwise seen from outside (normals point outward).
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;

  std::size_t num_triangles() const { return triangles.size(); }
};

/// Merges vertices with exactly identical coordinates (no tolerance) and
/// re-indexes triangles; triangles are kept in order (none dropped).
TriangleMesh WeldExactDuplicates(const TriangleMesh& mesh);

/// True when every undirected edge is used by exactly two triangles, once in
/// each direction (closed, manifold at edges, consistently oriented), either
/// by the mesh's own indices or after welding exactly-equal positions (so a
/// triangle soup of a closed surface counts as watertight too). Triangles with
/// a repeated index make it false. An empty mesh is not watertight.
bool IsWatertight(const TriangleMesh& mesh);

/// @throws std::invalid_argument (the message starts with `what`) if an
///   index is out of range or a vertex is NaN/Inf.
void ValidateMesh(const TriangleMesh& mesh, const std::string& what);

/// p_B = X_BA * p_A for every vertex (mesh given in frame A, returned in B).
TriangleMesh Transformed(const TriangleMesh& mesh_A, const Eigen::Isometry3d& X_BA);

/// Appends `src` to `*dst` (indices shifted).
void Append(const TriangleMesh& src, TriangleMesh* dst);

/// Axis-aligned bounds of the vertices. @throws std::invalid_argument if empty.
void BoundingBox(const TriangleMesh& mesh, Eigen::Vector3d* min, Eigen::Vector3d* max);

/// Total surface area (m^2).
double SurfaceArea(const TriangleMesh& mesh);

/// Signed enclosed volume (m^3) by the divergence theorem (positive for a
/// closed outward-oriented mesh).
double SignedVolume(const TriangleMesh& mesh);

/// Outward unit normal of triangle `t` (zero for a zero-area triangle).
Eigen::Vector3d TriangleNormal(const TriangleMesh& mesh, int t);

}  // namespace graspx::geometry
