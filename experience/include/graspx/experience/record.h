#pragma once
/// @file
/// Record conversion: a simulated grasp as a database row, and as the
/// document `graspx simulate` prints.
#include <string>

#include <nlohmann/json.hpp>

#include "graspx/database/records.h"
#include "graspx/hands/hand_model.h"
#include "graspx/objects/object.h"
#include "graspx/planner/approach.h"
#include "graspx/planner/grasp_simulator.h"

namespace graspx::experience {

/// The database record of one simulated grasp: key from the object, hand,
/// grasp type, `mode` ("kinematic" or "dynamic") and the approach's grid
/// indices; metrics that were not computed are NaN (stored as NULL); contacts
/// in the object frame O; `seconds` of compute time.
database::GraspRecord ToRecord(const planner::GraspOutcome& outcome,
                               const planner::Approach& approach, const objects::Object& object,
                               const hands::HandModel& hand, const std::string& grasp,
                               const std::string& mode, double seconds);

/// The grasp fields of `graspx simulate --json` (interface.md): status,
/// force_closure, epsilon_l1, volume_l1, contacts (object frame O), joints,
/// hand_pose (palm frame P in the world W: X_WO * X_OH * X_HP),
/// hand_base_pose, pregrasp_pose, approach_travel.
nlohmann::json OutcomeJson(const planner::GraspOutcome& outcome, const hands::HandModel& hand,
                           const Eigen::Isometry3d& X_WO);

}  // namespace graspx::experience
