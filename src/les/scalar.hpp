// Transport of a bounded miscible scalar c in [0,1] (the dense fraction of the `diffusion` effect):
//   dc/dt + div(u c) = div(kappa grad c)
// Advection directionally split like the VOF (alternating order), each sweep a TVD Lax-Wendroff flux with van
// Leer's limiter, phi_f = phi_C + (1 - |C|)/2 psi(r) (phi_D - phi_C), and the divergence correction
// c^n (div_dir u) dt (Weymouth & Yue 2010), which keeps a uniform field uniform and sums to zero over the two
// sweeps for a solenoidal u; then explicit diffusion with zero-flux walls (limit dt <= 1/(4 kappa
// (1/dx^2+1/dy^2))).
#pragma once
#include "les/grid.hpp"

namespace dcflow {

PetscErrorCode ScalarAdvectDiffuse(const LesGrid &g, Vec C, Vec Cl, Vec C0, Vec Ul, Vec Vl, PetscReal kappa,
                                   PetscReal dt, PetscInt parity);
// The same on a 3D grid: three sweeps in the VOF's orders (Xl: the ghosted u, v, w), then the 7-point
// diffusion (limit dt <= 1/(4 kappa (1/dx^2 + 1/dy^2 + 1/dz^2))).
PetscErrorCode ScalarAdvectDiffuse3(const LesGrid &g, Vec C, Vec Cl, Vec C0, const Vec Xl[3], PetscReal kappa,
                                    PetscReal dt, PetscInt parity);

} // namespace dcflow
