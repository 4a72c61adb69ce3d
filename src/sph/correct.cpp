// The correction of the ISPH projection (paper eqs. 8-11): the pressure gradient at x~ moves the predicted
// velocity to a divergence-free one, and the particles move with the mean of the old and new velocities:
//
//   u^{n+1} = u~ - dt (grad p / rho)_a                                                            (eq. 10)
//   x^{n+1} = x^n + dt (u^n + u^{n+1}) / 2                                                        (eq. 11)
//
// with the gradient in one of three forms (-sph_pressure_gradient):
//   colagrossi  sum_b V_b (p_a + p_b) / rho~_a grad_a W_ab                                (eq. 8, default)
//   symmetric   sum_b m_b (p_a / rho~_a^2 + p_b / rho~_b^2) grad_a W_ab                            (eq. 9)
//   difference  sum_b V_b (p_b - p_a) / rho~_a L_a grad_a W_ab, with the Bonet-Lok correction L_a
//               (-sph_gradient_correction): exact for a linear pressure
// Between two phases under -sph_pair_density mean the pair's pressure is density-weighted, (rho_b p_a + rho_a
// p_b) / (rho_a + rho_b) (Hu & Adams 2006), and the difference form divides by the pair's mean density. Walls
// only push (paper section 5-1): in the forms with p_a + p_b a pull from a wall particle is dropped. Under a
// void ambient negative pressures are clipped (-sph_negative_pressure).
#include "common/log.hpp"
#include "common/options.hpp"
#include "sph/rooms.hpp"
#include <algorithm>
#include <cmath>

