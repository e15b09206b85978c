#pragma once
// A Bullet dynamics world (btDiscreteDynamicsWorld or
// btMultiBodyDynamicsWorld) that runs a contact fix-up between collision
// detection and the solver (BulletScene's per-point friction and the removal
// of contacts between hand links that do not collide). Included only by
// bullet_scene.cpp and bullet_multibody.cpp.
#include <functional>
#include <utility>

#include <btBulletDynamicsCommon.h>

namespace graspx::dynamics {

template <class World, class Solver>
class FixupWorld : public World {
 public:
  FixupWorld(btDispatcher* d, btBroadphaseInterface* b, Solver* s, btCollisionConfiguration* c,
             std::function<void()> fixup)
      : World(d, b, s, c), fixup_(std::move(fixup)) {}
  void performDiscreteCollisionDetection() override {
    World::performDiscreteCollisionDetection();
    fixup_();
  }

 private:
  std::function<void()> fixup_;
};

}  // namespace graspx::dynamics
