// Fuzz target: the scene file of `graspx query --scene FILE`, run in process
// against a small database built once (orange x barrett wrap, 2x2x2 grid).
// Scene objects may name the mesh next to the input ("box.obj").
#include <cstddef>
#include <cstdint>

#include "cli_harness.h"
#include "fuzz_util.h"

namespace {

const char kBoxObj[] =
    "v 0 0 0\nv 0.1 0 0\nv 0.1 0.1 0\nv 0 0.1 0\nv 0 0 0.1\nv 0.1 0 0.1\nv 0.1 0.1 0.1\n"
    "v 0 0.1 0.1\nf 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\n"
    "f 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string db = [] {
    graspx::fuzz::SilenceCommandOutput();
    graspx::fuzz::WriteInput("box.obj", reinterpret_cast<const uint8_t*>(kBoxObj),
                             sizeof(kBoxObj) - 1);
    const std::string path = (graspx::fuzz::ScratchDir() / "fixture.db").string();
    graspx::fuzz::RunCommand({"build", "--db", path, "--object", "orange", "--hand", "barrett",
                              "--grasp", "wrap", "--grid", "2x2x2", "--threads", "1", "--quiet"});
    return path;
  }();
  const auto path = graspx::fuzz::WriteInput("input.scene.json", data, size);
  graspx::fuzz::ExpectCleanError([&] {
    graspx::fuzz::RunCommand({"query", "--db", db, "--scene", path.string()});
  });
  return 0;
}
