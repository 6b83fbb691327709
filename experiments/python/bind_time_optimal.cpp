// The time-optimal transfer of thesis 3.3.3: the closed form over arrays of cases, and the same
// transfer by collocation.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <chrono>
#include <cmath>

#include "mast/problems/time_optimal/double_integrator_collocation.hpp"
#include "mast/solvers/closed_form/time_optimal_transfer.hpp"
#include "python_convert.hpp"

namespace py = pybind11;

namespace mast::python {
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

py::dict transfer(const Flat& x0, const Flat& v0, const Flat& xf, const Flat& vf, const Flat& a) {
  const FlatCases c = flat_cases(x0, v0, xf, vf, a);
  validate_cases(c);
  py::array_t<double> duration(c.n), switch_time(c.n), first_arc(c.n), second_arc(c.n), peak(c.n);
  py::array_t<std::int8_t> first_sign(c.n);
  double *d = duration.mutable_data(), *s = switch_time.mutable_data(), *f1 = first_arc.mutable_data(),
         *f2 = second_arc.mutable_data(), *pk = peak.mutable_data();
  std::int8_t* sg = first_sign.mutable_data();
  {
    py::gil_scoped_release release;
    for (py::ssize_t i = 0; i < c.n; ++i) {
      const auto p = solvers::time_optimal_transfer(c.x0[i], c.v0[i], c.xf[i], c.vf[i], c.a[i]);
      d[i] = p.duration;
      s[i] = p.switch_time;
      sg[i] = static_cast<std::int8_t>(p.first_sign);
      f1[i] = p.first_arc;
      f2[i] = p.second_arc;
      pk[i] = p.peak_velocity;
    }
  }
  py::dict out;
  out["duration_s"] = duration;
  out["switch_time_s"] = switch_time;
  out["first_sign"] = first_sign;
  out["first_arc_s"] = first_arc;
  out["second_arc_s"] = second_arc;
  out["peak_velocity_mps"] = peak;
  return out;
}

// The same loop into plain buffers, timed in C++: the baseline of docs/benchmarks.md.
double transfer_loop_seconds(const Flat& x0, const Flat& v0, const Flat& xf, const Flat& vf, const Flat& a) {
  const FlatCases c = flat_cases(x0, v0, xf, vf, a);
  std::vector<double> d(c.n), s(c.n), f1(c.n), f2(c.n), pk(c.n);
  std::vector<std::int8_t> sg(c.n);
  py::gil_scoped_release release;
  const auto t0 = std::chrono::steady_clock::now();
  validate_cases(c);
  for (py::ssize_t i = 0; i < c.n; ++i) {
    const auto p = solvers::time_optimal_transfer(c.x0[i], c.v0[i], c.xf[i], c.vf[i], c.a[i]);
    d[i] = p.duration;
    s[i] = p.switch_time;
    sg[i] = static_cast<std::int8_t>(p.first_sign);
    f1[i] = p.first_arc;
    f2[i] = p.second_arc;
    pk[i] = p.peak_velocity;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  volatile double sink = d[c.n / 2] + s[c.n / 2] + f1[0] + f2[0] + pk[0] + sg[0];
  (void)sink;
  return seconds;
}

problems::CollocationScheme scheme_named(const std::string& name) {
  if (name == "trapezoidal") return problems::CollocationScheme::Trapezoidal;
  if (name == "hermite-simpson") return problems::CollocationScheme::HermiteSimpson;
  throw py::value_error("scheme '" + name + "': must be 'trapezoidal' or 'hermite-simpson'");
}

py::dict min_time(double x0, double v0, double xf, double vf, double accel_max, int nodes,
                  const std::string& scheme, const std::string& solver, double tolerance, int max_iterations) {
  const problems::CollocationGrid grid{nodes, scheme_named(scheme)};
  nlp::SolverOptions options;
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
  m.def("_time_optimal_transfer", &transfer, py::arg("x0_m"), py::arg("v0_mps"), py::arg("xf_m"),
        py::arg("vf_mps"), py::arg("accel_max_mps2"));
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

}  // namespace mast::python
