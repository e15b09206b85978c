// The phase loop of a dynamic grasp execution: approach, retract, close,
// settle, judge, lift (see execute.h and docs/dynamics.md).
#include "graspx/dynamics/execute.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "bullet_scene.h"
#include "graspx/dynamics/tactile.h"
#include "graspx/hands/kinematics.h"
#include "hand_drive.h"
#include "hand_statics.h"

namespace graspx::dynamics {

using Eigen::Isometry3d;
using Eigen::Vector3d;
using Eigen::VectorXd;

namespace {

constexpr double kTouch = 5e-4;  // m: closer than this counts as touching

void CheckOptions(const DynamicOptions& opt) {
  auto check = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("DynamicOptions: invalid ") + what);
  };
  check(opt.step > 0 && opt.step <= 0.01, "step (must be in (0, 0.01] s)");
  check(opt.approach_speed > 0 && std::isfinite(opt.approach_speed), "approach_speed");
  check(opt.close_time >= 0 && opt.close_time < 1e4, "close_time");
  check(opt.settle_time >= 0 && opt.settle_time < 1e4, "settle_time");
  check(opt.ramp_time > 0 && std::isfinite(opt.ramp_time), "ramp_time");
  check(opt.desired_force > 0 && std::isfinite(opt.desired_force), "desired_force");
  check(opt.kp >= 0 && std::isfinite(opt.kp), "kp");
  check(opt.kd >= 0 && std::isfinite(opt.kd), "kd");
  check(opt.ki >= 0 && std::isfinite(opt.ki), "ki");
  check(opt.integral_limit >= 0 && std::isfinite(opt.integral_limit), "integral_limit");
  check(opt.kv > 0 && std::isfinite(opt.kv), "kv");
  check(opt.fade_time > 0 && std::isfinite(opt.fade_time), "fade_time");
  check(opt.contact_deceleration > 0 && std::isfinite(opt.contact_deceleration),
        "contact_deceleration");
  check(opt.tactile_time_constant >= 0 && std::isfinite(opt.tactile_time_constant),
        "tactile_time_constant");
  check(opt.lift_height >= 0 && opt.lift_speed > 0 && opt.lift_hold >= 0 &&
            std::isfinite(opt.lift_height + opt.lift_speed + opt.lift_hold),
        "lift parameters");
  check(opt.solver_iterations >= 1 && opt.solver_iterations <= 1000, "solver_iterations");
  check(opt.friction_directions == 1 || opt.friction_directions == 2,
        "friction_directions (must be 1 or 2)");
  check(opt.contact_erp >= 0 && opt.contact_erp <= 1, "contact_erp (must be in [0, 1])");
  check(opt.joint_erp >= 0 && opt.joint_erp <= 1, "joint_erp (must be in [0, 1])");
  check(opt.warm_starting >= 0 && opt.warm_starting <= 1, "warm_starting (must be in [0, 1])");
  check(opt.joint_armature >= 0 && opt.joint_armature <= 1e-2,
        "joint_armature (must be in [0, 0.01] kg m^2)");
  check(opt.hand_dynamics == HandDynamics::kRigidBodies ||
            opt.hand_dynamics == HandDynamics::kMultiBody,
        "hand_dynamics (must be kRigidBodies or kMultiBody)");
  check(opt.cone_edges >= 3 && opt.cone_edges <= 64, "cone_edges");
  check(opt.judgement_tolerance >= 0 && opt.judgement_tolerance <= 0.01, "judgement_tolerance");
}

ControllerParams ControllerParamsOf(const DynamicOptions& opt) {
  ControllerParams p;
  p.law = opt.controller;
  p.desired_force = opt.desired_force;
  p.ramp_time = opt.ramp_time;
  p.kp = opt.kp;
  p.feed_forward = opt.feed_forward;
  p.ki = opt.ki;
  p.integral_limit = opt.integral_limit;
  p.kd = opt.kd;
  p.side_estimate = opt.side_estimate;
  p.centre_of_pressure = opt.centre_of_pressure;
  p.finger_loops = opt.finger_loops;
  p.kv = opt.kv;
  p.fade_time = opt.fade_time;
  p.contact_deceleration = opt.contact_deceleration;
  return p;
}

