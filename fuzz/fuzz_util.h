#pragma once
/// @file
/// Shared by the libFuzzer targets: the input as a file (the loaders read
/// paths), and the error contract of interface.md as an oracle.
///
/// Contract: malformed input is reported by core::InputError, which `graspx`
/// prints as `graspx: error:` with exit 2 (cli/src/main.cpp). Any other
/// exception (std::invalid_argument and nlohmann::json::exception included)
/// would become exit 1 ("internal"), a crash or hang is a signal: the fuzzer
/// reports all of those (abort with the exception's type and message).
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <typeinfo>

#include "graspx/core/input_error.h"

namespace graspx::fuzz {

/// A valid 0.1 m box (OBJ) for inputs that name a mesh file ("box.obj").
inline constexpr char kBoxObj[] =
    "v 0 0 0\nv 0.1 0 0\nv 0.1 0.1 0\nv 0 0.1 0\nv 0 0 0.1\nv 0.1 0 0.1\nv 0.1 0.1 0.1\n"
    "v 0 0.1 0.1\nf 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\n"
    "f 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n";

/// A private directory of this process (removed at exit).
inline const std::filesystem::path& ScratchDir() {
  static const std::filesystem::path dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::filesystem::path d = std::filesystem::path(tmp != nullptr ? tmp : "/tmp") /
                              ("graspx-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(ScratchDir(), ec);
    });
    return d;
  }();
  return dir;
}

/// Writes `data` to ScratchDir()/name and returns its path.
inline std::filesystem::path WriteInput(const std::string& name, const uint8_t* data, size_t size) {
  const std::filesystem::path path = ScratchDir() / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) {
    std::fprintf(stderr, "fuzz: cannot write %s\n", path.c_str());
    std::abort();
  }
  return path;
}

/// Runs `load` on one input: returns normally if it succeeded or rejected the
/// input as the contract says; aborts (a finding) on any other exception.
template <typename F>
void ExpectCleanError(F&& load) {
  try {
    load();
  } catch (const core::InputError&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: not an input error (graspx would exit 1): %s: %s\n",
                 typeid(e).name(), e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "fuzz: non-standard exception\n");
    std::abort();
  }
}

}  // namespace graspx::fuzz
