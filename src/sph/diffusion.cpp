// Effect diffusion, ISPH: miscible fluids. Each particle carries the dense fraction C (the dense fluid's
// share of its volume: 1 in the dense fluid, 0 in the ambient at t = 0), which obeys dC/dt = div (kappa grad
// C) as the LES's scalar does (-diffusion_kappa). The SPH form is Cleary & Monaghan's (1999, J. Comput. Phys.
// 148, 227-264), Brookshaw's (1985) second derivative with the conductivities' harmonic mean,
//
//   (div (k grad T) / rho)_a = sum_b 4 m_b k_a k_b / (rho_a rho_b (k_a + k_b)) (T_a - T_b) F_ab,
//   F_ab = x_ab . grad_a W_ab / (r_ab^2 + eta^2),
//
// here for div (kappa grad C) (times rho_a) with k = kappa on both sides (the mean 2 kappa) and m_b / rho_b
// = V, every particle's volume, explicit in time:
//
//   C_a^{n+1} = C_a^n + dt sum_b 2 kappa V (C_a^n - C_b^n) F_ab
//
// at the positions x^n, over the fluid neighbours b inside the support (eta^2 = 0.01 h^2, as the viscous
// term's). F_ab = F_ba (x_ab . grad_a W_ab = r_ab dW/dr is a function of r_ab alone), so the volume V C
// flowing from a to b is exactly minus what flows from b to a: sum_a V C_a, and the dense mass rho_dense
// sum_a V C_a, are conserved to the round-off of the sums.
//
// Walls pass nothing: wall particles are not in the sum. A wall line is a mirror instead (the method of
// images for a zero-flux wall, C even across it): for a fluid particle a within the support of a wall, each
// fluid neighbour b adds its image through that wall line (and through both lines of a corner), F taken at
// the image's distance, r^2 = (d_a + d_b)^2 + (the pair's offset along the wall)^2 with d the distances to
// the line. An image term exchanges C between a and b too, symmetric in a and b, so the sum stays
// conservative; it restores the part of the support the wall cuts off, without which the first rows beside
// a wall would diffuse along it at about half the rate. A wall particle keeps the C of the fluid it was laid
// out beside (its phase).
//
// The particle's reference density, mass and viscosity are then the mixture's (MixtureConstants): rho0_a =
// C_a rho_dense + (1 - C_a) rho_ambient, m_a = rho0_a V, mu_a = C_a mu_dense + (1 - C_a) mu_ambient, set at
// each neighbour build and after each step for the owned particles and the ghosts; the PPE's pair densities,
// the buoyancy and the pressure gradient read them. Its phase is C_a >= 1/2 (0, dense; else 1, ambient): the
// front, the nose and the snapshots' phase take the dense fluid where it makes half the volume, as the
// LES's front takes the cells' fraction 1/2. A particle carries its C as it moves, the shifting's
// displacement included (as it carries its phase without the effect).
//
// The update is explicit (C^n throughout the step, C^{n+1} committed with it, so a failed step repeats from
// C^n). It is a convex combination of C_a and its neighbours' C_b, so C stays in [0, 1], while the weight
// dt sum_b 2 kappa V |F_ab| <= 1. Over the lattice (images included beside a wall) 2 kappa V sum_b |F_ab|
// is 4.3 kappa / h^2 for the cubic spline at h = 1.3 dx (4.5 and 5.2 for Wendland's C2 at 1.3 and 1.6 dx),
// and the step is held to dt <= 0.125 h^2 / kappa (the viscous term's rule for the same operator), a weight
// of 0.54-0.65; the largest weight a step gave is in summary.json (sph_diffusion_weight_max).
#include "common/log.hpp"
#include "sph/effects.hpp"
#include <algorithm>
#include <cmath>

