// Tests of the dynamic grasp execution (Bullet world + seed controller).
#include "graspx/dynamics/execute.h"

#include <cmath>
#include <functional>
#include <stdexcept>
#include <thread>

#include <gtest/gtest.h>

#include "../test_util.h"
#include "graspx/hands/kinematics.h"
#include "graspx/hands/library.h"
#include "graspx/objects/library.h"
#include "graspx/planner/approach.h"
#include "graspx/planner/grasp_simulator.h"
#include "test_objects.h"

namespace graspx::dynamics {
namespace {

using namespace graspx::geometry;  // NOLINT: shapes and meshes

// The controller tests use a fixed 1 kg cardboard box of 60 x 120 x 190 mm
// standing upright (an earlier rice-box model), so that they pin the
// controller and not the built-in object models, which docs/objects.md may
// revise (the rice box is 65 x 140 x 200 mm now).
objects::Object TestBox() { return test::StandingCardboardBox("box", 0.06, 0.12, 0.19); }

struct Fixture {
  objects::Object object = TestBox();
  const hands::HandModel& hand = hands::BuiltinHand("barrett");
  planner::GraspSimulator sim{object, hand};
  Eigen::Isometry3d Pregrasp(const std::string& grasp, double theta, double phi, double psi) {
    planner::Approach a;
    a.theta = theta;
    a.phi = phi;
    a.psi = psi;
    return sim.PregraspPose(hand.FindGraspType(grasp), a);
  }
};

Fixture& F() {
  static Fixture f;
  return f;
}

// A side wrap of the rice box (one of the three best-ranked kinematic
// force-closure wraps, approach (pi/2, 10 * 2 pi / 17, 0): the fingers on
// one broad face, the thumb on the other), run once and shared.
const double kWrapPhi = 10 * 2 * M_PI / 17;
struct WrapRun {
  DynamicOutcome out;
  GraspLog log;
};
const WrapRun& RiceWrap() {
  static const WrapRun run = [] {
    WrapRun r;
    const auto& g = F().hand.FindGraspType("wrap");
    r.out = ExecuteGrasp(F().object, F().hand, g, F().Pregrasp("wrap", M_PI / 2, kWrapPhi, 0), 0.0,
                         {}, &r.log);
    return r;
  }();
  return run;
}

TEST(ExecuteGrasp, RiceBoxWrapReachesFiveNewtonsSteadily) {
  const WrapRun& r = RiceWrap();
  EXPECT_EQ(r.out.status, planner::GraspStatus::kForceClosure);
  EXPECT_TRUE(r.out.force_closure);
  EXPECT_GT(r.out.epsilon_l1, 0.0);
  EXPECT_NEAR(r.out.final_grasp_force, 5.0, 0.5);
  // Steady: every logged value of the last 0.5 s within 10 % of 5 N.
  ASSERT_FALSE(r.log.rows.empty());
  const double t_end = r.log.rows.back().t;
  int n = 0;
  for (const auto& row : r.log.rows) {
    if (row.t < t_end - 0.5) continue;
    ++n;
    EXPECT_NEAR(row.grasp_force, 5.0, 0.5) << "t = " << row.t;
    EXPECT_DOUBLE_EQ(row.grasp_force_des, 5.0);
  }
  EXPECT_GT(n, 400);
  // The grasp force is half the sum of the three tactile forces (T^-T F).
  const auto& last = r.log.rows.back();
  ASSERT_EQ(last.tactile.size(), 3);
  EXPECT_NEAR(last.grasp_force, 0.5 * last.tactile.sum(), 1e-9);
  // Balanced: the thumb (x3 centring) pushes as hard as the two fingers'
  // pads together, and more where the fingers' proximal links touch too
  // (their force is not sensed): here 6.0 N against 2.0 + 2.1 N.
  EXPECT_GT(last.tactile(2), 0.9 * (last.tactile(0) + last.tactile(1)));
  EXPECT_LT(last.tactile(2), 2.0 * (last.tactile(0) + last.tactile(1)));
  EXPECT_NEAR(last.tactile(0), last.tactile(1), 0.5);
  EXPECT_NEAR(r.out.sim_time, r.out.steps * 1e-3, 1e-9);
  EXPECT_GT(r.out.sim_time, 3.0);
}

TEST(ExecuteGrasp, StabilityVariableX4IsTheFingersDifference) {
  // The stability law itself (f4 = kp (x4_des - x4)) is tested on synthetic
  // readings in grasp_controller_test.cpp; here x4 is measured as the seed
  // defines it: x4 = q2 - q3 (the DOF values of fingers 1 and 2, their
  // proximal joints), and it stays small with both fingers on one face.
  const WrapRun& r = RiceWrap();
  const int j1 = F().hand.FindJoint("f1_prox"), j2 = F().hand.FindJoint("f2_prox");
  const auto& last = r.log.rows.back();
  EXPECT_NEAR(last.x4, last.joints(j1) - last.joints(j2), 1e-9);
  EXPECT_LT(std::abs(last.x4), 0.05);
}

TEST(ExecuteGrasp, NoSinkingIntoTableOrFingers) {
  const WrapRun& r = RiceWrap();
  EXPECT_LT(r.out.max_penetration, 0.002);
  // The held grasp's penetration (at the judgement) is a step of the peak's
  // history, and small once the fingers have settled.
  EXPECT_LE(r.out.final_penetration, r.out.max_penetration);
  EXPECT_LT(r.out.final_penetration, 5e-4);
  // The box still stands on the table (its COM did not drop).
  EXPECT_LT(r.out.object_displacement, 0.1);
}

TEST(ExecuteGrasp, CouplingsAndJointAnglesMatchTheKinematicModel) {
  // Two-finger thumb preshape (fingers pre-curled 0.4 rad): during the
  // approach the measured joint angles equal the kinematic JointPositions.
  const auto& g = F().hand.FindGraspType("two_finger_thumb");
  GraspLog log;
  DynamicOptions opt;
  opt.close_time = 1.0;
  opt.settle_time = 0.0;
  const DynamicOutcome out = ExecuteGrasp(
      F().object, F().hand, g, F().Pregrasp("two_finger_thumb", 0, 0, M_PI / 2), 0.01, opt, &log);
  ASSERT_FALSE(log.rows.empty());
  const Eigen::VectorXd q0 = hands::JointPositions(F().hand, g.preshape);
  EXPECT_EQ(log.rows.front().phase, 0);
  for (int j = 0; j < F().hand.num_joints(); ++j)
    EXPECT_NEAR(log.rows.front().joints(j), q0(j), 2e-3) << F().hand.joint(j).name;
  // Fixed relation q_dist = q_prox / 3 throughout the closing (no breakaway
  // at these torques).
  for (const auto& row : log.rows) {
    if (row.phase != 1) continue;
    for (const char* f : {"f1", "f2", "f3"}) {
      const double qp = row.joints(F().hand.FindJoint(std::string(f) + "_prox"));
      const double qd = row.joints(F().hand.FindJoint(std::string(f) + "_dist"));
      ASSERT_NEAR(qd, qp / 3.0, 0.02) << f << " at t = " << row.t;
    }
  }
  // Joint limits hold.
  for (int j = 0; j < F().hand.num_joints(); ++j) {
    EXPECT_GE(out.joints(j), F().hand.joint(j).lower - 0.02);
    EXPECT_LE(out.joints(j), F().hand.joint(j).upper + 0.02);
  }
}

TEST(ExecuteGrasp, BreakawayLetsTheDistalLinkCloseAlone) {
  // From above across the box's 12 cm side the proximal links of F1/F2
  // meet the box top edge and stall under the grasp controller's torque
  // (> 0.5 N m breakaway torque): the distal joints keep closing, so the
  // fixed 1/3 relation is broken for that finger (TorqueSwitch).
  const auto& g = F().hand.FindGraspType("wrap");
  GraspLog log;
  const DynamicOutcome out =
      ExecuteGrasp(F().object, F().hand, g, F().Pregrasp("wrap", 0, 0, 0), 0.0, {}, &log);
  double max_excess = 0.0;
  for (const char* f : {"f1", "f2", "f3"}) {
    const double qp = out.joints(F().hand.FindJoint(std::string(f) + "_prox"));
    const double qd = out.joints(F().hand.FindJoint(std::string(f) + "_dist"));
    max_excess = std::max(max_excess, qd - qp / 3.0);
    EXPECT_GT(qd - qp / 3.0, -0.02) << f;  // the distal never lags behind
  }
  EXPECT_GT(max_excess, 0.2);
}

TEST(ExecuteGrasp, MissingTheObjectGivesNoContact) {
  const auto& g = F().hand.FindGraspType("wrap");
  Eigen::Isometry3d X = F().Pregrasp("wrap", M_PI / 2, 0, 0);
  X.translation().y() += 0.3;  // the object is 30 cm away from where it was believed
  DynamicOptions opt;
  opt.close_time = 1.5;
  const DynamicOutcome out = ExecuteGrasp(F().object, F().hand, g, X, 0.0, opt);
  EXPECT_FALSE(out.force_closure);
  EXPECT_EQ(out.status, planner::GraspStatus::kNoContact);
  // As the kinematic simulation, after its travel limit.
  EXPECT_EQ(F().sim.SimulateFrom(g, X, 0.0).status, planner::GraspStatus::kNoContact);
  EXPECT_NEAR(out.approach_travel, F().sim.ApproachTravelLimit(g, X), 1e-9);
  EXPECT_LT(out.sim_time, F().sim.ApproachTravelLimit(g, X) / opt.approach_speed + 0.01);
  EXPECT_TRUE(out.contacts.empty());
  EXPECT_LT(out.object_displacement, 1e-3);
}

TEST(ExecuteGrasp, TableInTheWayStopsTheApproach) {
  // The box at the believed pose, but the hand starts 15 cm lower than its
  // side pre-grasp (its open fingers below the table top): the approach
  // meets the table at once.
  const auto& g = F().hand.FindGraspType("wrap");
  Eigen::Isometry3d X = F().Pregrasp("wrap", M_PI / 2, 0, M_PI / 2);
  X.translation().z() -= 0.15;
  const DynamicOutcome out = ExecuteGrasp(F().object, F().hand, g, X, 0.0);
  EXPECT_EQ(out.status, planner::GraspStatus::kTableCollision);
  EXPECT_FALSE(out.force_closure);
  EXPECT_LT(out.sim_time, 0.1);
}

// The dynamic approach follows the kinematic rules: it ends no_contact
// exactly when the kinematic one does, and where the kinematic one touched
// it touches too, after about the same travel (the 0.1 mm steps, Bullet's
// 0.5 mm rounded box edges, and the fingers held open by a compliant PD
// while the wrist moves: measured up to 2.3 mm further head-on, up to 12 mm
// where a finger grazes an edge). Every 7th pre-grasp pose of the default
// grid; MissingTheObjectGivesNoContact checks the travel limit.
TEST(ExecuteGrasp, ApproachEndsAsTheKinematicOne) {
  const auto& g = F().hand.FindGraspType("wrap");
  const auto all = planner::ApproachGrid::Default(false).All();
  DynamicOptions opt;
  opt.close_time = 0.0;
  opt.settle_time = 0.0;
  int touched = 0, close = 0;
  for (std::size_t n = 0; n < all.size(); n += 7) {
    const Eigen::Isometry3d X = F().sim.PregraspPose(g, all[n]);
    const planner::GraspOutcome k = F().sim.SimulateFrom(g, X, 0.0);
    const bool kin_touch = k.status == planner::GraspStatus::kForceClosure ||
                           k.status == planner::GraspStatus::kNoForceClosure;
    if (!kin_touch && k.status != planner::GraspStatus::kNoContact) continue;
    const DynamicOutcome d = ExecuteGrasp(F().sim, g, X, 0.0, opt);
    EXPECT_EQ(d.status == planner::GraspStatus::kNoContact, !kin_touch) << "start " << n;
    if (kin_touch) {
      ++touched;
      EXPECT_NEAR(d.approach_travel, k.approach_travel, 0.015) << "start " << n;
      close += std::abs(d.approach_travel - k.approach_travel) < 2.5e-3;
    }
  }
  EXPECT_GT(touched, 40);
  EXPECT_GT(close, 0.9 * touched);
}

// Two executions that must be the same bit for bit.
void ExpectSameOutcome(const DynamicOutcome& a, const DynamicOutcome& b) {
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.joints, b.joints);
  EXPECT_EQ(a.final_grasp_force, b.final_grasp_force);
  EXPECT_EQ(a.epsilon_l1, b.epsilon_l1);
  EXPECT_EQ(a.object_displacement, b.object_displacement);
  EXPECT_EQ(a.max_penetration, b.max_penetration);
  EXPECT_EQ(a.final_penetration, b.final_penetration);
  EXPECT_EQ(a.contacts.size(), b.contacts.size());
  EXPECT_TRUE(a.X_OH.isApprox(b.X_OH, 0.0));
}

TEST(ExecuteGrasp, Deterministic) {
  const auto& g = F().hand.FindGraspType("wrap");
  DynamicOptions opt;
  opt.close_time = 1.0;
  const auto X = F().Pregrasp("wrap", M_PI / 2, 0, 0);
  const DynamicOutcome a = ExecuteGrasp(F().object, F().hand, g, X, 0.0, opt);
  const DynamicOutcome b = ExecuteGrasp(F().object, F().hand, g, X, 0.0, opt);
  ExpectSameOutcome(a, b);
}

// The pair cull (DynamicOptions::cull_pairs) skips only narrow-phase tests
// that make no contact point, and keeps Bullet's manifolds in their order:
// the execution is the same, bit for bit, as with every pair tested. Cases:
// the Barrett wrap of the test box (hand links outside the self-collision
// pairs penetrate each other, Bullet's boxes and cylinders) and the
// Robonaut thumb wrap of the concave YCB mug (capsules against the hull
// pieces of its decomposition, most of them far apart).
TEST(ExecuteGrasp, CullingThePairsChangesNothing) {
  struct Case {
    objects::Object object;
    std::string hand, grasp;
    double theta, phi, psi;
  };
  const Case cases[] = {
      {TestBox(), "barrett", "wrap", M_PI / 2, kWrapPhi, 0.0},
      {objects::LoadObject((test::YcbDir() / "mug/025_mug_google_16k_textured.obj").string()),
       "robonaut", "thumb_wrap", M_PI / 4, 0.369599135716446, 0.698131700797732},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.hand + " " + c.grasp);
    const auto& hand = hands::BuiltinHand(c.hand);
    const planner::GraspSimulator sim(c.object, hand);
    const auto& g = hand.FindGraspType(c.grasp);
    planner::Approach a;
    a.theta = c.theta;
    a.phi = c.phi;
    a.psi = c.psi;
    DynamicOptions culled;
    culled.close_time = 1.0;
    DynamicOptions all = culled;
    all.cull_pairs = false;
    const DynamicOutcome x = ExecuteGrasp(sim, g, sim.PregraspPose(g, a), 0.0, culled);
    const DynamicOutcome y = ExecuteGrasp(sim, g, sim.PregraspPose(g, a), 0.0, all);
    EXPECT_NE(x.status, planner::GraspStatus::kNoContact);
    ExpectSameOutcome(x, y);
  }
}

