// Command `query`: the best applicable stored grasps of a scene's target
// (interface.md, "Scene file of graspx query"; docs/query.md); see
// experience/query.h.
#include <cmath>
#include <cstdio>
#include <memory>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "graspx/cli/command.h"
#include "graspx/cli/flags.h"
#include "graspx/experience/query.h"

namespace graspx::cli {
namespace {

void PrintQuery(const experience::QueryResult& r) {
  const Eigen::Vector3d p_WO = r.X_WO.translation();
  std::printf("target %s (%s/%s) at (%.3f, %.3f), metric %s, rank %s\n", r.target.c_str(),
              r.object.c_str(), r.model.c_str(), p_WO.x(), p_WO.y(), r.metric.c_str(),
              r.rank.c_str());
  std::printf("stored %lld, candidates (force closure) %lld, considered %lld%s\n", r.stored,
              r.candidates, r.considered, r.exhaustive ? "" : " (stopped after --top)");
  std::printf("rejected: not_force_closure %lld, collision %lld, out_of_reach %lld\n",
              r.not_force_closure, r.collision, r.out_of_reach);
  if (r.grasps.empty()) {
    std::printf("no applicable grasp\n");
    return;
  }
  std::printf("%-4s %-9s %-18s %7s %7s %7s %7s %-10s %10s  %s\n", "#", "hand", "grasp", "theta",
              "phi", "psi", "retract", "metric", "quality", "palm position (world, m)");
  for (std::size_t i = 0; i < r.grasps.size(); ++i) {
    const experience::QueryGrasp& g = r.grasps[i];
    const Eigen::Vector3d p = g.X_WP.translation();
    std::printf("%-4zu %-9s %-18s %7.3f %7.3f %7.3f %7.3f %-10s %10.4g  (%.3f, %.3f, %.3f)\n",
                i + 1, g.hand.c_str(), g.grasp.c_str(), g.record.theta, g.record.phi, g.record.psi,
                g.record.retract, r.metric.c_str(),
                std::isfinite(g.quality) ? g.quality : std::nan(""), p.x(), p.y(), p.z());
  }
}

Runner SetupQuery(CLI::App& app) {
  struct Options {
    experience::QueryRequest request;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  experience::QueryRequest& q = opt->request;
  AddDbFlag(app, &q.db, "experience database file");
  app.add_option("--scene", q.scene, "scene JSON file (interface.md)")->required();
  app.add_option("--top", q.top, "number of grasps to return (default 5)");
  app.add_option("--rank", q.rank,
                 "quality (the grasp type's metric, default) or robust (stored robustness "
                 "first, then the metric)");
  app.add_option("--metric", q.metric,
                 "auto (default: epsilon_l1 for power, volume_l1 for precision grasps; "
                 "epsilon_l1 when both kinds are searched), epsilon_l1 or volume_l1");
  app.add_option("--human", q.human,
                 "human grasp type (Table I, e.g. \"Power Sphere\") mapped to the hand's type");
  app.add_option("--mode", q.mode, "stored grasps of this mode: kinematic (default) or dynamic");
  app.add_option("--clearance", q.clearance,
                 "the hand collides within this distance (m) of an obstacle, default 1e-4");
  app.add_option("--export", q.export_path,
                 "write the scene with the best grasp as a mesh file (.obj .ply .stl .glb .gltf)");
  app.add_flag("--all", q.all,
               "test every candidate (exact rejection counts) instead of stopping at --top");
  AddJsonFlag(app, &opt->json, "print one JSON document");
  return [opt]() {
    const experience::QueryResult r = experience::RunQuery(opt->request, CliReporter());
    if (opt->json) {
      PrintJson(experience::ToJson(r));
    } else {
      PrintQuery(r);
    }
    return 0;
  };
}

GRASPX_REGISTER_COMMAND("query", "best applicable stored grasps of a scene's target", SetupQuery);

}  // namespace
}  // namespace graspx::cli