namespace dcflow::sph {

namespace {
const char *const grad_names[] = {"difference", "colagrossi", "symmetric"};
const char *const negp_names[] = {"keep", "clip"};
} // namespace

PetscErrorCode Correct::SetFromOptions(SphState &s) {
  PetscInt grad = (PetscInt)s.grad, negp_i = negp;
  PetscFunctionBeginUser;
  PetscOptionsBegin(PETSC_COMM_WORLD, NULL, "ISPH correction (eqs. 8-11)", "SPH");
  PetscCall(
      PetscOptionsEList("-sph_pressure_gradient",
                        "Pressure gradient: colagrossi (the paper's eq. 8; default), symmetric (eq. 9), "
                        "difference (sum (p_b - p_a) grad W with the kernel gradient corrected: exact "
                        "for a linear pressure; not stable through a dam break)",
                        "", grad_names, 3, grad_names[grad], &grad, NULL));
  PetscCall(PetscOptionsBool("-sph_gradient_correction",
                             "Correct the kernel gradient of the difference form (Bonet & Lok 1999)", "",
                             kernel_correction, &kernel_correction, NULL));
  PetscCall(PetscOptionsEList(
      "-sph_negative_pressure",
      "Negative pressures in the pressure gradient (eqs. 8-9): clip (taken as 0: a liquid under a void "
      "cannot "
      "pull, and a pull between particles pairs them up; the default with a void ambient, where p is "
      "absolute), keep (the default with an ambient fluid, where p is relative to a hydrostatic state)",
      "", negp_names, 2, negp_names[negp_i], &negp_i, &negp_set));
  PetscOptionsEnd();
  s.grad = (Gradient)grad, negp = (NegativePressure)negp_i;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Correct::SetUp(SphState &s) {
  PetscFunctionBeginUser;
  const Scene &sc = *s.scene;
  // A pull between particles (p_a + p_b < 0 in eqs. 8-9) pairs them up, and where a plunging jet closes onto
  // the bed the PPE puts -4e4 Pa next to +1.3e5 Pa: the ISPH dam break through its overturning wave reached
  // 34 m/s at t = 1 s with the pull kept, 3.4 m/s with it clipped (dx 4 mm).
  if (!negp_set) negp = sc.Void() && s.grad != Gradient::Difference ? Clip : Keep;
  DcCheckInput(
      negp == Keep || sc.Void(),
      "option -sph_negative_pressure clip: needs a void ambient (-ambient_rho 0), where the pressure "
      "is absolute");
  DcCheckInput(negp == Keep || s.grad != Gradient::Difference,
               "option -sph_negative_pressure clip: the difference gradient has no pull to clip; use "
               "-sph_pressure_gradient colagrossi or symmetric");
  s.need_corr = s.need_corr || (s.grad == Gradient::Difference && kernel_correction);
  PetscCall(LogEvent("PressureGrad", &ev_));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Correct::Run(SphState &s, double dt, double *umax_out, double *amax_out, PetscInt *crossings) {
  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(ev_, 0, 0, 0, 0));
  const Particles &P = s.P;
  const Context &c = s.ctx;
  const PetscInt n = P.n_own;
  const double V = c.V;
  const bool mean = s.pair_rho == PairDensity::Mean, clip = negp == Clip;
  const bool corrected = s.grad == Gradient::Difference && kernel_correction;
  double umax = 0, amax = 0;
  PetscInt cross = 0;
  const auto &pn = s.pn, &rhot = s.rhot;
  for (PetscInt a = 0; a < n; ++a) {
    if (!s.Fluid(a)) {
      s.un[a] = s.vn[a] = 0, s.xn[a] = P.x[a], s.yn[a] = P.y[a];
      continue;
    }
    static const double identity[4] = {1, 0, 0, 1};
    const double *L = corrected ? &s.corr[4 * a] : identity;
    double ax = 0, ay = 0;
    const double pa = clip ? std::max(pn[a], 0.0) : pn[a];
    for (int j = s.act_off[a]; j < s.act_off[a + 1]; ++j) { // the pairs inside the support
      const int k = s.act_k[j], b = s.nl.index[k];
      const double gxk = L[0] * s.pairGx[k] + L[1] * s.pairGy[k],
                   gyk = L[2] * s.pairGx[k] + L[3] * s.pairGy[k];
      const bool mirror = s.Mirror(b);
      double pb = mirror ? pn[a] + s.WallJump(a, b, dt) : pn[b];
      const double rb = mirror ? rhot[a] : rhot[b], mb = mirror ? c.mass[a] : c.mass[b];
      if (clip) pb = std::max(pb, 0.0);
      double f;
      if (s.grad == Gradient::Difference)
        f = V / rhot[a] * (pb - pa) * (mean && s.CrossPhase(a, b) ? c.rho0[a] / s.PairRho(a, b) : 1.0);
      else if (s.grad == Gradient::Colagrossi) {
        if (mean && s.CrossPhase(a, b)) { // Hu & Adams 2006's pair pressure
          const double ra0 = c.rho0[a], rb0 = c.rho0[b];
          f = 2 * V / rhot[a] * (rb0 * pa + ra0 * pb) / (ra0 + rb0);
        } else
          f = V / rhot[a] * (pa + pb);
      } else
        f = mb * (pa / (rhot[a] * rhot[a]) + pb / (rb * rb));
      const double fx = -f * gxk, fy = -f * gyk;
      // Walls push only (paper section 5-1): in the forms with p_a + p_b a pull is a negative pressure,
      // dropped (the difference form has no such sign: it is the pressure gradient itself).
      if (s.grad != Gradient::Difference && !s.Fluid(b) &&
          fx * (s.xs[a] - s.xs[b]) + fy * (s.ys[a] - s.ys[b]) < 0)
        continue;
      ax += fx, ay += fy;
    }
    s.un[a] = s.us[a] + dt * ax, s.vn[a] = s.vs[a] + dt * ay;
    s.xn[a] = P.x[a] + 0.5 * dt * (P.u[a] + s.un[a]);
    s.yn[a] = P.y[a] + 0.5 * dt * (P.v[a] + s.vn[a]);
    cross += WallGuard(s, a);
    umax = std::max(umax, std::sqrt(s.un[a] * s.un[a] + s.vn[a] * s.vn[a]));
    amax = std::max(amax, std::hypot(s.un[a] - P.u[a], s.vn[a] - P.v[a]) / dt);
  }
  *umax_out = umax, *amax_out = amax, *crossings = cross;
  PetscCall(PetscLogEventEnd(ev_, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

void Correct::Describe(Json *j) const {
  j->Str("sph_negative_pressure", negp_names[negp]);
}

void Correct::Define(Definition *d) const {
  d->Add("-sph_negative_pressure", negp_names[negp]);
}

const char *GradientName(Gradient g) {
  return grad_names[(int)g];
}

} // namespace dcflow::sph
