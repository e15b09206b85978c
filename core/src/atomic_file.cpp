#include "graspx/core/atomic_file.h"

#include <fcntl.h>
#include <stdlib.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <string>
#include <system_error>
#include <vector>

#include "graspx/core/input_error.h"

namespace graspx::core {
namespace {

namespace fs = std::filesystem;

fs::path DirectoryOf(const fs::path& path) {
  return path.parent_path().empty() ? fs::path(".") : path.parent_path();
}

/// fsync(2) of a file or directory; false (errno set) on failure.
bool Sync(const fs::path& path, bool directory) {
  const int fd = ::open(path.c_str(), directory ? O_RDONLY | O_DIRECTORY : O_RDONLY);
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0;
  const int saved = errno;
  ::close(fd);
  errno = saved;
  return ok;
}

/// A private temporary directory beside the target, removed on destruction.
class TempDir {
 public:
  explicit TempDir(const fs::path& target) {
    std::string templ = (DirectoryOf(target) / ".graspx_tmp_XXXXXX").string();
    if (::mkdtemp(templ.data()) == nullptr) {
      throw InputError(target.string() + ": cannot create a temporary file in '" +
                       DirectoryOf(target).string() + "': " + std::strerror(errno));
    }
    path_ = templ;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

}  // namespace

void CheckWritablePath(const fs::path& path) {
  std::error_code ec;
  if (path.empty()) throw InputError("empty output file name");
  const fs::path dir = DirectoryOf(path);
  if (!fs::is_directory(dir, ec)) {
    throw InputError(path.string() + ": directory '" + dir.string() + "' does not exist");
  }
  if (fs::is_directory(path, ec)) throw InputError(path.string() + ": is a directory");
  if (path.filename().empty() || path.filename() == "." || path.filename() == "..") {
    throw InputError(path.string() + ": not a file name");
  }
}

void WriteFileAtomicallyVia(const fs::path& path,
                            const std::function<void(const fs::path& temp_path)>& write) {
  CheckWritablePath(path);
  const TempDir tmp(path);
  const fs::path temp_path = tmp.path() / path.filename();
  write(temp_path);
  std::error_code ec;
  if (!fs::is_regular_file(temp_path, ec)) {
    throw InputError(path.string() + ": the file was not written");
  }
  // Side files first, the named file last: once it appears, all is there.
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(tmp.path(), ec)) {
    if (entry.path() != temp_path) files.push_back(entry.path());
  }
  files.push_back(temp_path);
  for (const fs::path& f : files) {
    if (!Sync(f, false)) {
      throw InputError(path.string() + ": cannot flush to disk: " + std::strerror(errno));
    }
  }
  const fs::path dir = DirectoryOf(path);
  for (const fs::path& f : files) {
    fs::rename(f, dir / f.filename(), ec);
    if (ec) throw InputError(path.string() + ": cannot rename into place: " + ec.message());
  }
  Sync(dir, true);  // best effort: the rename is durable once the directory is
}

void WriteFileAtomically(const fs::path& path,
                         const std::function<void(std::ostream& out)>& write) {
  WriteFileAtomicallyVia(path, [&](const fs::path& temp_path) {
    std::ofstream out(temp_path, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path.string() + ": cannot create file: " + std::strerror(errno));
    write(out);
    out.flush();
    out.close();
    if (!out) throw InputError(path.string() + ": write failed: " + std::strerror(errno));
  });
}

void WriteFileAtomically(const fs::path& path, std::string_view contents) {
  WriteFileAtomically(path,
                      [&](std::ostream& out) { out.write(contents.data(), contents.size()); });
}

}  // namespace graspx::core
