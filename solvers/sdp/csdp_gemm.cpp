#include "mast/solvers/sdp/csdp_gemm.hpp"

#include <dlfcn.h>

#include <Eigen/Core>
#include <cstdio>
#include <cstdlib>

namespace {

thread_local int fast_depth = 0;
thread_local std::int64_t eigen_call_count = 0;

// The system BLAS's dgemm_, with gfortran's hidden lengths of the two character arguments.
using SystemDgemm = void (*)(const char*, const char*, const int*, const int*, const int*, const double*,
                             const double*, const int*, const double*, const int*, const double*, double*,
                             const int*, std::size_t, std::size_t);

SystemDgemm system_dgemm() {
  static const SystemDgemm f = [] {
    auto* p = reinterpret_cast<SystemDgemm>(dlsym(RTLD_NEXT, "dgemm_"));
    if (p == nullptr) {
      std::fprintf(stderr, "mast: no dgemm_ in the libraries after mast (is BLAS linked?): %s\n", dlerror());
      std::abort();
    }
    return p;
  }();
  return f;
}

bool transposed(char t) { return t == 'T' || t == 't' || t == 'C' || t == 'c'; }

// C = alpha op(A) op(B) + beta C, column major, as BLAS defines it (C is not read when beta = 0).
void eigen_dgemm(char transa, char transb, int m, int n, int k, double alpha, const double* a, int lda,
                 const double* b, int ldb, double beta, double* c, int ldc) {
  using Stride = Eigen::OuterStride<>;
  using ConstMap = Eigen::Map<const Eigen::MatrixXd, 0, Stride>;
  if (m <= 0 || n <= 0) return;
  Eigen::Map<Eigen::MatrixXd, 0, Stride> cm(c, m, n, Stride(ldc));
  if (beta == 0) cm.setZero();
  else if (beta != 1) cm *= beta;
  if (alpha == 0 || k <= 0) return;
  const bool ta = transposed(transa), tb = transposed(transb);
  const ConstMap am(a, ta ? k : m, ta ? m : k, Stride(lda));
  const ConstMap bm(b, tb ? n : k, tb ? k : n, Stride(ldb));
  if (!ta && !tb) cm.noalias() += alpha * am * bm;
  else if (ta && !tb) cm.noalias() += alpha * am.transpose() * bm;
  else if (!ta && tb) cm.noalias() += alpha * am * bm.transpose();
  else cm.noalias() += alpha * am.transpose() * bm.transpose();
}

}  // namespace

// Interposes the BLAS symbol for the whole process (the executable's definition comes first in
// the dynamic lookup); routed per thread as described in the header. BLAS forbids C to overlap
// A or B, which noalias() relies on.
extern "C" void dgemm_(const char* transa, const char* transb, const int* m, const int* n, const int* k,
                       const double* alpha, const double* a, const int* lda, const double* b, const int* ldb,
                       const double* beta, double* c, const int* ldc) {
  if (fast_depth > 0) {
    ++eigen_call_count;
    eigen_dgemm(*transa, *transb, *m, *n, *k, *alpha, a, *lda, b, *ldb, *beta, c, *ldc);
    return;
  }
  system_dgemm()(transa, transb, m, n, k, alpha, a, lda, b, ldb, beta, c, ldc, 1, 1);
}

namespace mast::solvers {

FastGemmScope::FastGemmScope() { ++fast_depth; }
FastGemmScope::~FastGemmScope() { --fast_depth; }
std::int64_t FastGemmScope::eigen_calls() { return eigen_call_count; }

}  // namespace mast::solvers
