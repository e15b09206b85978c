#pragma once
/// @file
/// `graspx simulate`: one grasp of an object by a hand from one approach,
/// kinematic or dynamic (Bullet + the seed's tactile controller), with its
/// contacts and quality, optionally exported as a mesh and (dynamic) logged.
#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "graspx/dynamics/execute.h"
#include "graspx/experience/inputs.h"
#include "graspx/experience/reporter.h"
#include "graspx/hands/hand_model.h"
#include "graspx/objects/object.h"
#include "graspx/planner/approach.h"
#include "graspx/planner/grasp_simulator.h"

namespace graspx::experience {

struct SimulateRequest {
  ObjectArg object;
  std::string hand;   ///< built-in name or .hand.json
  std::string grasp;  ///< grasp type of the hand
  /// theta, phi, psi (rad)[, retract (m)]: 3 or 4 finite numbers.
  std::vector<double> approach;
  /// Planar object pose on the table: x, y (m), yaw (rad).
  std::array<double, 3> pose = {0.0, 0.0, 0.0};
  /// Planar pose error E = X_BO of the object (planner/robustness.h): dx, dy
  /// (m), yaw (rad). The grasp is planned on the believed object frame B and
  /// executed on the true frame O: the hand starts at E^-1 * X_BH_pregrasp
  /// (one trial of `graspx robustness`). Zero: the planned grasp itself.
  std::array<double, 3> pose_error = {0.0, 0.0, 0.0};
  double tolerance = 1e-4;  ///< contact tolerance (m), in (0, 0.01]
  int cone_edges = 8;       ///< friction pyramid edges, 3..64
  bool dynamic = false;
  std::string log_path;               ///< dynamic only: controller log CSV (atomic)
  bool lift = false;                  ///< dynamic only: lift test
  std::string controller = "graspx";  ///< dynamic only: control law, "graspx" or "seed"
  /// dynamic only: simulation and control step (s), [1e-4, 1e-2]
  /// (docs/dynamics.md, "Solver settings": 2.5 ms, GraspIt!'s, is 2.5x faster
  /// but less accurate)
  double step = dynamics::kDefaultStep;
  double force = 5.0;       ///< dynamic only: desired grasp force (N), (0, 1000]
  std::string export_path;  ///< hand, object and table at the final grasp as a mesh
};

struct SimulateResult {
  SimulateResult(objects::Object o, hands::HandModel h)
      : object(std::move(o)), hand(std::move(h)) {}
  objects::Object object;
  hands::HandModel hand;
  hands::GraspType grasp;
  planner::Approach approach;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();  ///< object frame O in the world W
  planner::GraspOutcome outcome;
  std::optional<dynamics::DynamicOutcome> dynamic;  ///< set with request.dynamic
  bool lift = false;
  std::string log_path;
  std::string controller;                ///< dynamic only: the control law, as requested
  double step = dynamics::kDefaultStep;  ///< dynamic only: the simulation and control step (s)
  std::array<double, 3> pose_error = {0.0, 0.0, 0.0};  ///< dx, dy (m), yaw (rad): as requested
  double wall_time = 0.0;                              ///< seconds the simulation took
};

/// Simulates the grasp; writes the log and the export when asked.
/// @throws core::InputError naming the flag, value, object, hand or grasp at
///   fault (before any work).
SimulateResult Simulate(const SimulateRequest& request, const Reporter& reporter = {});

/// The --json document: OutcomeJson + object, model, hand, grasp, kind,
/// approach, pose_error {dx, dy, yaw}, mode, wall_time, and with dynamic controller,
/// step (s), sim_time, final_grasp_force, object_displacement, max_penetration,
/// lifted (lift test), log.
nlohmann::json ToJson(const SimulateResult& result);

}  // namespace graspx::experience
