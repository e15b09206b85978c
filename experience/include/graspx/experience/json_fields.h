#pragma once
/// @file
/// JSON pieces the documents share: vectors, poses and nullable numbers.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

namespace graspx::experience {

/// [x, y, z].
nlohmann::json Vec3Json(const Eigen::Vector3d& v);
/// {"position": [x, y, z] (m), "quaternion": [w, x, y, z]} of a pose X_AB
/// (frame B in A).
nlohmann::json PoseJson(const Eigen::Isometry3d& X_AB);
/// The number, or null when it is not finite (a metric that was not computed).
nlohmann::json NumberOrNull(double value);

}  // namespace graspx::experience
