// Tests of the dynamic judgement's contacts by GraspIt!'s contact model
// (judgement.h): known answers for a flat face and a capsule lying on a box
// face, pressed into it as Bullet's bodies are, computed here from the
// shapes' dimensions.
#include "graspx/dynamics/judgement.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "test_objects.h"

#include "graspx/hands/library.h"
#include "graspx/objects/object.h"
#include "graspx/planner/grasp_simulator.h"

namespace graspx::dynamics {
namespace {

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double kHalf = 0.1;  // the test box: 0.2 m cube standing on the table

objects::Object Cube() {
  return test::StandingCardboardBox("cube", 2 * kHalf, 2 * kHalf, 2 * kHalf);
}

/// The link pose X_OL that puts shape `s` (in L) at X_OS.
Isometry3d LinkPoseFor(const geometry::Shape& s, const Isometry3d& X_OS) {
  return X_OS * s.X_FS.inverse();
}

/// Rotation whose columns are the shape frame's axes in O.
Matrix3d Axes(const Vector3d& x, const Vector3d& y, const Vector3d& z) {
  Matrix3d R;
  R << x, y, z;
  return R;
}

struct Palm {
  const hands::HandModel& hand = hands::BuiltinHand("robonaut");
  objects::Object cube = Cube();
  planner::GraspSimulator sim{cube, hand};
  int link = hand.FindLink("palm");
  geometry::Shape box;
  Palm() {
    for (const auto& s : hand.link(link).collision)
      if (s.kind == geometry::ShapeKind::kBox) box = s;
  }
  /// The palm box's -z_S face on the cube's +x face, pressed in by `depth`
  /// (m; negative: a gap), tilted by `tilt` (rad) about x_S.
  std::vector<Isometry3d> Poses(double depth, double tilt = 0.0) const {
    Isometry3d X_OS = Isometry3d::Identity();
    X_OS.linear() = Axes(Vector3d::UnitY(), Vector3d::UnitZ(), Vector3d::UnitX()) *
                    Eigen::AngleAxisd(tilt, Vector3d::UnitX()).toRotationMatrix();
    // The lowest point of the -z_S face (an edge when tilted) at x = kHalf - depth.
    const double reach = 0.5 * box.size.z() * std::cos(tilt) + 0.5 * box.size.y() * std::sin(tilt);
    X_OS.translation() = Vector3d(kHalf + reach - depth, 0, kHalf);
    std::vector<Isometry3d> X_OL(hand.num_links(), Isometry3d(Eigen::Translation3d(1, 1, 1)));
    X_OL[link] = LinkPoseFor(box, X_OS);
    return X_OL;
  }
};

const Palm& P() {
  static const Palm p;
  return p;
}

void ExpectCorners(const std::vector<planner::GraspContact>& cs, double half_y, double half_z) {
  ASSERT_EQ(cs.size(), 4u);
  for (double sy : {-1.0, 1.0}) {
    for (double sz : {-1.0, 1.0}) {
      const Vector3d corner(kHalf, sy * half_y, kHalf + sz * half_z);
      const bool found = std::any_of(cs.begin(), cs.end(), [&](const planner::GraspContact& c) {
        return (c.contact.p_OC - corner).norm() < 1e-6;
      });
      EXPECT_TRUE(found) << "corner " << corner.transpose();
    }
  }
  for (const auto& c : cs) {
    EXPECT_NEAR((c.contact.n_OC - Vector3d(-1, 0, 0)).norm(), 0.0, 1e-9);
    EXPECT_GT(c.contact.mu, 0.0);
  }
}

TEST(RegionContacts, FlatFacePressedIntoABoxFaceGivesItsFourCorners) {
  const Palm& p = P();
  ASSERT_EQ(p.box.kind, geometry::ShapeKind::kBox);
  // As Bullet leaves it: 0.3 mm inside; its deepest point's normal -> +x... into the object.
  for (double depth : {3e-4, 0.0, 2e-3}) {
    const std::vector<LinkInContact> touching = {{p.link, Vector3d(-1, 0, 0), depth}};
    std::vector<int> unseparated;
    const auto cs = RegionContacts(p.sim, p.Poses(depth), touching, 1e-4, &unseparated);
    EXPECT_TRUE(unseparated.empty());
    ExpectCorners(cs, 0.5 * p.box.size.x(), 0.5 * p.box.size.y());
  }
}

TEST(RegionContacts, TheShiftIsThePenetration) {
  const Palm& p = P();
  const Vector3d out(1, 0, 0);
  EXPECT_NEAR(SeparatingShift(p.sim, p.link, p.Poses(3e-4)[p.link], out, 1e-5), 3e-4, 1e-6);
  EXPECT_NEAR(SeparatingShift(p.sim, p.link, p.Poses(1e-3)[p.link], out, 2e-3), 1e-3, 1e-6);
  EXPECT_EQ(SeparatingShift(p.sim, p.link, p.Poses(-1e-3)[p.link], out, 0.0), 0.0);
  // Deeper than the largest shift: not separated.
  EXPECT_LT(SeparatingShift(p.sim, p.link, p.Poses(8e-3)[p.link], out, 1e-3), 0.0);
}

TEST(RegionContacts, AGapBeyondTheToleranceGivesNone) {
  const Palm& p = P();
  const std::vector<LinkInContact> touching = {{p.link, Vector3d(-1, 0, 0), 0.0}};
  EXPECT_TRUE(RegionContacts(p.sim, p.Poses(-5e-4), touching, 1e-4).empty());
  // Within a larger tolerance it touches again.
  ExpectCorners(RegionContacts(p.sim, p.Poses(-5e-4), touching, 6e-4), 0.5 * p.box.size.x(),
                0.5 * p.box.size.y());
}

TEST(RegionContacts, ATiltedFaceTouchesAlongItsEdge) {
  // Tilted by 10 degrees (beyond GraspIt!'s 2.56 degree grouping): the
  // lowest edge of the face, along y_O, gives its two end points.
  const Palm& p = P();
  const std::vector<LinkInContact> touching = {{p.link, Vector3d(-1, 0, 0), 2e-4}};
  const auto cs = RegionContacts(p.sim, p.Poses(2e-4, 10 * M_PI / 180), touching, 1e-4);
  ASSERT_EQ(cs.size(), 2u);
  EXPECT_NEAR(std::abs(cs[0].contact.p_OC.y()), 0.5 * p.box.size.x(), 1e-6);
  EXPECT_NEAR(cs[0].contact.p_OC.y(), -cs[1].contact.p_OC.y(), 1e-6);
  EXPECT_NEAR(cs[0].contact.p_OC.z(), cs[1].contact.p_OC.z(), 1e-6);
  for (const auto& c : cs) EXPECT_NEAR(c.contact.p_OC.x(), kHalf, 1e-6);
}

TEST(RegionContacts, ACapsulePadAlongAFaceGivesTheEndsOfItsLine) {
  // The Barrett f1 distal link's capsule lying along z_O on the cube's +x
  // face, 0.2 mm deep: the region is its 40 mm generator line.
  const hands::HandModel& hand = hands::BuiltinHand("barrett");
  const objects::Object cube = Cube();
  const planner::GraspSimulator sim(cube, hand);
  const int link = hand.FindLink("f1_distal");
  const geometry::Shape& cap = hand.link(link).collision.at(0);
  ASSERT_EQ(cap.kind, geometry::ShapeKind::kCapsule);
  const double r = cap.size.x(), len = cap.size.z(), depth = 2e-4;
  Isometry3d X_OS = Isometry3d::Identity();
  X_OS.linear() = Axes(Vector3d::UnitX(), Vector3d::UnitY(), Vector3d::UnitZ());
  X_OS.translation() = Vector3d(kHalf + r - depth, 0.01, kHalf);
  std::vector<Isometry3d> X_OL(hand.num_links(), Isometry3d(Eigen::Translation3d(1, 1, 1)));
  X_OL[link] = LinkPoseFor(cap, X_OS);
  const auto cs = RegionContacts(sim, X_OL, {{link, Vector3d(-1, 0, 0), depth}}, 1e-4);
  ASSERT_EQ(cs.size(), 2u);
  const double z0 = std::min(cs[0].contact.p_OC.z(), cs[1].contact.p_OC.z());
  const double z1 = std::max(cs[0].contact.p_OC.z(), cs[1].contact.p_OC.z());
  EXPECT_NEAR(z0, kHalf - len / 2, 1e-6);
  EXPECT_NEAR(z1, kHalf + len / 2, 1e-6);
  for (const auto& c : cs) {
    EXPECT_NEAR(c.contact.p_OC.x(), kHalf, 1e-9);
    EXPECT_NEAR(c.contact.p_OC.y(), 0.01, 1e-6);
    EXPECT_EQ(c.link, link);
  }
}

TEST(RegionContacts, BadInputThrows) {
  const Palm& p = P();
  const auto X_OL = p.Poses(0.0);
  EXPECT_THROW(RegionContacts(p.sim, X_OL, {{p.link, Vector3d(-1, 0, 0), 0.0}}, 0.0),
               std::invalid_argument);
  EXPECT_THROW(RegionContacts(p.sim, X_OL, {{-1, Vector3d(-1, 0, 0), 0.0}}, 1e-4),
               std::invalid_argument);
  EXPECT_THROW(RegionContacts(p.sim, X_OL, {{p.link, Vector3d(-2, 0, 0), 0.0}}, 1e-4),
               std::invalid_argument);
  EXPECT_THROW(RegionContacts(p.sim, X_OL, {{p.link, Vector3d(-1, 0, 0), -1.0}}, 1e-4),
               std::invalid_argument);
  EXPECT_THROW(RegionContacts(p.sim, {}, {{p.link, Vector3d(-1, 0, 0), 0.0}}, 1e-4),
               std::out_of_range);
}

}  // namespace
}  // namespace graspx::dynamics
