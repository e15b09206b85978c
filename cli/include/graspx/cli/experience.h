#pragma once
/// @file
/// Glue between the planner's grasp outcomes and the database's records.
#include <string>

#include <nlohmann/json.hpp>

#include "graspx/database/records.h"
#include "graspx/hands/hand_model.h"
#include "graspx/objects/object.h"
#include "graspx/planner/approach.h"
#include "graspx/planner/grasp_simulator.h"

namespace graspx::cli {

/// The database record of one simulated grasp (kinematic mode).
database::GraspRecord ToRecord(const planner::GraspOutcome& outcome,
                               const planner::Approach& approach, const objects::Object& object,
                               const hands::HandModel& hand, const std::string& grasp,
                               const std::string& mode, double seconds);

/// The JSON of `graspx simulate` (interface.md): status, force_closure,
/// epsilon_l1, volume_l1, contacts (object frame), joints, hand_pose (palm
/// frame in the world, X_WO * X_OH * X_HP).
nlohmann::json OutcomeJson(const planner::GraspOutcome& outcome, const hands::HandModel& hand,
                           const Eigen::Isometry3d& X_WO);

}  // namespace graspx::cli
