graspx_add_library(objects
  DEPS graspx::core graspx::geometry Eigen3::Eigen
  PRIVATE_DEPS fcl assimp::assimp nlohmann_json::nlohmann_json Qhull::qhull_r)
