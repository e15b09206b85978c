// graspx_dynamic_agreement: kinematic vs dynamic agreement of one object x
// hand x power grasp type (docs/dynamics.md, "Kinematic vs dynamic
// agreement"). Sweeps the default approach grid kinematically, takes the
// `top` best force-closure grasps by epsilon_l1 (ties by grid index), and
// executes each dynamically from its pre-grasp pose, judged by both contact
// rules (judgement.h). With --approaches, every approach that touched the
// object kinematically is also executed up to the end of its dynamic
// approach (close and settle times 0), counting those that end as
// no_contact or table_collision. --trace K prints the closing of the K-th
// best grasp instead.
//
// Usage: graspx_dynamic_agreement OBJECT MODEL HAND GRASP [--top N]
//          [--threads T] [--approaches] [--tolerance M]
//          [--trace K] [--no-thumb] [--link-force] [--drive-all] [--kp K] [--ramp S] [--force N]
//          [solver flags: --iterations N ... --armature I, --multibody]
// Output: one line per best grasp, then a summary line. Deterministic for
// any thread count.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "graspx/dynamics/execute.h"
#include "graspx/hands/library.h"
#include "graspx/objects/library.h"
#include "graspx/planner/approach.h"
#include "graspx/planner/grasp_simulator.h"

