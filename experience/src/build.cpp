#include "graspx/experience/build.h"

#include <chrono>
#include <optional>

#include "build_metadata.h"
#include "build_plan.h"
#include "build_ranks.h"
#include "build_writer.h"
#include "graspx/core/input_error.h"
#include "graspx/database/experience_db.h"
#include "graspx/experience/inputs.h"
#include "graspx/planner/grasp_simulator.h"
#include "mpi_context.h"
#include "work_queue.h"

namespace graspx::experience {
namespace {

using core::InputError;
using internal::BuildPlan;

/// Every rank resolved the same plan with the same thread count?
/// Returns the total number of worker threads (on rank 0).
int CheckRanksAgree(const internal::MpiContext& mpi, const BuildPlan& plan, int threads) {
  const std::string mine = internal::PlanFingerprint(plan) + " " + std::to_string(threads);
  const std::vector<std::string> all = mpi.GatherToRoot(mine);
  std::string verdict;
  int total = 0;
  for (std::size_t r = 0; r < all.size(); ++r) {
    total += std::stoi(all[r].substr(all[r].find(' ') + 1));
    if (verdict.empty() &&
        all[r].substr(0, all[r].find(' ')) != all[0].substr(0, all[0].find(' '))) {
      verdict = "rank " + std::to_string(r) +
                " resolved another build than rank 0 (other objects, hands, grids or options): "
                "start every rank with the same arguments and files";
    }
  }
  verdict = mpi.BroadcastFromRoot(verdict);
  if (!verdict.empty()) throw InputError(verdict);
  return total;
}

/// Rank 0: opens the database, stores the metadata and finds the grid points
/// still to do, sweep by sweep.
std::vector<std::vector<int>> PrepareDatabase(database::ExperienceDb& db, const BuildPlan& plan,
                                              long long* skipped) {
  for (const auto& job : plan.jobs) internal::RecordJob(db, *job);
  std::vector<std::vector<int>> todo;
  for (const internal::Sweep& s : plan.sweeps) {
    internal::RecordSweep(db, plan, s);
    const internal::PlanJob& job = plan.job(s);
    const auto existing = db.ExistingKeys(job.object.name(), job.object.model(), job.hand.name(),
                                          s.grasp.name, plan.mode);
    std::vector<int> points;
    for (int i = 0; i < s.grid.size(); ++i) {
      const planner::Approach a = s.grid.at(i);
      if (existing.count({a.i_theta, a.i_phi, a.i_psi, a.i_retract})) {
        ++*skipped;
      } else {
        points.push_back(i);
      }
    }
    todo.push_back(std::move(points));
  }
  return todo;
}

std::vector<SweepSummary> Sweeps(const BuildPlan& plan) {
  std::vector<SweepSummary> out;
  for (const internal::Sweep& s : plan.sweeps) {
    const internal::PlanJob& job = plan.job(s);
    out.push_back({job.object.name(), job.object.model(), job.hand.name(), s.grasp.name,
                   s.grid.ToString(), s.grid.size()});
  }
  return out;
}

/// Rank 0's part once the ranks agree: write everything.
BuildSummary WriteBuild(const BuildRequest& request, const Reporter& reporter,
                        const internal::MpiContext& mpi, const BuildPlan& plan, int threads,
                        int total_threads) {
  BuildSummary summary;
  std::optional<database::ExperienceDb> db;
  std::vector<std::vector<int>> todo;
  std::exception_ptr failure;
  try {
    db = database::ExperienceDb::Open(request.db, database::OpenMode::kReadWrite);
    todo = PrepareDatabase(*db, plan, &summary.skipped);
  } catch (...) {
    failure = std::current_exception();
  }
  mpi.Agree(failure);
  long long points = 0;
  for (const auto& t : todo) points += static_cast<long long>(t.size());
  // --chunk N: chunks of N points; automatic: guided chunks (smaller at the end).
  std::vector<internal::Chunk> chunks =
      request.chunk > 0
          ? internal::MakeChunks(todo, request.chunk)
          : internal::MakeChunks(todo, internal::ChooseChunkSize(points, total_threads),
                                 total_threads);
  internal::OrderedWriter writer(*db, plan, chunks, todo, request.batch, reporter);
  internal::WorkQueue queue(std::move(chunks));
  if (const std::exception_ptr f =
          internal::Serve(mpi, plan, queue, writer, threads, request.stop)) {
    std::rethrow_exception(f);
  }
  summary.db = request.db;
  summary.builds = Sweeps(plan);
  summary.evaluated = writer.evaluated();
  summary.added = writer.added();
  summary.status = writer.status();
  summary.ranks = mpi.size();
  summary.rows = db->CountGrasps();
  summary.stopped = !writer.done();
  return summary;
}

}  // namespace

void CheckBuildRequest(const BuildRequest& r) {
  CheckThreads(r.threads);
  CheckController(r.controller, r.dynamic);
  CheckStep(r.step, r.dynamic);
  if (r.batch < 1 || r.batch > 100000) throw InputError("--batch must be in 1..100000");
  if (!(r.tolerance > 0) || r.tolerance > 0.01) {
    throw InputError("--tolerance must be in (0, 0.01] m");
  }
  if (r.cone_edges < 3 || r.cone_edges > 64) throw InputError("--cone-edges must be in 3..64");
  if (r.metrics != "auto" && r.metrics != "both" && r.metrics != "epsilon_l1") {
    throw InputError("--metrics: expected auto, both or epsilon_l1, got '" + r.metrics + "'");
  }
  if (r.chunk < 0 || r.chunk > 100000) throw InputError("--chunk must be in 0..100000");
}

BuildSummary RunBuild(const BuildRequest& request, const Reporter& reporter) {
  CheckBuildRequest(request);
  if (request.jobs.empty()) {
    throw InputError("nothing to build (give --object and --hand, or --manifest)");
  }
  const auto t0 = std::chrono::steady_clock::now();
  const internal::MpiContext mpi;
  BuildPlan plan;
  std::exception_ptr failure;
  try {
    // Only rank 0 reports the objects' load warnings.
    plan = internal::ResolvePlan(request, mpi.rank() == 0 ? reporter : Reporter{});
  } catch (...) {
    failure = std::current_exception();
  }
  mpi.Agree(failure);
  const int threads = ResolveThreads(request.threads);
  const int total_threads = CheckRanksAgree(mpi, plan, threads);
  if (mpi.rank() != 0) {
    mpi.Agree(nullptr);  // rank 0 opened the database
    BuildSummary summary;
    summary.stopped = internal::Work(mpi, plan, threads, request.stop);
    summary.writer = false;
    summary.ranks = mpi.size();
    return summary;
  }
  BuildSummary summary = WriteBuild(request, reporter, mpi, plan, threads, total_threads);
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return summary;
}

nlohmann::json ToJson(const BuildSummary& s) {
  nlohmann::json doc;
  doc["db"] = s.db;
  doc["builds"] = nlohmann::json::array();
  for (const SweepSummary& b : s.builds) {
    doc["builds"].push_back({{"object", b.object},
                             {"model", b.model},
                             {"hand", b.hand},
                             {"grasp", b.grasp},
                             {"grid", b.grid},
                             {"approaches", b.approaches}});
  }
  doc["evaluated"] = s.evaluated;
  doc["added"] = s.added;
  doc["skipped_existing"] = s.skipped;
  nlohmann::json status = nlohmann::json::object();
  for (const auto st : planner::AllStatuses()) {
    const std::string name = planner::StatusName(st);
    const long long n = s.status.count(name) ? s.status.at(name) : 0;
    status[name] = n;
    doc[name] = n;
  }
  doc["status"] = status;
  doc["seconds"] = s.seconds;
  doc["ranks"] = s.ranks;
  doc["rows"] = s.rows;
  if (s.stopped) doc["stopped"] = true;
  return doc;
}

}  // namespace graspx::experience
