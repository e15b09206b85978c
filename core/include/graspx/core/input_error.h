#pragma once
/// @file
/// The one exception type for user input at fault.
///
/// A library throws InputError when the input a user gave is wrong: a missing
/// or unreadable file, malformed JSON, URDF or mesh, an unknown object, hand or
/// grasp name, a value out of range. Its message names the file, field or value
/// at fault and reads well after `graspx: error: ` (the CLI prints it so and
/// exits with code 2). Any other exception, std::invalid_argument included, is a
/// programming or internal error (exit code 1): a caller that violates a
/// documented precondition gets std::invalid_argument or std::logic_error.
///
/// InputError is deliberately not a std::invalid_argument (issue 10: a
/// std::invalid_argument from a library is not a user error).
#include <stdexcept>
#include <string>

namespace graspx::core {

/// User input at fault; what() is a one-line message naming the culprit.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
  explicit InputError(const char* message) : std::runtime_error(message) {}
  /// Defined in the library, so that the type has one typeinfo that every
  /// shared library and program catches.
  ~InputError() override;

  /// The same error with `prefix` and ": " in front of the message, for a
  /// caller that knows more context (e.g. the scene file and field that named
  /// the object whose mesh failed to load).
  InputError WithContext(const std::string& prefix) const {
    return InputError(prefix + ": " + what());
  }
};

}  // namespace graspx::core
