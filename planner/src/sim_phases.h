#pragma once
// The phases of one kinematic grasp (docs/planner.md, "One grasp"): the
// approach along +z_P, the closing of the fingers and the contacts of the
// final grasp. Each is a function of the constant model (sim_model.h), the
// grasp type and the scratch state below.
#include <limits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sim_model.h"

namespace graspx::planner::internal {

/// The scratch state of one simulated grasp.
struct SimState {
  VectorXd dofs;   ///< DOF values (rad)
  VectorXd broke;  ///< per DOF: the DOF value at Barrett breakaway (+inf: engaged)
  VectorXd q;      ///< joint positions (rad)
  Isometry3d X_OH = Isometry3d::Identity();
  std::vector<Isometry3d> X_OL;  ///< link poses in O
  /// Per link: its last object queries (SimModel::ObjectDistance).
  std::vector<LinkQueries> last_queries;
  /// Per link: its shapes' poses at X_OL[l] (SimModel::ShapePoses), kept
  /// until Update or Translate changes X_OL[l]; the same poses. Code that
  /// writes X_OL otherwise must call Update or Translate afterwards.
  const std::vector<Isometry3d>& ShapePoses(const SimModel& model, int link) {
    PlacedShapes& p = shape_poses_[link];
    if (!p.valid) {
      model.ShapePoses(link, X_OL[link], &p.X_OS);
      p.valid = true;
    }
    return p.X_OS;
  }
  /// Moves the hand and every link by p_O (m), as X.translation() += p_O.
  void Translate(const Vector3d& p_O);
  int queries = 0;  ///< distance queries (diagnostic)

  /// Recomputes q and X_OL from dofs, broke and X_OH (hands::ForwardKinematics,
  /// then X_OH * X_HL): a link pose whose inputs are bitwise those of the
  /// last Update (its chain's joint values and, for X_OL, X_OH) is kept, not
  /// recomputed; the poses are the same.
  void Update(const SimModel& model);

  /// Update's last forward kinematics: the inputs and the poses computed from
  /// them (X_OL may since have been moved by the approach; these were not).
  struct Kinematics {
    bool valid = false;
    VectorXd q;
    Isometry3d X_OH = Isometry3d::Identity();
    std::vector<Isometry3d> X_HL, X_OL;
    std::vector<char> changed;  // per link: recomputed by this Update
  } fk;

 private:
  struct PlacedShapes {
    bool valid = false;  // X_OS is at X_OL[l]
    std::vector<Isometry3d> X_OS;
  };
  std::vector<PlacedShapes> shape_poses_;  // per link
};

/// A certified distance that is refreshed lazily: `dist` was exact when
/// `moved` was 0, and the gap is at least dist - moved. The default forces a
/// refresh before first use.
struct LazyGap {
  double dist = std::numeric_limits<double>::infinity();
  double moved = std::numeric_limits<double>::infinity();
  bool fresh = false;
  double bound() const { return dist - moved; }
};

/// How the approach ended.
enum class ApproachEnd {
  kTouched,  ///< a link came within the contact tolerance of the object
  kTable,    ///< a link met the table first
  kPassed,   ///< travelled `max_travel` without touching the object
  kInside,   ///< the hand already intersected the object at the start
};

/// Translates the hand along `dir_O` (unit) by conservative advancement
/// until the first contact with the object or the table, or `max_travel`
/// (m). Updates the state; `*travel` is the distance moved.
ApproachEnd Approach(const SimModel& model, const Vector3d& dir_O, double max_travel,
                     SimState* state, double* travel);

/// Closes every DOF of positive closing speed towards its upper limit in
/// common (fictitious) time; a link within the contact tolerance of any body
/// (the object, the table, a link it may collide with) stops, and so does
/// every DOF moving it, except the Barrett breakaway (docs/planner.md).
void Close(const SimModel& model, const hands::GraspType& grasp, SimState* state);

/// The contacts of the hand with the object: one per vertex of every contact
/// region (geometry/contact_region.h) between a link shape within the
/// contact tolerance of the object and the object, in O, with the normal
/// into the object and the friction of the link's material at that point.
std::vector<GraspContact> ObjectContacts(const SimModel& model, SimState* state);

/// As ObjectContacts for one link at X_OL within `tolerance` (m), appended to
/// `out`; a shape that intersects a part (no nearest points) gives none.
/// `last_queries`: the link's last closing queries (SimState::last_queries),
/// reused where made at this pose, or null.
void LinkObjectContacts(const SimModel& model, int link, const Isometry3d& X_OL, double tolerance,
                        int* queries, std::vector<GraspContact>* out,
                        const LinkQueries* last_queries = nullptr);

/// True when some link lies within the contact tolerance of the table.
bool TouchesTable(const SimModel& model, const SimState& state);

}  // namespace graspx::planner::internal
