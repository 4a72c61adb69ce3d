#include "common/log.hpp"
#include <cstring>
#include <map>
#include <string>

namespace dcflow {

// The events -log_view shows and bench/ parses: keep these names stable.
static const char *const event_names[] = {
    // both methods
    "PPEAssemble", "PPESolve", "Diagnose", "Snapshot", "Checkpoint",
    // effects
    "Gravity", "Viscosity", "SurfaceTension", "Curvature", "Diffusion",
    // VOF-LES
    "VOFAdvect", "MomConvect", "MomSolve", "SGSModel", "Outflow",
    // ISPH
    "NbrSearch", "Halo", "Migrate", "Continuity", "KernelCorrection", "PPERows", "PressureGrad", "Shifting"};

PetscErrorCode LogRegisterStages(LogStages *s) {
  PetscFunctionBeginUser;
  PetscCall(PetscLogStageRegister("Setup", &s->setup));
  PetscCall(PetscLogStageRegister("Step", &s->step));
  PetscCall(PetscLogStageRegister("Output", &s->output));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode LogEvent(const char *name, PetscLogEvent *event) {
  static std::map<std::string, PetscLogEvent> registered;
  static PetscClassId classid = 0;
  PetscFunctionBeginUser;
  auto it = registered.find(name);
  if (it != registered.end()) {
    *event = it->second;
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  bool known = false;
  for (const char *n : event_names) known = known || !std::strcmp(n, name);
  PetscCheck(known, PETSC_COMM_SELF, PETSC_ERR_PLIB, "log event '%s' is not in the table of log.cpp", name);
  if (!classid) PetscCall(PetscClassIdRegister("dcflow", &classid));
  PetscCall(PetscLogEventRegister(name, classid, event));
  registered[name] = *event;
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace dcflow
