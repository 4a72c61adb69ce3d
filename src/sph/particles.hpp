// The particles of the ISPH method: a DMSwarm (DMSWARM_PIC) over a DMDA cell DM that owns the parallel
// decomposition, plus contiguous working arrays for the owned particles followed by their ghosts.
//
// The swarm is the store of record at every re-partition: the owned state is written into its fields,
// DMSwarmMigrate sends each particle to the rank owning its cell, and the global count is checked
// (PETSc 3.18's migration deletes what it cannot place, silently: docs/petsc_notes.md). The owned particles
// are then sorted by (cell, global id), which makes the order, and so every sum, independent of the history:
// a restarted run repeats an unbroken one bit for bit. Ghosts (owned particles of other ranks within the
// search radius of this rank's particles) come from the PetscSF halo of halo.hpp.
#pragma once
#include "sph/halo.hpp"
#include <petscdmda.h>
#include <petscdmswarm.h>
#include <cmath>
#include <string>
#include <vector>

namespace dcflow::sph {

// What a particle is: fluid, or a fixed wall particle behind one side of the box (Side + 1).
enum Kind : PetscInt { FluidParticle = 0, WallLeft = 1, WallRight = 2, WallBottom = 3, WallTop = 4 };

struct ParticleBox {
  double x0, y0, x1, y1; // every particle must stay inside (the cell DM's extent)
};

class Particles {
public:
  ~Particles() { (void)Destroy(); }
  PetscErrorCode Destroy();
  // Creates the cell DM over box with cells at least radius wide, split in x between the ranks so that each
  // gets about the same number of the given (global, identical on every rank) particle x positions, and the
  // swarm; the particles themselves come with Set().
  PetscErrorCode Create(MPI_Comm comm, const ParticleBox &box, double radius,
                        const std::vector<double> &all_x);
  // Replaces the owned particles (any rank may hold any; Migrate() places them).
  void SetOwned(PetscInt n) {
    n_own = n_all = n;
    for (auto *f : Reals()) f->resize(n);
    for (auto *f : Ints()) f->resize(n);
  }
  // Sends every owned particle to the rank of its cell; fails (ok = false) with a message when a particle is
  // outside the box or the global count changed.
  PetscErrorCode Migrate(bool *ok, std::string *what);
  // The owned particles kept where and as they are (a restart on the rank count that wrote them, in its
  // order): numbered for the PPE as after a migration.
  PetscErrorCode Adopt();
  // Rebuilds the halo for the current owned positions and fills the ghosts of every state field.
  PetscErrorCode BuildHalo(double radius);
  // Owned values of f to the ghost slots (f has n_all entries).
  PetscErrorCode Refresh(std::vector<double> &f) const;
  PetscErrorCode Refresh(std::vector<double> &f, std::vector<double> &g) const; // two at once
  PetscErrorCode RefreshInt(std::vector<PetscInt> &f) const;
  // Positions (x, y) to the ghost slots, with a ghost's periodic shift added to its x.
  PetscErrorCode RefreshPositions(std::vector<double> &x, std::vector<double> &y) const;
  // Whether x lies in this rank's columns of cells (to place the initial particles near their owner).
  bool InMyColumns(double xp) const {
    const PetscInt i = (PetscInt)std::floor((xp - box.x0) / wx_);
    return (i >= c0_ || c0_ == 0) && (i < c1_ || last_);
  }
  PetscInt NumGhosts() const { return n_all - n_own; }
  PetscInt Global() const { return n_global; }
  PetscInt RowOffset() const { return row_offset; }

  MPI_Comm comm = MPI_COMM_NULL;
  PetscInt n_own = 0, n_all = 0, n_global = 0, row_offset = 0;
  // State (owned, then ghosts).
  std::vector<double> x, y, u, v, p;
  std::vector<PetscInt> phase, kind, gid;
  std::vector<PetscInt> row; // global row of the PPE matrix: row_offset + owned index, sent to ghosts
  // Effect diffusion's dense fraction (diffusion.cpp), carried only when carry_c is set before Create(): it
  // then migrates, sorts and reaches the ghosts with the state; without the effect it stays empty.
  std::vector<double> c;
  bool carry_c = false;
  // The owned state (x, y, u, v, p: 5 a particle) kept at the start of a step that passes a snapshot time,
  // which interpolates from it; while `keep` is set it migrates and sorts with its particle.
  std::vector<double> kept;
  bool keep = false;
  void Keep() {
    keep = true, kept.resize(5 * n_own);
    for (PetscInt a = 0; a < n_own; ++a)
      kept[5 * a] = x[a], kept[5 * a + 1] = y[a], kept[5 * a + 2] = u[a], kept[5 * a + 3] = v[a],
               kept[5 * a + 4] = p[a];
  }
  void Release() { keep = false, kept.clear(); }
  ParticleBox box{};
  // Periodic in x with this period (0: not): Migrate() first wraps the owned x into [0, period) and the halo
  // sends the particles near one end to the other, shifted. Between two migrations an owned x may drift past
  // an end by less than half the neighbour skin; its ghosts stay consistent with it.
  double period = 0;
  PetscInt migrations = 0;

private:
  DM cells_ = nullptr, swarm_ = nullptr;
  Halo halo_;
  double cell_ = 0, wx_ = 1;
  PetscInt c0_ = 0, c1_ = 0;
  bool last_ = true;
  std::vector<std::vector<double> *> Reals() {
    if (carry_c) return {&x, &y, &u, &v, &p, &c};
    return {&x, &y, &u, &v, &p};
  }
  std::vector<std::vector<PetscInt> *> Ints() { return {&phase, &kind, &gid, &row}; }
  void SortOwned();
  // Adds each ghost's periodic shift to its x (px: the ghost slots just refreshed from the owners' x).
  void ShiftGhostX(std::vector<double> &px) const {
    for (PetscInt k = 0; period > 0 && k < n_all - n_own; ++k) px[n_own + k] += halo_.Shift(k);
  }
  PetscErrorCode SwarmCopy(bool to_swarm);
};

} // namespace dcflow::sph
