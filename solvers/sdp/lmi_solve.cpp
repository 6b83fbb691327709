#include "mast/solvers/sdp/lmi_solve.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <limits>
#include <new>
#include <stdexcept>
#include <vector>

#include "mast/solvers/sdp/csdp_gemm.hpp"

extern "C" {
#include <csdp/declarations.h>
}

// CSDP's convention and ours. CSDP solves the pair
//   (P)  max tr(C X)   s.t. tr(A_i X) = a_i (i = 1..k),  X ⪰ 0
//   (D)  min a'y       s.t. sum_i y_i A_i - C = Z ⪰ 0,   y free,
// so the LMI problem min c'y s.t. F0 + sum_i y_i F_i ⪰ 0 is CSDP's dual with a = c, A_i = F_i and
// C = -F_0, block by block. CSDP's "dual infeasible" (code 2) therefore means our LMIs are
// infeasible, and its "primal infeasible" (code 1) means c'y is unbounded below. At optimality
// tr(C X) is a lower bound on c'y (weak duality).
//
// easy_sdp() would read ./param.csdp and print at printlevel 1, so solve_lmi sets up CSDP's
// workspace itself and calls sdp() with printlevel 0 and parameters chosen here.

namespace {

// CSDP calls user_exit() once per interior-point iteration (with its own y) and once more per
// affine trial step (with a work vector), and lets a program supply its own (the Debian build's
// returns 0, "continue"). This one counts the calls that carry the y of the solve on this thread.
thread_local const double* tracked_y = nullptr;
thread_local int tracked_iterations = 0;

}  // namespace

extern "C" int user_exit(int, int, struct blockmatrix, double*, double, double, double,
                         struct constraintmatrix*, struct blockmatrix, double* y, struct blockmatrix,
                         struct paramstruc) {
  if (y != nullptr && y == tracked_y) ++tracked_iterations;
  return 0;
}

namespace mast::solvers {
namespace {

template <class T>
T* allocate(std::size_t count) {  // CSDP frees nothing of ours, but keep its malloc/free world
  void* p = std::malloc(sizeof(T) * (count == 0 ? 1 : count));
  if (p == nullptr) throw std::bad_alloc();
  return static_cast<T*>(p);
}

// Everything CSDP needs for one solve, freed in the destructor (also on exceptions).
struct Workspace {
  int n = 0, k = 0;
  blockmatrix C{}, X{}, Z{};
  blockmatrix work1{}, work2{}, work3{}, Zi{}, dZ{}, dX{};
  blockmatrix bestx{}, bestz{}, cholxinv{}, cholzinv{};  // packed
  double* a = nullptr;
  double* y = nullptr;
  constraintmatrix* constraints = nullptr;
  constraintmatrix fill{};
  sparseblock** byblocks = nullptr;
  std::vector<double*> vectors;  // work vectors of CSDP's sdp()

  double* vector(std::size_t len) {
    vectors.push_back(allocate<double>(len));
    return vectors.back();
  }

