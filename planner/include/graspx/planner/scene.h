#pragma once
/// @file
/// Scenes for grasp retrieval (issue #5): objects resting on a table at
/// planar poses, box obstacles and a robot's reach, and the geometric test
/// that decides whether a stored grasp is applicable in the scene.
///
/// Frames: W world (z up; the table top is the plane z_W = table_height), O
/// an object frame (see objects/object.h: origin on the table at the
/// footprint centre), B a box obstacle's centre frame, H the hand base frame,
/// P the palm frame (+z_P is the approach direction), L link frames.
/// Lengths in metres, angles in radians.
///
/// A stored grasp (X_OH_pregrasp, X_OH, retract, final joints) executes as
/// the kinematic simulator ran it: the preshaped hand translates along z_P
/// from the pre-grasp pose to the first-contact pose (the final pose moved
/// forward by `retract` along z_P; equal to the final pose for power grasps),
/// backs off to the final pose, then closes from the preshape to the stored
/// joints. The checker certifies that this motion keeps every hand link at
/// least `clearance` away from every obstacle (every scene object but the
/// target, and every box), by conservative advancement on certified GJK
/// lower bounds (geometry/convex.h): along the straight path, and, for
/// the closing, over the whole box of joint configurations between the
/// preshape and the final joints (every joint anywhere between its two end
/// values), which holds the simulator's closing path whatever the timing
/// between fingers and breakaway (each joint moves monotonically between the
/// same end values). The table is not an
/// obstacle: the database build already rejected grasps that touch it.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspx/hands/hand_model.h"
#include "graspx/objects/object.h"

namespace graspx::planner {

/// One object of a scene.
struct SceneObject {
  std::string name;  ///< name in the scene (and the database's object name)
  objects::Object object;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();  ///< object frame O in W
};

/// A box obstacle of size `size` (m, full extents along x_B, y_B, z_B).
struct SceneBox {
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();  ///< box centre frame B in W
};

/// The robot's reach: the wrist (origin of H) must stay within `reach` (m)
/// of `p_WBase` along the whole approach.
struct RobotReach {
  Eigen::Vector3d p_WBase = Eigen::Vector3d::Zero();
  double reach = 0.0;
};

/// A scene (a constant value).
struct Scene {
  double table_height = 0.0;  ///< z_W of the table top (m)
  std::vector<SceneObject> objects;
  std::vector<SceneBox> boxes;
  int target = -1;  ///< index in `objects` of the object to grasp
  std::optional<RobotReach> robot;
};

/// X_WO of an object resting on the table at the planar pose (x, y, yaw):
/// translation (x, y, table_height), rotation yaw about z_W.
Eigen::Isometry3d PlanarObjectPose(double x, double y, double yaw, double table_height);

/// Options of the applicability test.
struct SweepOptions {
  /// The hand collides when it comes within this distance (m) of an
  /// obstacle; also the smallest step of the conservative advancement.
  double clearance = 1e-4;
};

/// Why a grasp is not applicable.
enum class SweepVerdict { kApplicable, kCollision, kOutOfReach };

/// "applicable", "collision", "out_of_reach".
std::string VerdictName(SweepVerdict verdict);

/// Outcome of one applicability test.
struct SweepResult {
  SweepVerdict verdict = SweepVerdict::kApplicable;
  int obstacle = -1;        ///< kCollision: the obstacle hit (index as in obstacle_name)
  bool in_closing = false;  ///< kCollision: hit while the fingers close (else on the approach)
  int exact_queries = 0;    ///< certified distance queries run (diagnostic)
};

/// One stored grasp to test, in the target's object frame O.
struct StoredGrasp {
  Eigen::Isometry3d X_OH_pregrasp = Eigen::Isometry3d::Identity();  ///< where the approach starts
  Eigen::Isometry3d X_OH = Eigen::Isometry3d::Identity();           ///< final hand base pose
  double retract = 0.0;        ///< m, >= 0 (precision grasps back off this much after contact)
  Eigen::VectorXd q_preshape;  ///< joint positions of the preshape (one per hand joint)
  Eigen::VectorXd q_final;     ///< stored final joint positions (one per hand joint)
};

namespace internal {
struct SceneCheckerData;  // obstacle geometry, defined in scene.cpp
}

/// The applicability test of one hand in one scene: a constant model built
/// once per query (all methods are const and thread-safe).
class SceneChecker {
 public:
  /// Obstacles are every object of `scene` except scene.target, then every box.
  /// @throws std::invalid_argument when scene.target is not an index of
  ///   scene.objects, a box size is not positive and finite, the reach is
  ///   negative or not finite, or options.clearance is not positive.
  SceneChecker(const Scene& scene, const hands::HandModel& hand, const SweepOptions& options = {});
  ~SceneChecker();
  SceneChecker(SceneChecker&&) noexcept;
  SceneChecker& operator=(SceneChecker&&) noexcept;

