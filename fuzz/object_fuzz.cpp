// Fuzz target: an object description (JSON, docs/objects.md), loaded as
// `graspx object-info --object FILE.json [--model M]` loads it, for each of
// its models. Its "mesh" field may name the mesh next to it (a small box,
// written once), so that mesh-based descriptions are reached too.
#include <cstddef>
#include <cstdint>

#include "fuzz_util.h"
#include "graspx/objects/library.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const auto box =
      graspx::fuzz::WriteInput("box.obj", reinterpret_cast<const uint8_t*>(graspx::fuzz::kBoxObj),
                               sizeof(graspx::fuzz::kBoxObj) - 1);
  (void)box;
  const auto path = graspx::fuzz::WriteInput("object.json", data, size);
  graspx::fuzz::ExpectCleanError([&] {
    for (const std::string& model : graspx::objects::DescriptionModels(path)) {
      graspx::objects::LoadObject(path.string(), model);
    }
  });
  return 0;
}
