#pragma once
// The resolved build: every sweep with its loaded object, hand, grasp type,
// grid and simulator, checked before anything is written. Every rank
// resolves the same plan from its own arguments; PlanFingerprint lets rank 0
// check that they agree.
#include <memory>
#include <string>
#include <vector>

#include "graspx/database/records.h"
#include "graspx/experience/build.h"
#include "graspx/hands/hand_model.h"
#include "graspx/objects/object.h"
#include "graspx/planner/approach.h"
#include "graspx/planner/grasp_simulator.h"

namespace graspx::experience::internal {

/// One object x hand of the request (a manifest line), shared by its sweeps.
struct PlanJob {
  objects::Object object;
  hands::HandModel hand;
  std::unique_ptr<planner::GraspSimulator> simulator;  ///< over object and hand
};

/// One object x hand x grasp type.
struct Sweep {
  int job = -1;  ///< index into BuildPlan::jobs
  hands::GraspType grasp;
  planner::ApproachGrid grid;
};

struct BuildPlan {
  std::vector<std::unique_ptr<PlanJob>> jobs;  ///< stable addresses
  std::vector<Sweep> sweeps;                   ///< in build order
  std::string mode;                            ///< "kinematic" or "dynamic"
  planner::SimulationOptions options;
  int cone_edges = 8;
  std::string metrics;  ///< the request's --metrics
  bool dynamic = false;
  std::string controller = "graspx";     ///< dynamic control law (ControlLawName)
  double step = dynamics::kDefaultStep;  ///< dynamic simulation and control step (s)

  const PlanJob& job(const Sweep& s) const { return *jobs[s.job]; }
};

/// Loads and checks every job of the request (objects, hands, grasp types,
/// grids, friction of every link).
/// @throws core::InputError naming what is at fault.
BuildPlan ResolvePlan(const BuildRequest& request, const Reporter& reporter);

/// A hash of everything that determines the rows (geometry, hand, grasp
/// types, grids, options), as hex text.
std::string PlanFingerprint(const BuildPlan& plan);

/// FNV-1a of `bytes` as 16 hex digits.
std::string HashHex(const std::string& bytes);
/// Hash of an object's surface mesh.
std::string ObjectHash(const objects::Object& object);
/// Hash of a hand's joints (names, limits, placements).
std::string HandHash(const hands::HandModel& hand);

/// Simulates grid point `index` of `sweep` (kinematic or, in a dynamic plan,
/// with the Bullet controller from the approach's pre-grasp pose) and returns
/// its database record.
database::GraspRecord EvaluateGridPoint(const BuildPlan& plan, const Sweep& sweep, int index);

/// The records of grid points `indices` of `sweep`, in order, all of one
/// approach direction (a precision grid's retract variants): those of
/// EvaluateGridPoint, bit for bit, except that in a kinematic plan they share
/// one placement and approach (GraspSimulator::SimulateRetracts), whose
/// compute time they share evenly.
/// @throws std::invalid_argument when the points are of different directions.
std::vector<database::GraspRecord> EvaluateDirection(const BuildPlan& plan, const Sweep& sweep,
                                                     const std::vector<int>& indices);

}  // namespace graspx::experience::internal
