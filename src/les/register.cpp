// The VOF-LES effects, constructed only when the scene lists them (docs/design.md: one explicit
// register_all).
#include "les/effects.hpp"

namespace dcflow {
PetscErrorCode LesRegisterAll(const Scene &scene, std::vector<std::unique_ptr<LesEffect>> *effects,
                              PhaseField **phase) {
  PetscFunctionBeginUser;
  *phase = nullptr;
  std::unique_ptr<PhaseField> pf;
  if (scene.effects.Has("interface")) pf = InterfaceCreate();
  if (scene.effects.Has("diffusion")) pf = DiffusionCreate();
  if (pf) {
    *phase = pf.get();
    effects->push_back(std::move(pf));
  }
  if (scene.effects.Has("viscosity")) effects->push_back(ViscosityCreate());
  if (scene.effects.Has("gravity")) effects->push_back(GravityCreate());
  if (scene.effects.Has("surface_tension")) effects->push_back(SurfaceTensionCreate(*phase));
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace dcflow