SceneParams SceneParamsOf(const planner::GraspSimulator& sim, const DynamicOptions& opt) {
  SceneParams p;
  p.options = opt;
  if (opt.self_collision) p.self_pairs = sim.SelfCollisionPairs();
  return p;
}

/// The scratch state of one execution.
struct Execution {
  const planner::GraspSimulator& sim;
  const objects::Object& object;
  const hands::HandModel& hand;
  const hands::GraspType& grasp;
  const DynamicOptions& opt;
  GraspLog* log;
  BulletScene scene;
  GraspController controller;
  BreakawayState breakaway;
  std::vector<std::vector<bool>> downstream;
  std::vector<LowPassFilter> pad_filters;
  // Measurements of the current step.
  VectorXd q, qd, s, sd;
  std::vector<Isometry3d> X_WL;
  std::vector<ScenePoint> contacts;
  ControllerInput input;
  ControllerOutput control;     // of the last controller step
  VectorXd tau;                 // explicit DOF torques of the step, without gravity
  std::vector<Damper> dampers;  // and its rate terms
  double t = 0.0;
  int steps = 0;
  double max_penetration = 0.0;
  double max_joint_drift = 0.0, max_joint_axis_drift = 0.0;

  Execution(const planner::GraspSimulator& sim_, const hands::GraspType& g,
            const Isometry3d& X_OH_start, const DynamicOptions& o, GraspLog* l)
      : sim(sim_),
        object(sim_.object()),
        hand(sim_.hand()),
        grasp(g),
        opt(o),
        log(l),
        scene(object, hand, g, X_OH_start, HandMaterialsOf(hand, object.material()),
              SceneParamsOf(sim_, o)),
        controller(hand, g, ControlledFingers(hand, g), ControllerParamsOf(o)),
        breakaway(hand.num_dofs()),
        downstream(DownstreamLinks(hand)),
        pad_filters(controller.fingers().size(), LowPassFilter(o.tactile_time_constant)),
        tau(VectorXd::Zero(hand.num_dofs())) {
    control.f2_act = control.f2_des = 0.0;
  }

