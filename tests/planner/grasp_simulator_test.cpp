// Kinematic grasp simulation: approach grid, approach-until-contact, closing,
// contacts and status.
#include "graspx/planner/grasp_simulator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "../test_util.h"
#include "graspx/hands/kinematics.h"
#include "graspx/hands/library.h"
#include "graspx/objects/library.h"

namespace graspx::planner {
namespace {

using namespace graspx::geometry;  // NOLINT: shapes and meshes

using Eigen::Isometry3d;
using Eigen::Vector3d;

objects::Object MakeObject(const std::vector<geometry::Shape>& prims, const std::string& name,
                           const std::string& material = "plastic") {
  objects::Object::Spec spec;
  spec.name = name;
  spec.model = "primitive";
  spec.density = 500;
  spec.material = material;
  return objects::Object::FromPrimitives(prims, spec);
}

// Distance of p_O from the surface of a primitive (box or cylinder), exact.
double SurfaceDistance(const geometry::Shape& prim, const Vector3d& p_O) {
  const Vector3d p = prim.X_FS.inverse() * p_O;
  if (prim.kind == geometry::ShapeKind::kBox) {
    const Vector3d h = 0.5 * prim.size;
    const Vector3d q = p.cwiseAbs() - h;
    const double outside = q.cwiseMax(0.0).norm();
    const double inside = std::min(q.maxCoeff(), 0.0);
    return std::abs(outside + inside);
  }
  if (prim.kind == geometry::ShapeKind::kCylinder) {
    const double r = prim.size.x(), h = 0.5 * prim.size.z();
    const Eigen::Vector2d q(std::hypot(p.x(), p.y()) - r, std::abs(p.z()) - h);
    const double outside = q.cwiseMax(0.0).norm();
    const double inside = std::min(q.maxCoeff(), 0.0);
    return std::abs(outside + inside);
  }
  ADD_FAILURE() << "unsupported primitive in test";
  return 0;
}

TEST(ApproachGrid, DefaultSizesMatchTheSeed) {
  EXPECT_EQ(ApproachGrid::Default(false).size(), 1377);
  EXPECT_EQ(ApproachGrid::Default(true).size(), 8262);
  EXPECT_EQ(ApproachGrid::Default(false).ToString(), "9x17x9");
  EXPECT_EQ(ApproachGrid::Default(true).ToString(), "9x17x9x6");
}

TEST(ApproachGrid, IndexRoundTripAndRanges) {
  const ApproachGrid grid = ApproachGrid::Default(true);
  for (int i = 0; i < grid.size(); i += 97) {
    const Approach a = grid.at(i);
    const Approach b = grid.at(a.i_theta, a.i_phi, a.i_psi, a.i_retract);
    EXPECT_EQ(a.theta, b.theta);
    EXPECT_EQ(a.retract, b.retract);
    EXPECT_GE(a.theta, 0.0);
    EXPECT_LE(a.theta, M_PI + 1e-15);
    EXPECT_GE(a.phi, 0.0);
    EXPECT_LT(a.phi, 2 * M_PI);
    EXPECT_GE(a.retract, 0.005 - 1e-15);
    EXPECT_LE(a.retract, 0.030 + 1e-15);
  }
  EXPECT_EQ(grid.at(grid.size() - 1).theta, M_PI);
  EXPECT_THROW(grid.at(grid.size()), std::out_of_range);
  EXPECT_EQ(ApproachGrid::Default(false).at(5).retract, 0.0);
}

TEST(ApproachGrid, ParseAcceptsAndRejects) {
  EXPECT_EQ(ApproachGrid::Parse("3x4x5", false).size(), 60);
  EXPECT_EQ(ApproachGrid::Parse("3x4x5", true).size(), 360);
  EXPECT_EQ(ApproachGrid::Parse("3x4x5x2", true).size(), 120);
  for (const char* bad : {"", "3x4", "3x4x", "ax4x5", "3x0x5", "3x4x5x2x1", "-3x4x5", "3x4x5000"}) {
    EXPECT_INPUT_ERROR(ApproachGrid::Parse(bad, true), "--grid", bad);
  }
  EXPECT_EQ(ApproachGrid::Parse("3x4x5x2", false).size(), 60);  // power: no retract
}

TEST(ApproachGrid, RotationPointsThePalmAtTheCentre) {
  for (double theta : {0.0, 0.4, M_PI / 2, 2.9}) {
    for (double phi : {0.0, 1.0, 4.0}) {
      for (double psi : {0.0, 2.0}) {
        const Eigen::Matrix3d R = ApproachRotation(theta, phi, psi);
        EXPECT_NEAR((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 0, 1e-12);
        EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
        EXPECT_NEAR((R.col(2) + ApproachDirection(theta, phi)).norm(), 0, 1e-12);
        Approach a;
        a.theta = theta;
        a.phi = phi;
        a.psi = psi;
        const Vector3d c(0.1, -0.2, 0.05);
        const Isometry3d X = PalmPose(a, c, 0.3);
        // Travelling 0.3 m along +z_P reaches the centre.
        EXPECT_NEAR((X * Vector3d(0, 0, 0.3) - c).norm(), 0, 1e-12);
      }
    }
  }
}

class BarrettSimulation : public ::testing::Test {
 protected:
  const hands::HandModel& barrett = hands::BuiltinHand("barrett");
};

TEST_F(BarrettSimulation, WrapOfAStandingCylinderFromTheSideHoldsIt) {
  const objects::Object can = MakeObject(
      {geometry::Cylinder(0.035, 0.20, Isometry3d(Eigen::Translation3d(0, 0, 0.10)))}, "can");
  const GraspSimulator sim(can, barrett);
  const ApproachGrid grid = ApproachGrid::Default(false);
  // theta = pi/2 (from the side), psi = 0: the fingers curl in a horizontal
  // plane around the can, the palm touches it.
  for (int i_phi : {0, 5, 11}) {
    const GraspOutcome out = sim.Simulate("wrap", grid.at(4, i_phi, 0, 0));
    EXPECT_EQ(out.status, GraspStatus::kForceClosure) << StatusName(out.status);
    EXPECT_GE(out.contacts.size(), 3u);
    EXPECT_GT(out.quality.epsilon_l1, 0.0);
    bool palm = false;
    for (const auto& c : out.contacts) palm = palm || c.contact.link == "palm";
    EXPECT_TRUE(palm);
  }
}

TEST_F(BarrettSimulation, ContactsOnTheSurfaceAndNoPenetration) {
  const geometry::Shape box =
      geometry::Box(0.07, 0.14, 0.20, Isometry3d(Eigen::Translation3d(0, 0, 0.10)));
  const objects::Object obj = MakeObject({box}, "box", "cardboard");
  const GraspSimulator sim(obj, barrett);
  const ApproachGrid grid = ApproachGrid::Parse("5x6x3", false);
  const double tol = sim.options().contact_tolerance;
  int with_contacts = 0;
  for (const Approach& a : grid.All()) {
    const GraspOutcome out = sim.Simulate("wrap", a);
    if (a.theta > M_PI / 2 + 1e-9) {
      EXPECT_EQ(out.status, GraspStatus::kUnreachable);
    }
    if (out.status == GraspStatus::kUnreachable) continue;
    // The final hand penetrates neither object nor table (a table collision
    // found at the pre-grasp pose is reported without moving).
    EXPECT_GT(sim.HandObjectDistance(out.X_OH, out.joints), 0.0);
    if (out.status != GraspStatus::kTableCollision) {
      EXPECT_GT(sim.HandLowestPoint(out.X_OH, out.joints), 0.0);
    }
    for (const auto& c : out.contacts) {
      ++with_contacts;
      EXPECT_LT(SurfaceDistance(box, c.contact.p_OC), 1e-6 + tol);
      EXPECT_NEAR(c.contact.n_OC.norm(), 1.0, 1e-9);
      EXPECT_LT(c.gap, tol);
      // The inward normal is a face normal of the box, or on an edge the
      // separating direction (GraspIt!'s rule); either points inside: a step
      // along it from the contact lands inside or on the box.
      const Vector3d p_B = box.X_FS.inverse() * c.contact.p_OC;
      int on_faces = 0;
      for (int i = 0; i < 3; ++i) on_faces += std::abs(std::abs(p_B[i]) - 0.5 * box.size[i]) < 1e-6;
      if (on_faces < 2) {
        EXPECT_NEAR(c.contact.n_OC.cwiseAbs().maxCoeff(), 1.0, 1e-9);
      }
      const Vector3d inner = box.X_FS.inverse() * (c.contact.p_OC + 1e-3 * c.contact.n_OC);
      EXPECT_TRUE(((0.5 * box.size).array() - inner.array().abs() > -1e-9).all());
      EXPECT_GT(c.contact.mu, 0.0);
    }
    if (out.status == GraspStatus::kForceClosure) {
      EXPECT_GE(out.contacts.size(), 2u);
      EXPECT_GT(out.quality.epsilon_l1, 0.0);
    }
  }
  EXPECT_GT(with_contacts, 0);
}

TEST_F(BarrettSimulation, ApproachesFromBelowTheTableAreNeverForceClosure) {
  const objects::Object ball =
      MakeObject({geometry::Sphere(0.04, Isometry3d(Eigen::Translation3d(0, 0, 0.04)))}, "ball");
  const GraspSimulator sim(ball, barrett);
  const ApproachGrid grid = ApproachGrid::Parse("9x4x2", false);
  for (const Approach& a : grid.All()) {
    if (std::cos(a.theta) >= -1e-9) continue;
    const GraspOutcome out = sim.Simulate("wrap", a);
    EXPECT_NE(out.status, GraspStatus::kForceClosure);
    EXPECT_EQ(out.status, GraspStatus::kUnreachable);
  }
}

TEST_F(BarrettSimulation, ApproachThroughEmptySpaceFindsNoContact) {
  // Two balls 0.5 m apart: the bounding-box centre is empty space, and a
  // vertical approach through it touches neither.
  const objects::Object dumbbell =
      MakeObject({geometry::Sphere(0.03, Isometry3d(Eigen::Translation3d(-0.25, 0, 0.03))),
                  geometry::Sphere(0.03, Isometry3d(Eigen::Translation3d(0.25, 0, 0.03)))},
                 "dumbbell");
  SimulationOptions options;
  options.table = false;  // let the hand travel through the whole box
  const GraspSimulator sim(dumbbell, barrett, options);
  Approach a;  // theta = 0: from straight above
  const GraspOutcome out = sim.Simulate("wrap", a);
  EXPECT_EQ(out.status, GraspStatus::kNoContact);
  EXPECT_TRUE(out.contacts.empty());
}

TEST_F(BarrettSimulation, TopDownWrapOfALowBoxHitsTheTableOrHolds) {
  // Every status a grasp reports must be one of the documented ones and
  // consistent with its contacts.
  const objects::Object flat = MakeObject(
      {geometry::Box(0.12, 0.12, 0.02, Isometry3d(Eigen::Translation3d(0, 0, 0.01)))}, "flat");
  const GraspSimulator sim(flat, barrett);
  for (const Approach& a : ApproachGrid::Parse("3x3x3", false).All()) {
    const GraspOutcome out = sim.Simulate("wrap", a);
    if (out.status == GraspStatus::kTableCollision || out.status == GraspStatus::kNoContact ||
        out.status == GraspStatus::kUnreachable) {
      EXPECT_FALSE(out.quality.force_closure);
      EXPECT_TRUE(out.contacts.empty());
    }
  }
}

TEST_F(BarrettSimulation, PrecisionGraspRetractsBeforeClosing) {
  const objects::Object can = MakeObject(
      {geometry::Cylinder(0.04, 0.10, Isometry3d(Eigen::Translation3d(0, 0, 0.05)))}, "can");
  const GraspSimulator sim(can, barrett);
  Approach near, far;
  near.retract = 0.005;
  far.retract = 0.030;
  const GraspOutcome a = sim.Simulate("precision_disc", near);
  const GraspOutcome b = sim.Simulate("precision_disc", far);
  ASSERT_NE(a.status, GraspStatus::kNoContact);
  // Both stop at the same first contact; the farther retract ends higher.
  EXPECT_NEAR(a.X_OH.translation().z() - b.X_OH.translation().z(), -0.025, 1e-9);
}

// A precision sweep's retract variants share their placement and approach:
// SimulateRetracts gives the separate SimulateFrom outcomes bit for bit, for
// approaches that touch, pass or start below the table alike.
TEST_F(BarrettSimulation, RetractVariantsSharingTheirApproachAreTheSeparateSimulations) {
  const objects::Object can = MakeObject(
      {geometry::Cylinder(0.04, 0.10, Isometry3d(Eigen::Translation3d(0, 0, 0.05)))}, "can");
  const GraspSimulator sim(can, barrett);
  const std::vector<double> retracts = {0.0, 0.005, 0.01, 0.02, 0.03, 0.01};
  std::map<GraspStatus, int> seen;
  for (const std::string type : {"precision_disc", "two_finger_thumb", "wrap"}) {
    const hands::GraspType& grasp = barrett.FindGraspType(type);
    for (const Approach& a : ApproachGrid::Parse("3x4x2", false).All()) {
      SCOPED_TRACE(type + " " + std::to_string(a.theta) + " " + std::to_string(a.phi));
      const Isometry3d X = sim.PregraspPose(grasp, a);
      const std::vector<GraspOutcome> shared = sim.SimulateRetracts(grasp, X, retracts);
      ASSERT_EQ(shared.size(), retracts.size());
      for (std::size_t i = 0; i < retracts.size(); ++i) {
        const GraspOutcome one = sim.SimulateFrom(grasp, X, retracts[i]);
        ++seen[one.status];
        EXPECT_EQ(shared[i].status, one.status);
        EXPECT_EQ(shared[i].quality.epsilon_l1, one.quality.epsilon_l1);
        EXPECT_EQ(shared[i].quality.volume_l1, one.quality.volume_l1);
        EXPECT_EQ(shared[i].approach_travel, one.approach_travel);
        EXPECT_EQ(shared[i].distance_queries, one.distance_queries);
        EXPECT_TRUE(shared[i].X_OH.isApprox(one.X_OH, 0.0));
        EXPECT_EQ(shared[i].joints, one.joints);
        ASSERT_EQ(shared[i].contacts.size(), one.contacts.size());
        for (std::size_t c = 0; c < one.contacts.size(); ++c) {
          EXPECT_EQ(shared[i].contacts[c].link, one.contacts[c].link);
          EXPECT_EQ(shared[i].contacts[c].contact.p_OC, one.contacts[c].contact.p_OC);
          EXPECT_EQ(shared[i].contacts[c].contact.n_OC, one.contacts[c].contact.n_OC);
        }
      }
    }
  }
  // The table covers grasps that close, approaches from below and misses.
  EXPECT_GT(seen[GraspStatus::kUnreachable], 0);
  EXPECT_GT(seen[GraspStatus::kForceClosure] + seen[GraspStatus::kNoForceClosure], 0);
  EXPECT_THROW(sim.SimulateRetracts(barrett.FindGraspType("wrap"), Isometry3d::Identity(), {-0.01}),
               std::invalid_argument);
}

TEST_F(BarrettSimulation, ResultsAreIdenticalAcrossThreads) {
  const objects::Object can = MakeObject(
      {geometry::Cylinder(0.035, 0.20, Isometry3d(Eigen::Translation3d(0, 0, 0.10)))}, "can");
  const GraspSimulator sim(can, barrett);
  const auto approaches = ApproachGrid::Parse("5x5x3", false).All();
  std::vector<GraspOutcome> serial;
  for (const auto& a : approaches) serial.push_back(sim.Simulate("wrap", a));
  std::vector<GraspOutcome> parallel(approaches.size());
  std::vector<std::thread> threads;
  for (int t = 0; t < 3; ++t) {
    threads.emplace_back([&, t] {
      for (std::size_t i = t; i < approaches.size(); i += 3) {
        parallel[i] = sim.Simulate("wrap", approaches[i]);
      }
    });
  }
  for (auto& th : threads) th.join();
  for (std::size_t i = 0; i < approaches.size(); ++i) {
    EXPECT_EQ(serial[i].status, parallel[i].status);
    EXPECT_EQ(serial[i].quality.epsilon_l1, parallel[i].quality.epsilon_l1);
    EXPECT_EQ(serial[i].quality.volume_l1, parallel[i].quality.volume_l1);
    EXPECT_EQ(serial[i].contacts.size(), parallel[i].contacts.size());
    EXPECT_TRUE(serial[i].X_OH.isApprox(parallel[i].X_OH, 0.0));
  }
}

// GraspIt!'s autoGrasp rule: a closing link stops at any body. A finger that
// meets the table while closing stops there, the others close on the object,
// and the grasp is rated on the object contacts (not discarded).
TEST_F(BarrettSimulation, AFingerStopsOnTheTableWhileTheOthersClose) {
  const objects::Object low =
      MakeObject({geometry::Box(0.07, 0.14, 0.06, Isometry3d(Eigen::Translation3d(0, 0, 0.03)))},
                 "low", "cardboard");
  const GraspSimulator sim(low, barrett);
  const double tol = sim.options().contact_tolerance;
  int on_table = 0;
  for (const Approach& a : ApproachGrid::Parse("9x8x6", false).All()) {
    const GraspOutcome out = sim.Simulate("wrap", a);
    // Meeting the table while approaching stays table_collision (and from
    // below the table, unreachable); those never close.
    if (!out.table_contact || out.status == GraspStatus::kTableCollision ||
        out.status == GraspStatus::kUnreachable)
      continue;
    ++on_table;
    EXPECT_TRUE(out.status == GraspStatus::kForceClosure ||
                out.status == GraspStatus::kNoForceClosure)
        << StatusName(out.status);
    EXPECT_FALSE(out.contacts.empty());  // the object contacts are rated
    const double lowest = sim.HandLowestPoint(out.X_OH, out.joints);
    EXPECT_GT(lowest, 0.0);  // resting on the table, not in it
    EXPECT_LT(lowest, tol);
  }
  EXPECT_GT(on_table, 0);
}

// A flat palm on a flat face gives the corners of the contact region: the
// overlap of the palm's face (the palm disc, r 45 mm as a 16-gon, or F3's
// fixed knuckle box, both on the palm link) with the box face, so every palm
// contact lies on the boundary of the palm shape's face or on an edge of
// the box face, and a face region has at least 3 corners.
TEST_F(BarrettSimulation, APalmFlatOnAFaceGivesTheCornersOfTheOverlap) {
  const geometry::Shape box =
      geometry::Box(0.07, 0.14, 0.20, Isometry3d(Eigen::Translation3d(0, 0, 0.10)));
  const objects::Object obj = MakeObject({box}, "box", "cardboard");
  const GraspSimulator sim(obj, barrett);
  // On the boundary of a box's face: at least two coordinates at the box's
  // half size (the face's own and an edge's); of a cylinder's end face: at
  // its radius. Within the contact tolerance: a slightly tilted face's region
  // ends where the gap reaches the tolerance, near the edge.
  auto on_boundary = [](const geometry::Shape& shape, const Isometry3d& X_OF, const Vector3d& p_O) {
    const Vector3d p_S = (X_OF * shape.X_FS).inverse() * p_O;
    if (shape.kind == geometry::ShapeKind::kCylinder) {
      return std::abs(std::hypot(p_S.x(), p_S.y()) - shape.size.x()) < 1e-4;
    }
    int at_half = 0;
    for (int i = 0; i < 3; ++i) at_half += std::abs(std::abs(p_S[i]) - 0.5 * shape.size[i]) < 1e-4;
    return at_half >= 2;
  };
  int flat = 0;
  for (const Approach& a : ApproachGrid::Parse("5x8x4", false).All()) {
    const GraspOutcome out = sim.Simulate("wrap", a);
    int n_palm = 0;
    for (const auto& c : out.contacts) {
      if (c.contact.link != "palm") continue;
      ++n_palm;
      bool on_edge = on_boundary(box, Isometry3d::Identity(), c.contact.p_OC);
      for (const auto& shape : barrett.link(0).collision)
        on_edge = on_edge || on_boundary(shape, out.X_OH, c.contact.p_OC);
      EXPECT_TRUE(on_edge) << "palm contact inside its region: " << c.contact.p_OC.transpose();
    }
    flat += n_palm >= 3;
  }
  EXPECT_GT(flat, 0);
}

// Self-collision: a finger that closes onto another part of the hand stops
// there. A rod under the palm blocks F3 only; F1 and F2 curl on past it
// until they meet the hand, below their joint limit.
TEST_F(BarrettSimulation, SelfCollisionStopsAFinger) {
  const objects::Object rod =
      MakeObject({geometry::Cylinder(0.004, 0.30,
                                     Isometry3d(Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitX())) *
                                         Eigen::Translation3d(0, 0, 0))},
                 "rod");
  SimulationOptions options;
  options.table = false;
  const GraspSimulator sim(rod, barrett, options);
  Approach a;  // from above, psi = 0: the fingers close in the y-z plane
  const GraspOutcome out = sim.Simulate("wrap", a);
  ASSERT_TRUE(out.status == GraspStatus::kForceClosure ||
              out.status == GraspStatus::kNoForceClosure)
      << StatusName(out.status);
  const int f1 = 1;  // DOF order: spread, f1, f2, f3
  ASSERT_EQ(barrett.dofs()[f1].name, "f1");
  for (const auto& c : out.contacts) EXPECT_EQ(c.contact.link.rfind("f1", 0), std::string::npos);
  // Without the self-collision rule F1 would close to its limit.
  EXPECT_LT(out.dofs[f1], barrett.dofs()[f1].upper - 1e-3);
  EXPECT_GT(sim.HandObjectDistance(out.X_OH, out.joints), 0.0);
}

// The outcome of a grasp does not jump under perturbations far below the
// contact tolerance (1e-13 m, a quaternion round trip): no face is chosen by
// a tie. Where a link meets an edge or a rim, the normal is the separating
// direction (GraspIt!'s rule); before, a palm on the mug's rim flipped
// between the rim's top and side normals, and a stored grasp failed to
// reproduce from the database's copy of its pose.
TEST(GraspSimulatorBuiltins, OutcomesAreStableUnderTinyPerturbationsOfThePose) {
  const objects::Object mug = objects::LoadObject("mug", "full");
  for (const auto& [hand_name, grasp] :
       {std::pair<std::string, std::string>{"robonaut", "thumb_wrap"}, {"barrett", "wrap"}}) {
    const auto& hand = hands::BuiltinHand(hand_name);
    const GraspSimulator sim(mug, hand);
    const auto& g = hand.FindGraspType(grasp);
    for (const Approach& a : ApproachGrid::Parse("5x9x5", false).All()) {
      const Isometry3d X = sim.PregraspPose(g, a);
      const GraspOutcome out = sim.SimulateFrom(g, X, 0.0);
      if (out.status != GraspStatus::kForceClosure && out.status != GraspStatus::kNoForceClosure)
        continue;
      Isometry3d Y = X;
      Y.translation() += Vector3d(1e-13, -1e-13, 1e-13);
      Y.linear() = Eigen::Quaterniond(Eigen::Quaterniond(X.linear()).coeffs() +
                                      Eigen::Vector4d::Constant(1e-15))
                       .normalized()
                       .toRotationMatrix();
      const GraspOutcome again = sim.SimulateFrom(g, Y, 0.0);
      EXPECT_EQ(out.status, again.status)
          << hand_name << " " << a.theta << " " << a.phi << " " << a.psi;
      EXPECT_NEAR(out.quality.epsilon_l1, again.quality.epsilon_l1, 1e-6);
    }
  }
}

/// LinkContacts (the dynamic judgement's contact detector) at the final
/// link poses of `out` finds exactly its contacts, link by link and in
/// order (points and normals to 1e-12, the same friction), and no link
/// penetrates the object there; `what` names the grasp in a failure.
void ExpectLinkContactsAreTheGrasps(const GraspSimulator& sim, const hands::HandModel& hand,
                                    const GraspOutcome& out, const std::string& what) {
  const auto X_HL = hands::ForwardKinematics(hand, out.joints);
  std::vector<GraspContact> again;
  for (int l = 0; l < hand.num_links(); ++l) {
    EXPECT_GE(sim.LinkObjectDistance(l, out.X_OH * X_HL[l]), 0.0) << what;
    for (const auto& c : sim.LinkContacts(l, out.X_OH * X_HL[l], sim.options().contact_tolerance))
      again.push_back(c);
  }
  ASSERT_EQ(again.size(), out.contacts.size()) << what;
  for (std::size_t i = 0; i < again.size(); ++i) {
    EXPECT_EQ(again[i].link, out.contacts[i].link) << what;
    EXPECT_NEAR((again[i].contact.p_OC - out.contacts[i].contact.p_OC).norm(), 0.0, 1e-12) << what;
    EXPECT_NEAR((again[i].contact.n_OC - out.contacts[i].contact.n_OC).norm(), 0.0, 1e-12) << what;
    EXPECT_EQ(again[i].contact.mu, out.contacts[i].contact.mu) << what;
  }
}

// LinkContacts (the dynamic judgement's contact detector) at the final
// grasp's link poses gives exactly the final grasp's contacts, link by
// link; a bad link index or tolerance throws.
TEST(GraspSimulatorBuiltins, LinkContactsAtTheFinalPosesAreTheGraspsContacts) {
  const objects::Object box = objects::LoadObject("rice_box", "full");
  const auto& hand = hands::BuiltinHand("barrett");
  const GraspSimulator sim(box, hand);
  const auto& g = hand.FindGraspType("wrap");
  int checked = 0;
  for (const Approach& a : ApproachGrid::Parse("5x9x3", false).All()) {
    const GraspOutcome out = sim.Simulate(g, a);
    if (out.status != GraspStatus::kForceClosure && out.status != GraspStatus::kNoForceClosure)
      continue;
    ExpectLinkContactsAreTheGrasps(sim, hand, out,
                                   "wrap " + std::to_string(a.theta) + " " + std::to_string(a.phi) +
                                       " " + std::to_string(a.psi));
    ++checked;
  }
  EXPECT_GT(checked, 10);
  EXPECT_THROW(sim.LinkContacts(-1, Isometry3d::Identity(), 1e-4), std::out_of_range);
  EXPECT_THROW(sim.LinkContacts(0, Isometry3d::Identity(), 0.0), std::invalid_argument);
  EXPECT_THROW(sim.LinkObjectDistance(hand.num_links(), Isometry3d::Identity()), std::out_of_range);
}

// The same on a mesh, where the final contacts skip a link shape whose last
// closing query, less a bound on the shape's motion since, puts it beyond
// the tolerance: LinkContacts, which has no closing queries, must find the
// same contacts at the final poses (it fails when the skip drops a contact).
// Precision grasps with retracts (the fingers move after their last query)
// and a power grasp, both hands, on the YCB mug.
TEST(GraspSimulatorMesh, FinalContactsAreLinkContactsAtTheFinalPoses) {
  const objects::Object mug =
      objects::LoadObject((test::YcbDir() / "mug/025_mug_google_16k_textured.obj").string());
  struct Case {
    const char* hand;
    const char* grasp;
    const char* grid;
    bool precision;
  };
  const Case cases[] = {{"robonaut", "precision_disc", "3x5x3x3", true},
                        {"barrett", "two_finger_thumb", "3x5x3x3", true},
                        {"robonaut", "four_finger_thumb", "3x5x3", false}};
  for (const Case& c : cases) {
    const auto& hand = hands::BuiltinHand(c.hand);
    const GraspSimulator sim(mug, hand);
    const auto& g = hand.FindGraspType(c.grasp);
    int checked = 0;
    for (const Approach& a : ApproachGrid::Parse(c.grid, c.precision).All()) {
      const GraspOutcome out = sim.Simulate(g, a);
      if (out.status != GraspStatus::kForceClosure && out.status != GraspStatus::kNoForceClosure)
        continue;
      ExpectLinkContactsAreTheGrasps(sim, hand, out,
                                     std::string(c.grasp) + " " + std::to_string(a.theta) + " " +
                                         std::to_string(a.phi) + " " + std::to_string(a.psi) + " " +
                                         std::to_string(a.retract));
      ++checked;
    }
    EXPECT_GT(checked, 5) << c.hand << " " << c.grasp;
  }
}

TEST(GraspSimulatorBuiltins, EveryHandAndGraspTypeRunsOnEveryBuiltinObject) {
  for (const std::string hand_name : {"barrett", "robonaut"}) {
    const auto& hand = hands::BuiltinHand(hand_name);
    for (const auto& name : objects::BuiltinObjectNames()) {
      for (const std::string model : {"full", "primitive"}) {
        const objects::Object obj = objects::LoadObject(name, model);
        const GraspSimulator sim(obj, hand);
        for (const auto& g : hand.grasp_types()) {
          Approach a;
          a.theta = M_PI / 4;
          a.retract = g.kind == hands::GraspType::Kind::kPrecision ? 0.01 : 0.0;
          const GraspOutcome out = sim.Simulate(g, a);
          EXPECT_NE(out.status, GraspStatus::kInitialCollision)
              << hand_name << " " << name << " " << model << " " << g.name;
        }
      }
    }
  }
}

TEST(GraspSimulatorBuiltins, UnknownGraspTypeIsAnInputError) {
  const objects::Object obj = objects::LoadObject("orange", "primitive");
  const GraspSimulator sim(obj, hands::BuiltinHand("barrett"));
  EXPECT_INPUT_ERROR(sim.Simulate("no_such_grasp", Approach{}), "no_such_grasp", "barrett");
}

}  // namespace
}  // namespace graspx::planner
