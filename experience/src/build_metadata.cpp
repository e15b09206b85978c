#include "build_metadata.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "graspx/dynamics/execute.h"
#include "graspx/experience/json_fields.h"

namespace graspx::experience::internal {
namespace {

using nlohmann::json;

/// All build parameters (table `builds`, column parameters_json).
json Parameters(const BuildPlan& plan, const Sweep& sweep) {
  const planner::ApproachGrid& grid = sweep.grid;
  json parameters =
      json{{"grid", grid.ToString()},
           {"theta", {{"count", grid.n_theta}, {"min", 0.0}, {"max", M_PI}}},
           {"phi", {{"count", grid.n_phi}, {"min", 0.0}, {"step", 2 * M_PI / grid.n_phi}}},
           {"psi", {{"count", grid.n_psi}, {"min", 0.0}, {"step", 2 * M_PI / grid.n_psi}}},
           {"retract",
            {{"count", grid.n_retract},
             {"min", grid.precision ? grid.retract_min : 0.0},
             {"step", grid.precision ? grid.retract_step : 0.0}}},
           {"contact_tolerance", plan.options.contact_tolerance},
           {"standoff_margin", plan.options.standoff_margin},
           {"cone_edges", plan.options.cone_edges},
           {"metrics", plan.metrics},
           {"kind", hands::KindName(sweep.grasp.kind)}};
  if (plan.dynamic) {
    const dynamics::DynamicOptions d;
    parameters["dynamic"] = {{"controller", plan.controller},
                             {"step", plan.step},
                             {"approach_speed", d.approach_speed},
                             {"close_time", d.close_time},
                             {"settle_time", d.settle_time},
                             {"ramp_time", d.ramp_time},
                             {"desired_force", d.desired_force},
                             {"kp", d.kp},
                             {"ki", d.ki},
                             {"kd", d.kd},
                             {"kv", d.kv},
                             {"solver_iterations", d.solver_iterations}};
  }
  return parameters;
}

}  // namespace

void RecordJob(database::ExperienceDb& db, const PlanJob& job) {
  const objects::Object& o = job.object;
  database::ObjectInfo oi;
  oi.name = o.name();
  oi.model = o.model();
  oi.source = o.source().empty() ? "builtin" : o.source().string();
  oi.content_hash = ObjectHash(o);
  oi.description_json = json{{"volume", o.mass_properties().volume},
                             {"mass", o.mass()},
                             {"material", o.material()},
                             {"max_radius", o.max_radius()},
                             {"center_of_mass", Vec3Json(o.mass_properties().p_OScm)},
                             {"bbox_min", Vec3Json(o.bbox_min())},
                             {"bbox_max", Vec3Json(o.bbox_max())}}
                            .dump();
  db.RecordObject(oi);
  database::HandInfo hi;
  hi.name = job.hand.name();
  hi.source = job.hand.description_path().empty() ? "builtin" : job.hand.description_path();
  hi.dofs = job.hand.num_dofs();
  hi.content_hash = HandHash(job.hand);
  db.RecordHand(hi);
}

void RecordSweep(database::ExperienceDb& db, const BuildPlan& plan, const Sweep& sweep) {
  const PlanJob& job = plan.job(sweep);
  database::BuildInfo info;
  info.object = job.object.name();
  info.model = job.object.model();
  info.hand = job.hand.name();
  info.grasp = sweep.grasp.name;
  info.mode = plan.mode;
  info.grid = sweep.grid.ToString();
  info.cone_edges = plan.cone_edges;
  json materials = {{"object", job.object.material()}};
  json links = json::object();
  for (int l = 0; l < job.hand.num_links(); ++l) {
    links[job.hand.link(l).name] = job.simulator->LinkFriction(l);
  }
  materials["link_mu"] = links;
  info.materials_json = materials.dump();
  info.parameters_json = Parameters(plan, sweep).dump();
  info.graspx_version = GRASPX_VERSION;
  info.max_radius = job.object.max_radius();
  info.center_of_mass = job.object.mass_properties().p_OScm;
  info.state = "running";
  info.expected = sweep.grid.size();
  db.RecordBuild(info);
}

}  // namespace graspx::experience::internal
