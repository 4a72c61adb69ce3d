// Effect viscosity, ISPH (paper eq. 2, Cleary 1997 / Morris, Fox & Zhu 1997):
//
//   (div tau / rho)_a = sum_b m_b (mu_a + mu_b) u_ab / (rho_a rho_b (r_ab^2 + eta^2)) x_ab . grad_a W_ab,
//
// eta^2 = 0.01 h^2. Wall particles of a no-slip wall carry the fluid particle's velocity mirrored through the
// wall line (Morris et al. 1997, eq. 31): u_ab = beta u_a with beta = min(beta_max, 1 + d_b / d_a), d the
// distances to the wall line, so the no-slip condition holds on the line itself, not on the first wall layer.
// Morris et al. cap beta at 1.5, which already binds for the first fluid row against the first wall layer
// (1 + 1): the wall then sits 0.17 dx behind its line, and a Poiseuille flow at L / dx = 20 ran 4 % too fast.
// The default cap 6 binds nowhere on the lattice of three layers (0.06 % there); the floor d_a >= 0.1 dx
// keeps a particle that nears the wall from an unbounded factor. A slip wall exerts no shear (its particles
// are left out of this sum). Stable for dt <= 0.125 h^2 / nu (the dt rule).
//
// -sph_wall_function loglaw: the wall's shear from the smooth-wall log law instead of the resolved no-slip
// profile, for spacings too coarse for the viscous sublayer (a dam-break surge at dx = 2 mm has its first
// particle at y+ ~ 100). The mirror above makes a wall pair's stress that of a linear profile from the wall
// line to the particle, mu U / y (U the tangential speed, y the wall distance); the tangential part of the
// wall pairs instead takes the viscosity nu_w = u_tau^2 y / U, with u_tau from U / u_tau = ln(E y u_tau /
// nu) / kappa (kappa = 0.41, E = 9.8; Launder & Spalding 1974), so that stress is the log law's rho u_tau^2.
// It is nu (y+ kappa / ln(E y+)), the wall viscosity of OpenFOAM's nutUWallFunction, and nu itself in the
// viscous sublayer (y+ <= 11.53, where u+ = y+ and the log law meet). It replaces the particle's mu in the
// tangential part, the SGS model's nu_t included: the law is the wall's whole shear, as nutUWallFunction
// replaces nu_t on a wall face (the model's nu_t there, from the mirror's gradient U / y, is ~60 nu in a
// dam-break surge at dx = 2 mm, ten times the law's). The wall-normal part keeps the mirror and mu.
#include "common/log.hpp"
#include "common/options.hpp"
#include "sph/effects.hpp"
#include <algorithm>
#include <cmath>
#include <tuple>

