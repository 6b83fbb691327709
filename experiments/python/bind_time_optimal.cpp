// The time-optimal transfer of thesis 3.3.3: the closed form over arrays of cases, and the same
// transfer by collocation.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <chrono>
#include <memory>
#include <cmath>

#include "mast/problems/time_optimal/double_integrator_collocation.hpp"
#include "mast/solvers/closed_form/time_optimal_transfer.hpp"
#include "python_convert.hpp"

namespace py = pybind11;

namespace mast::experiments::python {
namespace {

using Flat = py::array_t<double, py::array::c_style | py::array::forcecast>;

struct FlatCases {
  const double *x0, *v0, *xf, *vf, *a;
  py::ssize_t n;
};

FlatCases flat_cases(const Flat& x0, const Flat& v0, const Flat& xf, const Flat& vf, const Flat& a) {
  const py::ssize_t n = x0.size();
  for (const Flat* arr : {&v0, &xf, &vf, &a}) {
    if (arr->size() != n) throw py::value_error("time_optimal_transfer: the five arrays must have one size");
  }
  return {x0.data(), v0.data(), xf.data(), vf.data(), a.data(), n};
}

// One pass that costs a few comparisons per case; the first bad case gets the library's message.
void validate_cases(const FlatCases& c) {
  for (py::ssize_t i = 0; i < c.n; ++i) {
    if (std::isfinite(c.x0[i] + c.v0[i] + c.xf[i] + c.vf[i]) && std::isfinite(c.a[i]) && c.a[i] > 0) continue;
    try {
      solvers::validate_transfer_inputs(c.x0[i], c.v0[i], c.xf[i], c.vf[i], c.a[i]);
    } catch (const std::invalid_argument& e) {
      throw py::value_error("case " + std::to_string(i) + ": " + e.what());
    }
  }
}

// The outputs' storage: six arrays of n cases (first_sign as int8).
struct TransferOutputs {
  double *duration, *switch_time, *first_arc, *second_arc, *peak;
  std::int8_t* first_sign;
};

void transfer_loop(const FlatCases& c, const TransferOutputs& o) {
  py::gil_scoped_release release;
  for (py::ssize_t i = 0; i < c.n; ++i) {
    const auto p = solvers::time_optimal_transfer(c.x0[i], c.v0[i], c.xf[i], c.vf[i], c.a[i]);
    o.duration[i] = p.duration;
    o.switch_time[i] = p.switch_time;
    o.first_sign[i] = static_cast<std::int8_t>(p.first_sign);
    o.first_arc[i] = p.first_arc;
    o.second_arc[i] = p.second_arc;
    o.peak[i] = p.peak_velocity;
  }
}

// One case from Python numbers: the scalar path, without NumPy's broadcasting machinery.
py::dict transfer_scalar(double x0, double v0, double xf, double vf, double a) {
  solvers::validate_transfer_inputs(x0, v0, xf, vf, a);
  return profile_dict(solvers::time_optimal_transfer(x0, v0, xf, vf, a));
}

// Into arrays of mast.transfer_outputs(n): new ones per call by default, or the caller's with
// mast.time_optimal_transfer(..., out=...), so a loop over batches touches no new memory.
template <class T>
T* writable(const py::dict& out, const char* key, py::ssize_t n) {
  if (!out.contains(key)) throw py::value_error(std::string("out: missing array '") + key + "'");
  auto a = py::reinterpret_borrow<py::array>(out[key]);
  if (!py::isinstance<py::array_t<T>>(a) || !(a.flags() & py::array::c_style) || !a.writeable() || a.size() != n) {
    throw py::value_error(std::string("out['") + key + "']: must be a writeable, C-contiguous " +
                          (sizeof(T) == 1 ? "int8" : "float64") + " array of " + std::to_string(n) + " elements");
  }
  return static_cast<T*>(a.mutable_data());
}

void transfer_into(const Flat& x0, const Flat& v0, const Flat& xf, const Flat& vf, const Flat& a,
                   const py::dict& out) {
  const FlatCases c = flat_cases(x0, v0, xf, vf, a);
  const TransferOutputs o{writable<double>(out, "duration_s", c.n),    writable<double>(out, "switch_time_s", c.n),
                          writable<double>(out, "first_arc_s", c.n),   writable<double>(out, "second_arc_s", c.n),
                          writable<double>(out, "peak_velocity_mps", c.n), writable<std::int8_t>(out, "first_sign", c.n)};
  validate_cases(c);
  transfer_loop(c, o);
}

// The same loop in plain C++, timed inside the module for docs/benchmarks.md: once into freshly
// allocated, uninitialised output buffers (as a C++ program that returns new arrays would, page
// faults included) and once more into the same, already touched buffers (the arithmetic alone).
py::dict transfer_loop_seconds(const Flat& x0, const Flat& v0, const Flat& xf, const Flat& vf, const Flat& a) {
  const FlatCases c = flat_cases(x0, v0, xf, vf, a);
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  std::unique_ptr<double[]> d(new double[c.n]), s(new double[c.n]), f1(new double[c.n]), f2(new double[c.n]),
      pk(new double[c.n]);
  std::unique_ptr<std::int8_t[]> sg(new std::int8_t[c.n]);
  const TransferOutputs o{d.get(), s.get(), f1.get(), f2.get(), pk.get(), sg.get()};
  validate_cases(c);
  transfer_loop(c, o);
  const auto t1 = clock::now();
  validate_cases(c);
  transfer_loop(c, o);
  const auto t2 = clock::now();
  py::dict out;
  out["fresh_outputs_s"] = std::chrono::duration<double>(t1 - t0).count();
  out["warm_outputs_s"] = std::chrono::duration<double>(t2 - t1).count();
  out["checksum"] = c.n > 0 ? d[c.n / 2] + s[c.n / 2] + f1[0] + f2[0] + pk[0] + sg[0] : 0.0;
  return out;
}

problems::CollocationScheme scheme_named(const std::string& name) {
  if (name == "trapezoidal") return problems::CollocationScheme::trapezoidal;
  if (name == "hermite-simpson") return problems::CollocationScheme::hermite_simpson;
  throw py::value_error("scheme '" + name + "': must be 'trapezoidal' or 'hermite-simpson'");
}

py::dict min_time(double x0, double v0, double xf, double vf, double accel_max, int nodes,
                  const std::string& scheme, const std::string& solver, double tolerance, int max_iterations) {
  const problems::CollocationGrid grid{nodes, scheme_named(scheme)};
  solvers::SolverOptions options;
  options.tolerance = tolerance;
  options.max_iterations = max_iterations;
  problems::CollocationTransfer r;
  {
    py::gil_scoped_release release;
    r = problems::min_time_by_collocation(x0, v0, xf, vf, accel_max, grid, solver, options);
  }
  py::dict out = result_dict(r.result);
  out["duration_s"] = r.duration;
  out["switch_time_s"] = r.switch_time;
  out["first_sign"] = r.u_first;
  out["t_s"] = to_numpy(r.t);
  out["x_m"] = to_numpy(r.x);
  out["v_mps"] = to_numpy(r.v);
  out["u_mps2"] = to_numpy(r.u);
  out["starts"] = r.starts;
  out["successful_starts"] = r.successful_starts;
  return out;
}

}  // namespace

void bind_time_optimal(py::module_& m) {
  m.def("_time_optimal_transfer_scalar", &transfer_scalar, py::arg("x0_m"), py::arg("v0_mps"), py::arg("xf_m"),
        py::arg("vf_mps"), py::arg("accel_max_mps2"));
  m.def("_time_optimal_transfer_into", &transfer_into, py::arg("x0_m"), py::arg("v0_mps"), py::arg("xf_m"),
        py::arg("vf_mps"), py::arg("accel_max_mps2"), py::arg("out"));
  m.def("_time_optimal_transfer_loop_seconds", &transfer_loop_seconds, py::arg("x0_m"), py::arg("v0_mps"),
        py::arg("xf_m"), py::arg("vf_mps"), py::arg("accel_max_mps2"));
  m.def("min_time_collocation", &min_time, py::arg("x0_m"), py::arg("v0_mps"), py::arg("xf_m"),
        py::arg("vf_mps"), py::arg("accel_max_mps2"), py::kw_only(), py::arg("nodes") = 101,
        py::arg("scheme") = "trapezoidal", py::arg("solver") = "ipopt", py::arg("tolerance") = 1e-8,
        py::arg("max_iterations") = 3000,
        R"(Minimum-time transfer of the double integrator x'' = u, |u| <= accel_max_mps2, from
(x0_m, v0_mps) to (xf_m, vf_mps), by collocation with a free final time (thesis 3.3.3).

scheme: 'trapezoidal' or 'hermite-simpson'; solver: any NLP back-end (mast.solver_names()).
Returns the solver result (status, success, iterations, wall_time_s, ...) with duration_s,
switch_time_s, first_sign and the collocation points t_s, x_m, v_mps, u_mps2. A failed solve is
reported in 'status', not raised; bad input raises ValueError.)");
}

}  // namespace mast::experiments::python
