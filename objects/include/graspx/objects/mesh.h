#pragma once
/// @file
/// Triangle mesh files: loading and saving with assimp (the mesh type and its
/// pure functions are in geometry/triangle_mesh.h).

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspx/geometry/triangle_mesh.h"

namespace graspx::objects {

/// What LoadMesh found in a file.
struct MeshLoadReport {
  std::size_t input_triangles = 0;      ///< triangles read (all meshes of the scene)
  std::size_t input_vertices = 0;       ///< vertices as assimp delivered them
  std::size_t dropped_degenerate = 0;   ///< triangles with a repeated vertex dropped (see LoadMesh)
  std::size_t zero_area_triangles = 0;  ///< kept triangles of exactly zero area (see LoadMesh)
  bool index_preserving = false;        ///< OBJ: the file's own vertex indices were kept
  std::size_t dropped_non_triangles = 0;  ///< point/line primitives ignored
  std::size_t num_meshes = 0;             ///< assimp meshes merged
  bool watertight = false;                ///< IsWatertight() of the result
  std::vector<std::string> warnings;      ///< human-readable notes (open mesh, ...)
};

/// Loads every mesh of the scene in `path` with assimp (OBJ, STL, PLY, DAE,
/// OFF, glTF/GLB, ...), applies the node transforms and merges them into one
/// mesh, scaled by `scale_to_m` (1 for metres, 0.001 for millimetres).
///
/// Vertex joining (assimp's own aiProcess_JoinIdenticalVertices is not used,
/// and assimp's logger is silenced): for an OBJ file whose corners can be
/// matched to the file's `v`/`f` records (single mesh, triangles), corners
/// are joined by (exact position, OBJ vertex index), i.e. the file's own
/// topology is kept, including distinct `v` records at identical positions
/// (the YCB mug, mustard bottle and gelatin box have such; joining them would
/// create non-manifold edges). Otherwise vertices are welded by exactly
/// identical position (no tolerance). Then every triangle with a repeated
/// vertex is dropped (`report->dropped_degenerate`); triangles of exactly
/// zero area with three distinct vertices are kept (dropping them would open
/// a closed surface) and counted in `report->zero_area_triangles`.
///
/// @throws std::invalid_argument naming the file when it is missing,
///   unreadable, empty, garbage or truncated, has no triangles (after
///   dropping degenerates), has a NaN/Inf vertex, or `scale_to_m` is not
///   finite and > 0.
geometry::TriangleMesh LoadMesh(const std::filesystem::path& path, double scale_to_m = 1.0,
                                MeshLoadReport* report = nullptr);

/// Writes `mesh` with assimp's exporter; the format is chosen from the
/// extension: .obj, .ply, .stl, .glb, .gltf.
/// @throws std::invalid_argument for an unknown extension, an invalid mesh
///   (index out of range), or when the file cannot be written.
void SaveMesh(const geometry::TriangleMesh& mesh, const std::filesystem::path& path);

}  // namespace graspx::objects