  /// Reads the joints, link poses and contacts of the current state.
  void Sense() {
    scene.ReadJoints(&q, &qd);
    DofsFromJoints(hand, breakaway, q, qd, &s, &sd);
    X_WL = scene.LinkPoses();
    contacts = scene.Contacts();
    for (const ScenePoint& p : contacts) {
      if (p.kind == PairKind::kHandObject || p.kind == PairKind::kObjectTable)
        max_penetration = std::max(max_penetration, -p.distance);
    }
    MeasureJointDrift();
  }
  /// How far the moving joints come apart in the link poses: the joint's
  /// origin and axis on the parent (X_WL[parent] X_PJ) against the child
  /// link's (its frame is J rotated about the axis).
  void MeasureJointDrift() {
    for (int j = 0; j < hand.num_joints(); ++j) {
      if (!scene.moving().joint[j]) continue;
      const hands::Joint& jt = hand.joint(j);
      const Isometry3d X_WJ = X_WL[jt.parent_link] * jt.X_PJ;
      const Isometry3d& X_WC = X_WL[jt.child_link];
      max_joint_drift = std::max(max_joint_drift, (X_WJ.translation() - X_WC.translation()).norm());
      const Vector3d a = X_WJ.linear() * jt.axis_J.normalized();
      const Vector3d b = X_WC.linear() * jt.axis_J.normalized();
      max_joint_axis_drift =
          std::max(max_joint_axis_drift, std::atan2(a.cross(b).norm(), a.dot(b)));
    }
  }
  bool Touching(PairKind kind, double threshold = kTouch) const {
    for (const ScenePoint& p : contacts)
      if (p.kind == kind && p.distance < threshold) return true;
    return false;
  }
  /// The hand meets the table (within `threshold`, m).
  bool OnTable(double threshold) const {
    return Touching(PairKind::kHandTable, threshold) || scene.RootTouchesTable(threshold);
  }
  std::vector<HandContact> ObjectContacts() const {
    std::vector<HandContact> out;
    for (const ScenePoint& p : contacts) {
      if (p.kind != PairKind::kHandObject || p.distance > kTouch) continue;
      out.push_back({p.link_a, p.p_WA, p.n_W, std::max(0.0, p.normal_force)});
    }
    return out;
  }
  /// Holds the fingers at the preshape during wrist motion: a PD of
  /// stiffness 20 kv /s (explicit) and damping kv (a damper).
  void Hold() {
    tau = VectorXd::Zero(hand.num_dofs());
    dampers.assign(hand.num_dofs(), Damper{});
    for (int d = 0; d < hand.num_dofs(); ++d) {
      if (!scene.moving().closing[d]) continue;
      tau(d) = opt.kv * 20 * (grasp.preshape(d) - s(d));
      dampers[d].gain = opt.kv;
    }
  }
  /// The grasp controller's step: pad forces, levers, torques, breakaway.
  void ControlStep(double t_close) {
    const std::vector<HandContact> on_object = ObjectContacts();
    const int nf = static_cast<int>(controller.fingers().size());
    input.t = t_close;
    input.dofs = s;
    input.dof_rates = sd;
    input.pad_forces.resize(nf);
    const ControllerParams& cp = controller.params();
    const bool graspx = cp.law == ControlLaw::kGraspx;
    std::vector<std::vector<HandContact>> sensed(nf);
    for (int i = 0; i < nf; ++i) {
      const ControlledFinger& f = controller.fingers()[i];
      static const std::vector<int> kPadOnly;
      sensed[i] = SensedContacts(hand.link(f.link).sensors[f.sensor], f.link, X_WL[f.link],
                                 graspx && opt.link_force ? f.links : kPadOnly, on_object);
      double raw = 0.0;
      for (const HandContact& c : sensed[i]) raw += c.normal_force;
      input.pad_forces(i) = pad_filters[i].Update(raw, opt.step);
    }
    if (graspx && cp.centre_of_pressure) {
      input.levers =
          SensedContactLevers(hand, controller.fingers(), breakaway, downstream, X_WL, sensed);
    } else {
      input.levers = PadLevers(hand, controller.fingers(), breakaway, downstream, X_WL);
    }
    control = controller.Update(input, opt.step);
    tau = control.dof_torques;
    dampers = control.dampers;
    std::vector<bool> touches(hand.num_links(), false);
    for (const HandContact& c : on_object) touches[c.link] = true;
    UpdateBreakaway(hand, scene.moving(), control.TotalTorques(sd), sd, q, touches, &breakaway);
  }
  /// Applies `tau` plus the gravity feed-forward and the dampers, logs, and steps the world
  /// with the wrist at X_WH.
  void Advance(const Isometry3d& X_WH, int phase) {
    const Vector3d g_W(0, 0, -kGravity);
    const VectorXd tau_total =
        tau + GravityCompensation(hand, scene.moving(), breakaway, downstream, X_WL, g_W);
    scene.Apply(
        DriveJoints(hand, scene.moving(), breakaway, tau_total, dampers, q, s, sd, opt.step));
    if (log) LogRow(phase);
    scene.SetWristPose(X_WH);
    scene.Step();
    t += opt.step;
    ++steps;
  }
  void LogRow(int phase) {
    GraspLogRow r;
    r.t = t;
    r.phase = phase;
    r.grasp_force = control.f2_act;
    r.grasp_force_des = control.f2_des;
    r.x2 = control.x2;
    r.x3 = control.x3;
    r.x4 = control.x4;
    r.joints = q;
    r.dof_torques = tau;
    for (int d = 0; d < tau.size(); ++d)
      r.dof_torques(d) += dampers[d].gain * (dampers[d].rate - sd(d));
    r.tactile =
        input.pad_forces.size() ? input.pad_forces : VectorXd::Zero(controller.fingers().size());
    log->rows.push_back(std::move(r));
  }
};

enum class ApproachEnd { kTouched, kPassed, kTable };

/// The wrist moves along +z_P at approach_speed until a hand link touches
/// the object, the hand meets the table, or the travel reaches `limit`. As
/// the kinematic approach: "touches" is within the kinematic simulator's
/// contact tolerance, and the object is looked at before the table.
ApproachEnd Approach(Execution& ex, const Isometry3d& X_WH0, double limit, double* travel) {
  const Vector3d z_P = (X_WH0 * ex.hand.X_HP()).linear().col(2);
  const double ds = ex.opt.approach_speed * ex.opt.step;
  const double tol = ex.sim.options().contact_tolerance;
  for (;;) {
    ex.Sense();
    if (ex.Touching(PairKind::kHandObject, tol)) return ApproachEnd::kTouched;
    if (ex.OnTable(tol)) return ApproachEnd::kTable;
    if (*travel >= limit) return ApproachEnd::kPassed;
    *travel = std::min(limit, *travel + ds);
    ex.Hold();
    Isometry3d X = X_WH0;
    X.translation() += *travel * z_P;
    ex.Advance(X, 0);
  }
}

