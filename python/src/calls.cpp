#include "calls.h"

#include <cmath>

#include "graspx/core/input_error.h"

namespace py = pybind11;

namespace graspx::python {

experience::Reporter WarningSink::reporter() {
  experience::Reporter r;
  r.warn = [this](const std::string& message) {
    const std::lock_guard<std::mutex> lock(mutex_);
    messages_.push_back(message);
  };
  return r;
}

void WarningSink::Issue() {
  std::vector<std::string> messages;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    messages.swap(messages_);
  }
  for (const std::string& m : messages) {
    if (PyErr_WarnEx(PyExc_UserWarning, m.c_str(), 2) != 0) throw py::error_already_set();
  }
}

std::string PathText(const std::optional<std::filesystem::path>& path) {
  return path ? path->string() : std::string();
}

std::vector<double> Numbers(const std::vector<double>& values, const std::string& what, int count,
                            bool optional_extra) {
  const int n = static_cast<int>(values.size());
  bool ok = n == count || (optional_extra && n == count + 1);
  for (double v : values) ok = ok && std::isfinite(v);
  if (!ok) {
    throw core::InputError(what + ": expected " + std::to_string(count) +
                           (optional_extra ? " or " + std::to_string(count + 1) : "") +
                           " finite numbers, got " + nlohmann::json(values).dump());
  }
  return values;
}

}  // namespace graspx::python
