#pragma once
/// @file
/// `graspx robustness`: success rate of the best stored grasps of an object x
/// hand x grasp type under simulated object pose errors (the seed's section
/// VII-B), optionally each grasp's rotation error tolerance (Table II).
/// Conventions: graspx/planner/robustness.h and docs/robustness.md.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "graspx/database/records.h"
#include "graspx/experience/inputs.h"
#include "graspx/experience/reporter.h"
#include "graspx/planner/robustness.h"

namespace graspx::experience {

inline constexpr double kPi = 3.14159265358979323846;

struct RobustnessRequest {
  std::string db;             ///< database holding the grasps (must exist)
  ObjectArg object;           ///< the object and the model the grasps were planned on
  std::string execute_model;  ///< model the grasps are executed on ("" = object.model)
  std::string hand, grasp;
  int top = 50;  ///< the K best stored force-closure kinematic grasps, 1..100000
  std::vector<double> errors = {0, 0.01, 0.02, 0.03, 0.04};  ///< translation errors (m), 0..10
  int trials = 50;  ///< per error level, 1..1000000 (at most 1e7 in all)
  bool rotations = false;
  double rotation_step = kPi / 180;  ///< rad, (0, max_rotation], <= 100000 steps
  double max_rotation = kPi;         ///< rad, (0, pi]
  long long seed = 1;                ///< >= 0
  int threads = 0;                   ///< 0 = all cores
  bool dynamic = false;  ///< execute with the Bullet dynamics and the tactile controller
  bool lift = false;     ///< dynamic only: success also needs the object lifted
  std::string controller = "graspx";  ///< dynamic only: control law, "graspx" or "seed"
  /// dynamic only: simulation and control step (s), [1e-4, 1e-2]
  /// (docs/dynamics.md, "Solver settings": 2.5 ms, GraspIt!'s, is 2.5x faster
  /// but less accurate)
  double step = dynamics::kDefaultStep;
  bool store = true;     ///< store each grasp's success rate (robustness column)
  bool details = false;  ///< JSON: every trial too
  std::string csv;       ///< write levels and per-grasp results as CSV (atomic)
  std::string svg;       ///< write a success-rate chart as SVG (atomic)
};

struct RobustnessResult {
  RobustnessRequest request;
  std::string object, model, execute_model, hand, grasp, kind;
  bool precision = false;
  std::string metric;  ///< "epsilon_l1" (power) or "volume_l1" (precision) ranks the grasps
  std::vector<database::GraspRecord> records;  ///< the tested grasps, best first
  planner::RobustnessReport report;
  bool stored_robustness = false;  ///< the database was written
  int stored = 0;                  ///< grasps whose robustness was stored
  int threads = 1;
  double seconds = 0.0;
};

/// Checks the request's values (before anything is loaded).
/// @throws core::InputError naming the flag at fault.
void CheckRobustnessRequest(const RobustnessRequest& request);

/// Runs the study, stores the robustness and writes the CSV and SVG files
/// when asked. A read-only database is not written (warning).
/// @throws core::InputError for a bad request, a missing database or no
///   stored grasps.
RobustnessResult RunRobustness(const RobustnessRequest& request, const Reporter& reporter = {});

/// The --json document: object, model, execute_model, hand, grasp, kind,
/// mode, lift_test, controller and step (s) (dynamic), seed, trials, errors,
/// tested_grasps, metric, levels [{error, trials, successes, success_rate,
/// statuses}],
/// trial_details (details), grasps [...], rotation_tolerance... (rotations),
/// stored, threads, seconds.
nlohmann::json ToJson(const RobustnessResult& result);

/// The CSV report: one "level" row per error level, one "grasp" row per
/// tested grasp.
std::string RobustnessCsv(const RobustnessResult& result);
/// The SVG chart of success rate against translation error.
std::string RobustnessSvg(const RobustnessResult& result);

}  // namespace graspx::experience
