#pragma once
/// @file
/// Conversion between JSON documents (nlohmann::json) and Python objects:
/// the documents the use cases return become dicts, lists, numbers, strings,
/// booleans and None; the dicts and sequences a caller passes (a scene, contact
/// positions) become JSON. Call with the GIL held.
#include <string>

#include <pybind11/pybind11.h>
#include <nlohmann/json.hpp>

namespace graspx::python {

/// A document as Python objects: objects -> dict, arrays -> list, non-finite
/// numbers -> None (as `--json` prints them: null).
pybind11::object ToPython(const nlohmann::json& value);

/// A Python value as JSON: None, bool, int, float, str, dict (str keys),
/// list, tuple and anything with tolist() (numpy arrays) or __fspath__
/// (paths, as strings); numpy scalars through __index__ / __float__.
/// @throws core::InputError "<what>: cannot convert <type> to JSON".
nlohmann::json FromPython(pybind11::handle value, const std::string& what);

}  // namespace graspx::python
