// The ISPH effects, constructed only when the scene lists them (docs/design.md: one explicit register_all).
// Effect interface has no room of its own: the phases are the particles'.
#include "common/options.hpp"
#include "sph/effects.hpp"

namespace dcflow::sph {

namespace {
// The options each effect reads: given for an effect the scene does not list, they are refused by name.
struct EffectOptions {
  const char *effect;
  std::vector<const char *> options;
};
const EffectOptions effect_options[] = {
    {"gravity", {"-sph_buoyancy"}},
    {"viscosity", {"-sph_sgs", "-sph_sgs_cs", "-sph_wall_function", "-sph_wall_beta_max"}},
};
} // namespace

PetscErrorCode SphRegisterAll(const Scene &scene, std::vector<std::unique_ptr<SphEffect>> *effects,
                              SphGravity **gravity) {
  PetscFunctionBeginUser;
  for (const auto &e : effect_options) {
    if (scene.effects.Has(e.effect)) continue;
    for (const char *o : e.options) {
      char value[256] = "";
      PetscBool set = PETSC_FALSE;
      PetscCall(PetscOptionsGetString(NULL, NULL, o, value, sizeof value, &set));
      DcCheckInput(!set, "option %s%s%s: needs effect %s in -effects (-effects %s)", o, value[0] ? " " : "",
                   value, e.effect, scene.effects.Joined().c_str());
    }
  }
  *gravity = nullptr;
  if (scene.effects.Has("gravity")) {
    auto g = GravityCreate();
    *gravity = g.get();
    effects->push_back(std::move(g));
  }
  if (scene.effects.Has("viscosity")) effects->push_back(ViscosityCreate());
  if (scene.effects.Has("surface_tension")) effects->push_back(SurfaceTensionCreate());
  if (scene.effects.Has("diffusion")) effects->push_back(DiffusionCreate());
  for (auto &e : *effects) PetscCall(e->SetFromOptions());
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SphEffectsHelp() {
  PetscFunctionBeginUser;
  std::vector<std::unique_ptr<SphEffect>> all;
  all.push_back(GravityCreate());
  all.push_back(ViscosityCreate());
  all.push_back(SurfaceTensionCreate());
  all.push_back(DiffusionCreate());
  for (auto &e : all) PetscCall(e->SetFromOptions());
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace dcflow::sph
