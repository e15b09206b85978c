# The bottom library: the data dir lookup (more of what every library uses
# lands here: issue 10).
graspx_add_library(core)

# The data dir lookup (data_dir.h) is the only file compiled with the source
# and build paths and the install layout.
file(RELATIVE_PATH _graspx_lib_to_data "/${CMAKE_INSTALL_LIBDIR}" "/${GRASPX_INSTALL_DATADIR}")
set_source_files_properties(src/data_dir.cpp PROPERTIES COMPILE_DEFINITIONS
  "GRASPX_SOURCE_DATA_DIR=\"${PROJECT_SOURCE_DIR}\";GRASPX_BUILD_LIBRARY_DIR=\"${CMAKE_CURRENT_BINARY_DIR}\";GRASPX_INSTALLED_DATA_FROM_LIBRARY=\"${_graspx_lib_to_data}\"")
target_link_libraries(graspx_core PRIVATE ${CMAKE_DL_LIBS})
