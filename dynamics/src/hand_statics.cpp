// Gravity feed-forward and pad levers from the hand's kinematics.
#include "hand_statics.h"

namespace graspx::dynamics {

std::vector<std::vector<bool>> DownstreamLinks(const hands::HandModel& hand) {
  std::vector<std::vector<bool>> down(hand.num_joints(),
                                      std::vector<bool>(hand.num_links(), false));
  for (int l = 0; l < hand.num_links(); ++l) {
    for (int j = hand.link(l).parent_joint; j >= 0;
         j = hand.link(hand.joint(j).parent_link).parent_joint)
      down[j][l] = true;
  }
  return down;
}

Eigen::VectorXd GravityCompensation(const hands::HandModel& hand, const MovingParts& moving,
                                    const BreakawayState& breakaway,
                                    const std::vector<std::vector<bool>>& downstream,
                                    const std::vector<Eigen::Isometry3d>& X_WL,
                                    const Eigen::Vector3d& g_W) {
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(hand.num_dofs());
  for (int d = 0; d < hand.num_dofs(); ++d) {
    if (!moving.dof[d]) continue;
    const hands::Dof& dof = hand.dof(d);
    const hands::Coupling& c = dof.joints[DrivingCoupling(dof, breakaway.broken[d])];
    const hands::Joint& joint = hand.joint(c.joint);
    const Eigen::Isometry3d X_WJ = X_WL[joint.parent_link] * joint.X_PJ;
    const Eigen::Vector3d a_W = X_WJ.linear() * joint.axis_J;
    double tau_joint = 0.0;
    for (int l = 0; l < hand.num_links(); ++l) {
      if (!downstream[c.joint][l]) continue;
      const hands::Link& link = hand.link(l);
      const Eigen::Vector3d p_WLcm = X_WL[l] * link.p_LLcm;
      tau_joint += a_W.dot((p_WLcm - X_WJ.translation()).cross(link.mass * g_W));
    }
    tau(d) = -tau_joint * c.ratio;
  }
  return tau;
}

namespace {

/// The rate of p_W along n_W per unit rate of DOF d, for a point on `link`.
double LeverAt(const hands::HandModel& hand, int d, const BreakawayState& breakaway,
               const std::vector<std::vector<bool>>& downstream,
               const std::vector<Eigen::Isometry3d>& X_WL, int link, const Eigen::Vector3d& p_W,
               const Eigen::Vector3d& n_W) {
  const hands::Dof& dof = hand.dof(d);
  const bool broken = breakaway.broken[d];
  const int first = DrivingCoupling(dof, broken);
  const int last = broken ? first + 1 : static_cast<int>(dof.joints.size());
  double lever = 0.0;
  for (int k = first; k < last; ++k) {
    const hands::Coupling& c = dof.joints[k];
    if (!downstream[c.joint][link]) continue;
    const hands::Joint& joint = hand.joint(c.joint);
    const Eigen::Isometry3d X_WJ = X_WL[joint.parent_link] * joint.X_PJ;
    const Eigen::Vector3d a_W = X_WJ.linear() * joint.axis_J;
    lever += c.ratio * n_W.dot(a_W.cross(p_W - X_WJ.translation()));
  }
  return lever;
}

}  // namespace

Eigen::MatrixXd SensedContactLevers(const hands::HandModel& hand,
                                    const std::vector<ControlledFinger>& fingers,
                                    const BreakawayState& breakaway,
                                    const std::vector<std::vector<bool>>& downstream,
                                    const std::vector<Eigen::Isometry3d>& X_WL,
                                    const std::vector<std::vector<HandContact>>& sensed) {
  Eigen::MatrixXd lever = PadLevers(hand, fingers, breakaway, downstream, X_WL);
  for (int i = 0; i < static_cast<int>(fingers.size()); ++i) {
    double total = 0.0;
    for (const HandContact& c : sensed[i]) total += c.normal_force;
    if (!(total > 1e-9)) continue;
    for (int d : fingers[i].dofs) {
      double l = 0.0;
      for (const HandContact& c : sensed[i])
        l += c.normal_force / total *
             LeverAt(hand, d, breakaway, downstream, X_WL, c.link, c.p_W, c.n_W);
      lever(i, d) = l;
    }
  }
  return lever;
}

Eigen::MatrixXd PadLevers(const hands::HandModel& hand,
                          const std::vector<ControlledFinger>& fingers,
                          const BreakawayState& breakaway,
                          const std::vector<std::vector<bool>>& downstream,
                          const std::vector<Eigen::Isometry3d>& X_WL,
                          const std::vector<Eigen::Vector3d>* p_W_pads) {
  Eigen::MatrixXd lever = Eigen::MatrixXd::Zero(static_cast<int>(fingers.size()), hand.num_dofs());
  for (int i = 0; i < static_cast<int>(fingers.size()); ++i) {
    const ControlledFinger& f = fingers[i];
    const Eigen::Isometry3d X_WS = X_WL[f.link] * hand.link(f.link).sensors[f.sensor].X_LS;
    const Eigen::Vector3d p_WS = p_W_pads ? (*p_W_pads)[i] : Eigen::Vector3d(X_WS.translation());
    const Eigen::Vector3d n_W = X_WS.linear().col(2);
    for (int d : f.dofs)
      lever(i, d) = LeverAt(hand, d, breakaway, downstream, X_WL, f.link, p_WS, n_W);
  }
  return lever;
}

}  // namespace graspx::dynamics
