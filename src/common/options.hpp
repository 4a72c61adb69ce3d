// Reading options with help text, validating their values, and catching options nobody used.
//
// PETSc's own parsers reject a non-numeric value without naming the option, so every numeric option is first
// checked here as text; the messages always name the option and the value.
#pragma once
#include "common/compat.hpp"
#include <petscksp.h>
#include <string>
#include <vector>

namespace dcflow {

// Fails with "option -name: 'text' is not a number" when the option is set to something non-numeric.
PetscErrorCode OptionCheckReal(const char *name);
PetscErrorCode OptionCheckInt(const char *name);
PetscErrorCode OptionCheckRealArray(const char *name);

// PetscOptionsRealArray inside a PetscOptionsBegin block (items: its PetscOptionsObject), with a -help line
// that shows every current value, "  -name <a,b,...>: text" ("<none>" for an empty list): PETSc 3.18's shows
// the first only, and for an option without defaults an entry of the caller's buffer. values holds ndefault
// defaults and room for *n; *n becomes the count read when the option is set, as with PetscOptionsRealArray.
PetscErrorCode OptionsRealArray(PetscOptionItems *items, const char *name, const char *text,
                                PetscReal *values, PetscInt ndefault, PetscInt *n, PetscBool *set);

// While on, PETSc's help printer (PetscHelpPrintf) drops the " ()" that ends each of dcflow's option lines:
// PETSc closes every line with the option's manual page in parentheses, and dcflow's options have none.
PetscErrorCode HelpFilter(bool on);

// Value constraints, each with a message naming the option and value.
PetscErrorCode OptionRequirePositive(const char *name, PetscReal v);
PetscErrorCode OptionRequireNonNegative(const char *name, PetscReal v);

// Checks -<prefix>ksp_type and -<prefix>pc_type against PETSc's registered types, naming the option.
PetscErrorCode SolverCheckTypes(const char *prefix);

// "option -<prefix>pc_type X (with -<prefix>ksp_type Y)": the solver in force, the option the user set first
// (their own words where they gave them).
PetscErrorCode SolverInForce(KSP ksp, std::string *what);

// Sets ksp up on the operators it holds (KSPSetUp, KSPSetUpOnBlocks, and one preconditioner application,
// which some PETSc types need before they fail) with PETSc's errors caught on every rank: a solver the
// options make impossible becomes one input-error line naming the -<prefix>ksp_type / -<prefix>pc_type in
// force and PETSc's own message, where PETSc would otherwise stop with exit 2 at the first solve. Then one
// silent solve of a zero system, so that the options PETSc reads only when solving
// (-<prefix>ksp_converged_reason,
// -<prefix>ksp_view_*) count as used at the driver's unused-option check. grid: the KSP has a DMDA hierarchy
// for PCMG (without one PCMG segfaults in PETSc 3.18, so it is refused before).
PetscErrorCode SolverSetUp(KSP ksp, bool grid);

// The pressure solver both methods share: a KSP with prefix ppe_ and the project's defaults (CG, hypre
// BoomerAMG or GAMG without hypre, the true residual norm, rtol 1e-8, the last pressure as initial guess),
// then the user's options. boomeramg_defaults: options (with the ppe_ prefix) for BoomerAMG that the caller
// prefers to hypre's, applied to the PC before the user's options (which win) and not written into the
// user's database; skipped when the user picks another -ppe_pc_hypre_type.
PetscErrorCode PpeKspCreate(MPI_Comm comm, KSP *ksp, const char *boomeramg_defaults = nullptr);
// The implicit momentum solver of the LES: a KSP with prefix mom_ and the project's defaults (BiCGStab with
// block Jacobi, rtol 1e-8, the last velocity as initial guess), then the user's options.
PetscErrorCode MomKspCreate(MPI_Comm comm, KSP *ksp);
// After KSPSetFromOptions: drops a default of the project's that the Krylov method in force cannot take,
// unless the user set it: a norm it cannot measure (the true residual, set for CG: MINRES has the
// preconditioned norm only, PREONLY none), a nonzero initial guess (PREONLY refuses one).
PetscErrorCode SolverFitDefaults(KSP ksp);
// Splits "a,b,c" into its items (empty items dropped).
std::vector<std::string> SplitList(const std::string &s);

// Options set by the user (command line or files) that no object queried. PETSc's finalize-time options are
// queried first so they never count.
PetscErrorCode OptionsUnused(std::vector<std::string> *names);

// The known option closest to a misspelled one (by edit distance, for the solver prefixes ppe_ and mom_:
// the names PETSc's -help gives for the KSP in force, and its solve-time options), or "" when none is close.
PetscErrorCode OptionSuggest(const std::string &name, std::string *best);

// All options in the database as "name value" pairs (for summary.json).
PetscErrorCode OptionsAll(std::vector<std::pair<std::string, std::string>> *pairs);

} // namespace dcflow