namespace {

using namespace graspx;

void ParallelFor(int n, int threads, const std::function<void(int)>& job) {
  std::atomic<int> next{0};
  std::vector<std::thread> pool;
  for (int t = 0; t < std::max(1, threads); ++t)
    pool.emplace_back([&] {
      for (int i = next++; i < n; i = next++) job(i);
    });
  for (auto& th : pool) th.join();
}

std::string LinkCounts(const hands::HandModel& hand,
                       const std::vector<planner::GraspContact>& contacts) {
  std::map<int, int> count;
  for (const auto& c : contacts) ++count[c.link];
  std::string s;
  for (const auto& [l, n] : count)
    s += (s.empty() ? "" : ",") + hand.link(l).name + ":" + std::to_string(n);
  return s.empty() ? "-" : s;
}

struct Dynamic {
  dynamics::DynamicOutcome regions, bullet;
  std::vector<double> pads;  // filtered pad forces at the judgement (N)
};

/// The closing of one grasp: every 50 ms the pad forces and the joints of
/// the log, and the object's displacement when the closing is cut there.
void Trace(const planner::GraspSimulator& sim, const hands::GraspType& grasp,
           const planner::Approach& a, const dynamics::DynamicOptions& base) {
  const Eigen::Isometry3d X = sim.PregraspPose(grasp, a);
  dynamics::GraspLog log;
  const dynamics::DynamicOutcome full = dynamics::ExecuteGrasp(sim, grasp, X, 0.0, base, &log);
  std::printf("approach (%.3f,%.3f,%.3f) -> %s; sensors:", a.theta, a.phi, a.psi,
              planner::StatusName(full.status).c_str());
  for (const auto& n : log.sensor_names) std::printf(" %s", n.c_str());
  std::printf("\njoints:");
  for (const auto& n : log.joint_names) std::printf(" %s", n.c_str());
  std::printf("\n");
  double t0 = -1;
  for (const auto& r : log.rows) {
    if (r.phase != 1) continue;
    if (t0 < 0) t0 = r.t;
    const long ms = std::lround(1e3 * (r.t - t0));
    if (ms % 50 != 0) continue;
    std::printf("t %.2f f2 %.2f des %.2f pads", r.t - t0, r.grasp_force, r.grasp_force_des);
    for (int s = 0; s < r.tactile.size(); ++s) std::printf(" %.2f", r.tactile(s));
    std::printf(" q");
    for (int j = 0; j < r.joints.size(); ++j) std::printf(" %.2f", r.joints(j));
    std::printf("\n");
  }
  for (double tc : {0.1, 0.2, 0.3, 0.5, 0.75, 1.0, 1.5, 2.0}) {
    dynamics::DynamicOptions opt = base;
    opt.close_time = tc;
    opt.settle_time = 0.0;
    const dynamics::DynamicOutcome o = dynamics::ExecuteGrasp(sim, grasp, X, 0.0, opt);
    std::string links;
    for (const auto& c : o.contacts) {
      links += ' ';
      links += sim.hand().link(c.link).name;
    }
    std::printf("close %.2f s: disp %.1f mm, contacts%s\n", tc, 1e3 * o.object_displacement,
                links.c_str());
  }
}

/// Parses one solver-setting flag at argv[*i] into `opt` (docs/dynamics.md,
/// "Solver settings"); false if argv[*i] is not one.
bool ParseSolverFlag(int argc, char** argv, int* i, dynamics::DynamicOptions* opt) {
  const std::string a = argv[*i];
  const bool value = *i + 1 < argc;
  if (a == "--iterations" && value) {
    opt->solver_iterations = std::atoi(argv[++*i]);
  } else if (a == "--step" && value) {
    opt->step = std::atof(argv[++*i]);
  } else if (a == "--friction-directions" && value) {
    opt->friction_directions = std::atoi(argv[++*i]);
  } else if (a == "--contact-erp" && value) {
    opt->contact_erp = std::atof(argv[++*i]);
  } else if (a == "--joint-erp" && value) {
    opt->joint_erp = std::atof(argv[++*i]);
  } else if (a == "--split-impulse") {
    opt->split_impulse = true;
  } else if (a == "--warm-starting" && value) {
    opt->warm_starting = std::atof(argv[++*i]);
  } else if (a == "--armature" && value) {
    opt->joint_armature = std::atof(argv[++*i]);
  } else if (a == "--multibody") {
    opt->hand_dynamics = dynamics::HandDynamics::kMultiBody;
  } else {
    return false;
  }
  return true;
}

/// The physics figures of the best grasps' executions (region rule): the
/// deepest object penetration, the object's displacement, the cost.
void PrintPhysics(const std::vector<Dynamic>& dyn) {
  if (dyn.empty()) return;
  std::vector<double> pen, fin, disp;
  double wall = 0, simulated = 0, drift = 0, axis_drift = 0;
  for (const Dynamic& d : dyn) {
    drift = std::max(drift, d.regions.max_joint_drift);
    axis_drift = std::max(axis_drift, d.regions.max_joint_axis_drift);
    pen.push_back(1e3 * d.regions.max_penetration);
    fin.push_back(1e3 * d.regions.final_penetration);
    disp.push_back(1e3 * d.regions.object_displacement);
    wall += d.regions.wall_time;
    simulated += d.regions.sim_time;
  }
  std::sort(pen.begin(), pen.end());
  std::sort(fin.begin(), fin.end());
  std::sort(disp.begin(), disp.end());
  const auto median = [](const std::vector<double>& v) {
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  };
  std::printf(
      "; peak penetration median %.2f max %.2f mm; final median %.2f max %.2f mm; displacement "
      "median %.1f max %.1f mm; cost %.0f ms per s simulated; joint drift max %.3f mm, %.4f rad",
      median(pen), pen.back(), median(fin), fin.back(), median(disp), disp.back(),
      1e3 * wall / std::max(simulated, 1e-9), 1e3 * drift, axis_drift);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 5) {
    std::fprintf(stderr,
                 "usage: %s OBJECT MODEL HAND GRASP [--top N] [--threads T] [--approaches] "
                 "[--tolerance M] [--no-thumb] [--link-force] [--drive-all] [--kp K] [--ramp S] "
                 "[--force N] [--regions-only] [--iterations N] [--step S] "
                 "[--friction-directions 1|2] [--contact-erp E] "
                 "[--joint-erp E] [--split-impulse] [--warm-starting F] [--armature I] "
                 "[--multibody]\n",
                 argv[0]);
    return 2;
  }
  int top = 10, threads = 2, trace = 0;
  bool approaches = false, no_thumb = false, regions_only = false;
  dynamics::DynamicOptions base;  // the options of every closing run
  double tolerance = 0.0;
  for (int i = 5; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--top" && i + 1 < argc) {
      top = std::atoi(argv[++i]);
    } else if (a == "--threads" && i + 1 < argc) {
      threads = std::atoi(argv[++i]);
    } else if (a == "--trace" && i + 1 < argc) {
      trace = std::atoi(argv[++i]);
    } else if (a == "--link-force") {
      base.link_force = true;
    } else if (a == "--drive-all") {
      base.drive_all_dofs = true;
    } else if (a == "--no-thumb") {
      no_thumb = true;
    } else if (a == "--kp" && i + 1 < argc) {
      base.kp = std::atof(argv[++i]);
    } else if (a == "--ramp" && i + 1 < argc) {
      base.ramp_time = std::atof(argv[++i]);
    } else if (a == "--force" && i + 1 < argc) {
      base.desired_force = std::atof(argv[++i]);
    } else if (a == "--regions-only") {
      regions_only = true;
    } else if (ParseSolverFlag(argc, argv, &i, &base)) {
    } else if (a == "--approaches") {
      approaches = true;
    } else if (a == "--tolerance" && i + 1 < argc) {
      tolerance = std::atof(argv[++i]);
    } else {
      std::fprintf(stderr, "graspx: error: unknown argument '%s'\n", a.c_str());
      return 2;
    }
  }
  const objects::Object object = objects::LoadObject(argv[1], argv[2]);
  const hands::HandModel& hand = hands::BuiltinHand(argv[3]);
  hands::GraspType grasp = hand.FindGraspType(argv[4]);
  if (no_thumb) grasp.thumb.clear();
  const planner::GraspSimulator sim(object, hand);
  const std::vector<planner::Approach> grid = planner::ApproachGrid::Default(false).All();
  std::vector<planner::GraspOutcome> kin(grid.size());
  ParallelFor(static_cast<int>(grid.size()), threads,
              [&](int i) { kin[i] = sim.Simulate(grasp, grid[i]); });
  std::vector<int> touched, fc;
  for (int i = 0; i < static_cast<int>(grid.size()); ++i) {
    const auto st = kin[i].status;
    if (st == planner::GraspStatus::kForceClosure || st == planner::GraspStatus::kNoForceClosure)
      touched.push_back(i);
    if (st == planner::GraspStatus::kForceClosure) fc.push_back(i);
  }
  std::stable_sort(fc.begin(), fc.end(), [&](int a, int b) {
    return kin[a].quality.epsilon_l1 > kin[b].quality.epsilon_l1;
  });
  if (static_cast<int>(fc.size()) > top) fc.resize(top);

  if (trace > 0 && trace <= static_cast<int>(fc.size())) {
    Trace(sim, grasp, grid[fc[trace - 1]], base);
    return 0;
  }
  std::vector<Dynamic> dyn(fc.size());
  ParallelFor(static_cast<int>(fc.size()), threads, [&](int k) {
    const Eigen::Isometry3d X = sim.PregraspPose(grasp, grid[fc[k]]);
    dynamics::DynamicOptions opt = base;
    opt.judgement_tolerance = tolerance;
    dynamics::GraspLog log;
    dyn[k].regions = dynamics::ExecuteGrasp(sim, grasp, X, 0.0, opt, &log);
    if (!log.rows.empty())
      for (int s = 0; s < log.rows.back().tactile.size(); ++s)
        dyn[k].pads.push_back(log.rows.back().tactile(s));
    if (regions_only) return;
    opt.judgement = dynamics::JudgementContacts::kBulletPoints;
    dyn[k].bullet = dynamics::ExecuteGrasp(sim, grasp, X, 0.0, opt);
  });
  int held_regions = 0, held_bullet = 0;
  for (std::size_t k = 0; k < fc.size(); ++k) {
    const planner::Approach& a = grid[fc[k]];
    const Dynamic& d = dyn[k];
    held_regions += d.regions.force_closure;
    held_bullet += d.bullet.force_closure;
    std::string pads;
    for (double f : d.pads) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%s%.2f", pads.empty() ? "" : "/", f);
      pads += buf;
    }
    std::printf(
        "%2zu (%.3f,%.3f,%.3f) kin eps %.4f [%s] | regions %s eps %.4f [%s] | bullet %s eps "
        "%.4f [%s] | f2 %.2f N pads %s | disp %.1f mm pen %.2f / %.2f mm table %d drift %.3f mm\n",
        k + 1, a.theta, a.phi, a.psi, kin[fc[k]].quality.epsilon_l1,
        LinkCounts(hand, kin[fc[k]].contacts).c_str(),
        planner::StatusName(d.regions.status).c_str(), d.regions.epsilon_l1,
        LinkCounts(hand, d.regions.contacts).c_str(), planner::StatusName(d.bullet.status).c_str(),
        d.bullet.epsilon_l1, LinkCounts(hand, d.bullet.contacts).c_str(),
        d.regions.final_grasp_force, pads.c_str(), 1e3 * d.regions.object_displacement,
        1e3 * d.regions.max_penetration, 1e3 * d.regions.final_penetration,
        d.regions.table_contact ? 1 : 0, 1e3 * d.regions.max_joint_drift);
  }
  std::printf(
      "%s %s %s %s: kinematic contact %zu, force closure %d; best %zu held: regions %d, "
      "bullet points %s",
      argv[1], argv[2], argv[3], argv[4], touched.size(),
      static_cast<int>(std::count_if(kin.begin(), kin.end(),
                                     [](const planner::GraspOutcome& o) {
                                       return o.status == planner::GraspStatus::kForceClosure;
                                     })),
      fc.size(), held_regions, regions_only ? "-" : std::to_string(held_bullet).c_str());
  PrintPhysics(dyn);
  if (approaches) {
    std::vector<planner::GraspStatus> end(touched.size());
    ParallelFor(static_cast<int>(touched.size()), threads, [&](int k) {
      dynamics::DynamicOptions opt = base;
      opt.close_time = opt.settle_time = 0.0;
      end[k] =
          dynamics::ExecuteGrasp(sim, grasp, sim.PregraspPose(grasp, grid[touched[k]]), 0.0, opt)
              .status;
    });
    const auto n = [&](planner::GraspStatus s) { return std::count(end.begin(), end.end(), s); };
    std::printf("; of the kinematic contacts, dynamic no_contact %ld, table_collision %ld",
                static_cast<long>(n(planner::GraspStatus::kNoContact)),
                static_cast<long>(n(planner::GraspStatus::kTableCollision)));
  }
  std::printf("\n");
  return 0;
}
