// The hand's actuators: DOF state, joint commands, couplings, breakaway.
#include "hand_drive.h"

#include <algorithm>
#include <cmath>

namespace graspx::dynamics {
namespace {
constexpr double kMaxHoldRate = 2.0;  // rad/s: a held DOF returns to its preshape at most this fast
}  // namespace

MovingParts MovingPartsOf(const hands::HandModel& hand, const hands::GraspType& grasp,
                          bool drive_all) {
  MovingParts m;
  m.dof.assign(hand.num_dofs(), false);
  m.closing.assign(hand.num_dofs(), false);
  m.preshape = grasp.preshape;
  for (int d = 0; d < hand.num_dofs(); ++d) {
    m.closing[d] = grasp.closing_speed(d) > 0;
    m.dof[d] = m.closing[d] || drive_all;
  }
  m.joint.assign(hand.num_joints(), false);
  for (int j = 0; j < hand.num_joints(); ++j) m.joint[j] = m.dof[hand.dof_of_joint(j)];
  return m;
}

int DrivingCoupling(const hands::Dof& dof, bool broken) {
  return broken && dof.joints.size() > 1 ? 1 : 0;
}

void DofsFromJoints(const hands::HandModel& hand, const BreakawayState& breakaway,
                    const Eigen::VectorXd& q, const Eigen::VectorXd& qd, Eigen::VectorXd* s,
                    Eigen::VectorXd* sd) {
  const int nd = hand.num_dofs();
  s->resize(nd);
  sd->resize(nd);
  for (int d = 0; d < nd; ++d) {
    const hands::Dof& dof = hand.dof(d);
    const hands::Coupling& c = dof.joints[DrivingCoupling(dof, breakaway.broken[d])];
    const double ratio = c.ratio != 0 ? c.ratio : 1.0;  // a zero ratio never drives
    (*s)(d) = (q(c.joint) - c.offset) / ratio;
    (*sd)(d) = qd(c.joint) / ratio;
  }
}

std::vector<JointCommand> DriveJoints(const hands::HandModel& hand, const MovingParts& moving,
                                      const BreakawayState& breakaway,
                                      const Eigen::VectorXd& tau_dof,
                                      const std::vector<Damper>& dampers, const Eigen::VectorXd& q,
                                      const Eigen::VectorXd& s, const Eigen::VectorXd& sd,
                                      double dt) {
  std::vector<JointCommand> cmd(hand.num_joints());
  for (int d = 0; d < hand.num_dofs(); ++d) {
    if (!moving.dof[d]) continue;
    const hands::Dof& dof = hand.dof(d);
    const bool broken = breakaway.broken[d];
    const int k_drive = DrivingCoupling(dof, broken);
    const hands::Coupling& drive = dof.joints[k_drive];
    const hands::Joint& jd = hand.joint(drive.joint);
    const double limit = jd.max_effort > 0 ? jd.max_effort : 5.0;
    const double ratio = drive.ratio != 0 ? drive.ratio : 1.0;
    JointCommand& dc = cmd[drive.joint];
    dc.torque = std::clamp(tau_dof(d) / ratio, -limit, limit);
    if (!moving.closing[d]) {  // held at the preshape by position control
      dc.motor = true;
      dc.motor_velocity =
          ratio * std::clamp((moving.preshape(d) - s(d)) / (5 * dt), -kMaxHoldRate, kMaxHoldRate);
      dc.motor_torque = limit;
    } else if (!dampers.empty() && dampers[d].gain > 0) {
      dc.motor = true;
      dc.motor_velocity = ratio * dampers[d].rate;
      dc.motor_torque =
          std::min(limit, dampers[d].gain * std::abs(dampers[d].rate - sd(d)) / std::abs(ratio));
    }
    for (int k = 0; k < static_cast<int>(dof.joints.size()); ++k) {
      if (k == k_drive) continue;
      const hands::Coupling& c = dof.joints[k];
      JointCommand& jc = cmd[c.joint];
      if (broken && k == 0) {  // breakaway: the proximal joint is held where it stalled
        jc.motor = true;
        jc.motor_velocity = (breakaway.hold[d] - q(c.joint)) / (5 * dt);
        jc.motor_torque = 5.0;
      } else if (!broken) {  // coupling: ratio * dof + offset, with position correction
        const double target = c.ratio * s(d) + c.offset;
        jc.motor = true;
        jc.motor_velocity = c.ratio * sd(d) + (target - q(c.joint)) / (5 * dt);
        jc.motor_torque = 2.0;
      }
    }
  }
  return cmd;
}

void UpdateBreakaway(const hands::HandModel& hand, const MovingParts& moving,
                     const Eigen::VectorXd& tau_dof, const Eigen::VectorXd& sd,
                     const Eigen::VectorXd& q, const std::vector<bool>& link_touches_object,
                     BreakawayState* breakaway) {
  for (int d = 0; d < hand.num_dofs(); ++d) {
    const hands::Dof& dof = hand.dof(d);
    if (!moving.closing[d] || !dof.breakaway || breakaway->broken[d] || dof.joints.size() < 2)
      continue;
    if (tau_dof(d) < dof.breakaway_torque || std::abs(sd(d)) > 0.05) continue;
    const int proximal = dof.joints[0].joint;
    const int proximal_link = hand.joint(proximal).child_link;
    if (!link_touches_object[proximal_link]) continue;
    // The clutch only lets a free distal link close: with a distal link on
    // the object already, breaking away would change nothing but the drive.
    bool distal_touches = false;
    for (std::size_t k = 1; k < dof.joints.size(); ++k) {
      const int l = hand.joint(dof.joints[k].joint).child_link;
      distal_touches = distal_touches || link_touches_object[l];
    }
    if (distal_touches) continue;
    breakaway->broken[d] = true;
    breakaway->hold[d] = q(proximal);
  }
}

}  // namespace graspx::dynamics
