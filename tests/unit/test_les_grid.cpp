// The VOF-LES grid in 3D (src/les/grid.cpp): the boundary ghosts of the three face velocities and of a cell
// scalar on the six sides, against the rules written out independently here, on any rank count.
//   wall / slip, normal component: 0 on the boundary face, the ghosts the interior mirrored with the sign
//   changed; no-slip tangential: mirrored with the sign changed; slip tangential: mirrored; periodic: the
//   other side's; scalar: zero gradient (mirrored), periodic: the other side's.
// Only the ghosts that lie outside the domain in one direction are checked (edges and corners are the later
// direction's overwrite of the earlier, an order the rules above do not fix).
#include "common/scene.hpp"
#include "les/grid.hpp"
#include "unit/check.hpp"
#include "unit/scene_options.hpp"
#include <string>

using namespace dcflow;

static PetscErrorCode Parse(const std::string &opts, Scene *s) {
  return dctest::ParseScene(opts, s);
}

// A distinct value for every component and index.
static double F(int q, PetscInt i, PetscInt j, PetscInt k) {
  return 1 + q * 1000 + i + 10.0 * j + 100.0 * k + 0.25 * q;
}

static PetscErrorCode Case(const std::string &bcs) {
  Scene s;
  LesGrid g;
  PetscFunctionBeginUser;
  PetscCall(Parse(
      "-domain_lx 1 -domain_ly 0.75 -domain_lz 0.5 -effects viscosity -ambient_rho 1000 -t_end 1 " + bcs,
      &s));
  PetscCall(g.Create(s, 8, 6, 4));
  CHECK(g.dim == 3 && g.nz == 4);
  CHECK_NEAR(g.dz, 0.125, 1e-15);
  Vec G[3], L[3], S, Sl;
  for (int q = 0; q < 3; ++q) {
    PetscCall(DMCreateGlobalVector(g.da, &G[q]));
    PetscCall(DMCreateLocalVector(g.da, &L[q]));
    PetscScalar ***a;
    PetscCall(DMDAVecGetArray(g.da, G[q], &a));
    for (PetscInt k = g.zs; k < g.zs + g.zm; ++k)
      for (PetscInt j = g.ys; j < g.ys + g.ym; ++j)
        for (PetscInt i = g.xs; i < g.xs + g.xm; ++i) a[k][j][i] = F(q, i, j, k);
    PetscCall(DMDAVecRestoreArray(g.da, G[q], &a));
  }
  PetscCall(VecDuplicate(G[0], &S));
  PetscCall(VecCopy(G[0], S));
  PetscCall(DMCreateLocalVector(g.da, &Sl));
  PetscCall(g.FillVelocityGhosts3(G[0], G[1], G[2], L[0], L[1], L[2]));
  PetscCall(g.FillScalarGhosts(S, Sl));

  const PetscInt n[3] = {g.nx, g.ny, g.nz};
  const int low[3] = {Left, Bottom, Front};
  PetscInt g0[3], gm[3];
  PetscCall(DMDAGetGhostCorners(g.da, &g0[0], &g0[1], &g0[2], &gm[0], &gm[1], &gm[2]));
  int bad = 0, seen = 0;
  for (int q = 0; q <= 3; ++q) { // q = 3: the scalar
    PetscScalar ***a;
    PetscCall(DMDAVecGetArray(g.da, q < 3 ? L[q] : Sl, &a));
    for (PetscInt k = g0[2]; k < g0[2] + gm[2]; ++k)
      for (PetscInt j = g0[1]; j < g0[1] + gm[1]; ++j)
        for (PetscInt i = g0[0]; i < g0[0] + gm[0]; ++i) {
          PetscInt idx[3] = {i, j, k}, out = 0, d = -1;
          for (int e = 0; e < 3; ++e)
            if (idx[e] < 0 || idx[e] >= n[e]) ++out, d = e;
          const int c = q < 3 ? q : 0; // the scalar holds component 0's values
          double want;
          if (out == 0) {
            // Inside: unchanged, but for the normal component's boundary face at index 0 of a closed side.
            want = F(c, i, j, k);
            for (int e = 0; e < 3 && q < 3; ++e)
              if (e == q && idx[e] == 0 && !g.periodic[e]) want = 0;
          } else if (out == 1) {
            const PetscInt a0 = idx[d];
            const bool hi = a0 >= n[d];
            const Bc b = s.bc[low[d] + (hi ? 1 : 0)];
            auto val = [&](PetscInt m) {
              PetscInt t[3] = {i, j, k};
              t[d] = m;
              return F(c, t[0], t[1], t[2]);
            };
            if (g.periodic[d])
              want = val((a0 + n[d]) % n[d]);
            else if (q == 3)
              want = hi ? val(2 * n[d] - 1 - a0) : val(-a0 - 1);
            else if (q == d)
              want = hi ? (a0 == n[d] ? 0.0 : -val(2 * n[d] - a0)) : -val(-a0);
            else
              want = (b == Bc::Wall ? -1 : 1) * (hi ? val(2 * n[d] - 1 - a0) : val(-a0 - 1));
            // A normal component's boundary face is 0 along the whole side, its ghost rows included.
            if (q < 3 && q != d && idx[q] == 0 && !g.periodic[q]) want = 0;
          } else
            continue;
          ++seen;
          if (a[k][j][i] != want && ++bad <= 5)
            std::fprintf(stderr, "q %d at (%d,%d,%d): %g, want %g (%s)\n", q, (int)i, (int)j, (int)k,
                         (double)a[k][j][i], want, bcs.c_str());
        }
    PetscCall(DMDAVecRestoreArray(g.da, q < 3 ? L[q] : Sl, &a));
  }
  CHECK(bad == 0);
  CHECK(seen > 0);
  for (int q = 0; q < 3; ++q) {
    PetscCall(VecDestroy(&G[q]));
    PetscCall(VecDestroy(&L[q]));
  }
  PetscCall(VecDestroy(&S));
  PetscCall(VecDestroy(&Sl));
  PetscCall(g.Destroy());
  PetscFunctionReturn(PETSC_SUCCESS);
}

int main(int argc, char **argv) {
  PetscCall(PetscInitialize(&argc, &argv, NULL, NULL));
  PetscCall(
      Case("-bc_left wall -bc_right wall -bc_bottom slip -bc_top slip -bc_front periodic -bc_back periodic"));
  PetscCall(Case("-bc_left periodic -bc_right periodic -bc_bottom periodic -bc_top periodic -bc_front wall "
                 "-bc_back slip"));
  PetscCall(Case("-bc_left slip -bc_right wall -bc_bottom wall -bc_top slip -bc_front slip -bc_back wall"));
  const int code = dctest::Finish();
  PetscCall(PetscFinalize());
  return code;
}
