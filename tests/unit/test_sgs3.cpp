// The sub-grid models on a 3D grid (Sgs::Apply3, src/les/sgs.cpp), on hand-set uniform shears, on 1 and 2
// ranks. A box of 2 x 1 x 1.5 m, 24 x 16 x 20 cells (dx, dy, dz all different, so Delta = (dx dy dz)^(1/3) is
// tested against its alternatives), one fluid rho = 1000, nu = 1e-3. Each case is a shear x_c = gamma x_d of
// one component c along another direction d (all six pairs), the sides normal to d slip walls (or a no-slip
// wall at x_d = 0 for Van Driest), the other two pairs periodic, so every cell-centred quantity is exact away
// from the two walls: S_cd = gamma / 2 the only strain, |S| = gamma.
//  (a) Smagorinsky: nu_t = (C_s Delta)^2 gamma with C_s = 0.17 (Lilly 1967), to 1e-9, in the cells 3 or more
//      from the walls; with a no-slip wall at x_d = 0 and Van Driest damping, nu_t = (C_s D Delta)^2 gamma,
//      D = 1 - exp(-x_d u_tau / (nu A+)), A+ = 26, u_tau = sqrt(nu gamma) (exact for a linear profile), the
//      wall cells included: each side's wall shear read from its own plane of cells.
//  (b) Dynamic: nu_t = 0 (the Germano identity for a linear field, the algebra of tests/unit/test_sgs.cpp
//  (a):
//      L has only the diagonal entry L_cc, M only M_cd, so L_ij M_ij = 0 for the trace-free parts too), with
//      z periodic (Lilly's average along z) and with z walls (the local average), to 1e-12 of what C = 1
//      gives.
// Breaking the edge term of one plane (S_cd = 0 for (c, d) = (0, 2)) fails (a) by 100 %; giving the Van
// Driest damping the wrong side's wall shear fails it by the damping.
#include "les/grid.hpp"
#include "les/sgs.hpp"
#include "unit/check.hpp"
#include <cmath>
#include <functional>

using namespace dcflow;

