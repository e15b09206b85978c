#pragma once
/// @file
/// Dynamic grasp execution (issue #6): a Bullet world with the table, the
/// object and the hand, and the tactile grasp controller of the seed
/// (section 4.2, Eqs. 3-10). See docs/dynamics.md.
///
/// Frames: O the object frame at the START of the execution (the table is
/// the plane z_O = 0; gravity is -z_O), H the hand base frame, P the palm
/// frame (+z_P = approach direction), L link frames, S tactile sensor frames.
/// SI units: metres, radians, seconds, newtons, kilograms.
///
/// Thread-safe: every ExecuteGrasp call owns its Bullet world (no globals),
/// and deterministic: same inputs give the same outputs (no wall clock is
/// used in the simulation; wall_time is only measured).
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspx/hands/hand_model.h"
#include "graspx/objects/object.h"
#include "graspx/planner/grasp_simulator.h"

namespace graspx::dynamics {

/// Options of a dynamic grasp execution.
struct DynamicOptions {
  double step = 1e-3;            ///< fixed simulation and control step (s), in (0, 0.01]
  double approach_speed = 0.1;   ///< wrist speed along +z_P until contact (m/s), > 0
  double max_approach_time = 2;  ///< approach time limit (s)
  double close_time = 2.5;       ///< closing under the controller (s, from the start of closing)
  double settle_time = 0.5;      ///< hold before the grasp is judged (s)
  double ramp_time = 1.0;        ///< desired grasp force ramp after the first contact (s)
  double desired_force = 5.0;    ///< final desired grasp force f2_des (N), > 0
  double kp = 2.0;               ///< gain of D = diag(0, kp, 5 kp, kp) (N/N and N/rad)
  double ki = 4.0;          ///< integral gain on the grasp-force error (1/s); 0 = the seed's pure P
  double kd = 0.004;        ///< joint damping of the grasp controller (N m s/rad)
  double kv = 0.05;         ///< velocity-controller gain before contact (N m s/rad)
  double fade_time = 0.05;  ///< velocity controller switched off over this time (s)
  double contact_deceleration = 15.0;   ///< encoder contact detection threshold (rad/s^2)
  double tactile_time_constant = 0.01;  ///< first-order low-pass of the tactile sensors (s)
  bool lift_test = false;               ///< raise the hand by lift_height after the settle time
  double lift_height = 0.05;            ///< m
  double lift_speed = 0.1;              ///< m/s
  double lift_hold = 0.3;               ///< s held at the top before checking
  int solver_iterations = 20;           ///< Bullet sequential-impulse iterations
  int cone_edges = 8;                   ///< friction pyramid edges for the quality
  planner::Metrics metrics = planner::Metrics::kBoth;
};

/// The result of one dynamic execution.
struct DynamicOutcome {
  planner::GraspStatus status = planner::GraspStatus::kNoContact;
  bool force_closure = false;
  double epsilon_l1 = 0.0;
  double volume_l1 = 0.0;
  /// Hand-object contacts at the judgement (after the settle time), in the
  /// object frame O carried along with the object (the object's current
  /// pose), normal into the object, mu of the link/object materials.
  std::vector<planner::GraspContact> contacts;
  Eigen::VectorXd joints;  ///< joint positions at the judgement (rad)
  Eigen::VectorXd dofs;    ///< DOF values at the judgement (rad)
  /// Hand base pose at the judgement in the object's current frame.
  Eigen::Isometry3d X_OH = Eigen::Isometry3d::Identity();
  double final_grasp_force = 0.0;    ///< filtered controlled grasp force f2_act (N)
  double object_displacement = 0.0;  ///< |COM displacement| start -> judgement (m)
  double max_penetration = 0.0;      ///< deepest object contact (table or hand) seen (m, >= 0)
  bool lifted = false;     ///< lift test: the object rose with the hand (false if not run)
  double sim_time = 0.0;   ///< seconds simulated
  double wall_time = 0.0;  ///< seconds taken
  int steps = 0;           ///< simulation steps
};

/// One row of the log (the data of the seed's Fig. 12), one per control step.
struct GraspLogRow {
  double t = 0.0;                       ///< s
  int phase = 0;                        ///< 0 approach, 1 closing, 2 lift
  double grasp_force = 0.0;             ///< f2_act, the controlled total grasp force (N)
  double grasp_force_des = 0.0;         ///< f2_des (N)
  double x2 = 0.0, x3 = 0.0, x4 = 0.0;  ///< controller variables (rad)
  Eigen::VectorXd joints;               ///< joint angles (rad)
  Eigen::VectorXd dof_torques;          ///< controller outputs, per DOF (N m)
  Eigen::VectorXd tactile;              ///< filtered normal force per controller sensor (N)
};

/// A log of an execution.
struct GraspLog {
  std::vector<std::string> joint_names;
  std::vector<std::string> dof_names;
  std::vector<std::string> sensor_names;
  std::vector<GraspLogRow> rows;
  /// Writes a CSV file: t, phase, grasp_force, grasp_force_des, x2, x3, x4,
  /// one column per joint (q_<joint>), per DOF torque (tau_<dof>) and per
  /// tactile sensor (force_<sensor>).
  /// @throws std::invalid_argument naming the file when it cannot be written.
  void WriteCsv(const std::string& path) const;
};

/// Executes a grasp dynamically: the hand, preshaped to `grasp`, starts at
/// X_OH_start (hand base in the TRUE object frame O, e.g. from
/// GraspSimulator::PregraspPose, possibly perturbed), moves along +z_P until
/// a hand link touches the object (or the table: kTableCollision), precision
/// grasps back off by `retract` (m), then the fingers close under the
/// controller for close_time + settle_time, and the grasp is judged; then
/// the optional lift test.
/// @throws std::invalid_argument for a non-finite or non-rigid pose, a
///   negative retract, invalid options (named), or a grasp type of the wrong
///   size for the hand.
DynamicOutcome ExecuteGrasp(const objects::Object& object, const hands::HandModel& hand,
                            const hands::GraspType& grasp, const Eigen::Isometry3d& X_OH_start,
                            double retract, const DynamicOptions& options = {},
                            GraspLog* log = nullptr);

/// The dynamic outcome in the planner's form (status, quality with
/// has_epsilon/has_volume per `metrics`, contacts, joints, dofs, X_OH), so
/// that code written for kinematic outcomes (JSON, database records) can
/// use it. X_OH_pregrasp is the start pose.
planner::GraspOutcome ToGraspOutcome(const DynamicOutcome& outcome,
                                     const Eigen::Isometry3d& X_OH_start,
                                     planner::Metrics metrics = planner::Metrics::kBoth);

/// The dynamic-only fields as a JSON object text (for a record's
/// extra_json): final_grasp_force, object_displacement, max_penetration,
/// lifted (or null when the lift test was not run), sim_time, wall_time.
std::string DynamicExtraJson(const DynamicOutcome& outcome, bool lift_test);

}  // namespace graspx::dynamics
