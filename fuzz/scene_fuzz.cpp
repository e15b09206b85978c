// Fuzz target: the scene file of `graspx query --scene FILE`, read as the
// query reads it (experience::ReadScene: objects loaded at their planar
// poses, target, obstacles, robot reach, overlap warnings), then handed to
// the planner's applicability test as the query hands it
// (planner::SceneChecker with the Barrett hand): a scene the reader accepts
// must be one the planner accepts, or the query would fail with exit 1.
// Scene objects may name the mesh next to the input ("box.obj").
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_util.h"
#include "graspx/core/json_reader.h"
#include "graspx/experience/scene_file.h"
#include "graspx/hands/library.h"
#include "graspx/planner/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const auto box =
      graspx::fuzz::WriteInput("box.obj", reinterpret_cast<const uint8_t*>(graspx::fuzz::kBoxObj),
                               sizeof(graspx::fuzz::kBoxObj) - 1);
  static const graspx::hands::HandModel hand = graspx::hands::LoadHand("barrett");
  const std::string text(reinterpret_cast<const char*>(data), size);
  graspx::fuzz::ExpectCleanError([&] {
    const auto doc = graspx::core::JsonDocument::Parse(text, "input.scene.json");
    const graspx::experience::SceneFile scene =
        graspx::experience::ReadScene(doc, box.parent_path());
    const graspx::planner::SceneChecker checker(scene.scene, hand);
  });
  return 0;
}
