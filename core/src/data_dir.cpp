// The data dir lookup (data_dir.h). The only translation unit that knows the
// source and build paths (GRASPX_SOURCE_DATA_DIR, GRASPX_BUILD_LIBRARY_DIR)
// and the install layout (GRASPX_INSTALLED_DATA_FROM_LIBRARY), all set by
// core/CMakeLists.txt for this file alone.
#include "graspx/core/data_dir.h"

#include <dlfcn.h>

#include <cstdlib>
#include <system_error>

namespace graspx::core {
namespace {

namespace fs = std::filesystem;

/// An address inside this library. Internal linkage: unlike DataDir itself,
/// it cannot be interposed by another copy of the library loaded earlier.
const char kAnchor = 0;

/// Directory of the shared library (or executable) holding this code; empty
/// if the loader cannot tell.
fs::path ThisLibraryDir() {
  Dl_info info{};
  if (dladdr(&kAnchor, &info) == 0 || info.dli_fname == nullptr) {
    return {};
  }
  std::error_code ec;
  const fs::path library = fs::canonical(info.dli_fname, ec);
  return ec ? fs::path(info.dli_fname).parent_path() : library.parent_path();
}

bool SameDirectory(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  return fs::equivalent(a, b, ec) && !ec;
}

}  // namespace

fs::path DataDir() {
  if (const char* env = std::getenv("GRASPX_DATA_DIR"); env != nullptr && *env != '\0') {
    return env;
  }
  const fs::path library_dir = ThisLibraryDir();
  const fs::path installed = (library_dir / GRASPX_INSTALLED_DATA_FROM_LIBRARY).lexically_normal();
  std::error_code ec;
  if (!library_dir.empty() && fs::is_directory(installed, ec)) return installed;
  if (library_dir.empty() || SameDirectory(library_dir, GRASPX_BUILD_LIBRARY_DIR)) {
    return GRASPX_SOURCE_DATA_DIR;
  }
  return installed;
}

}  // namespace graspx::core
