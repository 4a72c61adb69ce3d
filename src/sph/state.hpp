// What the rooms of an ISPH step share: the particles, their neighbour lists, the per-particle constants, the
// step's intermediate fields and the PPE rows. The method (sph_method.cpp) owns one SphState; each phase of
// the step (one file each, its equation in its head) reads and writes the fields named in its header.
#pragma once
#include "common/scene.hpp"
#include "sph/forces.hpp"
#include "sph/ppe.hpp"
#include <memory>
#include <string>
#include <vector>

namespace dcflow::sph {

// -sph_pressure_gradient: the pressure term of the correction (correct.cpp).
enum class Gradient : PetscInt { Difference = 0, Colagrossi = 1, Symmetric = 2 };
// -sph_wall_pressure: how the walls enter the continuity, the PPE and the gradient (walls.cpp).
enum class WallPressure : PetscInt { Neumann = 0, Dummy = 1 };
// -sph_pair_density: the density of a pair of particles of two phases.
enum class PairDensity : PetscInt { Paper = 0, Mean = 1 };

struct SphState {
  const Scene *scene = nullptr;
  Particles P;
  NeighbourList nl;
  Context ctx;
  std::unique_ptr<Kernel> kernel;
  // The lattice: spacings, particle columns and rows in the box, wall layers; the smoothing length.
  double ex = 0, ey = 0, h = 0;
  PetscInt nx = 0, ny = 0, layers = 3;
  double skin = 1; // -sph_skin, in spacings
  // The scene as the step sees it: gravity along y acts, periodic in x, a free surface (void or open top).
  bool gravity = false, periodic = false, free_surface = false;
  // Method-wide choices (read by the method's SetFromOptions).
  Gradient grad = Gradient::Colagrossi;
  WallPressure wallp = WallPressure::Dummy;
  PairDensity pair_rho = PairDensity::Mean;
  double rho_row =
      1; // -sph_pair_density mean: the PPE rows' scale (the density of the fluid laid out as phase 0)
  // Outer wall layers: the local index of their first-layer partner, else -1 (walls.cpp, at each build).
  std::vector<PetscInt> partner;

  // The step's fields (owned, then ghosts): the predicted velocity and position u~, x~ (eqs. 1-4), the
  // predicted density rho~ (eq. 5), the new pressure, velocity and position; the PPE's source (owned).
  std::vector<double> us, vs, xs, ys, rhot, pn, un, vn, xn, yn, src;
  // Per list entry, at x~: the kernel gradient and F = x_ab . grad W / (r^2 + eta^2) (0 outside the support).
  std::vector<double> pairF, pairGx, pairGy;
  // Per owned particle, its list entries inside the support at x~ (act_k[act_off[a] .. act_off[a + 1])): the
  // later sums of a step walk these only, not the skin's (at a skin of one spacing half the list).
  std::vector<int> act_off, act_k;
  // The kernel-gradient correction of each owned particle at x~ (Bonet & Lok 1999, kernel_correction.cpp):
  // the inverse moment matrix (4 per particle) and its determinant; empty when no phase needs it.
  std::vector<double> corr, corr_det;
  bool need_corr = false;
  PpeSystem sys;

  double Support() const { return kernel->Support(); }
  double Radius() const { return kernel->Support() + skin * ex; }
  bool Fluid(PetscInt a) const { return P.kind[a] == FluidParticle; }
  // -sph_pair_density mean: the density of pair (a, b), the mean of two fluid particles' reference densities
  // (the flux (p_b - p_a) / rho_ab across an interface midway between them is then the acceleration times
  // r_ab, whatever the density ratio). A wall particle (its phase is that of the fluid next to it at the
  // start) takes the fluid particle's, so a wall under a moving interface couples as the fluid on it does,
  // and the matrix stays symmetric. Pairs of equal densities keep eq. 7's coefficient (and the gradient its
  // 1 / rho_a).
  bool CrossPhase(PetscInt a, PetscInt b) const { return Fluid(a) && Fluid(b) && ctx.rho0[a] != ctx.rho0[b]; }
  double PairRho(PetscInt a, PetscInt b) const {
    const bool fa = Fluid(a), fb = Fluid(b);
    if (fa == fb) return 0.5 * (ctx.rho0[a] + ctx.rho0[b]);
    return fa ? ctx.rho0[a] : ctx.rho0[b];
  }
  // Whether wall particle b stands in as fluid particle a's mirror (-sph_wall_pressure neumann).
  bool Mirror(PetscInt b) const { return wallp == WallPressure::Neumann && !Fluid(b); }
  // -sph_wall_pressure neumann: the pressure of wall particle b as fluid particle a sees it, minus p_a
  // (walls.cpp).
  double WallJump(PetscInt a, PetscInt b, double dt) const;
};

} // namespace dcflow::sph
