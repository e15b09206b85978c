#include "build_plan.h"

#include <chrono>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <string>
#include <tuple>

#include "graspx/dynamics/execute.h"
#include "graspx/experience/inputs.h"
#include "graspx/experience/record.h"
#include "graspx/hands/library.h"

namespace graspx::experience::internal {
namespace {

planner::SimulationOptions SimulationOptionsOf(const BuildRequest& request) {
  planner::SimulationOptions so;
  so.contact_tolerance = request.tolerance;
  so.cone_edges = request.cone_edges;
  // "auto": epsilon_l1 for power grasps (their metric), both for precision
  // grasps (ranked by volume_l1); volume_l1 of power grasps is then NULL.
  if (request.metrics == "auto") {
    so.power_metrics = planner::Metrics::kEpsilon;
  } else if (request.metrics == "epsilon_l1") {
    so.power_metrics = so.precision_metrics = planner::Metrics::kEpsilon;
  }
  return so;
}

std::vector<hands::GraspType> GraspTypes(const hands::HandModel& hand, const std::string& grasp) {
  if (grasp == "all") return hand.grasp_types();
  return {hand.FindGraspType(grasp)};
}

}  // namespace

BuildPlan ResolvePlan(const BuildRequest& request, const Reporter& reporter) {
  BuildPlan plan;
  plan.options = SimulationOptionsOf(request);
  plan.cone_edges = request.cone_edges;
  plan.metrics = request.metrics;
  plan.dynamic = request.dynamic;
  plan.controller = request.controller;
  plan.step = request.step;
  plan.mode = request.dynamic ? "dynamic" : "kinematic";
  // A manifest names each object once per hand (and each hand once per
  // object): load each once and copy it.
  std::map<std::tuple<std::string, std::string, std::string>, const objects::Object*> objects;
  std::map<std::string, const hands::HandModel*> hands_by_name;
  for (const BuildJob& j : request.jobs) {
    const auto object_key = std::make_tuple(j.object, j.model, j.units);
    const auto o = objects.find(object_key);
    const auto h = hands_by_name.find(j.hand);
    auto job = std::make_unique<PlanJob>(PlanJob{
        o != objects.end() ? *o->second : LoadObject({j.object, j.model, j.units}, reporter),
        h != hands_by_name.end() ? *h->second : hands::LoadHand(j.hand), nullptr});
    objects.emplace(object_key, &job->object);
    hands_by_name.emplace(j.hand, &job->hand);
    for (const hands::GraspType& g : GraspTypes(job->hand, j.grasp)) {
      const bool precision = g.kind == hands::GraspType::Kind::kPrecision;
      const planner::ApproachGrid grid = j.grid.empty()
                                             ? planner::ApproachGrid::Default(precision)
                                             : planner::ApproachGrid::Parse(j.grid, precision);
      plan.sweeps.push_back({static_cast<int>(plan.jobs.size()), g, grid});
    }
    // Checks the friction of every link (unknown materials).
    job->simulator =
        std::make_unique<planner::GraspSimulator>(job->object, job->hand, plan.options);
    plan.jobs.push_back(std::move(job));
  }
  return plan;
}

std::string HashHex(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string ObjectHash(const objects::Object& o) {
  const auto& m = o.surface();
  std::string bytes(reinterpret_cast<const char*>(m.vertices.data()),
                    m.vertices.size() * sizeof(Eigen::Vector3d));
  bytes.append(reinterpret_cast<const char*>(m.triangles.data()),
               m.triangles.size() * sizeof(Eigen::Vector3i));
  return HashHex(bytes);
}

std::string HandHash(const hands::HandModel& hand) {
  std::string bytes;
  for (const auto& j : hand.joints()) {
    bytes += j.name + std::to_string(j.lower) + std::to_string(j.upper);
    for (int i = 0; i < 3; ++i) bytes += std::to_string(j.X_PJ.translation()(i));
  }
  return HashHex(bytes);
}

std::string PlanFingerprint(const BuildPlan& plan) {
  std::string bytes = plan.mode + "|" + plan.controller + "|" + std::to_string(plan.step) + "|" +
                      plan.metrics + "|" + std::to_string(plan.cone_edges) + "|" +
                      std::to_string(plan.options.contact_tolerance);
  for (const auto& job : plan.jobs) {
    bytes += "|" + job->object.name() + "/" + job->object.model() + "/" + ObjectHash(job->object) +
             "/" + job->hand.name() + "/" + HandHash(job->hand);
  }
  for (const Sweep& s : plan.sweeps) {
    bytes += "|" + std::to_string(s.job) + "/" + s.grasp.name + "/" + s.grid.ToString();
  }
  return HashHex(bytes);
}

database::GraspRecord EvaluateGridPoint(const BuildPlan& plan, const Sweep& sweep, int index) {
  const PlanJob& job = plan.job(sweep);
  const planner::Approach approach = sweep.grid.at(index);
  const auto t0 = std::chrono::steady_clock::now();
  auto seconds = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  if (!plan.dynamic) {
    const planner::GraspOutcome out = job.simulator->Simulate(sweep.grasp, approach);
    return ToRecord(out, approach, job.object, job.hand, sweep.grasp.name, plan.mode, seconds());
  }
  // Executed dynamically from the approach's pre-grasp pose.
  const Eigen::Isometry3d X_OH_start = job.simulator->PregraspPose(sweep.grasp, approach);
  dynamics::DynamicOptions dopt = UserDynamicOptions(plan.controller, plan.step, plan.cone_edges);
  const bool precision = sweep.grasp.kind == hands::GraspType::Kind::kPrecision;
  dopt.metrics = precision ? plan.options.precision_metrics : plan.options.power_metrics;
  const dynamics::DynamicOutcome dyn =
      dynamics::ExecuteGrasp(*job.simulator, sweep.grasp, X_OH_start, approach.retract, dopt);
  const double s = seconds();
  database::GraspRecord r =
      ToRecord(dynamics::ToGraspOutcome(dyn, X_OH_start, dopt.metrics), approach, job.object,
               job.hand, sweep.grasp.name, plan.mode, s);
  r.extra_json = dynamics::DynamicExtraJson(dyn, dopt.lift_test);
  return r;
}

std::vector<database::GraspRecord> EvaluateDirection(const BuildPlan& plan, const Sweep& sweep,
                                                     const std::vector<int>& indices) {
  const int n_retract = sweep.grid.n_retract;
  for (int index : indices) {
    if (index / n_retract != indices.front() / n_retract) {
      throw std::invalid_argument("EvaluateDirection: grid points of different directions");
    }
  }
  std::vector<database::GraspRecord> records;
  records.reserve(indices.size());
  if (indices.empty()) return records;
  if (plan.dynamic) {
    for (int index : indices) records.push_back(EvaluateGridPoint(plan, sweep, index));
    return records;
  }
  const PlanJob& job = plan.job(sweep);
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<planner::Approach> approaches;
  std::vector<double> retracts;
  for (int index : indices) {
    approaches.push_back(sweep.grid.at(index));
    retracts.push_back(approaches.back().retract);
  }
  const std::vector<planner::GraspOutcome> outs = job.simulator->SimulateRetracts(
      sweep.grasp, job.simulator->PregraspPose(sweep.grasp, approaches.front()), retracts);
  // Whole nanoseconds per row, so that the database stores them as an
  // integer (experience_db.cpp, SimNanoseconds) as it does a single row's.
  const long long ns =
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - t0)
          .count();
  const double seconds = static_cast<double>(ns / static_cast<long long>(indices.size())) / 1e9;
  for (std::size_t i = 0; i < outs.size(); ++i) {
    records.push_back(ToRecord(outs[i], approaches[i], job.object, job.hand, sweep.grasp.name,
                               plan.mode, seconds));
  }
  return records;
}

}  // namespace graspx::experience::internal
