#pragma once
/// @file
/// Robustness of stored grasps to errors in the estimated object pose (the
/// seed's "Introducing Error in Pose Estimation" and its rotation error
/// tolerance, Table II).
///
/// Frames and the error convention:
///  - O is the TRUE object frame (where the object really is), B the BELIEVED
///    object frame (where the robot's pose estimate puts it). Both lie on the
///    table: their z axes are vertical and their origins on the table plane,
///    so a planar error moves the object, never the table top.
///  - A stored grasp was planned in the object's frame, so its pre-grasp pose
///    of the hand base H is X_BH = X_OH_pregrasp as stored. The robot places
///    the hand there relative to what it believes.
///  - The pose error E = X_BO is the pose of the true object frame in the
///    believed one: E = [Rz(yaw) | (dx, dy, 0)], i.e. the object really
///    stands (dx, dy) away from where the robot believes, turned by yaw
///    about its vertical axis through the origin of O (the footprint centre).
///  - The hand therefore starts, in the true object frame, at
///      X_OH_start = X_OB * X_BH = E^-1 * X_OH_pregrasp,
///    and the grasp is executed from there (move along the approach until
///    contact, retract for precision grasps, close).
///
/// Sweeps: for every translation error length e and trial t, the direction
/// alpha_t of the offset is the t-th draw of the seeded generator (the same
/// direction for trial t at every error level: common random numbers, so a
/// level's result does not depend on which other levels are swept), the
/// offset is (dx, dy) = e (cos alpha_t, sin alpha_t), and trial t executes
/// tested grasp t mod K (round-robin over the K tested grasps, the seed's "50
/// grasps using different approaches"). All random numbers are drawn up front
/// by std::mt19937_64 with a fixed mapping to [0, 1) (the top 53 bits), so
/// results are identical for any thread count.
///
/// Rotation error tolerance: for each tested grasp the yaw error is stepped
/// k * step, k = 0, 1, 2, ... up to max_rotation, on each sign separately; the
/// tolerance of a sign is the largest k * step such that every step from 0 to
/// it keeps success. The grasp's tolerance is the smaller of the two signs
/// (the symmetric interval [-tol, tol] that the grasp survives at every
/// sampled angle). Reaching max_rotation = pi on both sides means any
/// rotation. A grasp that already fails at zero error has tolerance 0.
///
/// Units: metres and radians. Success is decided by a GraspExecutor; the
/// kinematic one (KinematicExecutor) counts force closure as success, as in
/// the seed.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspx/hands/hand_model.h"
#include "graspx/planner/grasp_simulator.h"

