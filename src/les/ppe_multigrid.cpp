#include "les/ppe_multigrid.hpp"
#include "common/compat.hpp"
#include <vector>

namespace dcflow {

namespace {

// PETSc's global numbering of a 2D DMDA's cells: rank blocks in order, x fastest inside each block.
struct DaNumbering {
  PetscInt px = 0, py = 0;
  std::vector<PetscInt> x0, y0, nx, ny, start; // per rank column / row; start per rank

  PetscErrorCode Init(DM da) {
    const PetscInt *lx, *ly;
    PetscFunctionBeginUser;
    PetscCall(DMDAGetInfo(da, NULL, NULL, NULL, NULL, &px, &py, NULL, NULL, NULL, NULL, NULL, NULL, NULL));
    PetscCall(DMDAGetOwnershipRanges(da, &lx, &ly, NULL));
    nx.assign(lx, lx + px), ny.assign(ly, ly + py), x0.assign(px + 1, 0), y0.assign(py + 1, 0);
    for (PetscInt p = 0; p < px; ++p) x0[p + 1] = x0[p] + nx[p];
    for (PetscInt q = 0; q < py; ++q) y0[q + 1] = y0[q] + ny[q];
    start.assign(px * py + 1, 0);
    for (PetscInt r = 0; r < px * py; ++r) start[r + 1] = start[r] + nx[r % px] * ny[r / px];
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscInt Index(PetscInt i, PetscInt j) const {
    PetscInt p = 0, q = 0;
    while (i >= x0[p + 1]) ++p;
    while (j >= y0[q + 1]) ++q;
    return start[q * px + p] + (j - y0[q]) * nx[p] + (i - x0[p]);
  }
};

// The bilinear cell-centred prolongation from coarse (half the cells each way) to fine.
PetscErrorCode Prolongation(DM fine, DM coarse, Mat *P) {
  DaNumbering f, c;
  PetscInt xs, ys, xm, ym, mc, nc, mf, nf, cxm, cym;
  DMBoundaryType bx, by;
  PetscFunctionBeginUser;
  PetscCall(f.Init(fine));
  PetscCall(c.Init(coarse));
  PetscCall(DMDAGetInfo(fine, NULL, &mf, &nf, NULL, NULL, NULL, NULL, NULL, NULL, &bx, &by, NULL, NULL));
  PetscCall(DMDAGetInfo(coarse, NULL, &mc, &nc, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL, NULL));
  PetscCheck(mf == 2 * mc && nf == 2 * nc, PETSC_COMM_WORLD, PETSC_ERR_PLIB,
             "coarse grid %d x %d is not half of %d x %d", (int)mc, (int)nc, (int)mf, (int)nf);
  PetscCall(DMDAGetCorners(fine, &xs, &ys, NULL, &xm, &ym, NULL));
  PetscCall(DMDAGetCorners(coarse, NULL, NULL, NULL, &cxm, &cym, NULL));
  PetscCall(MatCreate(PetscObjectComm((PetscObject)fine), P));
  PetscCall(MatSetSizes(*P, xm * ym, cxm * cym, PETSC_DETERMINE, PETSC_DETERMINE));
  PetscCall(MatSetType(*P, MATAIJ));
  // At most 4 coarse cells a row, on this rank or a neighbour's.
  PetscCall(MatSeqAIJSetPreallocation(*P, 4, NULL));
  PetscCall(MatMPIAIJSetPreallocation(*P, 4, NULL, 4, NULL));
  for (PetscInt j = ys; j < ys + ym; ++j)
    for (PetscInt i = xs; i < xs + xm; ++i) {
      const PetscInt I = i / 2, J = j / 2;
      // The coarse neighbour on the fine cell's side of the parent's centre; at a wall, the parent itself;
      // across a periodic side, the cell on the other side.
      PetscInt I2 = i % 2 ? I + 1 : I - 1, J2 = j % 2 ? J + 1 : J - 1;
      if (I2 < 0 || I2 >= mc) I2 = bx == DM_BOUNDARY_PERIODIC ? (I2 + mc) % mc : I;
      if (J2 < 0 || J2 >= nc) J2 = by == DM_BOUNDARY_PERIODIC ? (J2 + nc) % nc : J;
      const PetscInt row = f.Index(i, j);
      const PetscInt cols[4] = {c.Index(I, J), c.Index(I2, J), c.Index(I, J2), c.Index(I2, J2)};
      const PetscScalar w[4] = {9.0 / 16, 3.0 / 16, 3.0 / 16, 1.0 / 16};
      PetscCall(MatSetValues(*P, 1, &row, 4, cols, w, ADD_VALUES)); // a wall's folded weights add up
    }
  PetscCall(MatAssemblyBegin(*P, MAT_FINAL_ASSEMBLY));
  PetscCall(MatAssemblyEnd(*P, MAT_FINAL_ASSEMBLY));
  PetscFunctionReturn(PETSC_SUCCESS);
}

// Halvings of an mx x my grid on px x py ranks that keep both counts even and at least min_cells cells per
// direction and rank on the coarsest grid.
PetscInt Halvings(PetscInt mx, PetscInt my, PetscInt px, PetscInt py, PetscInt min_cells) {
  PetscInt k = 0;
  while (mx % 2 == 0 && my % 2 == 0 && mx / 2 >= min_cells * px && my / 2 >= min_cells * py)
    mx /= 2, my /= 2, ++k;
  return k;
}

} // namespace

PetscErrorCode PpeMultigridSetUp(KSP ksp, DM dap, bool *grid) {
  PC pc;
  PetscBool mg, user_levels;
  PetscInt mx, my, px, py, levels;
  const char *prefix;
  PetscFunctionBeginUser;
  *grid = false;
  PetscCall(KSPGetPC(ksp, &pc));
  PetscCall(PetscObjectTypeCompare((PetscObject)pc, PCMG, &mg));
  if (!mg) PetscFunctionReturn(PETSC_SUCCESS);
  *grid = true;
  PetscCall(KSPGetOptionsPrefix(ksp, &prefix));
  PetscInt dim;
  PetscCall(DMGetDimension(dap, &dim));
  DcCheckInput(dim == 2,
               "option -%spc_type mg: the geometric multigrid of the VOF-LES is 2D so far (in 3D: "
               "-%spc_type hypre or gamg)",
               prefix, prefix);
  PetscCall(DMDASetInterpolationType(dap, DMDA_Q0)); // cell-centred: coarsening halves the cell counts
  PetscCall(KSPSetDM(ksp, dap));
  PetscCall(KSPSetDMActive(ksp, PETSC_FALSE));
  PetscCall(DMDAGetInfo(dap, NULL, &mx, &my, NULL, &px, &py, NULL, NULL, NULL, NULL, NULL, NULL, NULL));
  PetscCall(PetscOptionsHasName(NULL, prefix, "-pc_mg_levels", &user_levels));
  // Defaults on the object, then the user's options again, so that theirs win.
  if (!user_levels) PetscCall(PCMGSetLevels(pc, 1 + Halvings(mx, my, px, py, 8), NULL));
  PetscCall(PCMGSetGalerkin(pc, PC_MG_GALERKIN_BOTH));
  PetscCall(PCSetFromOptions(pc));
  PetscCall(PCMGGetLevels(pc, &levels));
  const PetscInt most = Halvings(mx, my, px, py, 1);
  DcCheckInput(
      levels >= 1 && levels - 1 <= most,
      "option -%spc_mg_levels %d: the %d x %d pressure grid on %d x %d ranks halves at most %d times "
      "(both cell counts even at every level, a cell per rank on the coarsest): use 1 to %d",
      prefix, (int)levels, (int)mx, (int)my, (int)px, (int)py, (int)most, (int)most + 1);
  DM fine = dap;
  PetscCall(PetscObjectReference((PetscObject)fine));
  for (PetscInt l = levels - 1; l > 0; --l) {
    DM coarse;
    Mat P;
    PetscCall(DMCoarsen(fine, MPI_COMM_NULL, &coarse));
    PetscCall(Prolongation(fine, coarse, &P));
    PetscCall(PCMGSetInterpolation(pc, l, P));
    PetscCall(MatDestroy(&P));
    PetscCall(DMDestroy(&fine));
    fine = coarse;
  }
  PetscCall(DMDestroy(&fine));
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace dcflow
