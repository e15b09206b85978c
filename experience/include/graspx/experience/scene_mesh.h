#pragma once
/// @file
/// Triangle meshes of a scene (hand, objects, table, boxes) in the world
/// frame W, and writing them as one mesh file (`--export` of simulate and
/// query).
#include <filesystem>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspx/geometry/triangle_mesh.h"
#include "graspx/hands/hand_model.h"
#include "graspx/objects/object.h"
#include "graspx/planner/scene.h"

namespace graspx::experience {

/// The hand's collision geometry with joint positions `q` (rad) and its base
/// frame H at X_WH, in W.
geometry::TriangleMesh HandMesh(const hands::HandModel& hand, const Eigen::VectorXd& q,
                                const Eigen::Isometry3d& X_WH);
/// An object's surface with its frame O at X_WO, in W.
geometry::TriangleMesh ObjectMesh(const objects::Object& object, const Eigen::Isometry3d& X_WO);
/// A table top: a 1.2 m x 1.2 m x 0.02 m slab centred under (x, y) (m, in W)
/// with its top at z = height.
geometry::TriangleMesh TableMesh(double x, double y, double height);
/// A box obstacle of a scene, in W.
geometry::TriangleMesh BoxMesh(const planner::SceneBox& box);
/// Appends `b` to `a`.
void AppendMesh(geometry::TriangleMesh* a, const geometry::TriangleMesh& b);

/// Writes a mesh file, format from the extension (.obj, .ply, .stl, .glb,
/// .gltf), atomically (core::WriteFileAtomicallyVia; an OBJ's .mtl too).
/// @throws core::InputError "--export '<path>': ..." for another extension or
///   a path that cannot be written.
void ExportMesh(const geometry::TriangleMesh& mesh, const std::filesystem::path& path);

}  // namespace graspx::experience
