// The time driver: reads the run options, builds the scene and the method, owns the time loop (dt choice,
// monitor line, output schedule, checkpoint/restart, failure and signal handling) and writes diagnostics.csv,
// the snapshots with their XDMF index, and summary.json.
#pragma once
#include "common/compat.hpp"

namespace dcflow {

// Exit codes of a run (also summary.json "exit_status").
enum ExitCode {
  EXIT_DONE = 0,      // reached -t_end
  EXIT_INPUT = 1,     // bad input (one line says which option), or a solver PETSc cannot run for this solve
  EXIT_NUMERICS = 2,  // NaN, diverged solve, CFL blow-up, collapsed dt: last good state written
  EXIT_MAX_STEPS = 3, // stopped at -max_steps as asked, checkpoint written
  EXIT_IO = 4, // an output could not be written (disk full, unwritable): the previous checkpoint intact
  EXIT_SIGINT = 130,
  EXIT_SIGTERM = 143,
};

// Runs dcflow from the options database. *exit_code is set for every outcome that is not a PETSc error.
PetscErrorCode DriverRun(int *exit_code);

} // namespace dcflow
