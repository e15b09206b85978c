// How exact are FCL 0.7's distances, and at which configuration? The
// evidence behind graspx's use of FCL (docs/dependencies.md): FCL's
// fcl::distance at its default tolerance and at distance_tolerance = 1e-12,
// with libccd and with FCL's built-in GJK, against closed forms
// (sphere-box, sphere-cylinder, capsule-capsule) and against graspx's own
// certified GJK (its [lower_bound, distance] bracket is at most 1e-9 wide),
// on random poses of hand-link and object sized shapes.
//
// The numbers are printed (one line per pair and configuration) so that the
// documentation can quote them; the assertions pin the decisions taken on
// them:
//  - the built-in solver at 1e-12 is exact to 1e-8 m on every pair;
//  - the default configuration over-estimates curved pairs by more than
//    0.1 mm, so conservative advancement cannot use it.
// Also printed: the witness gap, the distance minus what the direction
// between the returned nearest points certifies (support planes). It is
// never smaller than the over-estimate and was what docs/planner.md once
// reported as FCL's error ("64 mm").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

#include "closed_forms.h"
#include "graspx/geometry/convex.h"

namespace graspx::geometry {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

// ---- closed forms -----------------------------------------------------------

using test::PointBoxDistance;
using test::PointCylinderDistance;

// Distance between segments p1q1 and p2q2 (Ericson, Real-Time Collision
// Detection, 5.1.9).
double SegmentSegmentDistance(const Vector3d& p1, const Vector3d& q1, const Vector3d& p2,
                              const Vector3d& q2) {
  const Vector3d d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  const double c = d1.dot(r), b = d1.dot(d2), denom = a * e - b * b;
  double s = denom > 0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
  double t = (b * s + f) / e;
  if (t < 0) {
    t = 0;
    s = std::clamp(-c / a, 0.0, 1.0);
  } else if (t > 1) {
    t = 1;
    s = std::clamp((b - c) / a, 0.0, 1.0);
  }
  return ((p1 + d1 * s) - (p2 + d2 * t)).norm();
}

// ---- shapes in both vocabularies ----------------------------------------------

struct Shape {
  std::string name;
  Convex ours;
  std::shared_ptr<fcl::CollisionGeometryd> fcl;
};

Shape Sphere(double r) { return {"sphere", Convex::Sphere(r), std::make_shared<fcl::Sphered>(r)}; }
Shape Box(const Vector3d& s) {
  return {"box", Convex::Box(s), std::make_shared<fcl::Boxd>(s.x(), s.y(), s.z())};
}
Shape Capsule(double r, double length) {
  return {"capsule", Convex::Capsule(r, length), std::make_shared<fcl::Capsuled>(r, length)};
}
Shape Cylinder(double r, double length) {
  return {"cylinder", Convex::Cylinder(r, length), std::make_shared<fcl::Cylinderd>(r, length)};
}

// A moving shape A (a hand link) against a fixed shape B (an object) at the
// origin, with the closed form where there is one.
struct Pair {
  Shape a, b;
  double (*closed_form)(const Isometry3d& X_BA) = nullptr;
};

// Hand-link sized A (Barrett finger capsule r 10.5 mm, 40 mm long; link box
// 20 x 30 x 50 mm), object sized B (the rice box, the bottle's body).
const Vector3d kRiceBox(0.06, 0.12, 0.19);
std::vector<Pair> Pairs() {
  return {
      {Sphere(0.01), Box(kRiceBox),
       [](const Isometry3d& X) {
         return PointBoxDistance(X.translation(), 0.5 * kRiceBox) - 0.01;
       }},
      {Sphere(0.01), Cylinder(0.035, 0.2),
       [](const Isometry3d& X) {
         return PointCylinderDistance(X.translation(), 0.035, 0.1) - 0.01;
       }},
      {Capsule(0.0105, 0.04), Capsule(0.012, 0.05),
       [](const Isometry3d& X) {
         return SegmentSegmentDistance(X * Vector3d(0, 0, -0.02), X * Vector3d(0, 0, 0.02),
                                       Vector3d(0, 0, -0.025), Vector3d(0, 0, 0.025)) -
                0.0105 - 0.012;
       }},
      {Capsule(0.0105, 0.04), Box(kRiceBox)},
      {Box(Vector3d(0.02, 0.03, 0.05)), Cylinder(0.035, 0.2)},
      {Capsule(0.0105, 0.04), Cylinder(0.035, 0.2)},
      {Box(Vector3d(0.02, 0.03, 0.05)), Box(kRiceBox)},
  };
}

Isometry3d RandomPose(std::mt19937& rng, double radius) {
  std::uniform_real_distribution<double> u(-1, 1);
  Isometry3d X = Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(3 * u(rng), Vector3d(u(rng), u(rng), u(rng)).normalized())
                   .toRotationMatrix();
  X.translation() = radius * Vector3d(u(rng), u(rng), u(rng));
  return X;
}

// ---- one FCL configuration --------------------------------------------------------

struct Config {
  std::string name;
  fcl::GJKSolverType solver;
  double tolerance;  // DistanceRequest::distance_tolerance
};

const std::vector<Config>& Configs() {
  static const std::vector<Config> configs = {
      {"libccd, default tolerance 1e-6", fcl::GST_LIBCCD, 1e-6},
      {"built-in, default tolerance 1e-6", fcl::GST_INDEP, 1e-6},
      {"libccd, tolerance 1e-12", fcl::GST_LIBCCD, 1e-12},
      {"built-in, tolerance 1e-12", fcl::GST_INDEP, 1e-12},
  };
  return configs;
}

struct FclAnswer {
  double distance;
  Vector3d p_a, p_b;  // nearest points, world (= B) frame
};

FclAnswer FclDistance(const Pair& pair, const Isometry3d& X_BA, const Config& config) {
  fcl::CollisionObjectd a(pair.a.fcl, X_BA);
  fcl::CollisionObjectd b(pair.b.fcl, Isometry3d::Identity());
  fcl::DistanceRequestd request(true);
  request.gjk_solver_type = config.solver;
  request.distance_tolerance = config.tolerance;
  fcl::DistanceResultd result;
  fcl::distance(&a, &b, request, result);
  return {result.min_distance, result.nearest_points[0], result.nearest_points[1]};
}

// Support point of a placed shape (margin included) in world direction d.
Vector3d Support(const Convex& shape, const Isometry3d& X, const Vector3d& d) {
  return X * shape.CoreSupport(X.linear().transpose() * d) + shape.margin * d.normalized();
}

// The separation that the direction from p_a to p_b certifies: the gap
// between the two shapes' support planes orthogonal to it. A lower bound of
// the true distance for any direction; equal to it at the exact witnesses.
double CertifiedAlong(const Pair& pair, const Isometry3d& X_BA, const FclAnswer& f) {
  const Vector3d v = f.p_b - f.p_a;
  if (v.norm() < 1e-12) return 0.0;
  const Vector3d u = v.normalized();
  return u.dot(Support(pair.b.ours, Isometry3d::Identity(), -u)) -
         u.dot(Support(pair.a.ours, X_BA, u));
}

struct Stats {
  int samples = 0;
  double max_abs_error = 0;    // |fcl - reference|
  double max_over = 0;         // max(fcl - reference, 0): over-estimates
  double max_witness_gap = 0;  // fcl distance - what its witness direction certifies
};

// The reference distance: the closed form where there is one, else the
// middle of our certified GJK bracket (checked against the closed form too).
struct Reference {
  double distance;
  bool ok;
};

Reference ReferenceDistance(const Pair& pair, const Isometry3d& X_BA) {
  const Distance d = ConvexDistance({&pair.a.ours, X_BA}, {&pair.b.ours, Isometry3d::Identity()});
  if (d.intersecting || d.distance - d.lower_bound > 1e-9) return {0, false};
  const double ours = 0.5 * (d.distance + d.lower_bound);
  if (pair.closed_form == nullptr) return {ours, true};
  const double exact = pair.closed_form(X_BA);
  EXPECT_NEAR(ours, exact, 1e-9) << pair.a.name << "-" << pair.b.name;
  return {exact, true};
}

// Random poses of A per pair, within 0.25 m of B's centre along each axis
// (about 0.8 s for all pairs and configurations).
constexpr int kSamples = 10000;

class FclAccuracy : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    std::mt19937 rng(10);
    const auto pairs = Pairs();
    for (const Pair& pair : pairs) {
      std::vector<Stats> per_config(Configs().size());
      for (int i = 0; i < kSamples; ++i) {
        const Isometry3d X_BA = RandomPose(rng, 0.25);
        const Reference ref = ReferenceDistance(pair, X_BA);
        if (!ref.ok || ref.distance < 1e-4) continue;  // separated pairs only
        for (std::size_t c = 0; c < Configs().size(); ++c) {
          const FclAnswer f = FclDistance(pair, X_BA, Configs()[c]);
          Stats& s = per_config[c];
          ++s.samples;
          const double error = f.distance - ref.distance;
          s.max_abs_error = std::max(s.max_abs_error, std::abs(error));
          s.max_over = std::max(s.max_over, error);
          s.max_witness_gap =
              std::max(s.max_witness_gap, f.distance - CertifiedAlong(pair, X_BA, f));
        }
      }
      for (std::size_t c = 0; c < Configs().size(); ++c) {
        const Stats& s = per_config[c];
        std::printf(
            "FCL %-34s %-16s n %4d  max |error| %9.3g m  max over-estimate %9.3g m  "
            "witness gap %9.3g m\n",
            Configs()[c].name.c_str(), (pair.a.name + "-" + pair.b.name).c_str(), s.samples,
            s.max_abs_error, s.max_over, s.max_witness_gap);
      }
      results_.push_back({pair.a.name + "-" + pair.b.name, per_config});
    }
  }
  struct PairResult {
    std::string name;
    std::vector<Stats> per_config;
  };
  static std::vector<PairResult> results_;
};
std::vector<FclAccuracy::PairResult> FclAccuracy::results_;

