#include "common/finite.hpp"
#include "common/options.hpp"
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <unistd.h>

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
  PetscBool diagonal;
  PetscFunctionBeginUser;
  // A hypre struct matrix (-ppe_pc_type pfmg | smg) gives no diagonal: it is checked through the rest.
  PetscCall(MatHasOperation(A, MATOP_GET_DIAGONAL, &diagonal));
  what->clear();
  if (diagonal) {
    PetscCall(MatGetDiagonal(A, work));
    PetscCall(VecCheckFinite(work, "matrix diagonal", what));
  }
  if (what->empty()) PetscCall(VecCheckFinite(b, "right-hand side", what));
  if (what->empty()) PetscCall(VecCheckFinite(x, "initial guess", what));
  if (!what->empty()) *what = std::string(solve) + ": " + *what + " before the solve; the step is not taken";
  PetscFunctionReturn(PETSC_SUCCESS);
}

namespace {

// The first error PETSc raises while the handler is pushed; the error still propagates (as a return code).
struct Caught {
  PetscErrorCode code = 0;
  std::string message;
};

PetscErrorCode CatchFirst(MPI_Comm, int, const char *, const char *, PetscErrorCode n, PetscErrorType p,
                          const char *mess, void *ctx) {
  auto *c = static_cast<Caught *>(ctx);
  if (p == PETSC_ERROR_INITIAL && !c->code) c->code = n, c->message = mess ? mess : "";
  return n;
}

// A duplicate of comm for the agreement after a caught error: one of PETSC_COMM_WORLD for every communicator
// congruent with it, made once (collectively, the first time every rank gets here), and one of
// PETSC_COMM_SELF for one rank; any other communicator gets its own for the call (*fresh: the caller frees
// it). Not cached by handle: PETSc frees an inner communicator with its last object, and a new one may get
// the freed handle on some ranks only, so that a cache by handle has the ranks disagree on whether to
// duplicate (a deadlock).
MPI_Comm Private(MPI_Comm comm, bool *fresh) {
  static MPI_Comm world = MPI_COMM_NULL, self = MPI_COMM_NULL;
  int cmp, size;
  *fresh = false;
  MPI_Comm_compare(comm, PETSC_COMM_WORLD, &cmp);
  if (cmp == MPI_IDENT || cmp == MPI_CONGRUENT) {
    if (world == MPI_COMM_NULL) MPI_Comm_dup(PETSC_COMM_WORLD, &world);
    return world;
  }
  MPI_Comm_size(comm, &size);
  if (size == 1) {
    if (self == MPI_COMM_NULL) MPI_Comm_dup(PETSC_COMM_SELF, &self);
    return self;
  }
  MPI_Comm d;
  MPI_Comm_dup(comm, &d);
  *fresh = true;
  return d;
}

bool g_solve_error_input = false;

} // namespace

PetscErrorCode CallCatching(MPI_Comm comm, const char *context, const std::function<PetscErrorCode()> &call,
                            PetscErrorCode *code, std::string *message, double patience) {
  bool fresh;
  MPI_Comm priv = Private(comm, &fresh);
  PetscMPIInt rank, size, root;
  Caught caught;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(priv, &rank));
  PetscCallMPI(MPI_Comm_size(priv, &size));
  PetscCall(PetscPushErrorHandler(CatchFirst, &caught));
  PetscErrorCode ierr = call();
  PetscCall(PetscPopErrorHandler());
  if (ierr && !caught.code) caught.code = ierr;
  std::string folded; // one line: PETSc's messages run on over indented lines
  for (char c : caught.message)
    if (!std::isspace((unsigned char)c) || (!folded.empty() && folded.back() != ' '))
      folded += std::isspace((unsigned char)c) ? ' ' : c;
  while (!folded.empty() && folded.back() == ' ') folded.pop_back();
  PetscMPIInt mine = caught.code ? rank : size;
  MPI_Request req;
  PetscCallMPI(MPI_Iallreduce(&mine, &root, 1, MPI_INT, MPI_MIN, priv, &req));
  if (caught.code) {
    const double t0 = MPI_Wtime();
    for (int done = 0;;) {
      PetscCallMPI(MPI_Test(&req, &done, MPI_STATUS_IGNORE));
      if (done) break;
      if (MPI_Wtime() - t0 > patience) {
        std::fprintf(stderr,
                     "dcflow: error: %s: PETSc error on rank %d: %s; the other ranks did not leave the call "
                     "within %.0f s (an error on some ranks only): aborting\n",
                     context, (int)rank, folded.c_str(), patience);
        std::fflush(stderr);
        MPI_Abort(MPI_COMM_WORLD, 2);
      }
      usleep(1000);
    }
  } else
    PetscCallMPI(MPI_Wait(&req, MPI_STATUS_IGNORE));
  *code = 0, message->clear();
  if (root < size) {
    char msg[1024] = "";
    PetscMPIInt c = caught.code;
    if (rank == root) PetscCall(PetscStrncpy(msg, folded.c_str(), sizeof msg));
    PetscCallMPI(MPI_Bcast(msg, sizeof msg, MPI_CHAR, root, priv));
    PetscCallMPI(MPI_Bcast(&c, 1, MPI_INT, root, priv));
    *code = c, *message = msg;
  }
  if (fresh) PetscCallMPI(MPI_Comm_free(&priv));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SolveCatching(const char *solve, KSP ksp, Vec b, Vec x, std::string *what) {
  PetscErrorCode code;
  std::string msg, in_force;
  PetscFunctionBeginUser;
  PetscCall(CallCatching(
      PetscObjectComm((PetscObject)ksp), solve, [&] { return KSPSolve(ksp, b, x); }, &code, &msg));
  what->clear(), g_solve_error_input = false;
  if (!code) PetscFunctionReturn(PETSC_SUCCESS);
  // The classes that say the options asked for something this solver cannot do; a corrupt object or a bad
  // pointer (PETSC_ERR_ARG_CORRUPT, _BADPTR) says PETSc or dcflow went wrong, as every other class does.
  static const PetscErrorCode input[] = {PETSC_ERR_SUP,
                                         PETSC_ERR_ARG_SIZ,
                                         PETSC_ERR_ARG_IDN,
                                         PETSC_ERR_ARG_WRONG,
                                         PETSC_ERR_ARG_OUTOFRANGE,
                                         PETSC_ERR_ARG_NOTSAMETYPE,
                                         PETSC_ERR_ARG_NOTSAMECOMM,
                                         PETSC_ERR_ARG_WRONGSTATE,
                                         PETSC_ERR_ARG_TYPENOTSET,
                                         PETSC_ERR_ARG_INCOMP,
                                         PETSC_ERR_ARG_NULL,
                                         PETSC_ERR_ARG_UNKNOWN_TYPE,
                                         PETSC_ERR_USER,
                                         PETSC_ERR_USER_INPUT};
  g_solve_error_input = std::find(std::begin(input), std::end(input), code) != std::end(input);
  PetscCall(SolverInForce(ksp, &in_force));
  *what = std::string(solve) + ": PETSc " +
          (g_solve_error_input ? "cannot solve with " : "failed solving with ") + in_force + ": " +
          (msg.empty() ? "(no message)" : msg);
  PetscFunctionReturn(PETSC_SUCCESS);
}

bool SolveErrorIsInput() {
  return g_solve_error_input;
}

} // namespace dcflow
