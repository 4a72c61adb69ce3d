// The pressure Poisson equation of the ISPH projection (paper eqs. 6-7), the SPH slot -sph_ppe:
//
//   sum_b A_ab (p_a - p_b) = S_a,   A_ab = 8 m_b / (rho_a + rho_b)^2  x_ab . grad_a W_ab / (r_ab^2 + eta^2),
//   S_a = (rho0 - rho~_a) / (rho0 dt^2)                                 (eq. 6 in the SPH Laplacian of eq. 7)
//
// Multiplied by -m_a, row a reads sum_b C_ab (p_a - p_b) = -m_a S_a with C_ab = -m_a A_ab = C_ba >= 0 when
// the reference densities stand in the denominator: a symmetric positive (semi-)definite system, so CG
// applies. Free-surface particles (p = 0) and the outer wall layers (p given) are Dirichlet: their rows are
// the identity (scaled like the rest) and their columns move to the right-hand side, which keeps the
// symmetry. A system without any Dirichlet particle (a closed box) has the constants as its null space; the
// right-hand side is made consistent before the solve.
//
//   assembled  the matrix as a parallel MATAIJ whose columns include the ghost particles (global row numbers
//              travel with the halo), solved by the ppe_ KSP: any -ppe_ksp_type / -ppe_pc_type (CG + hypre
//              BoomerAMG by default, as for the LES).
//   explicit   the paper's Farahani iteration, eq. 7: p_a <- (-m_a S_a + sum_b C_ab p_b) / sum_b C_ab,
//              which is a Jacobi sweep (eq. 7's beta = 1), relaxed by omega, from the last step's pressure,
//              until the relative residual drops below -sph_explicit_rtol or -sph_explicit_max_it sweeps are
//              done.
#pragma once
#include "sph/particles.hpp"
#include <petscksp.h>
#include <string>

namespace dcflow::sph {

// What the solve does with a particle.
enum PpeRow : PetscInt {
  RowSolved = 0,  // an unknown
  RowSurface = 1, // free surface (or a wall touching only the surface): p = 0
  RowOutside = 2, // a wall particle out of the fluid's reach: not in the system at all
  RowGiven = 3    // an outer wall layer: p given (extrapolated from the first wall layer)
};

// One row per owned particle: its neighbours (local indices, owned or ghost) with C_ab, the row sum D_a (over
// every neighbour, Dirichlet ones included), the right-hand side, and the Dirichlet flags (owned and ghosts).
struct PpeSystem {
  std::vector<PetscInt> offset, col; // CSR over owned rows, non-Dirichlet neighbours only
  std::vector<double> coef, diag, rhs;
  std::vector<PetscInt> dirichlet; // n_all, a PpeRow: nonzero = not an unknown of the solve
  std::vector<double> fixed;       // n_all: the pressure of a Dirichlet particle
  bool singular = false;           // no Dirichlet particle on any rank
};

// Subtracts from the owned values v[0..n) their mean over the solved rows (RowSolved) of every rank: a
// consistent right-hand side for a system whose null space is the constant on those rows.
PetscErrorCode RemoveSolvedMean(MPI_Comm comm, const PpeSystem &s, PetscInt n, double *v);

class Ppe {
public:
  enum Type { Assembled = 0, Explicit = 1 };
  ~Ppe() { (void)Destroy(); }
  PetscErrorCode Destroy();
  PetscErrorCode SetFromOptions();
  // Creates the ppe_ KSP (assembled) and sets it up on a first system, so that every solver option is read
  // now.
  PetscErrorCode SetUp(const Particles &P, const PpeSystem &s);
  // Solves for the owned pressures in p (the last step's pressure on entry: the initial guess); refreshes the
  // ghosts of p. ok = false with a one-line message when the solve diverged.
  PetscErrorCode Solve(const Particles &P, const PpeSystem &s, std::vector<double> &p, PetscInt *its,
                       double *residual, bool *ok, std::string *what);
  Type type = Assembled;
  const char *TypeName() const;
  PetscInt max_it = 2000;
  double rtol = 1e-6, omega = 1.0;
  PetscBool monitor = PETSC_FALSE;
  // Assembled PPE: the preconditioner kept from one step to the next (-sph_ppe_reuse_pc) while the particles
  // keep their rows and its iterations stay within -sph_ppe_reuse_growth of its count when built.
  PetscBool reuse_pc = PETSC_FALSE;
  double reuse_growth = 1.5;
  PetscInt pc_builds = 0;
  bool rebuilt = false; // the last solve built its preconditioner
  // The matrix the kept preconditioner was built from, in a checkpoint; a restart on the rank count that
  // wrote it builds the same preconditioner from it, so that it repeats the unbroken run to the bit.
  PetscErrorCode Checkpoint(PetscViewer h5) const;
  PetscErrorCode Restart(PetscViewer h5, const Particles &P);
  // Explicit PPE: steps whose sweeps stopped at -sph_explicit_max_it above -sph_explicit_rtol, and the
  // largest relative residual left (reported in summary.json).
  PetscInt capped = 0;
  double capped_residual = 0;
  bool capped_warned = false; // once per run, a restarted one too (the counts carry over in the checkpoint)

private:
  KSP ksp_ = nullptr;
  Mat A_ = nullptr;
  Vec b_ = nullptr, x_ = nullptr, w_ = nullptr; // w_: work (the finite check)
  PetscInt ksp_rows_ = -1;
  bool have_pc_ = false, rebuild_next_ = true;
  Mat Apc_ = nullptr;                          // the matrix of the preconditioner's build
  PetscInt base_its_ = 0, pc_migrations_ = -1; // the build's iterations and the particles' numbering then
  PetscLogEvent ev_asm_ = 0, ev_solve_ = 0;
  PetscErrorCode Assemble(const Particles &P, const PpeSystem &s);
  PetscErrorCode SolveExplicit(const Particles &P, const PpeSystem &s, std::vector<double> &p, PetscInt *its,
                               double *residual);
};

} // namespace dcflow::sph