constexpr int kLibccdDefault = 0, kIndepDefault = 1, kLibccdExact = 2, kIndepExact = 3;

bool Curved(const std::string& pair) { return pair != "box-box"; }
bool ClosedFormInFcl(const std::string& pair) {
  return pair.rfind("sphere-", 0) == 0 || pair == "capsule-capsule";
}

TEST_F(FclAccuracy, EnoughSeparatedSamplesOfEveryPair) {
  ASSERT_EQ(results_.size(), Pairs().size());
  for (const auto& r : results_) EXPECT_GT(r.per_config[0].samples, kSamples * 9 / 10) << r.name;
}

TEST_F(FclAccuracy, SpheresAndCapsulePairsAreExactInEveryConfiguration) {
  // FCL answers these with closed forms of its own, not with GJK.
  for (const auto& r : results_) {
    if (!ClosedFormInFcl(r.name)) continue;
    for (const Stats& s : r.per_config) EXPECT_LE(s.max_abs_error, 1e-12) << r.name;
  }
}

TEST_F(FclAccuracy, BuiltInSolverAtTolerance1e12IsExactOnCurvedPairs) {
  for (const auto& r : results_) {
    if (!Curved(r.name)) continue;
    EXPECT_LE(r.per_config[kIndepExact].max_abs_error, 1e-8) << r.name;
    EXPECT_LE(r.per_config[kIndepExact].max_witness_gap, 1e-8) << r.name;
  }
}

