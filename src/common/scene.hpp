// The scene layer: physics that any method runs (domain, boundaries, fluids, initial regions, effects, end
// time) and the scales derived from it. Read from the options database; every value validated with a message
// that names the option.
#pragma once
#include "common/checkpoint.hpp"
#include "common/effects.hpp"
#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace dcflow {

enum class Bc { Wall, Slip, Outflow, Open, Periodic };
enum Side { Left = 0, Right = 1, Bottom = 2, Top = 3, Front = 4, Back = 5 }; // front: z = 0, back: z = lz
const char *BcName(Bc b);
const char *SideName(int side);

struct Fluid {
  PetscReal rho = 0, nu = 0; // [kg/m^3], [m^2/s]
  PetscReal Mu() const { return rho * nu; }
};

// A box of dense fluid; in a 3D scene its z range, by default the whole depth.
struct Box {
  PetscReal x0, y0, x1, y1, z0 = -HUGE_VAL, z1 = HUGE_VAL;
  bool Contains(PetscReal x, PetscReal y, PetscReal z = 0) const {
    return x >= x0 && x <= x1 && y >= y0 && y <= y1 && z >= z0 && z <= z1;
  }
};

// A disc of radius r (-dense_circle), or an axis-aligned ellipse with semi-axes r along x and ry along y
// (-dense_ellipse; ry = r for a disc). In a 3D scene a sphere or ellipsoid with centre cz and semi-axis rz
// along z, or, with rz infinite, a cylinder along z through the whole depth.
struct Circle {
  PetscReal cx, cy, r, ry, cz = 0, rz = HUGE_VAL;
  bool Contains(PetscReal x, PetscReal y, PetscReal z = 0) const {
    const PetscReal u = (x - cx) / r, v = (y - cy) / ry, w = (z - cz) / rz;
    return u * u + v * v + w * w <= 1;
  }
};

struct Scene {
  std::string name = "custom";
  PetscReal lx = 0, ly = 0;
  PetscReal lz = 0; // > 0: a 3D scene, z from 0 to lz (-domain_lz); 0: 2D
  std::array<Bc, 6> bc{Bc::Wall, Bc::Wall, Bc::Wall, Bc::Wall, Bc::Wall, Bc::Wall}; // front, back: 3D only
  PetscReal gravity = 0; // [m/s^2], acting in -y; 0 when the gravity effect is not listed
  // [m/s^2], the body force along +x (effect gravity): a tilted channel, or the pressure drop that drives a
  // periodic channel flow (Poiseuille); not balanced by the hydrostatic split of the y part.
  PetscReal gravity_x = 0;
  Fluid dense, ambient; // ambient.rho == 0: void (free surface, nothing above)
  std::vector<Box> dense_regions;
  std::vector<Circle> dense_circles;
  EffectSet effects;
  PetscReal sigma = 0, kappa = 0; // surface tension [N/m], diffusivity [m^2/s]
  PetscReal t_end = 0;
  // Initial velocity: none (rest) or the Taylor-Green vortex u = U0 sin(pi x/L) cos(pi y/L),
  // v = -U0 cos(pi x/L) sin(pi y/L) on a square box of side L with slip walls (an exact Navier-Stokes
  // solution whose kinetic energy decays as exp(-4 pi^2 nu t / L^2)).
  enum class InitialFlow { None, TaylorGreen } initial_flow = InitialFlow::None;
  PetscReal initial_u0 = 0;
  // -dense_region_perturb [m], 3D: the x faces of the boxes that lie inside the domain (a lock's gate) move
  // along x by region_perturb * GateShape(z). 0: flat faces.
  PetscReal region_perturb = 0;
  // A spanwise shape of largest magnitude 1 and mean 0 over the depth: spanwise Fourier modes 1..8 of equal
  // amplitude and fixed pseudo-random phases (the same on every machine and rank count).
  PetscReal GateShape(PetscReal z) const;

  // Derived scales (docs/design.md): H, g' = g (rho_d - rho_a)/rho_a (g for a void ambient), t0 = sqrt(H/g');
  // dam-break scales (ambient >= 100x lighter): column width a, T = t sqrt(2 g / a).
  PetscReal H = 0, gprime = 0, t0 = 0, column_width = 0, T_scale = 0;

  bool Void() const { return ambient.rho == 0; }
  bool PeriodicX() const { return bc[Left] == Bc::Periodic; }
  bool PeriodicY() const { return bc[Bottom] == Bc::Periodic; }
  bool PeriodicZ() const { return ThreeD() && bc[Front] == Bc::Periodic; }
  bool ThreeD() const { return lz > 0; }
  int Sides() const { return ThreeD() ? 6 : 4; } // the entries of bc that are sides of the domain
  // Wavenumber of -initial_flow taylor_green: one vortex between slip walls, a period of four between
  // periodic sides.
  double TaylorGreenK() const { return (PeriodicX() ? 2 : 1) * M_PI / lx; }
  bool TwoPhase() const { return effects.Has("interface") || effects.Has("diffusion"); }
  // Dense fraction (0 or 1) at a point: inside any dense region.
  bool InDense(PetscReal x, PetscReal y, PetscReal z = 0) const;
};

// Reads and validates the scene options (prints their -help).
PetscErrorCode SceneFromOptions(Scene *scene);
// The scene's part of a run's definition (checkpoint.hpp): its name and every physical value.
void SceneDefine(const Scene &scene, Definition *def);

} // namespace dcflow
