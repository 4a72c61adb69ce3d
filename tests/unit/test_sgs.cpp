// The sub-grid models (src/les/sgs.cpp) on fields set by hand, on 1 and 2 ranks:
//  (a) dynamic model, laminar uniform shear u = gamma y: nu_t = 0 (Germano identity, algebra below), Van
//      Driest damping off and on;
//  (b) Smagorinsky on the same shear: nu_t = (C_s D Delta)^2 |S| with |S| = gamma, exactly, without and with
//      Van Driest damping at a no-slip floor (where u_tau = sqrt(nu gamma) is exact for a linear profile);
//      dynamic model on a resolved turbulent-like field (mean shear + random k^-5/3 eddies tilted against
//      it): mean coefficient > 0 and volume-mean nu_t > 0 (net forward scatter); with the mirrored tilt, < 0;
//      on an isotropic random field the coefficient is odd in u;
//  (c) mu + rho nu_t >= 0 in every cell, ghosts included, although some cells backscatter (their coefficient
//      < 0) by more than the molecular viscosity.
// Prints a "fingerprint" line that the unit_sgs_ranks test compares between 1 and 2 ranks.
#include "les/grid.hpp"
#include "les/sgs.hpp"
#include "unit/check.hpp"
#include <array>
#include <cstdint>
#include <functional>
#include <vector>

using namespace dcflow;
using Fn = std::function<double(double, double)>;

