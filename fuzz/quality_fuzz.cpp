// Fuzz target: the input of `graspx quality --input FILE` (contact sets or
// wrench sets, shared/reference/quality.md), evaluated as the command does
// (experience::EvaluateQuality) with both metrics, once with each epsilon_l1
// method (fast and qhull).
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_util.h"
#include "graspx/core/json_reader.h"
#include "graspx/experience/quality.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  graspx::fuzz::ExpectCleanError([&] {
    const auto doc = graspx::core::JsonDocument::Parse(text, "input.quality.json");
    for (const char* method : {"fast", "qhull"}) {
      graspx::experience::EvaluateQuality(doc, {"epsilon_l1,volume_l1", method});
    }
  });
  return 0;
}
