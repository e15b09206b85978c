// Contact regions: surface features and their clipping, against closed forms
// and a brute-force sampling of the surfaces.
#include "graspx/geometry/contact_region.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace graspx::geometry {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector2d;
using Eigen::Vector3d;
using Kind = SurfaceFeature::Kind;

constexpr double kGap = 1e-4;   // contact tolerance (m)
constexpr double kSurf = 1e-6;  // how far a witness may be from the surface (m)
constexpr double kRest = 5e-5;  // the gap at which motion stopped (m)

Isometry3d Translation(double x, double y, double z) {
  Isometry3d X = Isometry3d::Identity();
  X.translation() = Vector3d(x, y, z);
  return X;
}

/// The region between a link shape resting `kRest` above the top face of a
/// 0.2 x 0.2 x 0.1 box centred at the origin (top at z = 0.05), touching at
/// the link's lowest point.
std::vector<Vector3d> RegionOnBoxTop(const Shape& link, const Vector3d& p_link) {
  const Shape table_box = Box(0.2, 0.2, 0.1);
  const Vector3d p_obj(p_link.x(), p_link.y(), 0.05);
  const SurfaceFeature a = FeatureAt(link, p_link, -Vector3d::UnitZ(), kSurf);
  const SurfaceFeature b = FeatureAt(table_box, p_obj, Vector3d::UnitZ(), kSurf);
  EXPECT_EQ(b.kind, Kind::kPolygon);
  return ContactRegion(a, b, p_obj, Vector3d::UnitZ(), kGap);
}

bool Contains(const std::vector<Vector3d>& pts, const Vector3d& p, double tol = 1e-9) {
  return std::any_of(pts.begin(), pts.end(),
                     [&](const Vector3d& q) { return (q - p).norm() < tol; });
}

TEST(ContactRegionTest, FlatFaceOnAFaceGivesTheFourCorners) {
  const double z = 0.05 + kRest + 0.01;  // box centre: its bottom face rests kRest above
  const Shape link = Box(0.08, 0.06, 0.02, Translation(0.01, -0.02, z));
  const auto region = RegionOnBoxTop(link, Vector3d(0.01, -0.02, z - 0.01));
  ASSERT_EQ(region.size(), 4u);
  for (double x : {-0.03, 0.05}) {
    for (double y : {-0.05, 0.01}) EXPECT_TRUE(Contains(region, Vector3d(x, y, 0.05)));
  }
}

TEST(ContactRegionTest, OverhangingFaceGivesTheOverlapWithItsEdgeCrossings) {
  // The link's face reaches over the box's +x edge (x = 0.1) and its corner.
  const double z = 0.05 + kRest + 0.01;
  const Shape link = Box(0.08, 0.06, 0.02, Translation(0.09, 0.09, z));
  const auto region = RegionOnBoxTop(link, Vector3d(0.09, 0.09, z - 0.01));
  // Overlap: x in [0.05, 0.1], y in [0.06, 0.1].
  ASSERT_EQ(region.size(), 4u);
  for (double x : {0.05, 0.1}) {
    for (double y : {0.06, 0.1}) EXPECT_TRUE(Contains(region, Vector3d(x, y, 0.05)));
  }
}

TEST(ContactRegionTest, SlightlyTiltedFaceGivesTheStripWithinTheGap) {
  // Tilted by 1 degree about y: the face's -x edge is lowest, and the gap
  // grows as tan(1 deg) along +x; the strip within kGap - kRest is
  // (kGap - kRest) / tan(1 deg) wide.
  const double tilt = std::numbers::pi / 180.0;
  Isometry3d X = Translation(0.0, 0.0, 0.0);
  X.linear() = Eigen::AngleAxisd(-tilt, Vector3d::UnitY()).toRotationMatrix();
  const Vector3d low_edge_S(-0.04, 0.0, -0.01);
  X.translation() = Vector3d(0.0, 0.0, 0.05 + kRest) - X.linear() * low_edge_S;
  const Shape link = Box(0.08, 0.06, 0.02, X);
  const Vector3d p_link = X * low_edge_S;
  const auto region = RegionOnBoxTop(link, p_link);
  ASSERT_GE(region.size(), 4u);
  double x_min = 1, x_max = -1;
  for (const auto& p : region) {
    x_min = std::min(x_min, p.x());
    x_max = std::max(x_max, p.x());
    EXPECT_NEAR(p.z(), 0.05, 1e-12);
  }
  EXPECT_NEAR(x_max - x_min, (kGap - kRest) / std::tan(tilt), 1e-6);
}

TEST(ContactRegionTest, CapsuleLyingOnAFaceGivesItsTwoEnds) {
  Isometry3d X = Translation(0.02, 0.0, 0.05 + kRest + 0.01);
  X.linear() = Eigen::AngleAxisd(std::numbers::pi / 2, Vector3d::UnitY()).toRotationMatrix();
  const Shape capsule = Capsule(0.01, 0.06, X);  // axis along x, from x = -0.01 to 0.05
  const auto region = RegionOnBoxTop(capsule, Vector3d(0.02, 0.0, 0.05 + kRest));
  ASSERT_EQ(region.size(), 2u);
  EXPECT_TRUE(Contains(region, Vector3d(-0.01, 0.0, 0.05), 1e-9));
  EXPECT_TRUE(Contains(region, Vector3d(0.05, 0.0, 0.05), 1e-9));
}

