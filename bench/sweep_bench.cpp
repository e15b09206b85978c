// Kinematic sweep benchmarks of issue #4: the seed's approach grids, simulated
// and evaluated exactly as `graspx build` does (default metrics: epsilon_l1
// for power grasps, both metrics for precision grasps), without the database.
//
// Targets (one thread unless said):
//   BM_RiceBoxWrap1377        <= 2 s   (primitive rice box, Barrett wrap)
//   BM_YcbMugWrap1377         <= 10 s  (YCB mug mesh, 16k triangles)
//   BM_RiceBoxPrecision8262/2 <= 15 s  on 2 threads (Barrett precision_disc)
#include <benchmark/benchmark.h>

#include <atomic>
#include <filesystem>
#include <thread>
#include <vector>

#include "graspx/hands/library.h"
#include "graspx/objects/library.h"
#include "graspx/planner/grasp_simulator.h"

namespace {

using namespace graspx;

volatile double g_sink = 0;  // keeps results alive (DoNotOptimize is unsafe here)

void Sweep(benchmark::State& state, const objects::Object& object, const std::string& hand_name,
           const std::string& grasp_name, int threads) {
  const hands::HandModel& hand = hands::BuiltinHand(hand_name);
  const hands::GraspType& grasp = hand.FindGraspType(grasp_name);
  const bool precision = grasp.kind == hands::GraspType::Kind::kPrecision;
  planner::SimulationOptions options;
  options.power_metrics = planner::Metrics::kEpsilon;  // as `graspx build --metrics auto`
  const planner::GraspSimulator sim(object, hand, options);
  const planner::ApproachGrid grid = planner::ApproachGrid::Default(precision);
  const auto approaches = grid.All();
  // As `graspx build` runs it: one approach direction (a precision grid's
  // retract variants, consecutive in grid order) at a time.
  std::vector<double> retracts;
  for (int r = 0; r < grid.n_retract; ++r) retracts.push_back(approaches[r].retract);
  const std::size_t directions = approaches.size() / retracts.size();
  int force_closure = 0;
  for (auto _ : state) {
    std::atomic<std::size_t> next{0};
    std::atomic<int> fc{0};
    auto work = [&] {
      double sum = 0;
      int local_fc = 0;
      for (std::size_t i = next++; i < directions; i = next++) {
        const planner::Approach& a = approaches[i * retracts.size()];
        for (const planner::GraspOutcome& out :
             sim.SimulateRetracts(grasp, sim.PregraspPose(grasp, a), retracts)) {
          sum += out.quality.epsilon_l1;
          local_fc += out.status == planner::GraspStatus::kForceClosure;
        }
      }
      g_sink = g_sink + sum;
      fc += local_fc;
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(work);
    work();
    for (auto& th : pool) th.join();
    force_closure = fc;
  }
  state.counters["approaches"] = static_cast<double>(approaches.size());
  state.counters["force_closure"] = force_closure;
}

void BM_RiceBoxWrap1377(benchmark::State& state) {
  Sweep(state, objects::LoadObject("rice_box", "primitive"), "barrett", "wrap", 1);
}
BENCHMARK(BM_RiceBoxWrap1377)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

void BM_YcbMugWrap1377(benchmark::State& state) {
  const std::filesystem::path mug =
      std::filesystem::path(GRASPX_YCB_DIR) / "mug/025_mug_google_16k_textured.obj";
  if (!std::filesystem::exists(mug)) {
    state.SkipWithError("YCB mug mesh not found (data/ycb)");
    return;
  }
  Sweep(state, objects::LoadObject(mug.string()), "barrett", "wrap", 1);
}
BENCHMARK(BM_YcbMugWrap1377)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

void BM_RiceBoxPrecision8262(benchmark::State& state) {
  Sweep(state, objects::LoadObject("rice_box", "primitive"), "barrett", "precision_disc",
        static_cast<int>(state.range(0)));
}
BENCHMARK(BM_RiceBoxPrecision8262)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

void BM_FullMugRobonautFourFinger(benchmark::State& state) {
  Sweep(state, objects::LoadObject("mug", "full"), "robonaut", "four_finger_thumb", 1);
}
BENCHMARK(BM_FullMugRobonautFourFinger)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
