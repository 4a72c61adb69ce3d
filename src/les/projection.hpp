// Pressure projection: the variable-coefficient Poisson equation
//   div( (1/rho_f) grad p ) = (a0/dt) div u*
// on cell centres (5-point, 7 in 3D; face densities by arithmetic mean), then u = u* - (dt/a0) (1/rho_f) grad
// p. Walls give homogeneous Neumann conditions (the face flux is zero); a closed box has the constant null
// space, attached to the operator, with the right-hand side made consistent. KSP prefix "ppe_"; default CG
// with hypre BoomerAMG (8-9 iterations to 1e-8 on 1500x300 against ~1000 for BiCGStab + ILU,
// docs/petsc_notes.md).
#pragma once
#include "les/state.hpp"
#include <petscksp.h>
#include <petscviewerhdf5.h>
#include <string>

namespace dcflow {

class Projection {
public:
  // The reuse rule's options (-les_ppe_reuse_*), with the method's, so that -help lists them.
  PetscErrorCode SetFromOptions();
  // RHOl: the initial cell density, to set the solver up on the real operator.
  PetscErrorCode SetUp(const LesGrid &g, Vec RHOl);
  PetscErrorCode Destroy();
  // Projects (Us, Vs) in place to divergence-free with RHOl (ghosted) and coef = a0/dt. P (global on g.da) is
  // the initial guess and receives the pressure; Pl (ghosted) is work. Sets *ok = false with a message when
  // the solve does not converge.
  PetscErrorCode Project(const LesGrid &g, Vec RHOl, PetscReal coef, Vec Us, Vec Vs, Vec Usl, Vec Vsl, Vec P,
                         Vec Pl, PetscInt *its, bool *ok, std::string *what) {
    return Project(g, RHOl, coef, Us, Vs, nullptr, Usl, Vsl, nullptr, P, Pl, its, ok, what);
  }
  // The same with the z velocity (Ws, Wsl) on a 3D grid (nullptr in 2D).
  PetscErrorCode Project(const LesGrid &g, Vec RHOl, PetscReal coef, Vec Us, Vec Vs, Vec Ws, Vec Usl, Vec Vsl,
                         Vec Wsl, Vec P, Vec Pl, PetscInt *its, bool *ok, std::string *what);
  // The reused preconditioner carries history: the density it was built from and the reuse rule's state go
  // into the checkpoint, and a restart builds the same preconditioner again, so that N + N steps are the 2N
  // steps of the unbroken run to the bit (on the same rank count).
  PetscErrorCode Checkpoint(const LesGrid &g, PetscViewer h5);
  PetscErrorCode Restart(const LesGrid &g, PetscViewer h5);

private:
  KSP ksp_ = nullptr;
  Mat A_ = nullptr;
  Vec b_ = nullptr, x_ = nullptr;
  Vec rho_pc_ = nullptr; // the density (ghosted) the preconditioner in use was built from
  MatNullSpace ns_ = nullptr;
  PetscLogEvent ev_asm_ = 0, ev_solve_ = 0;
  PetscBool reuse_ = PETSC_TRUE;
  PetscReal growth_ = 1.5;
  bool have_pc_ = false, rebuild_next_ = false, rebuilt_ = false;
  bool struct_ = false; // the operator is a hypre struct matrix (-ppe_pc_type pfmg | smg)
  PetscInt base_its_ = 0, rebuilds_ = 0;

public:
  bool Rebuilt() const { return rebuilt_; }       // the last solve built a new preconditioner
  PetscInt Rebuilds() const { return rebuilds_; } // preconditioner builds so far

private:
  PetscErrorCode Assemble(const LesGrid &g, Vec RHOl);
  // 3D: the 7-point operator, the right-hand side from (u, v, w), the correction of the three components.
  PetscErrorCode Assemble3(const LesGrid &g, Vec RHOl);
  PetscErrorCode Rhs3(const LesGrid &g, PetscReal coef, Vec Usl, Vec Vsl, Vec Wsl);
  PetscErrorCode Correct3(const LesGrid &g, Vec RHOl, PetscReal coef, Vec Us, Vec Vs, Vec Ws, Vec Pl);
};

} // namespace dcflow
