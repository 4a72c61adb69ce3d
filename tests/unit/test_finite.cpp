// A non-finite value never reaches a solver (common/finite.hpp): SolveCheckFinite names the field and the
// lowest rank that holds one, for the matrix (through its diagonal), the right-hand side and the initial
// guess, and says nothing when all are finite. A NaN matrix handed to hypre's set-up looped for ever.
#include "common/finite.hpp"
#include "unit/check.hpp"
#include <petscmat.h>
#include <string>

int main(int argc, char **argv) {
  PetscCall(PetscInitialize(&argc, &argv, NULL, NULL));
  PetscMPIInt rank, size;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  const PetscInt n = 8; // rows per rank: the 1D Laplacian
  Mat A;
  Vec b, x, w;
  PetscCall(MatCreateAIJ(PETSC_COMM_WORLD, n, n, PETSC_DETERMINE, PETSC_DETERMINE, 3, NULL, 2, NULL, &A));
  PetscInt lo, hi, N;
  PetscCall(MatGetOwnershipRange(A, &lo, &hi));
  PetscCall(MatGetSize(A, &N, NULL));
  auto fill = [&](double diag_last) {
    for (PetscInt i = lo; i < hi; ++i) {
      if (i > 0) PetscCall(MatSetValue(A, i, i - 1, -1.0, INSERT_VALUES));
      if (i < N - 1) PetscCall(MatSetValue(A, i, i + 1, -1.0, INSERT_VALUES));
      PetscCall(MatSetValue(A, i, i, i == N - 1 ? diag_last : 2.0, INSERT_VALUES));
    }
    PetscCall(MatAssemblyBegin(A, MAT_FINAL_ASSEMBLY));
    PetscCall(MatAssemblyEnd(A, MAT_FINAL_ASSEMBLY));
    return PETSC_SUCCESS;
  };
  PetscCall(fill(2.0));
  PetscCall(MatCreateVecs(A, &x, &b));
  PetscCall(VecDuplicate(b, &w));
  PetscCall(VecSet(b, 1.0));
  PetscCall(VecSet(x, 0.0));
  std::string what;
  const std::string last = std::to_string(size - 1);
  PetscCall(dcflow::SolveCheckFinite("pressure solve (ppe_)", A, b, x, w, &what));
  CHECK(what.empty());
  // A NaN in the right-hand side on the last rank, and an inf in the initial guess on the first.
  if (rank == size - 1) PetscCall(VecSetValue(b, N - 2, NAN, INSERT_VALUES));
  PetscCall(VecAssemblyBegin(b));
  PetscCall(VecAssemblyEnd(b));
  PetscCall(dcflow::SolveCheckFinite("pressure solve (ppe_)", A, b, x, w, &what));
  CHECK(what.find("pressure solve (ppe_): non-finite right-hand side on rank " + last) == 0);
  CHECK(what.find("entry " + std::to_string(N - 2)) != std::string::npos);
  PetscCall(VecSet(b, 1.0));
  if (rank == 0) PetscCall(VecSetValue(x, 0, INFINITY, INSERT_VALUES));
  PetscCall(VecAssemblyBegin(x));
  PetscCall(VecAssemblyEnd(x));
  PetscCall(dcflow::SolveCheckFinite("momentum solve (mom_, u)", A, b, x, w, &what));
  CHECK(what.find("momentum solve (mom_, u): non-finite initial guess on rank 0") == 0);
  PetscCall(VecSet(x, 0.0));
  // A NaN coefficient: the matrix, before the right-hand side.
  PetscCall(fill(NAN));
  PetscCall(dcflow::SolveCheckFinite("pressure solve (ppe_)", A, b, x, w, &what));
  CHECK(what.find("non-finite matrix diagonal on rank " + last) != std::string::npos);
  if (!rank) std::printf("last message: %s\n", what.c_str());
  PetscCall(MatDestroy(&A));
  PetscCall(VecDestroy(&b));
  PetscCall(VecDestroy(&x));
  PetscCall(VecDestroy(&w));
  const int code = dctest::Finish();
  PetscCall(PetscFinalize());
  return code;
}