/// Precision grasps back off by `retract` along -z_P; false when the hand
/// meets the table on the way.
bool Retract(Execution& ex, const Isometry3d& X_WH0, double retract, double* travel) {
  const Vector3d z_P = (X_WH0 * ex.hand.X_HP()).linear().col(2);
  const double target = *travel - retract;
  while (*travel > target) {
    ex.Sense();
    if (ex.OnTable(ex.sim.options().contact_tolerance)) return false;
    *travel = std::max(target, *travel - ex.opt.approach_speed * ex.opt.step);
    ex.Hold();
    Isometry3d X = X_WH0;
    X.translation() += *travel * z_P;
    ex.Advance(X, 0);
  }
  return true;
}

/// The controller closes the fingers for close_time + settle_time with the
/// wrist fixed.
void Close(Execution& ex, double t_close0) {
  const Isometry3d X_WH = ex.scene.wrist_pose();
  const int n =
      static_cast<int>(std::lround((ex.opt.close_time + ex.opt.settle_time) / ex.opt.step));
  for (int k = 0; k < n; ++k) {
    ex.Sense();
    ex.ControlStep(ex.t - t_close0);
    ex.Advance(X_WH, 1);
  }
  ex.Sense();
}

/// Bullet's hand-object points that carried force in the last step (the
/// earlier judgement rule), in the object's current frame.
std::vector<planner::GraspContact> BulletPointContacts(const Execution& ex,
                                                       const Isometry3d& X_OW) {
  std::vector<planner::GraspContact> out;
  for (const ScenePoint& p : ex.contacts) {
    if (p.kind != PairKind::kHandObject || p.distance > kTouch) continue;
    if (p.normal_force * ex.opt.step <= 1e-9) continue;
    planner::GraspContact gc;
    gc.contact.p_OC = X_OW * p.p_WB;
    gc.contact.n_OC = (X_OW.linear() * p.n_W).normalized();
    gc.contact.mu = p.mu;
    gc.contact.link = ex.hand.link(p.link_a).name;
    gc.link = p.link_a;
    gc.gap = std::max(0.0, p.distance);
    out.push_back(gc);
  }
  return out;
}

/// GraspIt!'s contact model (judgement.h): the links with a hand-object
/// point that carried force in the last step, their deepest such point, and
/// the kinematic contact regions at their settled poses; Bullet's points for
/// a link that cannot be separated from the object.
std::vector<planner::GraspContact> RegionRuleContacts(const Execution& ex, const Isometry3d& X_OW) {
  // Per link its Bullet point nearest to (deepest in) the object.
  std::vector<LinkInContact> links;
  std::vector<double> nearest;  // that point's Bullet distance (m, < 0 inside)
  for (const ScenePoint& p : ex.contacts) {
    if (p.kind != PairKind::kHandObject || p.distance > kTouch) continue;
    if (p.normal_force * ex.opt.step <= 1e-9) continue;
    auto it = std::find_if(links.begin(), links.end(),
                           [&](const LinkInContact& c) { return c.link == p.link_a; });
    const std::size_t k = it - links.begin();
    if (it == links.end()) {
      links.push_back({p.link_a, Vector3d::UnitZ(), 0.0});
      nearest.push_back(1e300);
    }
    if (p.distance < nearest[k]) {
      nearest[k] = p.distance;
      links[k].penetration = std::max(0.0, -p.distance);
      links[k].n_O = (X_OW.linear() * p.n_W).normalized();
    }
  }
  std::vector<Isometry3d> X_OL(ex.X_WL.size());
  for (std::size_t l = 0; l < X_OL.size(); ++l) X_OL[l] = X_OW * ex.X_WL[l];
  const double tol = ex.opt.judgement_tolerance > 0
                         ? ex.opt.judgement_tolerance
                         : ex.sim.options().contact_tolerance + ObjectOutsideMargin(ex.object);
  std::vector<int> unseparated;
  std::vector<planner::GraspContact> out;
  for (std::size_t k = 0; k < links.size(); ++k) {
    // A speculative Bullet contact (its surfaces still apart, yet carrying
    // force) widens the link's tolerance by that gap.
    const auto cs =
        RegionContacts(ex.sim, X_OL, {links[k]}, tol + std::max(0.0, nearest[k]), &unseparated);
    out.insert(out.end(), cs.begin(), cs.end());
  }
  // A link so deep in the object that a 5 mm shift does not separate it
  // keeps Bullet's points.
  for (const planner::GraspContact& gc : BulletPointContacts(ex, X_OW))
    if (std::find(unseparated.begin(), unseparated.end(), gc.link) != unseparated.end())
      out.push_back(gc);
  return out;
}

