#pragma once
/// @file
/// Build manifests: the list of object x hand x grasp type sweeps one
/// `graspx build --manifest FILE` runs (interface.md, "Building at scale").
///
/// JSON: {"builds": [{"object", "model"?, "units"?, "hand", "grasp"?, "grid"?}]}
/// or the bare list. CSV: a header naming columns among object, model, units,
/// hand, grasp, grid (object and hand required), one build per line; blank
/// lines and lines starting with '#' are skipped. Missing fields take the
/// defaults (model "full", grasp "all", units and grid from the command line).
#include <filesystem>
#include <string>
#include <vector>

namespace graspx::experience {

/// One object x hand x grasp type (or "all") to sweep.
struct BuildJob {
  std::string object;          ///< built-in name, mesh file or description
  std::string model = "full";  ///< object model
  std::string units = "m";     ///< units of a mesh file
  std::string hand;            ///< built-in name or .hand.json
  std::string grasp = "all";   ///< grasp type or "all"
  std::string grid;            ///< "AxBxC[xD]", or "" for the seed's default
};

/// Reads a manifest (JSON when it starts with '{' or '[', else CSV); `units`
/// and `grid` are the defaults of entries that do not give them.
/// @throws core::InputError "manifest '<path>': ..." naming the entry, line
///   or column at fault, for an unreadable or empty file and for a manifest
///   that lists no builds.
std::vector<BuildJob> ReadManifest(const std::filesystem::path& path, const std::string& units,
                                   const std::string& grid);

}  // namespace graspx::experience
