// The pressure room of the ISPH (paper eqs. 6-7): the rows of the pressure Poisson equation at x~, their
// solve by the ppe_ KSP (-sph_ppe assembled) or the paper's Farahani iteration (explicit) in ppe.cpp, and the
// pressure level of a closed box.
//
//   sum_b A_ab (p_a - p_b) = S_a,   A_ab = 8 m_b / (rho_a + rho_b)^2  x_ab . grad_a W_ab / (r_ab^2 + eta^2)
//
// Each row is scaled by -m_a, which makes the matrix symmetric (ppe.hpp); under -sph_pair_density mean a pair
// of two phases takes 2 V_b / rho_ab with the pair's mean density. The Dirichlet rows (free surface, given
// outer wall layers; walls.cpp) are the identity, scaled like a typical row, with their columns moved to the
// right-hand side. Under -sph_wall_pressure neumann a wall neighbour is the particle's mirror, its pressure
// known relative to p_a (SphState::WallJump), so its coupling moves to the right-hand side too.
//
// -sph_laplacian_correction: C_ab -> C_ab - M_a . G_ab with M_a = sum_b C_ab (x_b - x_a) and G_ab the
// corrected gradient weights V L_a grad W_ab (kernel_correction.cpp), so that the row is exact for a linear
// pressure also where the support is cut (next to the free surface); on a full lattice M_a = 0 and the row is
// eq. 7's.
#include "common/log.hpp"
#include "common/options.hpp"
#include "sph/rooms.hpp"
#include <algorithm>
#include <cmath>

