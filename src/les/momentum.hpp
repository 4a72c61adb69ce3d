// Explicit momentum terms on the MAC grid, in conservative form for the convection (discretely consistent
// with the solenoidal face velocities) and in stress form for the variable viscosity:
//   N_u = -d(uu)/dx - d(vu)/dy + (1/rho_f) [d(2 mu du/dx)/dx + d(mu (du/dy + dv/dx))/dy]
// Face values of the transported velocity by QUICK (Leonard 1979; the paper's scheme), van Leer's TVD limiter
// (bounded, for sharp jumps) or first-order upwind.
#pragma once
#include "les/state.hpp"

namespace dcflow {

// Nu, Nv (global) = - convection of the ghosted velocities Ul, Vl.
PetscErrorCode ConvectionTerm(const LesGrid &g, Convection scheme, Vec Ul, Vec Vl, Vec Nu, Vec Nv);
// Nu, Nv += viscous acceleration with cell viscosity MUl and density RHOl (both ghosted). With
// transpose_only, only div(mu grad(u)^T) / rho: the part left explicit when div(mu grad u) / rho is implicit
// (viscous_implicit.hpp).
PetscErrorCode ViscousTerm(const LesGrid &g, Vec Ul, Vec Vl, Vec MUl, Vec RHOl, Vec Nu, Vec Nv, bool harmonic,
                           bool transpose_only = false);
// The viscosity at the corner (x_i, y_j) of four cells, where tau_xy lives: their harmonic mean (default) or
// their arithmetic mean. The harmonic mean is the one that carries a shear stress across a layer (resistances
// in series, as Patankar 1980, sec. 4.2-3, argues for the conductivity at a control-volume face). With the
// arithmetic mean the water's viscosity reaches into the first row of air above a water/air interface (mu ~
// mu_w / 2, 28 times the air's), and a rest state grows a disturbance in that row from round-off (e-folding
// in 1.4 s on 5 mm cells, twice as fast on 2.5 mm; tests/verification/flow.cmake).
inline double CornerViscosity(const PetscScalar *const *mu, PetscInt i, PetscInt j, bool harmonic) {
  const double a = mu[j][i], b = mu[j][i - 1], c = mu[j - 1][i], d = mu[j - 1][i - 1];
  if (!harmonic) return 0.25 * (a + b + c + d);
  return a > 0 && b > 0 && c > 0 && d > 0 ? 4 / (1 / a + 1 / b + 1 / c + 1 / d) : 0.0;
}
// Largest |u|/dx + |v|/dy over the owned cells (global max), from the ghosted velocities.
PetscErrorCode MaxRate(const LesGrid &g, Vec Ul, Vec Vl, PetscReal *rate);

// The same three on a 3D grid (g.dim == 3), for the components X[0..2] = u, v, w (ghosted) and their terms
// N[0..2], each written once over a pair of directions: component c on its faces, fluxes through the faces
// of its control volume normal to direction d. The 2D functions above are the pair loop unrolled (kept as
// they are, so that 2D results stay identical to the bit). transpose_only as in ViscousTerm.
PetscErrorCode ConvectionTerm3(const LesGrid &g, Convection scheme, const Vec Xl[3], const Vec N[3]);
PetscErrorCode ViscousTerm3(const LesGrid &g, const Vec Xl[3], Vec MUl, Vec RHOl, const Vec N[3],
                            bool harmonic, bool transpose_only = false);
// The viscosity on the edge at the low corner, in directions a and b, of the cell at flat index q (sa, sb
// their strides): CornerViscosity over its four cells.
inline double EdgeViscosity(const PetscScalar *mu, PetscInt q, PetscInt sa, PetscInt sb, bool harmonic) {
  const double m[4] = {mu[q], mu[q - sa], mu[q - sb], mu[q - sa - sb]};
  if (!harmonic) return 0.25 * (m[0] + m[1] + m[2] + m[3]);
  return m[0] > 0 && m[1] > 0 && m[2] > 0 && m[3] > 0 ? 4 / (1 / m[0] + 1 / m[1] + 1 / m[2] + 1 / m[3]) : 0.0;
}
PetscErrorCode MaxRate3(const LesGrid &g, const Vec Xl[3], PetscReal *rate);
// Whether the face of u(i,j) / v(i,j) is a boundary face with a fixed normal velocity.
inline bool UFixed(const LesGrid &g, PetscInt i) {
  return i == 0 && g.bc[Left] != Bc::Outflow && !g.periodic[0];
}
inline bool VFixed(const LesGrid &g, PetscInt j) {
  return j == 0 && g.bc[Bottom] != Bc::Outflow && !g.periodic[1];
}
// The same for component c at index n along c (3D: no outflow sides).
inline bool FaceFixed(const LesGrid &g, int c, PetscInt n) {
  return n == 0 && g.bc[2 * c] != Bc::Outflow && !g.periodic[c];
}

} // namespace dcflow
