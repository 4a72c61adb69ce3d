// The ghost-particle halo of the parallel SPH (PETSc 3.18's DMSwarm has none, docs/petsc_notes.md): every
// owned particle closer than the search radius to another rank's region is sent there as a ghost. One PetscSF
// with the owned particles as roots and the ghost slots as leaves: Bcast refreshes ghosts from their owners,
// Reduce (MPI_SUM) returns what ghosts accumulated (pair contributions) to the owners. Rank regions are boxes
// (the cell DMDA's ownership), gathered once per build; counts and indices go through one MPI_Alltoall(v).
// Periodic in x (period > 0): a particle within the radius of a rank's box shifted by +-period is sent there
// too (to its own rank as well), and the ghost's x is the owner's plus that shift (Shift()).
#pragma once
#include "common/compat.hpp"
#include <petscsf.h>
#include <vector>

namespace dcflow::sph {

class Halo {
public:
  ~Halo() { (void)Destroy(); }
  PetscErrorCode Destroy() { return PetscSFDestroy(&sf_); }
  // box = this rank's region {x0, y0, x1, y1}; x, y = the n owned particles; period = the length of a
  // periodic x direction (0: none; it must exceed twice the radius, so that no particle is a ghost twice on
  // one rank).
  PetscErrorCode Build(MPI_Comm comm, const double box[4], double radius, PetscInt n, const double *x,
                       const double *y, double period = 0);
  PetscInt NumGhosts() const { return nghost_; }
  // The x shift of ghost k (0, or +-period across a periodic boundary).
  double Shift(PetscInt k) const { return shift_.empty() ? 0.0 : shift_[k]; }
  // Owned data (bs values per particle) to the ghost slots (bs values per ghost).
  PetscErrorCode Bcast(const double *owned, double *ghost, int bs) const;
  PetscErrorCode BcastInt(const PetscInt *owned, PetscInt *ghost) const;
  // Ghost contributions added into their owners' values.
  PetscErrorCode ReduceAdd(const double *ghost, double *owned, int bs) const;

private:
  PetscSF sf_ = nullptr;
  PetscInt nghost_ = 0;
  std::vector<double> shift_; // per ghost; empty without a periodic direction
};

} // namespace dcflow::sph