/// The hand-object contacts after settling (by opt.judgement), in the
/// object's current frame, and their quality.
void Judge(const Execution& ex, const Vector3d& p_W_com_start, DynamicOutcome* out) {
  const Isometry3d X_OW = ex.scene.ObjectPose().inverse();
  out->contacts = ex.opt.judgement == JudgementContacts::kBulletPoints
                      ? BulletPointContacts(ex, X_OW)
                      : RegionRuleContacts(ex, X_OW);
  out->final_grasp_force = ex.control.f2_act;
  out->joints = ex.q;
  out->dofs = ex.s;
  out->X_OH = X_OW * ex.scene.wrist_pose();
  out->object_displacement = (ex.scene.ObjectCom() - p_W_com_start).norm();
  out->table_contact = ex.Touching(PairKind::kHandTable);
  for (const ScenePoint& p : ex.contacts)
    if (p.kind == PairKind::kHandObject)
      out->final_penetration = std::max(out->final_penetration, -p.distance);
  out->status = planner::GraspStatus::kNoForceClosure;
  if (out->contacts.empty()) return;  // the object was touched and lost
  planner::WrenchSpaceParams wp;
  wp.cone_edges = ex.opt.cone_edges;
  wp.p_OCenter = ex.object.mass_properties().p_OScm;
  wp.torque_scale = ex.object.max_radius();
  std::vector<planner::Contact> cs;
  for (const auto& c : out->contacts) cs.push_back(c.contact);
  const planner::QualityResult qr = planner::EvaluateGrasp(cs, wp, ex.opt.metrics);
  out->force_closure = qr.force_closure;
  out->epsilon_l1 = qr.epsilon_l1;
  out->volume_l1 = qr.volume_l1;
  if (qr.force_closure) out->status = planner::GraspStatus::kForceClosure;
}

/// The wrist rises lift_height at lift_speed and holds lift_hold under the
/// controller; lifted when the object still touches the hand and its COM
/// rose by more than 80 % of the lift.
bool Lift(Execution& ex, double t_close0) {
  const Isometry3d X_WH0 = ex.scene.wrist_pose();
  const double z0 = ex.scene.ObjectCom().z();
  const DynamicOptions& o = ex.opt;
  const int n_up = static_cast<int>(std::ceil(o.lift_height / (o.lift_speed * o.step)));
  const int n_hold = static_cast<int>(std::lround(o.lift_hold / o.step));
  for (int k = 1; k <= n_up + n_hold; ++k) {
    ex.Sense();
    ex.ControlStep(ex.t - t_close0);
    Isometry3d X = X_WH0;
    X.translation().z() +=
        o.lift_height * std::min(1.0, static_cast<double>(k) / std::max(1, n_up));
    ex.Advance(X, 2);
  }
  ex.Sense();
  const double rise = ex.scene.ObjectCom().z() - z0;
  return ex.Touching(PairKind::kHandObject) && rise > 0.8 * o.lift_height;
}

