#include "graspx/experience/query.h"

#include <cmath>
#include <memory>

#include "graspx/core/input_error.h"
#include "graspx/database/experience_db.h"
#include "graspx/experience/json_fields.h"
#include "graspx/experience/scene_mesh.h"
#include "graspx/hands/grasp_mapping.h"
#include "query_rank.h"
#include "query_search.h"

namespace graspx::experience {
namespace {

using core::InputError;
using nlohmann::json;

SceneFile ReadRequestScene(const QueryRequest& request, const Reporter& reporter) {
  if (!request.scene_json) return ReadSceneFile(request.scene, reporter);
  return ReadScene(core::JsonDocument(*request.scene_json, internal::SceneName(request)), "",
                   reporter);
}

QueryGrasp ToQueryGrasp(const internal::Candidate& c, const internal::Search& s,
                        const Eigen::VectorXd& q_final, const Eigen::Isometry3d& X_WO) {
  QueryGrasp g;
  g.hand = s.hand->name();
  g.grasp = s.grasp->name;
  g.kind = hands::KindName(s.grasp->kind);
  g.record = c.record;
  g.quality = c.metric;
  const Eigen::Isometry3d& X_HP = s.hand->X_HP();
  g.X_WP = X_WO * c.record.X_OH * X_HP;
  g.X_WH = X_WO * c.record.X_OH;
  g.X_WP_pregrasp = X_WO * c.record.X_OH_pregrasp * X_HP;
  for (int j = 0; j < s.hand->num_joints(); ++j) {
    g.joints.emplace_back(s.hand->joint(j).name, q_final(j));
  }
  return g;
}

/// The counts and grasps of the result from the searches and the ranking.
void Summarise(const std::vector<internal::Search>& searches, const internal::Ranking& ranking,
               const planner::SceneChecker& checker, const Eigen::Isometry3d& X_WO,
               QueryResult* r) {
  for (const internal::Search& s : searches) {
    r->stored += s.stored;
    r->not_force_closure += s.stored - s.force_closure;
    r->candidates += s.force_closure;
    r->searched.push_back(
        {s.hand->name(), s.grasp->name, hands::KindName(s.grasp->kind), s.stored, s.force_closure});
  }
  const planner::Selection& sel = ranking.selection;
  for (int idx : sel.chosen) {
    const internal::Candidate& c = ranking.candidates[idx];
    r->grasps.push_back(ToQueryGrasp(c, searches[c.search], ranking.q_final[idx], X_WO));
  }
  r->collision = sel.collision;
  r->out_of_reach = sel.out_of_reach;
  for (int o = 0; o < checker.num_obstacles(); ++o) {
    const long long n =
        o < static_cast<int>(sel.collisions_by_obstacle.size()) ? sel.collisions_by_obstacle[o] : 0;
    r->collisions_by_obstacle.emplace_back(checker.obstacle_name(o), n);
  }
  r->considered = sel.considered;
}

void ExportScene(const planner::Scene& scene, const std::vector<hands::HandModel>& hands,
                 const QueryResult& r, const std::string& path, const Reporter& reporter) {
  geometry::TriangleMesh mesh =
      TableMesh(r.X_WO.translation().x(), r.X_WO.translation().y(), scene.table_height);
  for (const auto& o : scene.objects) AppendMesh(&mesh, ObjectMesh(o.object, o.X_WO));
  for (const auto& b : scene.boxes) AppendMesh(&mesh, BoxMesh(b));
  if (!r.grasps.empty()) {
    const QueryGrasp& best = r.grasps.front();
    for (const hands::HandModel& hand : hands) {
      if (hand.name() != best.hand) continue;
      Eigen::VectorXd q(hand.num_joints());
      for (int j = 0; j < hand.num_joints(); ++j) q(j) = best.joints[j].second;
      AppendMesh(&mesh, HandMesh(hand, q, best.X_WH));
      break;
    }
  } else {
    reporter.Warn("no applicable grasp: the exported scene has no hand");
  }
  ExportMesh(mesh, path);
}

}  // namespace

void CheckQueryRequest(const QueryRequest& r) {
  if (r.top < 0 || r.top > 1000000) throw InputError("--top must be >= 0");
  if (r.rank != "quality" && r.rank != "robust") {
    throw InputError("--rank must be 'quality' or 'robust', got '" + r.rank + "'");
  }
  if (r.metric != "auto" && r.metric != "epsilon_l1" && r.metric != "volume_l1") {
    throw InputError("--metric must be auto, epsilon_l1 or volume_l1, got '" + r.metric + "'");
  }
  if (r.mode != "kinematic" && r.mode != "dynamic") {
    throw InputError("--mode must be 'kinematic' or 'dynamic', got '" + r.mode + "'");
  }
  if (!(r.clearance > 0) || r.clearance > 0.1) {
    throw InputError("--clearance must be in (0, 0.1] m");
  }
  if (!r.human.empty()) hands::CanonicalHumanGrasp(r.human);  // names a bad value
}

QueryResult RunQuery(const QueryRequest& request, const Reporter& reporter) {
  CheckQueryRequest(request);
  const SceneFile sf = ReadRequestScene(request, reporter);
  const planner::Scene& scene = sf.scene;
  const planner::SceneObject& target = scene.objects[scene.target];
  const database::ExperienceDb db =
      database::ExperienceDb::Open(request.db, database::OpenMode::kReadOnly);
  QueryResult r;
  r.target = target.name;
  r.object = internal::DatabaseObjectName(db, sf, request.mode);
  r.model = sf.models[scene.target];
  r.rank = request.rank;
  if (!request.human.empty()) r.human = hands::CanonicalHumanGrasp(request.human);
  r.X_WO = target.X_WO;
  const std::vector<hands::HandModel> hands =
      internal::SearchedHands(sf, internal::SceneName(request));
  const std::vector<internal::Search> searches =
      internal::Searches(db, hands, sf, request, r.object);
  r.metric = internal::ChooseMetric(request.metric, searches);
  std::vector<std::unique_ptr<planner::SceneChecker>> checkers;
  planner::SweepOptions so;
  so.clearance = request.clearance;
  for (const auto& hand : hands) {
    checkers.push_back(std::make_unique<planner::SceneChecker>(scene, hand, so));
  }
  const internal::RankOptions ro{
      r.object,    r.model,    request.mode, r.metric, request.rank == "robust",
      request.top, request.all};
  const internal::Ranking ranking =
      internal::RankAndSelect(db, searches, hands, checkers, ro, reporter);
  Summarise(searches, ranking, *checkers.front(), r.X_WO, &r);
  r.exhaustive = request.all || r.considered == r.candidates;
  if (r.stored == 0) {
    reporter.Warn("the database has no " + request.mode + " grasps of '" + r.object + "' (model " +
                  r.model + ")" + (sf.hand ? " with hand " + *sf.hand : std::string()) +
                  (sf.grasp ? " and grasp " + *sf.grasp : std::string()));
  }
  if (!request.export_path.empty()) {
    ExportScene(scene, hands, r, request.export_path, reporter);
    r.export_path = request.export_path;
  }
  return r;
}

json ToJson(const QueryResult& r) {
  json grasps = json::array();
  for (const QueryGrasp& q : r.grasps) {
    const database::GraspSummary& s = q.record;
    json g;
    g["hand"] = q.hand;
    g["grasp"] = q.grasp;
    g["kind"] = q.kind;
    g["object"] = s.key.object;
    g["model"] = s.key.model;
    g["theta"] = s.theta;
    g["phi"] = s.phi;
    g["psi"] = s.psi;
    g["retract"] = s.retract;
    g["grid_index"] = {s.key.i_theta, s.key.i_phi, s.key.i_psi, s.key.i_retract};
    g["metric"] = r.metric;
    g["quality"] = NumberOrNull(q.quality);
    g["epsilon_l1"] = NumberOrNull(s.epsilon_l1);
    g["volume_l1"] = NumberOrNull(s.volume_l1);
    g["robustness"] = s.robustness ? json(*s.robustness) : json(nullptr);
    g["hand_pose"] = PoseJson(q.X_WP);
    g["hand_base_pose"] = PoseJson(q.X_WH);
    g["pregrasp_pose"] = PoseJson(q.X_WP_pregrasp);
    json joints = json::object();
    for (const auto& [name, value] : q.joints) joints[name] = value;
    g["joints"] = joints;
    grasps.push_back(g);
  }
  json by_obstacle = json::object();
  for (const auto& [name, n] : r.collisions_by_obstacle) by_obstacle[name] = n;
  json searched = json::array();
  for (const QuerySearch& s : r.searched) {
    searched.push_back({{"hand", s.hand},
                        {"grasp", s.grasp},
                        {"kind", s.kind},
                        {"stored", s.stored},
                        {"force_closure", s.force_closure}});
  }
  json doc;
  doc["target"] = r.target;
  doc["object"] = r.object;
  doc["model"] = r.model;
  doc["metric"] = r.metric;
  doc["rank"] = r.rank;
  if (r.human) doc["human"] = *r.human;
  doc["grasps"] = grasps;
  doc["rejected"] = {{"not_force_closure", r.not_force_closure},
                     {"collision", r.collision},
                     {"out_of_reach", r.out_of_reach}};
  doc["collisions_by_obstacle"] = by_obstacle;
  doc["stored"] = r.stored;
  doc["candidates"] = r.candidates;
  doc["considered"] = r.considered;
  doc["exhaustive"] = r.exhaustive;
  doc["searched"] = searched;
  doc["target_pose"] = PoseJson(r.X_WO);
  if (!r.export_path.empty()) doc["export"] = r.export_path;
  return doc;
}

}  // namespace graspx::experience
