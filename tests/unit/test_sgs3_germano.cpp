// The dynamic model's coefficient on a 3D grid (Sgs::Apply3, src/les/sgs.cpp) against an independent serial
// evaluation of Germano's identity with Lilly's least squares (Germano, Piomelli, Moin & Cabot 1991, Phys.
// Fluids A 3, 1760; Lilly 1992, Phys. Fluids A 4, 633; the equations of the file head of src/les/sgs.hpp), on
// smooth analytic fields of several Fourier modes (not solenoidal: the model does not need it), on 1 and 2
// ranks. The reference, written from the equations with no DMDA:
//   u_c = (u_i + u_i+1)/2 per component; S_aa = (u_a(p + e_a) - u_a(p)) / h_a; for a != b the edge values
//   g_ab(q) = (u_a(q) - u_a(q - e_b))/h_b + (u_b(q) - u_b(q - e_a))/h_a at the low (a, b) edge of cell q and
//   S_ab(p) = (g(p) + g(p + e_a) + g(p + e_b) + g(p + e_a + e_b)) / 8; |S| = sqrt(2 S_ab S_ab) over all nine;
//   hat(.) = the 27-point (1/4, 1/2, 1/4)^3 test filter (periodic sides wrap, wall sides copy the edge cell),
//   alpha^2 = 4, Delta = (dx dy dz)^(1/3); L_ab = hat(u_a u_b) - hat(u_a) hat(u_b), M_ab = Delta^2 (hat(|S|
//   S_ab) - alpha^2 |hat S| hat S_ab), both made trace-free; C = <L_ab M_ab> / (2 <M_ab M_ab>) (0 where
//   <M M> <= 1e-300), <.> the mean along each z line when front and back are periodic (Lilly's homogeneous
//   direction), the test filter otherwise; nu_t = max(C Delta^2 |S|, -nu); Van Driest damping off.
// A 2 x 1 x 1.5 box, one fluid rho = 1000, nu = 2e-3 (the clip at -nu acts in some backscatter cells, on both
// sides alike), nu_t = (mu - mu0)/rho from the viscosity Apply3 returns. Two grids: 20 x 16 x 12 cells (2
// ranks split x) and 16 x 12 x 20 (2 ranks split z, so Lilly's z lines span the ranks); dx, dy, dz all
// different. Cases:
//  (A) all six sides periodic (Lilly's z average): every cell compared; and the Apply3 coefficient nu_t /
//      (Delta^2 |S|) is constant along each z line (unclipped cells with |S| >= 0.1 max |S|), C = C(i, j);
//      CoefMean() (the mean of C over the cells, Van Driest off) equals the reference's;
//  (B) x, y periodic, z slip walls (the local average): the cells at least 4 from the z walls compared (no
//      stencil of the chain - strain 1 face, two filters - reaches a face on or beyond a wall from there).
// Asserts per case: max |nu_t - nu_t,ref| / max |nu_t,ref| <= 1e-10; the spread of C along z and CoefMean to
// 1e-10 of max |C|; max nu_t > nu (not trivially 0); C of both signs, and both clipped and unclipped
// backscatter, among the compared cells.
// Measured, 1 and 2 ranks alike: max error (A) 5.1e-16 (x-split grid), 5.7e-16 (z-split); (B) 5.4e-16,
// 5.2e-16; z-line spread of C in (A) <= 5.6e-16 of max |C|; CoefMean to 3.3e-17 of max |C|; mean C over the
// compared cells (A) +7.87e-4, +2.51e-4, (B) +3.10e-3, +1.33e-3 (45 .. 48 % of the cells with C < 0, 151 ..
// 612 clipped); max nu_t 4.8e-3 .. 6.1e-3 m^2/s. < 2 s.
// Deliberate breaks of this reference (not of the library), errors relative to max |nu_t|: alpha^2 = 2 fails
// every case by 0.69 .. 0.72 (CoefMean x 2.7, x 6.2); the z-line average replaced by the test filter fails
// (A) by 0.82 and 1.04 ((B) unchanged, 5e-16, as it should); no trace-free parts: 0.41 .. 0.74; the shear
// strain from the cell's own low edge only (g(p)/2, no four-edge average): 0.24 .. 0.30, and the z-line
// spread 0.82. Delta = (dx dy dx)^(1/3) leaves nu_t unchanged (C Delta^2 is what the identity fixes, M ~
// Delta^2), only CoefMean catches it (x 1.16, x 0.71).
#include "les/grid.hpp"
#include "les/sgs.hpp"
#include "unit/check.hpp"
#include <cmath>
#include <vector>

