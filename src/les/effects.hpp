// VOF-LES effects. Each is constructed only when the scene lists it (LesRegisterAll); an effect that is not
// constructed allocates nothing and registers no log event. Hook points of the step skeleton
// (les_method.cpp):
//   Transport(dt)      move the phase field to t^{n+1}                  (interface)
//   Properties()       cell density and viscosity at t^{n+1}            (interface, viscosity)
//   Explicit(N)        explicit accelerations added to the convection   (viscosity)
//   Implicit(k, Us)    implicit part of the predictor (I - k L) u* = Us (viscosity with -les_viscous
//   implicit) BodyForce(k, Us)   face accelerations added to u* with weight k, kept beside the pressure
//   gradient so
//                      that a fluid at rest stays at rest (gravity)
// N and Us are the face components u, v (and w on a 3D grid; nullptr in 2D).
//   StableDt(limit)    each effect's own time-step limit
#pragma once
#include "common/method.hpp"
#include "les/state.hpp"
#include <memory>
#include <vector>

namespace dcflow {

class LesEffect {
public:
  virtual ~LesEffect() = default;
  virtual const char *Name() const = 0;
  virtual PetscErrorCode SetUp(LesState &s) { return PETSC_SUCCESS; }
  virtual PetscErrorCode Destroy() { return PETSC_SUCCESS; }
  virtual PetscErrorCode StableDt(LesState &s, DtLimit *lim) { return PETSC_SUCCESS; }
  virtual PetscErrorCode Transport(LesState &s, PetscReal dt) { return PETSC_SUCCESS; }
  virtual PetscErrorCode Commit() { return PETSC_SUCCESS; } // accept the transported field
  virtual PetscErrorCode Explicit(LesState &s, const Faces &N) { return PETSC_SUCCESS; }
  virtual PetscErrorCode BodyForce(LesState &s, PetscReal k, const Faces &Us) { return PETSC_SUCCESS; }
  // Implicit part of the predictor: (I - k L) u* = Us in place; *ok = false with a message on a failed solve.
  virtual PetscErrorCode Implicit(LesState &s, PetscReal k, const Faces &Us, PetscInt *its, bool *ok,
                                  std::string *what) {
    return PETSC_SUCCESS;
  }
};

// The phase field f = dense fraction, held by the effect that transports it: interface (sharp, VOF) or
// diffusion (miscible scalar). The density and viscosity of a cell are the f-weighted means of the two
// fluids.
class PhaseField : public LesEffect {
public:
  PetscErrorCode SetUp(LesState &s) override;
  PetscErrorCode Destroy() override;
  PetscErrorCode Commit() override { return VecCopy(Fnew, F); }
  Vec F = nullptr;    // committed at t^n (global)
  Vec Fnew = nullptr; // transported, for the step being taken (global)
  PetscReal clip = 0; // largest excursion outside [0,1] the last transport clipped (round-off when bounded)

protected:
  Vec W = nullptr, Fl = nullptr; // work: global, ghosted
  PetscLogEvent ev_ = 0;
};

// One file each (interface.cpp, diffusion.cpp, viscosity.cpp, gravity.cpp, surface_tension.cpp).
std::unique_ptr<PhaseField> InterfaceCreate();
std::unique_ptr<PhaseField> DiffusionCreate();
std::unique_ptr<LesEffect> ViscosityCreate();
std::unique_ptr<LesEffect> GravityCreate();
std::unique_ptr<LesEffect> SurfaceTensionCreate(PhaseField *phase);

// Constructs the listed effects, in the order of the hooks above; *phase is the phase-field effect, if any.
PetscErrorCode LesRegisterAll(const Scene &scene, std::vector<std::unique_ptr<LesEffect>> *effects,
                              PhaseField **phase);

} // namespace dcflow
