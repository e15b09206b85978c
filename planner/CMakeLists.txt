graspx_add_library(planner
  DEPS graspx::core graspx::geometry graspx::objects graspx::hands Eigen3::Eigen Threads::Threads
  PRIVATE_DEPS Qhull::qhull_r)