using namespace dcflow;

namespace {

constexpr double kRho = 1000, kNu = 2e-3;
constexpr double kL[3] = {2, 1, 1.5};

// The analytic velocity component c at a point: a few Fourier modes, periodic on the box in x and y (and z,
// though case B does not need it); wavelengths 0.5 .. 2 (6 .. 20 cells).
double Vel(int c, double x, double y, double z) {
  const double tp = 2 * PETSC_PI, kx = tp / kL[0], ky = tp / kL[1], kz = tp / kL[2];
  switch (c) {
  case 0:
    return std::sin(kx * x + 0.3) * std::cos(ky * y - 0.4) * std::cos(kz * z + 0.2) +
           0.5 * std::cos(2 * kx * x + ky * y + 0.7) + 0.4 * std::sin(kx * x - kz * z + 1.1) +
           0.25 * std::cos(ky * y + 2 * kz * z - 0.5);
  case 1:
    return 0.8 * std::cos(kx * x + 0.5) * std::sin(ky * y + 0.1) * std::sin(kz * z + 0.9) +
           0.3 * std::sin(ky * y + 2 * kz * z + 0.4) + 0.45 * std::cos(3 * kx * x - ky * y + 0.2) +
           0.2 * std::sin(2 * kx * x + kz * z);
  default:
    return 0.6 * std::sin(kx * x + ky * y + 0.9) * std::cos(kz * z + 0.6) +
           0.35 * std::cos(2 * ky * y - kz * z + 0.3) + 0.3 * std::sin(2 * kx * x + 1.7) * std::cos(ky * y) +
           0.2 * std::cos(kx * x + 2 * kz * z - 1.2);
  }
}

// The serial reference on the whole grid. Faces: the analytic field at the face centre, face index wrapped
// on a periodic direction (the code's high boundary face is the low one, seen as a ghost); on a wall
// direction the analytic field continued (only cells whose stencils stay off the walls are compared).
struct Reference {
  PetscInt n[3];
  double h[3];
  bool per[3];
  std::vector<double> nut, coef, smag; // nu_t, C, |S| per cell
  PetscInt K(PetscInt i, PetscInt j, PetscInt k) const { return (k * n[1] + j) * n[0] + i; }
  // Face c (the low c-face) of cell p.
  double Face(int c, const PetscInt *p) const {
    double x[3];
    for (int d = 0; d < 3; ++d) {
      PetscInt q = p[d];
      if (per[d]) q = ((q % n[d]) + n[d]) % n[d];
      x[d] = (q + (d == c ? 0.0 : 0.5)) * h[d];
    }
    return Vel(c, x[0], x[1], x[2]);
  }
  // A cell index along d: wrapped (periodic) or clamped (zero gradient across a wall or slip side).
  PetscInt Cell(int d, PetscInt q) const {
    if (per[d]) return ((q % n[d]) + n[d]) % n[d];
    return PetscMin(PetscMax(q, 0), n[d] - 1);
  }
  // The (1/4, 1/2, 1/4)^3 test filter of a cell field at every cell.
  std::vector<double> Hat(const std::vector<double> &a) const {
    const double w[3] = {0.25, 0.5, 0.25};
    std::vector<double> out(a.size());
    for (PetscInt k = 0; k < n[2]; ++k)
      for (PetscInt j = 0; j < n[1]; ++j)
        for (PetscInt i = 0; i < n[0]; ++i) {
          double s = 0;
          for (int r = -1; r <= 1; ++r)
            for (int q = -1; q <= 1; ++q)
              for (int p = -1; p <= 1; ++p)
                s += w[p + 1] * w[q + 1] * w[r + 1] * a[K(Cell(0, i + p), Cell(1, j + q), Cell(2, k + r))];
          out[K(i, j, k)] = s;
        }
    return out;
  }
  void Compute(double alpha2) {
    const PetscInt N = n[0] * n[1] * n[2];
    // Cell-centred velocity and strain (S[a][b], b >= a stored, symmetric).
    std::vector<double> uc[3], S[3][3];
    for (int a = 0; a < 3; ++a) {
      uc[a].assign(N, 0.0);
      for (int b = a; b < 3; ++b) S[a][b].assign(N, 0.0);
    }
    smag.assign(N, 0.0);
    auto edge = [&](int a, int b, const PetscInt *q) { // g_ab at the low (a, b) edge of cell q
      PetscInt qa[3] = {q[0], q[1], q[2]}, qb[3] = {q[0], q[1], q[2]};
      qb[b] -= 1; // q - e_b
      qa[a] -= 1; // q - e_a
      return (Face(a, q) - Face(a, qb)) / h[b] + (Face(b, q) - Face(b, qa)) / h[a];
    };
    for (PetscInt k = 0; k < n[2]; ++k)
      for (PetscInt j = 0; j < n[1]; ++j)
        for (PetscInt i = 0; i < n[0]; ++i) {
          const PetscInt p[3] = {i, j, k}, m = K(i, j, k);
          double s2 = 0;
          for (int a = 0; a < 3; ++a) {
            PetscInt pa[3] = {i, j, k};
            pa[a] += 1;
            uc[a][m] = 0.5 * (Face(a, p) + Face(a, pa));
            S[a][a][m] = (Face(a, pa) - Face(a, p)) / h[a];
            s2 += S[a][a][m] * S[a][a][m];
            for (int b = a + 1; b < 3; ++b) {
              double g = 0;
              for (int db = 0; db <= 1; ++db)
                for (int da = 0; da <= 1; ++da) {
                  PetscInt q[3] = {i, j, k};
                  q[a] += da, q[b] += db;
                  g += edge(a, b, q);
                }
              S[a][b][m] = g / 8;
              s2 += 2 * S[a][b][m] * S[a][b][m]; // S_ab and S_ba
            }
          }
          smag[m] = std::sqrt(2 * s2);
        }
    // Filtered fields.
    std::vector<double> huc[3], huu[3][3], hS[3][3], hP[3][3];
    for (int a = 0; a < 3; ++a) huc[a] = Hat(uc[a]);
    for (int a = 0; a < 3; ++a)
      for (int b = a; b < 3; ++b) {
        std::vector<double> uu(N), P(N);
        for (PetscInt m = 0; m < N; ++m) uu[m] = uc[a][m] * uc[b][m], P[m] = smag[m] * S[a][b][m];
        huu[a][b] = Hat(uu), hS[a][b] = Hat(S[a][b]), hP[a][b] = Hat(P);
      }
    const double delta2 = std::pow(std::cbrt(h[0] * h[1] * h[2]), 2);
    std::vector<double> lm(N), mm(N);
    for (PetscInt m = 0; m < N; ++m) {
      double L[3][3], M[3][3], hs2 = 0;
      for (int a = 0; a < 3; ++a)
        for (int b = a; b < 3; ++b) hs2 += (a == b ? 1 : 2) * hS[a][b][m] * hS[a][b][m];
      const double hs = std::sqrt(2 * hs2);
      for (int a = 0; a < 3; ++a)
        for (int b = a; b < 3; ++b) {
          L[a][b] = L[b][a] = huu[a][b][m] - huc[a][m] * huc[b][m];
          M[a][b] = M[b][a] = delta2 * (hP[a][b][m] - alpha2 * hs * hS[a][b][m]);
        }
      const double lt = (L[0][0] + L[1][1] + L[2][2]) / 3, mt = (M[0][0] + M[1][1] + M[2][2]) / 3;
      for (int a = 0; a < 3; ++a) L[a][a] -= lt, M[a][a] -= mt;
      double s = 0, q = 0;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) s += L[a][b] * M[a][b], q += M[a][b] * M[a][b];
      lm[m] = s, mm[m] = q;
    }
    std::vector<double> alm, amm;
    if (per[2]) { // Lilly (1992): the mean along the homogeneous direction z
      alm.assign(N, 0.0), amm.assign(N, 0.0);
      for (PetscInt j = 0; j < n[1]; ++j)
        for (PetscInt i = 0; i < n[0]; ++i) {
          double s = 0, q = 0;
          for (PetscInt k = 0; k < n[2]; ++k) s += lm[K(i, j, k)], q += mm[K(i, j, k)];
          for (PetscInt k = 0; k < n[2]; ++k) alm[K(i, j, k)] = s / n[2], amm[K(i, j, k)] = q / n[2];
        }
    } else { // the test filter's local average
      alm = Hat(lm), amm = Hat(mm);
    }
    nut.assign(N, 0.0), coef.assign(N, 0.0);
    for (PetscInt m = 0; m < N; ++m) {
      const double c = amm[m] > 1e-300 ? alm[m] / (2 * amm[m]) : 0.0;
      coef[m] = c;
      nut[m] = PetscMax(c * delta2 * smag[m], -kNu);
    }
  }
};