namespace graspx::planner {

/// A planar pose error E = X_BO (see the file comment): translation (m) in
/// the table plane and rotation (rad) about the vertical axis.
struct PlanarPoseError {
  double dx = 0.0;
  double dy = 0.0;
  double yaw = 0.0;
};

/// E = X_BO as an isometry: rotation Rz(yaw), translation (dx, dy, 0).
Eigen::Isometry3d PoseErrorTransform(const PlanarPoseError& error);

/// The start pose of the hand base in the true object frame O,
/// X_OH_start = E^-1 * X_BH_pregrasp, for a grasp planned at X_BH_pregrasp
/// in the believed object frame B.
Eigen::Isometry3d TrueStartPose(const Eigen::Isometry3d& X_BH_pregrasp,
                                const PlanarPoseError& error);

/// One stored grasp to be tested.
struct RobustGrasp {
  /// Pre-grasp pose of the hand base H in the believed object frame B (the
  /// stored X_OH_pregrasp).
  Eigen::Isometry3d X_BH_pregrasp = Eigen::Isometry3d::Identity();
  double retract = 0.0;  ///< precision grasps' retract distance (m), 0 for power grasps
};

/// Outcome of executing one grasp from one start pose.
struct ExecutionResult {
  bool success = false;  ///< force closure (kinematic) or a held object (dynamic)
  std::string status;    ///< status name, e.g. "force_closure", "no_contact"
};

/// Executes tested grasp number `grasp` (an index into the tested grasps)
/// from the hand base start pose X_OH_start in the true object frame O. Must
/// be deterministic and, when a sweep uses more than one thread, safe to
/// call concurrently.
using GraspExecutor =
    std::function<ExecutionResult(int grasp, const Eigen::Isometry3d& X_OH_start)>;

/// The kinematic executor: GraspSimulator::SimulateFrom with the grasp's
/// retract; success is status kForceClosure. `simulator` (built on the model
/// the grasps are executed on), `grasp_type` and `grasps` are referenced, not
/// copied: they must outlive the executor.
GraspExecutor KinematicExecutor(const GraspSimulator& simulator, const hands::GraspType& grasp_type,
                                const std::vector<RobustGrasp>& grasps);

/// Options of a robustness sweep.
struct RobustnessOptions {
  /// Translation error lengths (m), each finite and >= 0, e.g. {0, 0.01,
  /// 0.02, 0.03, 0.04} as in the seed.
  std::vector<double> errors;
  int trials = 50;         ///< trials per error level, >= 1
  std::uint64_t seed = 1;  ///< seed of the std::mt19937_64 drawing the directions
  int threads = 1;         ///< worker threads (>= 1); results do not depend on it
  bool rotations = false;  ///< also measure each grasp's rotation error tolerance
  double rotation_step = 3.14159265358979323846 / 180;  ///< rad, in (0, max_rotation]
  double max_rotation = 3.14159265358979323846;         ///< rad, in (0, pi]
};

/// One trial of the translation sweep.
struct TrialResult {
  int level = 0;           ///< index into RobustnessOptions::errors
  int trial = 0;           ///< index within the level
  int grasp = 0;           ///< tested grasp index (trial mod K)
  double direction = 0.0;  ///< alpha (rad) of the offset direction in B
  PlanarPoseError error;   ///< the pose error applied
  ExecutionResult result;
};

/// Success rate at one error level.
struct LevelResult {
  double error = 0.0;  ///< translation error length (m)
  int trials = 0;
  int successes = 0;
  double success_rate = 0.0;  ///< successes / trials
};

/// Rotation error tolerance of one grasp (rad).
struct RotationTolerance {
  double positive = 0.0;   ///< largest tolerated yaw error, yaw > 0
  double negative = 0.0;   ///< largest tolerated |yaw| error, yaw < 0
  double tolerance = 0.0;  ///< min(positive, negative)
  bool success_at_zero = false;
  int evaluations = 0;  ///< executions spent on this grasp
};

/// Per-grasp summary over all error levels.
struct GraspSummary {
  int trials = 0;
  int successes = 0;
  double success_rate = 0.0;  ///< over all its trials at all levels (0 when it had none)
  bool rotation_tested = false;
  RotationTolerance rotation;
};

/// Result of a sweep.
struct RobustnessReport {
  std::vector<LevelResult> levels;   ///< in the order of RobustnessOptions::errors
  std::vector<GraspSummary> grasps;  ///< one per tested grasp
  std::vector<TrialResult> trials;   ///< level-major, then trial order
};

/// The offset directions alpha_t in [0, 2 pi), t = 0..n-1: the t-th draw u_t
/// of std::mt19937_64(seed) mapped as u_t = (x >> 11) * 2^-53, alpha_t =
/// 2 pi u_t. Portable: the same numbers on every platform.
std::vector<double> DrawDirections(std::uint64_t seed, int n);

/// Runs the translation sweep (and, with options.rotations, the rotation
/// tolerance search) over `grasps.size()` tested grasps with `execute`.
/// @throws std::invalid_argument when grasps is empty, an error is negative
///   or not finite, errors is empty, trials < 1, threads < 1, or the rotation
///   step / maximum is out of range. Exceptions thrown by `execute` are
///   rethrown (the first, in trial order). The rotation step must be in
///   (0, max_rotation] with at most 100000 steps to max_rotation, which must
///   be in (0, pi].
RobustnessReport EvaluateRobustness(const std::vector<RobustGrasp>& grasps,
                                    const GraspExecutor& execute, const RobustnessOptions& options);

/// Only the rotation error tolerance of one grasp (sequential; see the file
/// comment for the definition).
/// @throws std::invalid_argument for a step or maximum out of range (as for
///   EvaluateRobustness).
RotationTolerance RotationErrorTolerance(int grasp, const RobustGrasp& tested,
                                         const GraspExecutor& execute, double step,
                                         double max_rotation);

}  // namespace graspx::planner
