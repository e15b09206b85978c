// Forward kinematics of the built-in hands against positions worked out by hand
// from /work/shared/data/hands_kinematics.md, plus finite-difference checks.
#include "graspx/hands/kinematics.h"

#include <cmath>
#include <cstring>

#include <gtest/gtest.h>

#include "graspx/hands/library.h"

namespace graspx::hands {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// Barrett numbers from the table (metres).
constexpr double kSpreadX = 0.025;       // spread axes at x = +-25 mm
constexpr double kSpreadZ = 0.0415;      // spread joint height
constexpr double kKnuckle = 0.050;       // spread axis -> flex axis, radial
constexpr double kKnuckleRise = 0.0339;  // flex axis above the spread joint
constexpr double kProximal = 0.06994;    // flex -> distal axis
constexpr double kProxRise = 0.003;      // its 3 mm offset
constexpr double kDistal = 0.050;        // distal axis -> tip (source B)
constexpr double kPreBend = 45 * kDeg;   // source B's fixed distal pre-bend

Eigen::Vector3d Tip(const HandModel& hand, const Eigen::VectorXd& q, const std::string& name) {
  const auto tips = FingertipPositions(hand, q);
  for (size_t i = 0; i < hand.fingertips().size(); ++i)
    if (hand.fingertips()[i].name == name) return tips[i];
  ADD_FAILURE() << "no fingertip " << name;
  return Eigen::Vector3d::Zero();
}

/// Barrett tip of a finger pointing along +y (sign = +1) or -y (sign = -1)
/// in the plane x = x0, at proximal angle a and distal angle b (rad), before
/// spread: plain planar trigonometry in the (y, z) plane.
Eigen::Vector3d PlanarBarrettTip(double x0, double sign, double a, double b) {
  const double y_flex = kKnuckle, z_flex = kSpreadZ + kKnuckleRise;
  // Distal axis: the proximal link vector (69.94, 3) rotated by a.
  const double yd = y_flex + kProximal * std::cos(a) - kProxRise * std::sin(a);
  const double zd = z_flex + kProximal * std::sin(a) + kProxRise * std::cos(a);
  const double t = a + kPreBend + b;
  return Eigen::Vector3d(x0, sign * (yd + kDistal * std::cos(t)), zd + kDistal * std::sin(t));
}

TEST(BarrettKinematics, TipsAtZeroMatchTable) {
  const HandModel& hand = BuiltinHand("barrett");
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(hand.num_joints());
  // Table: tip (+-25 / 0, +-155.3, 113.8) mm.
  EXPECT_NEAR((Tip(hand, q, "f1") - Eigen::Vector3d(0.025, 0.1553, 0.1138)).norm(), 0, 1e-4);
  EXPECT_NEAR((Tip(hand, q, "f2") - Eigen::Vector3d(-0.025, 0.1553, 0.1138)).norm(), 0, 1e-4);
  EXPECT_NEAR((Tip(hand, q, "f3") - Eigen::Vector3d(0.0, -0.1553, 0.1138)).norm(), 0, 1e-4);
  // And exactly the hand-computed value.
  EXPECT_NEAR((Tip(hand, q, "f1") - PlanarBarrettTip(kSpreadX, 1, 0, 0)).norm(), 0, 1e-9);
  // Distal joint origins: table "Palm pos" (+-25 / 0, +-119.9, 78.4) mm.
  const auto X_HL = ForwardKinematics(hand, q);
  EXPECT_NEAR(
      (X_HL[hand.FindLink("f2_distal")].translation() - Eigen::Vector3d(-0.025, 0.11994, 0.0784))
          .norm(),
      0, 1e-9);
  EXPECT_NEAR(
      (X_HL[hand.FindLink("f3_proximal")].translation() - Eigen::Vector3d(0, -0.05, 0.0754)).norm(),
      0, 1e-9);
}

TEST(BarrettKinematics, ProximalNinetyDegrees) {
  const HandModel& hand = BuiltinHand("barrett");
  Eigen::VectorXd q = Eigen::VectorXd::Zero(hand.num_joints());
  q[hand.FindJoint("f1_prox")] = 90 * kDeg;
  q[hand.FindJoint("f3_prox")] = 90 * kDeg;
  // Proximal straight up: distal axis at y = 50 - 3, z = 75.4 + 69.94 mm, the
  // distal link then points 135 deg from +y: tip = that + 50 (cos 135, sin 135).
  const Eigen::Vector3d f1(0.025, 0.047 - 0.05 * std::sqrt(0.5), 0.14534 + 0.05 * std::sqrt(0.5));
  EXPECT_NEAR((Tip(hand, q, "f1") - f1).norm(), 0, 1e-9);
  EXPECT_NEAR((Tip(hand, q, "f3") - Eigen::Vector3d(0, -f1.y(), f1.z())).norm(), 0, 1e-9);
  // F2 did not move.
  EXPECT_NEAR((Tip(hand, q, "f2") - Eigen::Vector3d(-0.025, 0.1553, 0.1138)).norm(), 0, 1e-4);
}

TEST(BarrettKinematics, GeneralFlexMatchesPlanarTrigonometry) {
  const HandModel& hand = BuiltinHand("barrett");
  for (double a : {0.1, 0.7, 1.3, 2.2}) {
    for (double b : {0.0, 0.3, 0.8}) {
      Eigen::VectorXd q = Eigen::VectorXd::Zero(hand.num_joints());
      q[hand.FindJoint("f2_prox")] = a;
      q[hand.FindJoint("f2_dist")] = b;
      q[hand.FindJoint("f3_prox")] = a;
      q[hand.FindJoint("f3_dist")] = b;
      EXPECT_NEAR((Tip(hand, q, "f2") - PlanarBarrettTip(-kSpreadX, 1, a, b)).norm(), 0, 1e-9);
      EXPECT_NEAR((Tip(hand, q, "f3") - PlanarBarrettTip(0, -1, a, b)).norm(), 0, 1e-9);
    }
  }
}

TEST(BarrettKinematics, SpreadRotatesFingerAboutSpreadAxis) {
  const HandModel& hand = BuiltinHand("barrett");
  for (double s : {0.3, 60 * kDeg, 90 * kDeg, 170 * kDeg}) {
    Eigen::VectorXd dofs = Eigen::VectorXd::Zero(hand.num_dofs());
    dofs[hand.FindDof("spread")] = s;
    dofs[hand.FindDof("f1")] = 0.5;
    dofs[hand.FindDof("f2")] = 0.5;
    const Eigen::VectorXd q = JointPositions(hand, dofs);
    const Eigen::Vector3d planar = PlanarBarrettTip(0, 1, 0.5, 0.5 / 3);
    // F1 turns about -z (towards +x), F2 about +z (towards -x): mirrored.
    const Eigen::Vector3d f1(kSpreadX + planar.y() * std::sin(s), planar.y() * std::cos(s),
                             planar.z());
    const Eigen::Vector3d f2(-kSpreadX - planar.y() * std::sin(s), planar.y() * std::cos(s),
                             planar.z());
    EXPECT_NEAR((Tip(hand, q, "f1") - f1).norm(), 0, 1e-9) << s;
    EXPECT_NEAR((Tip(hand, q, "f2") - f2).norm(), 0, 1e-9) << s;
  }
  // 60 deg spread: the three fingers 120 deg apart around the palm centre axis.
  Eigen::VectorXd dofs = Eigen::VectorXd::Zero(hand.num_dofs());
  dofs[hand.FindDof("spread")] = 60 * kDeg;
  const Eigen::VectorXd q = JointPositions(hand, dofs);
  const auto X_HL = ForwardKinematics(hand, q);
  auto dir = [&](const char* link) {
    const Eigen::Isometry3d& X = X_HL[hand.FindLink(link)];
    Eigen::Vector3d d = X.linear() * Eigen::Vector3d::UnitY() * (link[1] == '3' ? -1 : 1);
    return Eigen::Vector2d(d.x(), d.y()).normalized();
  };
  const Eigen::Vector2d d1 = dir("f1_proximal"), d2 = dir("f2_proximal"), d3 = dir("f3_proximal");
  EXPECT_NEAR(d1.dot(d2), std::cos(120 * kDeg), 1e-9);
  EXPECT_NEAR(d2.dot(d3), std::cos(120 * kDeg), 1e-9);
  EXPECT_NEAR(d3.dot(d1), std::cos(120 * kDeg), 1e-9);
}

TEST(RobonautKinematics, TipsAtZeroMatchTable) {
  const HandModel& hand = BuiltinHand("robonaut");
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(hand.num_joints());
  // Table "Tip at q=0" (mm, rounded to 0.1 mm).
  const std::vector<std::pair<std::string, Eigen::Vector3d>> table = {
      {"thumb", {60.4, -140.0, -16.1}},
      {"index", {207.9, -40.4, -16.2}},
      {"middle", {215.7, -2.5, -16.2}},
      {"ring", {207.3, 31.9, -12.3}},
      {"little", {192.3, 57.6, 2.6}}};
  for (const auto& [name, p_mm] : table) {
    const Eigen::Vector3d p = Tip(hand, q, name) * 1000.0;
    EXPECT_NEAR((p - p_mm).cwiseAbs().maxCoeff(), 0.0, 0.06) << name << ": " << p.transpose();
  }
  // Hand computation for the middle finger: base (106.47, -2.54, -16.15) plus
  // the straight segments 9.652 + 44.45 + 30.48 + 24.638 mm along +x.
  EXPECT_NEAR(
      (Tip(hand, q, "middle") -
       Eigen::Vector3d(0.1064654 + 0.009652 + 0.04445 + 0.03048 + 0.024638, -0.00254, -0.0161544))
          .norm(),
      0, 1e-9);
}

TEST(RobonautKinematics, MiddleFingerFlexionClosesTowardsPalmNormal) {
  const HandModel& hand = BuiltinHand("robonaut");
  Eigen::VectorXd q = Eigen::VectorXd::Zero(hand.num_joints());
  q[hand.FindJoint("middle_j1")] = kPi / 2;
  // Proximal segment straight up (+z): tip = flex axis + 44.45 up, then the
  // medial and distal (also straight) continue along +z.
  const Eigen::Vector3d axis(0.1064654 + 0.009652, -0.00254, -0.0161544);
  EXPECT_NEAR(
      (Tip(hand, q, "middle") - (axis + Eigen::Vector3d(0, 0, 0.04445 + 0.03048 + 0.024638)))
          .norm(),
      0, 1e-9);
  // Palm normal (approach direction) in H.
  EXPECT_NEAR((hand.X_HP().linear() * hand.approach_P() - Eigen::Vector3d::UnitZ()).norm(), 0,
              1e-12);
}

TEST(Kinematics, JacobianMatchesFiniteDifferences) {
  for (const std::string& name : BuiltinHandNames()) {
    const HandModel& hand = BuiltinHand(name);
    Eigen::VectorXd q(hand.num_joints());
    for (int j = 0; j < hand.num_joints(); ++j)
      q[j] = 0.5 * (hand.joint(j).lower + hand.joint(j).upper) + 0.05 * std::sin(j + 1.0);
    for (const Fingertip& tip : hand.fingertips()) {
      const Eigen::Matrix3Xd J = PointJacobian(hand, q, tip.link, tip.p_LT);
      const double h = 1e-6;
      for (int j = 0; j < hand.num_joints(); ++j) {
        Eigen::VectorXd qp = q, qm = q;
        qp[j] += h;
        qm[j] -= h;
        const Eigen::Vector3d fd = (ForwardKinematics(hand, qp)[tip.link] * tip.p_LT -
                                    ForwardKinematics(hand, qm)[tip.link] * tip.p_LT) /
                                   (2 * h);
        EXPECT_NEAR((J.col(j) - fd).norm(), 0, 1e-7) << name << " " << tip.name << " j" << j;
      }
    }
  }
}

TEST(Kinematics, ForwardKinematicsComposesJointRotation) {
  // Rotating one joint by dq equals rotating the child subtree about that
  // joint's axis (through its origin) in H.
  const HandModel& hand = BuiltinHand("robonaut");
  Eigen::VectorXd q = Eigen::VectorXd::Constant(hand.num_joints(), 0.2);
  const int j = hand.FindJoint("thumb_j1");
  std::vector<Eigen::Vector3d> axis_H, p_HJ;
  JointAxesInHand(hand, q, &axis_H, &p_HJ);
  const auto before = ForwardKinematics(hand, q);
  q[j] += 0.4;
  const auto after = ForwardKinematics(hand, q);
  Eigen::Isometry3d R = Eigen::Isometry3d::Identity();
  R.linear() = Eigen::AngleAxisd(0.4, axis_H[j]).toRotationMatrix();
  R.translation() = p_HJ[j] - R.linear() * p_HJ[j];
  const int distal = hand.FindLink("thumb_distal");
  EXPECT_TRUE((R * before[distal]).isApprox(after[distal], 1e-12));
  const int index = hand.FindLink("index_distal");
  EXPECT_TRUE(before[index].isApprox(after[index], 1e-15));
}

/// Whether `link` lies on or below `joint`'s child link (its chain has the joint).
bool BelowJoint(const HandModel& hand, int link, int joint) {
  for (int l = link; hand.link(l).parent_joint >= 0;
       l = hand.joint(hand.link(l).parent_joint).parent_link)
    if (hand.link(l).parent_joint == joint) return true;
  return false;
}

TEST(Kinematics, UpdatedForwardKinematicsEqualsTheFullOneBitForBit) {
  // Each step changes one joint (or none, or all): the update recomputes
  // exactly the links below the changed joints and gives the same bits as
  // ForwardKinematics.
  for (const std::string& name : BuiltinHandNames()) {
    const HandModel& hand = BuiltinHand(name);
    Eigen::VectorXd q_last = Eigen::VectorXd::Constant(hand.num_joints(), 0.1);
    std::vector<Eigen::Isometry3d> X_HL = ForwardKinematics(hand, q_last);
    std::vector<char> changed;
    for (int step = -2; step < hand.num_joints(); ++step) {
      Eigen::VectorXd q = q_last;
      if (step == -1) q.array() += 0.01;  // every joint
      if (step >= 0) q[step] += 0.3 * std::sin(step + 1.0);
      UpdateForwardKinematics(hand, q, q_last, &X_HL, &changed);
      const std::vector<Eigen::Isometry3d> full = ForwardKinematics(hand, q);
      for (int l = 0; l < hand.num_links(); ++l) {
        EXPECT_EQ(0, std::memcmp(X_HL[l].data(), full[l].data(), sizeof(double) * 16))
            << name << " step " << step << " link " << l;
        const bool expected = step == -1  ? hand.link(l).parent_joint >= 0
                              : step >= 0 ? BelowJoint(hand, l, step)
                                          : false;
        EXPECT_EQ(expected, changed[l] != 0) << name << " step " << step << " link " << l;
      }
      q_last = q;
    }
  }
}

TEST(Kinematics, WrongSizesThrow) {
  const HandModel& hand = BuiltinHand("barrett");
  EXPECT_THROW(ForwardKinematics(hand, Eigen::VectorXd::Zero(3)), std::invalid_argument);
  EXPECT_THROW(JointPositions(hand, Eigen::VectorXd::Zero(5)), std::invalid_argument);
  EXPECT_THROW(ClampDofs(hand, Eigen::VectorXd::Zero(2)), std::invalid_argument);
  std::vector<Eigen::Isometry3d> X_HL(hand.num_links());
  std::vector<char> changed;
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(hand.num_joints());
  EXPECT_THROW(UpdateForwardKinematics(hand, q, Eigen::VectorXd::Zero(3), &X_HL, &changed),
               std::invalid_argument);
  X_HL.pop_back();
  EXPECT_THROW(UpdateForwardKinematics(hand, q, q, &X_HL, &changed), std::invalid_argument);
  EXPECT_THROW(
      PointJacobian(hand, Eigen::VectorXd::Zero(hand.num_joints()), 99, Eigen::Vector3d::Zero()),
      std::invalid_argument);
}

}  // namespace
}  // namespace graspx::hands
