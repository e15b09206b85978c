// Fuzz target: a hand description (.hand.json, docs/hands.md), loaded as
// `graspx hands --hand FILE` loads it (hands::LoadHand). The built-in URDFs
// lie next to it, so `"urdf": "barrett.urdf"` or `"robonaut.urdf"` resolve.
#include <cstddef>
#include <cstdint>
#include <filesystem>

#include "fuzz_util.h"
#include "graspx/hands/library.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const bool copied = [] {
    for (const char* hand : {"barrett", "robonaut"}) {
      const std::filesystem::path urdf = std::filesystem::path(GRASPX_SOURCE_DIR) / "hands" /
                                         "models" / hand / (std::string(hand) + ".urdf");
      std::filesystem::copy_file(urdf, graspx::fuzz::ScratchDir() / urdf.filename(),
                                 std::filesystem::copy_options::overwrite_existing);
    }
    return true;
  }();
  (void)copied;
  const auto path = graspx::fuzz::WriteInput("fuzz.hand.json", data, size);
  graspx::fuzz::ExpectCleanError([&] { graspx::hands::LoadHand(path.string()); });
  return 0;
}
