#pragma once
/// @file
/// Built-in hand models and loading hands from files.
///
/// A hand is a URDF plus a `.hand.json` description (see docs/hands.md).
/// Built-in hands live in `<data dir>/hands/models/<name>/<name>.hand.json`,
/// where the data dir is the environment variable GRASPX_DATA_DIR if set,
/// else the installed or source tree's models (core/data_dir.h).

#include <string>
#include <vector>

#include "graspx/hands/hand_model.h"

namespace graspx::hands {

/// {"barrett", "robonaut"}.
const std::vector<std::string>& BuiltinHandNames();

/// Loads a built-in hand by name, or a `.hand.json` file by path (its
/// "urdf" field is relative to the JSON file's directory). Throws
/// core::InputError naming the file and field ("<file>: <field>: <what>")
/// for a missing file,
/// malformed JSON or URDF, or an inconsistent description (unknown joint or
/// link names, preshape of the wrong length, ...), and for an unknown hand
/// name (listing the built-in names).
HandModel LoadHand(const std::string& name_or_path);

/// Like LoadHand but built-in hands are loaded once and cached (thread-safe).
const HandModel& BuiltinHand(const std::string& name);

/// Path of a built-in hand's description file (no existence check).
std::string BuiltinHandPath(const std::string& name);

}  // namespace graspx::hands
