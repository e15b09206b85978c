# One GoogleTest executable per tests/<folder>/<name>_test.cpp.
find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB_RECURSE test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src ${test_sources})
  get_filename_component(name ${src} NAME_WE)
  get_filename_component(dir ${src} DIRECTORY)
  get_filename_component(folder ${dir} NAME)
  set(target ${folder}_${name})
  add_executable(${target} ${src})
  target_link_libraries(${target} PRIVATE GTest::gtest GTest::gtest_main graspx::core)
  if(folder STREQUAL "cli")
    # The CLI tests read the databases they build with sqlite3.
    target_link_libraries(${target} PRIVATE graspx_cli SQLite::SQLite3)
    add_dependencies(${target} graspx)
    if(MPI_C_FOUND)  # graspx build shares its work among MPI ranks
      target_compile_definitions(${target} PRIVATE GRASPX_TEST_MPI=1)
    endif()
  elseif(folder STREQUAL "hostile")  # runs the executable on tests/hostile/
    target_link_libraries(${target} PRIVATE SQLite::SQLite3)
    add_dependencies(${target} graspx)
  else()
    # White-box tests may use what the library's implementation uses (its
    # private dependencies: FCL, SQLite, ...), as they include its src/.
    get_target_property(library_deps graspx_${folder} LINK_LIBRARIES)
    if(NOT library_deps)
      set(library_deps "")
    endif()
    target_link_libraries(${target} PRIVATE graspx::${folder} ${library_deps})
  endif()
  target_compile_options(${target} PRIVATE ${GRASPX_WARNINGS})
  target_compile_definitions(${target} PRIVATE
    GRASPX_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    GRASPX_YCB_DIR="${PROJECT_SOURCE_DIR}/data/ycb"
    GRASPX_EXE="$<TARGET_FILE:graspx>")
  if(name STREQUAL "fcl_accuracy_test")
    target_link_libraries(${target} PRIVATE fcl)  # FCL itself, against graspx's GJK
  endif()
  if(folder STREQUAL "core")
    target_compile_definitions(${target} PRIVATE GRASPX_CORE_LIBRARY="$<TARGET_FILE:graspx_core>")
  endif()
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60)
endforeach()
