// Effect gravity, ISPH (paper eq. 1): u~ = u + g dt on every fluid particle.
//
// With a light ambient fluid the pressure is split as p = p' + rho_ref g (y_top - y), rho_ref the ambient
// density, and the PPE solves for p'. The body force on particle a is then -g (1 - rho_ref / rho0_a): the
// buoyancy g (rho_a - rho_ref) / rho_a, which for the saltwater ratio 1012 / 998 is 1.4 % of g, instead of
// the difference of two nearly equal terms (g and the gradient of the full hydrostatic pressure). This is
// what lets dcflow run the real density ratio the paper had to enlarge (-sph_buoyancy full keeps the paper's
// form). A body force along x (-gravity_x) acts in full: the hydrostatic split is the y part's only.
//
// -sph_buoyancy stratified (the default with an ambient fluid) takes out the hydrostatic pressure of the
// initial stratification instead, rho_ref then a function of height, the initial horizontal mean density (the
// perturbation-pressure form of ocean and atmosphere models): a particle feels g (rho_a - rho_ref(y_a)) /
// rho_a, zero for every particle of a layered fluid at rest, and the restoring buoyancy of a displaced one. A
// layered rest is then a discrete equilibrium; with the ambient as the reference (reduced), eq. 8's gradient
// of the piecewise linear p' is not exactly the layers' buoyancy at the interface and the walls, and a
// two-layer rest at dx = 1 cm reached 0.06-0.11 m/s.
#include "common/log.hpp"
#include "common/options.hpp"
#include "sph/effects.hpp"
#include <algorithm>
#include <cmath>

namespace dcflow::sph {

double GravityAcceleration(const Context &c, PetscInt a) {
  return -c.scene->gravity * (1.0 - c.RhoRef(c.P->y[a]) / c.rho0[a]);
}

PetscErrorCode GravityPredict(const Context &c, double dt, std::vector<double> &us, std::vector<double> &vs) {
  PetscLogEvent ev;
  PetscFunctionBeginUser;
  PetscCall(LogEvent("Gravity", &ev));
  PetscCall(PetscLogEventBegin(ev, 0, 0, 0, 0));
  const Particles &P = *c.P;
  const bool gy = c.scene->gravity != 0;
  for (PetscInt a = 0; a < P.n_own; ++a)
    if (P.kind[a] == FluidParticle) {
      if (gy) vs[a] += dt * GravityAcceleration(c, a);
      us[a] += dt * c.gx;
    }
  PetscCall(PetscLogEventEnd(ev, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

namespace {
const char *const buoyancy_names[] = {"reduced", "full", "stratified"};

class Gravity : public SphGravity {
public:
  const char *Name() const override { return "gravity"; }
  PetscErrorCode SetFromOptions() override {
    PetscFunctionBeginUser;
    PetscOptionsBegin(PETSC_COMM_WORLD, NULL, "ISPH effect gravity (eq. 1)", "SPH");
    PetscCall(PetscOptionsEList(
        "-sph_buoyancy",
        "Gravity: stratified (the initial horizontal-mean stratification's hydrostatic pressure removed from "
        "the PPE, so a layered rest is exact; the default with an ambient fluid), reduced (the ambient's "
        "hydrostatic pressure removed), full (the paper's: g on every particle; the default without an "
        "ambient, where the three agree; the only one that holds from a density ratio of 100 on, with "
        "-sph_shift 0: methods/sph_large_ratio.opts)",
        "", buoyancy_names, 3, buoyancy_names[buoyancy_], &buoyancy_, &set_));
    PetscOptionsEnd();
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscErrorCode SetUp(SphState &s) override {
    PetscFunctionBeginUser;
    const Scene &sc = *s.scene;
    Context &c = s.ctx;
    // Without an ambient fluid nothing is removed: the default is then full (reduced would be the same).
    if (sc.Void() && !set_) buoyancy_ = Full;
    full = buoyancy_ == Full, buoyancy = buoyancy_names[buoyancy_];
    c.rho_ref = buoyancy_ == Reduced && !sc.Void() ? sc.ambient.rho : 0.0;
    if (buoyancy_ == Stratified) {
      DcCheckInput(!sc.Void(), "option -sph_buoyancy stratified: needs an ambient fluid (-ambient_rho > 0)");
      // The initial horizontal-mean density in bins of a quarter spacing, sampled on 8 points per spacing (a
      // single fluid has no dense region: the ambient's density throughout).
      const PetscInt nb = 4 * s.ny, nsx = 8 * s.nx;
      c.bg_dy = sc.ly / nb;
      c.rho_bg.assign(nb, 0.0);
      for (PetscInt k = 0; k < nb; ++k) {
        double f = 0;
        for (PetscInt i = 0; i < nsx; ++i)
          f += sc.InDense((i + 0.5) * sc.lx / nsx, (k + 0.5) * c.bg_dy) ? 1.0 : 0.0;
        f /= nsx;
        c.rho_bg[k] = f * sc.dense.rho + (1 - f) * sc.ambient.rho;
      }
    }
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscErrorCode Predict(SphState &s, double dt, std::vector<double> &us, std::vector<double> &vs) override {
    PetscFunctionBeginUser;
    if (s.gravity || s.ctx.gx != 0) PetscCall(GravityPredict(s.ctx, dt, us, vs));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  // The body force must not carry a particle across a quarter of h within a step from rest.
  PetscErrorCode StableDt(SphState &s, DtLimit *lim) override {
    PetscFunctionBeginUser;
    double loc = 0;
    for (PetscInt a = 0; a < s.P.n_own; ++a)
      if (s.Fluid(a))
        loc = std::max(loc, std::hypot(s.gravity ? GravityAcceleration(s.ctx, a) : 0.0, s.ctx.gx));
    PetscCallMPI(MPI_Allreduce(&loc, &body_max, 1, MPI_DOUBLE, MPI_MAX, s.P.comm));
    if (body_max > 0) lim->Min(0.25 * std::sqrt(s.h / body_max), "gravity");
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  void Describe(Json *j) const override { j->Str("sph_buoyancy", buoyancy_names[buoyancy_]); }
  void Define(Definition *d) const override { d->Add("-sph_buoyancy", buoyancy_names[buoyancy_]); }

private:
  enum Buoyancy : PetscInt { Reduced = 0, Full = 1, Stratified = 2 };
  PetscInt buoyancy_ = Stratified;
  PetscBool set_ = PETSC_FALSE;
};
} // namespace

std::unique_ptr<SphGravity> GravityCreate() {
  return std::make_unique<Gravity>();
}

} // namespace dcflow::sph