// The solver settings (docs/dynamics.md, "Solver settings"): each bad value
// is rejected naming its field, and each other valid value reaches Bullet
// (the closing differs from the default's).
TEST(ExecuteGrasp, SolverSettingsAreValidatedAndTakeEffect) {
  struct Case {
    std::string field;
    std::function<void(DynamicOptions*)> bad, other;
  };
  const Case cases[] = {
      {"solver_iterations", [](DynamicOptions* o) { o->solver_iterations = 0; },
       [](DynamicOptions* o) { o->solver_iterations = 60; }},
      {"friction_directions", [](DynamicOptions* o) { o->friction_directions = 3; },
       [](DynamicOptions* o) { o->friction_directions = 2; }},
      {"contact_erp", [](DynamicOptions* o) { o->contact_erp = 1.5; },
       [](DynamicOptions* o) { o->contact_erp = 0.8; }},
      {"joint_erp", [](DynamicOptions* o) { o->joint_erp = -0.1; },
       [](DynamicOptions* o) { o->joint_erp = 0.8; }},
      {"warm_starting", [](DynamicOptions* o) { o->warm_starting = std::nan(""); },
       [](DynamicOptions* o) { o->warm_starting = 1.0; }},
      {"split_impulse", nullptr, [](DynamicOptions* o) { o->split_impulse = true; }},
      {"joint_armature", [](DynamicOptions* o) { o->joint_armature = -1e-6; },
       [](DynamicOptions* o) { o->joint_armature = 1e-4; }},
  };
  const auto& g = F().hand.FindGraspType("wrap");
  const auto X = F().Pregrasp("wrap", M_PI / 2, kWrapPhi, 0);
  DynamicOptions base;
  base.close_time = 0.6;
  base.settle_time = 0.0;
  const DynamicOutcome reference = ExecuteGrasp(F().object, F().hand, g, X, 0.0, base);
  for (const Case& c : cases) {
    SCOPED_TRACE(c.field);
    if (c.bad) {
      DynamicOptions bad = base;
      c.bad(&bad);
      try {
        ExecuteGrasp(F().object, F().hand, g, X, 0.0, bad);
        ADD_FAILURE() << "accepted";
      } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find(c.field), std::string::npos) << e.what();
      }
    }
    DynamicOptions other = base;
    c.other(&other);
    const DynamicOutcome o = ExecuteGrasp(F().object, F().hand, g, X, 0.0, other);
    EXPECT_NE(o.status, planner::GraspStatus::kNoContact);
    EXPECT_GT((o.joints - reference.joints).cwiseAbs().maxCoeff() +
                  std::abs(o.object_displacement - reference.object_displacement),
              0.0);
  }
}