  ~Workspace() {
    const auto free_list = [](sparseblock* p) {
      while (p != nullptr) {
        sparseblock* next = p->next;
        std::free(p->entries);
        std::free(p->iindices);
        std::free(p->jindices);
        std::free(p);
        p = next;
      }
    };
    if (constraints != nullptr) {
      for (int i = 1; i <= k; ++i) free_list(constraints[i].blocks);
      std::free(constraints);
    }
    free_list(fill.blocks);
    std::free(byblocks);
    for (blockmatrix* m : {&X, &Z, &work1, &work2, &work3, &Zi, &dZ, &dX})
      if (m->blocks != nullptr) free_mat(*m);
    for (blockmatrix* m : {&bestx, &bestz, &cholxinv, &cholzinv})
      if (m->blocks != nullptr) free_mat_packed(*m);
    if (C.blocks != nullptr) {
      for (int b = 1; b <= C.nblocks; ++b) std::free(C.blocks[b].data.mat);
      std::free(C.blocks);
    }
    std::free(a);
    std::free(y);
    for (double* v : vectors) std::free(v);
  }
};

// CSDP's own words for its return codes (its user guide).
const char* csdp_meaning(int code) {
  switch (code) {
    case 0: return "solved";
    case 1: return "primal infeasible: the objective is unbounded below; y is a direction";
    case 2: return "dual infeasible: the LMIs have no solution";
    case 3: return "solved to reduced accuracy";
    case 4: return "maximum iterations reached";
    case 5: return "stuck at the edge of primal feasibility";
    case 6: return "stuck at the edge of dual feasibility (of the LMIs)";
    case 7: return "lack of progress";
    case 8: return "X, Z or the Schur complement was singular";
    case 9: return "NaN or Inf detected";
    case 10: return "interrupted by a signal";
    default: return "unknown return code";
  }
}

// Fills C, a and the sparse constraint matrices from the problem (CSDP indexes from 1).
void load(const LmiProblem& problem, Workspace& w) {
  const auto& blocks = problem.blocks();
  w.k = problem.num_y();
  w.C.nblocks = static_cast<int>(blocks.size());
  w.C.blocks = allocate<blockrec>(blocks.size() + 1);
  for (int b = 1; b <= w.C.nblocks; ++b) w.C.blocks[b].data.mat = nullptr;
  for (int b = 1; b <= w.C.nblocks; ++b) {
    const auto& blk = blocks[b - 1];
    blockrec& rec = w.C.blocks[b];
    rec.blockcategory = MATRIX;
    rec.blocksize = blk.size;
    rec.data.mat = allocate<double>(static_cast<std::size_t>(blk.size) * blk.size);
    for (int c = 0; c < blk.size; ++c)
      for (int r = 0; r < blk.size; ++r) rec.data.mat[c * blk.size + r] = -blk.constant(r, c);
    w.n += blk.size;
  }
  w.a = allocate<double>(w.k + 1);
  for (int i = 1; i <= w.k; ++i) w.a[i] = problem.objective()[i - 1];

  w.constraints = allocate<constraintmatrix>(w.k + 1);
  for (int i = 0; i <= w.k; ++i) w.constraints[i].blocks = nullptr;
  std::vector<sparseblock*> tail(w.k + 1, nullptr);  // keeps each constraint's list in block order
  for (int b = 1; b <= w.C.nblocks; ++b) {
    const auto& entries = blocks[b - 1].entries;
    const int size = blocks[b - 1].size;
    for (std::size_t s = 0; s < entries.size();) {
      std::size_t e = s;
      while (e < entries.size() && entries[e].y == entries[s].y) ++e;
      const int i = entries[s].y + 1;
      const int count = static_cast<int>(e - s);
      auto* p = allocate<sparseblock>(1);
      p->next = nullptr;
      p->nextbyblock = nullptr;
      p->entries = allocate<double>(count + 1);
      p->iindices = allocate<int>(count + 1);
      p->jindices = allocate<int>(count + 1);
      p->numentries = count;
      p->blocknum = b;
      p->blocksize = size;
      p->constraintnum = i;
      // CSDP picks its sparse or dense kernel per block: dense once an eighth of the triangle is set.
      p->issparse = (count > 5 && 8L * count > static_cast<long>(size) * (size + 1) / 2) ? 0 : 1;
      for (int j = 0; j < count; ++j) {  // upper triangle, sorted by (row, col), as CSDP expects
        p->iindices[j + 1] = entries[s + j].row + 1;
        p->jindices[j + 1] = entries[s + j].col + 1;
        p->entries[j + 1] = entries[s + j].value;
      }
      (tail[i] == nullptr ? w.constraints[i].blocks : tail[i]->next) = p;
      tail[i] = p;
      s = e;
    }
  }
  // byblocks[b]: every constraint's piece of block b, chained through nextbyblock in order.
  w.byblocks = allocate<sparseblock*>(w.C.nblocks + 1);
  std::vector<sparseblock*> block_tail(w.C.nblocks + 1, nullptr);
  for (int b = 0; b <= w.C.nblocks; ++b) w.byblocks[b] = nullptr;
  for (int i = 1; i <= w.k; ++i)
    for (sparseblock* p = w.constraints[i].blocks; p != nullptr; p = p->next) {
      (block_tail[p->blocknum] == nullptr ? w.byblocks[p->blocknum] : block_tail[p->blocknum]->nextbyblock) = p;
      block_tail[p->blocknum] = p;
    }
}

}  // namespace

Status lmi_status(int code) {
  switch (code) {
    case 0: return Status::solved;
    case 1: return Status::diverging;
    case 2: return Status::infeasible;
    case 3: return Status::acceptable;
    case 4: return Status::max_iterations;
    case 5: case 6: case 7: case 8: case 9: return Status::numerical_error;
    case 10: return Status::interrupted;
    default: return Status::failed;
  }
}

LmiResult solve_lmi(const LmiProblem& problem, const LmiOptions& o) {
  problem.require_well_posed();
  if (o.max_iterations < 1 || !(o.feasibility_tolerance > 0) || !(o.gap_tolerance > 0))
    throw std::invalid_argument("solve_lmi: max_iterations must be >= 1 and tolerances > 0");
  const auto start = std::chrono::steady_clock::now();
  Workspace w;
  load(problem, w);
  const int n = w.n, k = w.k;
  alloc_mat(w.C, &w.work1);
  alloc_mat(w.C, &w.work2);
  alloc_mat(w.C, &w.work3);
  alloc_mat(w.C, &w.Zi);
  alloc_mat(w.C, &w.dZ);
  alloc_mat(w.C, &w.dX);
  alloc_mat_packed(w.C, &w.bestx);
  alloc_mat_packed(w.C, &w.bestz);
  alloc_mat_packed(w.C, &w.cholxinv);
  alloc_mat_packed(w.C, &w.cholzinv);
  initsoln(n, k, w.C, w.a, w.constraints, &w.X, &w.y, &w.Z);  // X, Z scaled identities, y = 0
  makefill(k, w.C, w.constraints, &w.fill, w.work1, 0);
  const std::size_t len = static_cast<std::size_t>(std::max(n, k)) + 1;
  double* wv[8];
  for (double*& v : wv) v = w.vector(len);
  double* diag_o = w.vector(len);
  double* best_y = w.vector(k + 1);
  double* rhs = w.vector(k + 1);
  double* dy = w.vector(k + 1);
  double* dy1 = w.vector(k + 1);
  double* fp = w.vector(k + 1);
  const std::size_t ldam = k % 2 == 0 ? k + 1 : k;  // sdp() uses this leading dimension for O
  double* o_matrix = w.vector(ldam * ldam);

  paramstruc params{};
  params.axtol = o.feasibility_tolerance;
  params.atytol = o.feasibility_tolerance;
  params.objtol = o.gap_tolerance;
  params.pinftol = 1e8;  // CSDP's defaults from here on
  params.dinftol = 1e8;
  params.maxiter = o.max_iterations;
  params.minstepfrac = 0.90;
  params.maxstepfrac = 0.97;
  params.minstepp = 1e-8;
  params.minstepd = 1e-8;
  params.usexzgap = 1;
  params.tweakgap = 0;
  params.affine = 0;
  params.perturbobj = o.perturb_objective ? 1 : 0;
  params.fastmode = 0;

  double pobj = 0, dobj = 0;
  tracked_y = w.y;
  tracked_iterations = 0;
  const FastGemmScope fast_gemm;  // CSDP's products on Eigen (csdp_gemm.hpp)
  const int code = sdp(n, k, w.C, w.a, 0.0, w.constraints, w.byblocks, w.fill, w.X, w.y, w.Z,
                       w.cholxinv, w.cholzinv, &pobj, &dobj, w.work1, w.work2, w.work3, wv[0], wv[1],
                       wv[2], wv[3], wv[4], wv[5], wv[6], wv[7], diag_o, w.bestx, best_y, w.bestz, w.Zi,
                       o_matrix, rhs, w.dZ, w.dX, dy, dy1, fp, 0, params);
  tracked_y = nullptr;

  LmiResult r;
  r.solver_code = code;
  r.status = lmi_status(code);
  r.iterations = tracked_iterations;
  r.y.resize(k);
  for (int i = 0; i < k; ++i) r.y(i) = w.y[i + 1];
  r.objective = 0;
  for (int i = 0; i < k; ++i) r.objective += problem.objective()[i] * r.y(i);
  r.lower_bound = pobj;
  r.min_eigenvalue = std::numeric_limits<double>::infinity();
  for (int b = 0; b < static_cast<int>(problem.blocks().size()); ++b) {
    const Eigen::MatrixXd f = problem.evaluate(b, r.y);
    if (!f.allFinite()) {
      r.min_eigenvalue = std::numeric_limits<double>::quiet_NaN();
      break;
    }
    r.min_eigenvalue = std::min(r.min_eigenvalue, Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(f, Eigen::EigenvaluesOnly).eigenvalues()(0));
  }
  r.solver_message = std::string("CSDP returned ") + std::to_string(code) + ": " + csdp_meaning(code);
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace mast::solvers
