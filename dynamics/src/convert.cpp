// Conversions of dynamic outcomes for the CLI and the database.
#include <cstdio>
#include <string>

#include "graspx/dynamics/execute.h"

namespace graspx::dynamics {

planner::GraspOutcome ToGraspOutcome(const DynamicOutcome& o, const Eigen::Isometry3d& X_OH_start,
                                     planner::Metrics metrics) {
  planner::GraspOutcome g;
  g.status = o.status;
  g.quality.force_closure = o.force_closure;
  g.quality.epsilon_l1 = o.epsilon_l1;
  g.quality.volume_l1 = o.volume_l1;
  const bool evaluated = !o.contacts.empty();
  g.quality.has_epsilon =
      evaluated && (static_cast<int>(metrics) & static_cast<int>(planner::Metrics::kEpsilon));
  g.quality.has_volume =
      evaluated && (static_cast<int>(metrics) & static_cast<int>(planner::Metrics::kVolume));
  g.contacts = o.contacts;
  g.dofs = o.dofs;
  g.joints = o.joints;
  g.X_OH = o.X_OH;
  g.X_OH_pregrasp = X_OH_start;
  g.approach_travel = o.approach_travel;
  return g;
}

std::string DynamicExtraJson(const DynamicOutcome& o, bool lift_test) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "{\"final_grasp_force\":%.9g,\"object_displacement\":%.9g,\"max_penetration\":%.9g,"
                "\"table_contact\":%s,\"lifted\":%s,\"sim_time\":%.9g,\"wall_time\":%.9g}",
                o.final_grasp_force, o.object_displacement, o.max_penetration,
                o.table_contact ? "true" : "false",
                lift_test ? (o.lifted ? "true" : "false") : "null", o.sim_time, o.wall_time);
  return buf;
}

}  // namespace graspx::dynamics
