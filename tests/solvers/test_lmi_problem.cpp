// The LMI builder and its CSDP back-end against answers known without an SDP solver: the largest
// eigenvalue as min t s.t. tI - M ⪰ 0, the Lyapunov equation's solution as the Loewner-smallest P
// with A'P + PA ⪯ -I, infeasibility for a non-Hurwitz A, and the builder's sparse expansion
// against dense formulas.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <filesystem>
#include <fstream>
#include <random>
#include <unistd.h>

#include "mast/solvers/sdp/lmi_solve.hpp"
#include "tests/support/error_of.hpp"
#include "tests/support/property_cases.hpp"

namespace ms = mast::solvers;

namespace {

int cases() { return mast::testing::property_cases("MAST_LMI_CASES", 40); }

Eigen::MatrixXd random_symmetric(std::mt19937_64& rng, int n) {
  std::normal_distribution<double> g(0, 1);
  Eigen::MatrixXd m(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) m(i, j) = g(rng);
  return 0.5 * (m + m.transpose());
}

double abscissa(const Eigen::MatrixXd& a) { return a.eigenvalues().real().maxCoeff(); }

// Random A with spectral abscissa `target` (< 0: Hurwitz).
Eigen::MatrixXd random_with_abscissa(std::mt19937_64& rng, int n, double target) {
  std::normal_distribution<double> g(0, 1);
  Eigen::MatrixXd a(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) a(i, j) = g(rng);
  return a - (abscissa(a) - target) * Eigen::MatrixXd::Identity(n, n);
}

// A'P + PA = -Q by the Kronecker form (I ⊗ A' + A' ⊗ I) vec P = -vec Q.
Eigen::MatrixXd lyapunov_solution(const Eigen::MatrixXd& a, const Eigen::MatrixXd& q) {
  const int n = static_cast<int>(a.rows());
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero(n * n, n * n);
  for (int c = 0; c < n; ++c)      // column c of P
    for (int r = 0; r < n; ++r)    // row r
      for (int s = 0; s < n; ++s) {
        k(c * n + r, c * n + s) += a(s, r);  // (A'P)(r, c) = sum_s A(s, r) P(s, c)
        k(c * n + r, s * n + r) += a(s, c);  // (PA)(r, c) = sum_s P(r, s) A(s, c)
      }
  const Eigen::VectorXd p = k.fullPivLu().solve(-Eigen::Map<const Eigen::VectorXd>(q.data(), n * n));
  return Eigen::Map<const Eigen::MatrixXd>(p.data(), n, n);
}

double min_eig(const Eigen::MatrixXd& m) { return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m).eigenvalues()(0); }
double max_eig(const Eigen::MatrixXd& m) {
  const auto ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m).eigenvalues();
  return ev(ev.size() - 1);
}

}  // namespace

TEST(LmiProblem, LargestEigenvalueIsMinimalT) {
  std::mt19937_64 rng(401);
  for (int c = 0; c < cases(); ++c) {
    const int n = 1 + c % 7;
    const Eigen::MatrixXd m = random_symmetric(rng, n);
    ms::LmiProblem p;
    const auto t = p.add_scalar("t");
    p.add_objective(t, 1);
    p.add_lmi("tI - M", ms::LmiExpression(n).scalar(t).constant(-m));
    const auto r = ms::solve_lmi(p);
    ASSERT_TRUE(r.success()) << "case " << c << ": " << r.solver_message;
    const double truth = max_eig(m);
    EXPECT_NEAR(r.objective, truth, 1e-6 * (1 + std::abs(truth))) << "case " << c;
    EXPECT_NEAR(p.value(t, r.y), truth, 1e-6 * (1 + std::abs(truth))) << "case " << c;
    EXPECT_LE(r.lower_bound, r.objective + 1e-6 * (1 + std::abs(truth))) << "case " << c;
    EXPECT_GE(r.min_eigenvalue, -1e-6) << "case " << c;
    EXPECT_GT(r.iterations, 0) << "case " << c;
  }
}

