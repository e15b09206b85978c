// Tests of tactile sensing on synthetic contacts.
#include "graspx/dynamics/tactile.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace graspx::dynamics {
namespace {

hands::TactileSensor Pad() {
  hands::TactileSensor s;
  s.name = "pad";
  s.X_LS.translation() = Eigen::Vector3d(0, 0.03, 0.01);  // z_S = z_L
  s.size = Eigen::Vector2d(0.02, 0.04);
  return s;
}

TEST(Tactile, OnPadByPatchRimDepthAndAlignment) {
  const auto s = Pad();
  const PadRegion region;  // rim 1 cm, depth 12 mm, alignment 0.3
  struct Case {
    Eigen::Vector3d p_S, n_S;
    bool on;
  };
  const double c = std::cos(1.4);  // 0.17 < 0.3
  const std::vector<Case> cases = {
      {{0, 0, 0}, {0, 0, 1}, true},               // centre
      {{0.019, 0.029, 0}, {0, 0, -1}, true},      // within the rim, either sense
      {{0.021, 0, 0}, {0, 0, 1}, false},          // past the rim along x
      {{0, 0.031, 0}, {0, 0, 1}, false},          // past the rim along y
      {{0, 0, -0.013}, {0, 0, 1}, false},         // too deep below the patch
      {{0, 0, 0}, {std::sin(1.4), 0, c}, false},  // grazing normal
  };
  for (const Case& k : cases) EXPECT_EQ(OnPad(s, k.p_S, k.n_S, region), k.on) << k.p_S.transpose();
  EXPECT_FALSE(OnPad(s, {0.011, 0, 0}, {0, 0, 1}, PadRegion{0.0}));
}

TEST(Tactile, PadForceSumsTheNormalComponentOfItsLinksContacts) {
  const auto s = Pad();
  Eigen::Isometry3d X_WL = Eigen::Isometry3d::Identity();
  X_WL.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  X_WL.translation() = Eigen::Vector3d(0.1, -0.2, 0.3);
  const Eigen::Isometry3d X_WS = X_WL * s.X_LS;
  const Eigen::Vector3d z_W = X_WS.linear().col(2);
  const Eigen::Vector3d x_W = X_WS.linear().col(0);
  const double a = 0.5;  // tilt of the second contact's normal
  const Eigen::Vector3d n2 = std::cos(a) * z_W + std::sin(a) * x_W;
  const std::vector<HandContact> contacts = {
      {3, X_WS * Eigen::Vector3d(0.005, 0, 0), z_W, 2.0},
      {3, X_WS * Eigen::Vector3d(-0.005, 0.01, 0), n2, 1.0},
      {4, X_WS * Eigen::Vector3d(0, 0, 0), z_W, 7.0},     // another link
      {3, X_WS * Eigen::Vector3d(0.05, 0, 0), z_W, 9.0},  // off the pad
  };
  EXPECT_NEAR(PadForce(s, 3, X_WL, contacts), 2.0 + std::cos(a), 1e-12);
  // The centre of pressure weights the two sensed contacts by their force.
  const Eigen::Vector3d cop = PadPressureCentre(s, 3, X_WL, contacts);
  const Eigen::Vector3d expect =
      (2.0 * contacts[0].p_W + std::cos(a) * contacts[1].p_W) / (2.0 + std::cos(a));
  EXPECT_LT((cop - expect).norm(), 1e-12);
  // Nothing sensed: the pad centre.
  EXPECT_LT((PadPressureCentre(s, 5, X_WL, contacts) - X_WS.translation()).norm(), 1e-12);
}

TEST(Tactile, SensedContactsArePadContactsPlusTheFingersOtherLinks) {
  const auto s = Pad();
  const Eigen::Isometry3d X_WL = Eigen::Isometry3d::Identity();  // pad link 3
  const Eigen::Vector3d z_W = s.X_LS.linear().col(2);
  const Eigen::Vector3d tilted = Eigen::Vector3d(0.6, 0, 0.8);  // |n . z_S| = 0.8
  const std::vector<HandContact> contacts = {
      {3, s.X_LS * Eigen::Vector3d(0, 0, 0), tilted, 2.0},  // on the pad: 1.6 N
      {3, s.X_LS * Eigen::Vector3d(0.05, 0, 0), z_W, 3.0},  // pad link, off the pad
      {2, Eigen::Vector3d(0, 0, 0.2), z_W, 4.0},            // the finger's proximal link
      {7, Eigen::Vector3d(0, 0, 0.3), z_W, 5.0},            // another finger
  };
  struct Case {
    std::vector<int> links;
    double force;
  };
  for (const Case& k : std::vector<Case>{{{}, 1.6}, {{3, 2}, 1.6 + 3.0 + 4.0}, {{2}, 1.6 + 4.0}}) {
    double sum = 0.0;
    for (const HandContact& c : SensedContacts(s, 3, X_WL, k.links, contacts))
      sum += c.normal_force;
    EXPECT_NEAR(sum, k.force, 1e-12) << k.links.size();
  }
  // A pad contact carries the pad's normal (what the pad measures along).
  const auto on_pad = SensedContacts(s, 3, X_WL, {}, contacts);
  ASSERT_EQ(on_pad.size(), 1u);
  EXPECT_LT((on_pad[0].n_W - z_W).norm(), 1e-12);
  // The pad only: PadForce.
  EXPECT_NEAR(PadForce(s, 3, X_WL, contacts), 1.6, 1e-12);
}

TEST(Tactile, PadAtFindsTheFirstPadHoldingAPoint) {
  hands::Link link;
  link.sensors = {Pad(), Pad()};
  link.sensors[1].X_LS.translation() = Eigen::Vector3d(0, -0.03, 0.01);
  EXPECT_EQ(PadAt(link, {0, 0.03, 0.01}, PadRegion{0.0}), 0);
  EXPECT_EQ(PadAt(link, {0, -0.04, 0.012}, PadRegion{0.0}), 1);
  EXPECT_EQ(PadAt(link, {0, 0, 0.01}, PadRegion{0.0}), -1);
}

TEST(Tactile, LowPassFilterIsFirstOrder) {
  LowPassFilter f(0.01);
  const double dt = 1e-3;
  double y = 0.0;
  for (int k = 1; k <= 100; ++k) {
    y += dt / (0.01 + dt) * (1.0 - y);
    EXPECT_NEAR(f.Update(1.0, dt), y, 1e-15);
  }
  // After ten time constants the step response is within 1e-4 of 1.
  EXPECT_NEAR(f.value(), 1.0, 1e-4);
  LowPassFilter none(0.0);
  EXPECT_DOUBLE_EQ(none.Update(3.5, dt), 3.5);
  EXPECT_THROW(LowPassFilter(-1.0), std::invalid_argument);
}

}  // namespace
}  // namespace graspx::dynamics
