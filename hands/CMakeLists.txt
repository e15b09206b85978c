graspx_add_library(hands
  DEPS Eigen3::Eigen
  PRIVATE_DEPS ${urdfdom_LIBRARIES} nlohmann_json::nlohmann_json
  SYSTEM_INCLUDES ${urdfdom_INCLUDE_DIRS})
