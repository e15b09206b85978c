# The bottom library: the input-error type, the JSON field reader, the atomic
# file writer and the data dir lookup every other library uses. Standard
# library, nlohmann_json and libdl only.
graspx_add_library(core
  DEPS nlohmann_json::nlohmann_json)

# The data dir lookup (data_dir.h) is the only file compiled with the source
# and build paths and the install layout.
file(RELATIVE_PATH _graspx_lib_to_data "/${CMAKE_INSTALL_LIBDIR}" "/${GRASPX_INSTALL_DATADIR}")
set_source_files_properties(src/data_dir.cpp PROPERTIES COMPILE_DEFINITIONS
  "GRASPX_SOURCE_DATA_DIR=\"${PROJECT_SOURCE_DIR}\";GRASPX_BUILD_LIBRARY_DIR=\"${CMAKE_CURRENT_BINARY_DIR}\";GRASPX_INSTALLED_DATA_FROM_LIBRARY=\"${_graspx_lib_to_data}\"")
target_link_libraries(graspx_core PRIVATE ${CMAKE_DL_LIBS})
