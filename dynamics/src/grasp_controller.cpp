// The seed's tactile grasp controller over explicit state.
#include "graspx/dynamics/grasp_controller.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "graspx/hands/kinematics.h"

namespace graspx::dynamics {

std::vector<ControlledFinger> ControlledFingers(const hands::HandModel& hand,
                                                const hands::GraspType& grasp) {
  std::vector<ControlledFinger> fingers;
  for (int l = 0; l < hand.num_links(); ++l) {
    for (int s = 0; s < static_cast<int>(hand.link(l).sensors.size()); ++s) {
      ControlledFinger f;
      f.name = hand.link(l).sensors[s].name;
      f.link = l;
      f.sensor = s;
      for (int j = hand.link(l).parent_joint; j >= 0;
           j = hand.link(hand.joint(j).parent_link).parent_joint) {
        const int d = hand.dof_of_joint(j);
        if (grasp.closing_speed(d) > 0 &&
            std::find(f.dofs.begin(), f.dofs.end(), d) == f.dofs.end())
          f.dofs.push_back(d);
      }
      std::sort(f.dofs.begin(), f.dofs.end());
      for (int k = l; k >= 0;) {
        const int j = hand.link(k).parent_joint;
        if (j < 0 || !(grasp.closing_speed(hand.dof_of_joint(j)) > 0)) break;
        f.links.push_back(k);
        k = hand.joint(j).parent_link;
      }
      if (!f.dofs.empty()) fingers.push_back(f);
    }
  }
  if (fingers.size() < 2) return fingers;
  if (!grasp.thumb.empty()) {
    for (ControlledFinger& f : fingers) f.thumb = f.name == grasp.thumb;
    return fingers;
  }
  const auto X_HL = hands::ForwardKinematics(hand, hands::JointPositions(hand, grasp.preshape));
  auto normal = [&](const ControlledFinger& f) -> Eigen::Vector3d {
    return (X_HL[f.link] * hand.link(f.link).sensors[f.sensor].X_LS).linear().col(2);
  };
  int best = -1;
  double best_dot = 1e9;
  for (int i = 0; i < static_cast<int>(fingers.size()); ++i) {
    Eigen::Vector3d others = Eigen::Vector3d::Zero();
    for (int k = 0; k < static_cast<int>(fingers.size()); ++k)
      if (k != i) others += normal(fingers[k]);
    const double dot = normal(fingers[i]).dot(others.normalized());
    if (dot < best_dot - 1e-9) {
      best_dot = dot;
      best = i;
    }
  }
  if (best_dot < 0) fingers[best].thumb = true;
  return fingers;
}

bool FingersAlike(const hands::HandModel& hand, const hands::GraspType& grasp,
                  const std::vector<ControlledFinger>& fingers) {
  if (fingers.empty()) return true;
  const auto X_HL = hands::ForwardKinematics(hand, hands::JointPositions(hand, grasp.preshape));
  // Distance (m) from the finger's most proximal closing joint to its pad centre.
  auto reach = [&](const ControlledFinger& f) {
    const int base_link = f.links.empty() ? f.link : f.links.back();
    const int j = hand.link(base_link).parent_joint;
    const Eigen::Vector3d p_HJ =
        j < 0
            ? Eigen::Vector3d::Zero()
            : Eigen::Vector3d((X_HL[hand.joint(j).parent_link] * hand.joint(j).X_PJ).translation());
    const Eigen::Vector3d p_HS =
        (X_HL[f.link] * hand.link(f.link).sensors[f.sensor].X_LS).translation();
    return (p_HS - p_HJ).norm();
  };
  const double r0 = reach(fingers[0]);
  for (const ControlledFinger& f : fingers)
    if (f.dofs.size() != fingers[0].dofs.size() || f.links.size() != fingers[0].links.size() ||
        std::abs(reach(f) - r0) > 1e-3)
      return false;
  return true;
}

Eigen::VectorXd ControllerOutput::TotalTorques(const Eigen::VectorXd& dof_rates) const {
  Eigen::VectorXd tau = dof_torques;
  for (int d = 0; d < tau.size(); ++d) tau(d) += dampers[d].gain * (dampers[d].rate - dof_rates(d));
  return tau;
}

std::string ControlLawName(ControlLaw law) { return law == ControlLaw::kSeed ? "seed" : "graspx"; }

ControlLaw ParseControlLaw(const std::string& name) {
  if (name == "seed") return ControlLaw::kSeed;
  if (name == "graspx") return ControlLaw::kGraspx;
  throw std::invalid_argument("unknown controller '" + name + "' (known: seed, graspx)");
}

GraspController::GraspController(const hands::HandModel& hand, const hands::GraspType& grasp,
                                 std::vector<ControlledFinger> fingers,
                                 const ControllerParams& params)
    : hand_(hand), grasp_(grasp), fingers_(std::move(fingers)), params_(params) {
  auto check = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("GraspController: invalid ") + what);
  };
  const ControllerParams& p = params;
  check(p.desired_force > 0 && std::isfinite(p.desired_force), "desired_force");
  check(p.ramp_time > 0 && std::isfinite(p.ramp_time), "ramp_time");
  check(p.kp >= 0 && std::isfinite(p.kp), "kp");
  check(p.ki >= 0 && std::isfinite(p.ki), "ki");
  check(p.kd >= 0 && std::isfinite(p.kd), "kd");
  check(p.integral_limit >= 0 && std::isfinite(p.integral_limit), "integral_limit");
  check(p.kv > 0 && std::isfinite(p.kv), "kv");
  check(p.fade_time > 0 && std::isfinite(p.fade_time), "fade_time");
  check(p.contact_deceleration > 0 && std::isfinite(p.contact_deceleration),
        "contact_deceleration");
  check(grasp.closing_speed.size() == hand.num_dofs(), "grasp type size");
  for (const ControlledFinger& f : fingers_) {
    check(f.link >= 0 && f.link < hand.num_links(), "finger link");
    check(f.sensor >= 0 && f.sensor < static_cast<int>(hand.link(f.link).sensors.size()),
          "finger pad");
    for (int d : f.dofs) check(d >= 0 && d < hand.num_dofs(), "finger DOF");
  }
  for (int i = 0; i < static_cast<int>(fingers_.size()); ++i)
    (fingers_[i].thumb ? thumbs_ : others_).push_back(i);
  state_.assign(fingers_.size(), FingerState{});
  ramp_references_ = p.law != ControlLaw::kGraspx || FingersAlike(hand, grasp, fingers_);
}

