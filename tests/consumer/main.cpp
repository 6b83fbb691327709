// Uses an installed mast through its public headers and imported targets: the closed-form
// transfer, HS071 solved with Ipopt through the NLP interface, and the dwell-time certificate of
// the classic pair A1 = [0 1; -10 -1], A2 = [0 1; -0.1 -0.5] with its rigorous check. The
// numbers checked are those mast's own tests check (tests/solvers/test_time_optimal_closed_form.cpp,
// tests/problems/test_reference_problems.cpp, tests/problems/test_dwell_time_certificate.cpp).
// Exits 0 when every check holds; prints each failure.
#include <mast/problems/dwell_time/certificate_check.hpp>
#include <mast/problems/dwell_time/dwell_time_certificate.hpp>
#include <mast/problems/dwell_time/lyapunov_certificate.hpp>
#include <mast/solvers/closed_form/time_optimal_transfer.hpp>
#include <mast/solvers/nlp/autodiff.hpp>
#include <mast/solvers/nlp/solver.hpp>
#include <mast/version.hpp>

#include <dlfcn.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

extern "C" void dgemm_(const char* transa, const char* transb, const int* m, const int* n, const int* k,
                       const double* alpha, const double* a, const int* lda, const double* b, const int* ldb,
                       const double* beta, double* c, const int* ldc);

namespace {

int failures = 0;

void check(bool ok, const std::string& what) {
  std::printf("%s %s\n", ok ? "ok  " : "FAIL", what.c_str());
  if (!ok) ++failures;
}

bool near(double a, double b, double tol) { return std::abs(a - b) <= tol; }

struct Hs071Cost {
  template <class T>
  T operator()(const std::vector<mast::solvers::Vec<T>>& b) const {
    const auto& x = b[0];
    return x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2];
  }
};
struct Hs071Product {
  template <class T>
  void operator()(const std::vector<mast::solvers::Vec<T>>& b, mast::solvers::Vec<T>& g) const {
    g[0] = b[0][0] * b[0][1] * b[0][2] * b[0][3];
  }
};
struct Hs071Sphere {
  template <class T>
  void operator()(const std::vector<mast::solvers::Vec<T>>& b, mast::solvers::Vec<T>& g) const {
    g[0] = b[0].squaredNorm();
  }
};

}  // namespace

int main() {
  std::printf("mast %s\n", mast::version_string);

  // Closed form: rest to rest over 1 m with a = 1 takes 2 s, switching at 1 s; moving away at
  // 1 m/s from the target takes 1 + sqrt(2) s.
  const auto p = mast::solvers::time_optimal_transfer(-1, 0, 0, 0, 1);
  check(p.duration == 2.0 && p.switch_time == 1.0 && p.first_sign == 1, "closed form: rest to rest, 2 s");
  const auto q = mast::solvers::time_optimal_transfer(0, 1, 0, 0, 1);
  check(near(q.duration, 1 + std::sqrt(2.0), 1e-12) && q.first_sign == -1, "closed form: moving away, 1 + sqrt 2 s");

  // HS071 with Ipopt: f* = 17.0140173 at (1, 4.7429994, 3.8211503, 1.3794082).
  namespace solvers = mast::solvers;
  solvers::Problem hs071;
  hs071.add_variables(solvers::variables("x", Eigen::Vector4d(1.0, 5.0, 5.0, 1.0), 1.0, 5.0));
  hs071.add_cost(solvers::autodiff_cost("objective", {{"x", 4}}, Hs071Cost{}));
  hs071.add_constraint(solvers::autodiff_constraint("product", {{"x", 4}}, Eigen::VectorXd::Constant(1, 25.0),
                                                Eigen::VectorXd::Constant(1, solvers::kInf), Hs071Product{}));
  hs071.add_constraint(solvers::autodiff_constraint("sphere", {{"x", 4}}, Eigen::VectorXd::Constant(1, 40.0),
                                                Eigen::VectorXd::Constant(1, 40.0), Hs071Sphere{}));
  const solvers::Result r = solvers::make_solver("ipopt")->solve(hs071);
  check(r.status == solvers::Status::solved, "hs071: ipopt status " + std::string(solvers::to_string(r.status)));
  check(near(r.f, 17.0140173, 1e-6 * 17.0140173), "hs071: f = " + std::to_string(r.f));
  const Eigen::Vector4d x_star(1.0, 4.7429994, 3.8211503, 1.3794082);
  check(r.x.size() == 4 && (r.x - x_star).lpNorm<Eigen::Infinity>() <= 1e-4, "hs071: x*");
  check(r.max_violation <= 1e-6, "hs071: feasible");

  // The classic pair: LMI (Geromel-Colaneri) 2.75084 s above the unstable switching's 2.70773 s.
  Eigen::MatrixXd a1(2, 2), a2(2, 2);
  a1 << 0, 1, -10, -1;
  a2 << 0, 1, -0.1, -0.5;
  const auto family = mast::problems::mode_family({a1, a2}, {"A1", "A2"});
  const auto c = mast::problems::certify_dwell_time(family);
  check(c.lmi.has_value() && near(c.lmi->dwell_time, 2.75084, 1e-4),
        "certificate: lmi = " + std::to_string(c.lmi ? c.lmi->dwell_time : NAN));
  check(c.lower_bound.has_value() && near(c.lower_bound->dwell_time, 2.70773, 1e-3),
        "certificate: lower bound = " + std::to_string(c.lower_bound ? c.lower_bound->dwell_time : NAN));
  check(c.common_lyapunov.has_value() && !c.common_lyapunov->feasible, "certificate: no common Lyapunov function");
  check(c.lmi && c.lmi->certificate.check.passed(), "certificate: the P_i check by eigenvalues");
  check(c.best == "polynomial" && !c.polynomial.empty() && c.lmi && c.dwell_time < c.lmi->dwell_time &&
            c.dwell_time >= c.lower_bound->dwell_time,
        "certificate: best is a polynomial Lyapunov function, between the witness and the LMI");
  // The rigorous check of the same P_i: the library's GMP and Boost.Interval stay inside it.
  const auto lyapunov = mast::problems::lyapunov_certificates(family, c);
  check(!lyapunov.empty() && mast::problems::verify_certificate(lyapunov.back()).verified,
        "certificate: verified rigorously by verify_certificate");
  // This program's own BLAS calls, outside any LMI solve, reach the system BLAS unchanged: the
  // product equals the loaded libblas's bit for bit.
  using Dgemm = decltype(&dgemm_);
  void* blas = dlopen("libblas.so.3", RTLD_NOW | RTLD_NOLOAD);
  const auto system = blas ? reinterpret_cast<Dgemm>(dlsym(blas, "dgemm_")) : nullptr;
  check(system != nullptr, "blas: libblas.so.3 loaded");
  if (system) {
    const int n = 97;
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<double> a(n * n), b(n * n), c1(n * n), c2(n * n);
    for (int i = 0; i < n * n; ++i) a[i] = u(rng), b[i] = u(rng);
    const char nt = 'N';
    const double one = 1, zero = 0;
    dgemm_(&nt, &nt, &n, &n, &n, &one, a.data(), &n, b.data(), &n, &zero, c1.data(), &n);
    system(&nt, &nt, &n, &n, &n, &one, a.data(), &n, b.data(), &n, &zero, c2.data(), &n);
    check(c1 == c2, "blas: this program's dgemm_ is the system's, bit for bit, after an LMI solve");
  }
  std::printf("%s\n", failures == 0 ? "all checks passed" : "some checks FAILED");
  return failures == 0 ? 0 : 1;
}
