#pragma once
/// @file
/// The one atomic file writer: a file the project writes for a user (mesh
/// exports, CSV and SVG reports, controller logs, database exports) is either
/// complete or not there; an existing file at that path stays untouched when
/// writing fails.
///
/// How: the contents go to a private temporary directory created beside the
/// target (same directory, so the same file system), are flushed and fsync'ed,
/// and are renamed into place (rename(2) replaces the target atomically); the
/// directory is fsync'ed after the rename. On any failure the temporary files
/// are removed and the target is left as it was.
#include <filesystem>
#include <functional>
#include <ostream>
#include <string_view>

namespace graspx::core {

/// Writes `contents` to `path` atomically.
/// @throws InputError naming `path` when its directory does not exist, `path`
///   is a directory, or the file cannot be created, written or renamed.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view contents);

/// Writes what `write` streams to `path` atomically. An exception thrown by
/// `write` propagates (after the clean-up) and leaves `path` untouched.
/// @throws InputError as above.
void WriteFileAtomically(const std::filesystem::path& path,
                         const std::function<void(std::ostream& out)>& write);

/// For writers that must create the file themselves (a library that takes a
/// file name, e.g. assimp's exporter): `write(temp_path)` creates the file at
/// `temp_path`, which has the file name of `path` in a private temporary
/// directory. Side files it creates there (an OBJ's .mtl) are moved beside
/// `path` too, `path` itself last. A side file is replaced when it exists.
/// @throws InputError as above; `write`'s exceptions propagate after clean-up.
void WriteFileAtomicallyVia(
    const std::filesystem::path& path,
    const std::function<void(const std::filesystem::path& temp_path)>& write);

/// Checks, before any work, that `path` could be written: its directory
/// exists and `path` is not a directory (the checks the writers repeat).
/// @throws InputError naming `path`.
void CheckWritablePath(const std::filesystem::path& path);

}  // namespace graspx::core
