#include "les/effects.hpp"
#include "les/vof.hpp"

namespace dcflow {
PetscErrorCode PhaseField::SetUp(LesState &s) {
  PetscScalar **f;
  PetscFunctionBeginUser;
  PetscCall(DMCreateGlobalVector(s.g.da, &F));
  PetscCall(PetscObjectSetName((PetscObject)F, "f"));
  PetscCall(VecDuplicate(F, &Fnew));
  PetscCall(VecDuplicate(F, &W));
  PetscCall(DMCreateLocalVector(s.g.da, &Fl));
  if (s.g.dim == 3) {
    PetscScalar ***f3;
    PetscCall(DMDAVecGetArray(s.g.da, F, &f3));
    for (PetscInt k = s.g.zs; k < s.g.zs + s.g.zm; ++k)
      for (PetscInt j = s.g.ys; j < s.g.ys + s.g.ym; ++j)
        for (PetscInt i = s.g.xs; i < s.g.xs + s.g.xm; ++i)
          f3[k][j][i] = VofBoxFraction3(s.g, *s.scene, i, j, k);
    PetscCall(DMDAVecRestoreArray(s.g.da, F, &f3));
  } else {
    PetscCall(DMDAVecGetArray(s.g.da, F, &f));
    for (PetscInt j = s.g.ys; j < s.g.ys + s.g.ym; ++j)
      for (PetscInt i = s.g.xs; i < s.g.xs + s.g.xm; ++i) f[j][i] = VofBoxFraction(s.g, *s.scene, i, j);
    PetscCall(DMDAVecRestoreArray(s.g.da, F, &f));
  }
  PetscCall(VecCopy(F, Fnew));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode PhaseField::Destroy() {
  PetscFunctionBeginUser;
  for (Vec *v : {&F, &Fnew, &W, &Fl}) PetscCall(VecDestroy(v));
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace dcflow
