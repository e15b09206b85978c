#pragma once
// What a query searches: the database's name of the target, the hands and
// grasp types (with their stored and force-closure counts), the metric.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "graspx/database/experience_db.h"
#include "graspx/experience/query.h"
#include "graspx/experience/scene_file.h"
#include "graspx/hands/hand_model.h"

namespace graspx::experience::internal {

/// One searched hand x grasp type.
struct Search {
  const hands::HandModel* hand = nullptr;
  const hands::GraspType* grasp = nullptr;
  long long stored = 0;  ///< rows of the target for this hand x grasp (any status)
  long long force_closure = 0;
  Eigen::VectorXd q_preshape;  ///< joint positions of the grasp type's preshape
};

/// The target's rows of a (hand, grasp) in the query's mode.
database::GraspFilter TargetFilter(const std::string& object, const std::string& model,
                                   const std::string& mode);

/// The database's name of the target: its scene name or, for a file whose
/// rows were built under the file's stem, the stem.
std::string DatabaseObjectName(const database::ExperienceDb& db, const SceneFile& scene,
                               const std::string& mode);

/// The name errors give the scene: its file, or "scene" for a document
/// without one.
std::string SceneName(const QueryRequest& request);

/// The scene's hand, or every built-in hand.
std::vector<hands::HandModel> SearchedHands(const SceneFile& scene, const std::string& scene_name);

/// Hand x grasp types to search: the scene's grasp, the human grasp's
/// mapping, or every type (only stored ones when the scene names no hand).
std::vector<Search> Searches(const database::ExperienceDb& db,
                             const std::vector<hands::HandModel>& hands, const SceneFile& scene,
                             const QueryRequest& request, const std::string& db_object);

/// "auto": volume_l1 when only precision grasps are searched, else epsilon_l1.
std::string ChooseMetric(const std::string& metric, const std::vector<Search>& searches);

}  // namespace graspx::experience::internal
