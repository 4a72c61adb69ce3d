#include "les/effects.hpp"
#include "common/log.hpp"
#include "les/momentum.hpp"
#include <algorithm>
#include <cmath>

namespace dcflow {
namespace {

// gravity: the buoyancy -(1 - rho_a/rho_f) g on the v faces. The ambient's hydrostatic pressure is taken out
// of p (p = p_total + rho_a g y), which leaves the pressure solve only the dense excess; the face density is
// the one the projection uses, so a stratification at rest is an exact discrete equilibrium.
class Gravity : public LesEffect {
public:
  const char *Name() const override { return "gravity"; }
  PetscErrorCode SetUp(LesState &s) override {
    PetscFunctionBeginUser;
    PetscCall(LogEvent("Gravity", &ev_));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscErrorCode StableDt(LesState &s, DtLimit *lim) override {
    // Fluid gains a dt in one step; keep the Courant number of that gain, a dt^2 / dx, below 1/4. The
    // start-up bound (-les_dt_gravity startup on every step; the first step under measured) is the scene's
    // g' = g (rho_d - rho_a) / rho_a: the ambient next to the dense fluid can be driven that hard (water
    // under air: 8165 m/s^2; the applied buoyancy g (1 - rho_a / rho_d) instead let the dam break's first
    // step reach Courant 1.32). Under -les_dt_gravity measured (the default), after the first step a is the
    // largest face acceleration of the last step, (u^n - u^{n-1}) / dt_old, and at least the buoyancy the
    // dense fluid is given: a wall impact shortens the step, a slumping column is no longer held at the
    // start-up bound (1/29 of the step for water under air, 3.9e-4 s on 5 mm cells at Courant 0.07-0.22). A
    // water/air rest stays at rest under either bound (tests/verification/flow.cmake). Measured was not the
    // default while the shear stress took the arithmetic corner viscosity: that rest grew, and faster at the
    // longer step.
    const Scene &sc = *s.scene;
    PetscFunctionBeginUser;
    if (!sc.TwoPhase() || sc.gprime <= 0) PetscFunctionReturn(PETSC_SUCCESS);
    double a = sc.gprime;
    if (s.gravity_dt_measured && s.have_old && s.dt_old > 0) {
      PetscReal du, dv;
      if (!work_u_) PetscCall(VecDuplicate(s.U, &work_u_));
      if (!work_v_) PetscCall(VecDuplicate(s.V, &work_v_));
      PetscCall(VecWAXPY(work_u_, -1, s.Uold, s.U));
      PetscCall(VecWAXPY(work_v_, -1, s.Vold, s.V));
      PetscCall(VecNorm(work_u_, NORM_INFINITY, &du));
      PetscCall(VecNorm(work_v_, NORM_INFINITY, &dv));
      if (s.W) { // 3D: the z faces' acceleration too (in work_u_, whose u part is read)
        PetscReal dw;
        PetscCall(VecWAXPY(work_u_, -1, s.Wold, s.W));
        PetscCall(VecNorm(work_u_, NORM_INFINITY, &dw));
        du = PetscMax(du, dw);
      }
      a = std::max(PetscMax(du, dv) / s.dt_old, sc.gravity * (1 - sc.ambient.rho / sc.dense.rho));
    }
    const double h = s.g.dim == 3 ? PetscMin(PetscMin(s.g.dx, s.g.dy), s.g.dz) : PetscMin(s.g.dx, s.g.dy);
    if (a > 0) lim->Min(0.5 * std::sqrt(h / a), "gravity");
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscErrorCode Destroy() override {
    PetscFunctionBeginUser;
    PetscCall(VecDestroy(&work_u_));
    PetscCall(VecDestroy(&work_v_));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscErrorCode BodyForce(LesState &s, PetscReal k, const Faces &X) override {
    PetscScalar **rho, **vs;
    const Vec Vs = X[1];
    PetscFunctionBeginUser;
    PetscCall(PetscLogEventBegin(ev_, 0, 0, 0, 0));
    const double g = s.scene->gravity, ra = s.scene->ambient.rho;
    if (s.g.dim == 3) {
      PetscCall(BodyForce3(s, k * g, ra, Vs));
      PetscCall(PetscLogEventEnd(ev_, 0, 0, 0, 0));
      PetscFunctionReturn(PETSC_SUCCESS);
    }
    PetscCall(DMDAVecGetArrayRead(s.g.da, s.RHOl, &rho));
    PetscCall(DMDAVecGetArray(s.g.da, Vs, &vs));
    for (PetscInt j = s.g.ys; j < s.g.ys + s.g.ym; ++j)
      for (PetscInt i = s.g.xs; i < s.g.xs + s.g.xm; ++i) {
        if (VFixed(s.g, j)) continue;
        const double rf = 0.5 * (rho[j][i] + rho[j - 1][i]);
        vs[j][i] -= k * g * (1 - ra / rf);
      }
    PetscCall(DMDAVecRestoreArray(s.g.da, Vs, &vs));
    PetscCall(DMDAVecRestoreArrayRead(s.g.da, s.RHOl, &rho));
    PetscCall(PetscLogEventEnd(ev_, 0, 0, 0, 0));
    PetscFunctionReturn(PETSC_SUCCESS);
  }

private:
  PetscLogEvent ev_ = 0;
  Vec work_u_ = nullptr, work_v_ = nullptr; // u^n - u^{n-1} for the step limit
  // The same on the v faces of a 3D grid (kg = k g).
  static PetscErrorCode BodyForce3(LesState &s, double kg, double ra, Vec Vs) {
    const PetscScalar ***rho;
    PetscScalar ***vs;
    PetscFunctionBeginUser;
    PetscCall(DMDAVecGetArrayRead(s.g.da, s.RHOl, &rho));
    PetscCall(DMDAVecGetArray(s.g.da, Vs, &vs));
    for (PetscInt k = s.g.zs; k < s.g.zs + s.g.zm; ++k)
      for (PetscInt j = s.g.ys; j < s.g.ys + s.g.ym; ++j)
        for (PetscInt i = s.g.xs; i < s.g.xs + s.g.xm; ++i)
          if (!VFixed(s.g, j)) vs[k][j][i] -= kg * (1 - ra / (0.5 * (rho[k][j][i] + rho[k][j - 1][i])));
    PetscCall(DMDAVecRestoreArray(s.g.da, Vs, &vs));
    PetscCall(DMDAVecRestoreArrayRead(s.g.da, s.RHOl, &rho));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
};

} // namespace

std::unique_ptr<LesEffect> GravityCreate() {
  return std::make_unique<Gravity>();
}

} // namespace dcflow