// The reduced-coordinate hand (DynamicOptions::hand_dynamics = kMultiBody,
// docs/dynamics.md "Reduced-coordinate hand (btMultiBody)"): a bad value is
// rejected naming the field; a Barrett and a Robonaut grasp execute with it,
// the hand starts at the preshape, its joints stay within their limits
// throughout, the judged contacts lie on their links where the kinematic
// model puts them (ForwardKinematics of the measured joints: a wrong link
// frame or joint sign in the multibody would move them off), and two runs
// are the same bit for bit.
TEST(ExecuteGrasp, MultiBodyHandExecutesWithinLimitsAndDeterministically) {
  {
    DynamicOptions bad;
    bad.hand_dynamics = static_cast<HandDynamics>(7);
    const auto& g = F().hand.FindGraspType("wrap");
    try {
      ExecuteGrasp(F().object, F().hand, g, F().Pregrasp("wrap", M_PI / 2, kWrapPhi, 0), 0.0, bad);
      ADD_FAILURE() << "accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("hand_dynamics"), std::string::npos) << e.what();
    }
  }
  struct Case {
    std::string hand, grasp;
    objects::Object object;
    double theta, phi;
  };
  const Case cases[] = {
      {"barrett", "wrap", TestBox(), M_PI / 2, kWrapPhi},
      {"robonaut", "thumb_wrap", objects::LoadObject("bottle"), M_PI / 2, 0.0},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.hand);
    const hands::HandModel& hand = hands::BuiltinHand(c.hand);
    const planner::GraspSimulator sim(c.object, hand);
    const auto& g = hand.FindGraspType(c.grasp);
    planner::Approach a;
    a.theta = c.theta;
    a.phi = c.phi;
    const Eigen::Isometry3d X = sim.PregraspPose(g, a);
    DynamicOptions opt;
    opt.hand_dynamics = HandDynamics::kMultiBody;
    opt.close_time = 1.5;
    GraspLog log;
    const DynamicOutcome out = ExecuteGrasp(sim, g, X, 0.0, opt, &log);
    EXPECT_NE(out.status, planner::GraspStatus::kNoContact);
    EXPECT_FALSE(out.contacts.empty());
    ASSERT_FALSE(log.rows.empty());
    const Eigen::VectorXd q0 = hands::JointPositions(hand, g.preshape);
    for (int j = 0; j < hand.num_joints(); ++j)
      EXPECT_NEAR(log.rows.front().joints(j), q0(j), 2e-3) << hand.joint(j).name;
    double excess = 0.0;  // rad beyond the URDF limits, worst over the log
    for (const auto& row : log.rows) {
      for (int j = 0; j < hand.num_joints(); ++j) {
        excess = std::max(excess, hand.joint(j).lower - row.joints(j));
        excess = std::max(excess, row.joints(j) - hand.joint(j).upper);
      }
    }
    EXPECT_LT(excess, 0.01);
    const auto X_HL = hands::ForwardKinematics(hand, out.joints);
    for (const planner::GraspContact& gc : out.contacts) {
      const Eigen::Vector3d p_L = (out.X_OH * X_HL[gc.link]).inverse() * gc.contact.p_OC;
      double outside = 1.0;  // m outside the nearest collision shape's bounds
      for (const Shape& sh : hand.link(gc.link).collision) {
        Eigen::Vector3d lo, hi;
        ShapeBounds(sh, &lo, &hi);
        outside = std::min(outside, (p_L - p_L.cwiseMax(lo).cwiseMin(hi)).norm());
      }
      EXPECT_LT(outside, 1e-3) << hand.link(gc.link).name;
    }
    ExpectSameOutcome(out, ExecuteGrasp(sim, g, X, 0.0, opt));
  }
}

