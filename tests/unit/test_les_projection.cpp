// The VOF-LES pressure projection on a 3D grid (src/les/projection.cpp, Assemble3 / Rhs3 / Correct3): a
// face-velocity field with divergence is projected to one without, with a density that jumps by 1.5 across a
// plane (the variable-coefficient operator, face densities by the arithmetic mean), on walls, slip and
// periodic sides, on any rank count.
//   * the projected field's largest cell divergence is below 1e-6 of the unprojected one's (the ppe_ solve
//     stops at rtol 1e-8 on the true residual);
//   * projecting again changes the field by less than 1e-6 of its largest face velocity (a projection);
//   * the wall faces keep u_n = 0.
#include "common/options.hpp"
#include "common/scene.hpp"
#include "les/grid.hpp"
#include "les/projection.hpp"
#include "unit/check.hpp"
#include "unit/scene_options.hpp"
#include <cmath>
#include <string>

using namespace dcflow;

static PetscErrorCode Parse(const std::string &opts, Scene *s) {
  return dctest::ParseScene(opts, s);
}

// The largest |div u| over the owned cells (global).
static PetscErrorCode MaxDiv(const LesGrid &g, Vec U[3], Vec L[3], double *out) {
  const PetscScalar ***u, ***v, ***w;
  PetscFunctionBeginUser;
  PetscCall(g.FillVelocityGhosts3(U[0], U[1], U[2], L[0], L[1], L[2]));
  PetscCall(DMDAVecGetArrayRead(g.da, L[0], &u));
  PetscCall(DMDAVecGetArrayRead(g.da, L[1], &v));
  PetscCall(DMDAVecGetArrayRead(g.da, L[2], &w));
  double m = 0;
  for (PetscInt k = g.zs; k < g.zs + g.zm; ++k)
    for (PetscInt j = g.ys; j < g.ys + g.ym; ++j)
      for (PetscInt i = g.xs; i < g.xs + g.xm; ++i)
        m = std::max(m,
                     std::fabs((u[k][j][i + 1] - u[k][j][i]) / g.dx + (v[k][j + 1][i] - v[k][j][i]) / g.dy +
                               (w[k + 1][j][i] - w[k][j][i]) / g.dz));
  PetscCall(DMDAVecRestoreArrayRead(g.da, L[2], &w));
  PetscCall(DMDAVecRestoreArrayRead(g.da, L[1], &v));
  PetscCall(DMDAVecRestoreArrayRead(g.da, L[0], &u));
  PetscCallMPI(MPI_Allreduce(&m, out, 1, MPI_DOUBLE, MPI_MAX, PETSC_COMM_WORLD));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode Case(const std::string &bcs) {
  Scene s;
  LesGrid g;
  Projection pr;
  PetscFunctionBeginUser;
  PetscCall(Parse(
      "-domain_lx 1 -domain_ly 0.75 -domain_lz 0.5 -effects viscosity -ambient_rho 1000 -t_end 1 " + bcs,
      &s));
  PetscCall(g.Create(s, 16, 12, 8));
  Vec U[3], L[3], R, RHOl, P, Pl, X[3];
  for (int q = 0; q < 3; ++q) {
    PetscCall(DMCreateGlobalVector(g.da, &U[q]));
    PetscCall(DMCreateLocalVector(g.da, &L[q]));
    PetscCall(VecDuplicate(U[q], &X[q]));
    PetscScalar ***a;
    PetscCall(DMDAVecGetArray(g.da, U[q], &a));
    for (PetscInt k = g.zs; k < g.zs + g.zm; ++k)
      for (PetscInt j = g.ys; j < g.ys + g.ym; ++j)
        for (PetscInt i = g.xs; i < g.xs + g.xm; ++i) {
          const PetscInt at[3] = {i, j, k};
          const bool wall = at[q] == 0 && !g.periodic[q]; // the closed sides' faces hold u_n = 0
          a[k][j][i] = wall ? 0.0 : std::sin(1.0 + 0.7 * i + 1.3 * j + 2.1 * k + q) + 0.3 * q;
        }
    PetscCall(DMDAVecRestoreArray(g.da, U[q], &a));
  }
  PetscCall(DMCreateGlobalVector(g.da, &R));
  PetscCall(DMCreateLocalVector(g.da, &RHOl));
  PetscScalar ***r;
  PetscCall(DMDAVecGetArray(g.da, R, &r));
  for (PetscInt k = g.zs; k < g.zs + g.zm; ++k)
    for (PetscInt j = g.ys; j < g.ys + g.ym; ++j)
      for (PetscInt i = g.xs; i < g.xs + g.xm; ++i) r[k][j][i] = g.Yc(j) < 0.4 ? 1500.0 : 1000.0;
  PetscCall(DMDAVecRestoreArray(g.da, R, &r));
  PetscCall(g.FillScalarGhosts(R, RHOl));
  PetscCall(DMCreateGlobalVector(g.da, &P));
  PetscCall(DMCreateLocalVector(g.da, &Pl));
  PetscCall(VecSet(P, 0));
  PetscCall(pr.SetFromOptions());
  PetscCall(pr.SetUp(g, RHOl));
  double d0, d1, d2, umax = 0;
  PetscCall(MaxDiv(g, U, L, &d0));
  PetscInt its;
  bool ok;
  std::string what;
  PetscCall(pr.Project(g, RHOl, 1.0, U[0], U[1], U[2], L[0], L[1], L[2], P, Pl, &its, &ok, &what));
  CHECK(ok);
  PetscCall(MaxDiv(g, U, L, &d1));
  char m[256];
  std::snprintf(m, sizeof m, "max |div| %.3e after, %.3e before, %d iterations (%s)", d1, d0, (int)its,
                bcs.c_str());
  dctest::Report(d0 > 0 && d1 <= 1e-6 * d0, m, __FILE__, __LINE__);
  for (int q = 0; q < 3; ++q) PetscCall(VecCopy(U[q], X[q]));
  PetscCall(pr.Project(g, RHOl, 1.0, U[0], U[1], U[2], L[0], L[1], L[2], P, Pl, &its, &ok, &what));
  PetscCall(MaxDiv(g, U, L, &d2));
  double change = 0;
  for (int q = 0; q < 3; ++q) {
    double a, b;
    PetscCall(VecNorm(X[q], NORM_INFINITY, &b));
    PetscCall(VecAXPY(X[q], -1, U[q]));
    PetscCall(VecNorm(X[q], NORM_INFINITY, &a));
    change = std::max(change, a), umax = std::max(umax, b);
  }
  std::snprintf(m, sizeof m, "a second projection changes the field by %.3e of %.3e (%s)", change, umax,
                bcs.c_str());
  dctest::Report(change <= 1e-6 * umax, m, __FILE__, __LINE__);
  // The wall faces: still u_n = 0 (the correction leaves them).
  for (int q = 0; q < 3; ++q) {
    PetscScalar ***a;
    double worst = 0;
    PetscCall(DMDAVecGetArray(g.da, U[q], &a));
    for (PetscInt k = g.zs; k < g.zs + g.zm; ++k)
      for (PetscInt j = g.ys; j < g.ys + g.ym; ++j)
        for (PetscInt i = g.xs; i < g.xs + g.xm; ++i) {
          const PetscInt at[3] = {i, j, k};
          if (at[q] == 0 && !g.periodic[q]) worst = std::max(worst, (double)std::fabs(a[k][j][i]));
        }
    PetscCall(DMDAVecRestoreArray(g.da, U[q], &a));
    CHECK(worst == 0);
  }
  for (int q = 0; q < 3; ++q) {
    PetscCall(VecDestroy(&U[q]));
    PetscCall(VecDestroy(&L[q]));
    PetscCall(VecDestroy(&X[q]));
  }
  for (Vec *v : {&R, &RHOl, &P, &Pl}) PetscCall(VecDestroy(v));
  PetscCall(pr.Destroy());
  PetscCall(g.Destroy());
  PetscFunctionReturn(PETSC_SUCCESS);
}

int main(int argc, char **argv) {
  PetscCall(PetscInitialize(&argc, &argv, NULL, NULL));
  PetscCall(
      Case("-bc_left wall -bc_right wall -bc_bottom slip -bc_top slip -bc_front periodic -bc_back periodic"));
  PetscCall(
      Case("-bc_left periodic -bc_right periodic -bc_bottom wall -bc_top wall -bc_front wall -bc_back slip"));
  PetscCall(
      Case("-bc_left periodic -bc_right periodic -bc_bottom periodic -bc_top periodic -bc_front periodic "
           "-bc_back periodic"));
  const int code = dctest::Finish();
  PetscCall(PetscFinalize());
  return code;
}
