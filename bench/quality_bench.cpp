// Epsilon-L1 and volume-L1: the fast exact methods (EPA, own incremental
// hull) vs the full-hull qhull reference, on the same hand-like wrench sets
// (contacts clustered on 2-4 patches of a sphere or a box, 8 cone edges, mu in
// {0.2, 0.5, 1}, force-closure sets only).
//
// Besides the Google Benchmark timings (mean per set over a pool of 60 sets),
// `main` first prints (unless --no_table) tables of per-set medians and maxima
// (each set timed as the minimum of 5 runs, qhull of 3), the figures quoted
// in docs/quality.md. Target: fast volume of 10 contacts x 8 edges <= 0.3 ms
// median.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <Eigen/Geometry>

#include "graspx/planner/quality.h"

namespace {

using graspx::planner::Contact;
using graspx::planner::Vector6d;
using WrenchSet = std::vector<Vector6d>;

volatile double g_sink = 0.0;

Eigen::Vector3d RandomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  return Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
}

// 60 force-closure sets of `n` hand-like contacts, deterministic.
const std::vector<WrenchSet>& Pool(int n) {
  static std::map<int, std::vector<WrenchSet>> pools;
  auto it = pools.find(n);
  if (it != pools.end()) return it->second;
  std::mt19937_64 rng(1000 + n);
  std::vector<WrenchSet> sets;
  const double mus[3] = {0.2, 0.5, 1.0};
  for (int attempt = 0; sets.size() < 60 && attempt < 100000; ++attempt) {
    const int patches = 2 + attempt % 3;
    std::vector<Eigen::Vector3d> centres;
    for (int k = 0; k < patches; ++k) centres.push_back(RandomUnit(rng));
    const bool box = attempt % 2 == 1;
    const Eigen::Vector3d half(0.04, 0.03, 0.06);
    std::vector<Contact> cs;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d dir = (centres[i % patches] + 0.3 * RandomUnit(rng)).normalized();
      Contact c;
      c.mu = mus[sets.size() % 3];
      if (!box) {
        c.p_OC = 0.05 * dir;
        c.n_OC = -dir;
      } else {
        int axis;
        dir.cwiseAbs().cwiseQuotient(half).maxCoeff(&axis);
        c.p_OC = half[axis] / std::abs(dir[axis]) * dir;
        c.n_OC = Eigen::Vector3d::Zero();
        c.n_OC[axis] = dir[axis] > 0 ? -1.0 : 1.0;
      }
      cs.push_back(c);
    }
    graspx::planner::WrenchSpaceParams params;
    params.cone_edges = 8;
    params.torque_scale = 0.06;
    WrenchSet w = graspx::planner::ContactWrenches(cs, params);
    if (graspx::planner::QhullMetrics(w, false).force_closure) sets.push_back(std::move(w));
  }
  return pools.emplace(n, std::move(sets)).first->second;
}

double FastEps(const WrenchSet& w) { return graspx::planner::EpsilonL1Fast(w).epsilon_l1; }
double FastVol(const WrenchSet& w) { return graspx::planner::VolumeL1Fast(w).volume_l1; }
double QhullEps(const WrenchSet& w) { return graspx::planner::QhullMetrics(w, false).epsilon_l1; }
double QhullBoth(const WrenchSet& w) {
  const auto r = graspx::planner::QhullMetrics(w, true);
  return r.epsilon_l1 + r.volume_l1;
}

