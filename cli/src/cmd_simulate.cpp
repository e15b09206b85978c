// Command `simulate`: one grasp of an object by a hand from one approach,
// kinematic (default) or dynamic (--dynamic); see experience/simulate.h.
#include <cstdio>
#include <memory>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "graspx/cli/command.h"
#include "graspx/cli/flags.h"
#include "graspx/experience/simulate.h"

namespace graspx::cli {
namespace {

struct SimulateArgs {
  experience::SimulateRequest request;
  std::string approach;
  std::string pose = "0,0,0";
  std::string pose_error = "0,0,0";
  bool json = false;
};

void PrintSimulation(const experience::SimulateResult& r, const nlohmann::json& doc) {
  std::printf("%s %s (%s) with %s %s: %s\n", r.object.name().c_str(), r.object.model().c_str(),
              doc["kind"].get<std::string>().c_str(), r.hand.name().c_str(), r.grasp.name.c_str(),
              doc["status"].get<std::string>().c_str());
  std::printf("  epsilon_l1 %.6g   volume_l1 %.6g   contacts %zu   %.2f ms\n",
              r.outcome.quality.epsilon_l1, r.outcome.quality.volume_l1, r.outcome.contacts.size(),
              r.wall_time * 1e3);
  if (r.dynamic) {
    std::printf(
        "  dynamic: sim_time %.3f s   wall_time %.3f s   final_grasp_force %.3f N   "
        "object_displacement %.4f m%s\n",
        r.dynamic->sim_time, r.wall_time, r.dynamic->final_grasp_force,
        r.dynamic->object_displacement,
        r.lift ? (r.dynamic->lifted ? "   lifted" : "   not lifted") : "");
  }
  for (const auto& c : doc["contacts"]) {
    std::printf("  %-16s p_O = (%+.4f, %+.4f, %+.4f)  n_O = (%+.3f, %+.3f, %+.3f)  mu %.2f\n",
                c["link"].get<std::string>().c_str(), c["position"][0].get<double>(),
                c["position"][1].get<double>(), c["position"][2].get<double>(),
                c["normal"][0].get<double>(), c["normal"][1].get<double>(),
                c["normal"][2].get<double>(), c["mu"].get<double>());
  }
}

Runner SetupSimulate(CLI::App& app) {
  auto opt = std::make_shared<SimulateArgs>();
  experience::SimulateRequest& q = opt->request;
  AddObjectFlags(app, &q.object, true);
  AddHandFlag(app, &q.hand, true);
  AddGraspFlag(app, &q.grasp, true);
  app.add_option("--approach", opt->approach,
                 "THETA,PHI,PSI[,D]: approach direction angles and roll (rad), retract (m)")
      ->required();
  app.add_option("--pose", opt->pose, "planar object pose X,Y,YAW on the table (m, m, rad)");
  app.add_option("--pose-error", opt->pose_error,
                 "DX,DY,YAW: the object lies displaced by this planar error (m, m, rad) from "
                 "where the grasp was planned (one robustness trial)");
  AddContactFlags(app, &q.tolerance, &q.cone_edges);
  app.add_option("--export", q.export_path,
                 "write hand, object and table at the final grasp as a mesh (.obj .ply .stl .glb)");
  AddJsonFlag(app, &opt->json);
  app.add_flag("--dynamic", q.dynamic,
               "simulate dynamically (Bullet, tactile grasp controller) instead of kinematically");
  app.add_option(
      "--log", q.log_path,
      "with --dynamic: write the controller log (t, grasp_force, x2..x4, joints) as CSV");
  app.add_flag("--lift", q.lift, "with --dynamic: lift test (raise the hand 5 cm)");
  app.add_option("--force", q.force, "with --dynamic: desired grasp force (N), default 5");
  AddControllerFlag(app, &q.controller);
  AddStepFlag(app, &q.step);
  return [opt]() {
    experience::SimulateRequest request = opt->request;
    request.approach = ParseNumbers("--approach", opt->approach, 3, true);
    const std::vector<double> pose = ParseNumbers("--pose", opt->pose, 3);
    request.pose = {pose[0], pose[1], pose[2]};
    const std::vector<double> error = ParseNumbers("--pose-error", opt->pose_error, 3);
    request.pose_error = {error[0], error[1], error[2]};
    const experience::SimulateResult r = experience::Simulate(request, CliReporter());
    const nlohmann::json doc = experience::ToJson(r);
    if (opt->json) {
      PrintJson(doc);
    } else {
      PrintSimulation(r, doc);
    }
    return 0;
  };
}

}  // namespace

GRASPX_REGISTER_COMMAND("simulate",
                        "simulate one grasp (kinematic, or --dynamic) and evaluate its quality",
                        SetupSimulate);

}  // namespace graspx::cli
