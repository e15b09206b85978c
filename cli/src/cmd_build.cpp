// Command `build`: sweep the approach grid of one object x hand x grasp type
// (or a manifest of them) and store every outcome in the experience database;
// see experience/build.h (one writer, chunks on demand, MPI ranks).
#include <atomic>
#include <csignal>
#include <cstdio>
#include <memory>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "graspx/cli/command.h"
#include "graspx/cli/flags.h"
#include "graspx/core/input_error.h"
#include "graspx/experience/build.h"

namespace graspx::cli {
namespace {

using core::InputError;

struct BuildArgs {
  experience::BuildRequest request;
  experience::ObjectArg object;
  std::string hand, grasp, grid, manifest;
  bool json = false;
  bool quiet = false;
};

/// The sweeps: the manifest's, or the one of --object/--hand/--grasp.
std::vector<experience::BuildJob> Jobs(const BuildArgs& a) {
  if (!a.manifest.empty()) {
    if (!a.object.object.empty() || !a.hand.empty()) {
      throw InputError("--manifest excludes --object and --hand");
    }
    return experience::ReadManifest(a.manifest, a.object.units, a.grid);
  }
  if (a.object.object.empty()) throw InputError("--object is required (or --manifest)");
  if (a.hand.empty()) throw InputError("--hand is required (or --manifest)");
  if (a.grasp.empty()) throw InputError("--grasp is required (a grasp type or 'all')");
  return {{a.object.object, a.object.model, a.object.units, a.hand, a.grasp, a.grid}};
}

/// SIGINT/SIGTERM stop a build between grid points (the finished chunks are
/// committed in whole batches; a rerun resumes). SA_RESETHAND: a second signal
/// ends the process at once (the database stays consistent either way).
std::atomic<bool> g_stop{false};
std::atomic<int> g_stop_signal{0};
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free,
              "set from a signal handler");

void OnStopSignal(int signal) {
  g_stop_signal.store(signal);
  g_stop.store(true);
}

void CatchStopSignals() {
  struct sigaction action = {};
  action.sa_handler = OnStopSignal;
  action.sa_flags = SA_RESETHAND;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

/// The stopped build's one error line (rank 0) and exit code 128 + signal.
int ReportStopped(const experience::BuildSummary& s) {
  const int signal = g_stop_signal.load() != 0 ? g_stop_signal.load() : SIGTERM;
  if (s.writer) {
    std::fprintf(stderr,
                 "graspx: error: build of %s stopped by %s after its current batch: %lld new "
                 "grasps are stored; run the same command again to resume\n",
                 s.db.c_str(), signal == SIGINT ? "SIGINT" : "SIGTERM", s.added);
  }
  return 128 + signal;
}

void PrintSummary(const experience::BuildSummary& s) {
  std::printf("built %zu grasp sweep(s) into %s in %.2f s\n", s.builds.size(), s.db.c_str(),
              s.seconds);
  std::printf("  evaluated %lld, added %lld, already stored %lld, rows now %lld\n", s.evaluated,
              s.added, s.skipped, s.rows);
  const nlohmann::json status = experience::ToJson(s)["status"];
  for (const auto& [name, n] : status.items()) {
    std::printf("  %-18s %lld\n", name.c_str(), n.get<long long>());
  }
}

Runner SetupBuild(CLI::App& app) {
  auto opt = std::make_shared<BuildArgs>();
  experience::BuildRequest& q = opt->request;
  AddDbFlag(app, &q.db, "experience database file (created when missing)");
  AddObjectFlags(app, &opt->object, false);
  AddHandFlag(app, &opt->hand, false);
  AddGraspFlag(app, &opt->grasp, false, "grasp type of the hand, or 'all'");
  app.add_option("--grid", opt->grid,
                 "approach grid AxBxC (power) or AxBxCxD (precision); default 9x17x9[x6]");
  app.add_option("--manifest", opt->manifest,
                 "JSON or CSV list of builds (object, model, hand, grasp[, grid, units])");
  AddThreadsFlag(app, &q.threads);
  app.add_option("--batch", q.batch, "grasps per database transaction (default 512)");
  app.add_option("--chunk", q.chunk,
                 "grid points per work unit handed to a thread or rank (default: automatic)");
  AddContactFlags(app, &q.tolerance, &q.cone_edges);
  app.add_option("--metrics", q.metrics,
                 "auto (default: epsilon_l1 for power grasps, both for precision grasps), "
                 "both, or epsilon_l1");
  app.add_flag("--quiet", opt->quiet, "no progress bar");
  AddJsonFlag(app, &opt->json, "print a JSON summary");
  app.add_flag("--dynamic", q.dynamic,
               "execute every grasp dynamically (Bullet + tactile controller); rows get mode "
               "'dynamic' beside the kinematic ones");
  AddControllerFlag(app, &q.controller);
  AddStepFlag(app, &q.step);
  return [opt]() {
    experience::BuildRequest request = opt->request;
    experience::CheckBuildRequest(request);  // the flags first, then the manifest
    request.jobs = Jobs(*opt);
    request.stop = &g_stop;
    CatchStopSignals();
    const experience::BuildSummary s = experience::RunBuild(request, CliReporter(!opt->quiet));
    if (s.stopped) return ReportStopped(s);
    if (!s.writer) return 0;  // MPI ranks other than 0 print nothing
    if (opt->json) {
      PrintJson(experience::ToJson(s));
    } else {
      PrintSummary(s);
    }
    return 0;
  };
}

GRASPX_REGISTER_COMMAND("build", "sweep the approach grid and store every grasp in the database",
                        SetupBuild);

}  // namespace
}  // namespace graspx::cli
