// Dynamic grasp execution benchmarks (one thread): a 5 s Barrett wrap of the
// rice box (target: >= 60x faster than real time), of the concave YCB mug,
// and a Robonaut thumb wrap of the YCB mug (target: >= 15x). Each iteration simulates
// exactly 5 s: approach + closing + settle, with close_time chosen so that
// the total is 5 s. Counters: sim_time, realtime_factor (sim s / wall s).
// The *MultiBody variants run the same grasps with the reduced-coordinate
// hand (DynamicOptions::hand_dynamics = kMultiBody, docs/dynamics.md); the
// *Step2500us variants with GraspIt!'s default dynamics step, 2.5 ms
// (World::dynamicsTimeStep), instead of graspx's 1 ms (docs/dynamics.md,
// "Solver settings": not the default).
#include <chrono>
#include <string>

#include <benchmark/benchmark.h>

#include "graspx/dynamics/execute.h"
#include "graspx/hands/library.h"
#include "graspx/objects/library.h"
#include "graspx/planner/grasp_simulator.h"

namespace {

using namespace graspx;

volatile double g_sink = 0.0;

void RunGrasp(benchmark::State& state, const objects::Object& object, double theta, double phi,
              double psi, const std::string& hand_name = "barrett",
              const std::string& grasp_name = "wrap",
              dynamics::HandDynamics hand_dynamics = dynamics::HandDynamics::kRigidBodies,
              double step = dynamics::DynamicOptions{}.step) {
  const auto& hand = hands::BuiltinHand(hand_name);
  const auto& grasp = hand.FindGraspType(grasp_name);
  const planner::GraspSimulator sim(object, hand);
  planner::Approach a;
  a.theta = theta;
  a.phi = phi;
  a.psi = psi;
  const Eigen::Isometry3d X = sim.PregraspPose(grasp, a);
  // Calibrate the closing time so that one execution simulates 5 s.
  dynamics::DynamicOptions opt;
  opt.hand_dynamics = hand_dynamics;
  opt.step = step;
  opt.close_time = 0.0;
  opt.settle_time = 0.0;
  const double approach = dynamics::ExecuteGrasp(sim, grasp, X, 0.0, opt).sim_time;
  opt.close_time = 5.0 - approach - 0.5;
  opt.settle_time = 0.5;
  double sim_total = 0.0, wall_total = 0.0;
  int status = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const dynamics::DynamicOutcome out = dynamics::ExecuteGrasp(sim, grasp, X, 0.0, opt);
    wall_total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    sim_total += out.sim_time;
    status = static_cast<int>(out.status);
    g_sink = out.final_grasp_force;
  }
  // A grasp that stops early (table collision, no contact) would time
  // nothing: refuse it instead of reporting a meaningless factor.
  if (sim_total < 4.9 * static_cast<double>(state.iterations())) {
    state.SkipWithError(("the benchmark grasp simulates only " +
                         std::to_string(sim_total / state.iterations()) + " s of 5 s (status " +
                         std::to_string(status) + "): choose another")
                            .c_str());
    return;
  }
  state.counters["sim_time"] = sim_total / state.iterations();
  state.counters["realtime_factor"] = sim_total / wall_total;
  state.counters["force_closure"] = status == static_cast<int>(planner::GraspStatus::kForceClosure);
}

