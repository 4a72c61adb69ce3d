#include "les/projection.hpp"
#include "common/finite.hpp"
#include "common/log.hpp"
#include "common/options.hpp"
#include "les/momentum.hpp"
#include "les/ppe_multigrid.hpp"
#include <cstring>
#include <string>

namespace dcflow {

PetscErrorCode Projection::SetFromOptions() {
  PetscFunctionBeginUser;
  PetscCall(OptionCheckReal("-les_ppe_reuse_growth"));
  PetscOptionsBegin(PETSC_COMM_WORLD, NULL, "VOF-LES pressure solve", "LES");
  PetscCall(PetscOptionsBool("-les_ppe_reuse_pc",
                             "Reuse the PPE preconditioner across steps while its iteration "
                             "count stays low",
                             "", reuse_, &reuse_, NULL));
  PetscCall(PetscOptionsReal("-les_ppe_reuse_growth",
                             "Rebuild the reused preconditioner when the iterations exceed "
                             "this factor times (plus 2) its count when built",
                             "", growth_, &growth_, NULL));
  PetscOptionsEnd();
  DcCheckInput(growth_ >= 1, "option -les_ppe_reuse_growth: %.6g must be >= 1", (double)growth_);
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Projection::SetUp(const LesGrid &g, Vec RHOl) {
  PetscFunctionBeginUser;
  PetscCall(SolverCheckTypes("ppe_"));
  PetscCall(LogEvent("PPEAssemble", &ev_asm_));
  PetscCall(LogEvent("PPESolve", &ev_solve_));
  // hypre's structured multigrid (-ppe_pc_type pfmg | smg) takes the operator as a hypre struct matrix, which
  // PETSc 3.18 builds from a 3D DMDA without periodic sides only.
  char pc[64] = "";
  PetscBool pc_set;
  PetscCall(PetscOptionsGetString(NULL, "ppe_", "-pc_type", pc, sizeof pc, &pc_set));
  struct_ = pc_set && (!std::strcmp(pc, PCPFMG) || !std::strcmp(pc, PCSMG));
  if (struct_) {
    DcCheckInput(g.dim == 3,
                 "option -ppe_pc_type %s: hypre's structured multigrid takes a 3D grid in PETSc 3.18 (in 2D: "
                 "-ppe_pc_type hypre, gamg or mg)",
                 pc);
    DcCheckInput(!g.periodic[0] && !g.periodic[1] && !g.periodic[2],
                 "option -ppe_pc_type %s: PETSc 3.18's hypre struct matrix has no periodic sides (use "
                 "-ppe_pc_type hypre or gamg)",
                 pc);
  }
  // The struct type for this matrix only: the pressure DMDA keeps its own type for any other matrix of it.
  MatType dm_type;
  PetscCall(DMGetMatType(g.dap, &dm_type));
  const std::string keep = dm_type;
  if (struct_) PetscCall(DMSetMatType(g.dap, MATHYPRESTRUCT));
  PetscCall(DMCreateMatrix(g.dap, &A_));
  if (struct_) PetscCall(DMSetMatType(g.dap, keep.c_str()));
  PetscCall(DMCreateLocalVector(g.da, &rho_pc_));
  PetscCall(DMCreateGlobalVector(g.dap, &b_));
  PetscCall(VecDuplicate(b_, &x_));
  // BoomerAMG's smoother here: Chebyshev (hypre relax type 16), a code default the user's
  // -ppe_pc_hypre_boomeramg_relax_type_* options override. On the 1500 x 300 lock exchange it needs the
  // same 5.1 iterations per step on 1 and 2 ranks, where hypre's default hybrid symmetric Gauss-Seidel /
  // Jacobi (Jacobi across the rank boundary) needs 5.1 and 5.5, and it is faster on both: 232.8 / 128.5
  // against 279.8 / 159.0 ms per step in the same window (bench/results/les_bench_1500_cheby.md,
  // les_bench_1500_sor.md).
  PetscCall(PpeKspCreate(PETSC_COMM_WORLD, &ksp_, "-ppe_pc_hypre_boomeramg_relax_type_all Chebyshev"));
  // A convective outflow prescribes the outlet velocity with zero net flux, so the pressure stays pure
  // Neumann.
  const bool closed = g.bc[Top] != Bc::Open;
  // Set the solver up once on the initial operator, so that options read only at set-up (sub-solvers,
  // -pc_hypre_*) are read now, before the driver checks for unused options. (Not on the identity: GAMG would
  // build its aggregates from a graph without edges.)
  PetscCall(g.dim == 3 ? Assemble3(g, RHOl) : Assemble(g, RHOl));
  PetscCall(KSPSetOperators(ksp_, A_, A_));
  bool grid;
  PetscCall(PpeMultigridSetUp(ksp_, g.dap, &grid));
  PetscCall(SolverSetUp(ksp_, grid));
  if (closed) {
    PetscCall(MatNullSpaceCreate(PETSC_COMM_WORLD, PETSC_TRUE, 0, NULL, &ns_));
    PetscCall(MatSetNullSpace(A_, ns_));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Projection::Destroy() {
  PetscFunctionBeginUser;
  PetscCall(KSPDestroy(&ksp_));
  PetscCall(MatDestroy(&A_));
  PetscCall(VecDestroy(&b_));
  PetscCall(VecDestroy(&x_));
  PetscCall(VecDestroy(&rho_pc_));
  PetscCall(MatNullSpaceDestroy(&ns_));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Projection::Assemble(const LesGrid &g, Vec RHOl) {
  PetscScalar **rho;
  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(ev_asm_, 0, 0, 0, 0));
  PetscCall(MatZeroEntries(A_));
  PetscCall(DMDAVecGetArrayRead(g.da, RHOl, &rho));
  const double ax = 1 / (g.dx * g.dx), ay = 1 / (g.dy * g.dy);
  const bool px = g.periodic[0], py = g.periodic[1];
  for (PetscInt j = g.ys; j < g.ys + g.ym; ++j)
    for (PetscInt i = g.xs; i < g.xs + g.xm; ++i) {
      MatStencil row = {0, j, i, 0}, col[5];
      PetscScalar val[5];
      PetscInt n = 0;
      double diag = 0;
      auto link = [&](PetscInt ii, PetscInt jj, double w) {
        col[n] = {0, jj, ii, 0};
        val[n++] = -w;
        diag += w;
      };
      // A wall side has no neighbour (zero normal gradient); a periodic one wraps (the stencil's -1 and nx
      // are the periodic DMDA's ghosts).
      if (i > 0 || px) link(i - 1, j, ax * 2 / (rho[j][i] + rho[j][i - 1]));
      if (i < g.nx - 1 || px) link(i + 1, j, ax * 2 / (rho[j][i] + rho[j][i + 1]));
      if (j > 0 || py) link(i, j - 1, ay * 2 / (rho[j][i] + rho[j - 1][i]));
      if (j < g.ny - 1 || py) link(i, j + 1, ay * 2 / (rho[j][i] + rho[j + 1][i]));
      col[n] = row;
      val[n++] = diag;
      PetscCall(MatSetValuesStencil(A_, 1, &row, n, col, val, INSERT_VALUES));
    }
  PetscCall(DMDAVecRestoreArrayRead(g.da, RHOl, &rho));
  PetscCall(MatAssemblyBegin(A_, MAT_FINAL_ASSEMBLY));
  PetscCall(MatAssemblyEnd(A_, MAT_FINAL_ASSEMBLY));
  PetscCall(PetscLogEventEnd(ev_asm_, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Projection::Project(const LesGrid &g, Vec RHOl, PetscReal coef, Vec Us, Vec Vs, Vec Ws,
                                   Vec Usl, Vec Vsl, Vec Wsl, Vec P, Vec Pl, PetscInt *its, bool *ok,
                                   std::string *what) {
  PetscScalar **u, **v, **b, **p, **rho, **us, **vs;
  KSPConvergedReason reason;
  PetscFunctionBeginUser;
  const bool three = g.dim == 3;
  if (three) {
    PetscCall(Assemble3(g, RHOl));
    PetscCall(g.FillVelocityGhosts3(Us, Vs, Ws, Usl, Vsl, Wsl));
    PetscCall(Rhs3(g, coef, Usl, Vsl, Wsl));
  } else {
    PetscCall(Assemble(g, RHOl));
    PetscCall(g.FillVelocityGhosts(Us, Vs, Usl, Vsl));
    PetscCall(DMDAVecGetArrayRead(g.da, Usl, &u));
    PetscCall(DMDAVecGetArrayRead(g.da, Vsl, &v));
    PetscCall(DMDAVecGetArray(g.dap, b_, &b));
    for (PetscInt j = g.ys; j < g.ys + g.ym; ++j)
      for (PetscInt i = g.xs; i < g.xs + g.xm; ++i)
        b[j][i] = -coef * ((u[j][i + 1] - u[j][i]) / g.dx + (v[j + 1][i] - v[j][i]) / g.dy);
    PetscCall(DMDAVecRestoreArray(g.dap, b_, &b));
    PetscCall(DMDAVecRestoreArrayRead(g.da, Vsl, &v));
    PetscCall(DMDAVecRestoreArrayRead(g.da, Usl, &u));
  }
  if (ns_) PetscCall(MatNullSpaceRemove(ns_, b_));
  PetscCall(SolveCheckFinite("pressure solve (ppe_)", A_, b_, P, x_, what));
  if (!what->empty()) {
    *ok = false;
    PetscFunctionReturn(PETSC_SUCCESS);
  }

  // Preconditioner reuse: keep the one built for an earlier density field while the iteration count stays
  // within -les_ppe_reuse_growth of its count when built; rebuild when it grows past that, and retry a failed
  // solve once with a fresh one (the notes' 8 -> 353 iterations after the interface moved a few cells).
  for (int attempt = 0;; ++attempt) {
    const bool reuse = reuse_ && have_pc_ && !rebuild_next_ && attempt == 0;
    PetscCall(PetscLogEventBegin(ev_solve_, 0, 0, 0, 0));
    PetscCall(VecCopy(P, x_)); // same parallel layout (same ownership ranges, dof 1)
    PetscCall(KSPSetOperators(ksp_, A_, A_));
    PetscCall(KSPSetReusePreconditioner(ksp_, reuse ? PETSC_TRUE : PETSC_FALSE));
    PetscCall(SolveCatching("pressure solve (ppe_)", ksp_, b_, x_, what));
    PetscCall(PetscLogEventEnd(ev_solve_, 0, 0, 0, 0));
    if (!what->empty()) { // an error, not a convergence failure: a fresh preconditioner would not help
      *ok = false;
      PetscFunctionReturn(PETSC_SUCCESS);
    }
    PetscCall(KSPGetIterationNumber(ksp_, its));
    PetscCall(KSPGetConvergedReason(ksp_, &reason));
    rebuilt_ = !reuse;
    if (!reuse) {
      have_pc_ = true, base_its_ = *its, rebuild_next_ = false, ++rebuilds_;
      PetscCall(VecCopy(RHOl, rho_pc_));
    } else if (*its > growth_ * base_its_ + 2)
      rebuild_next_ = true;
    if (reason >= 0 || !reuse) break;
  }
  if (reason < 0) {
    char msg[256];
    PetscCall(PetscSNPrintf(msg, sizeof msg,
                            "pressure solve (ppe_) diverged: %s after %d iterations; try "
                            "-ppe_pc_type hypre, a larger -ppe_ksp_max_it or a smaller time step",
                            KSPConvergedReasons[reason], (int)*its));
    *ok = false, *what = msg;
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscCall(VecCopy(x_, P));
  PetscCall(g.FillScalarGhosts(P, Pl));
  if (three) {
    PetscCall(Correct3(g, RHOl, coef, Us, Vs, Ws, Pl));
    *ok = true;
    PetscFunctionReturn(PETSC_SUCCESS);
  }

  // Correct the interior faces (on a periodic side, the low boundary face too: it is interior).
  PetscCall(DMDAVecGetArrayRead(g.da, Pl, &p));
  PetscCall(DMDAVecGetArrayRead(g.da, RHOl, &rho));
  PetscCall(DMDAVecGetArray(g.da, Us, &us));
  PetscCall(DMDAVecGetArray(g.da, Vs, &vs));
  const double k = 1 / coef;
  for (PetscInt j = g.ys; j < g.ys + g.ym; ++j)
    for (PetscInt i = g.xs; i < g.xs + g.xm; ++i) {
      if (i > 0 || g.periodic[0])
        us[j][i] -= k * 2 / (rho[j][i] + rho[j][i - 1]) * (p[j][i] - p[j][i - 1]) / g.dx;
      if (j > 0 || g.periodic[1])
        vs[j][i] -= k * 2 / (rho[j][i] + rho[j - 1][i]) * (p[j][i] - p[j - 1][i]) / g.dy;
    }
  PetscCall(DMDAVecRestoreArray(g.da, Vs, &vs));
  PetscCall(DMDAVecRestoreArray(g.da, Us, &us));
  PetscCall(DMDAVecRestoreArrayRead(g.da, RHOl, &rho));
  PetscCall(DMDAVecRestoreArrayRead(g.da, Pl, &p));
  *ok = true;
  PetscFunctionReturn(PETSC_SUCCESS);
}

// 3D: the 2D code's stencils with the z neighbours added (the same face densities, Neumann walls, wrapped
// periodic sides).
PetscErrorCode Projection::Assemble3(const LesGrid &g, Vec RHOl) {
  PetscScalar ***rho;
  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(ev_asm_, 0, 0, 0, 0));
  PetscCall(MatZeroEntries(A_));
  PetscCall(DMDAVecGetArrayRead(g.da, RHOl, &rho));
  const double a[3] = {1 / (g.dx * g.dx), 1 / (g.dy * g.dy), 1 / (g.dz * g.dz)};
  const PetscInt n[3] = {g.nx, g.ny, g.nz};
  for (PetscInt k = g.zs; k < g.zs + g.zm; ++k)
    for (PetscInt j = g.ys; j < g.ys + g.ym; ++j)
      for (PetscInt i = g.xs; i < g.xs + g.xm; ++i) {
        MatStencil row = {k, j, i, 0}, col[7];
        PetscScalar val[7];
        PetscInt m = 0;
        double diag = 0;
        for (int d = 0; d < 3; ++d)
          for (int sgn : {-1, 1}) {
            PetscInt t[3] = {i, j, k};
            t[d] += sgn;
            if (!g.periodic[d] && (t[d] < 0 || t[d] >= n[d])) continue; // a wall: zero normal gradient
            const double w = a[d] * 2 / (rho[k][j][i] + rho[t[2]][t[1]][t[0]]);
            col[m] = {t[2], t[1], t[0], 0}, val[m++] = -w, diag += w;
          }
        col[m] = row, val[m++] = diag;
        // Added, not inserted: a periodic direction of one or two cells names the same column twice (its
        // neighbours either side are one cell, or the cell itself), and each must count. A hypre struct
        // matrix is inserted: PETSc 3.18's MatZeroEntries on it clears only the ghost layer (it asks hypre to
        // clear outside the box), so each assembly added would add to the last (twice the operator on the
        // second step); it has no periodic side, so no column comes twice.
        PetscCall(MatSetValuesStencil(A_, 1, &row, m, col, val, struct_ ? INSERT_VALUES : ADD_VALUES));
      }
  PetscCall(DMDAVecRestoreArrayRead(g.da, RHOl, &rho));
  PetscCall(MatAssemblyBegin(A_, MAT_FINAL_ASSEMBLY));
  PetscCall(MatAssemblyEnd(A_, MAT_FINAL_ASSEMBLY));
  PetscCall(PetscLogEventEnd(ev_asm_, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Projection::Rhs3(const LesGrid &g, PetscReal coef, Vec Usl, Vec Vsl, Vec Wsl) {
  const PetscScalar ***u, ***v, ***w;
  PetscScalar ***b;
  PetscFunctionBeginUser;
  PetscCall(DMDAVecGetArrayRead(g.da, Usl, &u));
  PetscCall(DMDAVecGetArrayRead(g.da, Vsl, &v));
  PetscCall(DMDAVecGetArrayRead(g.da, Wsl, &w));
  PetscCall(DMDAVecGetArray(g.dap, b_, &b));
  for (PetscInt k = g.zs; k < g.zs + g.zm; ++k)
    for (PetscInt j = g.ys; j < g.ys + g.ym; ++j)
      for (PetscInt i = g.xs; i < g.xs + g.xm; ++i)
        b[k][j][i] = -coef * ((u[k][j][i + 1] - u[k][j][i]) / g.dx + (v[k][j + 1][i] - v[k][j][i]) / g.dy +
                              (w[k + 1][j][i] - w[k][j][i]) / g.dz);
  PetscCall(DMDAVecRestoreArray(g.dap, b_, &b));
  PetscCall(DMDAVecRestoreArrayRead(g.da, Wsl, &w));
  PetscCall(DMDAVecRestoreArrayRead(g.da, Vsl, &v));
  PetscCall(DMDAVecRestoreArrayRead(g.da, Usl, &u));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Projection::Correct3(const LesGrid &g, Vec RHOl, PetscReal coef, Vec Us, Vec Vs, Vec Ws,
                                    Vec Pl) {
  const PetscScalar ***p, ***rho;
  PetscScalar ***c[3];
  Vec X[3] = {Us, Vs, Ws};
  PetscFunctionBeginUser;
  PetscCall(DMDAVecGetArrayRead(g.da, Pl, &p));
  PetscCall(DMDAVecGetArrayRead(g.da, RHOl, &rho));
  for (int d = 0; d < 3; ++d) PetscCall(DMDAVecGetArray(g.da, X[d], &c[d]));
  const double kk = 1 / coef, h[3] = {g.dx, g.dy, g.dz};
  for (PetscInt k = g.zs; k < g.zs + g.zm; ++k)
    for (PetscInt j = g.ys; j < g.ys + g.ym; ++j)
      for (PetscInt i = g.xs; i < g.xs + g.xm; ++i) {
        const PetscInt at[3] = {i, j, k};
        for (int d = 0; d < 3; ++d) {
          if (at[d] == 0 && !g.periodic[d]) continue; // the wall face keeps its zero normal velocity
          const PetscInt i1 = i - (d == 0), j1 = j - (d == 1), k1 = k - (d == 2);
          c[d][k][j][i] -= kk * 2 / (rho[k][j][i] + rho[k1][j1][i1]) * (p[k][j][i] - p[k1][j1][i1]) / h[d];
        }
      }
  for (int d = 0; d < 3; ++d) PetscCall(DMDAVecRestoreArray(g.da, X[d], &c[d]));
  PetscCall(DMDAVecRestoreArrayRead(g.da, RHOl, &rho));
  PetscCall(DMDAVecRestoreArrayRead(g.da, Pl, &p));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Projection::Checkpoint(const LesGrid &g, PetscViewer h5) {
  PetscBool have = have_pc_ ? PETSC_TRUE : PETSC_FALSE, next = rebuild_next_ ? PETSC_TRUE : PETSC_FALSE;
  PetscFunctionBeginUser;
  PetscCall(PetscViewerHDF5WriteAttribute(h5, "/", "les_ppe_have_pc", PETSC_BOOL, &have));
  PetscCall(PetscViewerHDF5WriteAttribute(h5, "/", "les_ppe_rebuild_next", PETSC_BOOL, &next));
  PetscCall(PetscViewerHDF5WriteAttribute(h5, "/", "les_ppe_base_its", PETSC_INT, &base_its_));
  PetscCall(PetscViewerHDF5WriteAttribute(h5, "/", "les_ppe_pc_builds", PETSC_INT, &rebuilds_));
  if (have_pc_) {
    Vec w;
    PetscCall(DMGetGlobalVector(g.da, &w));
    PetscCall(g.OwnedToGlobal(rho_pc_, w));
    PetscCall(PetscObjectSetName((PetscObject)w, "ppe_pc_rho"));
    PetscCall(VecView(w, h5));
    PetscCall(DMRestoreGlobalVector(g.da, &w));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Projection::Restart(const LesGrid &g, PetscViewer h5) {
  PetscBool have, next;
  PetscFunctionBeginUser;
  PetscCall(PetscViewerHDF5ReadAttribute(h5, "/", "les_ppe_have_pc", PETSC_BOOL, NULL, &have));
  PetscCall(PetscViewerHDF5ReadAttribute(h5, "/", "les_ppe_rebuild_next", PETSC_BOOL, NULL, &next));
  PetscCall(PetscViewerHDF5ReadAttribute(h5, "/", "les_ppe_base_its", PETSC_INT, NULL, &base_its_));
  PetscCall(PetscViewerHDF5ReadAttribute(h5, "/", "les_ppe_pc_builds", PETSC_INT, NULL, &rebuilds_));
  have_pc_ = have, rebuild_next_ = next;
  if (!have_pc_) PetscFunctionReturn(PETSC_SUCCESS);
  // The preconditioner of the unbroken run: built from the same matrix.
  Vec w;
  PetscCall(DMGetGlobalVector(g.da, &w));
  PetscCall(PetscObjectSetName((PetscObject)w, "ppe_pc_rho"));
  PetscCall(VecLoad(w, h5));
  PetscCall(DMGlobalToLocal(g.da, w, INSERT_VALUES, rho_pc_));
  PetscCall(DMRestoreGlobalVector(g.da, &w));
  PetscCall(g.dim == 3 ? Assemble3(g, rho_pc_) : Assemble(g, rho_pc_));
  PetscCall(KSPSetOperators(ksp_, A_, A_));
  PetscCall(KSPSetReusePreconditioner(ksp_, PETSC_FALSE));
  PetscCall(KSPSetUp(ksp_));
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace dcflow
