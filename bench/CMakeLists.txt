# Every bench/<name>_bench.cpp is one Google Benchmark executable.
find_package(benchmark REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE benchmark::benchmark graspx::experience)
  if(name STREQUAL "quality_bench")
    target_link_libraries(${name} PRIVATE Qhull::qhull_r)  # the facet structure table
  endif()
  if(name STREQUAL "fcl_distance_bench")
    target_link_libraries(${name} PRIVATE fcl)  # FCL itself, against graspx's GJK
  endif()
  target_compile_options(${name} PRIVATE ${GRASPX_WARNINGS})
  target_compile_definitions(${name} PRIVATE
    GRASPX_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    GRASPX_YCB_DIR="${PROJECT_SOURCE_DIR}/data/ycb")
endforeach()
