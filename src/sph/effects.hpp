// ISPH effects. Each is constructed only when the scene lists it (SphRegisterAll, in the order of the
// prediction: gravity, viscosity, surface_tension, diffusion); an effect that is not constructed reads no
// option, allocates nothing and registers no log event. Hook points of the step (sph_method.cpp):
//   SetFromOptions()    its own options (after construction: an option of an absent effect is unused)
//   SetUp(s)            per-run constants, once the lattice is laid out
//   Predict(s, dt, us, vs)  its acceleration added to the intermediate velocity at x^n (paper eqs. 1-3)
//   StableDt(s, lim)    its own time-step limit
//   Commit(s)           the step was accepted: its own state to t^{n+1} (a failed step is taken again)
//   Fields(s)           the per-particle fields it adds to a snapshot
//   Checkpoint / Restart  the state it carries from one step to the next
//   Describe / Define   its choices in summary.json and in the run's definition (checkpoint.hpp)
#pragma once
#include "common/method.hpp"
#include "sph/state.hpp"
#include <memory>
#include <vector>

namespace dcflow::sph {

struct ParticleField {
  const char *name, *units;
  std::vector<double> values; // the owned particles'
};

class SphEffect {
public:
  virtual ~SphEffect() = default;
  virtual const char *Name() const = 0;
  virtual PetscErrorCode SetFromOptions() { return PETSC_SUCCESS; }
  virtual PetscErrorCode SetUp(SphState &s) { return PETSC_SUCCESS; }
  virtual PetscErrorCode Predict(SphState &s, double dt, std::vector<double> &us, std::vector<double> &vs) {
    return PETSC_SUCCESS;
  }
  virtual PetscErrorCode StableDt(SphState &s, DtLimit *lim) { return PETSC_SUCCESS; }
  virtual PetscErrorCode Commit(SphState &s) { return PETSC_SUCCESS; }
  virtual void Fields(const SphState &s, std::vector<ParticleField> *f) const {}
  virtual PetscErrorCode Checkpoint(PetscViewer h5) const { return PETSC_SUCCESS; }
  virtual PetscErrorCode Restart(PetscViewer h5) { return PETSC_SUCCESS; }
  virtual void Describe(Json *j) const {}
  virtual void Define(Definition *d) const {}
};

// Effect gravity, which the step reads beyond its hooks.
class SphGravity : public SphEffect {
public:
  // The largest body force over the fluid (StableDt): bounds how far a step carries a particle.
  double body_max = 0;
  bool full = false;                   // -sph_buoyancy full: g on every particle
  const char *buoyancy = "stratified"; // -sph_buoyancy
};

// One file each (gravity.cpp, viscosity.cpp, surface_tension.cpp, diffusion.cpp).
std::unique_ptr<SphGravity> GravityCreate();
std::unique_ptr<SphEffect> ViscosityCreate();
std::unique_ptr<SphEffect> SurfaceTensionCreate();
std::unique_ptr<SphEffect> DiffusionCreate();

// Effect diffusion: the reference density, mass and viscosity of every particle (owned and ghosts) from its
// dense fraction P.c (diffusion.cpp). Search::BuildLists calls it at each build, the effect after each step.
void MixtureConstants(SphState &s);

// Constructs the listed effects, in the order of the prediction; *gravity is the gravity effect, if any.
PetscErrorCode SphRegisterAll(const Scene &scene, std::vector<std::unique_ptr<SphEffect>> *effects,
                              SphGravity **gravity);
// -help: every effect's options, as if each were listed.
PetscErrorCode SphEffectsHelp();

} // namespace dcflow::sph
