#pragma once
/// @file
/// Kinematic grasp simulation: place the preshaped hand at an approach of the
/// grid, move it along the approach until first contact, close the fingers
/// (precision grasps back off by the retract distance first), and evaluate
/// the contacts' wrench-space quality.
///
/// Frames: O object frame (the table is the plane z_O = 0, the object rests
/// on it), H hand base frame, P palm frame (+z_P = approach direction), L link
/// frames. Lengths in metres, angles in radians.
///
/// The rules are GraspIt!'s, as the seed ran it (approachToContact, then
/// autoGrasp): the approach stops at the first contact, and meeting the
/// table first discards the grasp (table_collision); while closing, a link
/// stops at any body it touches (the object, the table, another link of the
/// hand by GraspIt!'s self-collision rule), and so does every DOF moving it
/// except the Barrett breakaway; only the object's contacts enter the
/// quality, one per vertex of each contact region (geometry/contact_region.h),
/// with the friction of the link's material or of its tactile pad there.
///
/// Motion is advanced conservatively on certified distances (geometry/
/// convex.h), so nothing tunnels and nothing penetrates: a translation by
/// delta moves every hand point by delta; a joint rotation by dq moves a point
/// of a downstream link by at most dq times a precomputed bound on its
/// distance from the joint. Each step covers the smallest gap to anything
/// minus half the contact tolerance; a link within `contact_tolerance` of a
/// body touches it. See docs/planner.md.
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspx/hands/hand_model.h"
#include "graspx/objects/object.h"
#include "graspx/planner/approach.h"
#include "graspx/planner/quality.h"

namespace graspx::planner {

/// Outcome class of one grasp (interface.md).
enum class GraspStatus {
  kForceClosure,    ///< contacts with force closure
  kNoForceClosure,  ///< contacts, but no force closure
  kNoContact,  ///< the hand passed the object without touching it, or no contacts after closing
  kTableCollision,  ///< the hand meets the table before the object (at the pre-grasp pose or along
                    ///< the approach)
  kUnreachable,     ///< approach from below the table plane (wrist constraint, see docs)
  kInitialCollision,  ///< the preshaped hand already intersects the object at the pre-grasp pose
};
/// "force_closure", "no_force_closure", "no_contact", "table_collision",
/// "unreachable", "initial_collision".
std::string StatusName(GraspStatus status);
/// All statuses in declaration order.
const std::vector<GraspStatus>& AllStatuses();

/// Options of the kinematic simulation.
struct SimulationOptions {
  /// A link within this distance (m) of the object touches it; motion stops
  /// between half of it and all of it.
  double contact_tolerance = 1e-4;
  /// Extra clearance (m) between the preshaped hand and the object's
  /// bounding sphere at the pre-grasp pose.
  double standoff_margin = 0.02;
  /// Friction pyramid edges for the quality evaluation.
  int cone_edges = 8;
  /// Which quality metrics to compute for power and for precision grasps.
  /// epsilon_l1 is cheap (no hull); volume_l1 needs a full 6-D hull, about
  /// 50x the cost of the whole kinematic simulation. The seed ranks power
  /// grasps by epsilon_l1 and precision grasps by volume_l1; `graspx build`
  /// therefore skips the volume of power grasps unless asked (--metrics).
  Metrics power_metrics = Metrics::kBoth;
  Metrics precision_metrics = Metrics::kBoth;
  /// Whether the table (plane z_O = 0) is present.
  bool table = true;
};

/// One contact of the final grasp, in O.
struct GraspContact {
  Contact contact;   ///< p_OC on the object surface, n_OC into the object, mu
  int link = -1;     ///< hand link index
  double gap = 0.0;  ///< distance between link and object at the contact (m, >= 0)
};

/// Result of one kinematic grasp.
struct GraspOutcome {
  GraspStatus status = GraspStatus::kNoContact;
  QualityResult quality;  ///< zero unless contacts were evaluated
  std::vector<GraspContact> contacts;
  Eigen::VectorXd dofs;                                             ///< final DOF values (rad)
  Eigen::VectorXd joints;                                           ///< final joint positions (rad)
  Eigen::Isometry3d X_OH = Eigen::Isometry3d::Identity();           ///< final hand base pose
  Eigen::Isometry3d X_OH_pregrasp = Eigen::Isometry3d::Identity();  ///< where the approach starts
  double approach_travel = 0.0;  ///< distance moved along the approach (m)
  /// The final hand touches the table (a finger stopped on it while closing).
  bool table_contact = false;
  int distance_queries = 0;  ///< distance queries (diagnostic)
};

namespace internal {
struct SimModel;  // planner/src/sim_model.h
}

/// A kinematic grasp simulator for one object and one hand (a constant model:
/// all Simulate calls are const and may run concurrently from many threads).
class GraspSimulator {
 public:
  /// @throws core::InputError "object '<name>' and hand '<hand>' ...:
  ///   unknown material ..." when the object's or a link's material has no
  ///   friction table entry;
  ///   std::invalid_argument if the options are invalid (tolerance <= 0,
  ///   cone_edges < 3).
  GraspSimulator(const objects::Object& object, const hands::HandModel& hand,
                 const SimulationOptions& options = {});
  ~GraspSimulator();
  GraspSimulator(GraspSimulator&&) noexcept;
  GraspSimulator& operator=(GraspSimulator&&) noexcept;

