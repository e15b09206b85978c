#pragma once
/// @file
/// The contacts that the judgement of a settled dynamic grasp evaluates
/// (docs/dynamics.md, "Judgement").
///
/// GraspIt!, whose dynamics the seed judged its dynamic grasps in, takes the
/// contacts of its dynamics from its own collision detection: every contact
/// region between two bodies within Contact::THRESHOLD (0.1 mm) is
/// represented by its vertices, the same contact model as its static
/// autoGrasp (its bodies never interpenetrate: a step that would is cut
/// back). Bullet instead lets touching bodies overlap a little and keeps at
/// most four manifold points per body pair, of which a capsule link lying
/// on a face typically has one or two carrying force. The region rule below
/// gives the dynamic judgement GraspIt!'s contacts: for every link that
/// Bullet reports in contact with the object, the contact regions of the
/// planner's kinematic contact detector (planner::GraspSimulator::
/// LinkContacts, the code of the kinematic final grasp) at the link's
/// settled pose.
///
/// Frames: O the object frame carried along with the object (its current
/// pose), L link frames. SI units.
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspx/planner/grasp_simulator.h"

namespace graspx::dynamics {

/// Which contacts the judgement evaluates.
enum class JudgementContacts {
  /// GraspIt!'s contact model: the contact-region vertices of the links
  /// Bullet reports in contact (RegionContacts). The default.
  kContactRegions,
  /// Bullet's manifold points that carried force in the last step (positive
  /// normal impulse): the rule before the region rule, kept to compare.
  kBulletPoints,
};

/// A hand link that the physics engine reports in contact with the object:
/// the normal and depth of its deepest contact point that carried force.
struct LinkInContact {
  int link = -1;
  Eigen::Vector3d n_O = Eigen::Vector3d::UnitZ();  ///< unit normal, from the link into the object
  double penetration = 0.0;  ///< how far the engine's surfaces overlap there (m, >= 0)
};

/// The contacts of `links` with the object by GraspIt!'s contact model.
/// For each link at X_OL[link]: when it intersects the object's exact
/// geometry it is first moved out along -n_O by the smallest shift s that
/// separates them (bisection to 0.1 um; the overlap of the engine's bodies
/// is the analogue of GraspIt!'s contact threshold, its bodies touch
/// without overlapping); then the contacts are sim.LinkContacts at the
/// (moved) pose with tolerance s + `tolerance`: the region vertices of the
/// link's surface that lay inside the object or within `tolerance` of it,
/// on the object's surface, with the object's normal and the friction of
/// the link's material there. A link that a shift of 5 mm does not
/// separate gives no contacts and is appended to `unseparated` (if given).
/// @throws std::invalid_argument for tolerance <= 0, a bad link, a
///   non-unit normal or a negative penetration; std::out_of_range when
///   X_OL has no pose for a link.
std::vector<planner::GraspContact> RegionContacts(const planner::GraspSimulator& sim,
                                                  const std::vector<Eigen::Isometry3d>& X_OL,
                                                  const std::vector<LinkInContact>& links,
                                                  double tolerance,
                                                  std::vector<int>* unseparated = nullptr);

/// The shift (m, >= 0) of link `link` along the unit direction u_O that
/// separates it from the object, to within `resolution` (m) above the
/// smallest one: 0 when it does not intersect; negative when `max_shift`
/// (m) does not separate them.
double SeparatingShift(const planner::GraspSimulator& sim, int link, const Eigen::Isometry3d& X_OL,
                       const Eigen::Vector3d& u_O, double initial_guess, double max_shift = 5e-3,
                       double resolution = 1e-7);

}  // namespace graspx::dynamics