TEST(ExecuteGrasp, ThreadSafeAndDeterministicAcrossThreads) {
  const auto& g = F().hand.FindGraspType("wrap");
  DynamicOptions opt;
  opt.close_time = 0.8;
  const auto X = F().Pregrasp("wrap", M_PI / 2, 0, 0);
  const auto X2 = F().Pregrasp("wrap", 0, 0, M_PI / 2);
  const DynamicOutcome serial1 = ExecuteGrasp(F().object, F().hand, g, X, 0.0, opt);
  const DynamicOutcome serial2 = ExecuteGrasp(F().object, F().hand, g, X2, 0.0, opt);
  DynamicOutcome par1, par2;
  std::thread t1([&] { par1 = ExecuteGrasp(F().object, F().hand, g, X, 0.0, opt); });
  std::thread t2([&] { par2 = ExecuteGrasp(F().object, F().hand, g, X2, 0.0, opt); });
  t1.join();
  t2.join();
  EXPECT_EQ(par1.joints, serial1.joints);
  EXPECT_EQ(par2.joints, serial2.joints);
  EXPECT_EQ(par1.final_grasp_force, serial1.final_grasp_force);
  EXPECT_EQ(par2.epsilon_l1, serial2.epsilon_l1);
}

TEST(ExecuteGrasp, ContactsAreInTheObjectFrameWithNormalsIntoTheObject) {
  const WrapRun& r = RiceWrap();
  ASSERT_GE(r.out.contacts.size(), 3u);
  for (const auto& c : r.out.contacts) {
    // On the box surface (0.06 x 0.12 x 0.19, footprint centred at O).
    const Eigen::Vector3d p = c.contact.p_OC;
    const Eigen::Vector3d h(0.03, 0.06, 0.095);
    const Eigen::Vector3d d = (p - Eigen::Vector3d(0, 0, 0.095)).cwiseAbs();
    EXPECT_LT((d - h).maxCoeff(), 3e-3);
    EXPECT_GT((d - h).maxCoeff(), -3e-3) << "not on the surface";
    // Normal into the object: pointing from the contact towards the inside.
    EXPECT_LT(c.contact.n_OC.dot(p - Eigen::Vector3d(0, 0, 0.095)), 0.0);
    EXPECT_GT(c.contact.mu, 0.0);
  }
  // Recomputing the quality from the contacts gives the outcome's epsilon.
  std::vector<planner::Contact> cs;
  for (const auto& c : r.out.contacts) cs.push_back(c.contact);
  planner::WrenchSpaceParams wp;
  wp.p_OCenter = F().object.mass_properties().p_OScm;
  wp.torque_scale = F().object.max_radius();
  const auto q = planner::EvaluateGrasp(cs, wp);
  EXPECT_NEAR(q.epsilon_l1, r.out.epsilon_l1, 1e-9);
}

