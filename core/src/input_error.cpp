#include "graspx/core/input_error.h"

namespace graspx::core {

InputError::~InputError() = default;

}  // namespace graspx::core
