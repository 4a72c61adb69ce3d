#include "sph/halo.hpp"
#include <algorithm>
#include <cmath>

namespace dcflow::sph {

PetscErrorCode Halo::Build(MPI_Comm comm, const double box[4], double radius, PetscInt n, const double *x,
                           const double *y, double period) {
  PetscMPIInt size, rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  std::vector<double> boxes(4 * size);
  PetscCallMPI(MPI_Allgather(box, 4, MPI_DOUBLE, boxes.data(), 4, MPI_DOUBLE, comm));
  PetscCheck(period == 0 || period > 2 * radius, comm, PETSC_ERR_ARG_OUTOFRANGE,
             "periodic halo: the period %g must exceed twice the search radius %g", period, radius);
  // Owned particles each rank needs, in rank order, as (index, shift -1, 0 or +1 periods).
  std::vector<std::vector<PetscInt>> send(size);
  const int smax = period > 0 ? 1 : 0;
  for (PetscInt p = 0; p < n; ++p)
    for (PetscMPIInt r = 0; r < size; ++r)
      for (int sh = -smax; sh <= smax; ++sh) {
        if (r == rank && sh == 0) continue;
        const double *b = &boxes[4 * r], xp = x[p] + sh * period;
        const double dx = std::max({0.0, b[0] - xp, xp - b[2]}),
                     dy = std::max({0.0, b[1] - y[p], y[p] - b[3]});
        if (dx * dx + dy * dy < radius * radius) send[r].push_back(p), send[r].push_back(sh);
      }
  std::vector<PetscMPIInt> scount(size), rcount(size), sdispl(size + 1, 0), rdispl(size + 1, 0);
  for (PetscMPIInt r = 0; r < size; ++r) scount[r] = (PetscMPIInt)send[r].size();
  PetscCallMPI(MPI_Alltoall(scount.data(), 1, MPI_INT, rcount.data(), 1, MPI_INT, comm));
  for (PetscMPIInt r = 0; r < size; ++r)
    sdispl[r + 1] = sdispl[r] + scount[r], rdispl[r + 1] = rdispl[r] + rcount[r];
  std::vector<PetscInt> sbuf(sdispl[size]), rbuf(rdispl[size]);
  for (PetscMPIInt r = 0; r < size; ++r) std::copy(send[r].begin(), send[r].end(), sbuf.begin() + sdispl[r]);
  PetscCallMPI(MPI_Alltoallv(sbuf.data(), scount.data(), sdispl.data(), MPIU_INT, rbuf.data(), rcount.data(),
                             rdispl.data(), MPIU_INT, comm));
  nghost_ = rdispl[size] / 2;
  std::vector<PetscSFNode> remote(nghost_);
  shift_.assign(smax ? nghost_ : 0, 0.0);
  for (PetscMPIInt r = 0; r < size; ++r)
    for (PetscMPIInt k = rdispl[r] / 2; k < rdispl[r + 1] / 2; ++k) {
      remote[k].rank = r, remote[k].index = rbuf[2 * k];
      if (smax) shift_[k] = (double)rbuf[2 * k + 1] * period;
    }
  PetscCall(PetscSFDestroy(&sf_));
  PetscCall(PetscSFCreate(comm, &sf_));
  PetscCall(PetscSFSetGraph(sf_, n, nghost_, NULL, PETSC_COPY_VALUES, remote.data(), PETSC_COPY_VALUES));
  PetscCall(PetscSFSetUp(sf_));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Halo::Bcast(const double *owned, double *ghost, int bs) const {
  MPI_Datatype unit;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Type_contiguous(bs, MPI_DOUBLE, &unit));
  PetscCallMPI(MPI_Type_commit(&unit));
  PetscCall(PetscSFBcastBegin(sf_, unit, owned, ghost, MPI_REPLACE));
  PetscCall(PetscSFBcastEnd(sf_, unit, owned, ghost, MPI_REPLACE));
  PetscCallMPI(MPI_Type_free(&unit));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Halo::BcastInt(const PetscInt *owned, PetscInt *ghost) const {
  PetscFunctionBeginUser;
  PetscCall(PetscSFBcastBegin(sf_, MPIU_INT, owned, ghost, MPI_REPLACE));
  PetscCall(PetscSFBcastEnd(sf_, MPIU_INT, owned, ghost, MPI_REPLACE));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Halo::ReduceAdd(const double *ghost, double *owned, int bs) const {
  PetscFunctionBeginUser;
  // MPI_SUM needs a basic type: reduce component by component through a strided copy.
  if (bs == 1) {
    PetscCall(PetscSFReduceBegin(sf_, MPI_DOUBLE, ghost, owned, MPI_SUM));
    PetscCall(PetscSFReduceEnd(sf_, MPI_DOUBLE, ghost, owned, MPI_SUM));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscInt nroots;
  PetscCall(PetscSFGetGraph(sf_, &nroots, NULL, NULL, NULL));
  std::vector<double> g(nghost_), o(nroots);
  for (int c = 0; c < bs; ++c) {
    for (PetscInt k = 0; k < nghost_; ++k) g[k] = ghost[k * bs + c];
    for (PetscInt k = 0; k < nroots; ++k) o[k] = owned[k * bs + c];
    PetscCall(PetscSFReduceBegin(sf_, MPI_DOUBLE, g.data(), o.data(), MPI_SUM));
    PetscCall(PetscSFReduceEnd(sf_, MPI_DOUBLE, g.data(), o.data(), MPI_SUM));
    for (PetscInt k = 0; k < nroots; ++k) owned[k * bs + c] = o[k];
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace dcflow::sph