double GraspController::Closure(int finger, const Eigen::VectorXd& s) const {
  double v = 0.0;
  for (int d : fingers_[finger].dofs) v += s(d);
  return v;
}

void GraspController::DetectContacts(const ControllerInput& in, double dt) {
  for (int i = 0; i < static_cast<int>(fingers_.size()); ++i) {
    FingerState& st = state_[i];
    const double rate = Closure(i, in.dof_rates);
    const double acc = (rate - st.rate_prev) / dt;
    st.rate_prev = rate;
    st.accel += 0.2 * (acc - st.accel);  // 5-step smoothing of the derivative
    st.peak_rate = std::max(st.peak_rate, rate);
    if (st.t_contact >= 0 || in.t <= 0.02) continue;
    double nominal = 0.0;
    for (int d : fingers_[i].dofs) nominal += grasp_.closing_speed(d);
    const bool decel = st.peak_rate > 0.3 * nominal && st.accel < -params_.contact_deceleration;
    st.stall_time = rate < 0.1 * nominal ? st.stall_time + dt : 0.0;
    bool at_limit = true;
    for (int d : fingers_[i].dofs) at_limit = at_limit && in.dofs(d) > hand_.dof(d).upper - 0.01;
    if ((decel || st.stall_time > 0.1) && !at_limit) st.t_contact = in.t;
  }
}

