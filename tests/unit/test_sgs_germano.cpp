// The dynamic model's coefficient (src/les/sgs.cpp) against an independent serial evaluation of Germano's
// identity with Lilly's least squares (Germano, Piomelli, Moin & Cabot 1991; Lilly 1992; the equations of the
// file head of src/les/sgs.hpp), on smooth analytic solenoidal fields of a few Fourier modes, on 1 and 2
// ranks:
//   S_ij from the MAC faces (second order: normal strains across a cell, the shear strain averaged from the
//   four corners), |S| = sqrt(2 S_ij S_ij), cell-centred velocities u_c = (u_i + u_i+1)/2; hat(.) = the
//   (1/4, 1/2, 1/4) x (1/4, 1/2, 1/4) test filter, alpha = 2; L_ij = hat(u_i u_j) - hat(u_i) hat(u_j),
//   M_ij = Delta^2 (hat(|S| S_ij) - alpha^2 |hat S| hat S_ij), both made trace-free (2D: the isotropic parts
//   go to the pressure); C = <L_ij M_ij> / (2 <M_kl M_kl>) with <.> the same test filter; nu_t = C Delta^2
//   |S|, Delta = (dx dy dx)^(1/3); clipped at nu_t >= -nu. Van Driest damping off.
// Two cases: (interior) a mean shear plus three modes, compared on the cells at least 4 from every boundary,
// where no stencil of the chain (strain 1 face, two filters) reaches a boundary ghost; (whole box) three
// modes under an envelope that vanishes on the slip walls, every cell compared, the reference continuing the
// faces and the filtered fields beyond the walls by the mirror rules of grid.hpp. Asserts, per case:
//  (1) nu_t(Sgs::Apply) = (mu - mu0)/rho equals the independent nu_t cell by cell to 1e-10 relative (plus
//  1e-16
//      of max |nu_t| where C changes sign); the coefficient has both signs and the field is not laminar
//      (max |L M| > 0), so a wrong factor or a wrong filter cannot pass;
//  (2) the modelled SGS dissipation eps = sum nu_t |S|^2 (= -tau_ij S_ij summed over the compared cells, with
//      tau_ij = -2 nu_t S_ij) equals the independent value to 1e-10 relative, and is positive (net forward
//      scatter for these fields);
//  (3) whole box: Sgs::CoefMean(), the diagnostics' sgs_coef_mean, equals the mean of the independent C over
//      the cells to 1e-10 relative.
#include "les/grid.hpp"
#include "les/sgs.hpp"
#include "unit/check.hpp"
#include <cmath>
#include <functional>
#include <vector>

using namespace dcflow;

