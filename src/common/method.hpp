// The interface between the time driver and a method (docs/design.md "Architecture"). The driver owns time,
// output and failure; a method owns its discretisation. PETSc-style verbs: SetFromOptions, SetUp, Step, View.
#pragma once
#include "common/checkpoint.hpp"
#include "common/output.hpp"
#include "common/scene.hpp"
#include <memory>
#include <string>
#include <vector>

namespace dcflow {

struct DtLimit {
  PetscReal dt = PETSC_MAX_REAL;
  std::string by = "none"; // which rule set it: "cfl", "viscous", "gravity", "capillary", ...
  void Min(PetscReal d, const char *name) {
    if (d < dt) dt = d, by = name;
  }
};

// Step() is transactional: on failure (ok = false) the method's state is still the one before the step.
struct StepResult {
  bool ok = true;
  std::string what; // on failure: one line saying what failed and what to try
  PetscInt ppe_iterations = 0;
  PetscReal cfl = 0; // advective Courant number of the step taken
  bool cfl_blowup =
      false; // failed on the Courant bound (-les_cfl_max / -sph_cfl_max): a shorter step may pass
};

struct Diagnostics {
  PetscReal front_x = 0, mass_dense = 0, kinetic_energy = 0;
  PetscReal nose_x = NAN; // foremost point of the dense fluid over all rows (optional; NaN when not provided)
  std::vector<std::pair<std::string, PetscReal>> extra; // further CSV columns, fixed per method
};

// What a run will take, estimated from its options before anything is allocated [bytes, all ranks together].
struct Footprint {
  double memory = 0;   // resident memory of the method's state and solvers
  double snapshot = 0; // one snapshot file
};

class Method {
public:
  virtual ~Method() = default;
  virtual const char *Name() const = 0;
  // Method and slot options (with -help text); called before SetUp, and alone under -help.
  virtual PetscErrorCode SetFromOptions() = 0;
  // Allocates, constructs only the listed effects, sets the initial state, creates and sets up the solvers.
  virtual PetscErrorCode SetUp(const Scene &scene) = 0;
  virtual PetscErrorCode StableDt(DtLimit *limit) = 0;
  virtual PetscErrorCode Step(PetscReal t, PetscReal dt, StepResult *res) = 0;
  virtual PetscErrorCode Diagnose(Diagnostics *d) = 0;
  // Keeps the committed state (keep = true, before a step that passes a snapshot time) for WriteSnapshot to
  // interpolate from, or lets it go (false, after the snapshots).
  virtual PetscErrorCode KeepState(bool keep) = 0;
  // Writes the snapshot datasets into an open HDF5 file and returns the XDMF <Grid> describing them: the
  // state (1 - theta) kept + theta current, linear in time between the kept state and the current one
  // (theta = 1: the current state; theta < 1 needs KeepState(true) before the step).
  virtual PetscErrorCode WriteSnapshot(PetscViewer h5, const std::string &h5name, PetscReal theta,
                                       std::string *xdmf_grid) = 0;
  virtual PetscErrorCode Checkpoint(PetscViewer h5) = 0;
  virtual PetscErrorCode Restart(PetscViewer h5) = 0;
  // Method keys of summary.json: "cells" or "particles", resolution, slots, ...
  virtual void Describe(Json *summary) const = 0;
  // After SetFromOptions, before SetUp: the run's size from the scene and the method's options alone.
  virtual Footprint Estimate(const Scene &scene) const = 0;
  // After SetUp: the method's part of the run's definition (resolution, schemes, slots; checkpoint.hpp).
  virtual void Define(Definition *def) const = 0;
  virtual std::vector<std::string> ConstructedEffects() const = 0;
};

struct MethodEntry {
  const char *name;
  const char *help;
  std::vector<std::string> effects; // the effects this method provides
  std::unique_ptr<Method> (*create)();
};

// The methods dcflow has, in one list (methods.cpp).
const std::vector<MethodEntry> &MethodRegistry();
const MethodEntry *FindMethod(const std::string &name);

} // namespace dcflow
