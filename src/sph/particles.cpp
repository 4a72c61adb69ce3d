#include "sph/particles.hpp"
#include "common/log.hpp"
#include <algorithm>
#include <cmath>
#include <numeric>

namespace dcflow::sph {

PetscErrorCode Particles::Destroy() {
  PetscFunctionBeginUser;
  PetscCall(halo_.Destroy());
  PetscCall(DMDestroy(&swarm_));
  PetscCall(DMDestroy(&cells_));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Particles::Create(MPI_Comm c, const ParticleBox &b, double radius,
                                 const std::vector<double> &all_x) {
  PetscMPIInt size;
  PetscFunctionBeginUser;
  comm = c, box = b;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  const PetscInt ncx = std::max<PetscInt>(2 * size, (PetscInt)std::floor((b.x1 - b.x0) / radius)),
                 ncy = std::max<PetscInt>(2, (PetscInt)std::floor((b.y1 - b.y0) / radius));
  cell_ = radius;
  // Split the cell columns between the ranks so that each holds about as many of the initial particles.
  std::vector<double> count(ncx, 0);
  const double wx = (b.x1 - b.x0) / ncx;
  for (double x : all_x) count[std::clamp((PetscInt)std::floor((x - b.x0) / wx), (PetscInt)0, ncx - 1)] += 1;
  std::vector<PetscInt> lx(size);
  PetscInt start = 0;
  double acc = 0, total = (double)all_x.size();
  for (PetscMPIInt r = 0; r < size; ++r) {
    PetscInt end = start + 1; // at least one column each, and enough left for the remaining ranks
    if (r == size - 1)
      end = ncx;
    else {
      acc += count[start];
      while (end < ncx - (size - 1 - r) && acc + count[end] <= total * (r + 1) / size) acc += count[end++];
    }
    lx[r] = end - start + (r == size - 1 ? 1 : 0); // vertices: the last rank holds the closing one
    start = end;
  }
  PetscCall(DMDACreate2d(comm, DM_BOUNDARY_NONE, DM_BOUNDARY_NONE, DMDA_STENCIL_BOX, ncx + 1, ncy + 1, size,
                         1, 1, 1, lx.data(), NULL, &cells_));
  PetscCall(DMSetUp(cells_));
  {
    PetscMPIInt rank;
    PetscInt xs, xm;
    PetscCallMPI(MPI_Comm_rank(comm, &rank));
    PetscCall(DMDAGetCorners(cells_, &xs, NULL, NULL, &xm, NULL, NULL));
    wx_ = wx, c0_ = xs, c1_ = xs + xm, last_ = rank == size - 1;
  }
  PetscCall(DMDASetUniformCoordinates(cells_, b.x0, b.x1, b.y0, b.y1, 0, 0));
  PetscCall(DMCreate(comm, &swarm_));
  PetscCall(DMSetType(swarm_, DMSWARM));
  PetscCall(DMSetDimension(swarm_, 2));
  PetscCall(DMSwarmSetType(swarm_, DMSWARM_PIC));
  PetscCall(DMSwarmSetCellDM(swarm_, cells_));
  PetscCall(DMSwarmRegisterPetscDatatypeField(swarm_, "velocity", 2, PETSC_REAL));
  PetscCall(DMSwarmRegisterPetscDatatypeField(swarm_, "pressure", 1, PETSC_REAL));
  PetscCall(DMSwarmRegisterPetscDatatypeField(swarm_, "phase", 1, PETSC_INT));
  PetscCall(DMSwarmRegisterPetscDatatypeField(swarm_, "kind", 1, PETSC_INT));
  PetscCall(DMSwarmRegisterPetscDatatypeField(swarm_, "gid", 1, PETSC_INT));
  if (carry_c) PetscCall(DMSwarmRegisterPetscDatatypeField(swarm_, "concentration", 1, PETSC_REAL));
  PetscCall(DMSwarmRegisterPetscDatatypeField(swarm_, "kept", 5, PETSC_REAL)); // filled while keep is set
  PetscCall(DMSwarmFinalizeFieldRegister(swarm_));
  PetscCall(DMSwarmSetLocalSizes(swarm_, 0, 16));
  PetscCall(DMSetUp(swarm_)); // on every rank (docs/petsc_notes.md)
  PetscFunctionReturn(PETSC_SUCCESS);
}

void Particles::SortOwned() {
  const PetscInt n = n_own;
  const PetscInt ncx = std::max<PetscInt>(1, (PetscInt)std::floor((box.x1 - box.x0) / cell_));
  std::vector<PetscInt> key(n), perm(n);
  for (PetscInt a = 0; a < n; ++a) {
    const PetscInt i = std::clamp((PetscInt)std::floor((x[a] - box.x0) / cell_), (PetscInt)0, ncx - 1),
                   j = std::max<PetscInt>(0, (PetscInt)std::floor((y[a] - box.y0) / cell_));
    key[a] = j * ncx + i;
  }
  std::iota(perm.begin(), perm.end(), 0);
  std::sort(perm.begin(), perm.end(),
            [&](PetscInt a, PetscInt b) { return key[a] != key[b] ? key[a] < key[b] : gid[a] < gid[b]; });
  for (auto *f : Reals()) {
    std::vector<double> t(n);
    for (PetscInt k = 0; k < n; ++k) t[k] = (*f)[perm[k]];
    std::copy(t.begin(), t.end(), f->begin());
  }
  for (auto *f : Ints()) {
    std::vector<PetscInt> t(n);
    for (PetscInt k = 0; k < n; ++k) t[k] = (*f)[perm[k]];
    std::copy(t.begin(), t.end(), f->begin());
  }
  if (keep) {
    std::vector<double> t(5 * n);
    for (PetscInt k = 0; k < n; ++k) std::copy_n(&kept[5 * perm[k]], 5, &t[5 * k]);
    kept.swap(t);
  }
}

// Owned state to the swarm's fields (to_swarm) or back.
PetscErrorCode Particles::SwarmCopy(bool to_swarm) {
  PetscReal *xy, *vel, *pr, *cc = nullptr, *kp = nullptr;
  PetscInt *ph, *kd, *id;
  PetscFunctionBeginUser;
  if (keep) PetscCall(DMSwarmGetField(swarm_, "kept", NULL, NULL, (void **)&kp));
  PetscCall(DMSwarmGetField(swarm_, DMSwarmPICField_coor, NULL, NULL, (void **)&xy));
  PetscCall(DMSwarmGetField(swarm_, "velocity", NULL, NULL, (void **)&vel));
  PetscCall(DMSwarmGetField(swarm_, "pressure", NULL, NULL, (void **)&pr));
  PetscCall(DMSwarmGetField(swarm_, "phase", NULL, NULL, (void **)&ph));
  PetscCall(DMSwarmGetField(swarm_, "kind", NULL, NULL, (void **)&kd));
  PetscCall(DMSwarmGetField(swarm_, "gid", NULL, NULL, (void **)&id));
  if (carry_c) PetscCall(DMSwarmGetField(swarm_, "concentration", NULL, NULL, (void **)&cc));
  for (PetscInt a = 0; a < n_own; ++a)
    if (to_swarm) {
      xy[2 * a] = x[a], xy[2 * a + 1] = y[a], vel[2 * a] = u[a], vel[2 * a + 1] = v[a], pr[a] = p[a];
      ph[a] = phase[a], kd[a] = kind[a], id[a] = gid[a];
      if (cc) cc[a] = c[a];
      if (kp) std::copy_n(&kept[5 * a], 5, &kp[5 * a]);
    } else {
      x[a] = xy[2 * a], y[a] = xy[2 * a + 1], u[a] = vel[2 * a], v[a] = vel[2 * a + 1], p[a] = pr[a];
      phase[a] = ph[a], kind[a] = kd[a], gid[a] = id[a];
      if (cc) c[a] = cc[a];
      if (kp) std::copy_n(&kp[5 * a], 5, &kept[5 * a]);
    }
  if (kp) PetscCall(DMSwarmRestoreField(swarm_, "kept", NULL, NULL, (void **)&kp));
  if (cc) PetscCall(DMSwarmRestoreField(swarm_, "concentration", NULL, NULL, (void **)&cc));
  PetscCall(DMSwarmRestoreField(swarm_, "gid", NULL, NULL, (void **)&id));
  PetscCall(DMSwarmRestoreField(swarm_, "kind", NULL, NULL, (void **)&kd));
  PetscCall(DMSwarmRestoreField(swarm_, "phase", NULL, NULL, (void **)&ph));
  PetscCall(DMSwarmRestoreField(swarm_, "pressure", NULL, NULL, (void **)&pr));
  PetscCall(DMSwarmRestoreField(swarm_, "velocity", NULL, NULL, (void **)&vel));
  PetscCall(DMSwarmRestoreField(swarm_, DMSwarmPICField_coor, NULL, NULL, (void **)&xy));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Particles::Migrate(bool *ok, std::string *what) {
  PetscLogEvent ev;
  PetscFunctionBeginUser;
  PetscCall(LogEvent("Migrate", &ev));
  PetscCall(PetscLogEventBegin(ev, 0, 0, 0, 0));
  *ok = true;
  if (period > 0)
    for (PetscInt a = 0; a < n_own; ++a) {
      if (x[a] < 0)
        x[a] += period;
      else if (x[a] >= period)
        x[a] -= period;
    }
  // A particle outside the cell DM would be dropped by the migration: say which and where instead.
  double out[3] = {0, 0, 0}, gout[3];
  for (PetscInt a = 0; a < n_own; ++a)
    if (!(x[a] >= box.x0 && x[a] <= box.x1 && y[a] >= box.y0 && y[a] <= box.y1)) {
      out[0] = 1, out[1] = x[a], out[2] = y[a];
      break;
    }
  PetscCallMPI(MPI_Allreduce(out, gout, 3, MPI_DOUBLE, MPI_MAX, comm));
  if (gout[0] > 0) {
    char msg[512];
    PetscCall(PetscSNPrintf(
        msg, sizeof msg,
        "a particle left the particle box [%.4g, %.4g] x [%.4g, %.4g] m (near x = %.4g, y = "
        "%.4g); %s",
        box.x0, box.x1, box.y0, box.y1, gout[1], gout[2],
        gout[2] > box.y1 ? "a splash above the box (under an open top a taller -domain_ly), or a "
                           "step too long: try a smaller -sph_cfl"
                         : "try a smaller time step (-sph_cfl)"));
    *ok = false, *what = msg;
    PetscCall(PetscLogEventEnd(ev, 0, 0, 0, 0));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscInt expected;
  PetscCallMPI(MPI_Allreduce(&n_own, &expected, 1, MPIU_INT, MPI_SUM, comm));
  if (n_global == 0) n_global = expected;
  PetscCall(DMSwarmSetLocalSizes(swarm_, n_own, 16));
  PetscCall(SwarmCopy(true));
  PetscCall(DMSwarmMigrate(swarm_, PETSC_TRUE));
  ++migrations;
  PetscInt nl, ng;
  PetscCall(DMSwarmGetLocalSize(swarm_, &nl));
  PetscCall(DMSwarmGetSize(swarm_, &ng));
  if (ng != n_global) {
    char msg[256];
    PetscCall(
        PetscSNPrintf(msg, sizeof msg,
                      "the particle migration lost particles: %lld of %lld left (DMSwarmMigrate drops a "
                      "particle that moved beyond the neighbouring rank); try a smaller time step",
                      (long long)ng, (long long)n_global));
    *ok = false, *what = msg;
    PetscCall(PetscLogEventEnd(ev, 0, 0, 0, 0));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  SetOwned(nl);
  if (keep) kept.resize(5 * nl);
  PetscCall(SwarmCopy(false));
  SortOwned();
  PetscCall(Adopt());
  PetscCall(PetscLogEventEnd(ev, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Particles::Adopt() {
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  if (n_global == 0) PetscCallMPI(MPI_Allreduce(&n_own, &n_global, 1, MPIU_INT, MPI_SUM, comm));
  PetscCallMPI(MPI_Exscan(&n_own, &row_offset, 1, MPIU_INT, MPI_SUM, comm));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (!rank) row_offset = 0;
  for (PetscInt a = 0; a < n_own; ++a) row[a] = row_offset + a;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Particles::BuildHalo(double radius) {
  PetscLogEvent ev;
  PetscFunctionBeginUser;
  PetscCall(LogEvent("Halo", &ev));
  PetscCall(PetscLogEventBegin(ev, 0, 0, 0, 0));
  // This rank's region: the bounding box of its particles (correct whatever the cell DM's ownership rule).
  double b[4] = {1e300, 1e300, -1e300, -1e300};
  for (PetscInt a = 0; a < n_own; ++a)
    b[0] = std::min(b[0], x[a]), b[1] = std::min(b[1], y[a]), b[2] = std::max(b[2], x[a]),
    b[3] = std::max(b[3], y[a]);
  PetscCall(halo_.Build(comm, b, radius, n_own, x.data(), y.data(), period));
  n_all = n_own + halo_.NumGhosts();
  for (auto *f : Reals()) f->resize(n_all);
  for (auto *f : Ints()) f->resize(n_all);
  PetscCall(PetscLogEventEnd(ev, 0, 0, 0, 0));
  for (auto *f : Reals()) PetscCall(Refresh(*f));
  for (auto *f : Ints()) PetscCall(RefreshInt(*f));
  ShiftGhostX(x);
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Particles::Refresh(std::vector<double> &f) const {
  PetscFunctionBeginUser;
  PetscCall(halo_.Bcast(f.data(), f.data() + n_own, 1));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Particles::Refresh(std::vector<double> &f, std::vector<double> &g) const {
  PetscFunctionBeginUser;
  // One message instead of two: interleave, exchange, split.
  std::vector<double> o(2 * n_own), gh(2 * (n_all - n_own));
  for (PetscInt a = 0; a < n_own; ++a) o[2 * a] = f[a], o[2 * a + 1] = g[a];
  PetscCall(halo_.Bcast(o.data(), gh.data(), 2));
  for (PetscInt k = 0; k < n_all - n_own; ++k) f[n_own + k] = gh[2 * k], g[n_own + k] = gh[2 * k + 1];
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Particles::RefreshPositions(std::vector<double> &px, std::vector<double> &py) const {
  PetscFunctionBeginUser;
  PetscCall(Refresh(px, py));
  ShiftGhostX(px);
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Particles::RefreshInt(std::vector<PetscInt> &f) const {
  PetscFunctionBeginUser;
  PetscCall(halo_.BcastInt(f.data(), f.data() + n_own));
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace dcflow::sph
