// Fuzz target: an object description (JSON, docs/objects.md), loaded as
// `graspx object-info --object FILE.json [--model M]` loads it, for each of
// its models. Its "mesh" field may name the mesh next to it (a small box,
// written once), so that mesh-based descriptions are reached too.
#include <cstddef>
#include <cstdint>

#include "fuzz_util.h"
#include "graspx/objects/library.h"

namespace {

const char kBoxObj[] =
    "v 0 0 0\nv 0.1 0 0\nv 0.1 0.1 0\nv 0 0.1 0\nv 0 0 0.1\nv 0.1 0 0.1\nv 0.1 0.1 0.1\n"
    "v 0 0.1 0.1\nf 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\n"
    "f 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const auto box = graspx::fuzz::WriteInput(
      "box.obj", reinterpret_cast<const uint8_t*>(kBoxObj), sizeof(kBoxObj) - 1);
  (void)box;
  const auto path = graspx::fuzz::WriteInput("object.json", data, size);
  graspx::fuzz::ExpectCleanError([&] {
    for (const std::string& model : graspx::objects::DescriptionModels(path)) {
      graspx::objects::LoadObject(path.string(), model);
    }
  });
  return 0;
}
