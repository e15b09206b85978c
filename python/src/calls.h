#pragma once
/// @file
/// The machinery every binding shares: running a use case with the GIL
/// released, passing its warnings on as Python warnings, and the argument
/// conversions (paths, optional strings, number lists).
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/pybind11.h>
#include <nlohmann/json.hpp>

#include "graspx/experience/reporter.h"
#include "json_convert.h"

namespace graspx::python {

/// Collects a use case's warnings (from any thread, GIL released) and issues
/// them as Python UserWarnings afterwards (GIL held), in order.
class WarningSink {
 public:
  /// A reporter whose warnings land here. The sink must outlive the call.
  experience::Reporter reporter();
  /// warnings.warn(message) for each collected message, then forgets them.
  /// @throws pybind11::error_already_set when warnings are errors (-W error).
  void Issue();

 private:
  std::mutex mutex_;
  std::vector<std::string> messages_;
};

/// Runs `use_case(reporter)` -> nlohmann::json with the GIL released, issues
/// its warnings (also when it throws) and returns the document as Python
/// objects. Exceptions propagate (core::InputError becomes ValueError through
/// the module's translator).
template <class UseCase>
pybind11::object RunReleased(UseCase&& use_case) {
  WarningSink sink;
  nlohmann::json doc;
  try {
    pybind11::gil_scoped_release release;
    doc = use_case(sink.reporter());
  } catch (...) {
    sink.Issue();
    throw;
  }
  sink.Issue();
  return ToPython(doc);
}

/// The path's text ("" for none).
std::string PathText(const std::optional<std::filesystem::path>& path);

/// Exactly `count` (or, with `optional_extra`, count + 1) finite numbers.
/// @throws core::InputError "<what>: expected N numbers, got [...]".
std::vector<double> Numbers(const std::vector<double>& values, const std::string& what, int count,
                            bool optional_extra = false);

}  // namespace graspx::python
