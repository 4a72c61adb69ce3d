#include "les/grid.hpp"

namespace dcflow {

namespace {
// A direction's DMDA boundary type: periodic, or the closed kind given (ghosted for the fields, none for the
// pressure's lean matrix).
DMBoundaryType Boundary(bool periodic, DMBoundaryType closed) {
  return periodic ? DM_BOUNDARY_PERIODIC : closed;
}
} // namespace

PetscErrorCode LesGrid::Create(const Scene &s, PetscInt nx_, PetscInt ny_, PetscInt nz_) {
  const PetscInt *lx_own, *ly_own;
  PetscInt px, py;
  PetscFunctionBeginUser;
  nx = nx_, ny = ny_, lx = s.lx, ly = s.ly, dx = s.lx / nx, dy = s.ly / ny, bc = s.bc;
  sw = s.effects.Has("surface_tension") ? 3 : 2;
  periodic[0] = bc[Left] == Bc::Periodic, periodic[1] = bc[Bottom] == Bc::Periodic;
  if (s.ThreeD()) {
    PetscCall(Create3(s, nz_));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscCall(DMDACreate2d(PETSC_COMM_WORLD, Boundary(periodic[0], DM_BOUNDARY_GHOSTED),
                         Boundary(periodic[1], DM_BOUNDARY_GHOSTED), DMDA_STENCIL_BOX, nx, ny, PETSC_DECIDE,
                         PETSC_DECIDE, 1, sw, NULL, NULL, &da));
  PetscCall(DMSetUp(da));
  PetscCall(DMDASetUniformCoordinates(da, 0.5 * dx, lx - 0.5 * dx, 0.5 * dy, ly - 0.5 * dy, 0, 0));
  PetscCall(DMDAGetCorners(da, &xs, &ys, NULL, &xm, &ym, NULL));
  PetscCall(DMDAGetInfo(da, NULL, NULL, NULL, NULL, &px, &py, NULL, NULL, NULL, NULL, NULL, NULL, NULL));
  PetscCall(DMDAGetOwnershipRanges(da, &lx_own, &ly_own, NULL));
  PetscCall(DMDACreate2d(PETSC_COMM_WORLD, Boundary(periodic[0], DM_BOUNDARY_NONE),
                         Boundary(periodic[1], DM_BOUNDARY_NONE), DMDA_STENCIL_STAR, nx, ny, px, py, 1, 1,
                         lx_own, ly_own, &dap));
  PetscCall(DMSetUp(dap));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode LesGrid::Create3(const Scene &s, PetscInt nz_) {
  const PetscInt *lx_own, *ly_own, *lz_own;
  PetscInt px, py, pz;
  PetscFunctionBeginUser;
  for (int k = 0; k < 6; ++k)
    PetscCheck(bc[k] != Bc::Outflow && bc[k] != Bc::Open, PETSC_COMM_WORLD, PETSC_ERR_SUP,
               "a 3D grid has wall, slip and periodic sides");
  dim = 3, nz = nz_, lz = s.lz, dz = s.lz / nz, periodic[2] = bc[Front] == Bc::Periodic;
  auto type = [&](int d, DMBoundaryType closed) { return Boundary(periodic[d], closed); };
  PetscCall(DMDACreate3d(PETSC_COMM_WORLD, type(0, DM_BOUNDARY_GHOSTED), type(1, DM_BOUNDARY_GHOSTED),
                         type(2, DM_BOUNDARY_GHOSTED), DMDA_STENCIL_BOX, nx, ny, nz, PETSC_DECIDE,
                         PETSC_DECIDE, PETSC_DECIDE, 1, sw, NULL, NULL, NULL, &da));
  PetscCall(DMSetUp(da));
  PetscCall(DMDASetUniformCoordinates(da, 0.5 * dx, lx - 0.5 * dx, 0.5 * dy, ly - 0.5 * dy, 0.5 * dz,
                                      lz - 0.5 * dz));
  PetscCall(DMDAGetCorners(da, &xs, &ys, &zs, &xm, &ym, &zm));
  PetscCall(DMDAGetInfo(da, NULL, NULL, NULL, NULL, &px, &py, &pz, NULL, NULL, NULL, NULL, NULL, NULL));
  PetscCall(DMDAGetOwnershipRanges(da, &lx_own, &ly_own, &lz_own));
  PetscCall(DMDACreate3d(PETSC_COMM_WORLD, type(0, DM_BOUNDARY_NONE), type(1, DM_BOUNDARY_NONE),
                         type(2, DM_BOUNDARY_NONE), DMDA_STENCIL_STAR, nx, ny, nz, px, py, pz, 1, 1, lx_own,
                         ly_own, lz_own, &dap));
  PetscCall(DMSetUp(dap));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode LesGrid::Destroy() {
  PetscFunctionBeginUser;
  PetscCall(DMDestroy(&dap));
  PetscCall(DMDestroy(&da));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode LesGrid::FillVelocityGhosts(Vec U, Vec V, Vec Ul, Vec Vl) const {
  PetscScalar **u, **v;
  PetscInt gxs, gys, gxm, gym;
  PetscFunctionBeginUser;
  PetscCall(DMGlobalToLocal(da, U, INSERT_VALUES, Ul));
  PetscCall(DMGlobalToLocal(da, V, INSERT_VALUES, Vl));
  PetscCall(DMDAGetGhostCorners(da, &gxs, &gys, NULL, &gxm, &gym, NULL));
  PetscCall(DMDAVecGetArray(da, Ul, &u));
  PetscCall(DMDAVecGetArray(da, Vl, &v));
  const PetscScalar **ub = nullptr, **vb = nullptr;
  if (bc[Right] == Bc::Outflow) {
    PetscCheck(Ubl[0], PETSC_COMM_SELF, PETSC_ERR_PLIB, "outflow without its outlet velocity");
    PetscCall(DMDAVecGetArrayRead(da, Ubl[0], &ub));
  }
  if (bc[Top] == Bc::Outflow) {
    PetscCheck(Ubl[1], PETSC_COMM_SELF, PETSC_ERR_PLIB, "outflow without its outlet velocity");
    PetscCall(DMDAVecGetArrayRead(da, Ubl[1], &vb));
  }
  const PetscInt i0 = gxs, i1 = gxs + gxm, j0 = gys, j1 = gys + gym;
  // x sides (rows of owned j plus ghosts are handled after the y sides fill their corners consistently).
  for (PetscInt j = j0; j < j1 && !periodic[0]; ++j) {
    if (xs == 0) {
      // u(0) is the wall face; its mirror images carry -u (normal component).
      const bool out = bc[Left] == Bc::Outflow;
      if (!out) u[j][0] = 0;
      u[j][-1] = out ? u[j][0] : -u[j][1];
      u[j][-2] = out ? u[j][0] : -u[j][2];
      const double s = bc[Left] == Bc::Wall ? -1 : 1; // tangential v: no-slip antisymmetric, slip symmetric
      v[j][-1] = out ? v[j][0] : s * v[j][0];
      v[j][-2] = out ? v[j][0] : s * v[j][1];
    }
    if (xs + xm == nx) {
      const bool out = bc[Right] == Bc::Outflow;
      if (!out) {
        u[j][nx] = 0;
        u[j][nx + 1] = -u[j][nx - 1];
      } else {
        u[j][nx] = ub[j][nx - 1]; // the convective outflow condition's value
        u[j][nx + 1] = u[j][nx];
      }
      const double s = bc[Right] == Bc::Wall ? -1 : 1;
      v[j][nx] = out ? v[j][nx - 1] : s * v[j][nx - 1];
      v[j][nx + 1] = out ? v[j][nx - 1] : s * v[j][nx - 2];
    }
  }
  for (PetscInt i = i0; i < i1 && !periodic[1]; ++i) {
    if (ys == 0) {
      const bool out = bc[Bottom] == Bc::Outflow;
      if (!out) v[0][i] = 0;
      v[-1][i] = out ? v[0][i] : -v[1][i];
      v[-2][i] = out ? v[0][i] : -v[2][i];
      const double s = bc[Bottom] == Bc::Wall ? -1 : 1;
      u[-1][i] = out ? u[0][i] : s * u[0][i];
      u[-2][i] = out ? u[0][i] : s * u[1][i];
    }
    if (ys + ym == ny) {
      const bool out = bc[Top] == Bc::Outflow;
      if (!out) {
        v[ny][i] = 0;
        v[ny + 1][i] = -v[ny - 1][i];
      } else {
        v[ny][i] = vb[ny - 1][i]; // the convective outflow condition's value
        v[ny + 1][i] = v[ny][i];
      }
      const double s = bc[Top] == Bc::Wall ? -1 : 1;
      u[ny][i] = out ? u[ny - 1][i] : s * u[ny - 1][i];
      u[ny + 1][i] = out ? u[ny - 1][i] : s * u[ny - 2][i];
    }
  }
  if (ub) PetscCall(DMDAVecRestoreArrayRead(da, Ubl[0], &ub));
  if (vb) PetscCall(DMDAVecRestoreArrayRead(da, Ubl[1], &vb));
  PetscCall(DMDAVecRestoreArray(da, Ul, &u));
  PetscCall(DMDAVecRestoreArray(da, Vl, &v));
  PetscFunctionReturn(PETSC_SUCCESS);
}

namespace {
// Applies f(at, n, hi, side) on every non-periodic side of a 3D grid that this rank touches, in the order x,
// y, z, each over the whole ghosted extent of the two other directions (a later direction overwrites the
// edges and corners, as the 2D fill does); at(q, a) is the entry a along the side's normal of array q.
template <class F> void ForSides3(const LesGrid &g, PetscScalar ***const *c, F f) {
  PetscInt g0[3], gm[3];
  (void)DMDAGetGhostCorners(g.da, &g0[0], &g0[1], &g0[2], &gm[0], &gm[1], &gm[2]);
  const PetscInt n[3] = {g.nx, g.ny, g.nz}, s0[3] = {g.xs, g.ys, g.zs}, m[3] = {g.xm, g.ym, g.zm};
  static const int low[3] = {Left, Bottom, Front};
  for (int d = 0; d < 3; ++d) {
    if (g.periodic[d]) continue;
    const int e1 = (d + 1) % 3, e2 = (d + 2) % 3;
    for (int hi = 0; hi < 2; ++hi) {
      if (hi ? s0[d] + m[d] != n[d] : s0[d] != 0) continue;
      for (PetscInt b2 = g0[e2]; b2 < g0[e2] + gm[e2]; ++b2)
        for (PetscInt b1 = g0[e1]; b1 < g0[e1] + gm[e1]; ++b1) {
          auto at = [&](int q, PetscInt a) -> PetscScalar & {
            PetscInt idx[3];
            idx[d] = a, idx[e1] = b1, idx[e2] = b2;
            return c[q][idx[2]][idx[1]][idx[0]];
          };
          f(at, d, n[d], hi == 1, g.bc[low[d] + hi]);
        }
    }
  }
}
} // namespace

PetscErrorCode LesGrid::FillVelocityGhosts3(Vec U, Vec V, Vec W, Vec Ul, Vec Vl, Vec Wl) const {
  PetscScalar ***c[3];
  Vec G[3] = {U, V, W}, L[3] = {Ul, Vl, Wl};
  PetscFunctionBeginUser;
  for (int q = 0; q < 3; ++q) {
    PetscCall(DMGlobalToLocal(da, G[q], INSERT_VALUES, L[q]));
    PetscCall(DMDAVecGetArray(da, L[q], &c[q]));
  }
  ForSides3(*this, c, [](auto &at, int d, PetscInt n, bool hi, Bc b) {
    for (int q = 0; q < 3; ++q)
      if (q == d) { // the normal component: 0 on the boundary face, mirrored with its sign changed
        if (!hi)
          at(q, 0) = 0, at(q, -1) = -at(q, 1), at(q, -2) = -at(q, 2);
        else
          at(q, n) = 0, at(q, n + 1) = -at(q, n - 1);
      } else { // tangential: no-slip antisymmetric, slip symmetric
        const double sg = b == Bc::Wall ? -1 : 1;
        if (!hi)
          at(q, -1) = sg * at(q, 0), at(q, -2) = sg * at(q, 1);
        else
          at(q, n) = sg * at(q, n - 1), at(q, n + 1) = sg * at(q, n - 2);
      }
  });
  for (int q = 0; q < 3; ++q) PetscCall(DMDAVecRestoreArray(da, L[q], &c[q]));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode LesGrid::FillScalarGhosts(Vec S, Vec Sl) const {
  PetscScalar **s;
  PetscInt gxs, gys, gxm, gym;
  PetscFunctionBeginUser;
  PetscCall(DMGlobalToLocal(da, S, INSERT_VALUES, Sl));
  if (dim == 3) {
    PetscScalar ***c;
    PetscCall(DMDAVecGetArray(da, Sl, &c));
    const PetscInt w = sw;
    ForSides3(*this, &c, [w](auto &at, int, PetscInt n, bool hi, Bc) {
      for (PetscInt k = 1; k <= w; ++k)
        if (!hi)
          at(0, -k) = at(0, k - 1);
        else
          at(0, n - 1 + k) = at(0, n - k);
    });
    PetscCall(DMDAVecRestoreArray(da, Sl, &c));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscCall(DMDAGetGhostCorners(da, &gxs, &gys, NULL, &gxm, &gym, NULL));
  PetscCall(DMDAVecGetArray(da, Sl, &s));
  for (PetscInt j = gys; j < gys + gym && !periodic[0]; ++j)
    for (PetscInt k = 1; k <= sw; ++k) {
      if (xs == 0) s[j][-k] = s[j][k - 1];
      if (xs + xm == nx) s[j][nx - 1 + k] = s[j][nx - k];
    }
  for (PetscInt i = gxs; i < gxs + gxm && !periodic[1]; ++i)
    for (PetscInt k = 1; k <= sw; ++k) {
      if (ys == 0) s[-k][i] = s[k - 1][i];
      if (ys + ym == ny) s[ny - 1 + k][i] = s[ny - k][i];
    }
  PetscCall(DMDAVecRestoreArray(da, Sl, &s));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode LesGrid::OwnedToGlobal(Vec Sl, Vec S) const {
  const PetscScalar **l;
  PetscScalar **s;
  PetscFunctionBeginUser;
  if (dim == 3) {
    const PetscScalar ***l3;
    PetscScalar ***s3;
    PetscCall(DMDAVecGetArrayRead(da, Sl, &l3));
    PetscCall(DMDAVecGetArray(da, S, &s3));
    for (PetscInt k = zs; k < zs + zm; ++k)
      for (PetscInt j = ys; j < ys + ym; ++j)
        for (PetscInt i = xs; i < xs + xm; ++i) s3[k][j][i] = l3[k][j][i];
    PetscCall(DMDAVecRestoreArray(da, S, &s3));
    PetscCall(DMDAVecRestoreArrayRead(da, Sl, &l3));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscCall(DMDAVecGetArrayRead(da, Sl, &l));
  PetscCall(DMDAVecGetArray(da, S, &s));
  for (PetscInt j = ys; j < ys + ym; ++j)
    for (PetscInt i = xs; i < xs + xm; ++i) s[j][i] = l[j][i];
  PetscCall(DMDAVecRestoreArray(da, S, &s));
  PetscCall(DMDAVecRestoreArrayRead(da, Sl, &l));
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace dcflow
