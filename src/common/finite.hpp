// A non-finite value must never reach a solver: hypre's set-up on a NaN matrix loops for ever, deaf to
// SIGTERM. Every field that enters a solve (its matrix, through the diagonal, its right-hand side, its
// initial guess) is checked first, and a non-finite one fails the step with a line naming the field and the
// rank.
#pragma once
#include "common/compat.hpp"
#include <petscmat.h>
#include <string>

namespace dcflow {

// Collective. *what = "" when every entry of v is finite, else "non-finite <field> on rank r (entry i)" for
// the lowest such rank.
PetscErrorCode VecCheckFinite(Vec v, const char *field, std::string *what);

// Collective. The operator A, its right-hand side b and initial guess x of the solve named solve ("pressure
// solve (ppe_)"): *what as VecCheckFinite, prefixed with the solve's name; work is a vector like b.
PetscErrorCode SolveCheckFinite(const char *solve, Mat A, Vec b, Vec x, Vec work, std::string *what);

} // namespace dcflow
