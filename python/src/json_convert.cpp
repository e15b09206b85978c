#include "json_convert.h"

#include <cmath>

#include "graspx/core/input_error.h"

namespace py = pybind11;
using nlohmann::json;

namespace graspx::python {

py::object ToPython(const json& value) {
  switch (value.type()) {
    case json::value_t::null:
    case json::value_t::discarded:
      return py::none();
    case json::value_t::boolean:
      return py::bool_(value.get<bool>());
    case json::value_t::number_integer:
      return py::int_(value.get<long long>());
    case json::value_t::number_unsigned:
      return py::int_(value.get<unsigned long long>());
    case json::value_t::number_float: {
      const double v = value.get<double>();
      return std::isfinite(v) ? py::object(py::float_(v)) : py::object(py::none());
    }
    case json::value_t::string:
      return py::str(value.get_ref<const std::string&>());
    case json::value_t::array: {
      py::list out;
      for (const json& v : value) out.append(ToPython(v));
      return out;
    }
    case json::value_t::object: {
      py::dict out;
      for (const auto& [k, v] : value.items()) out[py::str(k)] = ToPython(v);
      return out;
    }
    case json::value_t::binary:
      break;
  }
  throw std::logic_error("ToPython: binary JSON values are not produced by graspx");
}

json FromPython(py::handle value, const std::string& what) {
  if (value.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>();
  if (py::isinstance<py::int_>(value)) return value.cast<long long>();
  if (py::isinstance<py::float_>(value)) return value.cast<double>();
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (py::isinstance<py::dict>(value)) {
    json out = json::object();
    for (const auto& [k, v] : value.cast<py::dict>()) {
      if (!py::isinstance<py::str>(k)) {
        throw core::InputError(what + ": dictionary keys must be strings, got " +
                               py::repr(k).cast<std::string>());
      }
      const std::string key = k.cast<std::string>();
      out[key] = FromPython(v, what + "." + key);
    }
    return out;
  }
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    json out = json::array();
    std::size_t i = 0;
    for (const auto& v : value)
      out.push_back(FromPython(v, what + "[" + std::to_string(i++) + "]"));
    return out;
  }
  if (py::hasattr(value, "tolist")) return FromPython(value.attr("tolist")(), what);
  if (py::hasattr(value, "__fspath__")) return FromPython(value.attr("__fspath__")(), what);
  if (py::hasattr(value, "__index__")) return value.attr("__index__")().cast<long long>();
  if (py::hasattr(value, "__float__")) return value.attr("__float__")().cast<double>();
  throw core::InputError(what + ": cannot convert " +
                         py::str(value.get_type().attr("__name__")).cast<std::string>() +
                         " to JSON");
}

}  // namespace graspx::python
