// Dwell-time certificates of a switched linear family (thesis 6.1, Theorems 5 and 12), and the
// sampled consensus network's spectral radius and critical exchange rate (thesis 6.3.2).
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "mast/dynamics/consensus/sampled_consensus.hpp"
#include "mast/experiments/results/certificate_json.hpp"
#include "mast/problems/dwell_time/dwell_time_certificate.hpp"
#include "python_convert.hpp"
#include "python_json.hpp"

namespace py = pybind11;

namespace mast::experiments::python {
namespace {

py::object certify(const py::sequence& modes, const std::vector<std::string>& names, bool lyapunov, bool lmi,
                   bool lower_bound, int lmi_max_dimension, const std::vector<int>& polynomial_degrees) {
  std::vector<Eigen::MatrixXd> matrices;
  for (std::size_t i = 0; i < modes.size(); ++i) {
    matrices.push_back(square_matrix(modes[i], "modes[" + std::to_string(i) + "]"));
  }
  if (lmi_max_dimension < 1) {
    throw py::value_error("lmi_max_dimension " + std::to_string(lmi_max_dimension) + ": must be >= 1");
  }
  problems::DwellTimeCertificateOptions options;
  options.lyapunov = lyapunov;
  options.lmi = lmi;
  options.lower_bound = lower_bound;
  options.lmi_max_dimension = lmi_max_dimension;
  options.polynomial_half_degrees.clear();
  for (int degree : polynomial_degrees) {
    if (degree < 4 || degree > 12 || degree % 2 != 0)
      throw py::value_error("polynomial_degrees: " + std::to_string(degree) +
                            " must be an even degree from 4 to 12 (degree 2 is the LMI)");
    options.polynomial_half_degrees.push_back(degree / 2);
  }
  const problems::ModeFamily family = problems::mode_family(std::move(matrices), names);
  problems::DwellTimeCertificate c;
  {
    py::gil_scoped_release release;
    c = problems::certify_dwell_time(family, options);
  }
  nlohmann::json j = experiments::certificate_json(family, c);
  j.update(experiments::certificate_timing_json(c));
  return to_python(j);
}

double spectral_radius(const py::handle& laplacian, double damping, double period) {
  const Eigen::MatrixXd l = square_matrix(laplacian, "laplacian");
  py::gil_scoped_release release;
  return dynamics::sampled_consensus_spectral_radius(l, damping, period);
}

py::dict critical(const py::handle& laplacian, double damping, double max_period) {
  const Eigen::MatrixXd l = square_matrix(laplacian, "laplacian");
  dynamics::CriticalExchange c;
  {
    py::gil_scoped_release release;
    c = dynamics::critical_exchange(l, damping, max_period);
  }
  py::dict out;
  out["period_s"] = c.period;
  out["rate_hz"] = c.rate;
  out["mu"] = c.mu;
  return out;
}

}  // namespace

void bind_dwell_time(py::module_& m) {
  m.def("certify", &certify, py::arg("modes"), py::kw_only(), py::arg("names") = std::vector<std::string>{},
        py::arg("lyapunov") = true, py::arg("lmi") = true, py::arg("lower_bound") = true,
        py::arg("lmi_max_dimension") = 12, py::arg("polynomial_degrees") = std::vector<int>{4, 6, 8, 10},
        R"(Dwell-time certificates of the switched system x' = A_s x, s switching among `modes`
(square NumPy matrices, each Hurwitz), as `mast certify --json` gives them:

morse, lyapunov, lmi (Geromel-Colaneri), polynomial (per degree in polynomial_degrees: degree,
dwell_time, monomials, unknowns, margin, check), lower_bound (s; None where not computed),
common_lyapunov (feasible, margin, status, check), witness (the unstable periodic switching
behind the lower bound: modes, durations, spectral_radius), lmi_certificate (margin, status,
check of the P_i by eigenvalues), dwell_time (the smallest upper bound), best, status, skipped
(what was not computed, and why), stage_seconds and per-mode details. The LMIs are skipped above
lmi_max_dimension states. Raises ValueError for a malformed family (the message names the mode).)");
  m.def("sampled_consensus_spectral_radius", &spectral_radius, py::arg("laplacian"), py::arg("damping_per_s"),
        py::arg("period_s"),
        R"(Spectral radius of the consensus law (6.1) with positions exchanged every period_s
(zero-order hold): below 1 the sampled network reaches consensus.)");
  m.def("critical_exchange", &critical, py::arg("laplacian"), py::arg("damping_per_s"),
        py::arg("max_period_s") = 1e3,
        R"(The smallest exchange period with spectral radius 1 (period_s), its rate rate_hz (exchanges
must be faster), and the Laplacian eigenvalue mu that fails first.)");
}

}  // namespace mast::experiments::python
