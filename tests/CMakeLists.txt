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
  target_link_libraries(${target} PRIVATE GTest::gtest GTest::gtest_main)
  if(folder STREQUAL "cli")
    target_link_libraries(${target} PRIVATE graspx_cli)
    add_dependencies(${target} graspx)
  else()
    target_link_libraries(${target} PRIVATE graspx::${folder})
  endif()
  target_compile_options(${target} PRIVATE ${GRASPX_WARNINGS})
  target_compile_definitions(${target} PRIVATE
    GRASPX_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    GRASPX_YCB_DIR="${PROJECT_SOURCE_DIR}/data/ycb"
    GRASPX_EXE="$<TARGET_FILE:graspx>")
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60)
endforeach()