namespace dcflow::sph {

void MixtureConstants(SphState &s) {
  const Scene &sc = *s.scene;
  const Particles &P = s.P;
  Context &c = s.ctx;
  const bool viscous = sc.effects.Has("viscosity");
  for (PetscInt a = 0; a < P.n_all; ++a) {
    const double f = P.c[a];
    c.rho0[a] = f * sc.dense.rho + (1 - f) * sc.ambient.rho, c.mass[a] = c.rho0[a] * c.V;
    c.mu[a] = viscous ? f * sc.dense.Mu() + (1 - f) * sc.ambient.Mu() : 0.0;
  }
}

namespace {

class Diffusion : public SphEffect {
public:
  const char *Name() const override { return "diffusion"; }
  PetscErrorCode SetUp(SphState &s) override {
    PetscFunctionBeginUser;
    DcCheckInput(!s.scene->Void(),
                 "option -ambient_rho 0: effect diffusion mixes the dense fluid with the ambient's particles "
                 "(method sph needs -ambient_rho > 0)");
    kappa_ = s.scene->kappa;
    s.P.carry_c = true; // before the particles are laid out (sph_method.cpp sets C from the phase)
    PetscCall(LogEvent("Diffusion", &ev_));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  // C^{n+1} of the owned fluid particles from C^n at x^n (the ghosts' C is the owners'), into cn_; the
  // velocities are not touched.
  PetscErrorCode Predict(SphState &s, double dt, std::vector<double> &, std::vector<double> &) override {
    PetscFunctionBeginUser;
    PetscCall(PetscLogEventBegin(ev_, 0, 0, 0, 0));
    const Particles &P = s.P;
    const NeighbourList &nl = s.nl;
    const Kernel &K = *s.kernel;
    const Scene &sc = *s.scene;
    const double support = K.Support(), coef = 2 * kappa_ * s.ctx.V * dt, eta2 = s.ctx.eta2;
    // F as a function of r^2 alone (x_ab . grad_a W_ab = r dW/dr), so that F_ab and F_ba are the same bits.
    auto F = [&](double r2) {
      if (r2 >= support * support) return 0.0;
      const double r = std::sqrt(r2);
      return K.DWdr(r) * r / (r2 + eta2);
    };
    // Distances to the four wall lines (positive inside); a side that is no wall has no image.
    auto dist = [&](PetscInt q, double d[4]) {
      d[Left] = P.x[q], d[Right] = sc.lx - P.x[q], d[Bottom] = P.y[q], d[Top] = sc.ly - P.y[q];
    };
    cn_.assign(P.c.begin(), P.c.begin() + P.n_own);
    step_weight_ = 0;
    for (PetscInt a = 0; a < P.n_own; ++a) {
      if (P.kind[a] != FluidParticle) continue;
      double da[4], db[4];
      dist(a, da);
      bool near[4], any = false;
      for (int k = 0; k < 4; ++k) near[k] = s.ctx.wall[k] && da[k] < support, any = any || near[k];
      double sum = 0, weight = 0;
      for (int k = nl.offset[a]; k < nl.offset[a + 1]; ++k) {
        const int b = nl.index[k];
        if (P.kind[b] != FluidParticle) continue;
        const double xab = P.x[a] - P.x[b], yab = P.y[a] - P.y[b], r2 = xab * xab + yab * yab;
        if (r2 >= support * support) continue; // its images lie farther still
        double f = F(r2);
        if (any) { // b's images through the walls near a (and through both walls of a corner)
          dist(b, db);
          for (int kx : {Left, Right}) {
            if (!near[kx]) continue;
            const double X = da[kx] + db[kx];
            f += F(X * X + yab * yab);
            for (int ky : {Bottom, Top})
              if (near[ky]) f += F(X * X + (da[ky] + db[ky]) * (da[ky] + db[ky]));
          }
          for (int ky : {Bottom, Top})
            if (near[ky]) f += F(xab * xab + (da[ky] + db[ky]) * (da[ky] + db[ky]));
        }
        sum += f * (P.c[a] - P.c[b]), weight -= f;
      }
      cn_[a] = P.c[a] + coef * sum;
      step_weight_ = std::max(step_weight_, coef * weight);
    }
    PetscCall(PetscLogEventEnd(ev_, 0, 0, 0, 0));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscErrorCode StableDt(SphState &s, DtLimit *lim) override {
    lim->Min(0.125 * s.h * s.h / kappa_, "diffusion");
    return PETSC_SUCCESS;
  }
  // The step is accepted: C^{n+1} (owned, then the ghosts from their owners), the phase and the mixture's
  // constants from it.
  PetscErrorCode Commit(SphState &s) override {
    PetscFunctionBeginUser;
    PetscCall(PetscLogEventBegin(ev_, 0, 0, 0, 0));
    Particles &P = s.P;
    for (PetscInt a = 0; a < P.n_own; ++a) P.c[a] = cn_[a];
    PetscCall(P.Refresh(P.c));
    for (PetscInt a = 0; a < P.n_all; ++a)
      if (P.kind[a] == FluidParticle) P.phase[a] = P.c[a] >= 0.5 ? 0 : 1;
    MixtureConstants(s);
    double w;
    PetscCallMPI(MPI_Allreduce(&step_weight_, &w, 1, MPI_DOUBLE, MPI_MAX, P.comm));
    weight_max_ = std::max(weight_max_, w);
    PetscCall(PetscLogEventEnd(ev_, 0, 0, 0, 0));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  void Fields(const SphState &s, std::vector<ParticleField> *f) const override {
    f->push_back({"c", "1", std::vector<double>(s.P.c.begin(), s.P.c.begin() + s.P.n_own)});
  }
  // C itself is particle state (sph_method.cpp's checkpoint carries it with the particles); the run's
  // largest weight goes with it, so that a restarted run reports the whole run's.
  PetscErrorCode Checkpoint(PetscViewer h5) const override {
    PetscFunctionBeginUser;
    PetscCall(PetscViewerHDF5WriteAttribute(h5, "/", "sph_diffusion_weight_max", PETSC_REAL, &weight_max_));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscErrorCode Restart(PetscViewer h5) override {
    PetscFunctionBeginUser;
    PetscCall(
        PetscViewerHDF5ReadAttribute(h5, "/", "sph_diffusion_weight_max", PETSC_REAL, NULL, &weight_max_));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  void Describe(Json *j) const override {
    j->Str("sph_diffusion", "Cleary & Monaghan (1999) pairwise Laplacian of the dense fraction c, explicit, "
                            "zero-flux walls; phase dense where c >= 1/2");
    j->Num("sph_diffusion_kappa", kappa_).Num("sph_diffusion_weight_max", weight_max_);
  }

private:
  double kappa_ = 0;
  std::vector<double> cn_; // C^{n+1} of the owned particles, committed with the step
  double step_weight_ = 0; // this rank's largest dt sum_b 2 kappa V |F_ab| of the step (<= 1: bounded)
  double weight_max_ = 0;  // the run's, over every rank
  PetscLogEvent ev_ = 0;
};

} // namespace

std::unique_ptr<SphEffect> DiffusionCreate() {
  return std::make_unique<Diffusion>();
}

} // namespace dcflow::sph
