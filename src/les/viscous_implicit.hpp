// The implicit viscous step of the predictor, the paper's choice (section 5-2: BDF2, BiCGStab with ILU):
//   (I - k (1/rho_f) div(mu grad .)) u* = u_explicit,    k = dt / a0,
// one scalar system per velocity component on the faces, assembled with the same face and corner viscosities
// as the explicit stress (the transposed part div(mu grad u^T) stays explicit). KSP prefix "mom_"; default
// BiCGStab + block Jacobi/ILU(0), rtol 1e-8. Wall conditions enter the diagonal (no-slip mirrors -u, slip
// +u). In 3D the same for u, v, w (no outflow sides).
#pragma once
#include "les/grid.hpp"
#include <petscksp.h>
#include <string>

namespace dcflow {

class ImplicitViscous {
public:
  PetscErrorCode SetUp(const LesGrid &g, bool harmonic); // harmonic: CornerViscosity's mean (momentum.hpp)
  PetscErrorCode Destroy();
  // Us, Vs (, Ws on a 3D grid: nullptr in 2D) in place.
  PetscErrorCode Solve(const LesGrid &g, Vec MUl, Vec RHOl, PetscReal k, Vec Us, Vec Vs, Vec Ws,
                       PetscInt *its, bool *ok, std::string *what);

private:
  KSP ksp_ = nullptr;
  Mat A_ = nullptr;
  Vec b_ = nullptr, x_ = nullptr;
  PetscLogEvent ev_ = 0;
  bool harmonic_ = true;
  PetscErrorCode Assemble(const LesGrid &g, Vec MUl, Vec RHOl, PetscReal k, int comp, Vec Xs);
  // The 3D rows of component comp (7-point; the same face and edge viscosities as ViscousTerm3).
  PetscErrorCode Assemble3(const LesGrid &g, Vec MUl, Vec RHOl, PetscReal k, int comp, Vec Xs);
};

} // namespace dcflow
