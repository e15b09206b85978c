// Fuzz target: the input of `graspx quality --input FILE` (contact sets or
// wrench sets, shared/reference/quality.md), both metrics, run in process.
#include <cstddef>
#include <cstdint>

#include "cli_harness.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const bool silenced = (graspx::fuzz::SilenceCommandOutput(), true);
  (void)silenced;
  const auto path = graspx::fuzz::WriteInput("input.quality.json", data, size);
  graspx::fuzz::ExpectCleanError([&] {
    graspx::fuzz::RunCommand({"quality", "--input", path.string(), "--json"});
  });
  return 0;
}
