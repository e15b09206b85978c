#include "query_search.h"

#include <set>

#include "graspx/core/input_error.h"
#include "graspx/hands/grasp_mapping.h"
#include "graspx/hands/kinematics.h"
#include "graspx/hands/library.h"

namespace graspx::experience::internal {

using core::InputError;

database::GraspFilter TargetFilter(const std::string& object, const std::string& model,
                                   const std::string& mode) {
  database::GraspFilter f;
  f.object = object;
  f.model = model;
  f.mode = mode;
  return f;
}

std::string DatabaseObjectName(const database::ExperienceDb& db, const SceneFile& sf,
                               const std::string& mode) {
  const int t = sf.scene.target;
  const std::string& name = sf.scene.objects[t].name;
  const std::string& stem = sf.stems[t];
  database::GraspFilter f = TargetFilter(name, sf.models[t], mode);
  if (db.CountGrasps(f) == 0 && !stem.empty() && stem != name) {
    f.object = stem;
    if (db.CountGrasps(f) > 0) return stem;
  }
  return name;
}

std::string SceneName(const QueryRequest& request) {
  return request.scene.empty() ? "scene" : request.scene;
}

std::vector<hands::HandModel> SearchedHands(const SceneFile& sf, const std::string& scene_name) {
  std::vector<hands::HandModel> out;
  if (!sf.hand) {
    for (const auto& name : hands::BuiltinHandNames()) out.push_back(hands::LoadHand(name));
    return out;
  }
  try {
    out.push_back(hands::LoadHand(*sf.hand));
  } catch (const InputError& e) {
    throw e.WithContext(scene_name + ": hand");
  }
  return out;
}

namespace {

std::vector<const hands::GraspType*> GraspTypes(const hands::HandModel& hand, const SceneFile& sf,
                                                const QueryRequest& request) {
  if (!request.human.empty()) {
    if (sf.grasp) throw InputError("--human and the scene's 'grasp' exclude each other");
    const hands::MappedGrasp m = hands::MapHumanGrasp(request.human, hand);
    return {&hand.FindGraspType(m.grasp)};
  }
  if (sf.grasp) {
    try {
      return {&hand.FindGraspType(*sf.grasp)};
    } catch (const InputError& e) {
      throw e.WithContext(SceneName(request) + ": grasp");
    }
  }
  std::vector<const hands::GraspType*> types;
  for (const auto& g : hand.grasp_types()) types.push_back(&g);
  return types;
}

}  // namespace

std::vector<Search> Searches(const database::ExperienceDb& db,
                             const std::vector<hands::HandModel>& hands, const SceneFile& sf,
                             const QueryRequest& request, const std::string& db_object) {
  const std::string& model = sf.models[sf.scene.target];
  std::vector<Search> searches;
  for (const auto& hand : hands) {
    for (const hands::GraspType* g : GraspTypes(hand, sf, request)) {
      database::GraspFilter f = TargetFilter(db_object, model, request.mode);
      f.hand = hand.name();
      f.grasp = g->name;
      Search s{&hand, g, db.CountGrasps(f), 0,
               hands::JointPositions(hand, hands::ClampDofs(hand, g->preshape))};
      if (s.stored == 0 && !sf.hand) continue;  // autonomous search: only stored pairs
      f.force_closure_only = true;
      s.force_closure = s.stored > 0 ? db.CountGrasps(f) : 0;
      searches.push_back(s);
    }
  }
  return searches;
}

std::string ChooseMetric(const std::string& metric, const std::vector<Search>& searches) {
  if (metric != "auto") return metric;
  std::set<hands::GraspType::Kind> kinds;
  for (const auto& s : searches) kinds.insert(s.grasp->kind);
  const bool precision_only =
      kinds.size() == 1 && *kinds.begin() == hands::GraspType::Kind::kPrecision;
  return precision_only ? "volume_l1" : "epsilon_l1";
}

}  // namespace graspx::experience::internal
