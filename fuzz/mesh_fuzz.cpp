// Fuzz target: a mesh file of one format (GRASPX_FUZZ_EXT, e.g. ".stl"),
// loaded as `graspx object-info --object FILE` loads it (objects::LoadObject:
// assimp import, weld, validation, mass properties, convex hull, collision
// model).
#include <cstddef>
#include <cstdint>

#include "fuzz_util.h"
#include "graspx/objects/library.h"

#ifndef GRASPX_FUZZ_EXT
#error "define GRASPX_FUZZ_EXT, the file extension of the format, e.g. \".obj\""
#endif

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = graspx::fuzz::WriteInput(std::string("input") + GRASPX_FUZZ_EXT, data, size);
  graspx::fuzz::ExpectCleanError([&] { graspx::objects::LoadObject(path.string()); });
  return 0;
}
