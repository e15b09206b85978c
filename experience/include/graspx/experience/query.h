#pragma once
/// @file
/// `graspx query`: the best applicable stored grasps of a scene's target
/// (interface.md; docs/query.md).
///
/// The database is searched for the target's stored force-closure grasps (one
/// indexed SELECT per hand x grasp type), the candidates are ranked best
/// first (by the grasp type's metric, or by robustness) and tested in that
/// order against the scene (planner::SceneChecker) until `top` applicable
/// ones are found (or all with `all`).
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "graspx/database/records.h"
#include "graspx/experience/reporter.h"

namespace graspx::experience {

struct QueryRequest {
  std::string db;     ///< experience database (opened read-only)
  std::string scene;  ///< scene file; with `scene_json`, only the name errors give it
  /// The scene as a document instead of a file (object files relative to the
  /// working directory).
  std::optional<nlohmann::json> scene_json;
  int top = 5;                     ///< grasps to return, 0..1000000
  std::string rank = "quality";    ///< "quality" or "robust" (stored robustness first)
  std::string metric = "auto";     ///< "auto", "epsilon_l1" or "volume_l1"
  std::string human;               ///< a human grasp type mapped to each hand's type
  std::string mode = "kinematic";  ///< stored grasps of this mode
  double clearance = 1e-4;         ///< the hand collides within this distance (m), (0, 0.1]
  bool all = false;                ///< test every candidate (exact rejection counts)
  std::string export_path;         ///< scene with the best grasp as a mesh file
};

/// One searched hand x grasp type.
struct QuerySearch {
  std::string hand, grasp, kind;
  long long stored = 0;         ///< rows of the target (any status)
  long long force_closure = 0;  ///< of which force closure
};

/// One applicable grasp, placed in the world frame W.
struct QueryGrasp {
  std::string hand, grasp, kind;
  database::GraspSummary record;  ///< the stored row (object frame O)
  double quality = 0.0;           ///< value of the ranking metric (NaN when NULL)
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();  ///< palm frame in W
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();  ///< hand base frame in W
  Eigen::Isometry3d X_WP_pregrasp = Eigen::Isometry3d::Identity();
  std::vector<std::pair<std::string, double>> joints;  ///< final joint positions (rad)
};

struct QueryResult {
  std::string target;  ///< scene name of the target
  std::string object;  ///< its name in the database
  std::string model;
  std::string metric;  ///< the ranking metric used
  std::string rank;
  std::optional<std::string> human;                                  ///< canonical human grasp name
  std::vector<QueryGrasp> grasps;                                    ///< best first
  long long not_force_closure = 0, collision = 0, out_of_reach = 0;  ///< rejections
  std::vector<std::pair<std::string, long long>> collisions_by_obstacle;
  long long stored = 0, candidates = 0, considered = 0;
  bool exhaustive = false;  ///< every candidate was tested
  std::vector<QuerySearch> searched;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();  ///< the target's pose
  std::string export_path;                                 ///< written mesh file, if asked
};

/// Checks the request's options (before anything is read).
/// @throws core::InputError naming the flag at fault.
void CheckQueryRequest(const QueryRequest& request);

/// Runs the query; warns (reporter) about a target without stored grasps,
/// candidates without robustness under rank "robust", and an export without
/// an applicable grasp.
/// @throws core::InputError for a bad request, scene or database.
QueryResult RunQuery(const QueryRequest& request, const Reporter& reporter = {});

/// The --json document: target, object, model, metric, rank, human?,
/// grasps [{hand, grasp, kind, object, model, theta, phi, psi, retract,
/// grid_index, metric, quality, epsilon_l1, volume_l1, robustness, hand_pose,
/// hand_base_pose, pregrasp_pose, joints}], rejected {not_force_closure,
/// collision, out_of_reach}, collisions_by_obstacle, stored, candidates,
/// considered, exhaustive, searched, target_pose, export?.
nlohmann::json ToJson(const QueryResult& result);

}  // namespace graspx::experience
