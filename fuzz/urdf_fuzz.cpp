// Fuzz target: the URDF of a hand. The input is the URDF that the Barrett
// hand's description (hands/models/barrett/barrett.hand.json, copied with
// its "urdf" field pointing at the input) refers to; loaded by
// hands::LoadHand as `graspx hands --hand FILE` loads it.
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "fuzz_util.h"
#include "graspx/hands/library.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::filesystem::path description = [] {
    std::ifstream in(std::filesystem::path(GRASPX_SOURCE_DIR) /
                     "hands/models/barrett/barrett.hand.json");
    std::stringstream ss;
    ss << in.rdbuf();
    nlohmann::json doc = nlohmann::json::parse(ss.str());
    doc["urdf"] = "fuzz.urdf";
    const std::string text = doc.dump();
    return graspx::fuzz::WriteInput("barrett.hand.json",
                                    reinterpret_cast<const uint8_t*>(text.data()), text.size());
  }();
  graspx::fuzz::WriteInput("fuzz.urdf", data, size);
  graspx::fuzz::ExpectCleanError([&] { graspx::hands::LoadHand(description.string()); });
  return 0;
}