void CheckInputs(const hands::HandModel& hand, const hands::GraspType& grasp,
                 const Isometry3d& X_OH_start, double retract, const DynamicOptions& opt) {
  if (!X_OH_start.matrix().allFinite() ||
      !(X_OH_start.linear().transpose() * X_OH_start.linear()).isIdentity(1e-6) ||
      X_OH_start.linear().determinant() < 0)
    throw std::invalid_argument("ExecuteGrasp: X_OH_start is not a finite rigid transform");
  if (!(retract >= 0) || !std::isfinite(retract))
    throw std::invalid_argument("ExecuteGrasp: retract must be finite and >= 0");
  CheckOptions(opt);
  if (grasp.preshape.size() != hand.num_dofs() || grasp.closing_speed.size() != hand.num_dofs())
    throw std::invalid_argument("ExecuteGrasp: grasp type '" + grasp.name +
                                "' does not match hand '" + hand.name() + "'");
}

/// The preshaped hand penetrates the object by more than 0.1 mm.
bool InitialCollision(Execution& ex) {
  ex.scene.DetectCollisions();
  for (const ScenePoint& p : ex.scene.Contacts())
    if (p.kind == PairKind::kHandObject && p.distance < -1e-4) return true;
  return false;
}

}  // namespace

DynamicOutcome ExecuteGrasp(const planner::GraspSimulator& sim, const hands::GraspType& grasp,
                            const Isometry3d& X_OH_start, double retract, const DynamicOptions& opt,
                            GraspLog* log) {
  const auto wall0 = std::chrono::steady_clock::now();
  const hands::HandModel& hand = sim.hand();
  CheckInputs(hand, grasp, X_OH_start, retract, opt);
  DynamicOutcome out;
  out.joints = hands::JointPositions(hand, grasp.preshape);
  out.dofs = grasp.preshape;
  out.X_OH = X_OH_start;
  auto finish = [&]() {
    out.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    return out;
  };
  // Wrist constraint, as the kinematic simulator: 1.5708 counts as horizontal.
  if ((X_OH_start * hand.X_HP()).linear()(2, 2) > 1e-5) {
    out.status = planner::GraspStatus::kUnreachable;
    return finish();
  }
  Execution ex(sim, grasp, X_OH_start, opt, log);
  if (log) {
    *log = GraspLog{};
    for (const auto& j : hand.joints()) log->joint_names.push_back(j.name);
    for (const auto& d : hand.dofs()) log->dof_names.push_back(d.name);
    for (const auto& f : ex.controller.fingers()) log->sensor_names.push_back(f.name);
  }
  if (InitialCollision(ex)) {
    out.status = planner::GraspStatus::kInitialCollision;
    return finish();
  }
  const Vector3d p_W_com_start = ex.scene.ObjectCom();
  double travel = 0.0;
  const ApproachEnd end =
      Approach(ex, X_OH_start, sim.ApproachTravelLimit(grasp, X_OH_start), &travel);
  bool table = end == ApproachEnd::kTable;
  if (end == ApproachEnd::kTouched && grasp.kind == hands::GraspType::Kind::kPrecision &&
      retract > 0)
    table = !Retract(ex, X_OH_start, retract, &travel);
  out.approach_travel = travel;
  out.max_penetration = ex.max_penetration;
  out.max_joint_drift = ex.max_joint_drift;
  out.max_joint_axis_drift = ex.max_joint_axis_drift;
  out.sim_time = ex.t;
  out.steps = ex.steps;
  if (table || end == ApproachEnd::kPassed) {
    out.status = table ? planner::GraspStatus::kTableCollision : planner::GraspStatus::kNoContact;
    out.joints = ex.q;
    out.dofs = ex.s;
    out.X_OH = ex.scene.ObjectPose().inverse() * ex.scene.wrist_pose();
    return finish();
  }
  const double t_close0 = ex.t;
  Close(ex, t_close0);
  Judge(ex, p_W_com_start, &out);
  if (opt.lift_test) out.lifted = Lift(ex, t_close0);
  out.max_penetration = ex.max_penetration;
  out.max_joint_drift = ex.max_joint_drift;
  out.max_joint_axis_drift = ex.max_joint_axis_drift;
  out.sim_time = ex.t;
  out.steps = ex.steps;
  return finish();
}

DynamicOutcome ExecuteGrasp(const objects::Object& object, const hands::HandModel& hand,
                            const hands::GraspType& grasp, const Isometry3d& X_OH_start,
                            double retract, const DynamicOptions& options, GraspLog* log) {
  const planner::GraspSimulator sim(object, hand);
  return ExecuteGrasp(sim, grasp, X_OH_start, retract, options, log);
}

}  // namespace graspx::dynamics
