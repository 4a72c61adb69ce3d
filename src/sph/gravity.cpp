// Effect gravity, ISPH (paper eq. 1): u~ = u + g dt on every fluid particle.
//
// With a light ambient fluid the pressure is split as p = p' + rho_ref g (y_top - y), rho_ref the ambient
// density, and the PPE solves for p'. The body force on particle a is then -g (1 - rho_ref / rho0_a): the
// buoyancy g (rho_a - rho_ref) / rho_a, which for the saltwater ratio 1012 / 998 is 1.4 % of g, instead of
// the difference of two nearly equal terms (g and the gradient of the full hydrostatic pressure). This is
// what lets dcflow run the real density ratio the paper had to enlarge (-sph_buoyancy full keeps the paper's
// form). A body force along x (-gravity_x) acts in full: the hydrostatic split is the y part's only.
//
// -sph_buoyancy stratified (the default with an ambient fluid) takes out the hydrostatic pressure of the
// initial stratification instead, rho_ref then a function of height, the initial horizontal mean density (the
// perturbation-pressure form of ocean and atmosphere models): a particle feels g (rho_a - rho_ref(y_a)) /
// rho_a, zero for every particle of a layered fluid at rest, and the restoring buoyancy of a displaced one. A
// layered rest is then a discrete equilibrium; with the ambient as the reference (reduced), eq. 8's gradient
// of the piecewise linear p' is not exactly the layers' buoyancy at the interface and the walls, and a
// two-layer rest at dx = 1 cm reached 0.06-0.11 m/s.
#include "common/log.hpp"
#include "sph/forces.hpp"

namespace dcflow::sph {

double GravityAcceleration(const Context &c, PetscInt a) {
  return -c.scene->gravity * (1.0 - c.RhoRef(c.P->y[a]) / c.rho0[a]);
}

PetscErrorCode GravityPredict(const Context &c, double dt, std::vector<double> &us, std::vector<double> &vs) {
  PetscLogEvent ev;
  PetscFunctionBeginUser;
  PetscCall(LogEvent("Gravity", &ev));
  PetscCall(PetscLogEventBegin(ev, 0, 0, 0, 0));
  const Particles &P = *c.P;
  const bool gy = c.scene->gravity != 0;
  for (PetscInt a = 0; a < P.n_own; ++a)
    if (P.kind[a] == FluidParticle) {
      if (gy) vs[a] += dt * GravityAcceleration(c, a);
      us[a] += dt * c.gx;
    }
  PetscCall(PetscLogEventEnd(ev, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace dcflow::sph
