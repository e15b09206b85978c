// DOF couplings, limits, breakaway and the grasp-type data of the built-in hands.
#include <cmath>

#include <gtest/gtest.h>

#include "../test_util.h"
#include "graspx/hands/kinematics.h"
#include "graspx/hands/library.h"

namespace graspx::hands {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(Couplings, BarrettSpreadDrivesBothFingersMirrored) {
  const HandModel& hand = BuiltinHand("barrett");
  ASSERT_EQ(hand.num_dofs(), 4);
  Eigen::VectorXd dofs = Eigen::VectorXd::Zero(4);
  dofs[hand.FindDof("spread")] = 0.8;
  const Eigen::VectorXd q = JointPositions(hand, dofs);
  EXPECT_DOUBLE_EQ(q[hand.FindJoint("f1_spread")], 0.8);
  EXPECT_DOUBLE_EQ(q[hand.FindJoint("f2_spread")], 0.8);
  // Mirrored axes: the two spread axes are opposite in H.
  EXPECT_NEAR((hand.joint(hand.FindJoint("f1_spread")).axis_J +
               hand.joint(hand.FindJoint("f2_spread")).axis_J)
                  .norm(),
              0, 1e-12);
  // Mirror symmetry of the whole posture about the plane x = 0.
  dofs << 0.8, 1.1, 1.1, 0.0;
  const auto tips = FingertipPositions(hand, JointPositions(hand, dofs));
  EXPECT_NEAR(tips[0].x(), -tips[1].x(), 1e-12);
  EXPECT_NEAR(tips[0].y(), tips[1].y(), 1e-12);
  EXPECT_NEAR(tips[0].z(), tips[1].z(), 1e-12);
}

TEST(Couplings, BarrettDistalIsOneThirdOfProximal) {
  const HandModel& hand = BuiltinHand("barrett");
  for (double d : {0.0, 0.3, 1.0, 2.0, 2.4435}) {
    Eigen::VectorXd dofs = Eigen::VectorXd::Zero(4);
    dofs.tail(3).setConstant(d);
    const Eigen::VectorXd q = JointPositions(hand, dofs);
    for (const char* f : {"f1", "f2", "f3"}) {
      const double prox = q[hand.FindJoint(std::string(f) + "_prox")];
      const double dist = q[hand.FindJoint(std::string(f) + "_dist")];
      EXPECT_DOUBLE_EQ(prox, d);
      // GraspIt BH8-280: distal = d/3 + 42.46 deg measured from the flex-distal
      // axis line, which is atan(3/69.94) = 2.456 deg off our link frame; our
      // distal zero includes source B's 45 deg pre-bend: offset ~ 0.
      EXPECT_NEAR(dist, prox / 3.0, 1e-12);
      const double graspit_total = d / 3 + 42.46 * kPi / 180 + std::atan2(0.003, 0.06994);
      EXPECT_NEAR(dist + kPi / 4, graspit_total, 0.2 * kPi / 180);
    }
  }
}

TEST(Couplings, LimitsAreEnforced) {
  const HandModel& hand = BuiltinHand("barrett");
  Eigen::VectorXd dofs(4);
  dofs << -1.0, 5.0, -0.5, 1.0;
  const Eigen::VectorXd clamped = ClampDofs(hand, dofs);
  EXPECT_DOUBLE_EQ(clamped[0], 0.0);
  EXPECT_DOUBLE_EQ(clamped[1], hand.dof(1).upper);
  EXPECT_DOUBLE_EQ(clamped[2], 0.0);
  EXPECT_DOUBLE_EQ(clamped[3], 1.0);
  const Eigen::VectorXd q = JointPositions(hand, dofs);
  for (int j = 0; j < hand.num_joints(); ++j) {
    EXPECT_GE(q[j], hand.joint(j).lower);
    EXPECT_LE(q[j], hand.joint(j).upper);
  }
  EXPECT_DOUBLE_EQ(q[hand.FindJoint("f1_prox")], hand.joint(hand.FindJoint("f1_prox")).upper);
  EXPECT_DOUBLE_EQ(q[hand.FindJoint("f1_dist")], hand.joint(hand.FindJoint("f1_dist")).upper);
  EXPECT_DOUBLE_EQ(q[hand.FindJoint("f1_spread")], 0.0);
  Eigen::VectorXd big = Eigen::VectorXd::Constant(hand.num_joints(), 10.0);
  const Eigen::VectorXd qc = ClampJoints(hand, big);
  for (int j = 0; j < hand.num_joints(); ++j) EXPECT_DOUBLE_EQ(qc[j], hand.joint(j).upper);
  // Limits from the table: flex 0..140 deg, distal 0..48 deg, spread 0..180 deg.
  EXPECT_NEAR(hand.joint(hand.FindJoint("f2_prox")).upper, 140 * kPi / 180, 1e-4);
  EXPECT_NEAR(hand.joint(hand.FindJoint("f2_dist")).upper, 48 * kPi / 180, 1e-4);
  EXPECT_NEAR(hand.dof(hand.FindDof("spread")).upper, kPi, 1e-6);
}

TEST(Couplings, BreakawayHoldsProximalWhileDistalCloses) {
  const HandModel& hand = BuiltinHand("barrett");
  const int f1 = hand.FindDof("f1");
  ASSERT_TRUE(hand.dof(f1).breakaway);
  EXPECT_DOUBLE_EQ(hand.dof(f1).breakaway_torque, 0.5);
  EXPECT_FALSE(hand.dof(hand.FindDof("spread")).breakaway);
  Eigen::VectorXd dofs = Eigen::VectorXd::Zero(4), stall = Eigen::VectorXd::Constant(4, 1e9);
  dofs[f1] = 1.5;
  stall[f1] = 0.6;
  const Eigen::VectorXd q = JointPositionsWithBreakaway(hand, dofs, stall);
  EXPECT_DOUBLE_EQ(q[hand.FindJoint("f1_prox")], 0.6);
  EXPECT_DOUBLE_EQ(q[hand.FindJoint("f1_dist")], 0.5);
  // Without breakaway it equals JointPositions.
  EXPECT_TRUE(JointPositionsWithBreakaway(hand, dofs, Eigen::VectorXd::Constant(4, 1e9))
                  .isApprox(JointPositions(hand, dofs)));
}

TEST(Couplings, RobonautMimicJoints) {
  const HandModel& hand = BuiltinHand("robonaut");
  ASSERT_EQ(hand.num_dofs(), 12);
  ASSERT_EQ(hand.num_joints(), 18);
  Eigen::VectorXd dofs = Eigen::VectorXd::Zero(12);
  dofs[hand.FindDof("index_j2")] = 0.7;
  dofs[hand.FindDof("middle_j2")] = 0.4;
  dofs[hand.FindDof("ring_j0")] = 0.9;
  dofs[hand.FindDof("little_j0")] = 0.2;
  dofs[hand.FindDof("thumb_j3")] = -0.3;
  const Eigen::VectorXd q = JointPositions(hand, dofs);
  EXPECT_DOUBLE_EQ(q[hand.FindJoint("index_j3")], 0.7);
  EXPECT_DOUBLE_EQ(q[hand.FindJoint("index_j2")], 0.7);
  EXPECT_DOUBLE_EQ(q[hand.FindJoint("index_j1")], 0.0);
  EXPECT_DOUBLE_EQ(q[hand.FindJoint("middle_j3")], 0.4);
  for (const char* j : {"ring_j0", "ring_j1", "ring_j2"})
    EXPECT_DOUBLE_EQ(q[hand.FindJoint(j)], 0.9);
  for (const char* j : {"little_j0", "little_j1", "little_j2"})
    EXPECT_DOUBLE_EQ(q[hand.FindJoint(j)], 0.2);
  EXPECT_DOUBLE_EQ(q[hand.FindJoint("thumb_j3")], -0.3);
  EXPECT_EQ(hand.dof_of_joint(hand.FindJoint("ring_j2")), hand.FindDof("ring_j0"));
  EXPECT_EQ(hand.dof_of_joint(hand.FindJoint("thumb_j0")), hand.FindDof("thumb_j0"));
}

TEST(GraspTypes, BuiltinHandsHaveTheDocumentedTypes) {
  const HandModel& barrett = BuiltinHand("barrett");
  std::vector<std::string> names;
  for (const auto& g : barrett.grasp_types()) names.push_back(g.name);
  EXPECT_EQ(names, (std::vector<std::string>{"wrap", "two_finger_thumb", "precision_disc"}));
  EXPECT_EQ(barrett.FindGraspType("wrap").kind, GraspType::Kind::kPower);
  EXPECT_EQ(barrett.FindGraspType("precision_disc").kind, GraspType::Kind::kPrecision);
  EXPECT_NEAR(barrett.FindGraspType("precision_disc").preshape[0], kPi / 3, 1e-12);
  // Thumb (F3) closes more slowly in the wrap.
  const auto& wrap = barrett.FindGraspType("wrap");
  EXPECT_LT(wrap.closing_speed[barrett.FindDof("f3")], wrap.closing_speed[barrett.FindDof("f1")]);
  EXPECT_EQ(wrap.closing_speed[barrett.FindDof("spread")], 0.0);

  const HandModel& robonaut = BuiltinHand("robonaut");
  names.clear();
  for (const auto& g : robonaut.grasp_types()) names.push_back(g.name);
  EXPECT_EQ(names, (std::vector<std::string>{"thumb_wrap", "wrap", "platform", "four_finger_thumb",
                                             "precision_disc"}));
  EXPECT_INPUT_ERROR(robonaut.FindGraspType("pinch"), "pinch", "robonaut", "thumb_wrap");
}

TEST(GraspTypes, OpposedThumbPreshapesPutThumbInFrontOfPalm) {
  // In P, +z points out of the palm. Thumb-opposed grasps bring the thumb tip
  // in front of the palm, the wrap (abducted thumb, spherical) half way; the
  // platform keeps it in the palm plane.
  const HandModel& hand = BuiltinHand("robonaut");
  const Eigen::Isometry3d X_PH = hand.X_HP().inverse();
  auto thumb_z = [&](const std::string& grasp) {
    const auto tips =
        FingertipPositions(hand, JointPositions(hand, hand.FindGraspType(grasp).preshape));
    return (X_PH * tips[0]).z();
  };
  ASSERT_EQ(hand.fingertips()[0].name, "thumb");
  for (const char* g : {"thumb_wrap", "four_finger_thumb", "precision_disc"})
    EXPECT_GT(thumb_z(g), 0.03) << g;
  EXPECT_GT(thumb_z("wrap"), 0.01);
  EXPECT_LT(thumb_z("wrap"), thumb_z("thumb_wrap"));
  EXPECT_LT(thumb_z("platform"), 0.01);
  // Platform: flat hand; only the finger base joints close (straight
  // fingers), the thumb stays.
  const auto& platform = hand.FindGraspType("platform");
  EXPECT_EQ(platform.preshape.norm(), 0.0);
  for (int i = 0; i < hand.num_dofs(); ++i) {
    const std::string& dof = hand.dofs()[i].name;
    const bool base =
        dof == "index_j1" || dof == "middle_j1" || dof == "ring_j0" || dof == "little_j0";
    EXPECT_EQ(platform.closing_speed[i] > 0, base) << dof;
  }
}

TEST(GraspTypes, FingersCloseTowardsApproachDirection) {
  // Closing a grasp type (DOFs moving with their closing speed) moves every
  // finger's tip towards +z of P at first; an opposed thumb (Robonaut) moves
  // towards the other fingertips instead (it curls back towards the palm).
  for (const std::string& name : BuiltinHandNames()) {
    const HandModel& hand = BuiltinHand(name);
    const Eigen::Isometry3d X_PH = hand.X_HP().inverse();
    for (const GraspType& g : hand.grasp_types()) {
      const auto t0 = FingertipPositions(hand, JointPositions(hand, g.preshape));
      const auto t1 =
          FingertipPositions(hand, JointPositions(hand, g.preshape + 0.05 * g.closing_speed));
      for (size_t i = 0; i < t0.size(); ++i) {
        const Eigen::Vector3d d = X_PH.linear() * (t1[i] - t0[i]);
        if (d.norm() < 1e-9) continue;  // a finger that does not move
        if (hand.fingertips()[i].name == "thumb") {
          Eigen::Vector3d c0 = Eigen::Vector3d::Zero(), c1 = Eigen::Vector3d::Zero();
          for (size_t k = 0; k < t0.size(); ++k)
            if (k != i) c0 += t0[k] / (t0.size() - 1.0), c1 += t1[k] / (t0.size() - 1.0);
          EXPECT_LT((t1[i] - c1).norm(), (t0[i] - c0).norm()) << name << " " << g.name;
          continue;
        }
        EXPECT_GT(d.z(), 0.0) << name << " " << g.name << " " << hand.fingertips()[i].name;
      }
    }
  }
}

}  // namespace
}  // namespace graspx::hands
