// HDF5 round trip of DMDA fields through PETSc's viewer (rank-count independent, natural ordering) and the
// XDMF text that indexes it. Run on 1 and 2 ranks; the file written on one count is read back on the same.
#include "common/output.hpp"
#include "unit/check.hpp"
#include <petscdmda.h>
#include <vector>

using namespace dcflow;

int main(int argc, char **argv) {
  PetscCall(PetscInitialize(&argc, &argv, NULL, NULL));
  DM da;
  Vec a, b;
  PetscViewer h5;
  const PetscInt nx = 37, ny = 11;
  PetscCall(DMDACreate2d(PETSC_COMM_WORLD, DM_BOUNDARY_GHOSTED, DM_BOUNDARY_GHOSTED, DMDA_STENCIL_BOX, nx, ny,
                         PETSC_DECIDE, PETSC_DECIDE, 1, 2, NULL, NULL, &da));
  PetscCall(DMSetUp(da));
  PetscCall(DMCreateGlobalVector(da, &a));
  PetscCall(VecDuplicate(a, &b));
  PetscCall(PetscObjectSetName((PetscObject)a, "field"));
  PetscCall(PetscObjectSetName((PetscObject)b, "field"));
  PetscScalar **x;
  PetscInt xs, ys, xm, ym;
  PetscCall(DMDAGetCorners(da, &xs, &ys, NULL, &xm, &ym, NULL));
  PetscCall(DMDAVecGetArray(da, a, &x));
  for (PetscInt j = ys; j < ys + ym; ++j)
    for (PetscInt i = xs; i < xs + xm; ++i) x[j][i] = 1000 * j + i + 0.25;
  PetscCall(DMDAVecRestoreArray(da, a, &x));
  // Its own folder per run (-out; ctest runs the 1- and 2-rank variants side by side).
  char dir[PETSC_MAX_PATH_LEN] = "hdf5_roundtrip";
  PetscCall(PetscOptionsGetString(NULL, NULL, "-out", dir, sizeof dir, NULL));
  PetscCall(MakeDir(PETSC_COMM_WORLD, dir));
  const std::string file = std::string(dir) + "/f.h5";
  PetscCall(OpenHdf5(PETSC_COMM_WORLD, file + ".tmp", FILE_MODE_WRITE, &h5));
  PetscReal t = 1.5, t2 = 0;
  PetscCall(PetscViewerHDF5WriteAttribute(h5, "/", "time", PETSC_REAL, &t));
  PetscCall(VecView(a, h5));
  PetscCall(PetscViewerDestroy(&h5));
  PetscCall(AtomicCommit(PETSC_COMM_WORLD, file + ".tmp", file));
  PetscCall(OpenHdf5(PETSC_COMM_WORLD, file, FILE_MODE_READ, &h5));
  PetscCall(PetscViewerHDF5ReadAttribute(h5, "/", "time", PETSC_REAL, NULL, &t2));
  PetscCall(VecLoad(b, h5));
  PetscCall(PetscViewerDestroy(&h5));
  PetscReal diff;
  PetscCall(VecAXPY(b, -1, a));
  PetscCall(VecNorm(b, NORM_INFINITY, &diff));
  CHECK_NEAR(diff, 0, 0);
  CHECK_NEAR(t2, 1.5, 0);
  // XDMF: the grid names the dataset with the cell dimensions (ny nx) and the node coordinates (ny+1 nx+1 2),
  // written by CreateUniformNodes as LesMethod writes them.
  {
    DM nodes;
    Vec xy;
    PetscCall(CreateUniformNodes(PETSC_COMM_WORLD, nx, ny, 0.1, 0.2, &nodes, &xy));
    PetscCall(OpenHdf5(PETSC_COMM_WORLD, file, FILE_MODE_APPEND, &h5));
    PetscCall(VecView(xy, h5));
    PetscCall(PetscViewerDestroy(&h5));
    PetscCall(VecDestroy(&xy));
    PetscCall(DMDestroy(&nodes));
  }
  const std::string g = XdmfUniformGrid("f.h5", nx, ny, {{"field"}});
  CHECK(g.find("Dimensions=\"12 38\"") != std::string::npos);
  CHECK(g.find("Dimensions=\"12 38 2\">f.h5:/xy") != std::string::npos);
  CHECK(g.find("Dimensions=\"11 37\">f.h5:/field") != std::string::npos);
  const std::string series = XdmfSeries({{0.5, g}, {1.0, g}});
  CHECK(series.find("<Time Value=\"0.5\"/>") != std::string::npos);
  PetscCall(WriteTextAtomic(PETSC_COMM_WORLD, std::string(dir) + "/series.xmf", series));
  PetscCall(WriteTextAtomic(PETSC_COMM_WORLD, std::string(dir) + "/snapshots.xmf", XdmfSeries({{1.5, g}})));

  // Particle fields (the SPH layout): one Vec per field over each rank's particles, in the group /particles,
  // and a Polyvertex XDMF grid over them (checked against the file by dctest.py xdmf).
  {
    const PetscInt nloc = 5 + 3 * (PetscInt)(dctest::passed % 2); // ranks may hold different counts
    PetscInt ntot;
    PetscCallMPI(MPI_Allreduce(&nloc, &ntot, 1, MPIU_INT, MPI_SUM, PETSC_COMM_WORLD));
    std::vector<PetscScalar> px(nloc), py(nloc), pr(nloc);
    for (PetscInt k = 0; k < nloc; ++k) px[k] = k, py[k] = 2 * k, pr[k] = 1000 + k;
    PetscViewer ph5;
    PetscCall(OpenHdf5(PETSC_COMM_WORLD, std::string(dir) + "/p.h5", FILE_MODE_WRITE, &ph5));
    PetscCall(PetscViewerHDF5PushGroup(ph5, "/particles"));
    const char *names[] = {"x", "y", "rho"};
    PetscScalar *data[] = {px.data(), py.data(), pr.data()};
    for (int k = 0; k < 3; ++k) {
      Vec w;
      PetscCall(VecCreateMPIWithArray(PETSC_COMM_WORLD, 1, nloc, PETSC_DECIDE, data[k], &w));
      PetscCall(PetscObjectSetName((PetscObject)w, names[k]));
      PetscCall(VecView(w, ph5));
      PetscCall(VecDestroy(&w));
    }
    // The positions as (n, 2) and the vertex numbers 0..n-1 (an IS: integers), as SphMethod writes them.
    std::vector<PetscScalar> pxy(2 * nloc);
    for (PetscInt k = 0; k < nloc; ++k) pxy[2 * k] = px[k], pxy[2 * k + 1] = py[k];
    Vec w;
    PetscCall(VecCreateMPIWithArray(PETSC_COMM_WORLD, 2, 2 * nloc, PETSC_DECIDE, pxy.data(), &w));
    PetscCall(PetscObjectSetName((PetscObject)w, "xy"));
    PetscCall(VecView(w, ph5));
    PetscCall(VecDestroy(&w));
    PetscInt first = 0;
    PetscCallMPI(MPI_Exscan(&nloc, &first, 1, MPIU_INT, MPI_SUM, PETSC_COMM_WORLD));
    IS vertex;
    PetscCall(ISCreateStride(PETSC_COMM_WORLD, nloc, first, 1, &vertex));
    PetscCall(ISToGeneral(vertex));
    PetscCall(PetscObjectSetName((PetscObject)vertex, "vertex"));
    PetscCall(ISView(vertex, ph5));
    PetscCall(ISDestroy(&vertex));
    PetscCall(PetscViewerHDF5PopGroup(ph5));
    PetscCall(PetscViewerDestroy(&ph5));
    const std::string pg = XdmfParticles("p.h5", ntot, {{"rho"}});
    CHECK(pg.find("NumberOfElements=\"" + std::to_string(ntot) + "\"") != std::string::npos);
    PetscCall(
        WriteTextAtomic(PETSC_COMM_WORLD, std::string(dir) + "/particles.xmf", XdmfSeries({{0.0, pg}})));
  }
  // A missing file is refused as input, not a crash.
  PetscCall(PetscPushErrorHandler(PetscIgnoreErrorHandler, NULL));
  CHECK(OpenHdf5(PETSC_COMM_WORLD, "no/such/file.h5", FILE_MODE_READ, &h5) == DCFLOW_ERR_INPUT);
  PetscCall(PetscPopErrorHandler());
  PetscCall(VecDestroy(&a));
  PetscCall(VecDestroy(&b));
  PetscCall(DMDestroy(&da));
  int code = dctest::Finish();
  PetscCall(PetscFinalize());
  return code;
}
