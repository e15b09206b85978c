#pragma once
/// @file
/// `graspx build`: sweep the approach grid of object x hand x grasp type
/// (one, or a manifest of them) and store every outcome in the experience
/// database.
///
/// Work is handed out in chunks of grid points (grasps, not whole sweeps) to
/// the worker threads of this process and, under mpirun, to the other MPI
/// ranks, on demand. Only this process (rank 0) opens the database: it skips
/// the grid points already stored, writes the rows in grid order, sweep by
/// sweep, in transactions of `batch` rows, so the database holds the same
/// rows in the same order whatever the thread and rank counts, and a build
/// killed at any moment and run again completes with no duplicate and no lost
/// row (docs/cluster.md).
#include <atomic>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "graspx/dynamics/execute.h"
#include "graspx/experience/manifest.h"
#include "graspx/experience/reporter.h"

namespace graspx::experience {

struct BuildRequest {
  std::string db;  ///< database file (created when missing)
  /// The sweeps: one job from --object/--hand/--grasp, or a manifest's.
  std::vector<BuildJob> jobs;
  int threads = 0;          ///< worker threads per process (0 = all cores)
  int batch = 512;          ///< rows per database transaction, 1..100000
  double tolerance = 1e-4;  ///< contact tolerance (m), (0, 0.01]
  int cone_edges = 8;       ///< friction pyramid edges, 3..64
  /// "auto" (epsilon_l1 for power grasps, both for precision grasps),
  /// "both" or "epsilon_l1".
  std::string metrics = "auto";
  bool dynamic = false;               ///< execute every grasp dynamically (rows of mode "dynamic")
  std::string controller = "graspx";  ///< dynamic only: control law, "graspx" or "seed"
  /// dynamic only: simulation and control step (s), [1e-4, 1e-2]
  /// (docs/dynamics.md, "Solver settings": 2.5 ms, GraspIt!'s, is 2.5x faster
  /// but less accurate)
  double step = dynamics::kDefaultStep;
  /// Grid points per work chunk; 0 chooses from the sweep size and the
  /// number of workers.
  int chunk = 0;
  /// A stop request: checked between grid points; once set, no new chunk is
  /// handed out, the chunks being evaluated are abandoned, the finished
  /// chunks complete the transactions they can (whole batches only: the rows
  /// of an unfinished one are dropped), and the build returns with
  /// BuildSummary::stopped (the database stays consistent and the next run
  /// resumes). On an MPI rank other than 0 it makes that rank leave at once
  /// (the launcher then ends the job). May be set from a signal handler.
  const std::atomic<bool>* stop = nullptr;
};

/// One swept object x hand x grasp type.
struct SweepSummary {
  std::string object, model, hand, grasp, grid;
  long long approaches = 0;  ///< grid size
};

struct BuildSummary {
  std::string db;
  std::vector<SweepSummary> builds;
  long long evaluated = 0;                  ///< grid points simulated by this run (all ranks)
  long long added = 0;                      ///< new rows
  long long skipped = 0;                    ///< grid points already stored
  std::map<std::string, long long> status;  ///< evaluated per status name
  double seconds = 0.0;
  int ranks = 1;
  long long rows = 0;    ///< rows of the database afterwards
  bool stopped = false;  ///< ended early by BuildRequest::stop
  /// False on the ranks other than 0: they wrote nothing and have no summary
  /// to print.
  bool writer = true;
};

/// Checks the request's options (not its jobs; before anything is loaded).
/// @throws core::InputError naming the flag at fault.
void CheckBuildRequest(const BuildRequest& request);

/// Runs the build. Every object, hand, grasp type and grid is loaded and
/// checked before the database is touched.
/// @throws core::InputError for bad input (nothing written then);
///   std::runtime_error when a rank fails or disagrees with rank 0.
BuildSummary RunBuild(const BuildRequest& request, const Reporter& reporter = {});

/// The --json document: db, builds [{object, model, hand, grasp, grid,
/// approaches}], evaluated, added, skipped_existing, status {name: n}, one
/// field per status name, seconds, ranks, rows (and stopped when stopped).
nlohmann::json ToJson(const BuildSummary& summary);

}  // namespace graspx::experience
