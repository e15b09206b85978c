// Cost of one separated distance query between a hand-link shape and an
// object shape: FCL 0.7's fcl::distance in the configurations that
// tests/planner/fcl_accuracy_test.cpp measures, against graspx's certified
// GJK (geometry/convex.h). The figures are quoted in
// docs/dependencies.md. Pool: 256 random separated poses per pair, the same
// shapes as the accuracy test.
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

#include "graspx/geometry/convex.h"

namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;
using graspx::geometry::Convex;
using graspx::geometry::ConvexDistance;

volatile double g_sink = 0.0;

struct Pair {
  Convex a_ours, b_ours;
  std::shared_ptr<fcl::CollisionGeometryd> a_fcl, b_fcl;
  std::vector<Isometry3d> poses;  // X_BA, separated by at least 0.1 mm
};

Pair MakePair(int which) {
  const Vector3d box(0.06, 0.12, 0.19), link(0.02, 0.03, 0.05);
  Pair p;
  switch (which) {
    case 0:  // capsule-box
      p = {Convex::Capsule(0.0105, 0.04),
           Convex::Box(box),
           std::make_shared<fcl::Capsuled>(0.0105, 0.04),
           std::make_shared<fcl::Boxd>(box.x(), box.y(), box.z()),
           {}};
      break;
    case 1:  // box-cylinder
      p = {Convex::Box(link),
           Convex::Cylinder(0.035, 0.2),
           std::make_shared<fcl::Boxd>(link.x(), link.y(), link.z()),
           std::make_shared<fcl::Cylinderd>(0.035, 0.2),
           {}};
      break;
    case 2:  // capsule-cylinder
      p = {Convex::Capsule(0.0105, 0.04),
           Convex::Cylinder(0.035, 0.2),
           std::make_shared<fcl::Capsuled>(0.0105, 0.04),
           std::make_shared<fcl::Cylinderd>(0.035, 0.2),
           {}};
      break;
    default:  // box-box
      p = {Convex::Box(link),
           Convex::Box(box),
           std::make_shared<fcl::Boxd>(link.x(), link.y(), link.z()),
           std::make_shared<fcl::Boxd>(box.x(), box.y(), box.z()),
           {}};
      break;
  }
  std::mt19937 rng(20 + which);
  std::uniform_real_distribution<double> u(-1, 1);
  while (p.poses.size() < 256) {
    Isometry3d X = Isometry3d::Identity();
    X.linear() = Eigen::AngleAxisd(3 * u(rng), Vector3d(u(rng), u(rng), u(rng)).normalized())
                     .toRotationMatrix();
    X.translation() = 0.25 * Vector3d(u(rng), u(rng), u(rng));
    const auto d = ConvexDistance({&p.a_ours, X}, {&p.b_ours, Isometry3d::Identity()});
    if (!d.intersecting && d.lower_bound > 1e-4) p.poses.push_back(X);
  }
  return p;
}

const Pair& GetPair(int which) {
  static const std::vector<Pair> pairs = {MakePair(0), MakePair(1), MakePair(2), MakePair(3)};
  return pairs[which];
}

const char* kPairNames[] = {"capsule-box", "box-cylinder", "capsule-cylinder", "box-box"};

void Fcl(benchmark::State& state, fcl::GJKSolverType solver, double tolerance) {
  const Pair& p = GetPair(static_cast<int>(state.range(0)));
  fcl::DistanceRequestd request(true);
  request.gjk_solver_type = solver;
  request.distance_tolerance = tolerance;
  std::vector<fcl::CollisionObjectd> objects;
  for (const auto& X : p.poses) objects.emplace_back(p.a_fcl, X);
  fcl::CollisionObjectd b(p.b_fcl, Isometry3d::Identity());
  std::size_t i = 0;
  for (auto _ : state) {
    fcl::DistanceResultd result;
    fcl::distance(&objects[i], &b, request, result);
    g_sink = result.min_distance;
    i = (i + 1) % objects.size();
  }
  state.SetLabel(kPairNames[state.range(0)]);
}

void BM_FclLibccdDefault(benchmark::State& state) { Fcl(state, fcl::GST_LIBCCD, 1e-6); }
void BM_FclBuiltInDefault(benchmark::State& state) { Fcl(state, fcl::GST_INDEP, 1e-6); }
void BM_FclBuiltInTolerance1e12(benchmark::State& state) { Fcl(state, fcl::GST_INDEP, 1e-12); }
void BM_FclLibccdTolerance1e12(benchmark::State& state) { Fcl(state, fcl::GST_LIBCCD, 1e-12); }

void BM_GraspxGjk(benchmark::State& state) {
  const Pair& p = GetPair(static_cast<int>(state.range(0)));
  std::size_t i = 0;
  for (auto _ : state) {
    const auto d = ConvexDistance({&p.a_ours, p.poses[i]}, {&p.b_ours, Isometry3d::Identity()});
    g_sink = d.lower_bound;
    i = (i + 1) % p.poses.size();
  }
  state.SetLabel(kPairNames[state.range(0)]);
}

BENCHMARK(BM_FclLibccdDefault)->DenseRange(0, 3);
BENCHMARK(BM_FclBuiltInDefault)->DenseRange(0, 3);
BENCHMARK(BM_FclLibccdTolerance1e12)->DenseRange(0, 3);
BENCHMARK(BM_FclBuiltInTolerance1e12)->DenseRange(0, 3);
BENCHMARK(BM_GraspxGjk)->DenseRange(0, 3);

}  // namespace

BENCHMARK_MAIN();