namespace {

constexpr double kGamma = 1.5, kNu = 1e-3, kRho = 1000;
constexpr PetscInt kN[3] = {24, 16, 20};
constexpr double kL[3] = {2, 1, 1.5};

struct Shear3 {
  Scene s;
  LesGrid g;
  Vec X[3] = {}, Xl[3] = {}, RHOl = nullptr, MUl = nullptr;
  Sgs sgs;
  // x_c = gamma x_d; the sides normal to d: slip, or a no-slip wall at x_d = 0.
  PetscErrorCode Create(int c, int d, bool wall, SgsModel model) {
    PetscFunctionBeginUser;
    s.lx = kL[0], s.ly = kL[1], s.lz = kL[2];
    for (int k = 0; k < 6; ++k) s.bc[k] = k / 2 == d ? Bc::Slip : Bc::Periodic;
    if (wall) s.bc[2 * d] = Bc::Wall;
    s.dense = {kRho, kNu}, s.ambient = {kRho, kNu};
    PetscCall(g.Create(s, kN[0], kN[1], kN[2]));
    for (int q = 0; q < 3; ++q) {
      PetscCall(DMCreateGlobalVector(g.da, &X[q]));
      PetscCall(DMCreateLocalVector(g.da, &Xl[q]));
      PetscCall(VecSet(X[q], 0));
    }
    PetscCall(DMCreateLocalVector(g.da, &RHOl));
    PetscCall(DMCreateLocalVector(g.da, &MUl));
    PetscCall(VecSet(RHOl, kRho));
    PetscCall(VecSet(MUl, kRho * kNu));
    // Face c of cell (i, j, k) sits at i dx (c = 0) or the cell centre (else) along x, and so on.
    PetscScalar ***x;
    const double h[3] = {g.dx, g.dy, g.dz};
    PetscCall(DMDAVecGetArray(g.da, X[c], &x));
    for (PetscInt k = g.zs; k < g.zs + g.zm; ++k)
      for (PetscInt j = g.ys; j < g.ys + g.ym; ++j)
        for (PetscInt i = g.xs; i < g.xs + g.xm; ++i) {
          const PetscInt at[3] = {i, j, k};
          x[k][j][i] = kGamma * (at[d] + 0.5) * h[d]; // d != c: the face's x_d is the cell centre's
        }
    PetscCall(DMDAVecRestoreArray(g.da, X[c], &x));
    PetscCall(PetscOptionsSetValue(NULL, "-les_sgs_van_driest", wall ? "1" : "0"));
    PetscCall(sgs.SetFromOptions(model));
    PetscCall(PetscOptionsClearValue(NULL, "-les_sgs_van_driest"));
    PetscCall(sgs.SetUp(g, s));
    PetscCall(g.FillVelocityGhosts3(X[0], X[1], X[2], Xl[0], Xl[1], Xl[2]));
    PetscCall(sgs.Apply3(g, Xl, RHOl, MUl));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  // fn(at, nu_t) over the owned cells.
  PetscErrorCode Each(const std::function<void(const PetscInt *, double)> &fn) {
    const PetscScalar ***mu;
    PetscFunctionBeginUser;
    PetscCall(DMDAVecGetArrayRead(g.da, MUl, &mu));
    for (PetscInt k = g.zs; k < g.zs + g.zm; ++k)
      for (PetscInt j = g.ys; j < g.ys + g.ym; ++j)
        for (PetscInt i = g.xs; i < g.xs + g.xm; ++i) {
          const PetscInt at[3] = {i, j, k};
          fn(at, mu[k][j][i] / kRho - kNu);
        }
    PetscCall(DMDAVecRestoreArrayRead(g.da, MUl, &mu));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscErrorCode Destroy() {
    PetscFunctionBeginUser;
    PetscCall(sgs.Destroy());
    for (int q = 0; q < 3; ++q) {
      PetscCall(VecDestroy(&X[q]));
      PetscCall(VecDestroy(&Xl[q]));
    }
    PetscCall(VecDestroy(&RHOl));
    PetscCall(VecDestroy(&MUl));
    PetscCall(g.Destroy());
    PetscFunctionReturn(PETSC_SUCCESS);
  }
};

} // namespace

int main(int argc, char **argv) {
  PetscCall(PetscInitialize(&argc, &argv, NULL, NULL));
  PetscMPIInt rank;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  const double h[3] = {kL[0] / kN[0], kL[1] / kN[1], kL[2] / kN[2]};
  const double delta = std::cbrt(h[0] * h[1] * h[2]);
  for (int c = 0; c < 3; ++c)
    for (int d = 0; d < 3; ++d) {
      if (c == d) continue;
      for (int wall = 0; wall <= 1; ++wall) { // (a) Smagorinsky, without and with a no-slip wall at x_d = 0
        Shear3 F;
        PetscCall(F.Create(c, d, wall, SgsModel::Smagorinsky));
        double worst = 0;
        PetscCall(F.Each([&](const PetscInt *at, double nut) {
          if (at[d] >= kN[d] - 3 || (!wall && at[d] < 3)) return;
          const double y = (at[d] + 0.5) * h[d];
          const double D = wall ? 1 - std::exp(-y * std::sqrt(kNu * kGamma) / kNu / 26.0) : 1.0;
          const double exact = std::pow(0.17 * D * delta, 2) * kGamma;
          worst = PetscMax(worst, std::fabs(nut - exact) / exact);
        }));
        worst = dctest::GMax(worst);
        CHECK_NEAR(worst, 0.0, 1e-9);
        if (!rank)
          std::printf(
              "(a) smagorinsky, x_%d = gamma x_%d%s: nu_t = (0.17 D Delta)^2 gamma to %.2e relative\n", c, d,
              wall ? ", no-slip wall, Van Driest" : "", worst);
        PetscCall(F.Destroy());
      }
      { // (b) dynamic: nu_t = 0
        Shear3 F;
        PetscCall(F.Create(c, d, false, SgsModel::Dynamic));
        double worst = 0;
        PetscCall(F.Each([&](const PetscInt *at, double nut) {
          if (at[d] >= 3 && at[d] < kN[d] - 3) worst = PetscMax(worst, std::fabs(nut));
        }));
        worst = dctest::GMax(worst);
        CHECK_NEAR(worst / (delta * delta * kGamma), 0.0, 1e-12);
        if (!rank)
          std::printf("(b) dynamic, x_%d = gamma x_%d (%s): max |nu_t| %.2e (C = 1 gives %.3e)\n", c, d,
                      d == 2 ? "local average" : "Lilly's z average", worst, delta * delta * kGamma);
        PetscCall(F.Destroy());
      }
    }
  const int rc = dctest::Finish();
  PetscCall(PetscFinalize());
  return rc;
}
