// Pose-error robustness sweeps: see graspx/planner/robustness.h for the
// conventions (E = X_BO, X_OH_start = E^-1 * X_BH_pregrasp, common random
// directions, round-robin grasps) and the rotation tolerance definition.
#include "graspx/planner/robustness.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>

namespace graspx::planner {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kMaxRotationSteps = 100000;

/// Calls fn(i) for i in [0, n) on `threads` threads (work stealing by an
/// atomic counter). Each index is written by exactly one call, so the results
/// do not depend on the schedule. The exception of the lowest failing index
/// is rethrown after all threads have joined.
template <typename Fn>
void ParallelFor(int n, int threads, const Fn& fn) {
  if (n <= 0) return;
  const int workers = std::max(1, std::min(threads, n));
  std::vector<std::exception_ptr> errors(n);
  std::atomic<int> next{0};
  std::atomic<int> first_failed{n};  // lowest failing index so far
  auto work = [&] {
    for (;;) {
      const int i = next.fetch_add(1);
      if (i >= n) return;
      // Indices above a failure are skipped; every index below it still
      // runs, so the lowest failing index overall is the one reported.
      if (i > first_failed.load()) continue;
      try {
        fn(i);
      } catch (...) {
        errors[i] = std::current_exception();
        int seen = first_failed.load();
        while (i < seen && !first_failed.compare_exchange_weak(seen, i)) {
        }
      }
    }
  };
  if (workers == 1) {
    work();
  } else {
    std::vector<std::thread> pool;
    pool.reserve(workers - 1);
    for (int t = 1; t < workers; ++t) pool.emplace_back(work);
    work();
    for (auto& th : pool) th.join();
  }
  for (const auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

void CheckRotationRange(double step, double max_rotation) {
  if (!(max_rotation > 0) || !(max_rotation <= kPi + 1e-12)) {
    throw std::invalid_argument("rotation maximum " + std::to_string(max_rotation) +
                                " rad: must be in (0, pi]");
  }
  if (!(step > 0) || !(step <= max_rotation)) {
    throw std::invalid_argument("rotation step " + std::to_string(step) +
                                " rad: must be in (0, maximum rotation]");
  }
  if (max_rotation / step > kMaxRotationSteps) {
    throw std::invalid_argument("rotation step " + std::to_string(step) + " rad: more than " +
                                std::to_string(kMaxRotationSteps) + " steps to " +
                                std::to_string(max_rotation) + " rad");
  }
}

/// Number of rotation steps: angles k * step for k = 1..n, the last clamped
/// to max_rotation exactly.
int RotationSteps(double step, double max_rotation) {
  return std::max(1, static_cast<int>(std::ceil(max_rotation / step - 1e-9)));
}

double RotationAngle(int k, int n_steps, double step, double max_rotation) {
  return k >= n_steps ? max_rotation : std::min(k * step, max_rotation);
}

ExecutionResult ExecuteWithYaw(int grasp, const RobustGrasp& tested, const GraspExecutor& execute,
                               double yaw) {
  PlanarPoseError e;
  e.yaw = yaw;
  return execute(grasp, TrueStartPose(tested.X_BH_pregrasp, e));
}

/// Scan state of one (grasp, sign) during the parallel rotation search.
struct RotationScan {
  int grasp = 0;
  int sign = 1;
  int last_ok = 0;  ///< largest k with success at every step 1..k
  bool done = false;
  int evaluations = 0;  ///< sequential count: steps up to the first failure
};

}  // namespace

Eigen::Isometry3d PoseErrorTransform(const PlanarPoseError& error) {
  Eigen::Isometry3d E = Eigen::Isometry3d::Identity();
  E.linear() = Eigen::AngleAxisd(error.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  E.translation() = Eigen::Vector3d(error.dx, error.dy, 0.0);
  return E;
}

Eigen::Isometry3d TrueStartPose(const Eigen::Isometry3d& X_BH_pregrasp,
                                const PlanarPoseError& error) {
  return PoseErrorTransform(error).inverse() * X_BH_pregrasp;
}

GraspExecutor KinematicExecutor(const GraspSimulator& simulator, const hands::GraspType& grasp_type,
                                const std::vector<RobustGrasp>& grasps) {
  return [&simulator, &grasp_type, &grasps](int grasp, const Eigen::Isometry3d& X_OH_start) {
    if (grasp < 0 || grasp >= static_cast<int>(grasps.size())) {
      throw std::out_of_range("KinematicExecutor: grasp index " + std::to_string(grasp));
    }
    const GraspOutcome out = simulator.SimulateFrom(grasp_type, X_OH_start, grasps[grasp].retract);
    return ExecutionResult{out.status == GraspStatus::kForceClosure, StatusName(out.status)};
  };
}

std::vector<double> DrawDirections(std::uint64_t seed, int n) {
  std::mt19937_64 rng(seed);
  std::vector<double> alpha(std::max(n, 0));
  for (double& a : alpha) {
    const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;  // [0, 1)
    a = 2.0 * kPi * u;
  }
  return alpha;
}

RotationTolerance RotationErrorTolerance(int grasp, const RobustGrasp& tested,
                                         const GraspExecutor& execute, double step,
                                         double max_rotation) {
  CheckRotationRange(step, max_rotation);
  const int n_steps = RotationSteps(step, max_rotation);
  RotationTolerance r;
  r.success_at_zero = ExecuteWithYaw(grasp, tested, execute, 0.0).success;
  r.evaluations = 1;
  if (!r.success_at_zero) return r;
  for (int sign : {+1, -1}) {
    int last_ok = 0;
    for (int k = 1; k <= n_steps; ++k) {
      ++r.evaluations;
      const double yaw = sign * RotationAngle(k, n_steps, step, max_rotation);
      if (!ExecuteWithYaw(grasp, tested, execute, yaw).success) break;
      last_ok = k;
    }
    const double tol = last_ok == 0 ? 0.0 : RotationAngle(last_ok, n_steps, step, max_rotation);
    (sign > 0 ? r.positive : r.negative) = tol;
  }
  r.tolerance = std::min(r.positive, r.negative);
  return r;
}

RobustnessReport EvaluateRobustness(const std::vector<RobustGrasp>& grasps,
                                    const GraspExecutor& execute,
                                    const RobustnessOptions& options) {
  if (grasps.empty()) throw std::invalid_argument("robustness: no grasps to test");
  if (!execute) throw std::invalid_argument("robustness: no executor");
  if (options.errors.empty()) throw std::invalid_argument("robustness: no error levels");
  for (double e : options.errors) {
    if (!std::isfinite(e) || e < 0) {
      throw std::invalid_argument("robustness: error level " + std::to_string(e) +
                                  " m must be finite and >= 0");
    }
  }
  if (options.trials < 1) {
    throw std::invalid_argument("robustness: trials " + std::to_string(options.trials) +
                                " must be >= 1");
  }
  if (options.threads < 1) {
    throw std::invalid_argument("robustness: threads " + std::to_string(options.threads) +
                                " must be >= 1");
  }
  if (options.rotations) CheckRotationRange(options.rotation_step, options.max_rotation);

  const int n_grasps = static_cast<int>(grasps.size());
  const int n_levels = static_cast<int>(options.errors.size());
  const int n_trials = options.trials;
  const std::vector<double> alpha = DrawDirections(options.seed, n_trials);

  RobustnessReport report;
  report.trials.resize(static_cast<std::size_t>(n_levels) * n_trials);
  for (int l = 0; l < n_levels; ++l) {
    for (int t = 0; t < n_trials; ++t) {
      TrialResult& tr = report.trials[static_cast<std::size_t>(l) * n_trials + t];
      tr.level = l;
      tr.trial = t;
      tr.grasp = t % n_grasps;
      tr.direction = alpha[t];
      tr.error.dx = options.errors[l] * std::cos(alpha[t]);
      tr.error.dy = options.errors[l] * std::sin(alpha[t]);
    }
  }
  ParallelFor(static_cast<int>(report.trials.size()), options.threads, [&](int i) {
    TrialResult& tr = report.trials[i];
    tr.result = execute(tr.grasp, TrueStartPose(grasps[tr.grasp].X_BH_pregrasp, tr.error));
  });

  report.levels.resize(n_levels);
  report.grasps.resize(n_grasps);
  for (int l = 0; l < n_levels; ++l) report.levels[l].error = options.errors[l];
  for (const TrialResult& tr : report.trials) {
    LevelResult& level = report.levels[tr.level];
    GraspSummary& g = report.grasps[tr.grasp];
    ++level.trials;
    ++g.trials;
    if (tr.result.success) {
      ++level.successes;
      ++g.successes;
    }
  }
  for (auto& level : report.levels) {
    level.success_rate = static_cast<double>(level.successes) / level.trials;
  }
  for (auto& g : report.grasps) {
    g.success_rate = g.trials > 0 ? static_cast<double>(g.successes) / g.trials : 0.0;
  }

  if (options.rotations) {
    const double step = options.rotation_step;
    const double max_rotation = options.max_rotation;
    const int n_steps = RotationSteps(step, max_rotation);
    // Zero error first, one execution per grasp.
    std::vector<char> ok_at_zero(n_grasps, 0);
    ParallelFor(n_grasps, options.threads, [&](int g) {
      ok_at_zero[g] = ExecuteWithYaw(g, grasps[g], execute, 0.0).success ? 1 : 0;
    });
    std::vector<RotationScan> scans;
    for (int g = 0; g < n_grasps; ++g) {
      report.grasps[g].rotation_tested = true;
      report.grasps[g].rotation.success_at_zero = ok_at_zero[g] != 0;
      report.grasps[g].rotation.evaluations = 1;
      if (!ok_at_zero[g]) continue;
      for (int sign : {+1, -1}) scans.push_back({g, sign, 0, false, 0});
    }
    // Scan in rounds: each active scan evaluates its next `block` steps in
    // parallel; a scan ends at its first failure (steps after it in the same
    // block are discarded), so the outcome equals the sequential scan.
    for (;;) {
      std::vector<int> active;
      for (int s = 0; s < static_cast<int>(scans.size()); ++s) {
        if (!scans[s].done) active.push_back(s);
      }
      if (active.empty()) break;
      // One thread: exactly the sequential scan. More threads: blocks of at
      // least 4 steps per scan amortise the rounds (a few executions past a
      // failure are wasted; they do not change the result).
      const int n_active = static_cast<int>(active.size());
      const int block =
          options.threads == 1 ? 1 : std::max(4, (4 * options.threads + n_active - 1) / n_active);
      struct Job {
        int scan, k;
        bool success;
      };
      std::vector<Job> jobs;
      for (int s : active) {
        for (int k = scans[s].last_ok + 1; k <= std::min(n_steps, scans[s].last_ok + block); ++k) {
          jobs.push_back({s, k, false});
        }
      }
      ParallelFor(static_cast<int>(jobs.size()), options.threads, [&](int j) {
        const RotationScan& sc = scans[jobs[j].scan];
        const double yaw = sc.sign * RotationAngle(jobs[j].k, n_steps, step, max_rotation);
        jobs[j].success = ExecuteWithYaw(sc.grasp, grasps[sc.grasp], execute, yaw).success;
      });
      // Jobs of one scan are contiguous and in increasing k.
      for (const Job& job : jobs) {
        RotationScan& sc = scans[job.scan];
        if (sc.done) continue;
        ++sc.evaluations;
        if (job.success) {
          sc.last_ok = job.k;
          if (sc.last_ok >= n_steps) sc.done = true;
        } else {
          sc.done = true;
        }
      }
    }
    for (const RotationScan& sc : scans) {
      RotationTolerance& r = report.grasps[sc.grasp].rotation;
      const double tol =
          sc.last_ok == 0 ? 0.0 : RotationAngle(sc.last_ok, n_steps, step, max_rotation);
      (sc.sign > 0 ? r.positive : r.negative) = tol;
      r.evaluations += sc.evaluations;
    }
    for (auto& g : report.grasps)
      g.rotation.tolerance = std::min(g.rotation.positive, g.rotation.negative);
  }
  return report;
}

}  // namespace graspx::planner