// The best kinematic force-closure wrap of the rice box on the current
// models (approach (pi/2, 10 * 2 pi / 17, 0), epsilon 0.383; dynamically
// force closure, epsilon 0.061): the fingers on one broad face, the thumb
// on the other. The earlier fixed approach (pi/2, 0, 0), the narrow face,
// ends no_force_closure on the current models.
void BM_BarrettWrapRiceBox5s(benchmark::State& state) {
  static const objects::Object box = objects::LoadObject("rice_box");
  RunGrasp(state, box, M_PI / 2, 10 * 2 * M_PI / 17, 0.0);
}
BENCHMARK(BM_BarrettWrapRiceBox5s)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_BarrettWrapRiceBox5sMultiBody(benchmark::State& state) {
  static const objects::Object box = objects::LoadObject("rice_box");
  RunGrasp(state, box, M_PI / 2, 10 * 2 * M_PI / 17, 0.0, "barrett", "wrap",
           dynamics::HandDynamics::kMultiBody);
}
BENCHMARK(BM_BarrettWrapRiceBox5sMultiBody)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_BarrettWrapRiceBox5sStep2500us(benchmark::State& state) {
  static const objects::Object box = objects::LoadObject("rice_box");
  RunGrasp(state, box, M_PI / 2, 10 * 2 * M_PI / 17, 0.0, "barrett", "wrap",
           dynamics::HandDynamics::kRigidBodies, 2.5e-3);
}
BENCHMARK(BM_BarrettWrapRiceBox5sStep2500us)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_BarrettWrapYcbMug5s(benchmark::State& state) {
  static const objects::Object mug =
      objects::LoadObject(std::string(GRASPX_YCB_DIR) + "/mug/025_mug_google_16k_textured.obj");
  RunGrasp(state, mug, M_PI / 4, 0.0, 0.0);
}
BENCHMARK(BM_BarrettWrapYcbMug5s)->Unit(benchmark::kMillisecond)->MinTime(3.0);

void BM_BarrettWrapYcbMug5sMultiBody(benchmark::State& state) {
  static const objects::Object mug =
      objects::LoadObject(std::string(GRASPX_YCB_DIR) + "/mug/025_mug_google_16k_textured.obj");
  RunGrasp(state, mug, M_PI / 4, 0.0, 0.0, "barrett", "wrap", dynamics::HandDynamics::kMultiBody);
}
BENCHMARK(BM_BarrettWrapYcbMug5sMultiBody)->Unit(benchmark::kMillisecond)->MinTime(3.0);

void BM_RobonautThumbWrapYcbMug5s(benchmark::State& state) {
  static const objects::Object mug =
      objects::LoadObject(std::string(GRASPX_YCB_DIR) + "/mug/025_mug_google_16k_textured.obj");
  // The best kinematic force-closure thumb wrap of the YCB mug (default
  // grid, thumb-wrap preshape of 3032ed4, epsilon 0.077). Since 09094dc
  // (the controller's thumb declared) it is force closure at the default
  // 3 s judgement (graspx_dynamic_agreement, epsilon 0.032) but slips by
  // the end of this benchmark's 5 s (counter force_closure=0); the next
  // five kinematic grasps do not hold even at 3 s, so it stays the one
  // timed.
  RunGrasp(state, mug, 0.785398163397448, 0.369599135716446, 0.698131700797732, "robonaut",
           "thumb_wrap");
}
BENCHMARK(BM_RobonautThumbWrapYcbMug5s)->Unit(benchmark::kMillisecond)->MinTime(3.0);

void BM_RobonautThumbWrapYcbMug5sMultiBody(benchmark::State& state) {
  static const objects::Object mug =
      objects::LoadObject(std::string(GRASPX_YCB_DIR) + "/mug/025_mug_google_16k_textured.obj");
  RunGrasp(state, mug, 0.785398163397448, 0.369599135716446, 0.698131700797732, "robonaut",
           "thumb_wrap", dynamics::HandDynamics::kMultiBody);
}
BENCHMARK(BM_RobonautThumbWrapYcbMug5sMultiBody)->Unit(benchmark::kMillisecond)->MinTime(3.0);

void BM_RobonautThumbWrapYcbMug5sStep2500us(benchmark::State& state) {
  static const objects::Object mug =
      objects::LoadObject(std::string(GRASPX_YCB_DIR) + "/mug/025_mug_google_16k_textured.obj");
  RunGrasp(state, mug, 0.785398163397448, 0.369599135716446, 0.698131700797732, "robonaut",
           "thumb_wrap", dynamics::HandDynamics::kRigidBodies, 2.5e-3);
}
BENCHMARK(BM_RobonautThumbWrapYcbMug5sStep2500us)->Unit(benchmark::kMillisecond)->MinTime(3.0);

}  // namespace

BENCHMARK_MAIN();