  const objects::Object& object() const;
  const hands::HandModel& hand() const;
  const SimulationOptions& options() const;
  /// The approach centre c in O: the centre of the object's bounding box.
  const Eigen::Vector3d& approach_centre() const;

  /// Simulates one grasp of type `grasp_type` (a name of the hand's grasp
  /// types) from `approach`.
  /// @throws core::InputError for an unknown grasp type.
  GraspOutcome Simulate(const std::string& grasp_type, const Approach& approach) const;
  /// As above with the grasp type already looked up.
  GraspOutcome Simulate(const hands::GraspType& grasp_type, const Approach& approach) const;

  /// Executes a grasp from an arbitrary start pose X_OH_start of the hand
  /// base in O: the preshaped hand moves along its palm's +z_P until first
  /// contact, precision grasps back off by `retract` (m), then it closes.
  /// This is how a stored grasp is executed when the object is not where the
  /// robot believes it to be: pass the stored pre-grasp pose expressed in the
  /// true object frame. Status kUnreachable when +z_P points upwards (from
  /// below the table plane).
  /// @throws std::invalid_argument for a non-finite pose or negative retract.
  GraspOutcome SimulateFrom(const hands::GraspType& grasp_type, const Eigen::Isometry3d& X_OH_start,
                            double retract) const;
  /// SimulateFrom at each retract distance (m) of `retracts`, in order, with
  /// the placement and the approach, which do not depend on the retract,
  /// done once: the outcomes are those of the separate calls, bit for bit
  /// (a precision sweep's retract variants share their approach direction).
  /// @throws std::invalid_argument as SimulateFrom.
  std::vector<GraspOutcome> SimulateRetracts(const hands::GraspType& grasp_type,
                                             const Eigen::Isometry3d& X_OH_start,
                                             const std::vector<double>& retracts) const;

  /// The pre-grasp pose X_OH of an approach: the palm faces the approach
  /// centre from the standoff at which the preshaped hand clears the object's
  /// bounding sphere by `standoff_margin`.
  Eigen::Isometry3d PregraspPose(const hands::GraspType& grasp_type,
                                 const Approach& approach) const;
  /// How far (m) the preshaped hand reaches ahead of the palm along +z_P.
  double PreshapeReach(const hands::GraspType& grasp_type) const;
  /// How far (m) the approach from X_OH_start may travel before the hand has
  /// passed the object, after which it ends as kNoContact: the distance from
  /// the palm to the approach centre's plane (0 if past it), plus the
  /// object's bounding-sphere radius, plus the preshape's reach. The dynamic
  /// execution uses the same limit.
  double ApproachTravelLimit(const hands::GraspType& grasp_type,
                             const Eigen::Isometry3d& X_OH_start) const;

  /// The link pairs (a < b) checked for self-collision while closing:
  /// GraspIt!'s rule (not the same chain, not the palm and a chain's first
  /// link, not overlapping with all joints at zero). The dynamic execution
  /// makes the same pairs collide.
  std::vector<std::pair<int, int>> SelfCollisionPairs() const;

  /// Friction coefficient between the object and hand link `link`'s own
  /// material (contacts on a tactile pad have the pad's).
  double LinkFriction(int link) const;

  /// Smallest distance (m) between the hand at X_OH with joint positions
  /// `joints` and the object (negative when they intersect).
  double HandObjectDistance(const Eigen::Isometry3d& X_OH, const Eigen::VectorXd& joints) const;
  /// The contacts of hand link `link` placed at X_OL (link frame in O) with
  /// the object by the rule of the final grasp (ObjectContacts of Simulate):
  /// one per vertex of every contact region of a link shape within
  /// `tolerance` (m) of an object part, on the object's surface, normal into
  /// the object, with the friction there. A shape that intersects a part
  /// (no nearest points) gives none there. The dynamic judgement uses it
  /// (docs/dynamics.md, "Judgement").
  /// @throws std::out_of_range for a bad link index; std::invalid_argument
  ///   for a non-finite pose or tolerance <= 0.
  std::vector<GraspContact> LinkContacts(int link, const Eigen::Isometry3d& X_OL,
                                         double tolerance) const;
  /// Certified lower bound on the distance (m) between hand link `link` at
  /// X_OL and the object; negative when they intersect.
  /// @throws std::out_of_range for a bad link index.
  double LinkObjectDistance(int link, const Eigen::Isometry3d& X_OL) const;
  /// Lowest point (z_O, m) of the hand's collision geometry at X_OH, joints.
  double HandLowestPoint(const Eigen::Isometry3d& X_OH, const Eigen::VectorXd& joints) const;

 private:
  std::unique_ptr<internal::SimModel> data_;
};

}  // namespace graspx::planner
