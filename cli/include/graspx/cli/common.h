#pragma once
/// @file
/// Helpers shared by the sub-commands: parsing comma-separated numbers,
/// loading objects and hands from command-line values, JSON for poses, and
/// writing a scene as a mesh file.
///
/// All parsing functions throw std::invalid_argument naming the flag and the
/// value at fault (main turns that into `graspx: error:` and exit 2).
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "graspx/hands/hand_model.h"
#include "graspx/objects/mesh.h"
#include "graspx/objects/object.h"

namespace graspx::cli {

/// Parses "a,b,c" into exactly `count` finite numbers (or, when
/// `optional_extra` is true, count or count + 1 numbers).
std::vector<double> ParseNumbers(const std::string& flag, const std::string& text, int count,
                                 bool optional_extra = false);

/// "m" -> 1, "mm" -> 0.001; anything else is an error naming --units.
double UnitsScale(const std::string& units);

/// Loads an object (built-in name, mesh file or description JSON), printing
/// its warnings to stderr.
objects::Object LoadObjectArg(const std::string& object, const std::string& model,
                              const std::string& units);

/// Pose of the object frame O in the world W for a planar pose [x, y, yaw]
/// on a table whose top is at z = table_height.
Eigen::Isometry3d PlanarPose(double x, double y, double yaw, double table_height = 0.0);

/// {"position": [x,y,z], "quaternion": [w,x,y,z]}.
nlohmann::json PoseJson(const Eigen::Isometry3d& X);
nlohmann::json Vec3Json(const Eigen::Vector3d& v);

/// Triangulated collision geometry of a hand with joint positions `q`
/// placed at X_WH, in W.
geometry::TriangleMesh HandMesh(const hands::HandModel& hand, const Eigen::VectorXd& q,
                                const Eigen::Isometry3d& X_WH);
/// An object's surface placed at X_WO, in W.
geometry::TriangleMesh ObjectMesh(const objects::Object& object, const Eigen::Isometry3d& X_WO);
/// A table top: a 1.2 m x 1.2 m x 0.02 m slab centred under (x, y) with its
/// top at z = height.
geometry::TriangleMesh TableMesh(double x, double y, double height);
/// Appends `b` to `a`.
void AppendMesh(geometry::TriangleMesh* a, const geometry::TriangleMesh& b);

/// Writes a mesh file (format from the extension: .obj, .ply, .stl, .glb,
/// .gltf). Writes to a temporary file first and renames it, so a failed
/// export leaves nothing half-written.
/// @throws std::invalid_argument naming the file on failure.
void ExportMesh(const geometry::TriangleMesh& mesh, const std::filesystem::path& path);

}  // namespace graspx::cli