double GraspController::MeasuredGraspForce(const Eigen::VectorXd& pad_forces) const {
  const double seed = 0.5 * pad_forces.sum();  // [0 1 0 0] T^-T F_act
  if (params_.law != ControlLaw::kGraspx || !params_.side_estimate || thumbs_.empty() ||
      others_.empty())
    return seed;
  double thumb = 0.0, other = 0.0;
  for (int i : thumbs_) thumb += pad_forces(i);
  for (int i : others_) other += pad_forces(i);
  // Both sides sense (above 0.2 N): the seed's estimate; one side: its sum.
  const double both =
      std::min(std::clamp(thumb / 0.2, 0.0, 1.0), std::clamp(other / 0.2, 0.0, 1.0));
  return both * seed + (1 - both) * std::max(thumb, other);
}

double GraspController::ForceCommand(double e2, double f2_des, double dt) {
  const ControllerParams& p = params_;
  double f2 = p.kp * e2;  // the seed: f = D e
  if (p.law != ControlLaw::kGraspx) return f2;
  if (p.feed_forward) f2 += f2_des;
  if (p.ki > 0) {
    const double cap = p.integral_limit * p.desired_force / p.ki;  // anti-windup
    force_integral_ = std::clamp(force_integral_ + e2 * dt, -cap, cap);
    f2 += p.ki * force_integral_;
  }
  return f2;
}

void GraspController::FingerForceLoops(const ControllerInput& in, double f2_des, double f2,
                                       double dt, Eigen::VectorXd* F) {
  const ControllerParams& p = params_;
  int n_other_contact = 0;
  for (int i : others_) n_other_contact += state_[i].t_contact >= 0 ? 1 : 0;
  const double cap = p.ki > 0 ? p.integral_limit * p.desired_force / p.ki : 0.0;
  auto loop = [&](int i, double share) {
    FingerState& st = state_[i];
    if (st.t_contact < 0) return share;
    const double e = share - in.pad_forces(i);
    st.force_integral = std::clamp(st.force_integral + e * dt, -cap, cap);
    return share + p.kp * e + p.ki * st.force_integral;
  };
  const int n_thumb = static_cast<int>(thumbs_.size());
  const int n_other = static_cast<int>(others_.size());
  // Replace each finger's part of f2 by its own loop; keep the position terms.
  for (int i : thumbs_) (*F)(i) += loop(i, f2_des / n_thumb) - f2 / n_thumb;
  for (int i : others_) {
    const double share = f2_des / std::max(1, n_other_contact);
    (*F)(i) += loop(i, share) - f2 / n_other;
  }
}

