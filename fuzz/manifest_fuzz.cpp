// Fuzz target: a build manifest of `graspx build --manifest FILE` (CSV, or
// JSON when it starts with '{' or '['), read as the build reads it
// (experience::ReadManifest), then each entry's units and grid checked as the
// build plan checks them (experience::UnitsScale, planner::ApproachGrid::Parse
// for power and precision grasps). Loading the named objects and hands is the
// object, hand_json and urdf targets' job.
#include <cstddef>
#include <cstdint>

#include "fuzz_util.h"
#include "graspx/experience/inputs.h"
#include "graspx/experience/manifest.h"
#include "graspx/planner/approach.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // CSV or JSON by content: one file name serves both.
  const auto path = graspx::fuzz::WriteInput("input.manifest", data, size);
  graspx::fuzz::ExpectCleanError([&] {
    for (const auto& job : graspx::experience::ReadManifest(path, "m", "")) {
      graspx::experience::UnitsScale(job.units);
      if (job.grid.empty()) continue;
      for (const bool precision : {false, true}) {
        graspx::planner::ApproachGrid::Parse(job.grid, precision);
      }
    }
  });
  return 0;
}
