#include "graspx/hands/kinematics.h"

#include <algorithm>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

namespace graspx::hands {
namespace {

void CheckSize(const HandModel& hand, const Eigen::VectorXd& v, int expected, const char* what) {
  if (v.size() != expected)
    throw std::invalid_argument(std::string(what) + " of hand '" + hand.name() + "' has " +
                                std::to_string(v.size()) + " values, expected " +
                                std::to_string(expected));
}

/// The child link's pose across a joint at angle q (rad), from the parent
/// link's X_HP: the one expression of ForwardKinematics and its update.
Eigen::Isometry3d ChildPose(const Joint& joint, const Eigen::Isometry3d& X_HP, double q) {
  return X_HP * joint.X_PJ * Eigen::AngleAxisd(q, joint.axis_J);
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

}  // namespace

Eigen::VectorXd ClampDofs(const HandModel& hand, const Eigen::VectorXd& dof_values) {
  CheckSize(hand, dof_values, hand.num_dofs(), "DOF vector");
  Eigen::VectorXd out(dof_values.size());
  for (int d = 0; d < hand.num_dofs(); ++d)
    out[d] = std::clamp(dof_values[d], hand.dof(d).lower, hand.dof(d).upper);
  return out;
}

Eigen::VectorXd ClampJoints(const HandModel& hand, const Eigen::VectorXd& q_joints) {
  CheckSize(hand, q_joints, hand.num_joints(), "joint vector");
  Eigen::VectorXd out(q_joints.size());
  for (int j = 0; j < hand.num_joints(); ++j)
    out[j] = std::clamp(q_joints[j], hand.joint(j).lower, hand.joint(j).upper);
  return out;
}

Eigen::VectorXd JointPositionsWithBreakaway(const HandModel& hand,
                                            const Eigen::VectorXd& dof_values,
                                            const Eigen::VectorXd& breakaway_values) {
  CheckSize(hand, dof_values, hand.num_dofs(), "DOF vector");
  CheckSize(hand, breakaway_values, hand.num_dofs(), "breakaway vector");
  Eigen::VectorXd q(hand.num_joints());
  for (int d = 0; d < hand.num_dofs(); ++d) {
    const Dof& dof = hand.dof(d);
    for (size_t c = 0; c < dof.joints.size(); ++c) {
      const Coupling& k = dof.joints[c];
      double value = dof_values[d];
      if (dof.breakaway && c == 0) value = std::min(value, breakaway_values[d]);
      const Joint& joint = hand.joint(k.joint);
      q[k.joint] = std::clamp(k.ratio * value + k.offset, joint.lower, joint.upper);
    }
  }
  return q;
}

Eigen::VectorXd JointPositions(const HandModel& hand, const Eigen::VectorXd& dof_values) {
  CheckSize(hand, dof_values, hand.num_dofs(), "DOF vector");
  return JointPositionsWithBreakaway(
      hand, dof_values,
      Eigen::VectorXd::Constant(hand.num_dofs(), std::numeric_limits<double>::infinity()));
}

std::vector<Eigen::Isometry3d> ForwardKinematics(const HandModel& hand,
                                                 const Eigen::VectorXd& q_joints) {
  CheckSize(hand, q_joints, hand.num_joints(), "joint vector");
  std::vector<Eigen::Isometry3d> X_HL(hand.num_links(), Eigen::Isometry3d::Identity());
  for (int j = 0; j < hand.num_joints(); ++j) {
    const Joint& joint = hand.joint(j);
    X_HL[joint.child_link] = ChildPose(joint, X_HL[joint.parent_link], q_joints[j]);
  }
  return X_HL;
}

void UpdateForwardKinematics(const HandModel& hand, const Eigen::VectorXd& q_joints,
                             const Eigen::VectorXd& q_last, std::vector<Eigen::Isometry3d>* X_HL,
                             std::vector<char>* changed) {
  CheckSize(hand, q_joints, hand.num_joints(), "joint vector");
  CheckSize(hand, q_last, hand.num_joints(), "previous joint vector");
  if (static_cast<int>(X_HL->size()) != hand.num_links())
    throw std::invalid_argument("UpdateForwardKinematics: " + std::to_string(X_HL->size()) +
                                " link poses for hand '" + hand.name() + "', expected " +
                                std::to_string(hand.num_links()));
  changed->assign(hand.num_links(), 0);
  // Joints are in topological order: a parent's flag is final before its
  // children are looked at.
  for (int j = 0; j < hand.num_joints(); ++j) {
    const Joint& joint = hand.joint(j);
    if (!(*changed)[joint.parent_link] && SameBits(q_joints[j], q_last[j])) continue;
    (*X_HL)[joint.child_link] = ChildPose(joint, (*X_HL)[joint.parent_link], q_joints[j]);
    (*changed)[joint.child_link] = 1;
  }
}

std::vector<Eigen::Vector3d> FingertipPositions(const HandModel& hand,
                                                const Eigen::VectorXd& q_joints) {
  const std::vector<Eigen::Isometry3d> X_HL = ForwardKinematics(hand, q_joints);
  std::vector<Eigen::Vector3d> out;
  out.reserve(hand.fingertips().size());
  for (const Fingertip& tip : hand.fingertips()) out.push_back(X_HL[tip.link] * tip.p_LT);
  return out;
}

void JointAxesInHand(const HandModel& hand, const Eigen::VectorXd& q_joints,
                     std::vector<Eigen::Vector3d>* axis_H, std::vector<Eigen::Vector3d>* p_HJ) {
  const std::vector<Eigen::Isometry3d> X_HL = ForwardKinematics(hand, q_joints);
  if (axis_H) axis_H->resize(hand.num_joints());
  if (p_HJ) p_HJ->resize(hand.num_joints());
  for (int j = 0; j < hand.num_joints(); ++j) {
    const Joint& joint = hand.joint(j);
    const Eigen::Isometry3d X_HJ = X_HL[joint.parent_link] * joint.X_PJ;
    if (axis_H) (*axis_H)[j] = X_HJ.linear() * joint.axis_J;
    if (p_HJ) (*p_HJ)[j] = X_HJ.translation();
  }
}

Eigen::Matrix3Xd PointJacobian(const HandModel& hand, const Eigen::VectorXd& q_joints, int link,
                               const Eigen::Vector3d& p_LC) {
  if (link < 0 || link >= hand.num_links())
    throw std::invalid_argument("PointJacobian: link index " + std::to_string(link) +
                                " out of range for hand '" + hand.name() + "'");
  std::vector<Eigen::Vector3d> axis_H, p_HJ;
  JointAxesInHand(hand, q_joints, &axis_H, &p_HJ);
  const Eigen::Vector3d p_HC = ForwardKinematics(hand, q_joints)[link] * p_LC;
  Eigen::Matrix3Xd J = Eigen::Matrix3Xd::Zero(3, hand.num_joints());
  for (int l = link; hand.link(l).parent_joint >= 0;) {
    const int j = hand.link(l).parent_joint;
    J.col(j) = axis_H[j].cross(p_HC - p_HJ[j]);
    l = hand.joint(j).parent_link;
  }
  return J;
}

}  // namespace graspx::hands
