graspx_add_library(dynamics
  DEPS graspx::planner graspx::geometry
  PRIVATE_DEPS ${BULLET_LIBRARIES}
  SYSTEM_INCLUDES ${BULLET_INCLUDE_DIRS})