namespace {

// Face velocities from analytic functions: u(i,j) at (i dx, (j+1/2) dy), v(i,j) at ((i+1/2) dx, j dy).
PetscErrorCode SetFaces(const LesGrid &g, const Fn &uf, const Fn &vf, Vec U, Vec V) {
  PetscScalar **u, **v;
  PetscFunctionBeginUser;
  PetscCall(DMDAVecGetArray(g.da, U, &u));
  PetscCall(DMDAVecGetArray(g.da, V, &v));
  for (PetscInt j = g.ys; j < g.ys + g.ym; ++j)
    for (PetscInt i = g.xs; i < g.xs + g.xm; ++i) {
      u[j][i] = uf(i * g.dx, g.Yc(j));
      v[j][i] = vf(g.Xc(i), j * g.dy);
    }
  PetscCall(DMDAVecRestoreArray(g.da, V, &v));
  PetscCall(DMDAVecRestoreArray(g.da, U, &u));
  PetscFunctionReturn(PETSC_SUCCESS);
}

// Face velocities from a stream function psi at the cell corners (x_i, y_j): u = d(psi)/dy, v = -d(psi)/dx as
// differences along each face, so the discrete divergence of every cell vanishes identically.
PetscErrorCode SetFromStream(const LesGrid &g, const Fn &psi, Vec U, Vec V) {
  PetscScalar **u, **v;
  PetscFunctionBeginUser;
  PetscCall(DMDAVecGetArray(g.da, U, &u));
  PetscCall(DMDAVecGetArray(g.da, V, &v));
  for (PetscInt j = g.ys; j < g.ys + g.ym; ++j)
    for (PetscInt i = g.xs; i < g.xs + g.xm; ++i) {
      const double x = i * g.dx, y = j * g.dy, p = psi(x, y);
      u[j][i] = (psi(x, y + g.dy) - p) / g.dy;
      v[j][i] = -(psi(x + g.dx, y) - p) / g.dx;
    }
  PetscCall(DMDAVecRestoreArray(g.da, V, &v));
  PetscCall(DMDAVecRestoreArray(g.da, U, &u));
  PetscFunctionReturn(PETSC_SUCCESS);
}

// One field set up on a grid, the model applied; mu0, rho, nut, mu read back per cell.
struct Field {
  Scene s;
  LesGrid g;
  Vec U = nullptr, V = nullptr, Ul = nullptr, Vl = nullptr, RHOl = nullptr, MUl = nullptr, MU0l = nullptr;
  Sgs sgs;
  PetscErrorCode Create(PetscInt nx, PetscInt ny) {
    PetscFunctionBeginUser;
    PetscCall(g.Create(s, nx, ny));
    PetscCall(DMCreateGlobalVector(g.da, &U));
    PetscCall(VecDuplicate(U, &V));
    PetscCall(DMCreateLocalVector(g.da, &Ul));
    for (Vec *w : {&Vl, &RHOl, &MUl, &MU0l}) PetscCall(VecDuplicate(Ul, w));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  // rho and mu = rho nu in every local cell, ghosts included, from the fluid a cell centre lies in.
  PetscErrorCode FillFluids(const std::function<bool(double, double)> &dense) {
    PetscScalar **rho, **mu;
    PetscInt gxs, gys, gxm, gym;
    PetscFunctionBeginUser;
    PetscCall(DMDAGetGhostCorners(g.da, &gxs, &gys, NULL, &gxm, &gym, NULL));
    PetscCall(DMDAVecGetArray(g.da, RHOl, &rho));
    PetscCall(DMDAVecGetArray(g.da, MUl, &mu));
    for (PetscInt j = gys; j < gys + gym; ++j)
      for (PetscInt i = gxs; i < gxs + gxm; ++i) {
        const Fluid &fl = dense(g.Xc(i), g.Yc(j)) ? s.dense : s.ambient;
        rho[j][i] = fl.rho, mu[j][i] = fl.Mu();
      }
    PetscCall(DMDAVecRestoreArray(g.da, MUl, &mu));
    PetscCall(DMDAVecRestoreArray(g.da, RHOl, &rho));
    PetscCall(VecCopy(MUl, MU0l));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscErrorCode Apply(SgsModel model, bool van_driest) {
    PetscFunctionBeginUser;
    PetscCall(PetscOptionsSetValue(NULL, "-les_sgs_van_driest", van_driest ? "1" : "0"));
    PetscCall(sgs.SetFromOptions(model));
    PetscCall(PetscOptionsClearValue(NULL, "-les_sgs_van_driest"));
    PetscCall(sgs.SetUp(g, s));
    PetscCall(g.FillVelocityGhosts(U, V, Ul, Vl));
    PetscCall(sgs.Apply(g, Ul, Vl, RHOl, MUl));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  // Calls fn(i, j, rho, mu0, mu) over the owned cells (or over the ghosted box with ghosts = true).
  PetscErrorCode Each(bool ghosts,
                      const std::function<void(PetscInt, PetscInt, double, double, double)> &fn) {
    const PetscScalar **rho, **mu, **mu0;
    PetscInt gxs, gys, gxm, gym;
    PetscFunctionBeginUser;
    PetscCall(DMDAGetGhostCorners(g.da, &gxs, &gys, NULL, &gxm, &gym, NULL));
    if (!ghosts) gxs = g.xs, gys = g.ys, gxm = g.xm, gym = g.ym;
    PetscCall(DMDAVecGetArrayRead(g.da, RHOl, &rho));
    PetscCall(DMDAVecGetArrayRead(g.da, MUl, &mu));
    PetscCall(DMDAVecGetArrayRead(g.da, MU0l, &mu0));
    for (PetscInt j = gys; j < gys + gym; ++j)
      for (PetscInt i = gxs; i < gxs + gxm; ++i) fn(i, j, rho[j][i], mu0[j][i], mu[j][i]);
    PetscCall(DMDAVecRestoreArrayRead(g.da, MU0l, &mu0));
    PetscCall(DMDAVecRestoreArrayRead(g.da, MUl, &mu));
    PetscCall(DMDAVecRestoreArrayRead(g.da, RHOl, &rho));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscErrorCode Destroy() {
    PetscFunctionBeginUser;
    PetscCall(sgs.Destroy());
    for (Vec *w : {&U, &V, &Ul, &Vl, &RHOl, &MUl, &MU0l}) PetscCall(VecDestroy(w));
    PetscCall(g.Destroy());
    PetscFunctionReturn(PETSC_SUCCESS);
  }
};

// The shear scene: a 2 x 1 box, 48 x 32 cells (dx = 1/24 != dy = 1/32, so Delta = (dx dy dx)^(1/3) is tested
// against its alternatives), one fluid rho = 1000, nu = 1e-3 (y+ = y sqrt(gamma/nu) spans 0..39, so the Van
// Driest factor 1 - exp(-y+/26) varies from 0.02 to 0.77 across the box).
constexpr double kGamma = 1.5, kNu = 1e-3, kRho = 1000;
constexpr PetscInt kNx = 48, kNy = 32;

PetscErrorCode ShearCase(SgsModel model, bool van_driest, Bc bottom, Field *F) {
  PetscFunctionBeginUser;
  F->s.lx = 2, F->s.ly = 1;
  F->s.bc = {Bc::Slip, Bc::Slip, bottom, Bc::Slip};
  F->s.dense = {kRho, kNu}, F->s.ambient = {kRho, kNu};
  PetscCall(F->Create(kNx, kNy));
  PetscCall(SetFaces(
      F->g, [](double, double y) { return kGamma * y; }, [](double, double) { return 0.0; }, F->U, F->V));
  PetscCall(F->FillFluids([](double, double) { return true; }));
  PetscCall(F->Apply(model, van_driest));
  PetscFunctionReturn(PETSC_SUCCESS);
}

// Cells at least m cells from the left, right and top boundaries, and from the bottom unless floor = true.
bool Inside(const LesGrid &g, PetscInt i, PetscInt j, PetscInt m, bool floor) {
  return i >= m && i < g.nx - m && j < g.ny - m && (floor || j >= m);
}

// A deterministic random stream (splitmix64), identical on every rank and platform.
struct Rng {
  uint64_t x;
  double Next() {
    uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return (double)((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  }
};

} // namespace

int main(int argc, char **argv) {
  PetscCall(PetscInitialize(&argc, &argv, NULL, NULL));
  PetscMPIInt rank;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);

  // (a) Dynamic model, u = gamma y, v = 0. Away from the side boundaries every cell-centred quantity is
  // exact: u_c = gamma y (a linear function), S11 = S22 = 0, S12 = gamma/2, |S| = gamma. The test filter
  // (weights 1/4, 1/2, 1/4) maps a linear function to itself and a constant to itself, and has second moment
  // dy^2/2 in y, so
  //   L11 = hat(u u) - hat(u)^2 = gamma^2 dy^2/2,   L22 = hat(v v) - hat(v)^2 = 0,   L12 = hat(u v) -
  //   hat(u)hat(v) = 0 M_ij = Delta^2 (hat(|S| S_ij) - alpha^2 |hat S| hat S_ij) = Delta^2 (1 - alpha^2)
  //   gamma S_ij: only M12 != 0.
  // L is diagonal and M off-diagonal, so L_ij M_ij = 0 (also for the trace-free part of L), hat(L M) = 0 and
  // C = hat(L M) / (2 hat(M M)) = 0 with hat(M M) = 2 M12^2 > 0: nu_t = 0, exactly (v = 0 and S11 = S22 = 0
  // are exact zeros in floating point, so the products vanish bit for bit). The filters reach 2 cells and the
  // strain 1 further, so cells 3 or more from the slip boundaries (where the mirrored ghosts bend the
  // profile) see only the linear field. With a no-slip floor the antisymmetric ghost u(-1) = -u(0) continues
  // u = gamma y exactly, so the floor rows are exact too; Van Driest damping multiplies C = 0 and changes
  // nothing.
  const double delta = std::cbrt((2.0 / kNx) * (1.0 / kNy) * (2.0 / kNx)); // (dx dy dz)^(1/3), dz = dx
  const double scale = delta * delta * kGamma;                             // nu_t for a coefficient of 1
  for (int vd = 0; vd <= 1; ++vd) {
    Field F;
    PetscCall(ShearCase(SgsModel::Dynamic, vd, vd ? Bc::Wall : Bc::Slip, &F));
    double worst = 0;
    long n = 0;
    PetscCall(F.Each(false, [&](PetscInt i, PetscInt j, double rho, double mu0, double mu) {
      if (!Inside(F.g, i, j, 3, vd)) return;
      worst = PetscMax(worst, std::fabs((mu - mu0) / rho)), ++n;
    }));
    worst = dctest::GMax(worst);
    // Round-off bar: 1e-12 of the nu_t a unit coefficient would give (the algebra says exactly 0).
    CHECK(dctest::GSum(n) == (vd ? (kNx - 6) * (kNy - 3) : (kNx - 6) * (kNy - 6)));
    CHECK_NEAR(worst / scale, 0.0, 1e-12);
    if (!rank)
      std::printf("(a) dynamic, shear, Van Driest %s: max |nu_t| in the interior %.3e (C=1 would give %.3e); "
                  "max over all cells %.3e\n",
                  vd ? "on, no-slip floor" : "off", worst, scale, F.sgs.NutMax());
    PetscCall(F.Destroy());
  }

  // (b1) Smagorinsky on the same shear: nu_t = (C_s Delta)^2 |S|, |S| = sqrt(2 S_ij S_ij) = gamma, C_s = 0.17
  // (Lilly 1967; the model's default, sgs.hpp). With Van Driest on and a no-slip floor:
  // u_tau = sqrt(nu |u_c(j=0)| / (dy/2)) = sqrt(nu gamma) exactly for the linear profile, so
  // nu_t = (C_s (1 - exp(-y u_tau / (nu A+))) Delta)^2 gamma with A+ = 26 (Van Driest 1956), floor rows
  // included.
  for (int vd = 0; vd <= 1; ++vd) {
    Field F;
    PetscCall(ShearCase(SgsModel::Smagorinsky, vd, vd ? Bc::Wall : Bc::Slip, &F));
    double worst = 0;
    PetscCall(F.Each(false, [&](PetscInt i, PetscInt j, double rho, double mu0, double mu) {
      if (!Inside(F.g, i, j, 3, vd)) return;
      const double d = vd ? 1 - std::exp(-F.g.Yc(j) * std::sqrt(kNu * kGamma) / kNu / 26.0) : 1.0;
      const double exact = std::pow(0.17 * d * delta, 2) * kGamma;
      worst = PetscMax(worst, std::fabs((mu - mu0) / rho - exact) / exact);
    }));
    worst = dctest::GMax(worst);
    CHECK_NEAR(worst, 0.0, 1e-9); // relative; mu - mu0 loses ~1e-13 of nu_t / nu ~ 1e-1..1e2
    if (!rank)
      std::printf("(b) smagorinsky, shear, Van Driest %s: nu_t = (0.17 D Delta)^2 gamma to %.2e relative "
                  "(undamped value %.6e)\n",
                  vd ? "on" : "off", worst, std::pow(0.17 * delta, 2) * kGamma);
    PetscCall(F.Destroy());
  }

  // (b2) Dynamic model on a resolved turbulent-like field: the mean shear u = gamma y (gamma = 1, no-slip
  // floor, slip elsewhere, Van Driest on) plus random eddies, psi' = A sin(pi x/2) sin(pi y) sum_n (a_n/k_n)
  // cos(k_n . x + phi_n), 64 modes with |k| log-spaced from 2 pi/0.5 to 2 pi/(6 dy) (the shortest wave spans
  // 6 cells: resolved), a_n^2 ~ E(k) dk ~ k^-5/3 k (log spacing: dk ~ k), random phases, rms u' ~ 0.1 gamma
  // ly. In 2D the leading term of the resolved transfer vanishes identically (the gradient-model estimate
  // L_ij ~ du_i/dx_k du_j/dx_k gives L_ij S_ij = tr(S^3) - tr(Omega^2 S) = 0 for a trace-free 2x2 S), and L
  // is even, M odd in u, so for random phases the mean coefficient has no sign (measured over 24 such fields:
  // 12 positive). What sets the sign is the transfer the field carries: eddies tilted against the shear
  // (directions 18..72 deg, k_x k_y > 0, so <u'v'> < 0 and the production -<u'v'> dU/dy > 0: the
  // shear-turbulence Reynolds stress, energy from the mean to the eddies, forward) must give C > 0 on
  // average; the mirrored tilt (k_x k_y < 0, eddies returning energy to the shear, Orr 1907) must give C < 0,
  // backscatter. Measured over 8 seeds at 96 x 48 and 64 x 32: the sign of CoefMean and of the interior mean
  // nu_t follows the tilt every time.
  const auto modes = [](uint64_t seed, double kmin, double kmax, double th0, double th1, int tilt) {
    std::vector<std::array<double, 4>> md; // kx, ky, psi amplitude, phase
    Rng r{seed};
    const int m = 64;
    for (int q = 0; q < m; ++q) {
      const double k = kmin * std::pow(kmax / kmin, q / (m - 1.0));
      double th = th0 + (th1 - th0) * r.Next();
      if (tilt < 0) th = PETSC_PI - th;
      md.push_back(
          {k * std::cos(th), k * std::sin(th), std::pow(k, -1.0 / 3.0) / k, 2 * PETSC_PI * r.Next()});
    }
    double norm = 0; // sum of velocity amplitudes: max |u'| <= 1
    for (const auto &q : md) norm += q[2] * std::hypot(q[0], q[1]);
    for (auto &q : md) q[2] /= norm;
    return md;
  };
  const auto sum = [](const std::vector<std::array<double, 4>> &md, double x, double y) {
    double s = 0;
    for (const auto &q : md) s += q[2] * std::cos(q[0] * x + q[1] * y + q[3]);
    return s;
  };
  double fp[7] = {}; // fingerprint
  for (int tilt = 1; tilt >= -1; tilt -= 2) {
    Field F;
    F.s.lx = 2, F.s.ly = 1;
    F.s.bc = {Bc::Slip, Bc::Slip, Bc::Wall, Bc::Slip};
    F.s.dense = {1, 1e-5}, F.s.ambient = {1, 1e-5};
    const PetscInt nx = 96, ny = 48;
    PetscCall(F.Create(nx, ny));
    const auto md =
        modes(7, 2 * PETSC_PI / 0.5, 2 * PETSC_PI / (6.0 / ny), 0.1 * PETSC_PI, 0.4 * PETSC_PI, tilt);
    PetscCall(SetFromStream(
        F.g,
        [&](double x, double y) {
          return 0.5 * y * y + 0.2 * std::sin(PETSC_PI * x / 2) * std::sin(PETSC_PI * y) * sum(md, x, y);
        },
        F.U, F.V));
    PetscCall(F.FillFluids([](double, double) { return true; }));
    PetscCall(F.Apply(SgsModel::Dynamic, true));
    double all = 0, in = 0, mumin = 1e300;
    long nin = 0, back = 0;
    PetscCall(F.Each(false, [&](PetscInt i, PetscInt j, double rho, double mu0, double mu) {
      const double nut = (mu - mu0) / rho;
      all += nut, back += mu < mu0;
      if (Inside(F.g, i, j, 3, false)) in += nut, ++nin;
    }));
    PetscCall(
        F.Each(true, [&](PetscInt, PetscInt, double, double, double mu) { mumin = PetscMin(mumin, mu); }));
    all = dctest::GSum(all) / (nx * ny), in = dctest::GSum(in) / dctest::GSum(nin),
    back = (long)dctest::GSum(back), mumin = dctest::GMin(mumin);
    const double cm = F.sgs.CoefMean();
    if (tilt > 0) {
      CHECK(cm > 0);  // forward scatter on average
      CHECK(all > 0); // volume mean nu_t
      CHECK(in > 0);  // the same without the 3-cell boundary band (where the slip ghosts bend the shear)
    } else {
      CHECK(cm < 0); // backscatter on average
      CHECK(in < 0);
    }
    CHECK(mumin >= 0); // (c)
    fp[tilt > 0 ? 0 : 2] = cm, fp[tilt > 0 ? 1 : 3] = in;
    if (!rank)
      std::printf("(b) dynamic, shear + eddies tilted %s the shear: CoefMean %+.6e, mean nu_t %+.6e "
                  "(interior %+.6e) m^2/s, backscatter in %ld of %ld cells, min mu_total %.3e\n",
                  tilt > 0 ? "against" : "with", cm, all, in, back, (long)(nx * ny), mumin);
    PetscCall(F.Destroy());
  }

  // (b3), (c) An isotropic random solenoidal field in a unit box, 64 x 64 cells, no-slip walls (Van Driest
  // on): psi = sin(pi x) sin(pi y) sum_n (a_n/k_n) cos(k_n . x + phi_n), the same spectrum from 2 pi/0.5 to
  // 2 pi/(8 dx), directions uniform. (b3): the coefficient is odd in u (L even, M odd), so CoefMean(-u) =
  // -CoefMean(u) to round-off. (c): two fluids, dense rho = 1000, nu = 1e-6 (x < 1/2) and ambient rho = 1,
  // nu = 1e-4: the clip nu_t >= -max(nu) alone cannot keep the dense side's total viscosity >= 0, the clip of
  // mu + rho nu_t at 0 must; some cells backscatter below -nu (clipped to mu_total = 0).
  double cms[2];
  for (int sg = 1; sg >= -1; sg -= 2) {
    Field F;
    F.s.lx = 1, F.s.ly = 1;
    F.s.bc = {Bc::Wall, Bc::Wall, Bc::Wall, Bc::Wall};
    F.s.dense = {1000, 1e-6}, F.s.ambient = {1, 1e-4};
    const PetscInt n = 64;
    PetscCall(F.Create(n, n));
    const auto md = modes(20240611, 2 * PETSC_PI / 0.5, 2 * PETSC_PI / (8.0 / n), 0, 2 * PETSC_PI, 1);
    PetscCall(SetFromStream(
        F.g,
        [&](double x, double y) {
          return sg * std::sin(PETSC_PI * x) * std::sin(PETSC_PI * y) * sum(md, x, y);
        },
        F.U, F.V));
    PetscCall(F.FillFluids([](double x, double) { return x < 0.5; }));
    PetscCall(F.Apply(SgsModel::Dynamic, true));
    double mumin = 1e300, nutmin = 1e300;
    long back = 0, deep = 0;
    PetscCall(F.Each(false, [&](PetscInt, PetscInt, double rho, double mu0, double mu) {
      back += mu < mu0;          // backscatter: a negative coefficient
      deep += mu <= 1e-12 * mu0; // clipped to 0: the raw nu_t reached below -nu
      nutmin = PetscMin(nutmin, (mu - mu0) / rho);
    }));
    PetscCall(
        F.Each(true, [&](PetscInt, PetscInt, double, double, double mu) { mumin = PetscMin(mumin, mu); }));
    back = (long)dctest::GSum(back), deep = (long)dctest::GSum(deep), mumin = dctest::GMin(mumin),
    nutmin = dctest::GMin(nutmin);
    cms[sg > 0 ? 0 : 1] = F.sgs.CoefMean();
    CHECK(back > 0);
    CHECK(deep > 0);
    CHECK(mumin >= 0);
    if (sg > 0) fp[4] = cms[0], fp[5] = back, fp[6] = deep;
    if (!rank)
      std::printf(
          "(c) dynamic, isotropic random field, sign %+d: CoefMean %+.6e, backscatter in %ld of %ld cells, "
          "clipped in %ld; min nu_t %.6e, min mu_total %.3e\n",
          sg, cms[sg > 0 ? 0 : 1], back, (long)(n * n), deep, nutmin, mumin);
    PetscCall(F.Destroy());
  }
  CHECK_NEAR(cms[0] + cms[1], 0.0, 1e-12 * std::fabs(cms[0]));
  if (!rank)
    std::printf("fingerprint %.12e %.12e %.12e %.12e %.12e %.0f %.0f\n", fp[0], fp[1], fp[2], fp[3], fp[4],
                fp[5], fp[6]);
  int code = dctest::Finish();
  PetscCall(PetscFinalize());
  return code;
}
