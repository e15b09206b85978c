# The bottom library: the one shape vocabulary (shapes, triangle meshes) and
# certified distances (GJK, mesh trees). Depends on Eigen only.
graspx_add_library(geometry DEPS Eigen3::Eigen)
