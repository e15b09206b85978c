// The documents of a robustness study: JSON, CSV and the SVG chart.
#include <sstream>

#include "graspx/experience/robustness.h"
#include "success_chart.h"

namespace graspx::experience {
namespace {

using internal::Num;
using nlohmann::json;

json LevelsJson(const RobustnessResult& r) {
  json levels = json::array();
  for (const auto& l : r.report.levels) {
    levels.push_back({{"error", l.error},
                      {"trials", l.trials},
                      {"successes", l.successes},
                      {"success_rate", l.success_rate},
                      {"statuses", json::object()}});
  }
  // How the trials of each level ended (force_closure, table_collision, ...).
  for (const auto& t : r.report.trials) {
    json& counts = levels[t.level]["statuses"];
    counts[t.result.status] = counts.value(t.result.status, 0) + 1;
  }
  return levels;
}

json TrialsJson(const RobustnessResult& r) {
  json trials = json::array();
  for (const auto& t : r.report.trials) {
    trials.push_back({{"level", t.level},
                      {"error", r.request.errors[t.level]},
                      {"trial", t.trial},
                      {"rank", t.grasp},
                      {"direction", t.direction},
                      {"dx", t.error.dx},
                      {"dy", t.error.dy},
                      {"success", t.result.success},
                      {"status", t.result.status}});
  }
  return trials;
}

json GraspsJson(const RobustnessResult& r) {
  json grasps = json::array();
  for (std::size_t g = 0; g < r.records.size(); ++g) {
    const auto& rec = r.records[g];
    const auto& s = r.report.grasps[g];
    json e = {{"rank", g},
              {"i_theta", rec.key.i_theta},
              {"i_phi", rec.key.i_phi},
              {"i_psi", rec.key.i_psi},
              {"i_retract", rec.key.i_retract},
              {"theta", rec.theta},
              {"phi", rec.phi},
              {"psi", rec.psi},
              {"retract", rec.retract},
              {"quality", r.precision ? rec.volume_l1 : rec.epsilon_l1},
              {"trials", s.trials},
              {"successes", s.successes},
              {"success_rate", s.success_rate}};
    if (s.rotation_tested) {
      e["rotation_tolerance"] = s.rotation.tolerance;
      e["rotation_tolerance_positive"] = s.rotation.positive;
      e["rotation_tolerance_negative"] = s.rotation.negative;
      e["success_at_zero_rotation"] = s.rotation.success_at_zero;
    }
    grasps.push_back(e);
  }
  return grasps;
}

}  // namespace

json ToJson(const RobustnessResult& r) {
  const RobustnessRequest& q = r.request;
  json doc;
  doc["object"] = r.object;
  doc["model"] = r.model;
  doc["execute_model"] = r.execute_model;
  doc["hand"] = r.hand;
  doc["grasp"] = r.grasp;
  doc["kind"] = r.kind;
  doc["mode"] = q.dynamic ? "dynamic" : "kinematic";
  if (q.dynamic) {
    doc["lift_test"] = q.lift;
    doc["controller"] = q.controller;
    doc["step"] = q.step;
  }
  doc["seed"] = q.seed;
  doc["trials"] = q.trials;
  doc["errors"] = q.errors;
  doc["tested_grasps"] = r.records.size();
  doc["metric"] = r.metric;
  doc["levels"] = LevelsJson(r);
  if (q.details) doc["trial_details"] = TrialsJson(r);
  doc["grasps"] = GraspsJson(r);
  if (q.rotations) {
    int most = 0;
    for (std::size_t g = 1; g < r.report.grasps.size(); ++g) {
      if (r.report.grasps[g].rotation.tolerance > r.report.grasps[most].rotation.tolerance)
        most = static_cast<int>(g);
    }
    // The best-ranked grasp is the one the robot would execute.
    doc["rotation_tolerance"] = r.report.grasps[0].rotation.tolerance;
    doc["rotation_tolerance_max"] = r.report.grasps[most].rotation.tolerance;
    doc["rotation_tolerance_max_rank"] = most;
    doc["rotation_step"] = q.rotation_step;
    doc["max_rotation"] = q.max_rotation;
  }
  doc["stored"] = r.stored;
  doc["threads"] = r.threads;
  doc["seconds"] = r.seconds;
  return doc;
}

std::string RobustnessCsv(const RobustnessResult& r) {
  std::ostringstream c;
  c << "row,error,rank,i_theta,i_phi,i_psi,i_retract,trials,successes,success_rate,"
       "rotation_tolerance,rotation_tolerance_positive,rotation_tolerance_negative\n";
  for (const auto& l : r.report.levels) {
    c << "level," << Num(l.error) << ",,,,,," << l.trials << "," << l.successes << ","
      << Num(l.success_rate) << ",,,\n";
  }
  for (std::size_t g = 0; g < r.records.size(); ++g) {
    const auto& rec = r.records[g];
    const auto& s = r.report.grasps[g];
    c << "grasp,," << g << "," << rec.key.i_theta << "," << rec.key.i_phi << "," << rec.key.i_psi
      << "," << rec.key.i_retract << "," << s.trials << "," << s.successes << ","
      << Num(s.success_rate) << ",";
    if (s.rotation_tested) {
      c << Num(s.rotation.tolerance) << "," << Num(s.rotation.positive) << ","
        << Num(s.rotation.negative);
    } else {
      c << ",,";
    }
    c << "\n";
  }
  return c.str();
}

std::string RobustnessSvg(const RobustnessResult& r) {
  std::string label = r.model;
  if (r.execute_model != r.model) label += " -> " + r.execute_model;
  label += ", " + std::to_string(r.records.size()) + " grasps";
  const std::string title = r.object + ": " + r.hand + " " + r.grasp +
                            (r.request.dynamic ? " (dynamic), " : " (kinematic), ") +
                            std::to_string(r.request.trials) + " trials per level";
  return internal::SuccessRateSvg(title, {{label, r.report.levels}});
}

}  // namespace graspx::experience
