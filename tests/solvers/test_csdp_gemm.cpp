// CSDP's matrix products on Eigen (solvers/sdp/csdp_gemm.hpp): inside a FastGemmScope, dgemm_
// follows the BLAS definition (every transpose, alpha, beta, leading dimension; C unread when
// beta = 0) against Eigen products written out here; outside it the system BLAS answers; and a
// CSDP solve really goes through the scope.
#include <gtest/gtest.h>

#include <dlfcn.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>

#include "mast/solvers/sdp/csdp_gemm.hpp"
#include "mast/solvers/sdp/lmi_solve.hpp"

extern "C" void dgemm_(const char* transa, const char* transb, const int* m, const int* n, const int* k,
                       const double* alpha, const double* a, const int* lda, const double* b, const int* ldb,
                       const double* beta, double* c, const int* ldc);

namespace ms = mast::solvers;

namespace {

// One dgemm_ call on padded storage (leading dimensions larger than the rows), returning C.
Eigen::MatrixXd call_dgemm(char ta, char tb, const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                           const Eigen::MatrixXd& c0, double alpha, double beta, int pad) {
  const int m = static_cast<int>(c0.rows()), n = static_cast<int>(c0.cols());
  const int k = static_cast<int>(ta == 'N' || ta == 'n' ? a.cols() : a.rows());
  const int lda = static_cast<int>(a.rows()) + pad, ldb = static_cast<int>(b.rows()) + pad, ldc = m + pad;
  Eigen::MatrixXd ap = Eigen::MatrixXd::Constant(lda, a.cols(), 7.0), bp = Eigen::MatrixXd::Constant(ldb, b.cols(), 7.0);
  Eigen::MatrixXd cp = Eigen::MatrixXd::Constant(ldc, n, 7.0);
  ap.topRows(a.rows()) = a;
  bp.topRows(b.rows()) = b;
  cp.topRows(m) = c0;
  dgemm_(&ta, &tb, &m, &n, &k, &alpha, ap.data(), &lda, bp.data(), &ldb, &beta, cp.data(), &ldc);
  if (pad > 0) {
    EXPECT_TRUE((cp.bottomRows(pad).array() == 7.0).all()) << "wrote outside C";
  }
  return cp.topRows(m);
}

}  // namespace

TEST(CsdpGemm, MatchesTheBlasDefinitionInsideAndOutsideTheScope) {
  std::mt19937_64 rng(515);
  std::uniform_int_distribution<int> size(1, 40), pad(0, 3);
  int checked = 0;
  for (int c = 0; c < 64; ++c) {
    const int m = size(rng), n = size(rng), k = size(rng);
    const char ta = "NTnt"[c % 4], tb = "NTCn"[(c / 4) % 4];
    const bool ta_t = ta == 'T' || ta == 't', tb_t = tb == 'T' || tb == 'C';
    const Eigen::MatrixXd a = Eigen::MatrixXd::Random(ta_t ? k : m, ta_t ? m : k);
    const Eigen::MatrixXd b = Eigen::MatrixXd::Random(tb_t ? n : k, tb_t ? k : n);
    Eigen::MatrixXd c0 = Eigen::MatrixXd::Random(m, n);
    const double alpha = c % 5 == 0 ? 0.0 : 1.5 - c % 3, beta = (c / 2) % 3 == 0 ? 0.0 : 0.5 * (c % 3);
    if (beta == 0) c0.setConstant(std::numeric_limits<double>::quiet_NaN());  // must not be read
    const Eigen::MatrixXd opa = ta_t ? Eigen::MatrixXd(a.transpose()) : a;
    const Eigen::MatrixXd opb = tb_t ? Eigen::MatrixXd(b.transpose()) : b;
    const Eigen::MatrixXd expected =
        alpha * opa * opb + (beta == 0 ? Eigen::MatrixXd::Zero(m, n) : Eigen::MatrixXd(beta * c0));
    const int p = pad(rng);
    const Eigen::MatrixXd system = call_dgemm(ta, tb, a, b, c0, alpha, beta, p);
    const auto before = ms::FastGemmScope::eigen_calls();
    Eigen::MatrixXd fast;
    {
      const ms::FastGemmScope scope;
      fast = call_dgemm(ta, tb, a, b, c0, alpha, beta, p);
    }
    EXPECT_EQ(ms::FastGemmScope::eigen_calls(), before + 1) << "case " << c;
    ASSERT_TRUE(system.allFinite() && fast.allFinite()) << "case " << c;
    EXPECT_LT((system - expected).norm(), 1e-12 * (1 + expected.norm())) << "case " << c;
    EXPECT_LT((fast - expected).norm(), 1e-12 * (1 + expected.norm())) << "case " << c;
    ++checked;
  }
  EXPECT_EQ(checked, 64);
}

