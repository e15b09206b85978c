# console_bridge: urdfdom's logger, used directly to capture parse errors.
set(_graspx_hands_cb "")
if(TARGET console_bridge::console_bridge)
  set(_graspx_hands_cb console_bridge::console_bridge)
endif()
graspx_add_library(hands
  DEPS graspx::core graspx::geometry Eigen3::Eigen
  PRIVATE_DEPS urdfdom::urdfdom_model ${_graspx_hands_cb} nlohmann_json::nlohmann_json)
