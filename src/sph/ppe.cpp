#include "sph/ppe.hpp"
#include <petscviewerhdf5.h>
#include "common/finite.hpp"
#include "common/log.hpp"
#include "common/options.hpp"
#include "common/output.hpp"
#include <algorithm>
#include <cmath>
#include <vector>

namespace dcflow::sph {

namespace {
const char *const ppe_names[] = {"assembled", "explicit"};
}

PetscErrorCode RemoveSolvedMean(MPI_Comm comm, const PpeSystem &s, PetscInt n, double *v) {
  PetscFunctionBeginUser;
  double loc[2] = {0, 0}, sum[2];
  for (PetscInt a = 0; a < n; ++a)
    if (s.dirichlet[a] == RowSolved) loc[0] += v[a], loc[1] += 1;
  PetscCallMPI(MPI_Allreduce(loc, sum, 2, MPI_DOUBLE, MPI_SUM, comm));
  for (PetscInt a = 0; a < n; ++a)
    if (s.dirichlet[a] == RowSolved) v[a] -= sum[0] / std::max(1.0, sum[1]);
  PetscFunctionReturn(PETSC_SUCCESS);
}

const char *Ppe::TypeName() const {
  return ppe_names[type];
}

PetscErrorCode Ppe::Destroy() {
  PetscFunctionBeginUser;
  PetscCall(KSPDestroy(&ksp_));
  PetscCall(MatDestroy(&A_));
  PetscCall(MatDestroy(&Apc_));
  PetscCall(VecDestroy(&b_));
  PetscCall(VecDestroy(&x_));
  PetscCall(VecDestroy(&w_));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Ppe::SetFromOptions() {
  PetscInt t = type;
  PetscFunctionBeginUser;
  PetscCall(OptionCheckInt("-sph_explicit_max_it"));
  PetscCall(OptionCheckReal("-sph_explicit_rtol"));
  PetscCall(OptionCheckReal("-sph_explicit_omega"));
  PetscCall(OptionCheckReal("-sph_ppe_reuse_growth"));
  PetscOptionsBegin(PETSC_COMM_WORLD, NULL, "ISPH pressure Poisson equation", "SPH");
  PetscCall(
      PetscOptionsEList("-sph_ppe",
                        "PPE: assembled (MATAIJ solved by the ppe_ KSP; default: a Krylov solver with AMG "
                        "needs a few iterations where Jacobi needs hundreds), explicit (the paper's "
                        "Farahani iteration, eq. 7)",
                        "", ppe_names, 2, ppe_names[t], &t, NULL));
  PetscCall(PetscOptionsBool("-sph_ppe_reuse_pc",
                             "Assembled PPE: keep the preconditioner from one step to the next while the "
                             "particles keep their numbering (between two neighbour-list builds) and its "
                             "iterations stay low; a solve that fails with it is retried with a new one "
                             "(off by default: the front moves with it by as much as with the solver's "
                             "tolerance; bench/README.md)",
                             "", reuse_pc, &reuse_pc, NULL));
  PetscCall(PetscOptionsReal("-sph_ppe_reuse_growth",
                             "Assembled PPE: build a new preconditioner when the iterations exceed this "
                             "factor times (plus 2) its count when built",
                             "", reuse_growth, &reuse_growth, NULL));
  PetscCall(PetscOptionsInt("-sph_explicit_max_it", "Explicit PPE: most sweeps per step", "", max_it, &max_it,
                            NULL));
  PetscCall(PetscOptionsReal("-sph_explicit_rtol", "Explicit PPE: relative residual that ends the sweeps", "",
                             rtol, &rtol, NULL));
  PetscCall(PetscOptionsReal("-sph_explicit_omega",
                             "Explicit PPE: relaxation of each sweep (1 = eq. 7 as given)", "", omega, &omega,
                             NULL));
  PetscCall(PetscOptionsBool("-sph_explicit_monitor", "Explicit PPE: print the residual of every sweep", "",
                             monitor, &monitor, NULL));
  PetscOptionsEnd();
  type = (Type)t;
  DcCheckInput(max_it >= 1, "option -sph_explicit_max_it: %d must be >= 1", (int)max_it);
  PetscCall(OptionRequirePositive("-sph_explicit_rtol", rtol));
  DcCheckInput(reuse_growth >= 1, "option -sph_ppe_reuse_growth: %.6g must be >= 1", reuse_growth);
  DcCheckInput(omega > 0 && omega < 2, "option -sph_explicit_omega: %.6g must be in (0, 2)", omega);
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Ppe::SetUp(const Particles &P, const PpeSystem &s) {
  PetscFunctionBeginUser;
  PetscCall(LogEvent("PPESolve", &ev_solve_));
  if (type == Explicit) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(LogEvent("PPEAssemble", &ev_asm_));
  PetscCall(SolverCheckTypes("ppe_"));
  PetscCall(PpeKspCreate(P.comm, &ksp_));
  PetscCall(Assemble(P, s));
  PetscCall(KSPSetOperators(ksp_, A_, A_));
  PetscCall(SolverSetUp(ksp_, false));
  // The first real solve starts from a new KSP: set up on this placeholder system (the identity), GAMG kept
  // choices from it that cost 4x the iterations on every later matrix (44 CG iterations a step in the lock
  // exchange at dx = 1 cm against 10).
  ksp_rows_ = -1;
  PetscFunctionReturn(PETSC_SUCCESS);
}

namespace {
// The CSR arrays a matrix is made on (MatCreateSeqAIJWithArrays / MatCreateMPIAIJWithSplitArrays use them in
// place): they live as long as the matrix, which a kept preconditioner's checkpoint may hold past the next
// step. Rows are added in order, each with its entries sorted by global column; this rank's rows are r0 ..
// r0 + n.
struct CsrArrays {
  PetscInt r0 = 0, n = 0;
  std::vector<PetscInt> di{0}, dj, oi{0}, oj; // the diagonal block (local columns), the rest (global columns)
  std::vector<PetscScalar> da, oa;
  // A column twice in a row (a periodic image of a neighbour) keeps the later value, as INSERT_VALUES does.
  template <class Entries> void AddRow(const Entries &entries) {
    PetscInt last = -1;
    for (const auto &[c, val] : entries) {
      const bool own = c >= r0 && c < r0 + n;
      auto &j = own ? dj : oj;
      auto &v = own ? da : oa;
      const PetscInt start = own ? di.back() : oi.back();
      if (c == last && (PetscInt)j.size() > start)
        v.back() = val;
      else
        j.push_back(own ? c - r0 : c), v.push_back(val);
      last = c;
    }
    di.push_back((PetscInt)dj.size()), oi.push_back((PetscInt)oj.size());
  }
};

PetscErrorCode DestroyCsr(void *p) {
  delete static_cast<CsrArrays *>(p);
  return PETSC_SUCCESS;
}

// The matrix on csr's arrays (*A destroyed first), which it takes: they are freed with the matrix.
PetscErrorCode MatFromCsr(MPI_Comm comm, CsrArrays *csr, Mat *A) {
  PetscFunctionBeginUser;
  PetscCall(MatDestroy(A));
  PetscMPIInt size;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  // Empty arrays still need an address.
  for (auto *v : {&csr->dj, &csr->oj}) v->reserve(1);
  for (auto *v : {&csr->da, &csr->oa}) v->reserve(1);
  const PetscInt n = csr->n;
  if (size == 1)
    PetscCall(MatCreateSeqAIJWithArrays(comm, n, n, csr->di.data(), csr->dj.data(), csr->da.data(), A));
  else
    PetscCall(MatCreateMPIAIJWithSplitArrays(comm, n, n, PETSC_DETERMINE, PETSC_DETERMINE, csr->di.data(),
                                             csr->dj.data(), csr->da.data(), csr->oi.data(), csr->oj.data(),
                                             csr->oa.data(), A));
  PetscContainer keep;
  PetscCall(PetscContainerCreate(comm, &keep));
  PetscCall(PetscContainerSetPointer(keep, csr));
  PetscCall(PetscContainerSetUserDestroy(keep, DestroyCsr));
  PetscCall(PetscObjectCompose((PetscObject)*A, "dcflow_csr", (PetscObject)keep));
  PetscCall(PetscContainerDestroy(&keep));
  PetscFunctionReturn(PETSC_SUCCESS);
}
} // namespace

// A new matrix per step: the pattern is the pairs inside the support at the intermediate positions, so the
// operator depends on the particles only (not on when the neighbour lists were built). Its rows are built
// here in CSR, each sorted by column, and handed to PETSc as they are: inserted entry by entry (MatSetValues)
// they cost a tenth of the step. (Each row's order taken from the neighbour search instead, sorted at every
// list build, cost more: the lists are rebuilt nearly every step while the flow is fast.)
PetscErrorCode Ppe::Assemble(const Particles &P, const PpeSystem &s) {
  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(ev_asm_, 0, 0, 0, 0));
  const PetscInt n = P.n_own;
  auto *csr = new CsrArrays;
  csr->r0 = P.row_offset, csr->n = n;
  csr->dj.reserve(s.col.size() + n), csr->da.reserve(s.col.size() + n);
  std::vector<std::pair<PetscInt, PetscScalar>> entries;
  for (PetscInt a = 0; a < n; ++a) {
    entries.assign(1, {P.row[a], s.diag[a]});
    for (PetscInt k = s.offset[a]; k < s.offset[a + 1]; ++k)
      entries.emplace_back(P.row[s.col[k]], -s.coef[k]);
    std::sort(entries.begin(), entries.end(), [](const auto &l, const auto &r) { return l.first < r.first; });
    csr->AddRow(entries);
  }
  PetscCall(MatFromCsr(P.comm, csr, &A_));
  if (s.singular) {
    // The constants on the unknowns (the wall particles out of reach keep their identity rows).
    MatNullSpace ns;
    Vec z;
    PetscCall(MatCreateVecs(A_, &z, NULL));
    PetscScalar *zz;
    PetscCall(VecGetArray(z, &zz));
    for (PetscInt a = 0; a < n; ++a) zz[a] = s.dirichlet[a] == RowSolved ? 1.0 : 0.0;
    PetscCall(VecRestoreArray(z, &zz));
    PetscCall(VecNormalize(z, NULL));
    PetscCall(MatNullSpaceCreate(P.comm, PETSC_FALSE, 1, &z, &ns));
    PetscCall(VecDestroy(&z));
    PetscCall(MatSetNullSpace(A_, ns));
    PetscCall(MatNullSpaceDestroy(&ns));
  }
  PetscCall(VecDestroy(&b_));
  PetscCall(VecDestroy(&x_));
  PetscCall(VecDestroy(&w_));
  PetscCall(MatCreateVecs(A_, &x_, &b_));
  PetscCall(VecDuplicate(b_, &w_));
  PetscCall(PetscLogEventEnd(ev_asm_, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Ppe::Solve(const Particles &P, const PpeSystem &s, std::vector<double> &p, PetscInt *its,
                          double *residual, bool *ok, std::string *what) {
  PetscFunctionBeginUser;
  *ok = true;
  if (type == Explicit) {
    PetscCall(SolveExplicit(P, s, p, its, residual));
    if (*residual > rtol) {
      capped_residual = std::max(capped_residual, *residual);
      ++capped;
      if (!capped_warned) {
        capped_warned = true;
        PetscCall(PetscPrintf(P.comm,
                              "dcflow: warning: the explicit PPE stopped at -sph_explicit_max_it %d with "
                              "||r||/||b|| %.3g above -sph_explicit_rtol %.3g (all such steps are counted in "
                              "summary.json: sph_explicit_capped_steps)\n",
                              (int)max_it, *residual, rtol));
      }
    }
    if (!std::isfinite(*residual)) {
      *ok = false;
      *what =
          "explicit pressure iteration (-sph_ppe explicit) produced NaN; try -sph_explicit_omega 0.7 or a "
          "smaller time step";
    }
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscCall(Assemble(P, s));
  // The right-hand side, and the initial guess: the last pressure (the Dirichlet rows' given values).
  auto guess = [&]() -> PetscErrorCode {
    PetscScalar *x;
    PetscFunctionBeginUser;
    PetscCall(VecGetArray(x_, &x));
    for (PetscInt a = 0; a < P.n_own; ++a) x[a] = s.dirichlet[a] ? s.fixed[a] : p[a];
    PetscCall(VecRestoreArray(x_, &x));
    PetscFunctionReturn(PETSC_SUCCESS);
  };
  PetscScalar *b;
  PetscCall(VecGetArray(b_, &b));
  for (PetscInt a = 0; a < P.n_own; ++a) b[a] = s.rhs[a];
  PetscCall(VecRestoreArray(b_, &b));
  PetscCall(guess());
  if (s.singular) {
    MatNullSpace ns;
    PetscCall(MatGetNullSpace(A_, &ns));
    PetscCall(MatNullSpaceRemove(ns, b_));
  }
  PetscCall(SolveCheckFinite("pressure solve (ppe_)", A_, b_, x_, w_, what));
  if (!what->empty()) {
    *ok = false;
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  KSPConvergedReason reason;
  PetscCall(PetscLogEventBegin(ev_solve_, 0, 0, 0, 0));
  // A migration changes the local sizes, which a set-up KSP and its inner solvers (GAMG's smoothers) refuse:
  // on every rank as soon as on any, a new KSP from the same options (a KSPReset on the ranks whose size
  // changed left GAMG's levels with the old sizes: "Cannot change local size of Amat after use").
  PetscInt changed = P.n_own != ksp_rows_ ? 1 : 0, any;
  PetscCallMPI(MPI_Allreduce(&changed, &any, 1, MPIU_INT, MPI_MAX, P.comm));
  if (any) {
    PetscCall(KSPDestroy(&ksp_));
    PetscCall(PpeKspCreate(P.comm, &ksp_));
  }
  ksp_rows_ = P.n_own;
  // A migration renumbers the rows: a preconditioner from before it would precondition another matrix.
  if (any || P.migrations != pc_migrations_) rebuild_next_ = true;
  for (int attempt = 0;; ++attempt) {
    const bool reuse = reuse_pc && have_pc_ && !rebuild_next_ && attempt == 0;
    if (attempt > 0) PetscCall(guess());
    PetscCall(KSPSetOperators(ksp_, A_, A_));
    PetscCall(KSPSetReusePreconditioner(ksp_, reuse ? PETSC_TRUE : PETSC_FALSE));
    PetscCall(SolveCatching("pressure solve (ppe_)", ksp_, b_, x_, what));
    if (!what->empty()) {
      PetscCall(PetscLogEventEnd(ev_solve_, 0, 0, 0, 0));
      *ok = false;
      PetscFunctionReturn(PETSC_SUCCESS);
    }
    PetscCall(KSPGetIterationNumber(ksp_, its));
    PetscCall(KSPGetConvergedReason(ksp_, &reason));
    rebuilt = !reuse;
    if (!reuse) {
      have_pc_ = true, rebuild_next_ = false, base_its_ = *its, pc_migrations_ = P.migrations, ++pc_builds;
      PetscCall(MatDestroy(&Apc_));
      if (reuse_pc) { // kept for a checkpoint
        PetscCall(PetscObjectReference((PetscObject)A_));
        Apc_ = A_;
      }
    } else if (*its > reuse_growth * base_its_ + 2)
      rebuild_next_ = true;
    if (reason >= 0 || !reuse) break;
  }
  PetscCall(PetscLogEventEnd(ev_solve_, 0, 0, 0, 0));
  PetscReal rnorm;
  PetscCall(KSPGetResidualNorm(ksp_, &rnorm));
  PetscReal bnorm;
  PetscCall(VecNorm(b_, NORM_2, &bnorm));
  *residual = bnorm > 0 ? rnorm / bnorm : rnorm;
  if (reason < 0) {
    char msg[256];
    PetscCall(
        PetscSNPrintf(msg, sizeof msg,
                      "pressure solve (ppe_) diverged: %s after %d iterations; try -ppe_pc_type hypre, a "
                      "larger -ppe_ksp_max_it or a smaller time step",
                      KSPConvergedReasons[reason], (int)*its));
    *ok = false, *what = msg;
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  const PetscScalar *xr;
  PetscCall(VecGetArrayRead(x_, &xr));
  for (PetscInt a = 0; a < P.n_own; ++a) p[a] = xr[a];
  PetscCall(VecRestoreArrayRead(x_, &xr));
  PetscCall(P.Refresh(p));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Ppe::Checkpoint(PetscViewer h5) const {
  PetscFunctionBeginUser;
  const PetscInt kept = type == Assembled && reuse_pc && have_pc_ && !rebuild_next_ && Apc_ ? 1 : 0;
  PetscCall(PetscViewerHDF5WriteAttribute(h5, "/", "sph_ppe_pc_kept", PETSC_INT, &kept));
  PetscCall(PetscViewerHDF5WriteAttribute(h5, "/", "sph_ppe_pc_builds", PETSC_INT, &pc_builds));
  if (!kept) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(PetscViewerHDF5WriteAttribute(h5, "/", "sph_ppe_pc_base_its", PETSC_INT, &base_its_));
  // Its rows in CSR with global column numbers (the rows' numbering is the particles', which the restart on
  // the same rank count takes back as it was).
  MPI_Comm comm;
  PetscCall(PetscObjectGetComm((PetscObject)Apc_, &comm));
  PetscInt r0, r1;
  PetscCall(MatGetOwnershipRange(Apc_, &r0, &r1));
  std::vector<double> len, cols, vals;
  for (PetscInt r = r0; r < r1; ++r) {
    PetscInt nc;
    const PetscInt *c;
    const PetscScalar *v;
    PetscCall(MatGetRow(Apc_, r, &nc, &c, &v));
    len.push_back((double)nc);
    for (PetscInt k = 0; k < nc; ++k) cols.push_back((double)c[k]), vals.push_back(v[k]);
    PetscCall(MatRestoreRow(Apc_, r, &nc, &c, &v));
  }
  const double nnz = (double)cols.size();
  PetscCall(PetscViewerHDF5PushGroup(h5, "/sph_ppe"));
  PetscCall(WriteArray(h5, comm, "rowlen", 1, (PetscInt)len.size(), len.data()));
  PetscCall(WriteArray(h5, comm, "cols", 1, (PetscInt)cols.size(), cols.data()));
  PetscCall(WriteArray(h5, comm, "vals", 1, (PetscInt)vals.size(), vals.data()));
  PetscCall(WriteArray(h5, comm, "rank_nnz", 1, 1, &nnz));
  PetscCall(PetscViewerHDF5PopGroup(h5));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Ppe::Restart(PetscViewer h5, const Particles &P) {
  PetscFunctionBeginUser;
  PetscBool has;
  PetscCall(PetscViewerHDF5HasAttribute(h5, "/", "sph_ppe_pc_kept", &has));
  PetscInt kept = 0;
  if (has) {
    PetscCall(PetscViewerHDF5ReadAttribute(h5, "/", "sph_ppe_pc_kept", PETSC_INT, NULL, &kept));
    PetscCall(PetscViewerHDF5ReadAttribute(h5, "/", "sph_ppe_pc_builds", PETSC_INT, NULL, &pc_builds));
  }
  if (!kept || type != Assembled || !reuse_pc) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(PetscViewerHDF5ReadAttribute(h5, "/", "sph_ppe_pc_base_its", PETSC_INT, NULL, &base_its_));
  // Each rank reads its own slice: its rows, then its entries (their count from rank_nnz).
  auto load = [&](const char *name, PetscInt n, std::vector<double> *out) -> PetscErrorCode {
    Vec w;
    PetscFunctionBeginUser;
    PetscCall(VecCreate(P.comm, &w));
    PetscCall(VecSetSizes(w, n, PETSC_DETERMINE));
    PetscCall(PetscObjectSetName((PetscObject)w, name));
    PetscCall(VecLoad(w, h5));
    const PetscScalar *a;
    PetscCall(VecGetArrayRead(w, &a));
    out->assign(a, a + n);
    PetscCall(VecRestoreArrayRead(w, &a));
    PetscCall(VecDestroy(&w));
    PetscFunctionReturn(PETSC_SUCCESS);
  };
  std::vector<double> nnz, len, cols, vals;
  PetscCall(PetscViewerHDF5PushGroup(h5, "/sph_ppe"));
  PetscCall(load("rank_nnz", 1, &nnz));
  PetscCall(load("rowlen", P.n_own, &len));
  PetscCall(load("cols", (PetscInt)nnz[0], &cols));
  PetscCall(load("vals", (PetscInt)nnz[0], &vals));
  PetscCall(PetscViewerHDF5PopGroup(h5));
  // The rows as MatGetRow gave them, in column order.
  const PetscInt n = P.n_own;
  auto *csr = new CsrArrays;
  csr->r0 = P.row_offset, csr->n = n;
  std::vector<std::pair<PetscInt, PetscScalar>> entries;
  for (PetscInt a = 0, k = 0; a < n; ++a) {
    entries.clear();
    for (PetscInt e = 0; e < (PetscInt)len[a]; ++e, ++k) entries.emplace_back((PetscInt)cols[k], vals[k]);
    csr->AddRow(entries);
  }
  PetscCall(MatFromCsr(P.comm, csr, &Apc_));
  PetscCall(KSPDestroy(&ksp_));
  PetscCall(PpeKspCreate(P.comm, &ksp_));
  PetscCall(KSPSetOperators(ksp_, Apc_, Apc_));
  PetscCall(KSPSetUp(ksp_));
  ksp_rows_ = n, have_pc_ = true, rebuild_next_ = false, pc_migrations_ = P.migrations;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Ppe::SolveExplicit(const Particles &P, const PpeSystem &s, std::vector<double> &p,
                                  PetscInt *its, double *residual) {
  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(ev_solve_, 0, 0, 0, 0));
  const PetscInt n = P.n_own;
  // A consistent right-hand side for a closed box (the constants are the null space).
  std::vector<double> rhs(s.rhs.begin(), s.rhs.begin() + n);
  if (s.singular) PetscCall(RemoveSolvedMean(P.comm, s, n, rhs.data()));
  // ||b|| over the solved rows only: a Dirichlet row's right-hand side is diag * p_fixed (walls, the free
  // surface), which the residual never includes. Counted in, it made ||r||/||b|| small while the interior was
  // far from converged (2-15 sweeps a step to "1e-4" in the lock exchange, whose front then lagged the
  // assembled PPE's by up to 18 %).
  double bl = 0, bn;
  for (PetscInt a = 0; a < n; ++a)
    if (!s.dirichlet[a]) bl += rhs[a] * rhs[a];
  PetscCallMPI(MPI_Allreduce(&bl, &bn, 1, MPI_DOUBLE, MPI_SUM, P.comm));
  bn = std::sqrt(bn);
  for (PetscInt a = 0; a < n; ++a)
    if (s.dirichlet[a]) p[a] = s.fixed[a];
  PetscCall(P.Refresh(p));
  std::vector<double> pn(n);
  *its = 0;
  for (;;) {
    // Residual of the current iterate and the Jacobi update in one pass.
    double rl = 0, r;
    for (PetscInt a = 0; a < n; ++a) {
      if (s.dirichlet[a]) {
        pn[a] = s.fixed[a];
        continue;
      }
      double off = 0;
      for (PetscInt k = s.offset[a]; k < s.offset[a + 1]; ++k) off += s.coef[k] * p[s.col[k]];
      const double res = rhs[a] + off - s.diag[a] * p[a];
      rl += res * res;
      pn[a] = s.diag[a] > 0 ? p[a] + omega * res / s.diag[a] : 0.0;
    }
    PetscCallMPI(MPI_Allreduce(&rl, &r, 1, MPI_DOUBLE, MPI_SUM, P.comm));
    r = std::sqrt(r);
    *residual = bn > 0 ? r / bn : r;
    if (monitor)
      PetscCall(PetscPrintf(P.comm, "  %3d SPH explicit PPE residual norm %.12e ||r||/||b|| %.12e\n",
                            (int)*its, r, *residual));
    if (*residual <= rtol || *its >= max_it || !std::isfinite(*residual)) break;
    for (PetscInt a = 0; a < n; ++a) p[a] = pn[a];
    PetscCall(P.Refresh(p));
    ++*its;
  }
  PetscCall(PetscLogEventEnd(ev_solve_, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace dcflow::sph
