graspx_add_library(dynamics
  DEPS graspx::planner graspx::geometry
  PRIVATE_DEPS graspx::core ${BULLET_LIBRARIES}
  SYSTEM_INCLUDES ${BULLET_INCLUDE_DIRS})

# The kinematic vs dynamic agreement study (docs/dynamics.md); not installed.
add_executable(graspx_dynamic_agreement tools/agreement.cpp)
target_link_libraries(graspx_dynamic_agreement PRIVATE graspx::dynamics graspx::objects
                      graspx::hands)
target_compile_options(graspx_dynamic_agreement PRIVATE ${GRASPX_WARNINGS})
