# The use cases above the planner, dynamics and database: build sweeps and
# manifests, scene queries, robustness studies, record conversion, and the
# JSON documents every command prints. The CLI and the Python module are thin
# layers on top (docs/architecture.md).
graspx_add_library(experience
  DEPS graspx::core graspx::objects graspx::hands graspx::planner graspx::dynamics
       graspx::database nlohmann_json::nlohmann_json Threads::Threads)
if(MPI_C_FOUND)
  target_link_libraries(graspx_experience PRIVATE MPI::MPI_C)
  target_compile_definitions(graspx_experience PRIVATE GRASPX_HAVE_MPI=1)
endif()