template <double (*F)(const WrenchSet&)>
void BM_Pool(benchmark::State& state) {
  const auto& pool = Pool(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    for (const auto& w : pool) g_sink = F(w);
  }
  // Seconds per wrench set (printed with an SI prefix, e.g. 70u = 70 us).
  state.counters["per_set"] = benchmark::Counter(
      static_cast<double>(pool.size()),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

BENCHMARK_TEMPLATE(BM_Pool, FastEps)
    ->Arg(3)
    ->Arg(4)
    ->Arg(6)
    ->Arg(10)
    ->Arg(16)
    ->Name("fast_epsilon");
BENCHMARK_TEMPLATE(BM_Pool, QhullEps)
    ->Arg(3)
    ->Arg(4)
    ->Arg(6)
    ->Arg(10)
    ->Arg(16)
    ->Name("qhull_epsilon");
BENCHMARK_TEMPLATE(BM_Pool, QhullBoth)->Arg(10)->Name("qhull_epsilon_volume");
BENCHMARK_TEMPLATE(BM_Pool, FastVol)->Arg(3)->Arg(4)->Arg(6)->Arg(10)->Arg(16)->Name("fast_volume");

double SecondsOf(double (*f)(const WrenchSet&), const WrenchSet& w, int reps) {
  double best = 1e30;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    g_sink = f(w);
    const auto t1 = std::chrono::steady_clock::now();
    best = std::min(best, std::chrono::duration<double>(t1 - t0).count());
  }
  return best;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

void PrintEpsilonTable() {
  std::printf(
      "| contacts | sets | fast median us (max) | qhull median us (max) | speed-up of medians | "
      "iterations median (max) | facets created median |\n|---|---|---|---|---|---|---|\n");
  for (int n : {3, 4, 6, 10, 16}) {
    const auto& pool = Pool(n);
    std::vector<double> tf, tq, it, fc;
    for (const auto& w : pool) {
      tf.push_back(1e6 * SecondsOf(FastEps, w, 5));
      tq.push_back(1e6 * SecondsOf(QhullEps, w, 3));
      const auto r = graspx::planner::EpsilonL1Fast(w);
      it.push_back(r.iterations);
      fc.push_back(r.facets_created);
    }
    std::printf("| %d | %zu | %.1f (%.1f) | %.0f (%.0f) | %.0fx | %.0f (%.0f) | %.0f |\n", n,
                pool.size(), Median(tf), *std::max_element(tf.begin(), tf.end()), Median(tq),
                *std::max_element(tq.begin(), tq.end()), Median(tq) / Median(tf), Median(it),
                *std::max_element(it.begin(), it.end()), Median(fc));
  }
  std::fflush(stdout);
}

void PrintVolumeTable() {
  std::printf(
      "\n| contacts | sets | fast volume median us (max) | qhull volume median us (max) | "
      "speed-up of medians | facets median | facets created median | worst relative "
      "difference |\n|---|---|---|---|---|---|---|---|\n");
  for (int n : {3, 4, 6, 10, 16}) {
    const auto& pool = Pool(n);
    std::vector<double> tf, tq, fin, cre;
    double worst = 0.0;
    for (const auto& w : pool) {
      tf.push_back(1e6 * SecondsOf(FastVol, w, 5));
      tq.push_back(1e6 * SecondsOf(QhullBoth, w, 3));
      const auto r = graspx::planner::VolumeL1Fast(w);
      const double ref = graspx::planner::QhullMetrics(w, true).volume_l1;
      worst = std::max(worst, std::abs(r.volume_l1 - ref) / ref);
      fin.push_back(r.facets);
      cre.push_back(r.facets_created);
    }
    std::printf("| %d | %zu | %.1f (%.1f) | %.0f (%.0f) | %.0fx | %.0f | %.0f | %.1e |\n", n,
                pool.size(), Median(tf), *std::max_element(tf.begin(), tf.end()), Median(tq),
                *std::max_element(tq.begin(), tq.end()), Median(tq) / Median(tf), Median(fin),
                Median(cre), worst);
  }
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  // --no_table skips the per-set tables (e.g. to profile one benchmark),
  // --table=epsilon or --table=volume prints one of them only.
  std::string table = "all";
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--no_table" || arg.rfind("--table=", 0) == 0) {
      table = arg == "--no_table" ? "none" : arg.substr(8);
      for (int j = i; j + 1 < argc; ++j) argv[j] = argv[j + 1];
      --argc;
      break;
    }
  }
  if (table == "all" || table == "epsilon") PrintEpsilonTable();
  if (table == "all" || table == "volume") PrintVolumeTable();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
