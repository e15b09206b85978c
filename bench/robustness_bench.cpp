// Pose-error robustness sweep: the seed's experiment (50 trials at each of
// 5 error lengths 0..4 cm, round-robin over the best stored grasps) for the
// rice box (full model) and the Barrett wrap, kinematic execution, on 1 and
// 2 threads; and the rotation tolerance search of the same grasps (1 degree
// steps up to 180 degrees on both sides).
//
// The tested grasps are the 10 best force-closure grasps (by epsilon_l1) of
// the default 9 x 17 x 9 grid, simulated once outside the timed loop, as
// `graspx build` would have stored them.
#include <algorithm>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>

#include "graspx/hands/library.h"
#include "graspx/objects/library.h"
#include "graspx/planner/grasp_simulator.h"
#include "graspx/planner/robustness.h"

namespace {

using namespace graspx;

volatile int g_sink = 0;

struct Fixture {
  objects::Object object = objects::LoadObject("rice_box", "full");
  const hands::HandModel& hand = hands::BuiltinHand("barrett");
  const hands::GraspType& wrap = hand.FindGraspType("wrap");
  planner::GraspSimulator sim;
  std::vector<planner::RobustGrasp> grasps;

  static planner::SimulationOptions Options() {
    planner::SimulationOptions o;
    o.power_metrics = o.precision_metrics = planner::Metrics::kEpsilon;
    return o;
  }
  Fixture() : sim(object, hand, Options()) {
    std::vector<std::pair<double, planner::RobustGrasp>> found;
    for (const auto& a : planner::ApproachGrid::Default(false).All()) {
      const auto out = sim.Simulate(wrap, a);
      if (out.status == planner::GraspStatus::kForceClosure) {
        found.push_back({out.quality.epsilon_l1, {out.X_OH_pregrasp, 0.0}});
      }
    }
    std::stable_sort(found.begin(), found.end(),
                     [](const auto& a, const auto& b) { return a.first > b.first; });
    for (int i = 0; i < 10 && i < static_cast<int>(found.size()); ++i) {
      grasps.push_back(found[i].second);
    }
  }
};

Fixture& GetFixture() {
  static Fixture f;
  return f;
}

void BM_TranslationSweep50x5(benchmark::State& state) {
  Fixture& f = GetFixture();
  const planner::GraspExecutor execute = planner::KinematicExecutor(f.sim, f.wrap, f.grasps);
  planner::RobustnessOptions o;
  o.errors = {0.0, 0.01, 0.02, 0.03, 0.04};
  o.trials = 50;
  o.threads = static_cast<int>(state.range(0));
  int successes = 0;
  for (auto _ : state) {
    const auto report = planner::EvaluateRobustness(f.grasps, execute, o);
    successes = 0;
    for (const auto& l : report.levels) successes += l.successes;
    g_sink = successes;
  }
  state.counters["successes"] = successes;
  state.counters["grasps"] = static_cast<double>(f.grasps.size());
  state.counters["trials_per_s"] =
      benchmark::Counter(250.0 * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_TranslationSweep50x5)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RotationTolerance(benchmark::State& state) {
  Fixture& f = GetFixture();
  const planner::GraspExecutor execute = planner::KinematicExecutor(f.sim, f.wrap, f.grasps);
  planner::RobustnessOptions o;
  o.errors = {0.0};
  o.trials = 1;
  o.rotations = true;
  o.threads = static_cast<int>(state.range(0));
  int evaluations = 0;
  for (auto _ : state) {
    const auto report = planner::EvaluateRobustness(f.grasps, execute, o);
    evaluations = 0;
    for (const auto& g : report.grasps) evaluations += g.rotation.evaluations;
    g_sink = evaluations;
  }
  state.counters["evaluations"] = evaluations;
}
BENCHMARK(BM_RotationTolerance)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