TEST(LmiProblem, MinimumTraceLyapunovLmiIsTheLyapunovEquationSolution) {
  // For Hurwitz A, A'X + XA = -W with W ⪰ 0 gives X ⪰ 0, so every P with A'P + PA ⪯ -I lies above
  // the solution P* of A'P + PA = -I in the Loewner order: P* is the minimum-trace feasible P.
  std::mt19937_64 rng(402);
  for (int c = 0; c < cases(); ++c) {
    const int n = 2 + c % 4;
    std::uniform_real_distribution<double> u(0.2, 2.0);
    const Eigen::MatrixXd a = random_with_abscissa(rng, n, -u(rng));
    ms::LmiProblem p;
    const auto pv = p.add_symmetric(n, "P");
    p.add_objective_trace(pv, 1);
    p.add_lmi("-(A'P + PA) - I", ms::LmiExpression(n).lyapunov(pv, a, -1).identity(-1));
    const auto r = ms::solve_lmi(p);
    ASSERT_TRUE(r.success()) << "case " << c << ": " << r.solver_message;
    const Eigen::MatrixXd star = lyapunov_solution(a, Eigen::MatrixXd::Identity(n, n));
    const Eigen::MatrixXd got = ms::symmetric_value(p, pv, r);
    EXPECT_LE((got - star).norm(), 1e-5 * (1 + star.norm())) << "case " << c << "\n" << got << "\nvs\n" << star;
    EXPECT_LE(max_eig(a.transpose() * got + got * a), -1 + 1e-6 * (1 + star.norm())) << "case " << c;
    EXPECT_GT(min_eig(got), 0) << "case " << c;
  }
}

TEST(LmiProblem, LyapunovLmiWithLowerBoundHoldsByEigenvalues) {
  std::mt19937_64 rng(403);
  for (int c = 0; c < cases(); ++c) {
    const int n = 2 + c % 5;
    const Eigen::MatrixXd a = random_with_abscissa(rng, n, -0.3);
    ms::LmiProblem p;
    const auto pv = p.add_symmetric(n, "P");
    p.add_objective_trace(pv, 1);
    p.add_lmi("P - I", ms::LmiExpression(n).matrix(pv).identity(-1));
    p.add_lmi("-(A'P + PA) - I", ms::LmiExpression(n).lyapunov(pv, a, -1).identity(-1));
    const auto r = ms::solve_lmi(p);
    ASSERT_TRUE(r.success()) << "case " << c << ": " << r.solver_message;
    const Eigen::MatrixXd got = ms::symmetric_value(p, pv, r);
    const double scale = 1 + got.norm();
    EXPECT_GE(min_eig(got), 1 - 1e-6 * scale) << "case " << c;
    EXPECT_LE(max_eig(a.transpose() * got + got * a), -1 + 1e-6 * scale) << "case " << c;
    // Above the unconstrained minimiser in the Loewner order.
    EXPECT_GE(min_eig(got - lyapunov_solution(a, Eigen::MatrixXd::Identity(n, n))), -1e-6 * scale) << "case " << c;
  }
}

TEST(LmiProblem, NonHurwitzLyapunovLmiIsInfeasible) {
  std::mt19937_64 rng(404);
  for (int c = 0; c < cases(); ++c) {
    const int n = 2 + c % 4;
    std::uniform_real_distribution<double> u(0.05, 1.0);
    const Eigen::MatrixXd a = random_with_abscissa(rng, n, u(rng));
    ms::LmiProblem p;
    const auto pv = p.add_symmetric(n, "P");
    p.add_objective_trace(pv, 1);
    p.add_lmi("P - I", ms::LmiExpression(n).matrix(pv).identity(-1));
    p.add_lmi("-(A'P + PA) - I", ms::LmiExpression(n).lyapunov(pv, a, -1).identity(-1));
    const auto r = ms::solve_lmi(p);
    EXPECT_EQ(r.status, ms::Status::infeasible) << "case " << c << ": " << r.solver_message;
    EXPECT_EQ(r.solver_code, 2) << "case " << c;
  }
}

TEST(LmiProblem, UnboundedObjectiveIsReported) {
  Eigen::MatrixXd m(2, 2);
  m << 1, 0.5, 0.5, -1;
  ms::LmiProblem p;
  const auto t = p.add_scalar("t");
  p.add_objective(t, -1);  // maximise t s.t. tI ⪰ M: t has no upper limit
  p.add_lmi("tI - M", ms::LmiExpression(2).scalar(t).constant(-m));
  EXPECT_EQ(ms::solve_lmi(p).status, ms::Status::diverging);
}