  const Scene& scene() const;
  const hands::HandModel& hand() const;
  int num_obstacles() const;
  /// "objects[i] <name>" or "obstacles[j]" (the scene file's index).
  const std::string& obstacle_name(int i) const;
  /// Radius (m) of a ball about the origin of H holding the hand in every
  /// joint configuration within the joint limits.
  double hand_radius() const;

  /// Tests a stored grasp of the target placed at X_WO = scene.objects[target].X_WO:
  /// reach first (wrist at the pre-grasp, first-contact and final poses:
  /// the wrist moves on a segment, so these bound it), then the swept hand
  /// against every obstacle (cheap bounding-volume tests first, certified
  /// distances only where they overlap).
  /// @throws std::invalid_argument when a joint vector has the wrong size, a
  ///   pose is not finite or retract < 0.
  SweepResult Check(const StoredGrasp& grasp) const;

  /// Smallest certified lower bound (m) on the distance between the hand at
  /// X_WH with joint positions q and the obstacles, within 1e-6 m of the
  /// true distance (+inf without obstacles; negative when intersecting).
  /// (Check itself may use looser certified bounds far from obstacles.)
  double ObstacleDistance(const Eigen::Isometry3d& X_WH, const Eigen::VectorXd& q) const;

 private:
  std::unique_ptr<internal::SceneCheckerData> data_;
};

/// One ranked candidate of a query: a stored grasp and the checker of its hand.
struct RankedGrasp {
  const SceneChecker* checker = nullptr;
  StoredGrasp grasp;
};

/// The applicable grasps among candidates ranked best first.
struct Selection {
  std::vector<int> chosen;     ///< indices into the candidates, best first
  long long considered = 0;    ///< candidates tested: all, or until `top` were applicable
  long long collision = 0;     ///< of the considered: the hand meets an obstacle
  long long out_of_reach = 0;  ///< of the considered: the wrist leaves the robot's reach
  /// Collisions per obstacle (indexed as SceneChecker::obstacle_name; every
  /// checker of one query is built from the same scene).
  std::vector<long long> collisions_by_obstacle;
};

/// Incremental form of SelectApplicable: offer candidates best first.
class ApplicableSelector {
 public:
  /// `top` < 0: keep every applicable one; `screen_all`: keep testing after `top`.
  ApplicableSelector(int top, bool screen_all) : top_(top), screen_all_(screen_all) {}
  /// Tests candidate number `index` (the caller's numbering) with `checker`.
  /// @returns the verdict. @throws as SceneChecker::Check.
  SweepVerdict Offer(const SceneChecker& checker, const StoredGrasp& grasp, int index);
  /// True when no further candidate needs testing.
  bool done() const {
    return top_ >= 0 && static_cast<int>(sel_.chosen.size()) >= top_ && !screen_all_;
  }
  const Selection& selection() const { return sel_; }

 private:
  int top_;
  bool screen_all_;
  Selection sel_;
};

/// Tests the candidates in order and keeps the first `top` applicable ones
/// (`top` < 0: all). With `screen_all`, every candidate is tested (exact
/// rejection counts over all of them) even after `top` were found; otherwise
/// testing stops there and the counts cover the `considered` candidates only.
/// @throws std::invalid_argument for a candidate without a checker, and as
///   SceneChecker::Check.
Selection SelectApplicable(const std::vector<RankedGrasp>& ranked, int top, bool screen_all);

/// As above, with the `count` candidates produced on demand, best first:
/// `candidate(i, &grasp)` fills candidate i and returns the checker of its
/// hand (so that only the tested candidates need their joints decoded).
Selection SelectApplicable(int count,
                           const std::function<const SceneChecker*(int, StoredGrasp*)>& candidate,
                           int top, bool screen_all);

}  // namespace graspx::planner
