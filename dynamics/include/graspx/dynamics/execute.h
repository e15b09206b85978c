#pragma once
/// @file
/// Dynamic grasp execution: a Bullet world with the table, the object and
/// the hand, driven by the seed's tactile grasp controller
/// (grasp_controller.h). Phases: approach along +z_P until a hand link first
/// touches the object (the kinematic simulator's travel limit and
/// `no_contact` rule), retract (precision grasps), close, settle, judge, and
/// an optional lift test. See docs/dynamics.md.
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

#include "graspx/dynamics/grasp_controller.h"
#include "graspx/dynamics/grasp_log.h"
#include "graspx/dynamics/judgement.h"
#include "graspx/hands/hand_model.h"
#include "graspx/objects/object.h"
#include "graspx/planner/grasp_simulator.h"

namespace graspx::dynamics {

/// How the hand's links move in Bullet (docs/dynamics.md, "Reduced-coordinate
/// hand (btMultiBody)").
enum class HandDynamics {
  /// A dynamic rigid body per moving link (with its welded descendants)
  /// joined by btHingeConstraints, solved by sequential impulses with the
  /// contacts: the joints hold only as well as the solver converges.
  kRigidBodies,
  /// One Featherstone multibody (btMultiBody): a fixed base (the palm and
  /// the links welded to it) moved by the arm, a revolute link per moving
  /// joint, the joints exact by construction; limits and motors are
  /// multibody constraints. Bullet's multibody solver (3.24) gives every
  /// hand contact two friction rows solved as one cone and no split
  /// impulse, so friction_directions and split_impulse do not change the
  /// hand's contacts, nor does joint_erp apply; warm_starting applies to the
  /// multibody rows too. The base has no velocity (it is moved by pose), so
  /// a moving wrist pushes by penetration recovery only.
  kMultiBody,
};

/// The default simulation and control step (s): 1 kHz. GraspIt!'s own
/// default is 2.5 ms, which halves the cost but holds penetrations and joint
/// drift several times larger (docs/dynamics.md, "Solver settings").
inline constexpr double kDefaultStep = 1e-3;

/// Options of a dynamic grasp execution.
struct DynamicOptions {
  double step = kDefaultStep;   ///< fixed simulation and control step (s), in (0, 0.01]
  double approach_speed = 0.1;  ///< wrist speed along +z_P until contact (m/s), > 0
  double close_time = 2.5;      ///< closing under the controller (s, from the start of closing)
  double settle_time = 0.5;     ///< hold before the grasp is judged (s)
  /// The control law: the seed's pure P law or graspx's (the default; its
  /// additions below, see ControllerParams and docs/dynamics.md).
  ControlLaw controller = ControlLaw::kGraspx;
  double ramp_time = 1.0;          ///< desired grasp force ramp after the first contact (s)
  double desired_force = 5.0;      ///< final desired grasp force f2_des (N), > 0
  double kp = 2.0;                 ///< gain of D = diag(0, kp, 5 kp, kp) (N/N and N/rad)
  bool feed_forward = true;        ///< graspx law: f2 = f2_des + kp e2 + ...
  double ki = 10.0;                ///< graspx law: integral gain on the grasp-force error (1/s)
  double integral_limit = 2.0;     ///< graspx law: |ki * integral| <= this * desired_force
  double kd = 0.004;               ///< graspx law: joint damping in the grasp phase (N m s/rad)
  bool side_estimate = true;       ///< graspx law: f2_act from the sensing side
  bool centre_of_pressure = true;  ///< graspx law: levers at the sensed contacts (J^T)
  bool finger_loops = false;       ///< graspx law: one force loop per finger (measured worse)
  /// graspx law: a finger senses its contacts off the pad too (its other
  /// links, e.g. a Robonaut finger touching with its proximal link), as a
  /// joint-torque or link-skin sensor would; false (default, measured no
  /// better, docs/dynamics.md): the pad only, as the seed.
  bool link_force = false;
  double kv = 0.05;                     ///< velocity-controller gain before contact (N m s/rad)
  double fade_time = 0.05;              ///< velocity controller switched off over this time (s)
  double contact_deceleration = 15.0;   ///< encoder contact detection threshold (rad/s^2)
  double tactile_time_constant = 0.01;  ///< first-order low-pass of the tactile sensors (s)
  /// Hand links collide with each other: the kinematic simulator's pairs
  /// (GraspSimulator::SelfCollisionPairs, GraspIt!'s rule).
  bool self_collision = true;
  /// Every DOF is a moving joint: those that do not close in the grasp type
  /// (closing speed 0: the Barrett spread, the Robonaut thumb j0/j1 and
  /// finger abduction in most types) are held at the preshape by position
  /// control (a velocity motor of at most the joint's effort). Off by
  /// default: welded at the preshape held more of the best kinematic grasps
  /// (docs/dynamics.md, Barrett wrap rice box 9 vs 6 of 10).
  bool drive_all_dofs = false;
  bool lift_test = false;     ///< raise the hand by lift_height after the settle time
  double lift_height = 0.05;  ///< m
  double lift_speed = 0.1;    ///< m/s
  double lift_hold = 0.3;     ///< s held at the top before checking
  /// Sweeps of Bullet's sequential-impulse solver (projected Gauss-Seidel
  /// over the contact, friction, joint and motor rows) per step, in
  /// [1, 1000]. The solver settings below default to Bullet's values;
  /// docs/dynamics.md "Solver settings" measures them.
  int solver_iterations = 20;
  /// Friction directions per contact point, 1 or 2. 1 (Bullet's default):
  /// one row along the sliding velocity (an arbitrary tangent when at rest),
  /// so a contact resists sliding only in that direction within a step; 2:
  /// also the perpendicular one (the friction pyramid of the contact).
  int friction_directions = 1;
  /// Fraction of a contact's penetration removed per step (Bullet's
  /// contact ERP), in [0, 1]; 0.2 (Bullet's default).
  double contact_erp = 0.2;
  /// Fraction of a hinge's positional and limit error corrected per step
  /// (the hinges' ERP), in [0, 1]; 0.2 (Bullet's default).
  double joint_erp = 0.2;
  /// Every contact penetration is removed by a separate position pass that
  /// adds no momentum (Bullet's split impulse from 0 m of depth). false
  /// (default): Bullet's default, which splits only penetrations deeper
  /// than 4 cm, so that the contacts here are pushed apart by a velocity
  /// bias (Baumgarte: contact_erp * depth / step).
  bool split_impulse = false;
  /// Fraction of the previous step's impulses the solver starts from, in
  /// [0, 1]; 0.85 (Bullet's).
  double warm_starting = 0.85;
  /// Armature (kg m^2, >= 0, at most 1e-2): the reflected inertia of a
  /// joint's motor and gears about its axis, added to the inertia of the
  /// body the joint moves (a real finger's drive is much heavier in
  /// rotation than the link; it also evens out the mass ratios the solver
  /// sees). 0 (default): the URDF links only.
  double joint_armature = 0.0;
  /// Bullet's narrow phase (GJK, EPA) skips the shape pairs that cannot
  /// make a contact point: hand links that do not collide with each other,
  /// shapes whose bounds are farther apart than the contact distance. The
  /// same results bit for bit (false: the reference, for tests), faster.
  bool cull_pairs = true;
  /// The hand's model in Bullet; kRigidBodies (default) or kMultiBody.
  HandDynamics hand_dynamics = HandDynamics::kRigidBodies;
  int cone_edges = 8;  ///< friction pyramid edges for the quality
  /// The contacts the judgement evaluates: GraspIt!'s contact model (the
  /// contact-region vertices of the links in contact, judgement.h; default)
  /// or Bullet's manifold points that carried force (the earlier rule).
  JudgementContacts judgement = JudgementContacts::kContactRegions;
  /// The region rule's tolerance (m) beyond the overlap of Bullet's bodies;
  /// 0 (default): the kinematic simulator's contact tolerance (GraspIt!'s
  /// threshold, 0.1 mm) plus the margin by which Bullet's object surface
  /// lies outside the exact one (0.5 mm for hull pieces: tubes, cones,
  /// meshes; 0 for boxes, cylinders, spheres, capsules). Else >= 0.
  double judgement_tolerance = 0.0;
  planner::Metrics metrics = planner::Metrics::kBoth;
};

/// The result of one dynamic execution.
struct DynamicOutcome {
  /// kUnreachable / kInitialCollision as the kinematic simulator;
  /// kTableCollision when the hand meets the table during the approach or
  /// retract; kNoContact when the approach reached its travel limit without
  /// touching the object (the hand then does not close); otherwise the
  /// judgement of the contacts after settling: kForceClosure or
  /// kNoForceClosure (also when the object was lost and no contact is left).
  planner::GraspStatus status = planner::GraspStatus::kNoContact;
  bool force_closure = false;
  double epsilon_l1 = 0.0;
  double volume_l1 = 0.0;
  /// Hand-object contacts at the judgement (after the settle time), in the
  /// object frame O carried along with the object (the object's current
  /// pose), normal into the object, mu of the contact's materials.
  std::vector<planner::GraspContact> contacts;
  Eigen::VectorXd joints;  ///< joint positions at the judgement (rad)
  Eigen::VectorXd dofs;    ///< DOF values at the judgement (rad)
  /// Hand base pose at the judgement in the object's current frame.
  Eigen::Isometry3d X_OH = Eigen::Isometry3d::Identity();
  double approach_travel = 0.0;    ///< wrist travel along +z_P until contact, less the retract (m)
  double final_grasp_force = 0.0;  ///< filtered controlled grasp force f2_act (N)
  double object_displacement = 0.0;  ///< |COM displacement| start -> judgement (m)
  double max_penetration = 0.0;      ///< deepest object contact (table or hand) seen (m, >= 0)
  /// Deepest hand-object contact at the judgement (m, >= 0): the steady
  /// penetration of the held grasp, where max_penetration is the peak.
  double final_penetration = 0.0;
  /// The largest separation of a moving joint seen (m): the distance between
  /// the joint's origin on its parent link and on its child link in any
  /// step; its axis's, the angle (rad) between the axis on the two links.
  /// Rounding only for HandDynamics::kMultiBody (joints exact); the
  /// compliance of the hinge constraints for kRigidBodies.
  double max_joint_drift = 0.0;
  double max_joint_axis_drift = 0.0;
  /// Hand-table contact (within 0.5 mm) at the judgement: a finger stopped
  /// on the table while closing (GraspIt!'s rule: it simply stops there).
  bool table_contact = false;
  bool lifted = false;     ///< lift test: the object rose with the hand (false if not run)
  double sim_time = 0.0;   ///< seconds simulated
  double wall_time = 0.0;  ///< seconds taken
  int steps = 0;           ///< simulation steps
};

/// Executes a grasp dynamically: the hand, preshaped to `grasp`, starts at
/// X_OH_start (hand base in the TRUE object frame O, e.g. from
/// GraspSimulator::PregraspPose, possibly perturbed), moves along +z_P until
/// a hand link touches the object, at most sim.ApproachTravelLimit (as the
/// kinematic simulation; kNoContact beyond), precision grasps back off by
/// `retract` (m), then the fingers close under the controller for
/// close_time + settle_time, and the grasp is judged; then the optional lift
/// test. `sim` gives the travel limit; its object and hand are executed.
/// @throws std::invalid_argument for a non-finite or non-rigid pose, a
///   negative retract, invalid options (named), or a grasp type of the wrong
///   size for the hand.
DynamicOutcome ExecuteGrasp(const planner::GraspSimulator& sim, const hands::GraspType& grasp,
                            const Eigen::Isometry3d& X_OH_start, double retract,
                            const DynamicOptions& options = {}, GraspLog* log = nullptr);

/// As above with a kinematic simulator of `object` and `hand` built with
/// default options (for the travel limit).
DynamicOutcome ExecuteGrasp(const objects::Object& object, const hands::HandModel& hand,
                            const hands::GraspType& grasp, const Eigen::Isometry3d& X_OH_start,
                            double retract, const DynamicOptions& options = {},
                            GraspLog* log = nullptr);

/// The dynamic outcome in the planner's form (status, quality with
/// has_epsilon/has_volume per `metrics`, contacts, joints, dofs, X_OH,
/// approach_travel), so that code written for kinematic outcomes (JSON,
/// database records) can use it. X_OH_pregrasp is the start pose.
planner::GraspOutcome ToGraspOutcome(const DynamicOutcome& outcome,
                                     const Eigen::Isometry3d& X_OH_start,
                                     planner::Metrics metrics = planner::Metrics::kBoth);

/// The dynamic-only fields as a JSON object text (for a record's
/// extra_json): final_grasp_force, object_displacement, max_penetration,
/// table_contact, lifted (or null when the lift test was not run), sim_time,
/// wall_time.
std::string DynamicExtraJson(const DynamicOutcome& outcome, bool lift_test);

}  // namespace graspx::dynamics
