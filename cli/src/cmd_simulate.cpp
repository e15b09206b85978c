// Command `simulate`: one grasp of an object by a hand from one approach,
// kinematic (default) or dynamic (--dynamic: Bullet + the seed's tactile
// controller, optional --log CSV), with its contacts and quality; optionally
// exported as a mesh.
#include <chrono>
#include <cstdio>
#include <memory>
#include <stdexcept>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "graspx/cli/command.h"
#include "graspx/cli/common.h"
#include "graspx/cli/experience.h"
#include "graspx/dynamics/execute.h"
#include "graspx/hands/library.h"
#include "graspx/planner/grasp_simulator.h"

namespace graspx::cli {
namespace {

struct SimulateOptions {
  std::string object;
  std::string model = "full";
  std::string units = "m";
  std::string hand;
  std::string grasp;
  std::string approach;
  std::string pose = "0,0,0";
  std::string export_path;
  double tolerance = 1e-4;
  int cone_edges = 8;
  bool json = false;
  bool dynamic = false;
  std::string controller = "graspx";
  std::string log_path;
  bool lift = false;
  double force = 5.0;
};

Runner SetupSimulate(CLI::App& app) {
  auto opt = std::make_shared<SimulateOptions>();
  app.add_option("--object", opt->object, "built-in name, mesh file or object description JSON")
      ->required();
  app.add_option("--model", opt->model, "object model: full (default) or primitive");
  app.add_option("--units", opt->units, "units of a mesh file: m (default) or mm");
  app.add_option("--hand", opt->hand, "hand: barrett or robonaut (or a .hand.json)")->required();
  app.add_option("--grasp", opt->grasp, "grasp type of the hand (see graspx hands)")->required();
  app.add_option("--approach", opt->approach,
                 "THETA,PHI,PSI[,D]: approach direction angles and roll (rad), retract (m)")
      ->required();
  app.add_option("--pose", opt->pose, "planar object pose X,Y,YAW on the table (m, m, rad)");
  app.add_option("--tolerance", opt->tolerance, "contact tolerance (m), default 1e-4");
  app.add_option("--cone-edges", opt->cone_edges, "friction pyramid edges, default 8");
  app.add_option("--export", opt->export_path,
                 "write hand, object and table at the final grasp as a mesh (.obj .ply .stl .glb)");
  app.add_flag("--json", opt->json, "print JSON");
  app.add_flag("--dynamic", opt->dynamic,
               "simulate dynamically (Bullet, tactile grasp controller) instead of kinematically");
  app.add_option(
      "--log", opt->log_path,
      "with --dynamic: write the controller log (t, grasp_force, x2..x4, joints) as CSV");
  app.add_flag("--lift", opt->lift, "with --dynamic: lift test (raise the hand 5 cm)");
  app.add_option("--force", opt->force, "with --dynamic: desired grasp force (N), default 5");
  app.add_option("--controller", opt->controller,
                 "with --dynamic: control law, graspx (default: the seed's law with graspx's "
                 "documented additions) or seed (the seed's pure P law)");
  return [opt]() {
    if (!opt->log_path.empty() && !opt->dynamic)
      throw std::invalid_argument("--log needs --dynamic");
    if (opt->lift && !opt->dynamic) throw std::invalid_argument("--lift needs --dynamic");
    if (opt->controller != "seed" && opt->controller != "graspx")
      throw std::invalid_argument("--controller '" + opt->controller + "': must be seed or graspx");
    if (opt->controller != "graspx" && !opt->dynamic)
      throw std::invalid_argument("--controller needs --dynamic");
    if (!(opt->force > 0) || !(opt->force <= 1000))
      throw std::invalid_argument("--force must be in (0, 1000] N");
    const std::vector<double> a = ParseNumbers("--approach", opt->approach, 3, true);
    const std::vector<double> pose = ParseNumbers("--pose", opt->pose, 3);
    const objects::Object object = LoadObjectArg(opt->object, opt->model, opt->units);
    const hands::HandModel hand = hands::LoadHand(opt->hand);
    const hands::GraspType& grasp = hand.FindGraspType(opt->grasp);
    planner::Approach approach;
    approach.theta = a[0];
    approach.phi = a[1];
    approach.psi = a[2];
    approach.retract = a.size() > 3 ? a[3] : 0.0;
    if (approach.retract < 0) throw std::invalid_argument("--approach: retract D must be >= 0");
    if (grasp.kind == hands::GraspType::Kind::kPower && approach.retract != 0) {
      Warn("the retract distance is ignored for the power grasp '" + grasp.name + "'");
      approach.retract = 0;
    }
    if (!(opt->tolerance > 0) || opt->tolerance > 0.01) {
      throw std::invalid_argument("--tolerance must be in (0, 0.01] m");
    }
    if (opt->cone_edges < 3 || opt->cone_edges > 64) {
      throw std::invalid_argument("--cone-edges must be in 3..64");
    }
    planner::SimulationOptions so;
    so.contact_tolerance = opt->tolerance;
    so.cone_edges = opt->cone_edges;
    const planner::GraspSimulator sim(object, hand, so);
    const auto t0 = std::chrono::steady_clock::now();
    planner::GraspOutcome out;
    dynamics::DynamicOutcome dyn;
    dynamics::DynamicOptions dopt;
    dopt.cone_edges = opt->cone_edges;
    dopt.lift_test = opt->lift;
    dopt.desired_force = opt->force;
    dopt.controller = dynamics::ParseControlLaw(opt->controller);
    if (opt->dynamic) {
      const Eigen::Isometry3d X_OH_start = sim.PregraspPose(grasp, approach);
      dynamics::GraspLog log;
      dyn = dynamics::ExecuteGrasp(object, hand, grasp, X_OH_start, approach.retract, dopt,
                                   opt->log_path.empty() ? nullptr : &log);
      if (!opt->log_path.empty()) log.WriteCsv(opt->log_path);
      out = dynamics::ToGraspOutcome(dyn, X_OH_start);
    } else {
      out = sim.Simulate(grasp, approach);
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const Eigen::Isometry3d X_WO = PlanarPose(pose[0], pose[1], pose[2]);
    if (!opt->export_path.empty()) {
      geometry::TriangleMesh scene = HandMesh(hand, out.joints, X_WO * out.X_OH);
      AppendMesh(&scene, ObjectMesh(object, X_WO));
      AppendMesh(&scene, TableMesh(pose[0], pose[1], 0.0));
      ExportMesh(scene, opt->export_path);
    }
    nlohmann::json doc = OutcomeJson(out, hand, X_WO);
    doc["object"] = object.name();
    doc["model"] = object.model();
    doc["hand"] = hand.name();
    doc["grasp"] = grasp.name;
    doc["kind"] = hands::KindName(grasp.kind);
    doc["approach"] = {{"theta", approach.theta},
                       {"phi", approach.phi},
                       {"psi", approach.psi},
                       {"retract", approach.retract}};
    doc["mode"] = opt->dynamic ? "dynamic" : "kinematic";
    doc["wall_time"] = seconds;
    if (opt->dynamic) {
      doc["sim_time"] = dyn.sim_time;
      doc["final_grasp_force"] = dyn.final_grasp_force;
      doc["object_displacement"] = dyn.object_displacement;
      doc["max_penetration"] = dyn.max_penetration;
      if (opt->lift) doc["lifted"] = dyn.lifted;
      if (!opt->log_path.empty()) doc["log"] = opt->log_path;
    }
    if (opt->json) {
      PrintJson(doc);
    } else {
      std::printf("%s %s (%s) with %s %s: %s\n", object.name().c_str(), object.model().c_str(),
                  doc["kind"].get<std::string>().c_str(), hand.name().c_str(), grasp.name.c_str(),
                  doc["status"].get<std::string>().c_str());
      std::printf("  epsilon_l1 %.6g   volume_l1 %.6g   contacts %zu   %.2f ms\n",
                  out.quality.epsilon_l1, out.quality.volume_l1, out.contacts.size(),
                  seconds * 1e3);
      if (opt->dynamic) {
        std::printf(
            "  dynamic: sim_time %.3f s   wall_time %.3f s   final_grasp_force %.3f N   "
            "object_displacement %.4f m%s\n",
            dyn.sim_time, seconds, dyn.final_grasp_force, dyn.object_displacement,
            opt->lift ? (dyn.lifted ? "   lifted" : "   not lifted") : "");
      }
      for (const auto& c : doc["contacts"]) {
        std::printf("  %-16s p_O = (%+.4f, %+.4f, %+.4f)  n_O = (%+.3f, %+.3f, %+.3f)  mu %.2f\n",
                    c["link"].get<std::string>().c_str(), c["position"][0].get<double>(),
                    c["position"][1].get<double>(), c["position"][2].get<double>(),
                    c["normal"][0].get<double>(), c["normal"][1].get<double>(),
                    c["normal"][2].get<double>(), c["mu"].get<double>());
      }
    }
    return 0;
  };
}

GRASPX_REGISTER_COMMAND("simulate",
                        "simulate one grasp (kinematic, or --dynamic) and evaluate its quality",
                        SetupSimulate);

}  // namespace
}  // namespace graspx::cli
