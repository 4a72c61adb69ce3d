#include "common/finite.hpp"
#include <cmath>

namespace dcflow {

PetscErrorCode VecCheckFinite(Vec v, const char *field, std::string *what) {
  const PetscScalar *a;
  PetscInt n;
  PetscMPIInt rank;
  MPI_Comm comm;
  PetscFunctionBeginUser;
  PetscCall(PetscObjectGetComm((PetscObject)v, &comm));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCall(VecGetLocalSize(v, &n));
  PetscCall(VecGetArrayRead(v, &a));
  PetscInt bad = -1;
  for (PetscInt i = 0; i < n && bad < 0; ++i)
    if (!std::isfinite((double)PetscRealPart(a[i]))) bad = i;
  PetscCall(VecRestoreArrayRead(v, &a));
  PetscMPIInt mine = bad >= 0 ? rank : PETSC_MPI_INT_MAX, first;
  PetscCallMPI(MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, comm));
  what->clear();
  if (first == PETSC_MPI_INT_MAX) PetscFunctionReturn(PETSC_SUCCESS);
  PetscInt lo, entry = bad;
  PetscCall(VecGetOwnershipRange(v, &lo, NULL));
  entry = bad >= 0 ? lo + bad : 0;
  PetscCallMPI(MPI_Bcast(&entry, 1, MPIU_INT, first, comm));
  *what = std::string("non-finite ") + field + " on rank " + std::to_string(first) + " (entry " +
          std::to_string((long long)entry) + ")";
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SolveCheckFinite(const char *solve, Mat A, Vec b, Vec x, Vec work, std::string *what) {
  PetscFunctionBeginUser;
  PetscCall(MatGetDiagonal(A, work));
  PetscCall(VecCheckFinite(work, "matrix diagonal", what));
  if (what->empty()) PetscCall(VecCheckFinite(b, "right-hand side", what));
  if (what->empty()) PetscCall(VecCheckFinite(x, "initial guess", what));
  if (!what->empty()) *what = std::string(solve) + ": " + *what + " before the solve; the step is not taken";
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace dcflow
