// Tests of the grasp controller on synthetic sensor readings, against the
// seed's Eqs. (x = T q, f_act = T^-T F_act, f = D e, F = T^T f) computed here
// independently with the seed's 4 x 4 matrices.
#include "graspx/dynamics/grasp_controller.h"

#include <stdexcept>

#include <gtest/gtest.h>

#include "graspx/hands/library.h"

namespace graspx::dynamics {
namespace {

constexpr double kDt = 1e-3;

const hands::HandModel& Barrett() { return hands::BuiltinHand("barrett"); }
const hands::GraspType& Wrap() { return Barrett().FindGraspType("wrap"); }

// The seed's T for q = (spread, f1, f2, f3 = thumb).
Eigen::Matrix4d SeedT() {
  Eigen::Matrix4d T;
  T << 1, 0, 0, 0,      //
      0, 0.5, 0.5, 1,   //
      0, 0.5, 0.5, -1,  //
      0, 1, -1, 0;
  return T;
}

// Drives `c` (from t = 0) with the fingers closing at their speeds for 0.1 s, then stopped
// (a contact the encoders see as a deceleration), then `steps` steps at the
// DOF values `s` with pad forces `pads`. Returns the last output.
ControllerOutput Drive(GraspController& c, const Eigen::VectorXd& s, const Eigen::VectorXd& pads,
                       int steps, double* t) {
  const int nd = Barrett().num_dofs();
  ControllerInput in;
  in.dofs = s;
  in.pad_forces = Eigen::VectorXd::Zero(pads.size());
  in.levers = Eigen::MatrixXd::Zero(pads.size(), nd);
  for (int i = 0; i < static_cast<int>(c.fingers().size()); ++i)
    for (int d : c.fingers()[i].dofs) in.levers(i, d) = 0.05 + 0.01 * i;
  ControllerOutput out;
  for (; *t < 0.1; *t += kDt) {
    in.t = *t;
    in.dof_rates = Wrap().closing_speed;
    out = c.Update(in, kDt);
    EXPECT_EQ(out.finger_forces.norm(), 0.0);  // velocity control before contact
  }
  in.dof_rates = Eigen::VectorXd::Zero(nd);
  in.pad_forces = pads;
  for (int k = 0; k < steps; ++k, *t += kDt) {
    in.t = *t;
    out = c.Update(in, kDt);
  }
  return out;
}

TEST(ControlledFingers, BarrettWrapHasThreeFingersAndF3IsTheThumb) {
  const auto fingers = ControlledFingers(Barrett(), Wrap());
  ASSERT_EQ(fingers.size(), 3u);  // the palm pad does not close
  EXPECT_EQ(fingers[0].name, "f1_pad");
  EXPECT_EQ(fingers[1].name, "f2_pad");
  EXPECT_EQ(fingers[2].name, "f3_pad");
  EXPECT_FALSE(fingers[0].thumb);
  EXPECT_FALSE(fingers[1].thumb);
  EXPECT_TRUE(fingers[2].thumb);
  EXPECT_EQ(fingers[0].dofs, std::vector<int>{1});  // spread does not close in a wrap
  EXPECT_EQ(fingers[2].dofs, std::vector<int>{3});
}

TEST(ControlledFingers, RobonautThumbWrapFingerLinksAreTheClosingChain) {
  const auto& hand = hands::BuiltinHand("robonaut");
  const auto fingers = ControlledFingers(hand, hand.FindGraspType("thumb_wrap"));
  ASSERT_EQ(fingers.size(), 5u);
  for (const ControlledFinger& f : fingers) {
    std::vector<std::string> names;
    for (int l : f.links) names.push_back(hand.link(l).name);
    const std::string base = f.name.substr(0, f.name.find('_'));
    // index/middle j0 (abduction) and thumb j0/j1 do not close: the chain
    // stops below them (the thumb at its medial link); ring/little: j0
    // closes all three links.
    std::vector<std::string> expect = {base + "_distal", base + "_medial", base + "_proximal"};
    if (base == "thumb") expect.pop_back();
    EXPECT_EQ(names, expect) << f.name;
  }
}

TEST(GraspController, VelocityControlBeforeContact) {
  GraspController c(Barrett(), Wrap(), ControlledFingers(Barrett(), Wrap()), {});
  ControllerInput in;
  in.t = 0.01;
  in.dofs = Eigen::VectorXd::Zero(4);
  in.dof_rates = Eigen::VectorXd::Zero(4);
  in.pad_forces = Eigen::VectorXd::Zero(3);
  in.levers = Eigen::MatrixXd::Constant(3, 4, 0.05);
  const ControllerOutput out = c.Update(in, kDt);
  EXPECT_EQ(out.dof_torques.norm(), 0.0);
  EXPECT_EQ(out.dampers[0].gain, 0.0);  // the spread does not move
  for (int d = 1; d < 4; ++d) {
    EXPECT_DOUBLE_EQ(out.dampers[d].gain, 0.05);
    EXPECT_DOUBLE_EQ(out.dampers[d].rate, Wrap().closing_speed(d));
  }
  // kv (v_close - rate) as an explicit torque.
  EXPECT_NEAR(out.TotalTorques(in.dof_rates)(1), 0.05 * 1.0, 1e-12);
  EXPECT_LT(c.contact_time(0), 0.0);
}

// Table: pad forces and DOF values after the ramp, the seed's pure law.
TEST(GraspController, SeedLawIsTTransposeDTimesTheError) {
  struct Case {
    Eigen::Vector3d pads;  // f1, f2, f3 (thumb)
    Eigen::Vector4d s;     // spread, f1, f2, f3
  };
  const std::vector<Case> cases = {
      {{1.0, 1.0, 2.0}, {0, 0.8, 0.8, 0.9}},
      {{2.5, 2.0, 4.0}, {0, 0.9, 0.7, 1.0}},
      {{0.0, 0.0, 0.0}, {0, 1.2, 1.1, 0.4}},
      {{4.0, 4.0, 8.0}, {0, 0.5, 0.6, 0.6}},
  };
  ControllerParams p;
  p.law = ControlLaw::kSeed;
  for (const Case& k : cases) {
    GraspController c(Barrett(), Wrap(), ControlledFingers(Barrett(), Wrap()), p);
    double t = 0.0;
    // At the first contact the references start from the measured values;
    // after the ramp (1 s) f2_des = 5 N, x3_des = x4_des = 0.
    const ControllerOutput out = Drive(c, k.s, k.pads, 1500, &t);
    const Eigen::Vector4d x = SeedT() * k.s;
    EXPECT_NEAR(out.x2, x(1), 1e-12);
    EXPECT_NEAR(out.x3, x(2), 1e-12);
    EXPECT_NEAR(out.x4, x(3), 1e-12);
    // f_act = T^-T F_act with F_act = (0, F1, F2, F3).
    const Eigen::Vector4d F_act(0, k.pads(0), k.pads(1), k.pads(2));
    const Eigen::Vector4d f_act = SeedT().transpose().inverse() * F_act;
    EXPECT_NEAR(out.f2_act, f_act(1), 1e-12);
    EXPECT_DOUBLE_EQ(out.f2_des, 5.0);
    const Eigen::Vector4d e(0, 5.0 - f_act(1), 0.0 - x(2), 0.0 - x(3));
    const Eigen::Vector4d D(0, p.kp, 5 * p.kp, p.kp);
    const Eigen::Vector4d F = SeedT().transpose() * D.cwiseProduct(e);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(out.finger_forces(i), F(i + 1), 1e-9) << i;
    // DOF torques: the finger forces through the levers (the velocity
    // controller has faded out), no damping in the seed's law.
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(out.dof_torques(i + 1), (0.05 + 0.01 * i) * F(i + 1), 1e-9);
      EXPECT_EQ(out.dampers[i + 1].gain, 0.0);
    }
  }
}

TEST(GraspController, ReferencesRampFromTheFirstContact) {
  ControllerParams p;
  p.law = ControlLaw::kSeed;
  GraspController c(Barrett(), Wrap(), ControlledFingers(Barrett(), Wrap()), p);
  double t = 0.0;
  const Eigen::Vector4d s(0, 0.8, 0.6, 0.9);
  const Eigen::Vector3d pads(1, 1, 2);  // f2_act = 2 N at the contact
  ControllerOutput out = Drive(c, s, pads, 1, &t);
  const double t0 = c.contact_time(0);
  ASSERT_GE(t0, 0.1);
  EXPECT_DOUBLE_EQ(c.contact_time(2), t0);
  out = Drive(c, s, pads, 499, &t);  // half the ramp after the contact
  const double r = (t - kDt - t0) / 1.0;
  EXPECT_NEAR(out.f2_des, 2.0 + 3.0 * r, 1e-9);
  const Eigen::Vector4d x = SeedT() * s;
  // x3_des = x3(t0) (1 - r): the centring error is x3(t0) (1 - r) - x3.
  const double f3 = 5 * p.kp * (x(2) * (1 - r) - x(2));
  const double f2 = p.kp * (out.f2_des - 2.0);
  EXPECT_NEAR(out.finger_forces(2), f2 - f3, 1e-9);
}

TEST(GraspController, GraspxLawAddsFeedForwardIntegralAndDamping) {
  ControllerParams p;  // graspx
  p.side_estimate = false;
  GraspController c(Barrett(), Wrap(), ControlledFingers(Barrett(), Wrap()), p);
  double t = 0.0;
  const Eigen::Vector4d s(0, 0.8, 0.8, 0.8);  // x3 = x4 = 0: f3 = f4 = 0
  const Eigen::Vector3d pads(1, 1, 2);        // f2_act = 2 N
  Drive(c, s, pads, 1, &t);
  const double t0 = c.contact_time(0);
  int n = 0;
  ControllerOutput out;
  for (; t - t0 < 1.2; ++n) out = Drive(c, s, pads, 1, &t);
  // f2 = f2_des + kp e2 + ki * integral(e2), the integral capped at
  // integral_limit * desired_force / ki.
  double integral = 0.0;
  // e2 over the steps after the contact: f2_des ramps from 2 N to 5 N.
  for (int k = 0; k <= n; ++k) {
    const double tk = t0 + k * kDt;
    const double fd = 2.0 + 3.0 * std::min(1.0, (tk - t0) / p.ramp_time);
    integral = std::min(integral + (fd - 2.0) * kDt, p.integral_limit * p.desired_force / p.ki);
  }
  const double f2 = 5.0 + p.kp * 3.0 + p.ki * integral;
  EXPECT_NEAR(out.finger_forces(2), f2, 0.05);      // thumb: f2 - f3, f3 = 0
  EXPECT_NEAR(out.finger_forces(0), f2 / 2, 0.05);  // fingers: (f2 + f3) / 2
  // The cap holds: 1.2 s of a 3 N error would be about 2.7 N s, over the cap of 1 N s.
  EXPECT_NEAR(p.ki * integral, p.integral_limit * p.desired_force, 1e-9);
  // Damping -kd rate after the fade-out.
  for (int d = 1; d < 4; ++d) {
    EXPECT_DOUBLE_EQ(out.dampers[d].gain, p.kd);
    EXPECT_DOUBLE_EQ(out.dampers[d].rate, 0.0);
  }
}

TEST(GraspController, FingerLoopsGiveEachFingerItsShareOfTheGraspForce) {
  ControllerParams p;  // graspx
  p.finger_loops = true;
  p.ki = 0.0;  // the proportional part only: F_i = S_i + kp (S_i - F_act_i)
  GraspController c(Barrett(), Wrap(), ControlledFingers(Barrett(), Wrap()), p);
  double t = 0.0;
  const Eigen::Vector4d s(0, 0.8, 0.8, 0.8);  // x3 = x4 = 0: no position terms
  const Eigen::Vector3d pads(1.0, 2.0, 4.0);
  ControllerOutput out = Drive(c, s, pads, 1200, &t);  // past the 1 s ramp
  ASSERT_DOUBLE_EQ(out.f2_des, 5.0);
  // Shares by T^T: the thumb f2_des, the two fingers f2_des / 2.
  EXPECT_NEAR(out.finger_forces(2), 5.0 + p.kp * (5.0 - 4.0), 1e-9);
  EXPECT_NEAR(out.finger_forces(0), 2.5 + p.kp * (2.5 - 1.0), 1e-9);
  EXPECT_NEAR(out.finger_forces(1), 2.5 + p.kp * (2.5 - 2.0), 1e-9);
}

TEST(GraspController, SideEstimateWhenOnlyOneSideSenses) {
  ControllerParams p;
  GraspController c(Barrett(), Wrap(), ControlledFingers(Barrett(), Wrap()), p);
  double t = 0.0;
  // Only the thumb's pad reads (the fingers touch outside their pads): the
  // thumb balances them, so f2_act is the thumb's force, not half of it.
  ControllerOutput out =
      Drive(c, Eigen::Vector4d(0, 0.8, 0.8, 0.8), Eigen::Vector3d(0, 0, 4), 10, &t);
  EXPECT_DOUBLE_EQ(out.f2_act, 4.0);
  out = Drive(c, Eigen::Vector4d(0, 0.8, 0.8, 0.8), Eigen::Vector3d(1, 2, 3), 1, &t);
  EXPECT_DOUBLE_EQ(out.f2_act, 3.0);  // both sides: the seed's (F1 + F2 + F3) / 2
  ControllerParams seed;
  seed.law = ControlLaw::kSeed;
  GraspController cs(Barrett(), Wrap(), ControlledFingers(Barrett(), Wrap()), seed);
  t = 0.0;
  out = Drive(cs, Eigen::Vector4d(0, 0.8, 0.8, 0.8), Eigen::Vector3d(0, 0, 4), 10, &t);
  EXPECT_DOUBLE_EQ(out.f2_act, 2.0);
}

TEST(GraspController, StallIsAContactAndTheDofLimitIsNot) {
  GraspController c(Barrett(), Wrap(), ControlledFingers(Barrett(), Wrap()), {});
  ControllerInput in;
  in.dofs = Eigen::VectorXd::Zero(4);
  in.dof_rates = Eigen::VectorXd::Zero(4);  // never moving: a stall after 0.1 s
  in.pad_forces = Eigen::VectorXd::Zero(3);
  in.levers = Eigen::MatrixXd::Constant(3, 4, 0.05);
  in.dofs(3) = Barrett().dof(3).upper;  // the thumb sits at its limit
  for (double t = 0; t < 0.2; t += kDt) {
    in.t = t;
    c.Update(in, kDt);
  }
  EXPECT_GT(c.contact_time(0), 0.1);
  EXPECT_LT(c.contact_time(0), 0.13);
  EXPECT_LT(c.contact_time(2), 0.0);
}

TEST(GraspController, BadParametersAndInputsThrow) {
  ControllerParams p;
  p.desired_force = 0;
  EXPECT_THROW(GraspController(Barrett(), Wrap(), ControlledFingers(Barrett(), Wrap()), p),
               std::invalid_argument);
  p = {};
  p.kv = -1;
  EXPECT_THROW(GraspController(Barrett(), Wrap(), ControlledFingers(Barrett(), Wrap()), p),
               std::invalid_argument);
  GraspController c(Barrett(), Wrap(), ControlledFingers(Barrett(), Wrap()), {});
  ControllerInput in;
  in.dofs = Eigen::VectorXd::Zero(3);
  EXPECT_THROW(c.Update(in, kDt), std::invalid_argument);
  EXPECT_EQ(ParseControlLaw("seed"), ControlLaw::kSeed);
  EXPECT_EQ(ControlLawName(ParseControlLaw("graspx")), "graspx");
  EXPECT_THROW(ParseControlLaw("pid"), std::invalid_argument);
}

// Equal closure centres the object only for fingers that are alike: the
// Barrett's three identical fingers, not the Robonaut's thumb and fingers.
TEST(FingersAlike, BarrettYesRobonautNo) {
  for (const char* g : {"wrap", "two_finger_thumb", "precision_disc"}) {
    const auto& hand = hands::BuiltinHand("barrett");
    const auto& grasp = hand.FindGraspType(g);
    EXPECT_TRUE(FingersAlike(hand, grasp, ControlledFingers(hand, grasp))) << g;
  }
  for (const char* g : {"thumb_wrap", "wrap", "four_finger_thumb"}) {
    const auto& hand = hands::BuiltinHand("robonaut");
    const auto& grasp = hand.FindGraspType(g);
    EXPECT_FALSE(FingersAlike(hand, grasp, ControlledFingers(hand, grasp))) << g;
  }
}

// The thumb of every built-in grasp type: declared (GraspType::thumb) for
// the Robonaut wrap types, whose open fingers point along the approach so
// that no pad normal opposes the others at the preshape; derived from the
// preshape normals elsewhere; none for the platform (the thumb does not close).
TEST(ControlledFingers, EveryBuiltinGraspTypeHasItsThumb) {
  struct Case {
    const char* hand;
    const char* grasp;
    const char* thumb;  // "" = none
  };
  const Case cases[] = {
      {"barrett", "wrap", "f3_pad"},
      {"barrett", "two_finger_thumb", "f3_pad"},
      {"barrett", "precision_disc", "f1_pad"},
      {"robonaut", "thumb_wrap", "thumb_pad"},
      {"robonaut", "wrap", "thumb_pad"},
      {"robonaut", "platform", ""},
      {"robonaut", "four_finger_thumb", "thumb_pad"},
      {"robonaut", "precision_disc", "thumb_pad"},
  };
  for (const Case& c : cases) {
    const auto& hand = hands::BuiltinHand(c.hand);
    std::string thumbs;
    for (const ControlledFinger& f : ControlledFingers(hand, hand.FindGraspType(c.grasp)))
      if (f.thumb) thumbs += f.name;
    EXPECT_EQ(thumbs, c.thumb) << c.hand << " " << c.grasp;
  }
}

}  // namespace
}  // namespace graspx::dynamics
