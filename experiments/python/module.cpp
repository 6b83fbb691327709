// The compiled part of the Python package mast (mast/__init__.py re-exports it). Errors: bad
// input (a config error, std::invalid_argument from the library) raises ValueError with mast's
// message; other failures raise RuntimeError. Long calls release the GIL.
#include <pybind11/pybind11.h>

#include "mast/experiments/config/config_error.hpp"

namespace py = pybind11;

namespace mast::experiments::python {
void bind_time_optimal(py::module_& m);
void bind_pursuit(py::module_& m);
void bind_dwell_time(py::module_& m);
void bind_fitting(py::module_& m);
void bind_experiments(py::module_& m);
}  // namespace mast::experiments::python

PYBIND11_MODULE(_core, m) {
  m.doc() = "mast: min-max time pursuit, consensus, dwell-time certificates and lane-less traffic";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const mast::experiments::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  mast::experiments::python::bind_time_optimal(m);
  mast::experiments::python::bind_pursuit(m);
  mast::experiments::python::bind_dwell_time(m);
  mast::experiments::python::bind_fitting(m);
  mast::experiments::python::bind_experiments(m);
}
