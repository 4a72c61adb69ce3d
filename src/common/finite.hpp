// A non-finite value must never reach a solver: hypre's set-up on a NaN matrix loops for ever, deaf to
// SIGTERM. Every field that enters a solve (its matrix, through the diagonal, its right-hand side, its
// initial guess) is checked first, and a non-finite one fails the step with a line naming the field and the
// rank.
#pragma once
#include "common/compat.hpp"
#include <functional>
#include <petscksp.h>
#include <string>

namespace dcflow {

// Collective. *what = "" when every entry of v is finite, else "non-finite <field> on rank r (entry i)" for
// the lowest such rank.
PetscErrorCode VecCheckFinite(Vec v, const char *field, std::string *what);

// Collective. The operator A, its right-hand side b and initial guess x of the solve named solve ("pressure
// solve (ppe_)"): *what as VecCheckFinite, prefixed with the solve's name; work is a vector like b.
PetscErrorCode SolveCheckFinite(const char *solve, Mat A, Vec b, Vec x, Vec work, std::string *what);

// Collective on comm. Runs call() with PETSc's errors caught: a handler of its own is pushed, so PETSc prints
// nothing and the error comes back as a return code. *code and *message (newlines folded) are those of the
// first error raised on the lowest rank that raised one, on every rank; 0 and "" when none did. The ranks
// agree on a communicator of their own, so the agreement never meets one of PETSc's collectives. An error
// raised on some ranks only can leave the others inside such a collective, for ever: a failing rank waits
// `patience` seconds for them, then prints one line ("dcflow: error: <context>: ...") and ends the run with
// MPI_Abort, the only way out left.
PetscErrorCode CallCatching(MPI_Comm comm, const char *context, const std::function<PetscErrorCode()> &call,
                            PetscErrorCode *code, std::string *message, double patience = 60);

// Collective. KSPSolve(ksp, b, x) of the solve named solve ("pressure solve (ppe_)") under CallCatching:
// *what =
// "" when the solve returned (converged or not: the caller reads its reason), else one line naming the solve,
// the -<prefix>ksp_type / -<prefix>pc_type in force and PETSc's message. Whether the error was the user's
// choice of solver is kept for SolveErrorIsInput.
PetscErrorCode SolveCatching(const char *solve, KSP ksp, Vec b, Vec x, std::string *what);

// Whether the last PETSc error SolveCatching caught says the solver the options chose cannot do this solve
// (PETSC_ERR_SUP, PETSC_ERR_ARG_*, PETSC_ERR_USER, PETSC_ERR_USER_INPUT: the run ends as bad input, exit 1)
// rather than that the solve failed on the way (anything else: a numerical failure, exit 2).
bool SolveErrorIsInput();

} // namespace dcflow
