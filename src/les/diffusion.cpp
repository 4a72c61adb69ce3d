#include "les/effects.hpp"
#include "common/log.hpp"
#include "les/scalar.hpp"

namespace dcflow {
namespace {

// diffusion: miscible fluids, the dense fraction a bounded scalar with diffusivity kappa (scalar.hpp).
class Diffusion : public PhaseField {
public:
  const char *Name() const override { return "diffusion"; }
  PetscErrorCode SetUp(LesState &s) override {
    PetscFunctionBeginUser;
    PetscCall(LogEvent("Diffusion", &ev_));
    PetscCall(PhaseField::SetUp(s));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscErrorCode StableDt(LesState &s, DtLimit *lim) override {
    const double k = s.scene->kappa;
    const double z = s.g.dim == 3 ? 1 / (s.g.dz * s.g.dz) : 0;
    if (k > 0) lim->Min(0.25 / (k * (1 / (s.g.dx * s.g.dx) + 1 / (s.g.dy * s.g.dy) + z)), "diffusion");
    return PETSC_SUCCESS;
  }
  PetscErrorCode Transport(LesState &s, PetscReal dt) override {
    PetscFunctionBeginUser;
    PetscCall(PetscLogEventBegin(ev_, 0, 0, 0, 0));
    PetscCall(VecCopy(F, Fnew));
    if (s.g.dim == 3) {
      const Vec Xl[3] = {s.Ul, s.Vl, s.Wl};
      PetscCall(ScalarAdvectDiffuse3(s.g, Fnew, Fl, W, Xl, s.scene->kappa, dt, s.parity));
    } else
      PetscCall(ScalarAdvectDiffuse(s.g, Fnew, Fl, W, s.Ul, s.Vl, s.scene->kappa, dt, s.parity));
    PetscCall(PetscLogEventEnd(ev_, 0, 0, 0, 0));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
};

} // namespace

std::unique_ptr<PhaseField> DiffusionCreate() {
  return std::make_unique<Diffusion>();
}

} // namespace dcflow