TEST(CsdpGemm, CsdpSolvesUseItAndNothingElseDoes) {
  // min t s.t. t I - M ⪰ 0 for a dense 30x30 M: lambda_max(M), with CSDP's products on Eigen.
  std::mt19937_64 rng(516);
  const Eigen::MatrixXd r = Eigen::MatrixXd::Random(30, 30);
  const Eigen::MatrixXd m = 0.5 * (r + r.transpose());
  ms::LmiProblem lmi;
  const auto t = lmi.add_scalar("t");
  lmi.add_objective(t, 1);
  lmi.add_lmi("t I - M", ms::LmiExpression(30).scalar(t).constant(-m));
  const auto before = ms::FastGemmScope::eigen_calls();
  const auto result = ms::solve_lmi(lmi);
  ASSERT_TRUE(result.success()) << result.solver_message;
  EXPECT_GT(ms::FastGemmScope::eigen_calls(), before);
  EXPECT_NEAR(lmi.value(t, result.y), Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m).eigenvalues().maxCoeff(), 1e-6);
  // Outside a solve, products go to the system BLAS.
  const auto after = ms::FastGemmScope::eigen_calls();
  const Eigen::MatrixXd ident = Eigen::MatrixXd::Identity(4, 4);
  const Eigen::MatrixXd product = call_dgemm('N', 'N', ident, ident, Eigen::MatrixXd::Zero(4, 4), 1.0, 0.0, 0);
  EXPECT_EQ(ms::FastGemmScope::eigen_calls(), after);
  EXPECT_LT((product - ident).norm(), 1e-15);
}

TEST(CsdpGemm, OutsideASolveThisProgramGetsTheSystemBlasBitForBit) {
  // The BLAS that a program linking mast would use without it: the dgemm_ of the libblas that
  // is loaded. mast's own dgemm_ must pass every call outside an LMI solve on to it unchanged,
  // so the products agree bit for bit (Eigen's blocked product rounds differently).
  void* blas = dlopen("libblas.so.3", RTLD_NOW | RTLD_NOLOAD);
  ASSERT_NE(blas, nullptr) << "libblas.so.3 is not loaded: " << dlerror();
  using Dgemm = void (*)(const char*, const char*, const int*, const int*, const int*, const double*, const double*,
                         const int*, const double*, const int*, const double*, double*, const int*);
  const auto system = reinterpret_cast<Dgemm>(dlsym(blas, "dgemm_"));
  ASSERT_NE(system, nullptr);
  ASSERT_NE(reinterpret_cast<void*>(system), reinterpret_cast<void*>(&dgemm_)) << "mast defines no dgemm_?";
  std::mt19937_64 rng(517);
  std::uniform_real_distribution<double> u(-1, 1);
  const int n = 97;
  Eigen::MatrixXd a(n, n), b(n, n);
  for (Eigen::Index i = 0; i < a.size(); ++i) a.data()[i] = u(rng), b.data()[i] = u(rng);
  Eigen::MatrixXd via_mast = Eigen::MatrixXd::Zero(n, n), via_system = via_mast, via_eigen = via_mast;
  const char nt = 'N';
  const double one = 1, zero = 0;
  const auto before = ms::FastGemmScope::eigen_calls();
  dgemm_(&nt, &nt, &n, &n, &n, &one, a.data(), &n, b.data(), &n, &zero, via_mast.data(), &n);
  EXPECT_EQ(ms::FastGemmScope::eigen_calls(), before);
  system(&nt, &nt, &n, &n, &n, &one, a.data(), &n, b.data(), &n, &zero, via_system.data(), &n);
  EXPECT_TRUE((via_mast.array() == via_system.array()).all()) << "outside a solve mast changed the product";
  {
    const ms::FastGemmScope scope;
    dgemm_(&nt, &nt, &n, &n, &n, &one, a.data(), &n, b.data(), &n, &zero, via_eigen.data(), &n);
  }
  EXPECT_LT((via_eigen - via_system).norm(), 1e-12 * via_system.norm());
  dlclose(blas);
}
