// The hand as one Featherstone multibody (see bullet_multibody.h).
#include "bullet_multibody.h"

#include <cmath>
#include <utility>

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include "bullet_shapes.h"
#include "fixup_world.h"

namespace graspx::dynamics {

namespace {

using MultiBodyGraspWorld = FixupWorld<btMultiBodyDynamicsWorld, btMultiBodyConstraintSolver>;

btQuaternion BtQuat(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q(R);
  return btQuaternion(q.x(), q.y(), q.z(), q.w());
}

}  // namespace

std::unique_ptr<btDiscreteDynamicsWorld> MakeMultiBodyWorld(
    btDispatcher* dispatcher, btBroadphaseInterface* broadphase, btCollisionConfiguration* config,
    std::function<void()> fixup, std::unique_ptr<btConstraintSolver>* solver) {
  auto s = std::make_unique<btMultiBodyConstraintSolver>();
  auto world = std::make_unique<MultiBodyGraspWorld>(dispatcher, broadphase, s.get(), config,
                                                     std::move(fixup));
  *solver = std::move(s);
  return world;
}

/// A link collider whose collisions within the hand follow the body pairs
/// (Bullet's own rule, parent links only, is replaced).
class MultiBodyHand::Collider : public btMultiBodyLinkCollider {
 public:
  Collider(btMultiBody* mb, int link, const std::vector<std::vector<bool>>* collide)
      : btMultiBodyLinkCollider(mb, link), collide_(collide) {}
  bool checkCollideWithOverride(const btCollisionObject* co) const override {
    const btMultiBodyLinkCollider* other = btMultiBodyLinkCollider::upcast(co);
    if (other == nullptr || other->m_multiBody != m_multiBody) return true;
    return (*collide_)[m_link + 1][other->m_link + 1];
  }