Eigen::VectorXd GraspController::FingerForces(const ControllerInput& in, double dt,
                                              ControllerOutput* out) {
  const int nf = static_cast<int>(fingers_.size());
  const int n_other = static_cast<int>(others_.size());
  const ControllerParams& p = params_;
  // Controller variables x = T q (seed Eqs. 1-5, generalised to n fingers).
  double q_th = 0.0, q_ot = 0.0;
  for (int i : thumbs_) q_th += Closure(i, in.dofs) / thumbs_.size();
  for (int i : others_) q_ot += Closure(i, in.dofs) / std::max(1, n_other);
  out->x2 = q_ot + q_th;
  out->x3 = q_ot - q_th;
  out->x4 = n_other >= 2 ? Closure(others_[0], in.dofs) - Closure(others_[1], in.dofs) : 0.0;
  out->f2_act = MeasuredGraspForce(in.pad_forces);
  Eigen::VectorXd F = Eigen::VectorXd::Zero(nf);
  bool any = false;
  for (const FingerState& st : state_) any = any || st.t_contact >= 0;
  if (!any) return F;
  if (grasp_start_ < 0) {
    grasp_start_ = in.t;
    f_start_ = out->f2_act;
    x3_start_ = out->x3;
    for (int i : others_) state_[i].rel_start = q_ot - Closure(i, in.dofs);
  }
  // References ramp from their values at the first contact (seed Fig. 12).
  const double r = std::min(1.0, (in.t - grasp_start_) / p.ramp_time);
  out->f2_des = f_start_ + (p.desired_force - f_start_) * r;
  // The seed's centring and stability references ramp to 0 (equal closure);
  // for fingers that are not alike they stay where the grasp started.
  const double r_ref = ramp_references_ ? r : 0.0;
  const double x3_des = x3_start_ * (1 - r_ref);
  const double f2 = ForceCommand(out->f2_des - out->f2_act, out->f2_des, dt);
  const double f3 = thumbs_.empty() ? 0.0 : 5 * p.kp * (x3_des - out->x3);
  // F = T^T f; stability keeps every other finger at the others' mean
  // closure (for two: exactly the seed's +-f4 = kp (x4_des - x4)).
  for (int i : thumbs_) F(i) = (f2 - f3) / thumbs_.size();
  for (int i : others_) {
    const double rel_des = state_[i].rel_start * (1 - r_ref);
    const double rel = q_ot - Closure(i, in.dofs);
    F(i) = (thumbs_.empty() ? f2 / n_other : (f2 + f3) / n_other) +
           (n_other >= 2 ? 2 * p.kp * (rel - rel_des) : 0.0);
  }
  if (p.law == ControlLaw::kGraspx && p.finger_loops) FingerForceLoops(in, out->f2_des, f2, dt, &F);
  return F;
}

ControllerOutput GraspController::Update(const ControllerInput& in, double dt) {
  const int nf = static_cast<int>(fingers_.size());
  const int nd = hand_.num_dofs();
  if (in.dofs.size() != nd || in.dof_rates.size() != nd || in.pad_forces.size() != nf ||
      in.levers.rows() != nf || in.levers.cols() != nd)
    throw std::invalid_argument("GraspController::Update: input sizes do not match the hand");
  if (!(dt > 0)) throw std::invalid_argument("GraspController::Update: dt must be > 0");
  ControllerOutput out;
  DetectContacts(in, dt);
  out.finger_forces = FingerForces(in, dt, &out);
  // Finger forces to DOF torques through the pad levers (J^T n), blended
  // with the velocity controller that fades out after each finger's contact.
  Eigen::VectorXd tau_grasp = Eigen::VectorXd::Zero(nd);
  Eigen::VectorXd w_vel = Eigen::VectorXd::Ones(nd);
  for (int i = 0; i < nf; ++i) {
    const double tc = state_[i].t_contact;
    const double w = tc < 0 ? 1.0 : std::clamp(1.0 - (in.t - tc) / params_.fade_time, 0.0, 1.0);
    for (int d : fingers_[i].dofs) {
      tau_grasp(d) += std::max(in.levers(i, d), 0.01) * out.finger_forces(i);
      w_vel(d) = std::min(w_vel(d), w);
    }
  }
  const double kd = params_.law == ControlLaw::kGraspx ? params_.kd : 0.0;
  out.dof_torques = Eigen::VectorXd::Zero(nd);
  out.dampers.assign(nd, Damper{});
  for (int d = 0; d < nd; ++d) {
    if (!(grasp_.closing_speed(d) > 0)) continue;
    out.dof_torques(d) = (1 - w_vel(d)) * tau_grasp(d);
    // w kv (v_close - rate) + (1 - w) kd (0 - rate) as one damper.
    Damper& damper = out.dampers[d];
    damper.gain = w_vel(d) * params_.kv + (1 - w_vel(d)) * kd;
    if (damper.gain > 0)
      damper.rate = w_vel(d) * params_.kv * grasp_.closing_speed(d) / damper.gain;
  }
  return out;
}

}  // namespace graspx::dynamics