namespace {

// Case 1, the interior: a stream function of a mean shear and three oblique Fourier modes (wavelengths 0.35
// .. 1.1, 11 .. 35 cells: resolved, so the test filter sees a non-trivial L_ij M_ij).
double PsiInterior(double x, double y) {
  const double tp = 2 * PETSC_PI;
  return 0.5 * y * y + 0.08 * std::sin(tp * (x / 1.1 + 0.3)) * std::cos(tp * (y / 0.7 + 0.1)) +
         0.05 * std::cos(tp * (x / 0.45 + y / 0.6) + 1.1) + 0.03 * std::sin(tp * (-x / 0.35 + y / 0.5) + 0.4);
}
// Case 2, the whole box: psi = 0 on the boundary of the 2 x 1 box (no flow through the slip walls, so the
// wall faces' u(0) = u(nx) = v(0) = v(ny) = 0 that FillVelocityGhosts imposes are the field's own), the same
// modes under the envelope sin(pi x / 2) sin(pi y).
double PsiBox(double x, double y) {
  const double tp = 2 * PETSC_PI;
  return std::sin(PETSC_PI * x / 2) * std::sin(PETSC_PI * y) *
         (0.3 + 0.1 * std::cos(tp * (x / 0.45 + y / 0.6) + 1.1) +
          0.06 * std::sin(tp * (-x / 0.35 + y / 0.5) + 0.4));
}

// Serial reference on the whole nx x ny grid, written from the equations (no DMDA): the faces come from the
// analytic stream function, u = dpsi/dy, v = -dpsi/dx as differences along each face. With walls = true (case
// 2) the faces beyond a slip wall are the mirror images of grid.hpp's rules (normal velocity odd about the
// wall, tangential even) and the test filter continues a cell field by its edge value (zero gradient), as the
// code's ghosts do; without (case 1) only cells whose stencils stay inside the box are meaningful.
struct Reference {
  PetscInt nx, ny;
  double dx, dy;
  double (*psi)(double, double);
  bool walls;
  std::vector<double> nut, s2, coef; // nu_t, |S|^2 and the coefficient C per cell
  std::vector<double> lm;            // L_ij M_ij before the second filter
  double Face(PetscInt i, PetscInt j, bool xface) const {
    const double x = i * dx, y = j * dy;
    return xface ? (psi(x, y + dy) - psi(x, y)) / dy : -(psi(x + dx, y) - psi(x, y)) / dx;
  }
  double U(PetscInt i, PetscInt j) const {                                         // left face of cell (i, j)
    if (walls && (j < 0 || j >= ny)) return U(i, j < 0 ? -1 - j : 2 * ny - 1 - j); // tangential: even
    if (walls && (i < 0 || i > nx)) return -U(i < 0 ? -i : 2 * nx - i, j);         // normal: odd
    if (walls && (i == 0 || i == nx)) return 0; // the wall face (psi = 0 there; sin(pi) is not 0 in floats)
    return Face(i, j, true);
  }
  double V(PetscInt i, PetscInt j) const { // bottom face of cell (i, j)
    if (walls && (j < 0 || j > ny)) return -V(i, j < 0 ? -j : 2 * ny - j);
    if (walls && (i < 0 || i >= nx)) return V(i < 0 ? -1 - i : 2 * nx - 1 - i, j);
    if (walls && (j == 0 || j == ny)) return 0;
    return Face(i, j, false);
  }
  PetscInt K(PetscInt i, PetscInt j) const { return j * nx + i; }
  // Test filter at (i, j); beyond the box (walls) the edge cell's value.
  double Hat(const std::vector<double> &a, PetscInt i, PetscInt j) const {
    const double w[3] = {0.25, 0.5, 0.25};
    double s = 0;
    for (int q = -1; q <= 1; ++q)
      for (int p = -1; p <= 1; ++p) {
        const PetscInt ii = PetscMin(PetscMax(i + p, 0), nx - 1), jj = PetscMin(PetscMax(j + q, 0), ny - 1);
        s += w[p + 1] * w[q + 1] * a[K(ii, jj)];
      }
    return s;
  }
  void Compute(double nu) {
    const PetscInt n = nx * ny;
    std::vector<double> uc(n), vc(n), s11(n), s22(n), s12(n), sm(n);
    s2.assign(n, 0.0);
    for (PetscInt j = 0; j < ny; ++j)
      for (PetscInt i = 0; i < nx; ++i) {
        const PetscInt k = K(i, j);
        uc[k] = 0.5 * (U(i, j) + U(i + 1, j));
        vc[k] = 0.5 * (V(i, j) + V(i, j + 1));
        s11[k] = (U(i + 1, j) - U(i, j)) / dx;
        s22[k] = (V(i, j + 1) - V(i, j)) / dy;
        // 2 S12 = du/dy + dv/dx at the corners (x_a, y_b), averaged over the cell's four corners.
        double g = 0;
        for (PetscInt b = j; b <= j + 1; ++b)
          for (PetscInt a = i; a <= i + 1; ++a)
            g += (U(a, b) - U(a, b - 1)) / dy + (V(a, b) - V(a - 1, b)) / dx;
        s12[k] = 0.5 * g / 4;
        s2[k] = 2 * (s11[k] * s11[k] + s22[k] * s22[k] + 2 * s12[k] * s12[k]);
        sm[k] = std::sqrt(s2[k]);
      }
    std::vector<double> uu(n), vv(n), uv(n), p11(n), p22(n), p12(n), mm(n, 0.0);
    for (PetscInt k = 0; k < n; ++k) {
      uu[k] = uc[k] * uc[k], vv[k] = vc[k] * vc[k], uv[k] = uc[k] * vc[k];
      p11[k] = sm[k] * s11[k], p22[k] = sm[k] * s22[k], p12[k] = sm[k] * s12[k];
    }
    const double delta2 = std::pow(std::cbrt(dx * dy * dx), 2), alpha2 = 4; // alpha = 2 (test/grid width)
    lm.assign(n, 0.0);
    const PetscInt e = walls ? 0 : 1; // without walls, the filter needs a cell's 8 neighbours
    for (PetscInt j = e; j < ny - e; ++j)
      for (PetscInt i = e; i < nx - e; ++i) {
        const double uh = Hat(uc, i, j), vh = Hat(vc, i, j);
        double L[2][2] = {{Hat(uu, i, j) - uh * uh, Hat(uv, i, j) - uh * vh},
                          {Hat(uv, i, j) - uh * vh, Hat(vv, i, j) - vh * vh}};
        const double h[2][2] = {{Hat(s11, i, j), Hat(s12, i, j)}, {Hat(s12, i, j), Hat(s22, i, j)}};
        const double hs = std::sqrt(2 * (h[0][0] * h[0][0] + h[1][1] * h[1][1] + 2 * h[0][1] * h[0][1]));
        const double hp[2][2] = {{Hat(p11, i, j), Hat(p12, i, j)}, {Hat(p12, i, j), Hat(p22, i, j)}};
        double M[2][2];
        for (int a = 0; a < 2; ++a)
          for (int b = 0; b < 2; ++b) M[a][b] = delta2 * (hp[a][b] - alpha2 * hs * h[a][b]);
        const double lt = 0.5 * (L[0][0] + L[1][1]), mt = 0.5 * (M[0][0] + M[1][1]);
        for (int a = 0; a < 2; ++a) L[a][a] -= lt, M[a][a] -= mt;
        double s = 0, q = 0;
        for (int a = 0; a < 2; ++a)
          for (int b = 0; b < 2; ++b) s += L[a][b] * M[a][b], q += M[a][b] * M[a][b];
        lm[K(i, j)] = s, mm[K(i, j)] = q;
      }
    nut.assign(n, 0.0), coef.assign(n, 0.0);
    for (PetscInt j = 2 * e; j < ny - 2 * e; ++j)
      for (PetscInt i = 2 * e; i < nx - 2 * e; ++i) {
        const double c = Hat(lm, i, j) / (2 * Hat(mm, i, j)); // Lilly (1992): C = <L M> / (2 <M M>)
        coef[K(i, j)] = c;
        nut[K(i, j)] = PetscMax(c * delta2 * sm[K(i, j)], -nu);
      }
  }
};

// One case: the model applied to the field of psi on the 2 x 1 box, 64 x 40 cells (dx = 1/32 != dy = 1/40),
// one fluid rho = 1, nu = 1e-7 (nu_t ~ 1e-4 >> nu, so (mu - mu0)/rho keeps ~12 digits of nu_t; the clip at
// -nu acts in backscatter cells, on both sides alike), compared over the cells at least m from the boundary.
PetscErrorCode Case(const char *name, double (*psi)(double, double), bool walls, PetscInt m) {
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  const PetscInt nx = 64, ny = 40;
  const double nu = 1e-7;
  Scene s;
  s.lx = 2, s.ly = 1;
  s.bc = {Bc::Slip, Bc::Slip, Bc::Slip, Bc::Slip};
  s.dense = {1, nu}, s.ambient = {1, nu};
  LesGrid g;
  PetscCall(g.Create(s, nx, ny));
  Vec U, V, Ul, Vl, RHOl, MUl, MU0l;
  PetscCall(DMCreateGlobalVector(g.da, &U));
  PetscCall(VecDuplicate(U, &V));
  PetscCall(DMCreateLocalVector(g.da, &Ul));
  for (Vec *w : {&Vl, &RHOl, &MUl, &MU0l}) PetscCall(VecDuplicate(Ul, w));
  Reference ref{nx, ny, g.dx, g.dy, psi, walls, {}, {}, {}, {}};
  {
    PetscScalar **u, **v;
    PetscCall(DMDAVecGetArray(g.da, U, &u));
    PetscCall(DMDAVecGetArray(g.da, V, &v));
    for (PetscInt j = g.ys; j < g.ys + g.ym; ++j)
      for (PetscInt i = g.xs; i < g.xs + g.xm; ++i) u[j][i] = ref.U(i, j), v[j][i] = ref.V(i, j);
    PetscCall(DMDAVecRestoreArray(g.da, V, &v));
    PetscCall(DMDAVecRestoreArray(g.da, U, &u));
  }
  PetscCall(VecSet(RHOl, 1.0));
  PetscCall(VecSet(MUl, s.dense.Mu()));
  PetscCall(VecCopy(MUl, MU0l));
  Sgs sgs;
  PetscCall(PetscOptionsSetValue(NULL, "-les_sgs_van_driest", "0"));
  PetscCall(sgs.SetFromOptions(SgsModel::Dynamic));
  PetscCall(PetscOptionsClearValue(NULL, "-les_sgs_van_driest"));
  PetscCall(sgs.SetUp(g, s));
  PetscCall(g.FillVelocityGhosts(U, V, Ul, Vl));
  PetscCall(sgs.Apply(g, Ul, Vl, RHOl, MUl));

  ref.Compute(nu);
  double nutmax = 0, lmmax = 0, coef_sum = 0;
  for (PetscInt j = m; j < ny - m; ++j)
    for (PetscInt i = m; i < nx - m; ++i)
      nutmax = PetscMax(nutmax, std::fabs(ref.nut[ref.K(i, j)])),
      lmmax = PetscMax(lmmax, std::fabs(ref.lm[ref.K(i, j)])), coef_sum += ref.coef[ref.K(i, j)];
  double worst = 0, eps = 0, eps_ref = 0, ratio_sum = 0;
  long n = 0, neg = 0, pos = 0;
  {
    const PetscScalar **mu, **mu0;
    PetscCall(DMDAVecGetArrayRead(g.da, MUl, &mu));
    PetscCall(DMDAVecGetArrayRead(g.da, MU0l, &mu0));
    for (PetscInt j = g.ys; j < g.ys + g.ym; ++j)
      for (PetscInt i = g.xs; i < g.xs + g.xm; ++i) {
        if (i < m || i >= nx - m || j < m || j >= ny - m) continue;
        const PetscInt k = ref.K(i, j);
        const double nut = mu[j][i] - mu0[j][i], e = ref.nut[k]; // rho = 1
        worst = PetscMax(worst, std::fabs(nut - e) / (std::fabs(e) + 1e-6 * nutmax));
        if (std::fabs(e) > 0.1 * nutmax) ratio_sum += nut / e;
        eps += nut * ref.s2[k], eps_ref += e * ref.s2[k];
        ++n, neg += e<0, pos += std::fabs(e)> 0.1 * nutmax;
      }
    PetscCall(DMDAVecRestoreArrayRead(g.da, MU0l, &mu0));
    PetscCall(DMDAVecRestoreArrayRead(g.da, MUl, &mu));
  }
  worst = dctest::GMax(worst), eps = dctest::GSum(eps), eps_ref = dctest::GSum(eps_ref),
  ratio_sum = dctest::GSum(ratio_sum);
  n = (long)dctest::GSum(n), neg = (long)dctest::GSum(neg), pos = (long)dctest::GSum(pos);
  // The relative bar 1e-10 (tolerance 1e-10 (|nu_t| + 1e-6 max|nu_t|)): both codes evaluate the same
  // expressions in a different order; the measured difference is round-off.
  CHECK(n == (nx - 2 * m) * (ny - 2 * m));
  CHECK(lmmax > 0 && nutmax > 100 * nu); // a non-trivial field: Germano's identity is not vacuous
  CHECK(neg > 0 && neg < n);             // both signs of C among the compared cells
  CHECK_NEAR(worst, 0.0, 1e-10);
  CHECK_NEAR(eps / eps_ref, 1.0, 1e-10);
  CHECK(eps_ref > 0);
  if (!rank) {
    std::printf("%s: dynamic coefficient vs independent Germano-Lilly: %ld cells, max rel diff of nu_t %.3e "
                "(max |nu_t| %.4e m^2/s, %ld cells with C < 0); mean nu_t/nu_t,ref over %ld cells %.12f\n",
                name, n, worst, nutmax, neg, pos, ratio_sum / pos);
    std::printf("%s: SGS dissipation sum nu_t |S|^2: model %.10e, reference %.10e, ratio %.12f\n", name, eps,
                eps_ref, eps / eps_ref);
  }
  if (m == 0) {
    // Every cell compared: the diagnostics' sgs_coef_mean, CoefMean() = the mean of C over the cells
    // (unclipped, Van Driest off), too.
    const double cm = coef_sum / ((double)nx * ny);
    CHECK_NEAR(sgs.CoefMean() / cm, 1.0, 1e-10);
    if (!rank)
      std::printf("%s: CoefMean %.12e, reference %.12e, ratio %.12f\n", name, sgs.CoefMean(), cm,
                  sgs.CoefMean() / cm);
  }
  PetscCall(sgs.Destroy());
  for (Vec *w : {&U, &V, &Ul, &Vl, &RHOl, &MUl, &MU0l}) PetscCall(VecDestroy(w));
  PetscCall(g.Destroy());
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace

int main(int argc, char **argv) {
  PetscCall(PetscInitialize(&argc, &argv, NULL, NULL));
  // Case 1: no stencil of the chain (strain 1 face, two filters) reaches a boundary ghost from 4 cells in.
  PetscCall(Case("interior", PsiInterior, false, 4));
  // Case 2: every cell, the slip walls' ghosts included.
  PetscCall(Case("whole box", PsiBox, true, 0));
  int code = dctest::Finish();
  PetscCall(PetscFinalize());
  return code;
}
