#include "graspx/experience/robustness.h"

#include <chrono>

#include "graspx/core/atomic_file.h"
#include "graspx/core/input_error.h"
#include "graspx/database/experience_db.h"
#include "graspx/dynamics/execute.h"
#include "graspx/hands/library.h"
#include "graspx/planner/grasp_simulator.h"
#include "robustness_setup.h"

namespace graspx::experience {
namespace {

/// Executes the tested grasps with the Bullet dynamics and the tactile
/// controller (`dopt`: the user's options); success is force closure (and,
/// with `lift`, a lifted object).
planner::GraspExecutor DynamicExecutor(const objects::Object& executed,
                                       const hands::HandModel& hand, const hands::GraspType& grasp,
                                       const std::vector<planner::RobustGrasp>& tested,
                                       dynamics::DynamicOptions dopt, bool lift) {
  dopt.metrics = planner::Metrics::kEpsilon;  // closure only
  dopt.lift_test = lift;
  return
      [&executed, &hand, &grasp, &tested, dopt, lift](int g, const Eigen::Isometry3d& X_OH_start) {
        const dynamics::DynamicOutcome out =
            dynamics::ExecuteGrasp(executed, hand, grasp, X_OH_start, tested[g].retract, dopt);
        planner::ExecutionResult r;
        r.success = out.force_closure && (!lift || out.lifted);
        r.status = planner::StatusName(out.status);
        if (out.force_closure && lift && !out.lifted) r.status = "dropped";
        return r;
      };
}

planner::RobustnessOptions SweepOptions(const RobustnessRequest& request, int threads) {
  planner::RobustnessOptions ro;
  ro.errors = request.errors;
  ro.trials = request.trials;
  ro.seed = static_cast<std::uint64_t>(request.seed);
  ro.threads = threads;
  ro.rotations = request.rotations;
  ro.rotation_step = request.rotation_step;
  ro.max_rotation = request.max_rotation;
  return ro;
}

/// Stores each tested grasp's overall success rate; returns the rows updated.
int StoreRobustness(database::ExperienceDb& db, const RobustnessResult& r) {
  std::vector<std::pair<database::GraspKey, double>> values;
  for (std::size_t g = 0; g < r.records.size(); ++g) {
    if (r.report.grasps[g].trials > 0) {
      values.emplace_back(r.records[g].key, r.report.grasps[g].success_rate);
    }
  }
  return db.UpdateRobustness(values);
}

void WriteReports(const RobustnessResult& r) {
  for (const auto& [flag, path, text] :
       {std::tuple<std::string, std::string, std::string>{
            "--csv", r.request.csv, r.request.csv.empty() ? "" : RobustnessCsv(r)},
        {"--svg", r.request.svg, r.request.svg.empty() ? "" : RobustnessSvg(r)}}) {
    if (path.empty()) continue;
    try {
      core::WriteFileAtomically(path, text);
    } catch (const core::InputError& e) {
      throw e.WithContext(flag);
    }
  }
}

}  // namespace

RobustnessResult RunRobustness(const RobustnessRequest& request, const Reporter& reporter) {
  CheckRobustnessRequest(request);
  RobustnessResult r;
  r.request = request;
  const std::string execute_model =
      request.execute_model.empty() ? request.object.model : request.execute_model;
  const objects::Object planned = LoadObject(request.object, reporter);
  const objects::Object executed =
      execute_model == request.object.model
          ? planned
          : LoadObject({request.object.object, execute_model, request.object.units}, reporter);
  const hands::HandModel hand = hands::LoadHand(request.hand);
  const hands::GraspType& grasp = hand.FindGraspType(request.grasp);
  r.object = planned.name();
  r.model = planned.model();
  r.execute_model = executed.model();
  r.hand = hand.name();
  r.grasp = grasp.name;
  r.kind = hands::KindName(grasp.kind);
  r.precision = grasp.kind == hands::GraspType::Kind::kPrecision;
  r.metric = r.precision ? "volume_l1" : "epsilon_l1";
  r.threads = ResolveThreads(request.threads);

  r.stored_robustness = internal::MayStore(request, reporter);
  // A read-only open first: the database must exist and be a graspx database
  // (kReadWrite alone would create the schema in an empty file).
  if (r.stored_robustness) database::ExperienceDb::Open(request.db, database::OpenMode::kReadOnly);
  database::ExperienceDb db =
      database::ExperienceDb::Open(request.db, r.stored_robustness ? database::OpenMode::kReadWrite
                                                                   : database::OpenMode::kReadOnly);
  r.records = internal::LoadTestedGrasps(db, planned, hand, grasp, request.top);
  const planner::SimulationOptions so = internal::StoredSimulationOptions(db, planned, hand, grasp);
  std::vector<planner::RobustGrasp> tested;
  for (const auto& rec : r.records) tested.push_back({rec.X_OH_pregrasp, rec.retract});

  const auto t0 = std::chrono::steady_clock::now();
  const planner::GraspSimulator sim(executed, hand, so);
  const planner::GraspExecutor execute =
      request.dynamic
          ? DynamicExecutor(executed, hand, grasp, tested,
                            UserDynamicOptions(request.controller, request.step, so.cone_edges),
                            request.lift)
          : planner::KinematicExecutor(sim, grasp, tested);
  r.report = planner::EvaluateRobustness(tested, execute, SweepOptions(request, r.threads));
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (r.stored_robustness) r.stored = StoreRobustness(db, r);
  WriteReports(r);
  return r;
}

}  // namespace graspx::experience
