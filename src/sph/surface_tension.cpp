// Effect surface_tension, ISPH: the continuum surface force of Brackbill, Kothe & Zemach (1992) in its
// multi-phase SPH form (Morris 2000), a body force of the prediction step like gravity, at the positions x^n:
//
//   colour     c_a = sum_b c0_b W_ab / sum_b W_ab over the fluid, a included (Shepard-smoothed; c0 = 1
//              on the dense phase, 0 on the ambient)
//   normal     n_a = sum_b V (c_b - c_a) grad_a W_ab (the gradient of c, into the dense phase)
//   curvature  kappa_a = -div n^_a with n^ = n / |n| where |n| h > 0.01 (Morris's threshold; elsewhere no
//              normal); the divergence sum_b V (n^_b - n^_a) . L_a grad_a W_ab over the neighbours with a
//              normal, L_a the inverse of their moment matrix sum_b V grad_a W_ab (x_b - x_a) (Bonet & Lok
//              1999): exact for a linear field also where only the band around the interface has normals;
//              then Shepard-smoothed once over the same neighbours
//   force      u~_a += dt sigma kappa_a n_a / rho_m, rho_m = (rho_dense + rho_ambient) / 2
//
// The last is Brackbill's density-scaled form: the same acceleration on both sides of the interface, whose
// force per volume, rho_a / rho_m of the plain sigma kappa n, still integrates to sigma kappa across it. The
// PPE then builds the Laplace jump sigma kappa. A drop of the dense phase has n pointing inwards, kappa =
// 1 / R > 0 and the pressure inside raised by sigma / R (2D).
//
// The two smoothings are what makes a static drop quiet: on the lattice's staircase circle (D = 0.8, dx =
// D / 32) the raw colour gave curvatures of sd 0.6-0.9 about 1 / R = 2.5 and spurious currents of u_max
// 0.3-0.6 m/s (sigma / mu = 122 m/s); smoothing the colour and the curvature brought them to sd 0.18 and
// 0.07-0.12 m/s, the curvature's mean to within 1 % of 1 / R.
//
// Wall particles carry no colour (their phase is the initial one, and the interface moves along the wall):
// they are left out of every sum. Stable for dt <= 0.25 sqrt(rho_m h^3 / (2 pi sigma)) (Brackbill et al.'s
// capillary limit, in SphMethod::StableDt).
#include "common/log.hpp"
#include "common/options.hpp"
#include "sph/effects.hpp"
#include <cmath>