 private:
  const std::vector<std::vector<bool>>* collide_;
};

MultiBodyHand::MultiBodyHand(btDiscreteDynamicsWorld* world, const Eigen::Isometry3d& X_WB,
                             btCollisionShape* base_shape,
                             const std::vector<MultiBodyLinkSpec>& links, int group, int mask)
    : world_(world) {
  auto* mbw = static_cast<btMultiBodyDynamicsWorld*>(world);
  const int n = static_cast<int>(links.size());
  collide_.assign(n + 1, std::vector<bool>(n + 1, true));
  // The base's mass and inertia do not enter a fixed base's dynamics.
  body_ = std::make_unique<btMultiBody>(n, 1.0, btVector3(1, 1, 1), true, false);
  body_->setBaseWorldTransform(Bt(X_WB));
  for (int i = 0; i < n; ++i) {
    const MultiBodyLinkSpec& l = links[i];
    // Bullet: rotParentToThis maps P vectors to B at angle 0; the pivot
    // offset from the parent's COM in P; from the pivot to this COM in B.
    body_->setupRevolute(i, l.mass, Bt(l.principal), l.parent,
                         BtQuat(l.X_PB_zero.linear().transpose()), Bt(l.axis_B),
                         Bt(l.X_PB_zero * l.p_BJ), Bt(-l.p_BJ), false);
  }
  body_->finalizeMultiDof();
  for (int i = 0; i < n; ++i) {
    body_->setJointPos(i, links[i].q_start);
    body_->setJointVel(i, 0.0);
  }
  body_->setLinearDamping(0.0);
  body_->setAngularDamping(0.0);
  body_->setCanSleep(false);
  body_->setHasSelfCollision(true);  // decided by the colliders' body pairs
  mbw->addMultiBody(body_.get());
  for (int b = 0; b <= n; ++b) {
    auto c = std::make_unique<Collider>(body_.get(), b - 1, &collide_);
    c->setCollisionShape(b == 0 ? base_shape : links[b - 1].shape);
    c->setUserIndex(b);
    c->setFriction(1.0);  // every hand point's friction is set by the scene's fix-up
    c->setRestitution(0.0);
    c->setActivationState(DISABLE_DEACTIVATION);
    if (b == 0) {
      c->setCollisionFlags(c->getCollisionFlags() | btCollisionObject::CF_STATIC_OBJECT);
      body_->setBaseCollider(c.get());
    } else {
      body_->getLink(b - 1).m_collider = c.get();
    }
    colliders_.push_back(std::move(c));
  }
  SetBasePose(X_WB);
  for (int b = 0; b <= n; ++b) world->addCollisionObject(colliders_[b].get(), group, mask);
  for (int i = 0; i < n; ++i) {
    limits_.push_back(std::make_unique<btMultiBodyJointLimitConstraint>(
        body_.get(), i, links[i].lower, links[i].upper));
    motors_.push_back(std::make_unique<btMultiBodyJointMotor>(body_.get(), i, 0.0, 0.0));
    lower_.push_back(links[i].lower);
    upper_.push_back(links[i].upper);
  }
  limit_in_.assign(n, false);
  motor_in_.assign(n, false);
}

MultiBodyHand::~MultiBodyHand() {
  auto* mbw = static_cast<btMultiBodyDynamicsWorld*>(world_);
  for (std::size_t i = 0; i < motors_.size(); ++i) {
    if (motor_in_[i]) mbw->removeMultiBodyConstraint(motors_[i].get());
    if (limit_in_[i]) mbw->removeMultiBodyConstraint(limits_[i].get());
  }
  for (auto& c : colliders_) world_->removeCollisionObject(c.get());
  mbw->removeMultiBody(body_.get());
}

btCollisionObject* MultiBodyHand::collider(int body) const { return colliders_[body].get(); }

void MultiBodyHand::SetBodyPairs(std::vector<std::vector<bool>> collide) {
  collide_ = std::move(collide);
}

void MultiBodyHand::SetBasePose(const Eigen::Isometry3d& X_WB) {
  body_->setBaseWorldTransform(Bt(X_WB));
  btAlignedObjectArray<btQuaternion> world_to_local;
  btAlignedObjectArray<btVector3> local_origin;
  body_->forwardKinematics(world_to_local, local_origin);
  body_->updateCollisionObjectWorldTransforms(world_to_local, local_origin);
}

double MultiBodyHand::JointAngle(int link) const { return body_->getJointPos(link); }

double MultiBodyHand::JointRate(int link) const { return body_->getJointVel(link); }

void MultiBodyHand::AddJointTorque(int link, double tau) { body_->addJointTorque(link, tau); }

namespace {

/// Adds or removes a multibody constraint; a removed one forgets its
/// impulses (they would warm-start it when it is added again).
void Place(btDiscreteDynamicsWorld* world, btMultiBodyConstraint* c, bool want, bool* in) {
  if (want == *in) return;
  auto* mbw = static_cast<btMultiBodyDynamicsWorld*>(world);
  if (want) {
    mbw->addMultiBodyConstraint(c);
  } else {
    mbw->removeMultiBodyConstraint(c);
    for (int r = 0; r < c->getNumRows(); ++r) c->internalSetAppliedImpulse(r, 0);
  }
  *in = want;
}

}  // namespace

void MultiBodyHand::SetMotor(int link, bool on, double rate, double max_impulse) {
  btMultiBodyJointMotor* m = motors_[link].get();
  m->setVelocityTarget(on ? rate : 0.0);
  m->setMaxAppliedImpulse(on ? max_impulse : 0.0);
  bool in = motor_in_[link];
  Place(world_, m, on, &in);
  motor_in_[link] = in;
}

void MultiBodyHand::UpdateLimitRows(double dt) {
  for (std::size_t i = 0; i < limits_.size(); ++i) {
    const int link = static_cast<int>(i);
    const double q = body_->getJointPos(link);
    const double reach = kLimitReach + std::abs(body_->getJointVel(link)) * dt;
    bool in = limit_in_[i];
    Place(world_, limits_[i].get(), q - lower_[i] < reach || upper_[i] - q < reach, &in);
    limit_in_[i] = in;
  }
}

}  // namespace graspx::dynamics
