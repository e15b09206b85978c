#pragma once
// The Bullet world of one dynamic grasp execution: the table, the object
// (one dynamic compound body), the hand (a kinematic root body held by the
// arm, a dynamic body per moving link with its welded descendants, hinges at
// the URDF joints with their limits; or the same bodies as one multibody,
// SceneParams::multibody), self-collision by GraspIt!'s rule and the contact
// materials. This header is free of Bullet (pimpl): only bullet_scene.cpp,
// bullet_multibody.cpp and bullet_shapes.cpp include Bullet.
//
// Frames: W the world = the object frame O at the start (z up, table top at
// z = 0, gravity -z), H the hand base, L link frames. SI units.
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspx/dynamics/execute.h"
#include "graspx/hands/hand_model.h"
#include "graspx/objects/object.h"
#include "hand_drive.h"

namespace graspx::dynamics {

constexpr double kGravity = 9.81;  ///< m/s^2

/// The surface materials of the contact pairs that involve the hand (names
/// of planner/materials.h): a contact on a tactile pad (hands::OnSensorPatch)
/// has the pad's material, elsewhere the link's.
struct HandMaterials {
  std::vector<std::string> link;              ///< per link
  std::vector<std::vector<std::string>> pad;  ///< per link, per sensor
  std::string object;                         ///< the object's material
  std::string table = "wood";
};

/// The hand model's materials (hands::Link::material,
/// hands::TactileSensor::material), as the kinematic simulator uses them.
HandMaterials HandMaterialsOf(const hands::HandModel& hand, const std::string& object_material);

/// The range (rad) a joint may move in: its URDF limits within the range
/// its DOF's limits give it through the coupling (ratio * dof + offset), as
/// the kinematic simulator stops a DOF at its limits (the Robonaut ring and
/// little joints allow 2.97 rad, their DOFs 1.57). The URDF limits when the
/// two do not overlap.
std::pair<double, double> JointRange(const hands::HandModel& hand, int joint);

/// The margin (m) by which Bullet's surface of the object lies outside its
/// exact surface: 0.5 mm when it has hull pieces (a cone, a tube, a mesh:
/// btConvexHullShape's margin is outside its points), else 0 (boxes and
/// cylinders have their margin inside, spheres and capsules none).
double ObjectOutsideMargin(const objects::Object& object);

/// The settings of the world: the numerical fields of DynamicOptions
/// (step, the solver fields, drive_all_dofs, cull_pairs, hand_dynamics;
/// units, ranges and defaults there; the controller's fields are not read
/// here) and the self-collision pairs.
struct SceneParams {
  DynamicOptions options;
  /// The hand link pairs that collide with each other (the kinematic
  /// simulator's, planner::GraspSimulator::SelfCollisionPairs), except those
  /// that already penetrate at the preshape; empty: none do.
  std::vector<std::pair<int, int>> self_pairs;
  /// The hand is one reduced-coordinate multibody (bullet_multibody.h).
  bool multibody() const { return options.hand_dynamics == HandDynamics::kMultiBody; }
};

/// The bodies a contact point is between.
enum class PairKind { kHandObject, kHandTable, kHandHand, kObjectTable };

/// One contact point of the last collision detection, between body A and
/// body B: A is the hand link (kHand*), or the object (kObjectTable); B the
/// object, table or the other link.
struct ScenePoint {
  PairKind kind = PairKind::kHandObject;
  int link_a = -1, link_b = -1;  ///< hand links (-1 when the body is not the hand)
  Eigen::Vector3d p_WA = Eigen::Vector3d::Zero();  ///< point on A's surface (m)
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();  ///< point on B's surface (m)
  Eigen::Vector3d n_W = Eigen::Vector3d::UnitZ();  ///< unit normal from A into B
  double distance = 0.0;                           ///< m, < 0 when they penetrate
  double normal_force = 0.0;                       ///< N: the last step's normal impulse / step
  double mu = 0.0;                                 ///< the pair's friction coefficient
};

class BulletScene {
 public:
  /// Builds the world with the hand preshaped to `grasp` at X_WH (= X_OH at
  /// the start). DOFs with closing speed 0 are moving joints held at the
  /// preshape (params.drive_all_dofs) or welded there.
  /// @throws std::invalid_argument for an unknown material.
  BulletScene(const objects::Object& object, const hands::HandModel& hand,
              const hands::GraspType& grasp, const Eigen::Isometry3d& X_WH,
              const HandMaterials& materials, const SceneParams& params);
  ~BulletScene();
  BulletScene(const BulletScene&) = delete;
  BulletScene& operator=(const BulletScene&) = delete;

  const MovingParts& moving() const;
  /// Joint angles (rad) and rates (rad/s) measured from the body poses; a
  /// welded joint reads its preshape value and rate 0.
  void ReadJoints(Eigen::VectorXd* q, Eigen::VectorXd* qd) const;
  /// Pose of every link (X_WL), from its body.
  std::vector<Eigen::Isometry3d> LinkPoses() const;
  /// X_WO: the object frame's current pose; its COM position (m).
  Eigen::Isometry3d ObjectPose() const;
  Eigen::Vector3d ObjectCom() const;
  const Eigen::Isometry3d& wrist_pose() const;

  /// Sets the arm-held root body's pose for the next step (kinematic: its
  /// velocity follows; it pushes the object and is never pushed).
  void SetWristPose(const Eigen::Isometry3d& X_WH);
  /// Applies the joint commands of the next step (equal and opposite torques
  /// about the joint axis, hinge motors).
  void Apply(const std::vector<JointCommand>& commands);
  /// One fixed step: collision detection, solver, integration.
  void Step();
  /// Collision detection only (the world does not move).
  void DetectCollisions();
  /// The contact points of the last collision detection.
  std::vector<ScenePoint> Contacts() const;
  /// Whether the root body (palm and welded links) touches the table within
  /// `threshold` (m): Bullet makes no contacts between a kinematic and a
  /// static body, so the pair is tested explicitly.
  bool RootTouchesTable(double threshold) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace graspx::dynamics