namespace dcflow::sph {

PetscErrorCode Pressure::SetFromOptions() {
  PetscFunctionBeginUser;
  PetscCall(OptionCheckReal("-sph_laplacian_correction_limit"));
  PetscOptionsBegin(PETSC_COMM_WORLD, NULL, "ISPH pressure Poisson equation (eqs. 6-7)", "SPH");
  PetscCall(PetscOptionsBool(
      "-sph_laplacian_correction",
      "Correct the PPE's Laplacian (eq. 7) to be exact for a linear pressure where the support "
      "is cut (free surface); the matrix is then nonsymmetric near the surface "
      "(-ppe_ksp_type gmres is the safe choice)",
      "", lapcorr, &lapcorr, NULL));
  PetscCall(
      PetscOptionsReal("-sph_laplacian_correction_limit",
                       "Largest change of a row's couplings (relative to their sum) the correction may make",
                       "", lapcorr_limit, &lapcorr_limit, NULL));
  PetscCall(
      PetscOptionsBool("-sph_pressure_level",
                       "In a closed box (no free surface) keep the mean fluid pressure at its start value "
                       "after every solve (the level is free there and drifts otherwise; default: on in a "
                       "periodic channel without gravity along y; off with gravity, where the mean follows "
                       "the slumping column's hydrostatic pressure, and in a box walled on all sides, where "
                       "the outer wall layers carry it)",
                       "", relevel, &relevel, &relevel_set));
  PetscOptionsEnd();
  DcCheckInput(lapcorr_limit >= 0 && lapcorr_limit <= 1,
               "option -sph_laplacian_correction_limit: %.6g must be in [0, 1]", lapcorr_limit);
  PetscCall(ppe.SetFromOptions());
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Pressure::SetUp(SphState &s, double p_level) {
  PetscFunctionBeginUser;
  // Held only in a periodic channel without gravity along y. With gravity the lock exchange (dummy walls,
  // Colagrossi's gradient) blew up with the mean held (its mean p' falls as the column slumps). In a box
  // walled on all sides the outer wall layers hold the level, and holding the mean at 0 put the ambient of a
  // static drop under -1.3 Pa: Colagrossi's p_a + p_b then pulls the fluid off walls that only push.
  if (!relevel_set) relevel = !s.gravity && s.periodic ? PETSC_TRUE : PETSC_FALSE;
  s.need_corr = s.need_corr || lapcorr;
  p_level_ = p_level;
  PetscCall(LogEvent("PPERows", &ev_));
  // The solver set up on a first (identity) system, so that every ppe_ option is read now.
  PpeSystem &sys = s.sys;
  const PetscInt n = s.P.n_own;
  sys.offset.assign(n + 1, 0);
  sys.diag.assign(n, 1.0);
  sys.rhs.assign(n, 0.0);
  sys.dirichlet.assign(s.P.n_all, RowSolved);
  sys.fixed.assign(s.P.n_all, 0.0);
  sys.col.clear(), sys.coef.clear();
  PetscCall(ppe.SetUp(s.P, sys));
  PetscFunctionReturn(PETSC_SUCCESS);
}

// A closed box under Neumann walls has no Dirichlet row: the pressure is fixed up to a constant. One particle
// (the lowest id) is pinned at 0 and the right-hand side made consistent, which keeps the system nonsingular
// for AMG (BoomerAMG with the constant null space gave CG an indefinite preconditioner); the level is set
// after the solve.
PetscErrorCode Pressure::Pin(SphState &s, bool *pinned) {
  PetscFunctionBeginUser;
  *pinned = false;
  if (s.wallp != WallPressure::Neumann) PetscFunctionReturn(PETSC_SUCCESS);
  const Particles &P = s.P;
  auto &d = s.sys.dirichlet;
  const PetscInt n = P.n_own;
  PetscInt nd = 0, gnd;
  for (PetscInt a = 0; a < n; ++a) nd += d[a] == RowSurface || d[a] == RowGiven;
  PetscCallMPI(MPI_Allreduce(&nd, &gnd, 1, MPIU_INT, MPI_SUM, P.comm));
  if (gnd) PetscFunctionReturn(PETSC_SUCCESS);
  PetscInt lo = PETSC_MAX_INT, glo;
  for (PetscInt a = 0; a < n; ++a)
    if (s.Fluid(a) && d[a] == RowSolved) lo = std::min(lo, P.gid[a]);
  PetscCallMPI(MPI_Allreduce(&lo, &glo, 1, MPIU_INT, MPI_MIN, P.comm));
  for (PetscInt a = 0; a < n; ++a)
    if (P.gid[a] == glo && s.Fluid(a)) d[a] = RowGiven;
  *pinned = glo != PETSC_MAX_INT;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Pressure::Rows(SphState &s, double dt, bool pinned) {
  PetscFunctionBeginUser;
  const Particles &P = s.P;
  const Context &c = s.ctx;
  PpeSystem &sys = s.sys;
  const PetscInt n = P.n_own;
  const double V = c.V;
  const bool mean = s.pair_rho == PairDensity::Mean;
  sys.offset.assign(n + 1, 0);
  sys.col.clear(), sys.coef.clear();
  sys.diag.assign(n, 0), sys.rhs.assign(n, 0);
  for (PetscInt a = 0; a < n; ++a) {
    if (sys.dirichlet[a]) {
      sys.offset[a + 1] = (PetscInt)sys.col.size();
      continue;
    }
    // Rows scaled by -m_a (eq. 7 times the particle's mass, symmetric), or under -sph_pair_density mean by
    // -V rho_row, i.e. by s_a = rho_row / rho0_a more (1 in the dense phase and in a single fluid, which is
    // unchanged to the bit), which keeps the matrix symmetric with the pair density between two phases.
    const double sa = mean ? s.rho_row / c.rho0[a] : 1.0;
    double D = 0, rhs = -c.mass[a] * s.src[a] * sa;
    // The pair coefficient of the Laplacian (0: not in the sum) for a pair inside the support; a Neumann wall
    // neighbour is a's mirror.
    auto pairC = [&](int k, int b, bool *mirror) {
      *mirror = s.Mirror(b);
      if (*mirror) return -2 * V * V * s.pairF[k] * sa;
      if (sys.dirichlet[b] == RowOutside) return 0.0;
      if (mean && c.rho0[a] != c.rho0[b]) return -2 * V * V * s.rho_row / s.PairRho(a, b) * s.pairF[k];
      const double rs = c.rho0[a] + c.rho0[b];
      return -8 * c.mass[a] * c.mass[b] / (rs * rs) * s.pairF[k] * sa;
    };
    double M[2] = {0, 0};
    const double *Lc = lapcorr ? &s.corr[4 * a] : nullptr;
    auto weight = [&](int k) { // M_a . G_ab
      return V * (M[0] * (Lc[0] * s.pairGx[k] + Lc[1] * s.pairGy[k]) +
                  M[1] * (Lc[2] * s.pairGx[k] + Lc[3] * s.pairGy[k]));
    };
    if (lapcorr) {
      for (int j = s.act_off[a]; j < s.act_off[a + 1]; ++j) { // the pairs inside the support
        const int k = s.act_k[j];
        const int b = s.nl.index[k];
        bool mirror;
        const double C = pairC(k, b, &mirror);
        M[0] += C * (s.xs[b] - s.xs[a]), M[1] += C * (s.ys[b] - s.ys[a]);
      }
      // Only where the support is mostly there (det >= 0.7; the second row under a flat surface has 0.90, the
      // surface row 0.39): a particle of the surface that the div r test missed keeps eq. 7's row (corrected,
      // a dam break at dx = 2 mm blew up). Interior rows are corrected too: the predicted positions are not a
      // lattice (with the correction next to the surface and the walls only, the tank grew a mode).
      if (s.corr_det[a] < 0.7) M[0] = M[1] = 0;
      // Only a moderate correction: a row whose couplings would change by more than
      // -sph_laplacian_correction_limit (or turn negative) is left as eq. 7's (unlimited, a dam break at dx =
      // 4 mm blew up).
      double dsum = 0, csum = 0;
      for (int j = s.act_off[a]; j < s.act_off[a + 1]; ++j) { // the pairs inside the support
        const int k = s.act_k[j];
        bool mirror;
        const double C = pairC(k, s.nl.index[k], &mirror);
        if (C == 0) continue;
        const double w = weight(k);
        dsum += std::fabs(w), csum += C;
        if (C - w < 0) dsum = 1e300;
      }
      if (dsum > lapcorr_limit * csum) M[0] = M[1] = 0;
    }
    for (int j = s.act_off[a]; j < s.act_off[a + 1]; ++j) { // the pairs inside the support
      const int k = s.act_k[j];
      const int b = s.nl.index[k];
      bool mirror;
      double C = pairC(k, b, &mirror);
      if (C == 0) continue;
      if (lapcorr) C -= weight(k);
      if (mirror) { // Neumann wall: p_b = p_a + WallJump: C (p_a - p_b) is known, on the right
        rhs += C * s.WallJump(a, b, dt);
        continue;
      }
      D += C;
      if (!sys.dirichlet[b])
        sys.col.push_back(b), sys.coef.push_back(C);
      else
        rhs += C * sys.fixed[b];
    }
    sys.diag[a] = D;
    sys.rhs[a] = rhs;
    sys.offset[a + 1] = (PetscInt)sys.col.size();
  }
  // Dirichlet rows (and any particle without neighbours): the identity, scaled like a typical row.
  double dl = 0, dg;
  for (PetscInt a = 0; a < n; ++a) dl = std::max(dl, sys.diag[a]);
  PetscCallMPI(MPI_Allreduce(&dl, &dg, 1, MPI_DOUBLE, MPI_MAX, P.comm));
  PetscInt nd = 0, gnd;
  for (PetscInt a = 0; a < n; ++a)
    if (!sys.dirichlet[a] && sys.diag[a] <= 0) sys.dirichlet[a] = RowSurface; // isolated: p = 0
  PetscCall(s.P.RefreshInt(sys.dirichlet));
  for (PetscInt a = 0; a < n; ++a)
    if (sys.dirichlet[a]) {
      sys.diag[a] = dg > 0 ? dg : 1.0, sys.rhs[a] = sys.diag[a] * sys.fixed[a];
      nd += sys.dirichlet[a] != RowOutside ? 1 : 0;
    }
  PetscCallMPI(MPI_Allreduce(&nd, &gnd, 1, MPIU_INT, MPI_SUM, P.comm));
  sys.singular = gnd == 0;
  if (pinned) PetscCall(RemoveSolvedMean(P.comm, sys, n, sys.rhs.data())); // consistent
  PetscFunctionReturn(PETSC_SUCCESS);
}

// A closed box fixes the pressure up to a constant, which the forms with p_a + p_b feel: keep the mean fluid
// pressure at its hydrostatic value at the start. With dummy walls the outer layers hold the level from one
// step to the next, and it drifts with the net compression of each step (in a Poiseuille channel it came to
// p / (rho dx) 400 times the drive, and the flow stalled). The outer wall layers (given rows) move with the
// rest: the pressure gradient reads them this step.
PetscErrorCode Pressure::Level(SphState &s) {
  PetscFunctionBeginUser;
  const Particles &P = s.P;
  const PetscInt n = P.n_own;
  const auto &d = s.sys.dirichlet;
  double loc[2] = {0, 0}, sum[2];
  for (PetscInt a = 0; a < n; ++a)
    if (s.Fluid(a)) loc[0] += s.pn[a], loc[1] += 1;
  PetscCallMPI(MPI_Allreduce(loc, sum, 2, MPI_DOUBLE, MPI_SUM, P.comm));
  const double shift = p_level_ - sum[0] / std::max(1.0, sum[1]);
  for (PetscInt a = 0; a < n; ++a)
    if (d[a] == RowSolved || d[a] == RowGiven || s.Fluid(a)) s.pn[a] += shift;
  PetscCall(s.P.Refresh(s.pn));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Pressure::Solve(SphState &s, double dt, PetscInt *its, double *residual, bool *ok,
                               std::string *what) {
  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(ev_, 0, 0, 0, 0));
  PetscCall(WallRows(s));
  bool pinned;
  PetscCall(Pin(s, &pinned));
  PetscCall(s.P.Refresh(s.sys.fixed));
  PetscCall(s.P.RefreshInt(s.sys.dirichlet));
  PetscCall(Rows(s, dt, pinned));
  PetscCall(PetscLogEventEnd(ev_, 0, 0, 0, 0));
  std::copy(s.P.p.begin(), s.P.p.end(), s.pn.begin());
  PetscCall(ppe.Solve(s.P, s.sys, s.pn, its, residual, ok, what));
  if (!*ok) PetscFunctionReturn(PETSC_SUCCESS);
  if (s.sys.singular || pinned || (relevel && !s.free_surface)) PetscCall(Level(s));
  PetscFunctionReturn(PETSC_SUCCESS);
}

void Pressure::Describe(Json *j) const {
  j->Str("sph_ppe", ppe.TypeName());
  if (ppe.type == Ppe::Assembled)
    j->Str("sph_ppe_reuse_pc", ppe.reuse_pc ? "on" : "off").Int("sph_ppe_pc_builds", ppe.pc_builds);
  if (ppe.type == Ppe::Explicit)
    j->Num("sph_explicit_capped_steps", ppe.capped).Num("sph_explicit_worst_residual", ppe.capped_residual);
  j->Str("sph_laplacian_correction", lapcorr ? "on" : "off")
      .Str("sph_pressure_level", relevel ? "on" : "off");
}

} // namespace dcflow::sph
