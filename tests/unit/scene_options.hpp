// A scene from an options string, for the C++ tests: the options database cleared, the string inserted, the
// scene parsed (its error code returned, so that a test can expect a refusal).
#pragma once
#include "common/scene.hpp"
#include <string>

namespace dctest {
inline PetscErrorCode ParseScene(const std::string &opts, dcflow::Scene *s) {
  PetscCall(PetscOptionsClear(NULL));
  PetscCall(PetscOptionsInsertString(NULL, opts.c_str()));
  *s = dcflow::Scene();
  return dcflow::SceneFromOptions(s);
}
} // namespace dctest
