#include "les/effects.hpp"
#include "common/log.hpp"
#include "les/momentum.hpp"
#include "les/viscous_implicit.hpp"

namespace dcflow {
namespace {

// viscosity: div(2 mu D(u)) / rho with the two fluids' molecular viscosities (momentum.hpp), the shear stress
// with the corner viscosity of -les_viscosity_mean (CornerViscosity). Explicit by
// default, with the limit dt <= 1 / (4 nu_max (1/dx^2 + 1/dy^2)) (half the forward-Euler bound, for the BDF2
// extrapolation); with -les_viscous implicit the part div(mu grad u) is solved by the mom_ KSP
// (viscous_implicit.hpp) and only the transposed part stays explicit, with no viscous limit. In 3D the
// limit has the 1/dz^2 term too (and the viscosity is explicit).
class Viscosity : public LesEffect {
public:
  const char *Name() const override { return "viscosity"; }
  PetscErrorCode SetUp(LesState &s) override {
    PetscFunctionBeginUser;
    PetscCall(LogEvent("Viscosity", &ev_));
    nu_max_ = PetscMax(s.scene->dense.nu, s.scene->ambient.nu);
    implicit_ = s.viscous_implicit;
    harmonic_ = s.viscosity_harmonic;
    if (implicit_) PetscCall(solver_.SetUp(s.g, harmonic_));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscErrorCode Destroy() override { return implicit_ ? solver_.Destroy() : PETSC_SUCCESS; }
  PetscErrorCode Implicit(LesState &s, PetscReal k, const Faces &X, PetscInt *its, bool *ok,
                          std::string *what) override {
    PetscFunctionBeginUser;
    if (implicit_) PetscCall(solver_.Solve(s.g, s.MUl, s.RHOl, k, X[0], X[1], X[2], its, ok, what));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscErrorCode StableDt(LesState &s, DtLimit *lim) override {
    if (nu_max_ > 0 && !implicit_) {
      double ih2 = 1 / (s.g.dx * s.g.dx) + 1 / (s.g.dy * s.g.dy);
      if (s.g.dim == 3) ih2 += 1 / (s.g.dz * s.g.dz);
      lim->Min(0.25 / (nu_max_ * ih2), "viscous");
    }
    return PETSC_SUCCESS;
  }
  PetscErrorCode Explicit(LesState &s, const Faces &N) override {
    PetscFunctionBeginUser;
    PetscCall(PetscLogEventBegin(ev_, 0, 0, 0, 0));
    if (s.g.dim == 3) {
      const Vec X[3] = {s.Ul, s.Vl, s.Wl};
      PetscCall(ViscousTerm3(s.g, X, s.MUl, s.RHOl, N.data(), harmonic_, implicit_));
    } else
      PetscCall(ViscousTerm(s.g, s.Ul, s.Vl, s.MUl, s.RHOl, N[0], N[1], harmonic_, implicit_));
    PetscCall(PetscLogEventEnd(ev_, 0, 0, 0, 0));
    PetscFunctionReturn(PETSC_SUCCESS);
  }

private:
  PetscLogEvent ev_ = 0;
  PetscReal nu_max_ = 0;
  bool implicit_ = false, harmonic_ = true;
  ImplicitViscous solver_;
};

} // namespace

std::unique_ptr<LesEffect> ViscosityCreate() {
  return std::make_unique<Viscosity>();
}

} // namespace dcflow
