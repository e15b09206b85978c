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
# Inputs read inside a command: run the command in process (cli_harness.h).
graspx_add_fuzzer(quality quality_fuzz.cpp DEPS graspx_cli)
graspx_add_fuzzer(scene scene_fuzz.cpp DEPS graspx_cli)

set(fuzzers)
foreach(ext obj stl ply off dae gltf glb)
  list(APPEND fuzzers fuzz_mesh_${ext})
endforeach()
add_custom_target(fuzzers DEPENDS ${fuzzers} fuzz_object fuzz_hand_json fuzz_urdf fuzz_quality
                                  fuzz_scene)
