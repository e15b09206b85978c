// graspx query: the best applicable grasps of a target among 10,098 stored
// grasps (rice_box, barrett, two_finger_thumb, grid 9x17x11x6, made by the
// real kinematic simulator on first run and cached in the temp directory)
// in a scene with four other objects (mug, bottle, orange, zip_disc_box)
// around the target, a box obstacle and a robot reach.
//
//  - BM_QuerySearch: what `graspx query --top 5` does after parsing the
//    scene: one indexed SELECT of the force-closure rows, best first
//    (ForEachGraspSummary), each row tested as it is read until 5 are
//    applicable (plus the two COUNTs the command reports). BM_SceneCheckerSetup times the
//    SceneChecker's construction (obstacle geometry, mesh trees). Scene file parsing and object
//    loading are not included (see docs/query.md for the end-to-end command time).
//  - BM_QueryScreenAll: as BM_QuerySearch but every candidate is tested
//    (`--all`, exact rejection counts).
// Target (issue #5): a query over >= 10,000 grasps with four other objects
// in at most 20 ms.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include <benchmark/benchmark.h>

#include "graspx/database/experience_db.h"
#include "graspx/experience/record.h"
#include "graspx/hands/kinematics.h"
#include "graspx/hands/library.h"
#include "graspx/objects/library.h"
#include "graspx/planner/grasp_simulator.h"
#include "graspx/planner/scene.h"

namespace {

namespace fs = std::filesystem;
using namespace graspx;

volatile long long g_sink = 0;

const char* kGrid = "9x17x11x6";
const char* kGrasp = "two_finger_thumb";

// The schema version in the name: a cache of another schema is not opened.
fs::path DbPath() {
  return fs::temp_directory_path() /
         ("graspx_query_bench_schema" + std::to_string(database::kSchemaVersion) + ".db");
}

/// Builds (once) the database by the real simulator, in threads.
void EnsureDatabase() {
  const fs::path path = DbPath();
  if (fs::exists(path)) {
    auto db = database::ExperienceDb::Open(path, database::OpenMode::kReadOnly);
    if (db.CountGrasps() >= 10000) return;
  }
  fs::remove(path);
  const objects::Object object = objects::LoadObject("rice_box");
  const hands::HandModel& hand = hands::BuiltinHand("barrett");
  const hands::GraspType& grasp = hand.FindGraspType(kGrasp);
  const planner::GraspSimulator sim(object, hand);
  const planner::ApproachGrid grid = planner::ApproachGrid::Parse(kGrid, true);
  std::vector<database::GraspRecord> records(grid.size());
  const int threads = std::max(1u, std::thread::hardware_concurrency());
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&, t]() {
      for (int i = t; i < grid.size(); i += threads) {
        const planner::Approach a = grid.at(i);
        // Stored exactly as `graspx build` stores a grasp.
        records[i] =
            experience::ToRecord(sim.Simulate(grasp, a), a, object, hand, kGrasp, "kinematic", 0.0);
      }
    });
  }
  for (auto& th : pool) th.join();
  const fs::path tmp = path.string() + ".tmp";
  fs::remove(tmp);
  {
    auto db = database::ExperienceDb::Open(tmp, database::OpenMode::kReadWrite);
    db.InsertBatch(records);
  }
  fs::rename(tmp, path);
  std::fprintf(stderr, "query_bench: built %s (%d grasps)\n", path.c_str(), grid.size());
}

/// The scene of kScene built in code.
planner::Scene MakeScene() {
  planner::Scene s;
  auto add = [&](const std::string& name, double x, double y, double yaw) {
    s.objects.push_back({name, objects::LoadObject(name), planner::PlanarObjectPose(x, y, yaw, 0)});
  };
  add("rice_box", 0.60, 0.00, 0.30);
  add("mug", 0.60, 0.17, 0.0);
  add("bottle", 0.45, -0.12, 0.0);
  add("orange", 0.75, -0.12, 0.0);
  add("zip_disc_box", 0.78, 0.12, 0.5);
  s.target = 0;
  s.boxes.push_back(
      {Eigen::Vector3d(0.05, 0.6, 0.4), Eigen::Isometry3d(Eigen::Translation3d(0.95, 0.0, 0.2))});
  s.robot = planner::RobotReach{Eigen::Vector3d::Zero(), 0.95};
  return s;
}

void Search(benchmark::State& state, bool screen_all) {
  EnsureDatabase();
  const auto db = database::ExperienceDb::Open(DbPath(), database::OpenMode::kReadOnly);
  const hands::HandModel& hand = hands::BuiltinHand("barrett");
  const hands::GraspType& grasp = hand.FindGraspType(kGrasp);
  const planner::SceneChecker checker(MakeScene(), hand);
  const Eigen::VectorXd q_pre = hands::JointPositions(hand, hands::ClampDofs(hand, grasp.preshape));
  long long considered = 0, chosen = 0, candidates = 0;
  for (auto _ : state) {
    database::GraspFilter f;
    f.object = "rice_box";
    f.model = "full";
    f.hand = "barrett";
    f.grasp = kGrasp;
    f.mode = "kinematic";
    f.force_closure_only = true;
    f.order_by = "volume_l1";
    // As `graspx query`: the two counts, then the stream, tested as read.
    database::GraspFilter all_rows = f;
    all_rows.force_closure_only = false;
    g_sink = db.CountGrasps(all_rows);
    candidates = db.CountGrasps(f);
    planner::ApplicableSelector selector(5, screen_all);
    int index = 0;
    db.ForEachGraspSummary(f, [&](const database::GraspSummary& r) {
      planner::StoredGrasp g{r.X_OH_pregrasp, r.X_OH, r.retract, q_pre, q_pre};
      for (const auto& [name, value] : r.joints) {
        g.q_final(hand.FindJoint(name)) = value;
      }
      selector.Offer(checker, g, index++);
      return !selector.done();
    });
    const planner::Selection& sel = selector.selection();
    considered = sel.considered;
    chosen = static_cast<long long>(sel.chosen.size());
    g_sink = considered;
  }
  state.counters["stored"] = static_cast<double>(db.CountGrasps());
  state.counters["candidates"] = static_cast<double>(candidates);
  state.counters["considered"] = static_cast<double>(considered);
  state.counters["chosen"] = static_cast<double>(chosen);
}

void BM_QuerySearch(benchmark::State& state) { Search(state, false); }
BENCHMARK(BM_QuerySearch)->Unit(benchmark::kMillisecond);
void BM_SceneCheckerSetup(benchmark::State& state) {
  const planner::Scene scene = MakeScene();
  const hands::HandModel& hand = hands::BuiltinHand("barrett");
  for (auto _ : state) {
    const planner::SceneChecker checker(scene, hand);
    g_sink = checker.num_obstacles();
  }
}
BENCHMARK(BM_SceneCheckerSetup)->Unit(benchmark::kMillisecond);
void BM_QueryScreenAll(benchmark::State& state) { Search(state, true); }
BENCHMARK(BM_QueryScreenAll)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