TEST(ExecuteGrasp, UnreachableFromBelowAndBadInput) {
  const auto& g = F().hand.FindGraspType("wrap");
  const auto below = F().Pregrasp("wrap", M_PI, 0, 0);
  EXPECT_EQ(ExecuteGrasp(F().object, F().hand, g, below, 0.0).status,
            planner::GraspStatus::kUnreachable);
  const auto X = F().Pregrasp("wrap", M_PI / 2, 0, 0);
  EXPECT_THROW(ExecuteGrasp(F().object, F().hand, g, X, -0.01), std::invalid_argument);
  Eigen::Isometry3d bad = X;
  bad.translation().x() = std::nan("");
  EXPECT_THROW(ExecuteGrasp(F().object, F().hand, g, bad, 0.0), std::invalid_argument);
  DynamicOptions opt;
  opt.step = 0.0;
  EXPECT_THROW(ExecuteGrasp(F().object, F().hand, g, X, 0.0, opt), std::invalid_argument);
  opt = {};
  opt.desired_force = -1;
  EXPECT_THROW(ExecuteGrasp(F().object, F().hand, g, X, 0.0, opt), std::invalid_argument);
  const auto& robonaut_grasp = hands::BuiltinHand("robonaut").FindGraspType("wrap");
  EXPECT_THROW(ExecuteGrasp(F().object, F().hand, robonaut_grasp, X, 0.0), std::invalid_argument);
}