TEST_F(FclAccuracy, NoConfigurationIsExactOnEveryPair) {
  // The built-in solver is off by a fraction of a millimetre on two boxes
  // whatever the tolerance; libccd at 1e-12 is exact there but not on
  // capsule-cylinder. So FCL distances need the pair-dependent configuration
  // and still come without a certified bound.
  const auto& box_box = results_.back();
  ASSERT_EQ(box_box.name, "box-box");
  EXPECT_GT(box_box.per_config[kIndepExact].max_abs_error, 1e-5);
  EXPECT_LE(box_box.per_config[kLibccdExact].max_abs_error, 1e-12);
  double libccd_curved = 0;
  for (const auto& r : results_) {
    if (Curved(r.name))
      libccd_curved = std::max(libccd_curved, r.per_config[kLibccdExact].max_abs_error);
  }
  EXPECT_GT(libccd_curved, 1e-8);
}

TEST_F(FclAccuracy, DefaultToleranceOverEstimatesCurvedPairs) {
  // Worst over-estimate at the default tolerance among the pairs that FCL
  // runs GJK on: more than a millimetre with libccd (FCL's default solver)
  // and more than 0.1 mm with the built-in one, far above the 0.1 mm contact
  // tolerance of conservative advancement.
  double libccd = 0, indep = 0;
  for (const auto& r : results_) {
    if (ClosedFormInFcl(r.name) || !Curved(r.name)) continue;
    libccd = std::max(libccd, r.per_config[kLibccdDefault].max_over);
    indep = std::max(indep, r.per_config[kIndepDefault].max_over);
  }
  EXPECT_GT(libccd, 1e-3);
  EXPECT_GT(indep, 1e-4);
}

}  // namespace
}  // namespace graspx::geometry