TEST(LmiProblem, SparseExpansionMatchesDenseFormulas) {
  std::mt19937_64 rng(405);
  std::normal_distribution<double> g(0, 1);
  for (int c = 0; c < cases(); ++c) {
    const int k = 1 + c % 4, n = 1 + (c / 4) % 4;
    ms::LmiProblem p;
    const auto t = p.add_scalar("t");
    const auto pv = p.add_symmetric(k, "P");
    const auto qv = p.add_symmetric(n, "Q");
    const Eigen::MatrixXd m = Eigen::MatrixXd::NullaryExpr(k, n, [&] { return g(rng); });
    const Eigen::MatrixXd a = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return g(rng); });
    const Eigen::MatrixXd s = random_symmetric(rng, n), f0 = random_symmetric(rng, n);
    p.add_lmi("mixed", ms::LmiExpression(n).constant(f0).identity(0.5).scalar(t, s).scalar(t, 2.0)
                           .congruence(pv, m, 1.5).lyapunov(qv, a, -2).matrix(qv, 3));
    Eigen::VectorXd y = Eigen::VectorXd::NullaryExpr(p.num_y(), [&] { return g(rng); });
    const double tv = p.value(t, y);
    const Eigen::MatrixXd pm = p.value(pv, y), qm = p.value(qv, y);
    const Eigen::MatrixXd dense = f0 + 0.5 * Eigen::MatrixXd::Identity(n, n) + tv * s +
                                  2.0 * tv * Eigen::MatrixXd::Identity(n, n) + 1.5 * m.transpose() * pm * m -
                                  2 * (a.transpose() * qm + qm * a) + 3 * qm;
    EXPECT_LE((p.evaluate(0, y) - dense).cwiseAbs().maxCoeff(), 1e-12 * (1 + dense.norm())) << "case " << c;
    for (const auto& e : p.blocks()[0].entries) ASSERT_LE(e.row, e.col);
  }
}

TEST(LmiProblem, BadInputIsNamed) {
  ms::LmiProblem p;
  const auto pv = p.add_symmetric(2, "P1");
  const auto t = p.add_scalar("margin");
  const std::string wrong_size = mast::testing::error_of(
      [&] { p.add_lmi("decrease", ms::LmiExpression(3).lyapunov(pv, Eigen::MatrixXd::Identity(3, 3))); });
  EXPECT_NE(wrong_size.find("LMI decrease"), std::string::npos) << wrong_size;
  EXPECT_NE(wrong_size.find("P1"), std::string::npos) << wrong_size;
  Eigen::MatrixXd asym(2, 2);
  asym << 1, 2, 0, 1;
  const std::string not_symmetric = mast::testing::error_of([&] { ms::LmiExpression(2).constant(asym); });
  EXPECT_NE(not_symmetric.find("not symmetric"), std::string::npos) << not_symmetric;
  p.add_lmi("only P", ms::LmiExpression(2).matrix(pv));
  const std::string unused = mast::testing::error_of([&] { ms::solve_lmi(p); });
  EXPECT_NE(unused.find("margin appears in no LMI block"), std::string::npos) << unused;
  // P's off-diagonal entry only: a diagonal-only term leaves P1(1,2) undetermined.
  ms::LmiProblem q;
  const auto qv = q.add_symmetric(2, "P1");
  q.add_lmi("diag", ms::LmiExpression(1).congruence(qv, Eigen::MatrixXd(Eigen::Vector2d(1, 0))));
  q.add_lmi("diag2", ms::LmiExpression(1).congruence(qv, Eigen::MatrixXd(Eigen::Vector2d(0, 1))));
  const std::string off = mast::testing::error_of([&] { ms::solve_lmi(q); });
  EXPECT_NE(off.find("P1(1,2) appears in no LMI block"), std::string::npos) << off;
  EXPECT_NE(mast::testing::error_of([&] { p.add_lmi("scalar as matrix", ms::LmiExpression(2).matrix({t.id})); })
                .find("margin is a scalar"),
            std::string::npos);
}

TEST(LmiProblem, PrintsNothingAndIgnoresAParamFileInTheWorkingDirectory) {
  // CSDP's easy_sdp() would read ./param.csdp; this one asks for chatter and one iteration.
  const auto here = std::filesystem::current_path();
  const auto dir = std::filesystem::temp_directory_path() / ("mast_lmi_param_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "param.csdp") << "axtol=1.0e-8\natytol=1.0e-8\nobjtol=1.0e-8\npinftol=1.0e8\n"
                                       "dinftol=1.0e8\nmaxiter=1\nminstepfrac=0.90\nmaxstepfrac=0.97\n"
                                       "minstepp=1.0e-8\nminstepd=1.0e-8\nusexzgap=1\ntweakgap=0\n"
                                       "affine=0\nprintlevel=5\nperturbobj=1\nfastmode=0\n";
  std::filesystem::current_path(dir);
  Eigen::MatrixXd m(3, 3);
  m << 2, 1, 0, 1, 3, 1, 0, 1, 4;
  ms::LmiProblem p;
  const auto t = p.add_scalar("t");
  p.add_objective(t, 1);
  p.add_lmi("tI - M", ms::LmiExpression(3).scalar(t).constant(-m));
  ::testing::internal::CaptureStdout();
  const auto r = ms::solve_lmi(p);
  const std::string out = ::testing::internal::GetCapturedStdout();
  std::filesystem::current_path(here);
  std::filesystem::remove_all(dir);
  EXPECT_EQ(out, "");
  EXPECT_EQ(r.status, ms::Status::solved) << r.solver_message;
  EXPECT_NEAR(r.objective, max_eig(m), 1e-6);
  EXPECT_GT(r.iterations, 1);
}
