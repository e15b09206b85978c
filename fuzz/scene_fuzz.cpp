// Fuzz target: the scene file of `graspx query --scene FILE`, run in process
// against a small database built once (orange x barrett wrap, 2x2x2 grid).
// Scene objects may name the mesh next to the input ("box.obj").
#include <cstddef>
#include <cstdint>

#include "cli_harness.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string db = [] {
    graspx::fuzz::SilenceCommandOutput();
    graspx::fuzz::WriteInput("box.obj", reinterpret_cast<const uint8_t*>(graspx::fuzz::kBoxObj),
                             sizeof(graspx::fuzz::kBoxObj) - 1);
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
