#include "les/momentum.hpp"
#include <cmath>

namespace dcflow {

namespace {

// Value at the face between C and D, upwind cell C, far-upwind U.
inline double Interp(Convection s, double U, double C, double D) {
  switch (s) {
  case Convection::Quick:
    return 0.75 * C + 0.375 * D - 0.125 * U;
  case Convection::Upwind:
    return C;
  case Convection::VanLeer: {
    const double dd = D - C, du = C - U;
    if (dd * du <= 0) return C;
    const double r = du / dd;
    return C + 0.5 * dd * (2 * r / (1 + r));
  }
  }
  return C;
}

// Face between positions 0 and 1 of the row (m = -1, 0, 1, 2), advected with velocity w.
inline double Face(Convection s, double w, double m, double a0, double a1, double a2) {
  return w >= 0 ? Interp(s, m, a0, a1) : Interp(s, a2, a1, a0);
}

} // namespace

PetscErrorCode ConvectionTerm(const LesGrid &g, Convection s, Vec Ul, Vec Vl, Vec Nu, Vec Nv) {
  PetscScalar **u, **v, **nu, **nv;
  PetscFunctionBeginUser;
  PetscCall(DMDAVecGetArrayRead(g.da, Ul, &u));
  PetscCall(DMDAVecGetArrayRead(g.da, Vl, &v));
  PetscCall(DMDAVecGetArray(g.da, Nu, &nu));
  PetscCall(DMDAVecGetArray(g.da, Nv, &nv));
  const double idx = 1 / g.dx, idy = 1 / g.dy;
  for (PetscInt j = g.ys; j < g.ys + g.ym; ++j)
    for (PetscInt i = g.xs; i < g.xs + g.xm; ++i) {
      if (UFixed(g, i))
        nu[j][i] = 0;
      else {
        const double ue = 0.5 * (u[j][i] + u[j][i + 1]), uw = 0.5 * (u[j][i - 1] + u[j][i]);
        const double vn = 0.5 * (v[j + 1][i - 1] + v[j + 1][i]), vs = 0.5 * (v[j][i - 1] + v[j][i]);
        const double fe = Face(s, ue, u[j][i - 1], u[j][i], u[j][i + 1], u[j][i + 2]);
        const double fw = Face(s, uw, u[j][i - 2], u[j][i - 1], u[j][i], u[j][i + 1]);
        const double fn = Face(s, vn, u[j - 1][i], u[j][i], u[j + 1][i], u[j + 2][i]);
        const double fs = Face(s, vs, u[j - 2][i], u[j - 1][i], u[j][i], u[j + 1][i]);
        nu[j][i] = -((ue * fe - uw * fw) * idx + (vn * fn - vs * fs) * idy);
      }
      if (VFixed(g, j))
        nv[j][i] = 0;
      else {
        const double ue = 0.5 * (u[j - 1][i + 1] + u[j][i + 1]), uw = 0.5 * (u[j - 1][i] + u[j][i]);
        const double vn = 0.5 * (v[j][i] + v[j + 1][i]), vs = 0.5 * (v[j - 1][i] + v[j][i]);
        const double fe = Face(s, ue, v[j][i - 1], v[j][i], v[j][i + 1], v[j][i + 2]);
        const double fw = Face(s, uw, v[j][i - 2], v[j][i - 1], v[j][i], v[j][i + 1]);
        const double fn = Face(s, vn, v[j - 1][i], v[j][i], v[j + 1][i], v[j + 2][i]);
        const double fs = Face(s, vs, v[j - 2][i], v[j - 1][i], v[j][i], v[j + 1][i]);
        nv[j][i] = -((ue * fe - uw * fw) * idx + (vn * fn - vs * fs) * idy);
      }
    }
  PetscCall(DMDAVecRestoreArray(g.da, Nv, &nv));
  PetscCall(DMDAVecRestoreArray(g.da, Nu, &nu));
  PetscCall(DMDAVecRestoreArrayRead(g.da, Vl, &v));
  PetscCall(DMDAVecRestoreArrayRead(g.da, Ul, &u));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode ViscousTerm(const LesGrid &g, Vec Ul, Vec Vl, Vec MUl, Vec RHOl, Vec Nu, Vec Nv, bool harmonic,
                           bool transpose_only) {
  PetscScalar **u, **v, **mu, **rho, **nu, **nv;
  PetscFunctionBeginUser;
  PetscCall(DMDAVecGetArrayRead(g.da, Ul, &u));
  PetscCall(DMDAVecGetArrayRead(g.da, Vl, &v));
  PetscCall(DMDAVecGetArrayRead(g.da, MUl, &mu));
  PetscCall(DMDAVecGetArrayRead(g.da, RHOl, &rho));
  PetscCall(DMDAVecGetArray(g.da, Nu, &nu));
  PetscCall(DMDAVecGetArray(g.da, Nv, &nv));
  const double idx = 1 / g.dx, idy = 1 / g.dy;
  // Shear stress at the corner (i,j) = (x_i, y_j).
  // Full stress: tau_xx = 2 mu u_x, tau_yy = 2 mu v_y, tau_xy = mu (u_y + v_x). Transposed part only:
  // tau_xx = mu u_x, tau_yy = mu v_y, and tau_xy = mu v_x in the u equation, mu u_y in the v equation.
  const double n2 = transpose_only ? 1 : 2, cu = transpose_only ? 0 : 1;
  auto corner_mu = [&](PetscInt i, PetscInt j) { return CornerViscosity(mu, i, j, harmonic); };
  auto txy_u = [&](PetscInt i, PetscInt j) { // in the u equation
    return corner_mu(i, j) * (cu * (u[j][i] - u[j - 1][i]) * idy + (v[j][i] - v[j][i - 1]) * idx);
  };
  auto txy_v = [&](PetscInt i, PetscInt j) { // in the v equation
    return corner_mu(i, j) * ((u[j][i] - u[j - 1][i]) * idy + cu * (v[j][i] - v[j][i - 1]) * idx);
  };
  auto txx = [&](PetscInt i, PetscInt j) { return n2 * mu[j][i] * (u[j][i + 1] - u[j][i]) * idx; };
  auto tyy = [&](PetscInt i, PetscInt j) { return n2 * mu[j][i] * (v[j + 1][i] - v[j][i]) * idy; };
  for (PetscInt j = g.ys; j < g.ys + g.ym; ++j)
    for (PetscInt i = g.xs; i < g.xs + g.xm; ++i) {
      if (!UFixed(g, i)) {
        const double rf = 0.5 * (rho[j][i] + rho[j][i - 1]);
        nu[j][i] += ((txx(i, j) - txx(i - 1, j)) * idx + (txy_u(i, j + 1) - txy_u(i, j)) * idy) / rf;
      }
      if (!VFixed(g, j)) {
        const double rf = 0.5 * (rho[j][i] + rho[j - 1][i]);
        nv[j][i] += ((txy_v(i + 1, j) - txy_v(i, j)) * idx + (tyy(i, j) - tyy(i, j - 1)) * idy) / rf;
      }
    }
  PetscCall(DMDAVecRestoreArray(g.da, Nv, &nv));
  PetscCall(DMDAVecRestoreArray(g.da, Nu, &nu));
  PetscCall(DMDAVecRestoreArrayRead(g.da, RHOl, &rho));
  PetscCall(DMDAVecRestoreArrayRead(g.da, MUl, &mu));
  PetscCall(DMDAVecRestoreArrayRead(g.da, Vl, &v));
  PetscCall(DMDAVecRestoreArrayRead(g.da, Ul, &u));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode MaxRate(const LesGrid &g, Vec Ul, Vec Vl, PetscReal *rate) {
  PetscScalar **u, **v;
  PetscReal r = 0;
  PetscFunctionBeginUser;
  PetscCall(DMDAVecGetArrayRead(g.da, Ul, &u));
  PetscCall(DMDAVecGetArrayRead(g.da, Vl, &v));
  for (PetscInt j = g.ys; j < g.ys + g.ym; ++j)
    for (PetscInt i = g.xs; i < g.xs + g.xm; ++i) {
      const double a = PetscMax(PetscAbsScalar(u[j][i]), PetscAbsScalar(u[j][i + 1])) / g.dx +
                       PetscMax(PetscAbsScalar(v[j][i]), PetscAbsScalar(v[j + 1][i])) / g.dy;
      if (!(a <= r)) r = a; // NaN propagates
    }
  PetscCall(DMDAVecRestoreArrayRead(g.da, Vl, &v));
  PetscCall(DMDAVecRestoreArrayRead(g.da, Ul, &u));
  PetscCall(MPIU_Allreduce(&r, rate, 1, MPIU_REAL, MPIU_MAX, PETSC_COMM_WORLD));
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace dcflow
