#pragma once
/// @file
/// Triangle meshes: loading (assimp), saving, watertightness.

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace graspx::objects {

/// An indexed triangle mesh. Vertices in metres, in whatever frame the owner
/// documents (for an Object: the object frame O). Triangles are vertex index
/// triples, counter-clockwise seen from outside (normals point outward).
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;

  std::size_t num_triangles() const { return triangles.size(); }
};

/// What LoadMesh found in a file.
struct MeshLoadReport {
  std::size_t input_triangles = 0;     ///< triangles read (all meshes of the scene)
  std::size_t input_vertices = 0;      ///< vertices as assimp delivered them
  std::size_t dropped_degenerate = 0;  ///< zero-area triangles dropped (see LoadMesh)
  std::size_t dropped_non_triangles = 0;  ///< point/line primitives ignored
  std::size_t num_meshes = 0;          ///< assimp meshes merged
  bool watertight = false;             ///< IsWatertight() of the result
  std::vector<std::string> warnings;   ///< human-readable notes (open mesh, ...)
};

/// Loads every mesh of the scene in `path` with assimp (OBJ, STL, PLY, DAE,
/// OFF, glTF/GLB, ...), applies the node transforms and merges them into one
/// mesh, scaled by `scale_to_m` (1 for metres, 0.001 for millimetres).
///
/// Vertices are welded by exactly identical position (no tolerance), which
/// keeps a watertight-by-index file watertight; then every triangle with two
/// identical corner indices after welding, or an exactly zero cross product,
/// is dropped (counted in `report->dropped_degenerate`). Assimp's own vertex
/// joining is not used and its logger is silenced.
///
/// @throws std::invalid_argument naming the file when it is missing,
///   unreadable, empty, garbage or truncated, has no triangles (after
///   dropping degenerates), has a NaN/Inf vertex, or `scale_to_m` is not
///   finite and > 0.
TriangleMesh LoadMesh(const std::filesystem::path& path, double scale_to_m = 1.0,
                      MeshLoadReport* report = nullptr);

/// Writes `mesh` with assimp's exporter; the format is chosen from the
/// extension: .obj, .ply, .stl, .glb, .gltf.
/// @throws std::invalid_argument for an unknown extension, an invalid mesh
///   (index out of range), or when the file cannot be written.
void SaveMesh(const TriangleMesh& mesh, const std::filesystem::path& path);

/// Merges vertices with exactly identical coordinates (no tolerance) and
/// re-indexes triangles; triangles are kept in order (none dropped).
TriangleMesh WeldExactDuplicates(const TriangleMesh& mesh);

/// True when, after welding exactly-equal positions, every undirected edge is
/// used by exactly two triangles and once in each direction (closed, manifold
/// at edges, consistently oriented). An empty mesh is not watertight.
bool IsWatertight(const TriangleMesh& mesh);

/// Throws std::invalid_argument (mentioning `what`) if an index is out of
/// range or a vertex is NaN/Inf.
void ValidateMesh(const TriangleMesh& mesh, const std::string& what);

/// p_B = X_BA * p_A for every vertex (mesh given in frame A, returned in B).
TriangleMesh Transformed(const TriangleMesh& mesh_A, const Eigen::Isometry3d& X_BA);

/// Appends `src` to `*dst` (indices shifted).
void Append(const TriangleMesh& src, TriangleMesh* dst);

/// Axis-aligned bounds of the vertices. @throws std::invalid_argument if empty.
void BoundingBox(const TriangleMesh& mesh, Eigen::Vector3d* min, Eigen::Vector3d* max);

/// Total surface area (m^2).
double SurfaceArea(const TriangleMesh& mesh);

}  // namespace graspx::objects
