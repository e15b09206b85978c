#include "graspx/experience/json_fields.h"

#include <cmath>

namespace graspx::experience {

nlohmann::json Vec3Json(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json PoseJson(const Eigen::Isometry3d& X_AB) {
  const Eigen::Quaterniond q(X_AB.linear());
  return {{"position", Vec3Json(X_AB.translation())}, {"quaternion", {q.w(), q.x(), q.y(), q.z()}}};
}

nlohmann::json NumberOrNull(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

}  // namespace graspx::experience
