graspx_add_library(dynamics
  DEPS graspx::planner graspx::geometry
  PRIVATE_DEPS graspx::core ${BULLET_LIBRARIES}
  SYSTEM_INCLUDES ${BULLET_INCLUDE_DIRS})