// One case on an nx x ny x nz grid of the 2 x 1 x 1.5 box; z periodic (A) or slip walls (B), x and y
// periodic.
PetscErrorCode Case(const char *name, const PetscInt *nn, bool zper) {
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  Scene s;
  s.lx = kL[0], s.ly = kL[1], s.lz = kL[2];
  for (int k = 0; k < 6; ++k) s.bc[k] = k / 2 == 2 && !zper ? Bc::Slip : Bc::Periodic;
  s.dense = {kRho, kNu}, s.ambient = {kRho, kNu};
  LesGrid g;
  PetscCall(g.Create(s, nn[0], nn[1], nn[2]));
  Reference ref{{nn[0], nn[1], nn[2]}, {g.dx, g.dy, g.dz}, {true, true, zper}, {}, {}, {}};
  Vec X[3], Xl[3], RHOl, MUl, MU0l;
  for (int c = 0; c < 3; ++c) {
    PetscCall(DMCreateGlobalVector(g.da, &X[c]));
    PetscCall(DMCreateLocalVector(g.da, &Xl[c]));
    PetscScalar ***x;
    PetscCall(DMDAVecGetArray(g.da, X[c], &x));
    for (PetscInt k = g.zs; k < g.zs + g.zm; ++k)
      for (PetscInt j = g.ys; j < g.ys + g.ym; ++j)
        for (PetscInt i = g.xs; i < g.xs + g.xm; ++i) {
          const PetscInt p[3] = {i, j, k};
          x[k][j][i] = ref.Face(c, p);
        }
    PetscCall(DMDAVecRestoreArray(g.da, X[c], &x));
  }
  PetscCall(DMCreateLocalVector(g.da, &RHOl));
  PetscCall(VecDuplicate(RHOl, &MUl));
  PetscCall(VecDuplicate(RHOl, &MU0l));
  PetscCall(VecSet(RHOl, kRho));
  PetscCall(VecSet(MUl, kRho * kNu));
  PetscCall(VecCopy(MUl, MU0l));
  Sgs sgs;
  PetscCall(PetscOptionsSetValue(NULL, "-les_sgs_van_driest", "0"));
  if (zper) PetscCall(PetscOptionsSetValue(NULL, "-les_sgs_average", "spanwise")); // Lilly's z lines
  PetscCall(sgs.SetFromOptions(SgsModel::Dynamic));
  PetscCall(PetscOptionsClearValue(NULL, "-les_sgs_van_driest"));
  PetscCall(PetscOptionsClearValue(NULL, "-les_sgs_average"));
  PetscCall(sgs.SetUp(g, s));
  PetscCall(g.FillVelocityGhosts3(X[0], X[1], X[2], Xl[0], Xl[1], Xl[2]));
  PetscCall(sgs.Apply3(g, Xl, RHOl, MUl));

  // Which directions the ranks split (informational: the z-split grid puts Lilly's z lines across ranks).
  const double splitx = dctest::GMax(g.xm < nn[0]), splitz = dctest::GMax(g.zm < nn[2]);
  ref.Compute(4.0);                 // alpha = 2
  const PetscInt m0 = zper ? 0 : 4; // the compared cells: k in [m0, nz - m0)
  auto compared = [&](PetscInt k) { return k >= m0 && k < nn[2] - m0; };
  double nutmax = 0, nutpos = 0, smax = 0, cmax = 0, csum = 0, csum_all = 0;
  long n = 0, neg = 0, clipped = 0;
  for (PetscInt k = 0; k < nn[2]; ++k)
    for (PetscInt j = 0; j < nn[1]; ++j)
      for (PetscInt i = 0; i < nn[0]; ++i) {
        const PetscInt m = ref.K(i, j, k);
        csum_all += ref.coef[m];
        if (!compared(k)) continue;
        nutmax = PetscMax(nutmax, std::fabs(ref.nut[m])), nutpos = PetscMax(nutpos, ref.nut[m]);
        smax = PetscMax(smax, ref.smag[m]);
        cmax = PetscMax(cmax, std::fabs(ref.coef[m])), csum += ref.coef[m];
        ++n, neg += ref.coef[m] < 0, clipped += ref.nut[m] <= -kNu;
      }
  const double delta2 = std::pow(std::cbrt(g.dx * g.dy * g.dz), 2);
  // The Apply3 coefficient nu_t / (Delta^2 |S|) per z line: its min and max over the unclipped cells with |S|
  // >= 0.1 max |S| (the ratio is well conditioned there), reduced over the ranks.
  const PetscInt nl = nn[0] * nn[1];
  std::vector<double> rmin(nl, 1e300), rmax(nl, -1e300);
  double worst = 0;
  long owned = 0;
  {
    const PetscScalar ***mu, ***mu0;
    PetscCall(DMDAVecGetArrayRead(g.da, MUl, &mu));
    PetscCall(DMDAVecGetArrayRead(g.da, MU0l, &mu0));
    for (PetscInt k = g.zs; k < g.zs + g.zm; ++k)
      for (PetscInt j = g.ys; j < g.ys + g.ym; ++j)
        for (PetscInt i = g.xs; i < g.xs + g.xm; ++i) {
          if (!compared(k)) continue;
          const PetscInt m = ref.K(i, j, k);
          const double nut = (mu[k][j][i] - mu0[k][j][i]) / kRho;
          worst = PetscMax(worst, std::fabs(nut - ref.nut[m]));
          ++owned;
          if (nut > -kNu * (1 - 1e-6) && ref.smag[m] >= 0.1 * smax) {
            const double r = nut / (delta2 * ref.smag[m]);
            rmin[j * nn[0] + i] = PetscMin(rmin[j * nn[0] + i], r);
            rmax[j * nn[0] + i] = PetscMax(rmax[j * nn[0] + i], r);
          }
        }
    PetscCall(DMDAVecRestoreArrayRead(g.da, MU0l, &mu0));
    PetscCall(DMDAVecRestoreArrayRead(g.da, MUl, &mu));
  }
  worst = dctest::GMax(worst) / nutmax;
  owned = (long)dctest::GSum(owned);
  CHECK(owned == n);
  CHECK(nutpos > kNu);                 // not trivially zero: nu_t > nu somewhere
  CHECK(neg > 0 && neg < n);           // both signs of C among the compared cells
  CHECK(clipped > 0 && clipped < neg); // both branches of the clip at -nu
  CHECK_NEAR(worst, 0.0, 1e-10);
  if (!rank)
    std::printf(
        "(%s) %s, %d x %d x %d: %ld cells, max |nu_t - nu_t,ref| / max |nu_t,ref| = %.3e (max |nu_t| "
        "%.4e m^2/s, max nu_t %.4e; %ld cells with C < 0, %ld clipped at -nu); mean C %.6e; split x %d, "
        "z %d\n",
        zper ? "A" : "B", name, (int)nn[0], (int)nn[1], (int)nn[2], n, worst, nutmax, nutpos, neg, clipped,
        csum / n, (int)splitx, (int)splitz);
  if (zper) {
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, rmin.data(), (int)nl, MPI_DOUBLE, MPI_MIN, PETSC_COMM_WORLD));
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, rmax.data(), (int)nl, MPI_DOUBLE, MPI_MAX, PETSC_COMM_WORLD));
    double spread = 0;
    long lines = 0;
    for (PetscInt l = 0; l < nl; ++l)
      if (rmax[l] >= rmin[l]) spread = PetscMax(spread, rmax[l] - rmin[l]), ++lines;
    spread /= cmax;
    CHECK(lines > nl / 2);
    CHECK_NEAR(spread, 0.0, 1e-10);
    // CoefMean: the mean of C over the cells (Van Driest off, unclipped).
    const double cm = csum_all / ((double)nn[0] * nn[1] * nn[2]);
    CHECK_NEAR((sgs.CoefMean() - cm) / cmax, 0.0, 1e-10);
    if (!rank)
      std::printf(
          "(A) %s: C = nu_t / (Delta^2 |S|) along z: max spread %.3e of max |C| over %ld of %ld lines; "
          "CoefMean %.10e, reference %.10e (difference %.2e of max |C|)\n",
          name, spread, lines, (long)nl, sgs.CoefMean(), cm, std::fabs(sgs.CoefMean() - cm) / cmax);
  }
  PetscCall(sgs.Destroy());
  for (int c = 0; c < 3; ++c) {
    PetscCall(VecDestroy(&X[c]));
    PetscCall(VecDestroy(&Xl[c]));
  }
  for (Vec *w : {&RHOl, &MUl, &MU0l}) PetscCall(VecDestroy(w));
  PetscCall(g.Destroy());
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace

int main(int argc, char **argv) {
  PetscCall(PetscInitialize(&argc, &argv, NULL, NULL));
  const PetscInt xsplit[3] = {20, 16, 12}, zsplit[3] = {16, 12, 20}; // 2 ranks: split along x, along z
  for (bool zper : {true, false}) {
    PetscCall(Case("x-split grid", xsplit, zper));
    PetscCall(Case("z-split grid", zsplit, zper));
  }
  int code = dctest::Finish();
  PetscCall(PetscFinalize());
  return code;
}
