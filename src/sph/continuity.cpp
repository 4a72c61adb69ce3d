// Continuity and free surface of the ISPH (paper eq. 5), at the predicted positions x~:
//
//   rho~_a = rho0_a (1 + dt sum_b V_b (u~_a - u~_b) . grad_a W_ab),    S_a = (rho0 - rho~_a) / (rho0 dt^2)
//
// the compression the predicted velocity would cause, which the PPE removes. A fluid particle is on the free
// surface (p = 0, a Dirichlet row) where div r_a = -sum_b V_b x_ab . grad_a W_ab < -sph_free_surface (2
// inside the fluid in 2D), summed over the fluid and its mirror images in the walls next to it (not the wall
// particles themselves: a wall above the water line would hide the surface at the wall).
//
// -sph_residual_time tau > dt: of the divergence the start-of-step velocity u^n has at x~ (the last
// projection's residual, which comes back every step because eq. 8's gradient is not the one eq. 7's
// Laplacian stands for), the PPE removes the part dt / tau this step, the rest of div u~ (this step's forces)
// whole.
#include "common/log.hpp"
#include "common/options.hpp"
#include "sph/rooms.hpp"
#include <algorithm>
#include <cmath>
#include <cstdio>

namespace dcflow::sph {

PetscErrorCode Continuity::SetFromOptions() {
  PetscFunctionBeginUser;
  for (const char *o : {"-sph_free_surface", "-sph_residual_time"}) PetscCall(OptionCheckReal(o));
  PetscOptionsBegin(PETSC_COMM_WORLD, NULL, "ISPH continuity and free surface (eq. 5)", "SPH");
  PetscCall(PetscOptionsReal("-sph_free_surface",
                             "Free-surface threshold on div r (2 inside the fluid in 2D); below it p = 0", "",
                             threshold, &threshold, NULL));
  PetscCall(PetscOptionsReal(
      "-sph_residual_time",
      "Time [s] over which the PPE removes the divergence that the start-of-step velocity keeps at the "
      "predicted positions (the last projection's residual; removed whole, its pressure grows as 1/dt and "
      "the "
      "flow slows as the step shrinks). -1 (default): under a fixed -dt the adaptive step's own limit, under "
      "the adaptive step dt itself (nothing changes there); 0: every step (eq. 6 as written)",
      "", residual_time, &residual_time, NULL));
  PetscOptionsEnd();
  DcCheckInput(threshold > 0 && threshold < 2, "option -sph_free_surface: %.6g must be in (0, 2)", threshold);
  DcCheckInput(residual_time >= 0 || residual_time == -1,
               "option -sph_residual_time: %.6g must be >= 0 (or -1: auto)", residual_time);
  {
    PetscReal dt = 0;
    PetscBool set = PETSC_FALSE;
    PetscCall(PetscOptionsGetReal(NULL, NULL, "-dt", &dt, &set)); // the driver's; read here for the default
    fixed_dt = set && dt > 0;
  }
  PetscCall(LogEvent("Continuity", &ev_));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Continuity::Run(SphState &s, double dt, double dt_stable, double *rho_err_out,
                               PetscInt *n_surface) {
  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(ev_, 0, 0, 0, 0));
  const Particles &P = s.P;
  const Kernel &K = *s.kernel;
  const Scene &sc = *s.scene;
  const bool *wall = s.ctx.wall;
  const PetscInt N = P.n_all, n = P.n_own;
  const double support = s.Support(), V = s.ctx.V;
  const size_t npairs = s.nl.index.size();
  s.pairF.resize(npairs), s.pairGx.resize(npairs), s.pairGy.resize(npairs);
  s.act_off.assign(n + 1, 0), s.act_k.clear();
  s.src.resize(n);
  s.sys.dirichlet.assign(N, RowSolved);
  double rho_err = 0;
  PetscInt nsurf = 0;
  const double tau = residual_time >= 0 ? residual_time : (fixed_dt ? dt_stable : 0.0);
  const double keep = tau > dt ? 1 - dt / tau : 0.0;
  const bool fs = s.free_surface, dummy = s.wallp == WallPressure::Dummy;
  const auto &xs = s.xs, &ys = s.ys, &us = s.us, &vs = s.vs;
  for (PetscInt a = 0; a < n; ++a) {
    double div = 0, divr = 0, divn = 0;
    const bool fluid_a = s.Fluid(a);
    const double xa = xs[a], ya = ys[a];
    const int mx = wall[Left] && xa < support ? 1 : (wall[Right] && sc.lx - xa < support ? 2 : 0);
    const int my = wall[Bottom] && ya < support ? 1 : (wall[Top] && sc.ly - ya < support ? 2 : 0);
    auto image = [&](double xb, double yb) {
      const double xab = xa - xb, yab = ya - yb, r2 = xab * xab + yab * yab;
      if (r2 >= support * support) return;
      double gx, gy;
      K.Grad(xab, yab, &gx, &gy);
      divr -= V * (xab * gx + yab * gy);
    };
    auto images = [&](double xb, double yb) { // of a fluid particle in the one or two walls next to a
      const double xm = mx == 1 ? -xb : 2 * sc.lx - xb, ym = my == 1 ? -yb : 2 * sc.ly - yb;
      if (mx) image(xm, yb);
      if (my) image(xb, ym);
      if (mx && my) image(xm, ym);
    };
    if (fs && fluid_a) images(xa, ya); // the particle's own
    for (int k = s.nl.offset[a]; k < s.nl.offset[a + 1]; ++k) {
      const int b = s.nl.index[k];
      const double xab = xs[a] - xs[b], yab = ys[a] - ys[b], r2 = xab * xab + yab * yab;
      double gx = 0, gy = 0, F = 0;
      if (r2 < support * support) { // the skin's pairs (half the list) skip the division
        K.Grad(xab, yab, &gx, &gy);
        F = (xab * gx + yab * gy) / (r2 + s.ctx.eta2);
        if (F != 0) s.act_k.push_back(k);
      }
      s.pairGx[k] = gx, s.pairGy[k] = gy, s.pairF[k] = F;
      // Under -sph_wall_pressure neumann the walls enter through the PPE's Neumann condition instead.
      if (dummy || s.Fluid(b)) {
        div += V * ((us[a] - us[b]) * gx + (vs[a] - vs[b]) * gy);
        if (keep > 0) divn += V * ((P.u[a] - P.u[b]) * gx + (P.v[a] - P.v[b]) * gy);
      }
      if (!fs || !fluid_a || !s.Fluid(b)) continue;
      divr -= V * (xab * gx + yab * gy);
      images(xs[b], ys[b]);
    }
    s.act_off[a + 1] = (int)s.act_k.size();
    div -= keep * divn;
    s.rhot[a] = s.ctx.rho0[a] * (1 + dt * div);
    s.src[a] = -div / dt; // (rho0 - rho~) / (rho0 dt^2)
    rho_err = std::max(rho_err, std::fabs(dt * div));
    if (fs && fluid_a && divr < threshold) s.sys.dirichlet[a] = RowSurface, ++nsurf;
  }
  PetscCall(s.P.RefreshInt(s.sys.dirichlet));
  PetscCall(s.P.Refresh(s.rhot));
  *rho_err_out = rho_err, *n_surface = nsurf;
  PetscCall(PetscLogEventEnd(ev_, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

void Continuity::Describe(Json *j) const {
  char rt[40];
  std::snprintf(rt, sizeof rt, "%g", residual_time);
  j->Str("sph_residual_time", residual_time >= 0 ? rt : (fixed_dt ? "auto (the stable step)" : "auto (dt)"));
  j->Num("sph_free_surface", threshold);
}

} // namespace dcflow::sph
