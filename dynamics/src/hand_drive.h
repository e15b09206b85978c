#pragma once
// The hand's actuators in the dynamic world (no physics engine here): DOF
// values from the measured joints, DOF torques to joint torques, the
// couplings slaved by velocity motors, and the Barrett TorqueSwitch
// (breakaway). Angles in rad, rates in rad/s, torques in N m, time in s.
#include <vector>

#include <Eigen/Core>

#include "graspx/dynamics/grasp_controller.h"
#include "graspx/hands/hand_model.h"

namespace graspx::dynamics {

/// Which DOFs are simulated as moving joints in a grasp type and which of
/// them close. A DOF closes when its closing speed is > 0; with
/// `drive_all` every other DOF moves too, held at its preshape value by
/// position control (DriveJoints), else it is welded at the preshape.
struct MovingParts {
  std::vector<bool> dof;      ///< per DOF: a moving (driven) joint
  std::vector<bool> closing;  ///< per DOF: closes (closing speed > 0)
  std::vector<bool> joint;    ///< per joint: its DOF moves
  Eigen::VectorXd preshape;   ///< the grasp type's DOF values (rad), the held DOFs' targets
};
MovingParts MovingPartsOf(const hands::HandModel& hand, const hands::GraspType& grasp,
                          bool drive_all = true);

/// Breakaway state of the DOFs (one-way, as on the real hand).
struct BreakawayState {
  std::vector<bool> broken;  ///< per DOF: the proximal joint is held
  std::vector<double> hold;  ///< per DOF: the proximal joint angle held (rad)
  explicit BreakawayState(int num_dofs = 0) : broken(num_dofs, false), hold(num_dofs, 0.0) {}
};

/// Index in dof.joints of the joint that drives the DOF: the first (the
/// proximal joint), after breakaway the second (the distal joint).
int DrivingCoupling(const hands::Dof& dof, bool broken);

/// DOF values s = (q_drive - offset) / ratio and rates sd = qd_drive / ratio
/// of the driving joint (a zero ratio counts as 1).
void DofsFromJoints(const hands::HandModel& hand, const BreakawayState& breakaway,
                    const Eigen::VectorXd& q, const Eigen::VectorXd& qd, Eigen::VectorXd* s,
                    Eigen::VectorXd* sd);

/// What the hand's actuators do to one joint during a step.
struct JointCommand {
  double torque = 0.0;          ///< N m about the joint axis on the child (the parent gets -torque)
  bool motor = false;           ///< a velocity motor acts on the joint
  double motor_velocity = 0.0;  ///< rad/s, the motor's target rate
  double motor_torque = 0.0;    ///< N m, the most the motor may apply
};

/// Joint commands for DOF torques tau_dof and dampers (grasp_controller.h;
/// empty: none): the driving joint gets tau_dof / ratio, clamped to its URDF
/// effort (5 N m when none is given), and its damper as a velocity motor
/// towards ratio * rate of at most gain |rate - sd| / |ratio|;
/// every further coupled joint follows ratio * s + offset by a velocity motor
/// with target rate ratio * sd + (target - q) / (5 dt), at most 2 N m; after
/// breakaway the proximal joint is held at its angle by a motor of at most
/// 5 N m and the distal joint is driven. A moving DOF that does not close is
/// held at its preshape value: its driving joint gets tau_dof / ratio (the
/// gravity feed-forward) and a velocity motor towards the preshape
/// (rate (preshape - s) / (5 dt), at most 2 rad/s) of at most the joint's
/// effort; its dampers are ignored. Joints of DOFs that do not move get no
/// command.
std::vector<JointCommand> DriveJoints(const hands::HandModel& hand, const MovingParts& moving,
                                      const BreakawayState& breakaway,
                                      const Eigen::VectorXd& tau_dof,
                                      const std::vector<Damper>& dampers, const Eigen::VectorXd& q,
                                      const Eigen::VectorXd& s, const Eigen::VectorXd& sd,
                                      double dt);

/// Breakaway (Barrett TorqueSwitch): a closing breakaway DOF with at least two
/// joints breaks when its commanded torque exceeds breakaway_torque, it has
/// stalled (|sd| < 0.05 rad/s), its proximal link touches the object
/// (link_touches_object, per link) and none of its distal links does (the
/// clutch lets a free distal link close; with the distal link on the object
/// breaking away would change nothing but the drive, and in the grasp phase
/// it made the controller's finger closure jump); its proximal joint angle q
/// is then held.
void UpdateBreakaway(const hands::HandModel& hand, const MovingParts& moving,
                     const Eigen::VectorXd& tau_dof, const Eigen::VectorXd& sd,
                     const Eigen::VectorXd& q, const std::vector<bool>& link_touches_object,
                     BreakawayState* breakaway);

}  // namespace graspx::dynamics
