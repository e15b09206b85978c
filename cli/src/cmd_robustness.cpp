// Command `robustness`: success rate of the best stored grasps of an object x
// hand x grasp type under simulated pose-estimation errors (the seed's
// section VII-B), optionally with each grasp's rotation error tolerance
// (Table II); see experience/robustness.h and docs/robustness.md.
#include <cstdio>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "graspx/cli/command.h"
#include "graspx/cli/flags.h"
#include "graspx/experience/robustness.h"

namespace graspx::cli {
namespace {

using experience::kPi;

void PrintGrasps(const experience::RobustnessResult& r) {
  std::printf("  %-5s %7s %7s %7s %8s %11s %9s", "rank", "theta", "phi", "psi", "retract",
              r.metric.c_str(), "success");
  if (r.request.rotations) std::printf(" %10s %10s %10s", "rot (rad)", "rot+", "rot-");
  std::printf("\n");
  for (std::size_t g = 0; g < r.records.size(); ++g) {
    const auto& rec = r.records[g];
    const auto& s = r.report.grasps[g];
    std::printf("  %-5zu %7.4f %7.4f %7.4f %8.4f %11.5g %4d/%-4d", g, rec.theta, rec.phi, rec.psi,
                rec.retract, r.precision ? rec.volume_l1 : rec.epsilon_l1, s.successes, s.trials);
    if (s.rotation_tested) {
      std::printf(" %10.4f %10.4f %10.4f", s.rotation.tolerance, s.rotation.positive,
                  s.rotation.negative);
    }
    std::printf("\n");
  }
}

void PrintRobustness(const experience::RobustnessResult& r, const nlohmann::json& doc) {
  const experience::RobustnessRequest& q = r.request;
  std::printf("%s %s%s with %s %s (%s, %s): %zu grasps tested, %d trials per level, seed %lld\n",
              r.object.c_str(), r.model.c_str(),
              r.execute_model != r.model ? (" (executed on " + r.execute_model + ")").c_str() : "",
              r.hand.c_str(), r.grasp.c_str(), r.kind.c_str(), q.dynamic ? "dynamic" : "kinematic",
              r.records.size(), q.trials, q.seed);
  std::printf("  %10s  %7s  %9s  %12s\n", "error (m)", "trials", "successes", "success rate");
  for (const auto& l : r.report.levels) {
    std::printf("  %10.4f  %7d  %9d  %12.3f\n", l.error, l.trials, l.successes, l.success_rate);
  }
  PrintGrasps(r);
  if (q.rotations) {
    const double best = doc["rotation_tolerance"].get<double>();
    std::printf(
        "  rotation tolerance of the best grasp: %.4f rad (%.1f deg); most tolerant: "
        "rank %d, %.4f rad\n",
        best, best * 180 / kPi, doc["rotation_tolerance_max_rank"].get<int>(),
        doc["rotation_tolerance_max"].get<double>());
  }
  std::printf("  %.2f s on %d threads%s\n", r.seconds, r.threads,
              r.stored_robustness
                  ? (", robustness stored for " + std::to_string(r.stored) + " grasps").c_str()
                  : "");
}

struct RobustnessArgs {
  experience::RobustnessRequest request;
  std::string errors = "0,0.01,0.02,0.03,0.04";
  bool no_store = false;
  bool json = false;
};

void AddRobustnessFlags(CLI::App& app, RobustnessArgs* a) {
  experience::RobustnessRequest& q = a->request;
  app.add_option("--execute-model", q.execute_model,
                 "object model the grasps are executed on (default: --model), e.g. plan on "
                 "primitive and execute on full");
  app.add_option("--top", q.top,
                 "test the K best stored force-closure grasps (default 50; epsilon_l1 ranks power "
                 "grasps, volume_l1 precision grasps)");
  app.add_option("--errors", a->errors,
                 "translation error lengths (m), comma-separated (default 0,0.01,0.02,0.03,0.04)");
  app.add_option("--trials", q.trials,
                 "trials per error level, round-robin over the tested grasps (default 50)");
  app.add_flag("--rotations", q.rotations, "also find each grasp's rotation error tolerance (rad)");
  app.add_option("--rotation-step", q.rotation_step,
                 "yaw error step of the rotation search (rad, default pi/180)");
  app.add_option("--max-rotation", q.max_rotation, "largest yaw error tried (rad, default pi)");
  app.add_option("--seed", q.seed, "seed of the random error directions (default 1)");
  AddThreadsFlag(app, &q.threads);
  app.add_option("--csv", q.csv, "write the levels and per-grasp results as CSV");
  app.add_option("--svg", q.svg, "write a chart of success rate against error as SVG");
  app.add_flag("--dynamic", q.dynamic,
               "execute every trial with the Bullet dynamics and the tactile grasp controller "
               "(success: force closure after the settle time)");
  app.add_flag("--lift", q.lift,
               "with --dynamic: success also needs the object to rise with the lifted hand");
  AddControllerFlag(app, &q.controller);
  AddStepFlag(app, &q.step);
  app.add_flag("--no-store", a->no_store,
               "do not store each tested grasp's success rate in the database's robustness column");
  app.add_flag("--details", q.details,
               "JSON: also list every trial (level, grasp rank, direction, offset, status)");
}

Runner SetupRobustness(CLI::App& app) {
  auto opt = std::make_shared<RobustnessArgs>();
  experience::RobustnessRequest& q = opt->request;
  AddDbFlag(app, &q.db, "experience database (SQLite file) holding the grasps");
  AddObjectFlags(app, &q.object, true, "object model the grasps were planned on (default full)");
  AddHandFlag(app, &q.hand, true);
  AddGraspFlag(app, &q.grasp, true);
  AddRobustnessFlags(app, opt.get());
  AddJsonFlag(app, &opt->json);
  return [opt]() -> int {
    experience::RobustnessRequest request = opt->request;
    request.errors = ParseNumberList("--errors", opt->errors);
    request.store = !opt->no_store;
    const experience::RobustnessResult r = experience::RunRobustness(request, CliReporter());
    const nlohmann::json doc = experience::ToJson(r);
    if (opt->json) {
      PrintJson(doc);
    } else {
      PrintRobustness(r, doc);
    }
    return 0;
  };
}

}  // namespace

GRASPX_REGISTER_COMMAND("robustness",
                        "success rate of stored grasps under object pose errors (and rotation "
                        "error tolerance)",
                        SetupRobustness);

}  // namespace graspx::cli
