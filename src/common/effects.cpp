#include "common/effects.hpp"

namespace dcflow {

const std::vector<EffectInfo> &KnownEffects() {
  static const std::vector<EffectInfo> known = {
      {"gravity",
       "body force g (-gravity, in -y) acting on the density difference, and -gravity_x along +x",
       {"-gravity", "-gravity_x"}},
      {"viscosity",
       "molecular viscosity of both fluids (-dense_nu, -ambient_nu)",
       {"-dense_nu", "-ambient_nu"}},
      {"interface", "immiscible fluids with a sharp interface", {}},
      {"surface_tension",
       "capillary force at the interface (-surface_tension_sigma); needs interface",
       {"-surface_tension_sigma"}},
      {"diffusion",
       "miscible fluids: density as a diffusing scalar (-diffusion_kappa)",
       {"-diffusion_kappa"}},
  };
  return known;
}

const EffectInfo *FindEffect(const std::string &name) {
  for (const auto &e : KnownEffects())
    if (name == e.name) return &e;
  return nullptr;
}

bool EffectSet::Has(const std::string &name) const {
  for (const auto &n : names_)
    if (n == name) return true;
  return false;
}

std::string EffectSet::Joined() const {
  std::string s;
  for (const auto &n : names_) s += (s.empty() ? "" : ",") + n;
  return s;
}

static std::string KnownList() {
  std::string s;
  for (const auto &e : KnownEffects()) s += (s.empty() ? "" : ", ") + std::string(e.name);
  return s;
}

PetscErrorCode EffectsValidate(const EffectSet &listed) {
  PetscFunctionBeginUser;
  const auto &n = listed.Names();
  for (size_t i = 0; i < n.size(); ++i) {
    DcCheckInput(FindEffect(n[i]), "option -effects: unknown effect '%s' (known: %s)", n[i].c_str(),
                 KnownList().c_str());
    for (size_t j = 0; j < i; ++j)
      DcCheckInput(n[i] != n[j], "option -effects: effect '%s' is listed twice", n[i].c_str());
  }
  DcCheckInput(!(listed.Has("interface") && listed.Has("diffusion")),
               "option -effects: 'interface' (immiscible) and 'diffusion' (miscible) are mutually exclusive");
  DcCheckInput(!listed.Has("surface_tension") || listed.Has("interface"),
               "option -effects: 'surface_tension' needs 'interface' in the list");
  for (const auto &e : KnownEffects()) {
    if (listed.Has(e.name)) continue;
    for (const char *opt : e.options) {
      PetscBool set;
      PetscCall(PetscOptionsHasName(NULL, NULL, opt, &set));
      DcCheckInput(!set, "option %s belongs to effect '%s', which -effects does not list (-effects %s)", opt,
                   e.name, listed.Joined().c_str());
    }
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode MethodCheckEffects(const char *method, const std::vector<std::string> &provided,
                                  const EffectSet &listed) {
  PetscFunctionBeginUser;
  std::string prov;
  for (const auto &p : provided) prov += (prov.empty() ? "" : ", ") + p;
  for (const auto &n : listed.Names()) {
    bool ok = false;
    for (const auto &p : provided) ok = ok || p == n;
    DcCheckInput(ok, "option -effects: method '%s' does not provide effect '%s' (yet); it provides: %s",
                 method, n.c_str(), prov.c_str());
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace dcflow
