// Neighbour search of the ISPH (paper section 2-1: the lists rebuilt every 50 steps): a list per owned
// particle of every particle within the kernel support plus a skin (-sph_skin spacings), rebuilt every
// -sph_search_every steps, or sooner when the step could carry a particle past half the skin (the step
// checks before it predicts and again after). A rebuild migrates the owned particles to the ranks of their
// cells (DMSwarm), refreshes the halo (PetscSF) and the per-particle constants, and finds the outer wall
// layers' partners.
#include "common/log.hpp"
#include "common/options.hpp"
#include "sph/effects.hpp"
#include "sph/rooms.hpp"
#include <algorithm>
#include <cmath>
#include <set>

namespace dcflow::sph {

PetscErrorCode Search::SetFromOptions(SphState &s) {
  PetscFunctionBeginUser;
  PetscCall(OptionCheckReal("-sph_skin"));
  PetscCall(OptionCheckInt("-sph_search_every"));
  PetscOptionsBegin(PETSC_COMM_WORLD, NULL, "ISPH neighbour search", "SPH");
  PetscCall(PetscOptionsInt("-sph_search_every",
                            "Rebuild the neighbour lists at least every N steps (paper: 50); sooner when a "
                            "particle moved half the skin",
                            "", every, &every, NULL));
  PetscCall(
      PetscOptionsReal("-sph_skin",
                       "Neighbour-list skin beyond the kernel support, in particle spacings; the adaptive "
                       "step keeps every particle within half of it (-sph_cfl 0.4 needs 1.3 to be the "
                       "bound)",
                       "", s.skin, &s.skin, NULL));
  PetscCall(
      PetscOptionsBool("-sph_check_neighbours",
                       "Check every step that the lists hold every pair inside the support (brute force)", "",
                       check, &check, NULL));
  PetscOptionsEnd();
  DcCheckInput(every >= 1, "option -sph_search_every: %d must be >= 1", (int)every);
  DcCheckInput(s.skin >= 0 && s.skin <= 4, "option -sph_skin: %.6g must be in [0, 4]", s.skin);
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Search::SetUp(SphState &s) {
  PetscFunctionBeginUser;
  PetscCall(LogEvent("NbrSearch", &ev_));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Search::Rebuild(SphState &s, bool *ok, std::string *what) {
  PetscFunctionBeginUser;
  s.P.SetOwned(s.P.n_own); // drop the ghosts: the owned state is what migrates
  PetscCall(s.P.Migrate(ok, what));
  if (!*ok) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(BuildLists(s));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Search::BuildLists(SphState &s) {
  PetscFunctionBeginUser;
  Particles &P = s.P;
  PetscCall(P.BuildHalo(s.Radius()));
  // The density, mass and viscosity of each particle (owned and ghosts) from its phase: the particles are
  // incompressible, so these are the phase's at every step (eq. 5 measures the compression a step would
  // cause, and the PPE removes it). Under effect diffusion, from its dense fraction (the fluids mixed).
  const Scene &sc = *s.scene;
  Context &c = s.ctx;
  c.rho0.resize(P.n_all), c.mass.resize(P.n_all), c.mu.resize(P.n_all);
  const bool viscous = sc.effects.Has("viscosity");
  if (P.carry_c)
    MixtureConstants(s);
  else
    for (PetscInt a = 0; a < P.n_all; ++a) {
      const Fluid &f = P.phase[a] == 0 ? sc.dense : sc.ambient;
      c.rho0[a] = f.rho, c.mass[a] = f.rho * c.V, c.mu[a] = viscous ? f.Mu() : 0.0;
    }
  PetscCall(PetscLogEventBegin(ev_, 0, 0, 0, 0));
  BuildNeighbours(P.x, P.y, (int)P.n_own, s.Radius(), P.box.x0, P.box.y0, P.box.x1, P.box.y1, &s.nl);
  PetscCall(PetscLogEventEnd(ev_, 0, 0, 0, 0));
  PetscCall(WallPartners(s));
  xb.assign(P.x.begin(), P.x.begin() + P.n_own);
  yb.assign(P.y.begin(), P.y.begin() + P.n_own);
  for (auto *f : {&s.us, &s.vs, &s.xs, &s.ys, &s.rhot, &s.pn, &s.un, &s.vn, &s.xn, &s.yn})
    f->assign(P.n_all, 0.0);
  since_build = 0, rebuild_next = false, ++rebuilds;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Search::MaxDisplacement(const SphState &s, const std::vector<double> &x,
                                       const std::vector<double> &y, double *d) const {
  PetscFunctionBeginUser;
  double m = 0;
  for (PetscInt a = 0; a < s.P.n_own; ++a)
    m = std::max(m, (x[a] - xb[a]) * (x[a] - xb[a]) + (y[a] - yb[a]) * (y[a] - yb[a]));
  m = std::sqrt(m);
  PetscCallMPI(MPI_Allreduce(&m, d, 1, MPI_DOUBLE, MPI_MAX, s.P.comm));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Search::Check(SphState &s) {
  PetscFunctionBeginUser;
  const Particles &P = s.P;
  NeighbourList fresh;
  BuildNeighbours(s.xs, s.ys, (int)P.n_own, s.Support(), P.box.x0 - 1, P.box.y0 - 1, P.box.x1 + 1,
                  P.box.y1 + 1, &fresh);
  PetscInt miss = 0;
  for (PetscInt a = 0; a < P.n_own; ++a) {
    std::set<int> have(s.nl.index.begin() + s.nl.offset[a], s.nl.index.begin() + s.nl.offset[a + 1]);
    for (int k = fresh.offset[a]; k < fresh.offset[a + 1]; ++k) miss += have.count(fresh.index[k]) ? 0 : 1;
  }
  PetscInt gm;
  PetscCallMPI(MPI_Allreduce(&miss, &gm, 1, MPIU_INT, MPI_SUM, P.comm));
  missed += gm;
  PetscFunctionReturn(PETSC_SUCCESS);
}

void Search::Describe(Json *j) const {
  j->Int("sph_search_every", every).Int("sph_rebuilds", rebuilds);
}

} // namespace dcflow::sph