TEST(ExecuteGrasp, LiftTestHoldsTheBoxOnlyWithEnoughGraspForce) {
  // A 200 g box of the rice box's size weighs 1.96 N. The thumb presses with
  // f2 and the two fingers with f2 / 2 each, so friction can carry at most
  // mu * 2 f2 (mu <= 1.0 for cardboard): with 0.5 N it must slip, with 5 N
  // it holds.
  objects::Object::Spec spec;
  spec.name = "light_box";
  spec.mass = 0.2;
  spec.material = "cardboard";
  spec.recentre = false;
  const objects::Object light = objects::Object::FromPrimitives(
      {geometry::Box(0.06, 0.12, 0.19, Eigen::Isometry3d(Eigen::Translation3d(0, 0, 0.095)))},
      spec);
  const auto& g = F().hand.FindGraspType("wrap");
  DynamicOptions opt;
  opt.lift_test = true;
  const auto X = F().Pregrasp("wrap", M_PI / 2, kWrapPhi, 0);
  const DynamicOutcome strong = ExecuteGrasp(light, F().hand, g, X, 0.0, opt);
  EXPECT_TRUE(strong.force_closure);
  EXPECT_TRUE(strong.lifted);
  opt.desired_force = 0.5;
  const DynamicOutcome weak = ExecuteGrasp(light, F().hand, g, X, 0.0, opt);
  EXPECT_FALSE(weak.lifted);
  // Without the lift test, nothing is lifted.
  EXPECT_FALSE(RiceWrap().out.lifted);
}

