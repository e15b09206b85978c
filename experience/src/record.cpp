#include "graspx/experience/record.h"

#include <cmath>

#include "graspx/experience/json_fields.h"

namespace graspx::experience {

database::GraspRecord ToRecord(const planner::GraspOutcome& outcome,
                               const planner::Approach& approach, const objects::Object& object,
                               const hands::HandModel& hand, const std::string& grasp,
                               const std::string& mode, double seconds) {
  database::GraspRecord r;
  r.key.object = object.name();
  r.key.model = object.model();
  r.key.hand = hand.name();
  r.key.grasp = grasp;
  r.key.mode = mode;
  r.key.i_theta = approach.i_theta;
  r.key.i_phi = approach.i_phi;
  r.key.i_psi = approach.i_psi;
  r.key.i_retract = approach.i_retract;
  r.theta = approach.theta;
  r.phi = approach.phi;
  r.psi = approach.psi;
  r.retract = approach.retract;
  r.status = planner::StatusName(outcome.status);
  r.force_closure = outcome.status == planner::GraspStatus::kForceClosure;
  // A metric that was not computed is stored as NULL (NaN), never as 0.
  const bool evaluated =
      !outcome.contacts.empty() && outcome.status != planner::GraspStatus::kTableCollision;
  r.epsilon_l1 = evaluated && !outcome.quality.has_epsilon ? NAN : outcome.quality.epsilon_l1;
  r.volume_l1 = evaluated && !outcome.quality.has_volume ? NAN : outcome.quality.volume_l1;
  r.X_OH = outcome.X_OH;
  r.X_OH_pregrasp = outcome.X_OH_pregrasp;
  for (int j = 0; j < hand.num_joints(); ++j) {
    r.joints.emplace_back(hand.joint(j).name, outcome.joints.size() > j ? outcome.joints(j) : 0.0);
  }
  for (const auto& c : outcome.contacts) {
    database::ContactRecord cr;
    cr.link = hand.link(c.link).name;
    cr.p_OC = c.contact.p_OC;
    cr.n_OC = c.contact.n_OC;
    cr.mu = c.contact.mu;
    r.contacts.push_back(cr);
  }
  r.sim_seconds = seconds;
  return r;
}

nlohmann::json OutcomeJson(const planner::GraspOutcome& outcome, const hands::HandModel& hand,
                           const Eigen::Isometry3d& X_WO) {
  nlohmann::json doc;
  doc["status"] = planner::StatusName(outcome.status);
  doc["force_closure"] = outcome.status == planner::GraspStatus::kForceClosure;
  doc["epsilon_l1"] = outcome.quality.epsilon_l1;
  doc["volume_l1"] = outcome.quality.volume_l1;
  nlohmann::json contacts = nlohmann::json::array();
  for (const auto& c : outcome.contacts) {
    contacts.push_back({{"link", hand.link(c.link).name},
                        {"position", Vec3Json(c.contact.p_OC)},
                        {"normal", Vec3Json(c.contact.n_OC)},
                        {"mu", c.contact.mu}});
  }
  doc["contacts"] = contacts;
  nlohmann::json joints = nlohmann::json::object();
  for (int j = 0; j < hand.num_joints() && j < outcome.joints.size(); ++j) {
    joints[hand.joint(j).name] = outcome.joints(j);
  }
  doc["joints"] = joints;
  doc["hand_pose"] = PoseJson(X_WO * outcome.X_OH * hand.X_HP());
  doc["hand_base_pose"] = PoseJson(X_WO * outcome.X_OH);
  doc["pregrasp_pose"] = PoseJson(X_WO * outcome.X_OH_pregrasp * hand.X_HP());
  doc["approach_travel"] = outcome.approach_travel;
  return doc;
}

}  // namespace graspx::experience
