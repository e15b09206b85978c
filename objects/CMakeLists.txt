graspx_add_library(objects
  DEPS Eigen3::Eigen
  PRIVATE_DEPS graspx::core fcl assimp::assimp nlohmann_json::nlohmann_json Qhull::qhull_r)
