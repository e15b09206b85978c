# The command-line front end. Every sub-command lives in src/cmd_<name>.cpp and
# registers itself (see include/graspx/cli/command.h); an OBJECT library keeps
# those registrations from being dropped by the linker.
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(FILTER cli_sources EXCLUDE REGEX ".*/main\\.cpp$")
add_library(graspx_cli OBJECT ${cli_sources})
target_include_directories(graspx_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(graspx_cli PUBLIC
  graspx::experience CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(graspx_cli PRIVATE ${GRASPX_WARNINGS})
target_compile_definitions(graspx_cli PRIVATE GRASPX_VERSION="${PROJECT_VERSION}")
add_library(graspx::cli ALIAS graspx_cli)

add_executable(graspx src/main.cpp)
target_link_libraries(graspx PRIVATE graspx_cli)
target_compile_options(graspx PRIVATE ${GRASPX_WARNINGS})
target_compile_definitions(graspx PRIVATE GRASPX_VERSION="${PROJECT_VERSION}")
install(TARGETS graspx RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
