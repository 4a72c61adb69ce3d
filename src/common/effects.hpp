// The physical effects a scene may list (-effects), the options that belong to each, and the check of a
// scene's list against what a method provides. Names here are the user contract of docs/design.md.
#pragma once
#include "common/compat.hpp"
#include <string>
#include <vector>

namespace dcflow {

struct EffectInfo {
  const char *name;
  const char *help;
  std::vector<const char *> options; // options that belong to this effect only
};

// Every effect dcflow knows, whatever the method.
const std::vector<EffectInfo> &KnownEffects();
const EffectInfo *FindEffect(const std::string &name);

class EffectSet {
public:
  bool Has(const std::string &name) const;
  void Add(const std::string &name) { names_.push_back(name); }
  const std::vector<std::string> &Names() const { return names_; }
  std::string Joined() const;

private:
  std::vector<std::string> names_;
};

// Validates a scene's -effects list: known names, no repeats, no mutually exclusive pair, no option of an
// effect that is not listed. The method check (an effect the method cannot provide) is MethodCheckEffects.
PetscErrorCode EffectsValidate(const EffectSet &listed);
PetscErrorCode MethodCheckEffects(const char *method, const std::vector<std::string> &provided,
                                  const EffectSet &listed);

} // namespace dcflow