TEST(ContactRegionTest, CurvedOrCrossingContactsStayOnePoint) {
  // A sphere on a face.
  const Shape sphere = Sphere(0.01, Translation(0.0, 0.0, 0.06 + kRest));
  auto region = RegionOnBoxTop(sphere, Vector3d(0.0, 0.0, 0.05 + kRest));
  ASSERT_EQ(region.size(), 1u);
  EXPECT_TRUE(Contains(region, Vector3d(0, 0, 0.05)));
  // A capsule tilted by 20 degrees touches with one end only.
  Isometry3d X = Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(std::numbers::pi / 2 - 0.35, Vector3d::UnitY()).toRotationMatrix();
  const Vector3d end_S(0, 0, -0.03);
  X.translation() = Vector3d(0, 0, 0.05 + kRest + 0.01) - X.linear() * end_S;
  region = RegionOnBoxTop(Capsule(0.01, 0.06, X), X * end_S - Vector3d(0, 0, 0.01));
  EXPECT_EQ(region.size(), 1u);
  // A capsule crossing a box edge at right angles: the features are a
  // segment (the capsule) and the box edge, which cross.
  const Shape box = Box(0.2, 0.2, 0.1);
  Isometry3d Xc =
      Translation(0.1 + 0.01 * std::sqrt(0.5) + kRest, 0.0, 0.05 + 0.01 * std::sqrt(0.5));
  Xc.linear() = Eigen::AngleAxisd(std::numbers::pi / 2, Vector3d::UnitY()).toRotationMatrix();
  const Vector3d n = Vector3d(1, 0, 1).normalized();
  const SurfaceFeature a =
      FeatureAt(Capsule(0.01, 0.06, Xc), Xc.translation() - 0.01 * n, -n, kSurf);
  const SurfaceFeature b = FeatureAt(box, Vector3d(0.1, 0.0, 0.05), n, kSurf);
  EXPECT_EQ(b.kind, Kind::kSegment);
  EXPECT_EQ(ContactRegion(a, b, Vector3d(0.1, 0, 0.05), n, kGap).size(), 1u);
}

TEST(ContactRegionTest, PalmDiscOnAFaceAndOnAMugRim) {
  // A Barrett-like palm: a cylinder of radius 45 mm whose cap rests on the box.
  const double r = 0.045;
  const Shape palm = Cylinder(r, 0.08, Translation(0.0, 0.0, 0.05 + kRest + 0.04));
  auto region = RegionOnBoxTop(palm, Vector3d(0.0, 0.0, 0.05 + kRest));
  ASSERT_EQ(region.size(), static_cast<std::size_t>(kCapSegments));
  for (const auto& p : region) EXPECT_NEAR(std::hypot(p.x(), p.y()), r, 1e-12);
  // The same palm on the rim of a tube (a mug's wall, r 40 / 34 mm): the
  // hull of the annulus under the palm is the outer disc.
  const Shape tube = Tube(0.04, 0.034, 0.075, Translation(0, 0, 0.0375));
  const Vector3d p_rim(0.037, 0.0, 0.075);
  const Shape palm2 = Cylinder(r, 0.08, Translation(0.0, 0.0, 0.075 + kRest + 0.04));
  const SurfaceFeature a =
      FeatureAt(palm2, p_rim + Vector3d(0, 0, kRest), -Vector3d::UnitZ(), kSurf);
  const SurfaceFeature b = FeatureAt(tube, p_rim, Vector3d::UnitZ(), kSurf);
  ASSERT_EQ(b.kind, Kind::kPolygon);
  region = ContactRegion(a, b, p_rim, Vector3d::UnitZ(), kGap);
  ASSERT_EQ(region.size(), static_cast<std::size_t>(kCapSegments));
  for (const auto& p : region) {
    EXPECT_NEAR(std::hypot(p.x(), p.y()), 0.04, 1e-12);
    EXPECT_NEAR(p.z(), 0.075, 1e-12);
  }
}

TEST(ContactRegionTest, ParallelCapsuleOnACylinderSideGivesTheOverlap) {
  // A finger capsule (axis z, from z = 0.02 to 0.08) against a bottle's side
  // (cylinder r 32.5 mm, z from 0 to 0.15), axes parallel.
  const Shape bottle = Cylinder(0.0325, 0.15, Translation(0, 0, 0.075));
  const Shape finger = Capsule(0.01, 0.06, Translation(0.0325 + kRest + 0.01, 0.0, 0.05));
  const SurfaceFeature a =
      FeatureAt(finger, Vector3d(0.0325 + kRest, 0, 0.05), -Vector3d::UnitX(), kSurf);
  const SurfaceFeature b = FeatureAt(bottle, Vector3d(0.0325, 0, 0.05), Vector3d::UnitX(), kSurf);
  ASSERT_EQ(a.kind, Kind::kSegment);
  ASSERT_EQ(b.kind, Kind::kSegment);
  const auto region = ContactRegion(a, b, Vector3d(0.0325, 0, 0.05), Vector3d::UnitX(), kGap);
  ASSERT_EQ(region.size(), 2u);
  EXPECT_TRUE(Contains(region, Vector3d(0.0325, 0, 0.02)));
  EXPECT_TRUE(Contains(region, Vector3d(0.0325, 0, 0.08)));
}

