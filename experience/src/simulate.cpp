#include "graspx/experience/simulate.h"

#include <chrono>
#include <cmath>

#include "graspx/core/input_error.h"
#include "graspx/experience/record.h"
#include "graspx/experience/scene_mesh.h"
#include "graspx/hands/library.h"
#include "graspx/planner/robustness.h"
#include "graspx/planner/scene.h"

namespace graspx::experience {
namespace {

using core::InputError;

void CheckRequest(const SimulateRequest& r) {
  if (!r.log_path.empty() && !r.dynamic) throw InputError("--log needs --dynamic");
  if (r.lift && !r.dynamic) throw InputError("--lift needs --dynamic");
  CheckController(r.controller, r.dynamic);
  CheckStep(r.step, r.dynamic);
  if (!(r.force > 0) || !(r.force <= 1000)) throw InputError("--force must be in (0, 1000] N");
  if (r.approach.size() != 3 && r.approach.size() != 4) {
    throw InputError("--approach: expected 3 or 4 numbers (theta, phi, psi[, retract])");
  }
  for (double v : r.approach) {
    if (!std::isfinite(v)) throw InputError("--approach: values must be finite");
  }
  for (double v : r.pose) {
    if (!std::isfinite(v)) throw InputError("--pose: values must be finite");
  }
  for (double v : r.pose_error) {
    if (!std::isfinite(v)) throw InputError("--pose-error: values must be finite");
  }
  if (std::hypot(r.pose_error[0], r.pose_error[1]) > 10.0) {
    throw InputError("--pose-error: translation above 10 m");
  }
}

planner::Approach ToApproach(const std::vector<double>& a) {
  planner::Approach approach;
  approach.theta = a[0];
  approach.phi = a[1];
  approach.psi = a[2];
  approach.retract = a.size() > 3 ? a[3] : 0.0;
  if (approach.retract < 0) throw InputError("--approach: retract D must be >= 0");
  return approach;
}

void CheckSimulationOptions(double tolerance, int cone_edges) {
  if (!(tolerance > 0) || tolerance > 0.01) {
    throw InputError("--tolerance must be in (0, 0.01] m");
  }
  if (cone_edges < 3 || cone_edges > 64) throw InputError("--cone-edges must be in 3..64");
}

/// The hand's start pose in the true object frame: the approach's pre-grasp
/// pose, displaced by the request's pose error (E^-1 * X_BH_pregrasp).
Eigen::Isometry3d StartPose(const SimulateRequest& request, const planner::GraspSimulator& sim,
                            const SimulateResult& r) {
  planner::PlanarPoseError e;
  e.dx = request.pose_error[0];
  e.dy = request.pose_error[1];
  e.yaw = request.pose_error[2];
  return planner::TrueStartPose(sim.PregraspPose(r.grasp, r.approach), e);
}

/// Runs the dynamic execution from the start pose.
void SimulateDynamic(const SimulateRequest& request, const planner::GraspSimulator& sim,
                     SimulateResult* r) {
  dynamics::DynamicOptions dopt =
      UserDynamicOptions(request.controller, request.step, request.cone_edges);
  dopt.lift_test = request.lift;
  dopt.desired_force = request.force;
  const Eigen::Isometry3d X_OH_start = StartPose(request, sim, *r);
  dynamics::GraspLog log;
  r->dynamic = dynamics::ExecuteGrasp(r->object, r->hand, r->grasp, X_OH_start, r->approach.retract,
                                      dopt, request.log_path.empty() ? nullptr : &log);
  if (!request.log_path.empty()) log.WriteCsv(request.log_path);
  r->outcome = dynamics::ToGraspOutcome(*r->dynamic, X_OH_start);
}

}  // namespace

SimulateResult Simulate(const SimulateRequest& request, const Reporter& reporter) {
  CheckRequest(request);
  SimulateResult r(LoadObject(request.object, reporter), hands::LoadHand(request.hand));
  r.grasp = r.hand.FindGraspType(request.grasp);
  r.approach = ToApproach(request.approach);
  if (r.grasp.kind == hands::GraspType::Kind::kPower && r.approach.retract != 0) {
    reporter.Warn("the retract distance is ignored for the power grasp '" + r.grasp.name + "'");
    r.approach.retract = 0;
  }
  CheckSimulationOptions(request.tolerance, request.cone_edges);
  planner::SimulationOptions so;
  so.contact_tolerance = request.tolerance;
  so.cone_edges = request.cone_edges;
  const planner::GraspSimulator sim(r.object, r.hand, so);
  const auto t0 = std::chrono::steady_clock::now();
  if (request.dynamic) {
    SimulateDynamic(request, sim, &r);
  } else {
    r.outcome = sim.SimulateFrom(r.grasp, StartPose(request, sim, r), r.approach.retract);
  }
  r.pose_error = request.pose_error;
  r.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.lift = request.lift;
  r.log_path = request.log_path;
  r.controller = request.controller;
  r.step = request.step;
  const auto& [x, y, yaw] = request.pose;
  r.X_WO = planner::PlanarObjectPose(x, y, yaw, 0.0);
  if (!request.export_path.empty()) {
    geometry::TriangleMesh scene = HandMesh(r.hand, r.outcome.joints, r.X_WO * r.outcome.X_OH);
    AppendMesh(&scene, ObjectMesh(r.object, r.X_WO));
    AppendMesh(&scene, TableMesh(x, y, 0.0));
    ExportMesh(scene, request.export_path);
  }
  return r;
}

nlohmann::json ToJson(const SimulateResult& r) {
  nlohmann::json doc = OutcomeJson(r.outcome, r.hand, r.X_WO);
  doc["object"] = r.object.name();
  doc["model"] = r.object.model();
  doc["hand"] = r.hand.name();
  doc["grasp"] = r.grasp.name;
  doc["kind"] = hands::KindName(r.grasp.kind);
  doc["approach"] = {{"theta", r.approach.theta},
                     {"phi", r.approach.phi},
                     {"psi", r.approach.psi},
                     {"retract", r.approach.retract}};
  doc["pose_error"] = {{"dx", r.pose_error[0]}, {"dy", r.pose_error[1]}, {"yaw", r.pose_error[2]}};
  doc["mode"] = r.dynamic ? "dynamic" : "kinematic";
  doc["wall_time"] = r.wall_time;
  if (r.dynamic) {
    doc["controller"] = r.controller;
    doc["step"] = r.step;
    doc["sim_time"] = r.dynamic->sim_time;
    doc["final_grasp_force"] = r.dynamic->final_grasp_force;
    doc["object_displacement"] = r.dynamic->object_displacement;
    doc["max_penetration"] = r.dynamic->max_penetration;
    if (r.lift) doc["lifted"] = r.dynamic->lifted;
    if (!r.log_path.empty()) doc["log"] = r.log_path;
  }
  return doc;
}

}  // namespace graspx::experience
