#pragma once
/// @file
/// The scene file of `graspx query` (interface.md, "Scene file of graspx
/// query"): objects on a table with planar poses, the target, optional hand,
/// grasp type, box obstacles and robot reach.
///
/// Errors name the file and the field ("scene.json: objects[1].pose: expected
/// 3 finite numbers, got [0,0]"); unknown fields are reported as warnings.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "graspx/core/json_reader.h"
#include "graspx/experience/reporter.h"
#include "graspx/planner/scene.h"

namespace graspx::experience {

struct SceneFile {
  planner::Scene scene;              ///< objects in the world frame W, target, boxes, reach
  std::vector<std::string> models;   ///< model of each object (database key)
  std::vector<std::string> stems;    ///< file objects: the file's stem (build's default name)
  std::optional<std::string> hand;   ///< "hand", if given
  std::optional<std::string> grasp;  ///< "grasp", if given
};

/// Parses a scene document; object files named relative to `base_dir` are
/// found there first (the scene file's directory), then relative to the
/// working directory.
/// @throws core::InputError "<scene>: <field>: <what>".
SceneFile ReadScene(const core::JsonDocument& doc, const std::filesystem::path& base_dir,
                    const Reporter& reporter = {});

/// Reads and parses a scene file.
SceneFile ReadSceneFile(const std::filesystem::path& path, const Reporter& reporter = {});

}  // namespace graspx::experience