namespace dcflow::sph {

namespace {
// f(b, xab, yab, r2) for a's fluid neighbours b inside the support that pass keep(b).
template <class Keep, class F> void FluidPairs(const Context &c, PetscInt a, Keep &&keep, F &&f) {
  const Particles &P = *c.P;
  const NeighbourList &nl = *c.nl;
  const double s2 = c.kernel->Support() * c.kernel->Support();
  for (int k = nl.offset[a]; k < nl.offset[a + 1]; ++k) {
    const int b = nl.index[k];
    if (P.kind[b] != FluidParticle || !keep(b)) continue;
    const double xab = P.x[a] - P.x[b], yab = P.y[a] - P.y[b], r2 = xab * xab + yab * yab;
    if (r2 < s2) f(b, xab, yab, r2);
  }
}
} // namespace

PetscErrorCode SurfaceTensionPredict(const Context &c, double sigma, double dt, std::vector<double> &us,
                                     std::vector<double> &vs, SurfaceTensionWork &w) {
  PetscLogEvent ev;
  PetscFunctionBeginUser;
  PetscCall(LogEvent("SurfaceTension", &ev));
  PetscCall(PetscLogEventBegin(ev, 0, 0, 0, 0));
  const Particles &P = *c.P;
  const Kernel &K = *c.kernel;
  const double V = c.V, h = K.H(), w0 = K.W(0);
  const PetscInt n = P.n_own, N = P.n_all;
  w.colour.assign(N, 0.0), w.nx.assign(N, 0.0), w.ny.assign(N, 0.0), w.ux.assign(N, 0.0), w.uy.assign(N, 0.0);
  w.kappa.assign(N, 0.0);
  auto c0 = [&](PetscInt q) { return P.phase[q] == 0 ? 1.0 : 0.0; };
  auto has_normal = [&](PetscInt q) { return w.ux[q] != 0 || w.uy[q] != 0; };
  // The smoothed colour; away from the interface (every neighbour of a's phase) the colour itself.
  for (PetscInt a = 0; a < n; ++a) {
    if (P.kind[a] != FluidParticle) continue;
    w.colour[a] = c0(a);
    bool mixed = false;
    for (int k = c.nl->offset[a]; k < c.nl->offset[a + 1] && !mixed; ++k) {
      const int b = c.nl->index[k];
      mixed = P.kind[b] == FluidParticle && P.phase[b] != P.phase[a];
    }
    if (!mixed) continue;
    double sw = w0, sc = w0 * c0(a);
    FluidPairs(
        c, a, [](int) { return true; },
        [&](int b, double, double, double r2) {
          const double wk = K.W(std::sqrt(r2));
          sw += wk, sc += wk * c0(b);
        });
    w.colour[a] = sc / sw;
  }
  PetscCall(P.Refresh(w.colour));
  // The colour gradient and its unit vector.
  for (PetscInt a = 0; a < n; ++a) {
    if (P.kind[a] != FluidParticle) continue;
    double sx = 0, sy = 0;
    const double ca = w.colour[a];
    FluidPairs(
        c, a, [&](int b) { return w.colour[b] != ca; },
        [&](int b, double xab, double yab, double) {
          double gx, gy;
          K.Grad(xab, yab, &gx, &gy);
          sx += V * (w.colour[b] - ca) * gx, sy += V * (w.colour[b] - ca) * gy;
        });
    w.nx[a] = sx, w.ny[a] = sy;
    const double len = std::hypot(sx, sy);
    if (len * h > 0.01) w.ux[a] = sx / len, w.uy[a] = sy / len;
  }
  PetscCall(P.Refresh(w.ux, w.uy));
  // The curvature.
  for (PetscInt a = 0; a < n; ++a) {
    if (!has_normal(a)) continue;
    double m[4] = {0, 0, 0, 0}, d[4] = {0, 0, 0, 0}; // the moment matrix; sum V (n^_b - n^_a) (x) grad W
    FluidPairs(c, a, has_normal, [&](int b, double xab, double yab, double) {
      double gx, gy;
      K.Grad(xab, yab, &gx, &gy);
      m[0] -= V * gx * xab, m[1] -= V * gx * yab, m[2] -= V * gy * xab, m[3] -= V * gy * yab;
      const double dnx = w.ux[b] - w.ux[a], dny = w.uy[b] - w.uy[a];
      d[0] += V * dnx * gx, d[1] += V * dnx * gy, d[2] += V * dny * gx, d[3] += V * dny * gy;
    });
    // With M_ij = sum V g_i (x_b - x_a)_j and D_ij = sum V dn_i g_j, a linear n^ has D = G M^T (G its
    // gradient): G = D M^-T, and div n^ = trace G = sum_ij D_ij (M^-1)_ij.
    const double det = m[0] * m[3] - m[1] * m[2];
    double div;
    if (det > 0.1)
      div = (d[0] * m[3] - d[1] * m[1] - d[2] * m[2] + d[3] * m[0]) / det;
    else // too few neighbours with a normal for the correction: the trace-normalised sum (Adami et al. 2010)
      div = m[0] + m[3] > 0 ? 2 * (d[0] + d[3]) / (m[0] + m[3]) : 0.0;
    w.kappa[a] = -div;
  }
  PetscCall(P.Refresh(w.kappa));
  // The smoothed curvature and the force.
  const Scene &s = *c.scene;
  const double rho_m = 0.5 * (s.dense.rho + s.ambient.rho);
  std::vector<double> ks(n, 0.0);
  for (PetscInt a = 0; a < n; ++a) {
    if (!has_normal(a)) continue;
    double sw = w0, sk = w0 * w.kappa[a];
    FluidPairs(c, a, has_normal, [&](int b, double, double, double r2) {
      const double wk = K.W(std::sqrt(r2));
      sw += wk, sk += wk * w.kappa[b];
    });
    ks[a] = sk / sw;
    us[a] += dt * sigma * ks[a] * w.nx[a] / rho_m, vs[a] += dt * sigma * ks[a] * w.ny[a] / rho_m;
  }
  std::copy(ks.begin(), ks.end(), w.kappa.begin());
  PetscCall(PetscLogEventEnd(ev, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

namespace {
class SurfaceTension : public SphEffect {
public:
  const char *Name() const override { return "surface_tension"; }
  PetscErrorCode SetUp(SphState &s) override {
    PetscFunctionBeginUser;
    DcCheckInput(
        !s.scene->Void(),
        "option -effects surface_tension: method sph takes the capillary force from the colour of two "
        "fluids and needs an ambient fluid (-ambient_rho > 0)");
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscErrorCode Predict(SphState &s, double dt, std::vector<double> &us, std::vector<double> &vs) override {
    return SurfaceTensionPredict(s.ctx, s.scene->sigma, dt, us, vs, w_);
  }
  // Brackbill et al. (1992): a capillary wave must not cross h in a step.
  PetscErrorCode StableDt(SphState &s, DtLimit *lim) override {
    const Scene &sc = *s.scene;
    const double rho_m = 0.5 * (sc.dense.rho + sc.ambient.rho), h = s.h;
    lim->Min(0.25 * std::sqrt(rho_m * h * h * h / (2 * M_PI * sc.sigma)), "capillary");
    return PETSC_SUCCESS;
  }
  // The curvature of the last step (0 away from the interface and before the first).
  void Fields(const SphState &s, std::vector<ParticleField> *f) const override {
    std::vector<double> kappa = w_.kappa;
    kappa.resize(s.P.n_own, 0.0);
    f->push_back({"kappa", "1/m", std::move(kappa)});
  }

private:
  SurfaceTensionWork w_;
};
} // namespace

std::unique_ptr<SphEffect> SurfaceTensionCreate() {
  return std::make_unique<SurfaceTension>();
}

} // namespace dcflow::sph