TEST(ExecuteGrasp, LogCsvHasTheSeedFigure12Columns) {
  const WrapRun& r = RiceWrap();
  const std::string path = ::testing::TempDir() + "/graspx_dyn_log.csv";
  r.log.WriteCsv(path);
  std::FILE* f = std::fopen(path.c_str(), "r");
  ASSERT_NE(f, nullptr);
  char line[4096];
  ASSERT_NE(std::fgets(line, sizeof line, f), nullptr);
  const std::string header(line);
  for (const char* col : {"t,", "grasp_force,", "x2,", "x3,", "x4,", "q_f1_prox,", "q_f3_dist,",
                          "tau_f1,", "force_f1_pad"})
    EXPECT_NE(header.find(col), std::string::npos) << col;
  int lines = 0;
  while (std::fgets(line, sizeof line, f)) ++lines;
  std::fclose(f);
  EXPECT_EQ(lines, static_cast<int>(r.log.rows.size()));
  EXPECT_INPUT_ERROR(r.log.WriteCsv("/nonexistent-dir/x.csv"), "--log", "/nonexistent-dir/x.csv");
}

TEST(ExecuteGrasp, RobonautWrapRuns) {
  const auto& hand = hands::BuiltinHand("robonaut");
  const objects::Object bottle = objects::LoadObject("bottle");
  planner::GraspSimulator sim(bottle, hand);
  const auto& g = hand.FindGraspType("thumb_wrap");
  planner::Approach a;
  a.theta = M_PI / 2;
  GraspLog log;
  DynamicOptions opt;
  opt.close_time = 1.5;
  const DynamicOutcome out = ExecuteGrasp(bottle, hand, g, sim.PregraspPose(g, a), 0.0, opt, &log);
  EXPECT_EQ(log.sensor_names.size(), 5u);  // the thumb and the four fingers close
  // A finger slipping on the bottle's shoulder hits it once (4.5 mm deep
  // for one step); steady contacts stay within 1 mm.
  EXPECT_LT(out.max_penetration, 0.005);
  EXPECT_GT(out.sim_time, 1.5);
}

}  // namespace
}  // namespace graspx::dynamics
