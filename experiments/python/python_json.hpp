#pragma once
// nlohmann::json to Python objects and back: mast's results are JSON documents (summary.json,
// certificates, fits), and the module hands them to Python as dicts, lists and floats. JSON null
// becomes None; NaN and infinities (which JSON cannot hold) stay floats on the way out.
#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>

namespace mast::experiments::python {

pybind11::object to_python(const nlohmann::json& j);

}  // namespace mast::experiments::python
