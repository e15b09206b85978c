// Epsilon-L1 and volume-L1: the fast exact methods (EPA, own incremental
// hull) vs the full-hull qhull reference, on the same hand-like wrench sets
// (contacts clustered on 2-4 patches of a sphere or a box, 8 cone edges, mu in
// {0.2, 0.5, 1}, force-closure sets only).
//
// Besides the Google Benchmark timings (mean per set over a pool of 60 sets),
// `main` first prints (unless --no_table) tables of per-set medians and maxima
// (each set timed as the minimum of 5 runs, qhull of 3), the figures quoted
// in docs/quality.md. Target: fast volume of 10 contacts x 8 edges <= 0.3 ms
// median. `--table=structure` prints instead the facet structure of the
// hulls (qhull's merged facets: how many, how many simplicial, sphere vs box
// sets) and the cost of one scan of all wrenches per facet, the figures of
// docs/profiles.md's third volume round.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <Eigen/Geometry>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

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

// Per pool: which sets have their contacts on the box (the others: sphere).
std::map<int, std::vector<bool>>& BoxFlags() {
  static std::map<int, std::vector<bool>> flags;
  return flags;
}

// 60 force-closure sets of `n` hand-like contacts, deterministic.
const std::vector<WrenchSet>& Pool(int n) {
  static std::map<int, std::vector<WrenchSet>> pools;
  auto it = pools.find(n);
  if (it != pools.end()) return it->second;
  std::vector<bool>& box_flags = BoxFlags()[n];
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
    if (graspx::planner::QhullMetrics(w, false).force_closure) {
      sets.push_back(std::move(w));
      box_flags.push_back(box);
    }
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

// qhull's hull of w ("qhull", merged facets, or "qhull Qt", triangulated;
// Q12 allows the wide merges of coplanar box contacts): each facet as its
// outward unit normal and offset (normal.x + offset = 0 on the facet).
// Empty when qhull fails.
std::vector<std::array<double, 7>> QhullFacets(const WrenchSet& w, bool triangulated) {
  std::vector<coordT> points(w.size() * 6);
  for (size_t i = 0; i < w.size(); ++i) {
    for (int j = 0; j < 6; ++j) points[i * 6 + j] = w[i][j];
  }
  FILE* devnull = std::fopen("/dev/null", "w");
  qhT qh_storage;
  qhT* qh = &qh_storage;
  qh_zero(qh, devnull);
  char merged[] = "qhull Q12", tri[] = "qhull Qt Q12";
  std::vector<std::array<double, 7>> planes;
  if (qh_new_qhull(qh, 6, static_cast<int>(w.size()), points.data(), False,
                   triangulated ? tri : merged, nullptr, devnull) == 0) {
    facetT* facet;
    FORALLfacets {
      std::array<double, 7> p;
      for (int j = 0; j < 6; ++j) p[j] = facet->normal[j];
      p[6] = facet->offset;
      planes.push_back(p);
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  std::fclose(devnull);
  return planes;
}

// Largest excess max_k (u.w_k + offset) of every facet plane over all
// wrenches: the least a facet-by-facet method (gift wrapping, or any check
// that a candidate facet supports the hull) must do once per facet.
double ScanAll(const std::vector<std::array<double, 7>>& planes, const WrenchSet& w) {
  double acc = 0.0;
  for (const auto& p : planes) {
    double worst = -1e300;
    for (const Vector6d& x : w) {
      worst = std::max(worst, p[0] * x[0] + p[1] * x[1] + p[2] * x[2] + p[3] * x[3] + p[4] * x[4] +
                                  p[5] * x[5] + p[6]);
    }
    acc += worst;
  }
  return acc;
}

// The same maxima from the octagon structure (8 edges per contact, wrench
// k of contact i is c_i + cos(k pi/4) a_i + sin(k pi/4) b_i): per contact 3
// dot products and the best of the 8 angles in closed form, instead of 8 dot
// products. The cheapest exact support query of the set we know.
double OctagonSupportAll(const std::vector<std::array<double, 7>>& planes, const WrenchSet& w) {
  const int contacts = static_cast<int>(w.size() / 8);
  std::vector<Vector6d> frames(3 * contacts);
  for (int c = 0; c < contacts; ++c) {
    Vector6d mean = Vector6d::Zero();
    for (int k = 0; k < 8; ++k) mean += w[c * 8 + k] / 8.0;
    frames[3 * c] = mean;
    frames[3 * c + 1] = 0.5 * (w[c * 8] - w[c * 8 + 4]);
    frames[3 * c + 2] = 0.5 * (w[c * 8 + 2] - w[c * 8 + 6]);
  }
  const double half_sqrt2 = std::sqrt(0.5);
  double acc = 0.0;
  for (const auto& p : planes) {
    const Eigen::Map<const Vector6d> u(p.data());
    double worst = -1e300;
    for (int c = 0; c < contacts; ++c) {
      const double a0 = u.dot(frames[3 * c]);
      const double a1 = std::abs(u.dot(frames[3 * c + 1]));
      const double a2 = std::abs(u.dot(frames[3 * c + 2]));
      worst = std::max(worst, a0 + std::max(std::max(a1, a2), half_sqrt2 * (a1 + a2)));
    }
    acc += worst + p[6];
  }
  return acc;
}

// Facet structure of the hulls, sphere and box sets apart (8 edges per
// contact: wrench k belongs to contact k / 8). A merged facet is simplicial
// when exactly 6 wrenches lie on it (within 1e-9 s); it is a join when each
// contact meets it in a vertex, an edge or its whole octagon and those
// pieces' dimensions + 1 sum to 6 (the generic case; box contacts on one face
// give larger coplanar pieces).
void PrintStructureTable() {
  std::printf(
      "\n| contacts | kind | sets | qhull merged facets median | simplicial median | non-join "
      "median | qhull triangulated median | fast final facets median | fast created median | "
      "fast us median | one scan per merged facet us median | one octagon support query per "
      "merged facet us median |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (int n : {3, 4, 6, 10, 16}) {
    const auto& pool = Pool(n);
    const std::vector<bool>& box = BoxFlags()[n];
    for (const bool kind : {false, true}) {
      std::vector<double> merged, simplicial, nonjoin, tri, fin, cre, tf, ts, to;
      for (size_t s = 0; s < pool.size(); ++s) {
        if (box[s] != kind) continue;
        const WrenchSet& w = pool[s];
        double scale = 0.0;
        for (const Vector6d& x : w) scale = std::max(scale, x.norm());
        const auto planes = QhullFacets(w, false);
        const auto tri_planes = QhullFacets(w, true);
        if (planes.empty() || tri_planes.empty()) continue;
        int simp = 0, nonj = 0;
        for (const auto& p : planes) {
          std::vector<int> on(n, 0);
          int total = 0;
          for (size_t k = 0; k < w.size(); ++k) {
            const double e = p[0] * w[k][0] + p[1] * w[k][1] + p[2] * w[k][2] + p[3] * w[k][3] +
                             p[4] * w[k][4] + p[5] * w[k][5] + p[6];
            if (std::abs(e) < 1e-9 * scale) {
              ++on[k / 8];
              ++total;
            }
          }
          int dims = 0;
          for (const int c : on) dims += std::min(c, 3);
          simp += total == 6;
          nonj += dims != 6;
        }
        merged.push_back(static_cast<double>(planes.size()));
        simplicial.push_back(simp);
        nonjoin.push_back(nonj);
        tri.push_back(static_cast<double>(tri_planes.size()));
        const auto r = graspx::planner::VolumeL1Fast(w);
        fin.push_back(r.facets);
        cre.push_back(r.facets_created);
        tf.push_back(1e6 * SecondsOf(FastVol, w, 5));
        for (const bool octagon : {false, true}) {
          double best = 1e30;
          for (int rep = 0; rep < 5; ++rep) {
            const auto t0 = std::chrono::steady_clock::now();
            g_sink = octagon ? OctagonSupportAll(planes, w) : ScanAll(planes, w);
            const auto t1 = std::chrono::steady_clock::now();
            best = std::min(best, std::chrono::duration<double>(t1 - t0).count());
          }
          (octagon ? to : ts).push_back(1e6 * best);
        }
        if (std::abs(OctagonSupportAll(planes, w) - ScanAll(planes, w)) > 1e-12 * planes.size()) {
          std::printf("octagon support query disagrees with the scan (%d contacts)\n", n);
        }
      }
      if (merged.empty()) continue;
      std::printf(
          "| %d | %s | %zu | %.0f | %.0f | %.0f | %.0f | %.0f | %.0f | %.1f | %.1f | %.1f |\n", n,
          kind ? "box" : "sphere", merged.size(), Median(merged), Median(simplicial),
          Median(nonjoin), Median(tri), Median(fin), Median(cre), Median(tf), Median(ts),
          Median(to));
    }
  }
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  // --no_table skips the per-set tables (e.g. to profile one benchmark),
  // --table=epsilon or --table=volume prints one of them only,
  // --table=structure the facet structure table (only on request).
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
  if (table == "structure") PrintStructureTable();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
