// Particle shifting (Xu, Stansby & Laurence 2009; Lind et al. 2012, Fickian form), after the correction:
//
//   x^{n+1} += -D grad C,   D = A h |u^{n+1}| dt,   grad C_a = sum_b V_b (1 + 0.2 (W_ab / W(dx))^4) grad_a
//   W_ab
//
// at x~, with A = -sph_shift (0: off, the paper's). It keeps the particles evenly spread, against the
// clumping and voids an ISPH projection builds up otherwise. Not at the free surface, nor next to it (that
// would push particles out of the fluid); a shift is at most a tenth of a spacing and never carries a
// particle past a wall.
#include "common/log.hpp"
#include "common/options.hpp"
#include "sph/rooms.hpp"
#include <algorithm>
#include <cmath>

namespace dcflow::sph {

PetscErrorCode Shifting::SetFromOptions() {
  PetscFunctionBeginUser;
  PetscCall(OptionCheckReal("-sph_shift"));
  PetscOptionsBegin(PETSC_COMM_WORLD, NULL, "ISPH particle shifting", "SPH");
  PetscCall(
      PetscOptionsReal("-sph_shift",
                       "Particle shifting coefficient A of D = A h |u| dt (Lind et al. 2012: 2); 0 = off, "
                       "the paper's",
                       "", coefficient, &coefficient, NULL));
  PetscOptionsEnd();
  PetscCall(OptionRequireNonNegative("-sph_shift", coefficient));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Shifting::SetUp() {
  PetscFunctionBeginUser;
  if (coefficient > 0) PetscCall(LogEvent("Shifting", &ev_));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Shifting::Run(SphState &s, double dt) {
  PetscFunctionBeginUser;
  if (!(coefficient > 0)) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(PetscLogEventBegin(ev_, 0, 0, 0, 0));
  const Kernel &K = *s.kernel;
  const Scene &sc = *s.scene;
  const bool *wall = s.ctx.wall;
  const PetscInt n = s.P.n_own;
  const double V = s.ctx.V, w0 = K.W(s.ex);
  const auto &d = s.sys.dirichlet;
  for (PetscInt a = 0; a < n; ++a) {
    if (!s.Fluid(a) || d[a]) continue;
    double cx = 0, cy = 0;
    bool near_surface = false;
    for (int j = s.act_off[a]; j < s.act_off[a + 1]; ++j) { // the pairs inside the support
      const int k = s.act_k[j], b = s.nl.index[k];
      near_surface |= d[b] == RowSurface && s.Fluid(b);
      const double dxab = s.xs[a] - s.xs[b], dyab = s.ys[a] - s.ys[b];
      const double r = std::sqrt(dxab * dxab + dyab * dyab), q = K.W(r) / w0; // not hypot: 4 % of a step
      const double f = V * (1 + 0.2 * q * q * q * q);
      cx += f * s.pairGx[k], cy += f * s.pairGy[k];
    }
    if (near_surface) continue;
    const double D = coefficient * s.h * std::hypot(s.un[a], s.vn[a]) * dt;
    double sx = -D * cx, sy = -D * cy;
    const double len = std::hypot(sx, sy), cap = 0.1 * s.ex;
    if (len > cap) sx *= cap / len, sy *= cap / len;
    // Never past a wall: a shift towards a wall covers at most half the particle's distance from it (the
    // guard left it on the fluid side).
    if (wall[Left]) sx = std::max(sx, -0.5 * s.xn[a]);
    if (wall[Right]) sx = std::min(sx, 0.5 * (sc.lx - s.xn[a]));
    if (wall[Bottom]) sy = std::max(sy, -0.5 * s.yn[a]);
    if (wall[Top]) sy = std::min(sy, 0.5 * (sc.ly - s.yn[a]));
    s.xn[a] += sx, s.yn[a] += sy;
  }
  PetscCall(PetscLogEventEnd(ev_, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

void Shifting::Describe(Json *j) const {
  j->Num("sph_shift", coefficient);
}

} // namespace dcflow::sph