namespace dcflow::sph {

namespace {
// Distance from (x, y) to the wall line of a side, positive on the fluid side.
double WallDistance(const Scene &s, int side, double x, double y) {
  switch (side) {
  case Left:
    return x;
  case Right:
    return s.lx - x;
  case Bottom:
    return y;
  default:
    return s.ly - y;
  }
}

// The log law's wall viscosity u_tau^2 y / U for the tangential speed U at the wall distance y (nu in the
// viscous sublayer): Newton on g(u) = u ln(E y u / nu) - kappa U from the sublayer's u_tau = sqrt(nu U / y),
// which lies left of the root (g convex and increasing there), so the iterates converge from the right.
double LogLawViscosity(double U, double y, double nu) {
  constexpr double kappa = 0.41, E = 9.8, yplus_lam = 11.53;
  if (!(nu > 0) || U * y <= yplus_lam * yplus_lam * nu) return nu; // y+^2 = U y / nu in the sublayer
  double ut = std::sqrt(nu * U / y);
  for (int it = 0; it < 50; ++it) {
    const double l = std::log(E * y * ut / nu), step = (ut * l - kappa * U) / (l + 1);
    ut -= step;
    if (std::fabs(step) <= 1e-13 * ut) break;
  }
  return ut * ut * y / U;
}

// Fluid particle a's distance from the wall line of side, floored at 0.1 dx (the mirror's factor and the log
// law's y both take it).
inline double FluidWallDistance(const Context &c, int side, PetscInt a) {
  return std::max(WallDistance(*c.scene, side, c.P->x[a], c.P->y[a]), 0.1 * c.dx);
}

// u_a - u_b for a wall neighbour b of fluid particle a: a no-slip wall particle carries Morris et al.'s
// mirror u_b = (1 - beta) u_a, so u_a - u_b = beta u_a. False for a slip wall (no shear).
inline bool WallRelativeVelocity(const Context &c, PetscInt a, PetscInt b, const std::vector<double> &u,
                                 const std::vector<double> &v, double *uab, double *vab) {
  const Particles &P = *c.P;
  const int side = (int)P.kind[b] - 1;
  if (!c.noslip[side]) return false;
  const double da = FluidWallDistance(c, side, a), db = -WallDistance(*c.scene, side, P.x[b], P.y[b]);
  const double beta = std::min(c.beta_max, 1.0 + std::max(db, 0.0) / da);
  *uab = beta * u[a], *vab = beta * v[a];
  return true;
}

// The sum of eq. 2 for the owned fluid particles into ax, ay; with Sgs, each particle's mu plus rho0 nu_t (a
// template, so the laminar path has no per-pair test).
template <bool Sgs>
void ViscousAcceleration(const Context &c, const std::vector<double> &us, const std::vector<double> &vs,
                         const double *nut, const SupportPairs *sp, std::vector<double> &ax,
                         std::vector<double> &ay, double *nu_wall_max) {
  const Particles &P = *c.P;
  const NeighbourList &nl = *c.nl;
  const double support = c.kernel->Support();
  auto mu = [&](PetscInt q) { return Sgs ? c.mu[q] + c.rho0[q] * nut[q] : c.mu[q]; };
  double nuw_max = 0;
  for (PetscInt a = 0; a < P.n_own; ++a) {
    if (P.kind[a] != FluidParticle) continue;
    const double mua = mu(a);
    double sx = 0, sy = 0;
    // -sph_wall_function loglaw: the wall pairs' tangential viscosity over mua, per side (-1: not yet known).
    double tscale[4] = {-1, -1, -1, -1};
    const int k0 = sp ? sp->off[a] : nl.offset[a], k1 = sp ? sp->off[a + 1] : nl.offset[a + 1];
    for (int k = k0; k < k1; ++k) {
      const int b = sp ? sp->b[k] : nl.index[k];
      const double xab = P.x[a] - P.x[b], yab = P.y[a] - P.y[b];
      double gx, gy, r2;
      if (sp)
        gx = sp->gx[k], gy = sp->gy[k], r2 = sp->r2[k];
      else {
        r2 = xab * xab + yab * yab;
        if (r2 >= support * support) continue;
        c.kernel->Grad(xab, yab, &gx, &gy);
      }
      double uab, vab, mub;
      if (P.kind[b] == FluidParticle)
        uab = us[a] - us[b], vab = vs[a] - vs[b], mub = mu(b);
      else if (WallRelativeVelocity(c, a, b, us, vs, &uab, &vab)) {
        mub = mua; // a wall particle carries a's viscosity
        if (c.wall_function) {
          const int side = (int)P.kind[b] - 1;
          const bool horizontal = side == Bottom || side == Top; // the wall's tangent is x
          if (tscale[side] < 0) {
            const double nuw = LogLawViscosity(std::fabs(horizontal ? us[a] : vs[a]),
                                               FluidWallDistance(c, side, a), c.mu[a] / c.rho0[a]);
            tscale[side] = mua > 0 ? c.rho0[a] * nuw / mua : 0.0; // mua = 0: the pair exerts nothing
            nuw_max = std::max(nuw_max, nuw);
          }
          (horizontal ? uab : vab) *= tscale[side];
        }
      } else
        continue;
      const double f =
          c.mass[b] * (mua + mub) / (c.rho0[a] * c.rho0[b] * (r2 + c.eta2)) * (xab * gx + yab * gy);
      sx += f * uab, sy += f * vab;
    }
    ax[a] = sx, ay[a] = sy;
  }
  if (nu_wall_max) *nu_wall_max = nuw_max;
}
} // namespace

void BuildSupportPairs(const Context &c, SupportPairs *sp) {
  const Particles &P = *c.P;
  const NeighbourList &nl = *c.nl;
  const double support = c.kernel->Support();
  sp->off.assign(P.n_own + 1, 0);
  sp->b.clear(), sp->gx.clear(), sp->gy.clear(), sp->r2.clear();
  for (PetscInt a = 0; a < P.n_own; ++a) {
    if (P.kind[a] == FluidParticle)
      for (int k = nl.offset[a]; k < nl.offset[a + 1]; ++k) {
        const int b = nl.index[k];
        const double xab = P.x[a] - P.x[b], yab = P.y[a] - P.y[b], r2 = xab * xab + yab * yab;
        if (r2 >= support * support) continue;
        double gx, gy;
        c.kernel->Grad(xab, yab, &gx, &gy);
        sp->b.push_back(b), sp->gx.push_back(gx), sp->gy.push_back(gy), sp->r2.push_back(r2);
      }
    sp->off[a + 1] = (int)sp->b.size();
  }
}

PetscErrorCode ViscosityPredict(const Context &c, double dt, std::vector<double> &us, std::vector<double> &vs,
                                const std::vector<double> *nut, const SupportPairs *sp, double *nu_wall_max) {
  PetscLogEvent ev;
  PetscFunctionBeginUser;
  PetscCall(LogEvent("Viscosity", &ev));
  PetscCall(PetscLogEventBegin(ev, 0, 0, 0, 0));
  const PetscInt n = c.P->n_own;
  std::vector<double> ax(n, 0), ay(n, 0);
  if (nut)
    ViscousAcceleration<true>(c, us, vs, nut->data(), sp, ax, ay, nu_wall_max);
  else
    ViscousAcceleration<false>(c, us, vs, nullptr, sp, ax, ay, nu_wall_max);
  for (PetscInt a = 0; a < n; ++a) us[a] += dt * ax[a], vs[a] += dt * ay[a];
  PetscCall(PetscLogEventEnd(ev, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

// -sph_sgs smagorinsky: the sub-particle-scale eddy viscosity (Gotoh, Shibahara & Sakai 2001), nu_t = (cs
// dx)^2 |S|, |S| = sqrt(2 S:S), S from the SPH velocity gradient sum_b V_b (u_b - u_a) (x) grad_a W_ab;
// no-slip wall neighbours carry Morris's mirrored velocity. Owned fluid particles only. No near-wall damping:
// the first particle row of a dam-break surge at dx = 2 mm (U ~ 1-2 m/s, y = 1 mm) sits at y+ ~ 60-120 by the
// log law, where Van Driest's (1 - exp(-y+ / 26))^2 would be 0.81-0.98, and 1 from the second row on; under
// -sph_wall_function loglaw the wall pairs' shear is the law's, not nu_t's. At finer spacings (the first row
// at y+ ~ 30) the model over-predicts nu_t there by up to 2x.
PetscErrorCode SpsEddyViscosity(const Context &c, double cs, const std::vector<double> &u,
                                const std::vector<double> &v, std::vector<double> &nut,
                                const SupportPairs *sp) {
  PetscFunctionBeginUser;
  const Particles &P = *c.P;
  const NeighbourList &nl = *c.nl;
  const double support = c.kernel->Support(), l2 = (cs * c.dx) * (cs * c.dx);
  for (PetscInt a = 0; a < P.n_own; ++a) {
    nut[a] = 0;
    if (P.kind[a] != FluidParticle) continue;
    double gxx = 0, gxy = 0, gyx = 0, gyy = 0; // g_ij = d u_i / d x_j
    const int k0 = sp ? sp->off[a] : nl.offset[a], k1 = sp ? sp->off[a + 1] : nl.offset[a + 1];
    for (int k = k0; k < k1; ++k) {
      const int b = sp ? sp->b[k] : nl.index[k];
      double wx, wy;
      if (sp)
        wx = sp->gx[k], wy = sp->gy[k];
      else {
        const double xab = P.x[a] - P.x[b], yab = P.y[a] - P.y[b], r2 = xab * xab + yab * yab;
        if (r2 >= support * support) continue;
        c.kernel->Grad(xab, yab, &wx, &wy);
      }
      double du, dv; // u_b - u_a
      if (P.kind[b] == FluidParticle)
        du = u[b] - u[a], dv = v[b] - v[a];
      else if (WallRelativeVelocity(c, a, b, u, v, &du, &dv))
        du = -du, dv = -dv;
      else
        continue;
      gxx += c.V * du * wx, gxy += c.V * du * wy, gyx += c.V * dv * wx, gyy += c.V * dv * wy;
    }
    const double sxy = 0.5 * (gxy + gyx);
    nut[a] = l2 * std::sqrt(2 * (gxx * gxx + gyy * gyy + 2 * sxy * sxy));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

namespace {
const char *const sgs_names[] = {"none", "smagorinsky"};
const char *const wallfn_names[] = {"none", "loglaw"};

class Viscosity : public SphEffect {
public:
  const char *Name() const override { return "viscosity"; }
  PetscErrorCode SetFromOptions() override {
    PetscFunctionBeginUser;
    PetscCall(OptionCheckReal("-sph_wall_beta_max"));
    PetscOptionsBegin(PETSC_COMM_WORLD, NULL, "ISPH effect viscosity (eqs. 2-3)", "SPH");
    PetscCall(
        PetscOptionsEList("-sph_sgs",
                          "Sub-particle-scale turbulence: none (the paper's laminar viscosity), smagorinsky "
                          "(eddy viscosity (Cs dx)^2 |S| from the SPH velocity gradient, added to the "
                          "Morris term; Gotoh, Shibahara & Sakai 2001)",
                          "", sgs_names, 2, sgs_names[sgs_], &sgs_, NULL));
    PetscBool help = PETSC_FALSE;
    PetscCall(PetscOptionsHasHelp(NULL, &help));
    if (sgs_ == 1 || help) // read (and so used) only with the model; -help lists it
      PetscCall(PetscOptionsReal(
          "-sph_sgs_cs", "Smagorinsky constant of -sph_sgs smagorinsky (Dalrymple & Rogers 2006: 0.12)", "",
          cs_, &cs_, NULL));
    PetscCall(
        PetscOptionsEList("-sph_wall_function",
                          "Shear of a no-slip wall: none (the viscous term's no-slip mirror, the paper's), "
                          "loglaw (the smooth-wall log law u / u_tau = ln(E y+) / kappa, kappa 0.41, E 9.8, "
                          "at each particle's wall distance, for spacings too coarse for the viscous "
                          "sublayer; Launder & Spalding 1974)",
                          "", wallfn_names, 2, wallfn_names[wallfn_], &wallfn_, NULL));
    PetscCall(PetscOptionsReal(
        "-sph_wall_beta_max",
        "No-slip walls: the cap of the wall velocity factor beta = 1 + d_b / d_a (6: none on "
        "the lattice of three layers; Morris et al. 1997's 1.5 lets the first fluid row "
        "slip, a Poiseuille flow 4 % too fast)",
        "", beta_max_, &beta_max_, NULL));
    PetscOptionsEnd();
    if (sgs_ == 1) PetscCall(OptionRequirePositive("-sph_sgs_cs", cs_));
    DcCheckInput(beta_max_ >= 1, "option -sph_wall_beta_max: %.6g must be >= 1", beta_max_);
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscErrorCode SetUp(SphState &s) override {
    PetscFunctionBeginUser;
    const Scene &sc = *s.scene;
    DcCheckInput(wallfn_ == 0 || std::count(sc.bc.begin(), sc.bc.begin() + sc.Sides(), Bc::Wall) > 0,
                 "option -sph_wall_function %s: the scene has no no-slip wall (-bc_* wall)",
                 wallfn_names[wallfn_]);
    s.ctx.wall_function = wallfn_ == 1;
    s.ctx.beta_max = beta_max_;
    if (sgs_ == 1) PetscCall(LogEvent("SGSModel", &ev_sgs_));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscErrorCode Predict(SphState &s, double dt, std::vector<double> &us, std::vector<double> &vs) override {
    PetscFunctionBeginUser;
    Particles &P = s.P;
    double nuw = 0;
    PetscCall(P.Refresh(us, vs));
    if (sgs_ == 1) { // the eddy viscosity from the velocities at step n, added to mu for this step
      PetscCall(PetscLogEventBegin(ev_sgs_, 0, 0, 0, 0));
      nut_.assign(P.n_all, 0.0);
      BuildSupportPairs(s.ctx, &sp_);
      PetscCall(SpsEddyViscosity(s.ctx, cs_, P.u, P.v, nut_, &sp_));
      PetscCall(P.Refresh(nut_));
      double loc = 0;
      for (PetscInt a = 0; a < P.n_own; ++a) loc = std::max(loc, nut_[a]);
      PetscCallMPI(MPI_Allreduce(&loc, &nut_max_, 1, MPI_DOUBLE, MPI_MAX, P.comm));
      PetscCall(PetscLogEventEnd(ev_sgs_, 0, 0, 0, 0));
      PetscCall(ViscosityPredict(s.ctx, dt, us, vs, &nut_, &sp_, wallfn_ ? &nuw : nullptr));
    } else
      PetscCall(ViscosityPredict(s.ctx, dt, us, vs, nullptr, nullptr, wallfn_ ? &nuw : nullptr));
    if (wallfn_) PetscCallMPI(MPI_Allreduce(&nuw, &nu_wall_max_, 1, MPI_DOUBLE, MPI_MAX, P.comm));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscErrorCode StableDt(SphState &s, DtLimit *lim) override {
    const Scene &sc = *s.scene;
    const double nu =
        std::max(std::max(sc.dense.nu, sc.Void() ? 0.0 : sc.ambient.nu) + nut_max_, nu_wall_max_);
    if (nu > 0) lim->Min(0.125 * s.h * s.h / nu, "viscous");
    return PETSC_SUCCESS;
  }
  // The last step's eddy and wall viscosities, which bound the next step (viscous): without them a restarted
  // run's first step could take a larger dt than the unbroken run's.
  PetscErrorCode Checkpoint(PetscViewer h5) const override {
    PetscFunctionBeginUser;
    PetscCall(PetscViewerHDF5WriteAttribute(h5, "/", "sph_nut_max", PETSC_REAL, &nut_max_));
    PetscCall(PetscViewerHDF5WriteAttribute(h5, "/", "sph_wall_nu_max", PETSC_REAL, &nu_wall_max_));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscErrorCode Restart(PetscViewer h5) override {
    PetscFunctionBeginUser;
    // Each only when this run computes it too (else a stale value would bound every step).
    for (auto [name, val, on] : {std::tuple{"sph_nut_max", &nut_max_, sgs_ == 1},
                                 std::tuple{"sph_wall_nu_max", &nu_wall_max_, wallfn_ == 1}}) {
      PetscBool has;
      PetscCall(PetscViewerHDF5HasAttribute(h5, "/", name, &has));
      if (has && on) PetscCall(PetscViewerHDF5ReadAttribute(h5, "/", name, PETSC_REAL, NULL, val));
    }
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  void Describe(Json *j) const override {
    j->Str("sph_sgs", sgs_names[sgs_]);
    if (sgs_ == 1) j->Num("sph_sgs_cs", cs_).Num("sph_sgs_nut_max", nut_max_);
    j->Str("sph_wall_function", wallfn_names[wallfn_]);
    if (wallfn_) j->Num("sph_wall_nu_max", nu_wall_max_);
  }
  void Define(Definition *d) const override {
    d->Add("-sph_sgs", sgs_names[sgs_]);
    d->Add("-sph_wall_function", wallfn_names[wallfn_]);
  }

private:
  PetscInt sgs_ = 0, wallfn_ = 0;
  double cs_ = 0.12, beta_max_ = 6;
  // -sph_sgs smagorinsky: the eddy viscosity of the last step (owned and ghosts), its largest value (the
  // viscous dt bound) and the support's pairs at x^n, shared by the SGS and viscous sums.
  std::vector<double> nut_;
  double nut_max_ = 0;
  SupportPairs sp_;
  double nu_wall_max_ = 0; // -sph_wall_function loglaw: its largest wall viscosity at the last step
  PetscLogEvent ev_sgs_ = 0;
};
} // namespace

std::unique_ptr<SphEffect> ViscosityCreate() {
  return std::make_unique<Viscosity>();
}

} // namespace dcflow::sph
