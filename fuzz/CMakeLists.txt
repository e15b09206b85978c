# libFuzzer targets (clang only), built when GRASPX_BUILD_FUZZERS=ON. The
# libraries must be compiled with -fsanitize=fuzzer-no-link (coverage) and the
# sanitizers: scripts/fuzz.sh configures such a build directory. One target
# per input the toolkit reads; the mesh target once per accepted format.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "GRASPX_BUILD_FUZZERS needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()

function(graspx_add_fuzzer name source)
  cmake_parse_arguments(ARG "" "" "DEPS;DEFINITIONS" ${ARGN})
  add_executable(fuzz_${name} ${source})
  target_link_libraries(fuzz_${name} PRIVATE ${ARG_DEPS} nlohmann_json::nlohmann_json)
  target_compile_options(fuzz_${name} PRIVATE ${GRASPX_WARNINGS} -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${name} PRIVATE GRASPX_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                  ${ARG_DEFINITIONS})
endfunction()

# Every mesh format of interface.md ("OBJ, STL, PLY, DAE, OFF, glTF ...").
foreach(ext obj stl ply off dae gltf glb)
  graspx_add_fuzzer(mesh_${ext} mesh_fuzz.cpp DEPS graspx::objects
                    DEFINITIONS GRASPX_FUZZ_EXT=".${ext}")
endforeach()
graspx_add_fuzzer(object object_fuzz.cpp DEPS graspx::objects)
graspx_add_fuzzer(hand_json hand_json_fuzz.cpp DEPS graspx::hands)
graspx_add_fuzzer(urdf urdf_fuzz.cpp DEPS graspx::hands)

# The use-case library's readers (scene file, manifest, quality input),
# compiled from experience/'s sources without the rest of graspx_experience,
# which links the dynamics (Bullet) and database libraries that these readers
# never call: stage 20 builds only what its targets run. The one dynamics
# function on the way (ParseControlLaw, from experience/src/inputs.cpp) comes
# with its file. A reader that starts calling more of experience/ fails to
# link here: add the file it calls.
add_library(graspx_fuzz_readers STATIC
  ${PROJECT_SOURCE_DIR}/experience/src/scene_file.cpp
  ${PROJECT_SOURCE_DIR}/experience/src/manifest.cpp
  ${PROJECT_SOURCE_DIR}/experience/src/quality.cpp
  ${PROJECT_SOURCE_DIR}/experience/src/inputs.cpp
  ${PROJECT_SOURCE_DIR}/dynamics/src/grasp_controller.cpp)
target_include_directories(graspx_fuzz_readers PUBLIC ${PROJECT_SOURCE_DIR}/experience/include
                                                      ${PROJECT_SOURCE_DIR}/dynamics/include)
target_link_libraries(graspx_fuzz_readers PUBLIC graspx::core graspx::objects graspx::hands
                                                 graspx::planner nlohmann_json::nlohmann_json)
target_compile_options(graspx_fuzz_readers PRIVATE ${GRASPX_WARNINGS})
graspx_add_fuzzer(scene scene_fuzz.cpp DEPS graspx_fuzz_readers)
graspx_add_fuzzer(manifest manifest_fuzz.cpp DEPS graspx_fuzz_readers)
graspx_add_fuzzer(quality quality_fuzz.cpp DEPS graspx_fuzz_readers)

set(fuzzers)
foreach(ext obj stl ply off dae gltf glb)
  list(APPEND fuzzers fuzz_mesh_${ext})
endforeach()
add_custom_target(fuzzers DEPENDS ${fuzzers} fuzz_object fuzz_hand_json fuzz_urdf fuzz_scene
                                  fuzz_manifest fuzz_quality)
