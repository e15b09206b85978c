graspx_add_library(objects
  DEPS Eigen3::Eigen fcl
  PRIVATE_DEPS graspx::core assimp::assimp nlohmann_json::nlohmann_json Qhull::qhull_r)
