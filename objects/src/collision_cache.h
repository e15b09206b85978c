#pragma once
// Private: the per-Object cache of FCL collision parts (see collision.cpp).
#include <memory>

namespace graspx::objects::internal {
struct CollisionCache;
std::shared_ptr<CollisionCache> NewCollisionCache();
}  // namespace graspx::objects::internal
