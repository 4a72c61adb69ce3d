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
  PetscCall(fill(2.0));

  // A PETSc error inside a solve (common/finite.hpp SolveCatching): a shell preconditioner raises the error
  // class set here on every rank; the solve returns with one line naming the solver and PETSc's message, and
  // the class decides between bad input and a numerical failure.
  PetscOptionsSetValue(NULL, "-ppe_ksp_type", "cg"); // the user's words, which the line quotes
  KSP ksp;
  PC pc;
  static PetscErrorCode raise = 0;
  PetscCall(KSPCreate(PETSC_COMM_WORLD, &ksp));
  PetscCall(KSPSetOptionsPrefix(ksp, "ppe_"));
  PetscCall(KSPSetType(ksp, KSPCG));
  PetscCall(KSPGetPC(ksp, &pc));
  PetscCall(PCSetType(pc, PCSHELL));
  PetscCall(PCShellSetApply(pc, [](PC, Vec r, Vec z) -> PetscErrorCode {
    PetscFunctionBeginUser;
    PetscCheck(!raise, PETSC_COMM_SELF, raise, "the shell cannot do this");
    PetscCall(VecCopy(r, z));
    PetscFunctionReturn(PETSC_SUCCESS);
  }));
  PetscCall(KSPSetOperators(ksp, A, A));
  PetscCall(VecSet(b, 1.0));
  PetscCall(VecSet(x, 0.0));
  PetscCall(dcflow::SolveCatching("pressure solve (ppe_)", ksp, b, x, &what));
  CHECK(what.empty()); // a solve without an error says nothing
  raise = PETSC_ERR_SUP;
  PetscCall(dcflow::SolveCatching("pressure solve (ppe_)", ksp, b, x, &what));
  CHECK(what == "pressure solve (ppe_): PETSc cannot solve with option -ppe_ksp_type cg (with -ppe_pc_type "
                "shell): the shell cannot do this");
  CHECK(dcflow::SolveErrorIsInput());
  raise = PETSC_ERR_PLIB;
  PetscCall(dcflow::SolveCatching("momentum solve (mom_, u)", ksp, b, x, &what));
  CHECK(what.find("momentum solve (mom_, u): PETSc failed solving with option -ppe_ksp_type cg") == 0);
  CHECK(!dcflow::SolveErrorIsInput());
  if (!rank) std::printf("solve error: %s\n", what.c_str());
  PetscCall(KSPDestroy(&ksp));

  // Raised on the last rank only, outside any collective: every rank gets its code and message; when every
  // rank raises, the lowest rank's error is the one reported.
  PetscErrorCode code;
  std::string msg;
  PetscCall(dcflow::CallCatching(
      PETSC_COMM_WORLD, "test",
      [&]() -> PetscErrorCode {
        PetscFunctionBeginUser;
        PetscCheck(rank != size - 1, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "rank %d says\nno", (int)rank);
        PetscFunctionReturn(PETSC_SUCCESS);
      },
      &code, &msg));
  CHECK(code == PETSC_ERR_ARG_WRONG);
  CHECK(msg == "rank " + last + " says no");
  PetscCall(dcflow::CallCatching(
      PETSC_COMM_WORLD, "test",
      [&]() -> PetscErrorCode {
        PetscFunctionBeginUser;
        SETERRQ(PETSC_COMM_SELF, PETSC_ERR_LIB + rank, "rank %d", (int)rank);
      },
      &code, &msg));
  CHECK(code == PETSC_ERR_LIB && msg == "rank 0");
  PetscBool stuck;
  PetscCall(PetscOptionsHasName(NULL, NULL, "-stuck", &stuck));
  if (stuck) {
    // Rank 0 raises while the others wait in a collective it never joins: it waits 2 s, then aborts the run
    // with one line (the ctest unit_finite_stuck_n2 looks for it).
    PetscCall(dcflow::CallCatching(
        PETSC_COMM_WORLD, "test",
        [&]() -> PetscErrorCode {
          PetscFunctionBeginUser;
          PetscCheck(rank != 0, PETSC_COMM_SELF, PETSC_ERR_LIB, "rank 0 gave up");
          PetscCallMPI(MPI_Barrier(PETSC_COMM_WORLD));
          PetscFunctionReturn(PETSC_SUCCESS);
        },
        &code, &msg, 2.0));
  }
  PetscCall(MatDestroy(&A));
  PetscCall(VecDestroy(&b));
  PetscCall(VecDestroy(&x));
  PetscCall(VecDestroy(&w));
  const int failures = dctest::Finish();
  PetscCall(PetscFinalize());
  return failures;
}
