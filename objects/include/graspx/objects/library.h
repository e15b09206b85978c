#pragma once
/// @file
/// Built-in object library and loading objects by name or path.
///
/// Built-in objects are data: `<data dir>/objects/models/<name>.json`, where
/// the data dir is $GRASPX_DATA_DIR if set, else the installed or source
/// tree's models (core/data_dir.h). The JSON
/// schema (object descriptions) is documented in docs/objects.md.

#include <filesystem>
#include <string>
#include <vector>

#include "graspx/objects/object.h"

namespace graspx::objects {

/// Directory holding the built-in model files (…/objects/models).
std::filesystem::path BuiltinModelDir();

/// Sorted names of the built-in objects ("bottle", "mug", ...).
std::vector<std::string> BuiltinObjectNames();

/// Models of a built-in object ("full", "primitive").
/// @throws core::InputError for an unknown name.
std::vector<std::string> BuiltinModels(const std::string& name);

/// Loads an object: a built-in name, a mesh file path (any assimp format,
/// model() = "mesh") or an object description JSON path (.json).
/// `model` selects among a built-in's or description's models ("full" is the
/// default; for a single-model description or a mesh file "full" and the
/// file's own model name are accepted). `scale_to_m` scales mesh files and
/// descriptions given without "units" (0.001 for millimetres).
/// @throws core::InputError naming the unknown name/model or missing,
///   unreadable or malformed file (and the field at fault, as
///   "<file>: <field>: <what>"); std::invalid_argument when `scale_to_m` is
///   not finite and > 0.
Object LoadObject(const std::string& name_or_path, const std::string& model = "full",
                  double scale_to_m = 1.0);

/// Loads an object description JSON file (see docs/objects.md).
/// @throws core::InputError "<file>: <field>: <what>" naming the field at fault.
Object LoadObjectDescription(const std::filesystem::path& path, const std::string& model = "full",
                             double scale_to_m = 1.0);

/// Models listed in a description file ("full" only for single-model files).
/// @throws core::InputError for a missing or malformed file.
std::vector<std::string> DescriptionModels(const std::filesystem::path& path);

}  // namespace graspx::objects
