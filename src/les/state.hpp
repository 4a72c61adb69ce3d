// The state of the VOF-LES method that the step skeleton and its effects share.
#pragma once
#include "les/grid.hpp"
#include <array>

namespace dcflow {

enum class Convection { Quick, VanLeer, Upwind, Central };

// A velocity-like field on the faces, one vector per component: u, v, and w in 3D (nullptr in 2D).
using Faces = std::array<Vec, 3>;

struct LesState {
  const Scene *scene = nullptr;
  LesGrid g;
  Vec U = nullptr, V = nullptr, P = nullptr;    // committed state at t^n (global, on g.da)
  Vec Uold = nullptr, Vold = nullptr;           // t^{n-1} (BDF2)
  Vec Nu_old = nullptr, Nv_old = nullptr;       // explicit terms at t^{n-1}
  Vec Ul = nullptr, Vl = nullptr, Pl = nullptr; // ghosted work copies
  Vec RHOl = nullptr;                           // cell density for the step being taken (ghosted)
  Vec MUl = nullptr;                            // cell dynamic viscosity (ghosted); only with viscosity
  // 3D only (g.dim == 3; nullptr in 2D): the z velocity w, its t^{n-1} value and explicit terms, its work
  // copy.
  Vec W = nullptr, Wold = nullptr, Nw_old = nullptr, Wl = nullptr;
  PetscReal dt_old = 0;
  PetscBool have_old = PETSC_FALSE;
  PetscInt parity = 0;                         // VOF sweep order, alternating every step
  PetscInt vof_normal = 0;                     // VofNormal: 0 Youngs, 1 MYC
  PetscBool viscous_implicit = PETSC_FALSE;    // -les_viscous implicit: div(mu grad u) by the mom_ KSP
  PetscBool viscosity_harmonic = PETSC_TRUE;   // -les_viscosity_mean: the shear stress's corner viscosity
  PetscBool gravity_dt_measured = PETSC_FALSE; // -les_dt_gravity measured: the last step's acceleration
};

} // namespace dcflow
