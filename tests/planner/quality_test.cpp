// Wrench-space quality: closed forms, fast EPA vs the qhull reference, degenerate
// and invalid input, thread safety.
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/QR>

#include "graspx/planner/quality.h"

namespace graspx::planner {
namespace {

double Scale(const std::vector<Vector6d>& w) {
  double s = 0.0;
  for (const auto& x : w) s = std::max(s, x.norm());
  return s;
}

// |fast - ref| <= 1e-9 eps + 1e-15 s  (quality.md accuracy), with a tiny slack
// for the reference's own rounding.
void ExpectAgree(const std::vector<Vector6d>& w, const char* what) {
  const QhullResult ref = QhullMetrics(w, false);
  const EpsilonFastResult fast = EpsilonL1Fast(w);
  const double s = Scale(w);
  EXPECT_EQ(fast.force_closure, ref.force_closure)
      << what << " ref eps " << ref.epsilon_l1 << " fast eps " << fast.epsilon_l1;
  EXPECT_NEAR(fast.epsilon_l1, ref.epsilon_l1, 1e-9 * ref.epsilon_l1 + 1e-15 * s)
      << what << " n=" << w.size();
  if (fast.force_closure) {
    EXPECT_LE(fast.epsilon_l1, fast.upper_bound);
  }
}

TEST(ContactWrenches, PinnedTangentBasisAndTorque) {
  Contact c;
  c.p_OC = Eigen::Vector3d(0.1, 0.2, -0.3);
  c.n_OC = Eigen::Vector3d(0, 0, 2.0);  // normalised on input
  c.mu = 0.5;
  WrenchSpaceParams params;
  params.cone_edges = 4;
  params.p_OCenter = Eigen::Vector3d(0.1, 0.0, 0.0);
  params.torque_scale = 0.5;
  const auto w = ContactWrenches({c}, params);
  ASSERT_EQ(w.size(), 4u);
  // n = z: |n.x| = |n.y| = 0, first on ties is x -> t1 = x, t2 = z x x = y.
  const Eigen::Vector3d f_expected[4] = {{0.5, 0, 1}, {0, 0.5, 1}, {-0.5, 0, 1}, {0, -0.5, 1}};
  const Eigen::Vector3d r(0.0, 0.2, -0.3);
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR((w[k].head<3>() - f_expected[k]).norm(), 0.0, 1e-15) << k;
    EXPECT_NEAR((w[k].tail<3>() - r.cross(f_expected[k]) / 0.5).norm(), 0.0, 1e-15) << k;
  }
  // Normal along (1, 0.2, 0.1): the smallest |n.e| is z.
  c.n_OC = Eigen::Vector3d(1, 0.2, 0.1);
  const auto w2 = ContactWrenches({c}, params);
  const Eigen::Vector3d n = c.n_OC.normalized();
  const Eigen::Vector3d t1 =
      (Eigen::Vector3d::UnitZ() - n.z() * n).normalized();  // independent derivation
  EXPECT_NEAR((w2[0].head<3>() - (n + 0.5 * t1)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((w2[1].head<3>() - (n + 0.5 * n.cross(t1))).norm(), 0.0, 1e-15);
  for (const auto& x : w2) EXPECT_NEAR(x.head<3>().dot(n), 1.0, 1e-15);  // unit normal force
}

TEST(ContactWrenches, InvalidInputNamesTheField) {
  WrenchSpaceParams params;
  auto message = [&](std::vector<Contact> cs, WrenchSpaceParams p) -> std::string {
    try {
      ContactWrenches(cs, p);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "no throw";
  };
  Contact ok;
  Contact bad = ok;
  bad.n_OC = Eigen::Vector3d::Zero();
  EXPECT_NE(message({ok, bad}, params).find("contacts[1].normal"), std::string::npos);
  bad = ok;
  bad.p_OC.x() = NAN;
  EXPECT_NE(message({bad}, params).find("contacts[0].position"), std::string::npos);
  bad = ok;
  bad.p_OC.x() = 1e300;  // its torques would overflow
  EXPECT_NE(message({ok, bad}, params).find("contacts[1].position"), std::string::npos);
  bad.p_OC.x() = 9.9e3;  // within 10 km of the center
  EXPECT_EQ(message({ok, bad}, params), "no throw");
  bad = ok;
  bad.mu = -0.1;
  EXPECT_NE(message({ok, ok, bad}, params).find("contacts[2].mu"), std::string::npos);
  WrenchSpaceParams p2;
  p2.cone_edges = 2;
  EXPECT_NE(message({ok}, p2).find("cone_edges"), std::string::npos);
  p2 = params;
  p2.torque_scale = 0.0;
  EXPECT_NE(message({ok}, p2).find("torque_scale"), std::string::npos);
  std::vector<Vector6d> w(8, Vector6d::Ones());
  w[3][2] = INFINITY;
  EXPECT_THROW(EvaluateQuality(w), std::invalid_argument);
  EXPECT_THROW(EpsilonL1Fast(w), std::invalid_argument);
  EXPECT_THROW(QhullMetrics(w), std::invalid_argument);
}

// Cross-polytope conv{+-a e_i}: facets sum s_i x_i = a, distance a / sqrt(6);
// volume 2^6 a^6 / 6!.
TEST(Quality, CrossPolytopeClosedForm) {
  for (double a : {1.0, 0.37, 250.0}) {
    std::vector<Vector6d> w;
    for (int i = 0; i < 6; ++i) {
      for (double sgn : {1.0, -1.0}) w.push_back(sgn * a * Vector6d::Unit(i));
    }
    const double eps = a / std::sqrt(6.0);
    const double vol = 64.0 * std::pow(a, 6) / 720.0;
    for (Method m : {Method::kFast, Method::kQhull}) {
      const QualityResult r = EvaluateQuality(w, Metrics::kBoth, m);
      EXPECT_TRUE(r.force_closure);
      EXPECT_NEAR(r.epsilon_l1, eps, 1e-12 * eps);
      EXPECT_NEAR(r.volume_l1, vol, 1e-10 * vol);
    }
  }
}

// Hypercube {-a, a}^6 (64 vertices, 6 coplanar... 32 per facet): eps = a,
// volume (2a)^6. Highly degenerate for the EPA.
TEST(Quality, HypercubeClosedForm) {
  const double a = 0.8;
  std::vector<Vector6d> w;
  for (int mask = 0; mask < 64; ++mask) {
    Vector6d x;
    for (int i = 0; i < 6; ++i) x[i] = (mask >> i & 1) ? a : -a;
    w.push_back(x);
  }
  for (Method m : {Method::kFast, Method::kQhull}) {
    const QualityResult r = EvaluateQuality(w, Metrics::kBoth, m);
    EXPECT_TRUE(r.force_closure);
    EXPECT_NEAR(r.epsilon_l1, a, 1e-12);
    EXPECT_NEAR(r.volume_l1, std::pow(2 * a, 6), 1e-9);
    EXPECT_FALSE(r.fallback);
  }
}

// Regular simplex, circumradius rho centred at the origin: inradius rho / 6;
// edge e = rho sqrt(14/6), volume e^6 / 6! sqrt(7 / 2^6). Then shifted so the
// origin moves off centre (epsilon from the barycentric formula) and outside.
TEST(Quality, RegularSimplexClosedForm) {
  Eigen::Matrix<double, 7, 7> E = Eigen::Matrix<double, 7, 7>::Identity();
  E.rowwise() -= E.colwise().mean();
  // Orthonormal basis of the hyperplane sum = 0 (first 6 columns of Q of
  // the centred points).
  Eigen::HouseholderQR<Eigen::Matrix<double, 7, 7>> qr(E);
  const Eigen::Matrix<double, 7, 7> Q = qr.householderQ();
  const Eigen::Matrix<double, 7, 6> B = Q.leftCols<6>();
  const double rho0 = std::sqrt(6.0 / 7.0);
  const double rho = 2.0;
  std::vector<Vector6d> w;
  for (int k = 0; k < 7; ++k) w.push_back(B.transpose() * E.row(k).transpose() * (rho / rho0));
  const double inradius = rho / 6.0;
  const double edge = rho * std::sqrt(14.0 / 6.0);
  const double vol = std::pow(edge, 6) / 720.0 * std::sqrt(7.0 / 64.0);
  EXPECT_NEAR((w[0] - w[1]).norm(), edge, 1e-12);
  for (Method m : {Method::kFast, Method::kQhull}) {
    const QualityResult r = EvaluateQuality(w, Metrics::kBoth, m);
    EXPECT_TRUE(r.force_closure);
    EXPECT_NEAR(r.epsilon_l1, inradius, 1e-12);
    EXPECT_NEAR(r.volume_l1, vol, 1e-10 * vol);
  }
  // Shift by t * (unit direction towards vertex 0): the origin moves to
  // -t u0 relative to the simplex. Facet opposite vertex 0 has outward normal
  // -u0 and distance inradius - t (closest for t > 0), others: their
  // distances grow by t/6 (u_k . u0 = -1/6). So eps = inradius - t while t <
  // inradius, and no closure beyond.
  const Vector6d u0 = w[0].normalized();
  for (double t : {0.1, 0.3, inradius * (1 - 1e-8), inradius * (1 + 1e-8), 0.5}) {
    std::vector<Vector6d> ws = w;
    for (auto& x : ws) x += t * u0;
    const double expect = t < inradius ? inradius - t : 0.0;
    for (Method m : {Method::kFast, Method::kQhull}) {
      const QualityResult r = EvaluateQuality(ws, Metrics::kEpsilon, m);
      EXPECT_EQ(r.force_closure, t < inradius) << t;
      EXPECT_NEAR(r.epsilon_l1, expect, 1e-9 * expect + 1e-14) << t;
      EXPECT_NEAR(r.volume_l1, 0.0, 0.0);  // not asked for
      EXPECT_FALSE(r.has_volume);
    }
  }
}

TEST(Quality, DegenerateInputGivesZero) {
  WrenchSpaceParams params;
  params.torque_scale = 0.1;
  auto expect_zero = [&](const std::vector<Contact>& cs, const char* what) {
    for (Method m : {Method::kFast, Method::kQhull}) {
      const QualityResult r = EvaluateGrasp(cs, params, Metrics::kBoth, m);
      EXPECT_FALSE(r.force_closure) << what;
      EXPECT_EQ(r.epsilon_l1, 0.0) << what;
      EXPECT_EQ(r.volume_l1, 0.0) << what;
    }
  };
  expect_zero({}, "no contacts");
  Contact c;
  c.p_OC = Eigen::Vector3d(0.05, 0, 0);
  c.n_OC = Eigen::Vector3d(-1, 0, 0);
  expect_zero({c}, "one contact");
  Contact d = c;
  d.n_OC = Eigen::Vector3d(-1, 0.3, 0.2);
  expect_zero({c, d, c},
              "all contacts at one point");  // wrenches span a 3-D torque-dependent space
  // mu = 0, four contacts: 4 distinct wrenches (< 7).
  std::vector<Contact> cs;
  for (int k = 0; k < 4; ++k) {
    Contact e;
    const double a = k * M_PI / 2;
    e.p_OC = 0.05 * Eigen::Vector3d(std::cos(a), std::sin(a), 0);
    e.n_OC = -e.p_OC;
    e.mu = 0.0;
    cs.push_back(e);
  }
  expect_zero(cs, "mu = 0");
  // Planar contacts with in-plane normals and mu = 0: wrenches in a 3-D subspace
  // (fx, fy, tz), 12 distinct points -- flat in R^6 though >= 7 of them.
  cs.clear();
  for (int k = 0; k < 12; ++k) {
    Contact e;
    const double a = k * M_PI / 6;
    e.p_OC = 0.05 * Eigen::Vector3d(std::cos(a), std::sin(a), 0);
    e.n_OC = Eigen::Vector3d(-std::cos(a + 0.3), -std::sin(a + 0.3), 0);
    e.mu = 0.0;
    cs.push_back(e);
  }
  expect_zero(cs, "coplanar");
  // Two contacts repeated: a squeeze can never resist torque about their axis.
  Contact f = c;
  f.p_OC = -c.p_OC;
  f.n_OC = -c.n_OC;
  expect_zero({c, f, c, f}, "two opposite contacts, repeated");
}

// ------------------------------------------------------------ random sets
struct Generator {
  std::mt19937_64 rng;
  explicit Generator(uint64_t seed) : rng(seed) {}
  double U(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); }
  int I(int a, int b) { return std::uniform_int_distribution<int>(a, b)(rng); }
  Eigen::Vector3d Sphere() {
    std::normal_distribution<double> g;
    Eigen::Vector3d v(g(rng), g(rng), g(rng));
    return v.normalized();
  }

  // Contacts on a sphere (radius r) or a box, uniform or clustered in patches.
  std::vector<Contact> Contacts(int n, bool box, bool clustered) {
    std::vector<Contact> cs;
    std::vector<Eigen::Vector3d> centres;
    const int patches = I(2, 4);
    for (int k = 0; k < patches; ++k) centres.push_back(Sphere());
    const double mu = U(0.1, 1.0);
    const Eigen::Vector3d half(0.04, 0.03, 0.06);
    for (int i = 0; i < n; ++i) {
      Eigen::Vector3d dir =
          clustered ? (centres[i % patches] + 0.3 * Sphere()).normalized() : Sphere();
      Contact c;
      c.mu = U(0.0, 1.0) < 0.8 ? mu : U(0.1, 1.0);
      if (!box) {
        c.p_OC = 0.05 * dir;
        c.n_OC = -dir;
      } else {
        int axis;
        (dir.cwiseAbs().cwiseQuotient(half)).maxCoeff(&axis);
        const double t = half[axis] / std::abs(dir[axis]);
        c.p_OC = t * dir;
        c.n_OC = Eigen::Vector3d::Zero();
        c.n_OC[axis] = dir[axis] > 0 ? -1.0 : 1.0;
      }
      cs.push_back(c);
    }
    return cs;
  }
};

// Regression (found by a robustness sweep at zero pose error): a Barrett
// wrap of the rice box, 65 x 140 x 200 mm, with pairs of contacts of one
// normal on a vertical edge and on both side faces. Its 56 edge wrenches
// make the expanding polytope fail its convexity audit, and the qhull
// fallback then met qhull's wide-merge error ("QH6271 ... dupridge"), which
// gave "not closed". The same grasp from the pose before a quaternion round
// trip (normals 1e-12 apart) is closed with epsilon 0.0857; both must be.
TEST(Quality, CoplanarBoxContactsFromAWrapAreClosed) {
  const auto contact = [](Eigen::Vector3d p, Eigen::Vector3d n, double mu) {
    Contact c;
    c.p_OC = p;
    c.n_OC = n;
    c.mu = mu;
    return c;
  };
  const Eigen::Vector3d n_edge_a(-0.092268359463340277, 0.99573417629503091,
                                 -2.7755575615566209e-13);
  const Eigen::Vector3d n_edge_b(-0.092268359463289276, 0.9957341762950358, 2.7755575615550871e-13);
  const std::vector<Contact> cs = {
      contact({0.032500000000000001, -0.070000000000000007, 0.11249999999999988}, n_edge_a, 1.0),
      contact({0.032500000000000001, -0.070000000000000007, 0.1374999999999999}, n_edge_a, 1.0),
      contact({0.032500000000000001, 0.016736968828568066, 0.12499999999999983}, {-1, 0, 0}, 0.4),
      contact({0.032500000000000001, -0.070000000000000007, 0.062499999999999889}, n_edge_b, 1.0),
      contact({0.032500000000000001, -0.070000000000000007, 0.087499999999999897}, n_edge_b, 1.0),
      contact({0.032500000000000001, 0.016736968828568038, 0.074999999999999831}, {-1, 0, 0}, 0.4),
      contact({-0.032500000000000001, 0.0083863735122955939, 0.099999999999999784}, {1, 0, 0}, 0.4),
  };
  WrenchSpaceParams params;
  params.p_OCenter = Eigen::Vector3d(0, 0, 0.1);
  params.torque_scale = 0.12631805096659782;
  // The value the expanding polytope converges to on the neighbouring pose
  // and that qhull with wide merges allowed gives here.
  const double kEpsilon = 0.08566412095;
  for (Method m : {Method::kFast, Method::kQhull}) {
    const QualityResult r = EvaluateGrasp(cs, params, Metrics::kEpsilon, m);
    EXPECT_TRUE(r.force_closure) << static_cast<int>(m);
    EXPECT_NEAR(r.epsilon_l1, kEpsilon, 1e-9) << static_cast<int>(m);
  }
  const QhullResult q = QhullMetrics(ContactWrenches(cs, params), true);
  EXPECT_TRUE(q.force_closure);
  EXPECT_GT(q.volume_l1, 0.0);
}

// A normal's length is not part of the input: normals at the ends of the
// double range (whose squared norm overflows or underflows) give the same
// wrenches as the unit normal (found by the reliability review).
TEST(Quality, NormalLengthDoesNotMatterAtTheEndsOfTheRange) {
  WrenchSpaceParams params;
  params.torque_scale = 0.1;
  std::vector<Contact> cs;
  for (int k = 0; k < 3; ++k) {
    Contact c;
    const double a = k * 2 * M_PI / 3;
    c.p_OC = 0.05 * Eigen::Vector3d(std::cos(a), std::sin(a), 0.01 * k);
    c.n_OC = -c.p_OC;
    cs.push_back(c);
  }
  const QualityResult unit = EvaluateGrasp(cs, params, Metrics::kEpsilon);
  ASSERT_TRUE(unit.force_closure);
  for (double length : {1e308, 1e-300}) {
    std::vector<Contact> scaled = cs;
    for (Contact& c : scaled) c.n_OC = c.n_OC.normalized() * length;
    const QualityResult r = EvaluateGrasp(scaled, params, Metrics::kEpsilon);
    EXPECT_TRUE(r.force_closure) << length;
    EXPECT_NEAR(r.epsilon_l1, unit.epsilon_l1, 1e-12) << length;
  }
}

TEST(Quality, FastMatchesQhullOnRandomSets) {
  Generator gen(20261212);
  int closed = 0, open = 0, total = 0, fallbacks = 0;
  for (int s = 0; s < 1000; ++s) {
    // 2..20 contacts, skewed towards hand-like small counts (qhull's cost grows fast).
    const double q = gen.U(0.0, 1.0);
    const int n = 2 + static_cast<int>(19 * q * q);
    const bool box = s % 3 == 0;
    const bool clustered = s % 2 == 0;
    WrenchSpaceParams params;
    params.cone_edges = (s % 7 == 0) ? gen.I(3, 6) : 8;
    params.torque_scale = 0.07;
    params.p_OCenter = Eigen::Vector3d(gen.U(-0.01, 0.01), gen.U(-0.01, 0.01), gen.U(-0.01, 0.01));
    const auto w = ContactWrenches(gen.Contacts(n, box, clustered), params);
    const QhullResult ref = QhullMetrics(w, false);
    (ref.force_closure ? closed : open)++;
    ++total;
    ExpectAgree(w, "random");
    fallbacks += EpsilonL1Fast(w).fallback;
  }
  EXPECT_GT(closed, 200);
  EXPECT_GT(open, 100);
  EXPECT_EQ(fallbacks, 0);
  std::printf("random sets: %d (%d closed, %d open)\n", total, closed, open);
}

// Near the boundary of force closure: translate a closed set's wrenches by
// -t v; closure is lost at t* (the gauge of v), found by bisection with the
// fast method, then both methods are compared just inside and just outside.
TEST(Quality, FastMatchesQhullNearClosureBoundary) {
  Generator gen(77);
  int sets = 0, closed = 0;
  for (int s = 0; sets < 150 && s < 1000; ++s) {
    const int n = 3 + s % 8;
    WrenchSpaceParams params;
    params.torque_scale = 0.05;
    const auto w = ContactWrenches(gen.Contacts(n, s % 2 == 0, true), params);
    if (!EpsilonL1Fast(w).force_closure) continue;
    Vector6d v;
    for (int c = 0; c < 6; ++c) v[c] = gen.U(-1, 1);
    v.normalize();
    double lo = 0.0, hi = 10.0;
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      std::vector<Vector6d> ws = w;
      for (auto& x : ws) x -= mid * v;
      (EpsilonL1Fast(ws).force_closure ? lo : hi) = mid;
    }
    for (double f : {1 - 1e-3, 1 - 1e-6, 1 - 1e-9, 1 + 1e-9, 1 + 1e-6}) {
      std::vector<Vector6d> ws = w;
      for (auto& x : ws) x -= f * lo * v;
      ExpectAgree(ws, "near boundary");
      closed += QhullMetrics(ws, false).force_closure;
      ++sets;
    }
  }
  EXPECT_GE(sets, 150);
  EXPECT_GT(closed, 30);
}

// ------------------------------------------------------------ fast volume
// |fast - ref| <= 1e-9 ref + 1e-15 s^6 (docs/quality.md): below volumes of
// about 1e-6 s^6 (near-flat hulls) a purely relative bound is beyond double
// precision, for qhull as for any method.
void ExpectVolumeNear(double fast, double ref, const std::vector<Vector6d>& w,
                      const std::string& what) {
  EXPECT_NEAR(fast, ref, 1e-9 * ref + 1e-15 * std::pow(Scale(w), 6)) << what;
}

TEST(Quality, FastVolumeMatchesQhullOnRandomSets) {
  Generator gen(4711);
  int sets = 0, retries = 0;
  for (int s = 0; s < 300; ++s) {
    const double q = gen.U(0.0, 1.0);
    const int n = 2 + static_cast<int>(11 * q * q);
    WrenchSpaceParams params;
    params.cone_edges = (s % 7 == 0) ? gen.I(3, 6) : (s % 11 == 0 ? 12 : 8);
    params.torque_scale = 0.07;
    params.p_OCenter = Eigen::Vector3d(gen.U(-0.01, 0.01), gen.U(-0.01, 0.01), gen.U(-0.01, 0.01));
    const auto w = ContactWrenches(gen.Contacts(n, s % 3 == 0, s % 2 == 0), params);
    const QhullResult ref = QhullMetrics(w, true);
    const VolumeFastResult fast = VolumeL1Fast(w);
    ExpectVolumeNear(fast.volume_l1, ref.volume_l1, w, "random set " + std::to_string(s));
    EXPECT_FALSE(fast.fallback) << s;
    if (ref.volume_l1 > 0.0) {
      EXPECT_GT(fast.facets, 0) << s;
    }
    retries += fast.retries;
    ++sets;
  }
  std::printf("random sets: %d (%d perturbed retries)\n", sets, retries);
}

// Exactly degenerate structure a floating-point hull cannot decide by
// itself: contacts in point-symmetric pairs on the faces of a box (parallel
// and opposite friction pyramids, many coplanar wrenches), 4 to 16 edges.
TEST(Quality, FastVolumeMatchesQhullOnSymmetricBoxGrasps) {
  Generator gen(99);
  const Eigen::Vector3d half(0.04, 0.03, 0.06);
  int compared = 0;
  for (int s = 0; s < 120; ++s) {
    std::vector<Contact> cs;
    for (int k = 0; k < 1 + s % 4; ++k) {
      const int axis = gen.I(0, 2);
      Eigen::Vector3d p = Eigen::Vector3d::Zero();
      for (int a = 0; a < 3; ++a) {
        if (a != axis) p[a] = (s % 2 ? 0.5 * gen.I(-1, 1) : gen.U(-1, 1)) * half[a];
      }
      p[axis] = half[axis];
      Contact c;
      c.mu = s % 3 == 0 ? 0.5 : gen.U(0.2, 1.0);
      c.p_OC = p;
      c.n_OC = -Eigen::Vector3d::Unit(axis);
      cs.push_back(c);
      c.p_OC = -p;  // the point-symmetric partner
      c.n_OC = Eigen::Vector3d::Unit(axis);
      cs.push_back(c);
    }
    WrenchSpaceParams params;
    params.cone_edges = s % 5 == 0 ? 4 : (s % 5 == 1 ? 16 : 8);
    params.torque_scale = 0.08;
    const auto w = ContactWrenches(cs, params);
    const VolumeFastResult fast = VolumeL1Fast(w);
    EXPECT_FALSE(fast.fallback) << s;
    const QhullResult ref = QhullMetrics(w, true);
    if (ref.facets == 0 && fast.volume_l1 > 0.0) continue;  // qhull's own precision error
    ExpectVolumeNear(fast.volume_l1, ref.volume_l1, w, "symmetric set " + std::to_string(s));
    ++compared;
  }
  EXPECT_GE(compared, 115);
}

// Independent of qhull: vol(A w + b) = |det A| vol(w). Random maps, and maps
// squashing one direction by t down to 1e-9 (near-flat hulls, which may go
// to the qhull fallback below about 1e-6); thinner than the flat limit
// (1e-12 s) the volume is 0 by definition.
TEST(Quality, FastVolumeFollowsLinearMaps) {
  Generator gen(31);
  WrenchSpaceParams params;
  params.torque_scale = 0.05;
  for (int s = 0; s < 40; ++s) {
    const auto w = ContactWrenches(gen.Contacts(2 + s % 6, s % 2 == 0, s % 3 == 0), params);
    const double v = VolumeL1Fast(w).volume_l1;
    if (!(v > 0.0)) continue;
    Eigen::Matrix<double, 6, 6> A;
    for (int i = 0; i < 36; ++i) A.data()[i] = gen.U(-1, 1);
    Vector6d b;
    for (int i = 0; i < 6; ++i) b[i] = gen.U(-2, 2);
    std::vector<Vector6d> mapped;
    for (const auto& x : w) mapped.push_back(A * x + b);
    ExpectVolumeNear(VolumeL1Fast(mapped).volume_l1, std::abs(A.determinant()) * v, mapped,
                     "linear map " + std::to_string(s));
    // Squash along a random unit direction u: x -> x - (1 - t) (u.x) u.
    Vector6d u;
    for (int i = 0; i < 6; ++i) u[i] = gen.U(-1, 1);
    u.normalize();
    for (double t : {1e-3, 1e-6, 1e-9, 1e-14}) {
      std::vector<Vector6d> thin;
      for (const auto& x : w) thin.push_back(x - (1 - t) * u.dot(x) * u);
      const VolumeFastResult r = VolumeL1Fast(thin);
      if (t > 1e-4) {
        EXPECT_FALSE(r.fallback) << s << " t " << t;
      }
      if (t < 1e-12) {
        EXPECT_EQ(r.volume_l1, 0.0) << s;
      } else {
        ExpectVolumeNear(r.volume_l1, t * v, thin, "squashed by " + std::to_string(t));
      }
    }
  }
}

// Repeated and nearly repeated wrenches, interior points and points on the
// boundary change nothing.
TEST(Quality, FastVolumeIgnoresRepeatsAndInteriorPoints) {
  Generator gen(8);
  WrenchSpaceParams params;
  params.torque_scale = 0.05;
  for (int s = 0; s < 20; ++s) {
    const auto w = ContactWrenches(gen.Contacts(3 + s % 5, s % 2 == 0, true), params);
    const double v = VolumeL1Fast(w).volume_l1;
    std::vector<Vector6d> more = w;
    for (size_t k = 0; k < w.size(); k += 3) {
      more.push_back(w[k]);                                  // exact repeat
      more.push_back(w[k] + 1e-15 * Vector6d::Unit(k % 6));  // near repeat
      more.push_back(0.5 * (w[k] + w[(k + 1) % w.size()]));  // on an edge or inside
      more.push_back((w[k] + w[(k + 5) % w.size()] + w[(k + 9) % w.size()]) / 3.0);
    }
    const VolumeFastResult r = VolumeL1Fast(more);
    EXPECT_FALSE(r.fallback) << s;
    // A near repeat may lie 1e-15 outside: its extra volume is below 1e-12 v.
    ExpectVolumeNear(r.volume_l1, v, more, "with repeats " + std::to_string(s));
  }
}

TEST(Quality, ThreadsGiveBitwiseIdenticalResults) {
  Generator gen(5);
  std::vector<std::vector<Vector6d>> sets;
  for (int s = 0; s < 40; ++s) {
    WrenchSpaceParams params;
    params.torque_scale = 0.06;
    sets.push_back(ContactWrenches(gen.Contacts(3 + s % 8, s % 2, true), params));
  }
  auto run = [&](std::vector<QualityResult>* out) {
    for (const auto& w : sets) out->push_back(EvaluateQuality(w, Metrics::kBoth));
  };
  std::vector<QualityResult> serial;
  run(&serial);
  std::vector<std::vector<QualityResult>> par(4);
  std::vector<std::thread> threads;
  for (auto& p : par) threads.emplace_back(run, &p);
  for (auto& t : threads) t.join();
  for (const auto& p : par) {
    ASSERT_EQ(p.size(), serial.size());
    for (size_t k = 0; k < p.size(); ++k) {
      EXPECT_EQ(p[k].force_closure, serial[k].force_closure);
      EXPECT_EQ(p[k].epsilon_l1, serial[k].epsilon_l1);  // bitwise
      EXPECT_EQ(p[k].volume_l1, serial[k].volume_l1);
    }
  }
}

TEST(Quality, MetricsSelection) {
  Generator gen(9);
  WrenchSpaceParams params;
  params.torque_scale = 0.05;
  std::vector<Vector6d> w;
  for (int tries = 0; tries < 50; ++tries) {
    w = ContactWrenches(gen.Contacts(6, false, false), params);
    if (EpsilonL1Fast(w).force_closure) break;
  }
  const QualityResult both = EvaluateQuality(w, Metrics::kBoth);
  const QualityResult eps = EvaluateQuality(w, Metrics::kEpsilon);
  const QualityResult vol = EvaluateQuality(w, Metrics::kVolume);
  ASSERT_TRUE(both.force_closure);
  EXPECT_TRUE(eps.has_epsilon && !eps.has_volume);
  EXPECT_TRUE(vol.has_volume && !vol.has_epsilon);
  EXPECT_EQ(eps.epsilon_l1, both.epsilon_l1);
  EXPECT_EQ(vol.volume_l1, both.volume_l1);
  EXPECT_GT(both.volume_l1, 0.0);
  EXPECT_TRUE(vol.force_closure);
  // The volume is defined without closure too.
  std::vector<Vector6d> shifted = w;
  for (auto& x : shifted) x += 10.0 * Vector6d::Unit(0);
  const QualityResult sv = EvaluateQuality(shifted, Metrics::kBoth);
  EXPECT_FALSE(sv.force_closure);
  EXPECT_NEAR(sv.volume_l1, both.volume_l1, 1e-9 * both.volume_l1);  // translation invariant
}

}  // namespace
}  // namespace graspx::planner