/// Area of the convex hull of 2-D points (gift wrapping).
double HullArea(std::vector<Vector2d> pts) {
  if (pts.size() < 3) return 0.0;
  std::sort(pts.begin(), pts.end(), [](const Vector2d& a, const Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  auto cross = [](const Vector2d& o, const Vector2d& a, const Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Vector2d> h(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], pts[i - 1]) <= 0) --k;
    h[k++] = pts[i - 1];
  }
  h.resize(k - 1);
  double area = 0;
  for (std::size_t i = 0; i < h.size(); ++i) {
    const auto& a = h[i];
    const auto& b = h[(i + 1) % h.size()];
    area += a.x() * b.y() - a.y() * b.x();
  }
  return 0.5 * std::abs(area);
}

TEST(ContactRegionTest, MatchesBruteForceSamplingOfTheFaces) {
  // Random boxes resting on the big box's top face, tilted by up to 1.5
  // degrees and shifted over its edges: the region must hold exactly the
  // sampled points of the link's bottom face that lie over the object's face
  // within the gap tolerance.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  int checked = 0, overhanging = 0;
  for (int trial = 0; trial < 60; ++trial) {
    SCOPED_TRACE(trial);
    const Vector3d size(0.04 + 0.03 * std::abs(u(rng)), 0.03 + 0.03 * std::abs(u(rng)), 0.02);
    Isometry3d X = Isometry3d::Identity();
    const double tilt = 0.026 * std::abs(u(rng));
    X.linear() = (Eigen::AngleAxisd(3.0 * u(rng), Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(tilt, Vector3d(u(rng), u(rng), 0).normalized()))
                     .toRotationMatrix();
    // Lowest bottom corner of the link at kRest above z = 0.05.
    double lowest = 1;
    Vector3d low_S = Vector3d::Zero();
    for (int i = 0; i < 4; ++i) {
      const Vector3d c_S(((i & 1) ? 0.5 : -0.5) * size.x(), ((i & 2) ? 0.5 : -0.5) * size.y(),
                         -0.5 * size.z());
      if ((X.linear() * c_S).z() < lowest) lowest = (X.linear() * c_S).z(), low_S = c_S;
    }
    const Vector2d shift(0.09 * u(rng), 0.09 * u(rng));
    X.translation() = Vector3d(shift.x(), shift.y(), 0.05 + kRest - lowest);
    const Shape link = Box(size.x(), size.y(), size.z(), X);
    const Vector3d p_link = X * low_S;
    if (std::abs(p_link.x()) > 0.1 || std::abs(p_link.y()) > 0.1)
      continue;  // not touching the face
    const auto region = RegionOnBoxTop(link, p_link);
    // Brute force: sample the bottom face.
    std::vector<Vector2d> inside;
    const int n = 120;
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; j <= n; ++j) {
        const Vector3d s_S((i / double(n) - 0.5) * size.x(), (j / double(n) - 0.5) * size.y(),
                           -0.5 * size.z());
        const Vector3d s = X * s_S;
        if (std::abs(s.x()) <= 0.1 && std::abs(s.y()) <= 0.1 && s.z() - 0.05 <= kGap)
          inside.emplace_back(s.x(), s.y());
      }
    }
    std::vector<Vector2d> got;
    for (const auto& p : region) {
      EXPECT_NEAR(p.z(), 0.05, 1e-12);  // on the object's face
      EXPECT_LE(std::abs(p.x()), 0.1 + 1e-12);
      EXPECT_LE(std::abs(p.y()), 0.1 + 1e-12);
      // The link's face lies within the gap above every region point.
      const Vector3d q_S = X.inverse() * p;
      const Vector3d on_face = X * Vector3d(q_S.x(), q_S.y(), -0.5 * size.z());
      EXPECT_LE(on_face.z() - 0.05, kGap + 1e-9);
      got.emplace_back(p.x(), p.y());
    }
    const double area = HullArea(got), brute = HullArea(inside);
    const double cell = size.x() * size.y() / (n * n);
    EXPECT_NEAR(area, brute, 0.03 * brute + 8 * cell * n);
    ++checked;
    if (inside.size() < static_cast<std::size_t>((n + 1) * (n + 1)) / 2) ++overhanging;
  }
  EXPECT_GT(checked, 40);
  EXPECT_GT(overhanging, 10);  // partial regions (edge crossings, gap strips) were exercised
}

}  // namespace
}  // namespace graspx::geometry
