graspx_add_library(database
  DEPS graspx::core Eigen3::Eigen
  PRIVATE_DEPS SQLite::SQLite3 nlohmann_json::nlohmann_json)
