#pragma once
/// @file
/// Where graspx finds its built-in models: the data dir, laid out as
/// `<data dir>/<library>/models/...` (objects/models/mug.json,
/// hands/models/barrett/barrett.hand.json). The one place that knows it.
#include <filesystem>

namespace graspx::core {

/// The data dir, the first of:
///  1. `$GRASPX_DATA_DIR`, when set and not empty (not checked: a missing
///     model then fails where it is loaded, naming the path);
///  2. an installed prefix: `<lib>/../share/graspx` (the install layout's
///     relative path), where `<lib>` is the directory of the shared library
///     that holds this function, so that a prefix works wherever it is moved
///     and for any program linked against it;
///  3. the source tree, when that library is the one in the build tree it
///     was built in.
/// Otherwise (an installed library whose data was removed) the installed
/// path of 2, so that messages name where the models were expected.
/// Never throws for a missing directory.
std::filesystem::path DataDir();

}  // namespace graspx::core
