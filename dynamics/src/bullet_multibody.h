#pragma once
// The hand as one reduced-coordinate Bullet multibody (Featherstone,
// btMultiBody): a fixed base (the palm and the links welded to it) whose
// pose the arm sets every step, one revolute link per moving joint (the
// child link and its welded descendants), the joints exact by construction.
// DynamicOptions::hand_dynamics = kMultiBody (execute.h); the rigid-body
// hand (btHingeConstraint) is in bullet_scene.cpp. Includes Bullet: only for
// bullet_scene.cpp and bullet_multibody.cpp.
//
// Frames: W world, B a body's frame (origin at its COM, principal axes; the
// base's is the hand frame H), P the parent body's frame. SI units.
#include <functional>
#include <memory>
#include <vector>

#include <btBulletDynamicsCommon.h>
#include <Eigen/Geometry>

class btMultiBody;
class btMultiBodyDynamicsWorld;
class btMultiBodyJointMotor;
class btMultiBodyConstraint;

namespace graspx::dynamics {

/// One revolute link of the multibody: a moving body of the hand.
struct MultiBodyLinkSpec {
  double mass = 0.0;                                            ///< kg
  Eigen::Vector3d principal = Eigen::Vector3d::Zero();          ///< kg m^2, in B
  int parent = -1;                                              ///< parent link, -1: the base
  Eigen::Isometry3d X_PB_zero = Eigen::Isometry3d::Identity();  ///< B in P at joint angle 0
  Eigen::Vector3d axis_B = Eigen::Vector3d::UnitZ();            ///< unit joint axis in B
  Eigen::Vector3d p_BJ = Eigen::Vector3d::Zero();               ///< the joint's origin in B (m)
  double q_start = 0.0;                                         ///< rad
  double lower = 0.0, upper = 0.0;                              ///< joint range (rad)
  btCollisionShape* shape = nullptr;                            ///< owned by the caller
};

/// The world of a multibody hand: btMultiBodyDynamicsWorld with
/// btMultiBodyConstraintSolver, calling `fixup` after every collision
/// detection (as the rigid-body world does). `solver` receives the solver
/// (destroy it after the world).
std::unique_ptr<btDiscreteDynamicsWorld> MakeMultiBodyWorld(
    btDispatcher* dispatcher, btBroadphaseInterface* broadphase, btCollisionConfiguration* config,
    std::function<void()> fixup, std::unique_ptr<btConstraintSolver>* solver);

/// The multibody hand in a MakeMultiBodyWorld world. Body 0 is the base,
/// body b >= 1 the link b - 1. The colliders' user index is the body index;
/// two bodies' colliders meet when collide(a, b) (set by SetBodyPairs; all
/// pairs until then).
class MultiBodyHand {
 public:
  /// Builds the multibody at base pose X_WB (the base's frame) with the
  /// joint angles q_start and adds it, its colliders (group, mask) and its
  /// joint limits and motors to `world`.
  MultiBodyHand(btDiscreteDynamicsWorld* world, const Eigen::Isometry3d& X_WB,
                btCollisionShape* base_shape, const std::vector<MultiBodyLinkSpec>& links,
                int group, int mask);
  ~MultiBodyHand();
  MultiBodyHand(const MultiBodyHand&) = delete;
  MultiBodyHand& operator=(const MultiBodyHand&) = delete;

  int num_bodies() const { return static_cast<int>(colliders_.size()); }
  btCollisionObject* collider(int body) const;
  /// The body pairs whose colliders meet (num_bodies x num_bodies).
  void SetBodyPairs(std::vector<std::vector<bool>> collide);
  /// Moves the fixed base to X_WB and the links with it (their colliders too).
  void SetBasePose(const Eigen::Isometry3d& X_WB);
  double JointAngle(int link) const;  ///< rad
  double JointRate(int link) const;   ///< rad/s
  /// Adds a joint torque (N m) for the next step (cleared after it).
  void AddJointTorque(int link, double tau);
  /// The joint's velocity motor for the next steps: towards `rate` (rad/s)
  /// with at most `max_impulse` (N m s) per step; off when !on (its row
  /// then leaves the solver).
  void SetMotor(int link, bool on, double rate, double max_impulse);
  /// Before a step of `dt` (s): a joint's limit rows are in the solver only
  /// when the joint is within kLimitReach + |rate| dt of a limit. Farther
  /// away its rows carry no impulse (a limit row lets the joint approach
  /// at up to distance / dt), so leaving them out changes nothing but the
  /// cost.
  void UpdateLimitRows(double dt);
  static constexpr double kLimitReach = 0.1;  ///< rad: 100 rad/s (Bullet's rate cap) x 1 ms

 private:
  class Collider;
  btDiscreteDynamicsWorld* world_;
  std::unique_ptr<btMultiBody> body_;
  std::vector<std::unique_ptr<Collider>> colliders_;
  std::vector<std::unique_ptr<btMultiBodyConstraint>> limits_;
  std::vector<std::unique_ptr<btMultiBodyJointMotor>> motors_;
  std::vector<bool> limit_in_, motor_in_;  // per link: its rows are in the world
  std::vector<double> lower_, upper_;      // per link: the joint range (rad)
  std::vector<std::vector<bool>> collide_;
};

}  // namespace graspx::dynamics
