#pragma once
// The set-up of a robustness study: the grasps to test (the best stored
// force-closure kinematic grasps) and the simulation options of the build
// they come from.
#include <vector>

#include "graspx/database/experience_db.h"
#include "graspx/experience/robustness.h"
#include "graspx/hands/hand_model.h"
#include "graspx/objects/object.h"
#include "graspx/planner/grasp_simulator.h"

namespace graspx::experience::internal {

/// The `top` best stored force-closure kinematic grasps (by the grasp type's
/// metric). @throws core::InputError when there are none.
std::vector<database::GraspRecord> LoadTestedGrasps(const database::ExperienceDb& db,
                                                    const objects::Object& planned,
                                                    const hands::HandModel& hand,
                                                    const hands::GraspType& grasp, int top);

/// The build's contact tolerance and friction pyramid (as stored in table
/// `builds`), computing force closure only.
planner::SimulationOptions StoredSimulationOptions(const database::ExperienceDb& db,
                                                   const objects::Object& planned,
                                                   const hands::HandModel& hand,
                                                   const hands::GraspType& grasp);

/// Whether the study may store robustness: asked for, and the file is
/// writable (otherwise a warning).
bool MayStore(const RobustnessRequest& request, const Reporter& reporter);

}  // namespace graspx::experience::internal
