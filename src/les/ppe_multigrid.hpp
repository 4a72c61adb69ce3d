// Geometric multigrid for the VOF-LES pressure Poisson equation (-ppe_pc_type mg).
//
// The hierarchy comes from the pressure DMDA by coarsening (both cell counts halved per level; the KSP holds
// the DMDA with KSPSetDMActive false, so the operator stays the one projection.cpp assembles). The
// prolongation is bilinear between cell centres: a fine cell takes its parent coarse cell with weight 9/16,
// the two coarse cells beside the parent towards the fine cell's corner with 3/16 each and the diagonal one
// with 1/16; where that neighbour lies beyond a wall its weight goes to the cell inside (the zero normal
// gradient of the Neumann wall). Coarse operators are Galerkin (P^T A P, restriction P^T), which keep the
// 1000:1 density jump on every level. The piecewise-constant prolongation PETSc offers for cell-centred DMDAs
// (DMDA_Q0) needs 37 CG iterations with 3 levels where BoomerAMG needs 6 at 1500 x 300 (docs/petsc_notes.md).
//
// Levels: -ppe_pc_mg_levels, or by default as many as halve both counts to a coarse grid of at least 8 cells
// per direction and rank. Galerkin coarse operators are the default; the user's -ppe_pc_mg_* options win.
#pragma once
#include <petscdmda.h>
#include <petscksp.h>

namespace dcflow {

// Does nothing unless ksp's preconditioner is PCMG; then gives ksp the DMDA dap, the levels, the
// prolongations and the Galerkin default, and sets *grid. Call after KSPSetFromOptions and before the
// solver's set-up.
PetscErrorCode PpeMultigridSetUp(KSP ksp, DM dap, bool *grid);

} // namespace dcflow
