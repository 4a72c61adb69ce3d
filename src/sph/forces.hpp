// The SPH effects that act in the prediction steps of the projection (paper section 2-1), one file each:
//   gravity.cpp    eq. 1  u~ = u + g dt (with the ambient's hydrostatic part removed: -sph_buoyancy)
//   viscosity.cpp  eq. 2  the viscous term in the Cleary / Morris form, walls by Morris et al. (1997)
//   surface_tension.cpp   the continuum surface force of multi-phase SPH (Brackbill et al. 1992, Morris 2000)
// Each reads the particle set through a Context and update the intermediate velocity of the owned fluid.
#pragma once
#include "common/scene.hpp"
#include "sph/kernel.hpp"
#include "sph/neighbours.hpp"
#include "sph/particles.hpp"
#include <algorithm>
#include <cmath>

namespace dcflow::sph {

struct Context {
  const Scene *scene = nullptr;
  Particles *P = nullptr;
  const Kernel *kernel = nullptr;
  const NeighbourList *nl = nullptr;
  std::vector<double> rho0, mass, mu; // per particle (owned and ghosts), from phase and kind
  double V = 0, eta2 = 0, dx = 0, rho_ref = 0;
  double gx = 0;       // the body force along +x (-gravity_x), in full on every fluid particle
  double beta_max = 6; // the cap of Morris et al.'s wall velocity factor (-sph_wall_beta_max)
  bool wall[4] = {false, false, false, false}, noslip[4] = {false, false, false, false};
  bool wall_function = false; // -sph_wall_function loglaw: the no-slip walls' shear from the log law
  // -sph_buoyancy stratified: the reference density as a function of height (bins of bg_dy from y = 0), the
  // initial horizontal mean; empty otherwise (rho_ref at every height).
  std::vector<double> rho_bg;
  double bg_dy = 0;
  double RhoRef(double y) const {
    if (rho_bg.empty()) return rho_ref;
    const long k = (long)std::floor(y / bg_dy);
    return rho_bg[(size_t)std::clamp<long>(k, 0, (long)rho_bg.size() - 1)];
  }
};

// eq. 1: the body force per unit mass on a fluid particle, -g (1 - rho_ref(y_a) / rho0_a) in y (and gx in x).
double GravityAcceleration(const Context &c, PetscInt a);
PetscErrorCode GravityPredict(const Context &c, double dt, std::vector<double> &us, std::vector<double> &vs);

// The pairs of the owned fluid particles inside the support at x^n, in list order, with their kernel
// gradients and r^2: the SGS model and the viscous term of a step walk them both (with the model on, the two
// sums walked the whole list with its skin and evaluated the same gradients twice; the same sums to the bit).
struct SupportPairs {
  std::vector<int> off, b;
  std::vector<double> gx, gy, r2;
};
void BuildSupportPairs(const Context &c, SupportPairs *sp);

// eq. 2-3: u~ += dt sum_b m_b (mu_a + mu_b) u~_ab / (rho_a rho_b (r^2 + eta^2)) x_ab . grad_a W_ab at the
// positions x^n, with the velocities us, vs (owned and ghosts) as they come from eq. 1.
// nut (owned and ghosts; -sph_sgs smagorinsky) adds rho0 nu_t to each particle's mu. sp: the support's pairs
// (BuildSupportPairs), or the whole list when null. With c.wall_function the wall pairs' tangential part
// takes the log law's wall viscosity (viscosity.cpp); nu_wall_max, when given, gets its largest value over
// the owned particles (the molecular nu where all are in the viscous sublayer; 0 without wall pairs).
PetscErrorCode ViscosityPredict(const Context &c, double dt, std::vector<double> &us, std::vector<double> &vs,
                                const std::vector<double> *nut = nullptr, const SupportPairs *sp = nullptr,
                                double *nu_wall_max = nullptr);

// -sph_sgs smagorinsky: nu_t = (cs dx)^2 |S| of the owned fluid particles from the velocities u, v (owned and
// ghosts); zero elsewhere. sp: the support's pairs (BuildSupportPairs), or the whole list when null.
PetscErrorCode SpsEddyViscosity(const Context &c, double cs, const std::vector<double> &u,
                                const std::vector<double> &v, std::vector<double> &nut,
                                const SupportPairs *sp = nullptr);

// Effect surface_tension: u~ += dt sigma kappa n / rho_m at the positions x^n (surface_tension.cpp), with n
// the colour gradient and kappa the curvature, kept in w for the snapshots (kappa of the owned particles,
// 0 without a normal).
struct SurfaceTensionWork {
  // The smoothed colour, its gradient and unit normal (owned and ghosts), the curvature (owned first).
  std::vector<double> colour, nx, ny, ux, uy, kappa;
};
PetscErrorCode SurfaceTensionPredict(const Context &c, double sigma, double dt, std::vector<double> &us,
                                     std::vector<double> &vs, SurfaceTensionWork &w);

} // namespace dcflow::sph
