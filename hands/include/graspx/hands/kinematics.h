#pragma once
/// @file
/// Pure kinematic functions of a HandModel (frames as in hand_model.h).

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspx/hands/hand_model.h"

namespace graspx::hands {

/// Clamps each DOF value to its [lower, upper] limits.
/// Throws std::invalid_argument if dof_values.size() != num_dofs().
Eigen::VectorXd ClampDofs(const HandModel& hand, const Eigen::VectorXd& dof_values);

/// Joint positions (rad, one per joint) from DOF values: applies the
/// couplings q_joint = ratio * dof + offset and clamps each joint to its
/// limits. Throws std::invalid_argument on a wrong size.
Eigen::VectorXd JointPositions(const HandModel& hand, const Eigen::VectorXd& dof_values);

/// Like JointPositions, but models Barrett breakaway: for each breakaway DOF
/// i, its proximal joint (joints[0]) follows min(dof_values(i),
/// breakaway_values(i)) while its distal joints follow dof_values(i).
/// breakaway_values(i) is the DOF value at which the proximal link stalled
/// (use +infinity, or >= upper, for "not broken away"); ignored for DOFs
/// without breakaway. Throws std::invalid_argument on wrong sizes.
Eigen::VectorXd JointPositionsWithBreakaway(const HandModel& hand,
                                            const Eigen::VectorXd& dof_values,
                                            const Eigen::VectorXd& breakaway_values);

/// Clamps joint positions to the joint limits. Throws on a wrong size.
Eigen::VectorXd ClampJoints(const HandModel& hand, const Eigen::VectorXd& q_joints);

/// Pose X_HL of every link in the hand base frame H (index = link index) for
/// joint positions q_joints (rad, one per joint; not clamped). World poses
/// are X_WH * X_HL. Throws std::invalid_argument on a wrong size.
std::vector<Eigen::Isometry3d> ForwardKinematics(const HandModel& hand,
                                                 const Eigen::VectorXd& q_joints);

/// ForwardKinematics in place: X_HL holds ForwardKinematics(hand, q_last);
/// afterwards it holds ForwardKinematics(hand, q_joints), bit for bit, with
/// only the links recomputed whose chain has a joint value that changed
/// (bitwise) since q_last: changed[l] = 1 for those, 0 for the others (a
/// blocked finger of the closing keeps its poses). Throws
/// std::invalid_argument on a wrong size of q_joints, q_last or X_HL.
void UpdateForwardKinematics(const HandModel& hand, const Eigen::VectorXd& q_joints,
                             const Eigen::VectorXd& q_last, std::vector<Eigen::Isometry3d>* X_HL,
                             std::vector<char>* changed);

/// Fingertip positions p_HT (m) in H, one per HandModel::fingertips().
std::vector<Eigen::Vector3d> FingertipPositions(const HandModel& hand,
                                                const Eigen::VectorXd& q_joints);

/// Translational Jacobian (3 x num_joints) in H of the point C fixed to link
/// `link` at p_LC, w.r.t. the joint positions: v_HC = J * qdot. Columns of
/// joints not on the link's chain are zero. Throws std::invalid_argument on
/// a wrong size or link index.
Eigen::Matrix3Xd PointJacobian(const HandModel& hand, const Eigen::VectorXd& q_joints, int link,
                               const Eigen::Vector3d& p_LC);

/// Joint axis of every joint expressed in H, and the joint origins p_HJ,
/// for q_joints (used for Jacobians / torques).
void JointAxesInHand(const HandModel& hand, const Eigen::VectorXd& q_joints,
                     std::vector<Eigen::Vector3d>* axis_H, std::vector<Eigen::Vector3d>* p_HJ);

}  // namespace graspx::hands
