// The rooms of an ISPH step (Ghasemi et al. 2010 section 2-1), in the order the step calls them
// (sph_method.cpp), one file each with its equations in the file head:
//   search.cpp            neighbour lists, migration and halo; the per-particle constants
//   (effects.hpp)         predict: u~ = u + dt (g + viscous + capillary)              (eqs. 1-3), x~ (eq. 4)
//   continuity.cpp        rho~ and the free surface at x~                                          (eq. 5)
//   kernel_correction.cpp the Bonet-Lok kernel-gradient correction at x~ (when a room needs it)
//   pressure.cpp          the PPE: rows, solve (assembled or explicit), level                   (eqs. 6-7)
//   correct.cpp           the pressure gradient, u^{n+1} and x^{n+1}                         (eqs. 8-11)
//   shifting.cpp          particle shifting
//   walls.cpp             the wall particles' rows, pressures and partners; the guard
// Each room reads its own options (SetFromOptions, before the scene is known) and takes the scene's
// defaults in SetUp; each has its own -log_view event.
#pragma once
#include "common/method.hpp"
#include "sph/state.hpp"
#include <string>

namespace dcflow::sph {

class Search {
public:
  PetscErrorCode SetFromOptions(SphState &s);
  PetscErrorCode SetUp(SphState &s);
  // Migrates the owned particles and builds the lists where they are now; ok = false with a message when a
  // particle left the box.
  PetscErrorCode Rebuild(SphState &s, bool *ok, std::string *what);
  // The halo, the per-particle constants, the lists and the wall partners of the owned particles as placed.
  PetscErrorCode BuildLists(SphState &s);
  // The largest distance of an owned (x, y) from its position at the last build, over every rank.
  PetscErrorCode MaxDisplacement(const SphState &s, const std::vector<double> &x,
                                 const std::vector<double> &y, double *d) const;
  // -sph_check_neighbours: counts the pairs inside the support at x~ that the lists miss.
  PetscErrorCode Check(SphState &s);
  void Describe(Json *j) const;
  PetscInt every = 20;           // -sph_search_every
  PetscBool check = PETSC_FALSE; // -sph_check_neighbours
  PetscInt since_build = 0, rebuilds = 0, missed = 0;
  bool rebuild_next = true;
  std::vector<double> xb, yb; // the owned positions at the last build

private:
  PetscLogEvent ev_ = 0;
};

class Continuity {
public:
  PetscErrorCode SetFromOptions();
  // rho~ (owned and ghosts), the PPE source, the pair geometry and the support lists at x~; the free-surface
  // rows (owned and ghosts). dt_stable: the step's stable limit (the residual time under a fixed -dt).
  PetscErrorCode Run(SphState &s, double dt, double dt_stable, double *rho_err, PetscInt *n_surface);
  void Describe(Json *j) const;
  double threshold = 1.5;    // -sph_free_surface
  double residual_time = -1; // -sph_residual_time (-1: auto)
  bool fixed_dt = false;     // a fixed -dt (the auto residual time is then the stable step)

private:
  PetscLogEvent ev_ = 0;
};

// Bonet & Lok (1999): the inverse of the moment matrix sum_b V grad W_ab (x_b - x_a) of each owned particle
// at x~, into s.corr and s.corr_det.
PetscErrorCode KernelCorrection(SphState &s);

class Pressure {
public:
  PetscErrorCode SetFromOptions();
  // p_level: the mean fluid pressure at the start (a closed box keeps it). Sets the PPE solver up.
  PetscErrorCode SetUp(SphState &s, double p_level);
  // The wall rows, the PPE's rows, its solve (into s.pn, from the last pressure) and the level.
  PetscErrorCode Solve(SphState &s, double dt, PetscInt *its, double *residual, bool *ok, std::string *what);
  void Describe(Json *j) const;
  Ppe ppe;
  PetscBool lapcorr = PETSC_FALSE; // -sph_laplacian_correction
  double lapcorr_limit = 0.5;
  PetscBool relevel = PETSC_FALSE, relevel_set = PETSC_FALSE; // -sph_pressure_level

private:
  double p_level_ = 0;
  PetscLogEvent ev_ = 0;
  PetscErrorCode Pin(SphState &s, bool *pinned);
  PetscErrorCode Rows(SphState &s, double dt, bool pinned);
  PetscErrorCode Level(SphState &s);
};

class Correct {
public:
  PetscErrorCode SetFromOptions(SphState &s);
  PetscErrorCode SetUp(SphState &s);
  // u^{n+1}, x^{n+1} of the owned particles into s.un, s.vn, s.xn, s.yn; the largest speed and acceleration
  // and the wall crossings the guard undid (this rank's).
  PetscErrorCode Run(SphState &s, double dt, double *umax, double *amax, PetscInt *crossings);
  void Describe(Json *j) const;
  void Define(Definition *d) const;
  PetscBool kernel_correction = PETSC_TRUE; // -sph_gradient_correction
  enum NegativePressure : PetscInt { Keep = 0, Clip = 1 } negp = Keep;
  PetscBool negp_set = PETSC_FALSE;

private:
  PetscLogEvent ev_ = 0;
};

const char *GradientName(Gradient g); // -sph_pressure_gradient's names

class Shifting {
public:
  PetscErrorCode SetFromOptions();
  PetscErrorCode SetUp();
  PetscErrorCode Run(SphState &s, double dt);
  void Describe(Json *j) const;
  double coefficient = 2.0; // -sph_shift

private:
  PetscLogEvent ev_ = 0;
};

// walls.cpp
// The outer wall layers' partners in the first layer (s.partner), at each build.
PetscErrorCode WallPartners(SphState &s);
// The wall particles' rows of the PPE (owned and ghosts) after the fluid's, and the given pressures of the
// outer layers (s.sys.fixed).
PetscErrorCode WallRows(SphState &s);
// A fluid particle must never cross a wall: reflects particle a's new position back and stops its normal
// motion. Returns the number of walls it had crossed.
int WallGuard(SphState &s, PetscInt a);

} // namespace dcflow::sph
