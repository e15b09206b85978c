#pragma once
/// @file
/// Where a use case sends what is not its result: warnings and progress.
///
/// The CLI prints warnings as `graspx: warning: <message>` on stderr and draws
/// a progress bar when stderr is a terminal; the Python module may turn them
/// into Python warnings. A default Reporter drops both.
#include <functional>
#include <string>

namespace graspx::experience {

/// Progress of a build: `done` of `total` grasps of the sweep `label`
/// ("object/hand/grasp"), `seconds` since that sweep started.
struct Progress {
  std::string label;
  long long done = 0;
  long long total = 0;
  double seconds = 0.0;
};

struct Reporter {
  /// A non-fatal diagnostic (one line, no prefix).
  std::function<void(const std::string& message)> warn;
  /// Called after every chunk a build writes (on rank 0 only, covering all
  /// ranks), from rank 0's writer thread: it must be thread-safe.
  std::function<void(const Progress& progress)> progress;

  void Warn(const std::string& message) const {
    if (warn) warn(message);
  }
  void Report(const Progress& p) const {
    if (progress) progress(p);
  }
};

}  // namespace graspx::experience
