// ISPH: the three-step projection of Ghasemi et al. (2010) section 2-1 (after Cummins & Rudman 1999 and Shao
// & Lo 2003). One step, as the skeleton below reads:
//   0. Neighbours   rebuilt every -sph_search_every steps (paper: 50), or sooner when a particle has moved
//                   half the skin since the last build: migrate (DMSwarm), halo (PetscSF), cell lists
//   1. Predict      u~ = u + g dt                                                   (eq. 1, effect gravity)
//                   u~ += dt T_f                                              (eqs. 2-3, effect viscosity)
//                   u~ += dt sigma kappa n / rho_m                (CSF, effect surface_tension, at x^n)
//                   x~ = x + u~ dt                                                                  (eq. 4)
//   2. Continuity   rho~_a = rho0_a (1 + dt sum_b V_b (u~_a - u~_b) . grad_a W_ab)         (eq. 5, at x~)
//                   free surface: div r_a = -sum_b V_b x_ab . grad_a W_ab < -sph_free_surface  ->  p_a = 0
//   3. Pressure     sum_b A_ab (p_a - p_b) = (rho0 - rho~_a) / (rho0 dt^2)          (eqs. 6-7, -sph_ppe)
//   4. Correct      u_hat from the pressure gradient (eq. 8 Colagrossi, eq. 9 symmetric, or the consistent
//                   difference form: -sph_pressure_gradient); walls only push (paper section 5-1)
//                   u^{n+1} = u~ + u_hat (eq. 10),  x^{n+1} = x^n + dt (u^n + u^{n+1}) / 2    (eq. 11)
//   5. Check        PPE convergence, NaN, CFL; commit only a good step (the driver relies on it).
// The density of a particle is its phase's reference density at the start of every step (the particles are
// incompressible; eq. 5 measures the compression the predicted velocity would cause, and the PPE removes it).
#include "sph/sph_method.hpp"
#include "common/log.hpp"
#include "common/options.hpp"
#include "sph/forces.hpp"
#include "sph/ppe.hpp"
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <unordered_map>
#include <tuple>
#include <utility>

namespace dcflow {

namespace {

using namespace sph;

const char *const kernel_names[] = {"cubic", "wendland"};
const char *const grad_names[] = {"difference", "colagrossi", "symmetric"}; // -sph_pressure_gradient
const char *const buoyancy_names[] = {"reduced", "full", "stratified"};
const char *const negp_names[] = {"keep", "clip"}; // -sph_negative_pressure
const char *const sgs_names[] = {"none", "smagorinsky"};
const char *const wallfn_names[] = {"none", "loglaw"};
const char *const wall_names[] = {"neumann", "dummy"}; // -sph_wall_pressure (index 0 = neumann)
const char *const pair_names[] = {"paper", "mean"};    // -sph_pair_density

class SphMethod : public Method {
public:
  const char *Name() const override { return "sph"; }
  PetscErrorCode SetFromOptions() override;
  PetscErrorCode SetUp(const Scene &scene) override;
  PetscErrorCode StableDt(DtLimit *lim) override;
  PetscErrorCode Step(PetscReal t, PetscReal dt, StepResult *res) override;
  PetscErrorCode Diagnose(Diagnostics *d) override;
  PetscErrorCode WriteSnapshot(PetscViewer h5, const std::string &name, std::string *xdmf) override;
  PetscErrorCode Checkpoint(PetscViewer h5) override;
  PetscErrorCode Restart(PetscViewer h5) override;
  void Describe(Json *j) const override;
  Footprint Estimate(const Scene &scene) const override;
  void Define(Definition *d) const override;
  std::vector<std::string> ConstructedEffects() const override { return effects_; }

private:
  // Options.
  PetscReal dx_ = 0.005, hfac_ = 1.3, cfl_ = 0.2, cfl_max_ = 1.0, growth_ = 1.2, skin_ = 1.0,
            fs_thresh_ = 1.5;
  PetscReal shift_ = 2.0, lapcorr_limit_ = 0.5;
  PetscReal contrast_ = 1.0; // -sph_density_contrast
  // -sph_residual_time (-1: auto); under a fixed -dt (fixed_dt_) the step's stable limit without the growth
  // bound (dt_stable_, from StableDt) stands in for it.
  PetscReal residual_time_ = -1, dt_stable_ = 0;
  bool fixed_dt_ = false;
  PetscBool buoyancy_set_ = PETSC_FALSE, negp_set_ = PETSC_FALSE;
  PetscInt negp_ = 0;     // -sph_negative_pressure
  PetscInt pair_rho_ = 1; // -sph_pair_density
  PetscInt kernel_ = 0, grad_ = 1, buoyancy_ = 2, search_every_ = 20, layers_ = 3, wallp_ = 1;
  PetscBool check_nbrs_ = PETSC_FALSE, correct_ = PETSC_TRUE, lapcorr_ = PETSC_FALSE, relevel_ = PETSC_FALSE,
            relevel_set_ = PETSC_FALSE;
  // Set-up.
  const Scene *scene_ = nullptr;
  Scene contrasted_; // -sph_density_contrast K != 1: the scene with K times its density difference and g / K
  std::vector<std::string> effects_;
  bool viscosity_ = false, gravity_ = false, free_surface_ = false, periodic_ = false,
       surface_tension_ = false;
  SurfaceTensionWork st_; // effect surface_tension only (empty otherwise)
  PetscInt sgs_ = 0;      // -sph_sgs: none, smagorinsky
  PetscReal sgs_cs_ = 0.12;
  // -sph_sgs smagorinsky: the eddy viscosity of the last step (owned and ghosts) and its largest value (the
  // viscous dt bound).
  std::vector<double> nut_;
  double nut_max_ = 0;
  PetscInt wallfn_ = 0;    // -sph_wall_function: none, loglaw
  double nu_wall_max_ = 0; // its largest wall viscosity at the last step (the viscous step bound)
  double ex_ = 0, ey_ = 0, h_ = 0;
  PetscInt nx_ = 0, ny_ = 0; // the lattice: particle columns and rows in the box
  PetscInt n_fluid_ = 0, n_wall_ = 0;
  std::unique_ptr<Kernel> kernel_obj_;
  Particles P_;
  NeighbourList nl_;
  Context ctx_;
  Ppe ppe_;
  // Rebuild bookkeeping.
  PetscInt since_build_ = 0, rebuilds_ = 0;
  bool rebuild_next_ = true;
  std::vector<double> xb_, yb_;   // owned positions at the last build
  std::vector<PetscInt> partner_; // outer wall layers: the local index of their first-layer partner, else -1
  double dt_prev_ = 0;
  // Work (owned, then ghosts).
  std::vector<double> us_, vs_, xs_, ys_, rhot_, pn_, un_, vn_, xn_, yn_, pairF_, pairGx_, pairGy_;
  std::vector<int> act_off_, act_k_; // per owned particle, its list entries inside the support at x~
  // The kernel-gradient correction of each owned particle at x~ (Bonet & Lok 1999): the inverse of the moment
  // matrix sum_b V grad W_ab (x_b - x_a) (4 per particle; the identity where det <= 0.1) and that det. Shared
  // by the difference gradient and the Laplacian correction.
  std::vector<double> corr_, corr_det_;
  PpeSystem sys_;
  // Diagnostics of the last step.
  PetscInt n_surface_ = 0, crossings_ = 0, missed_ = 0, skin_exceeded_ = 0;
  bool skin_warned_ = false; // the warning once per run, a restarted one too
  SupportPairs sp_; // -sph_sgs smagorinsky: the support's pairs at x^n, shared by the SGS and viscous sums
  // A fluid particle must never cross a wall: reflect particle a's new position back and stop its normal
  // motion. Returns the number of walls it had crossed (counted in wall_crossings).
  int WallGuard(PetscInt a) {
    const Scene &s = *scene_;
    int c = 0;
    if (ctx_.wall[Left] && xn_[a] < 0) xn_[a] = -xn_[a], un_[a] = std::max(un_[a], 0.0), ++c;
    if (ctx_.wall[Right] && xn_[a] > s.lx) xn_[a] = 2 * s.lx - xn_[a], un_[a] = std::min(un_[a], 0.0), ++c;
    if (ctx_.wall[Bottom] && yn_[a] < 0) yn_[a] = -yn_[a], vn_[a] = std::max(vn_[a], 0.0), ++c;
    if (ctx_.wall[Top] && yn_[a] > s.ly) yn_[a] = 2 * s.ly - yn_[a], vn_[a] = std::min(vn_[a], 0.0), ++c;
    return c;
  }
  double rho_err_ = 0, ppe_res_ = 0, acc_max_ = 0, body_max_ = 0;
  PetscLogEvent ev_nbr_ = 0, ev_cont_ = 0, ev_grad_ = 0;

  double Radius() const { return kernel_obj_->Support() + skin_ * ex_; }
  PetscErrorCode Rebuild(bool *ok, std::string *what);
  PetscErrorCode BuildLists();
  PetscErrorCode Constants();
  PetscErrorCode MaxDisplacement(const std::vector<double> &x, const std::vector<double> &y, double *d);
  PetscErrorCode CheckNeighbours();
  double Hydrostatic(double x, double y) const;
  // -sph_wall_pressure neumann: the pressure of wall particle b as fluid particle a sees it, minus p_a. The
  // projection's Neumann condition dp/dn = rho u~.n / dt (n into the wall; the corrected velocity then has no
  // normal component there) across the offset from a to b in each direction b lies beyond a wall (both in a
  // corner: one normal per corner particle put a jump of ~5e4 Pa between neighbours where a dam-break front
  // hit the side wall); along a side wall the body force's hydrostatic variation. At rest u~ = g dt and this
  // is the hydrostatic rho g (y_a - y_b).
  double WallJump(PetscInt a, PetscInt b, double dt) const {
    const Scene &sc = *scene_;
    const bool bx = (ctx_.wall[Left] && xs_[b] < 0) || (ctx_.wall[Right] && xs_[b] > sc.lx),
               by = (ctx_.wall[Bottom] && ys_[b] < 0) || (ctx_.wall[Top] && ys_[b] > sc.ly);
    const double dxw = xs_[b] - xs_[a], dyw = ys_[b] - ys_[a];
    const double fy = gravity_ ? GravityAcceleration(ctx_, a) : 0.0, fx = periodic_ ? 0.0 : ctx_.gx;
    return ctx_.rho0[a] * ((bx ? dxw * us_[a] / dt : dxw * fx) + (by ? dyw * vs_[a] / dt : dyw * fy));
  }
  // -sph_pair_density mean: the density of pair (a, b), the mean of two fluid particles' reference densities
  // (the flux (p_b - p_a) / rho_ab across an interface midway between them is then the acceleration times
  // r_ab, whatever the density ratio). A wall particle (its phase is that of the fluid next to it at the
  // start) takes the fluid particle's, so a wall under a moving interface couples as the fluid on it does,
  // and the matrix stays symmetric. Pairs of equal densities keep eq. 7's coefficient (and the gradient its
  // 1 / rho_a).
  bool CrossPhase(PetscInt a, PetscInt b) const {
    return P_.kind[a] == FluidParticle && P_.kind[b] == FluidParticle && ctx_.rho0[a] != ctx_.rho0[b];
  }
  double PairRho(PetscInt a, PetscInt b) const {
    const bool fa = P_.kind[a] == FluidParticle, fb = P_.kind[b] == FluidParticle;
    if (fa == fb) return 0.5 * (ctx_.rho0[a] + ctx_.rho0[b]);
    return fa ? ctx_.rho0[a] : ctx_.rho0[b];
  }
  double rho_row_ = 1; // -sph_pair_density mean: the PPE rows' scale (SetUp)
  // A closed box (under Neumann walls, or with -sph_pressure_level): the mean fluid pressure, kept at its
  // start value.
  double p_level_ = 0;
  PetscErrorCode WriteFields(PetscViewer h5, const char *group, bool checkpoint);
};

PetscErrorCode SphMethod::SetFromOptions() {
  PetscFunctionBeginUser;
  for (const char *o : {"-sph_dx", "-sph_h_factor", "-sph_wall_beta_max", "-sph_shift", "-sph_cfl",
                        "-sph_cfl_max", "-sph_dt_growth", "-sph_skin", "-sph_free_surface",
                        "-sph_laplacian_correction_limit", "-sph_density_contrast", "-sph_residual_time"})
    PetscCall(OptionCheckReal(o));
  for (const char *o : {"-sph_search_every", "-sph_wall_layers"}) PetscCall(OptionCheckInt(o));
  PetscOptionsBegin(PETSC_COMM_WORLD, NULL, "ISPH method (-method sph; petsc_options/methods/sph*.opts)",
                    "SPH");
  PetscCall(PetscOptionsReal("-sph_dx", "Initial particle spacing [m]", "", dx_, &dx_, NULL));
  PetscCall(PetscOptionsReal("-sph_h_factor", "Smoothing length h over the particle spacing (paper: 1.3)", "",
                             hfac_, &hfac_, NULL));
  PetscCall(PetscOptionsEList("-sph_kernel", "Kernel: cubic (spline, the paper's), wendland (C2)", "",
                              kernel_names, 2, kernel_names[kernel_], &kernel_, NULL));
  PetscCall(
      PetscOptionsEList("-sph_pressure_gradient",
                        "Pressure gradient: colagrossi (the paper's eq. 8; default), symmetric (eq. 9), "
                        "difference (sum (p_b - p_a) grad W with the kernel gradient corrected: exact for a "
                        "linear pressure; not yet stable through a dam break)",
                        "", grad_names, 3, grad_names[grad_], &grad_, NULL));
  PetscCall(PetscOptionsBool("-sph_gradient_correction",
                             "Correct the kernel gradient of the difference form (Bonet & Lok 1999)", "",
                             correct_, &correct_, NULL));
  PetscCall(PetscOptionsEList(
      "-sph_wall_pressure",
      "Wall pressure: dummy (Shao & Lo 2003: the first wall layer solves the PPE, the outer layers continue "
      "it hydrostatically; default), neumann (each wall neighbour of a fluid particle carries that "
      "particle's pressure continued by the projection's Neumann condition dp/dn = rho u~.n / dt across the "
      "wall and by the body force along it: a hydrostatic tank is then a discrete rest state)",
      "", wall_names, 2, wall_names[wallp_], &wallp_, NULL));
  PetscCall(
      PetscOptionsBool("-sph_laplacian_correction",
                       "Correct the PPE's Laplacian (eq. 7) to be exact for a linear pressure where the "
                       "support is cut (free surface); the matrix is then nonsymmetric near the surface "
                       "(CG still converged there in 3 iterations; -ppe_ksp_type gmres is the safe choice)",
                       "", lapcorr_, &lapcorr_, NULL));
  PetscCall(
      PetscOptionsReal("-sph_laplacian_correction_limit",
                       "Largest change of a row's couplings (relative to their sum) the correction may make",
                       "", lapcorr_limit_, &lapcorr_limit_, NULL));
  PetscCall(PetscOptionsEList(
      "-sph_buoyancy",
      "Gravity: stratified (the initial horizontal-mean stratification's hydrostatic "
      "pressure removed from the PPE, so a layered rest is exact; the default with an "
      "ambient fluid), reduced (the ambient's hydrostatic pressure removed), full (the "
      "paper's: g on every particle; the default without an ambient, where the three agree; "
      "the only one that holds from a density ratio of 100 on, with -sph_shift 0: "
      "methods/sph_large_ratio.opts)",
      "", buoyancy_names, 3, buoyancy_names[buoyancy_], &buoyancy_, &buoyancy_set_));
  PetscCall(PetscOptionsEList(
      "-sph_negative_pressure",
      "Negative pressures in the pressure gradient (eqs. 8-9): clip (taken as 0: a liquid under a void "
      "cannot pull, and a pull between particles pairs them up; the default with a void ambient, where p is "
      "absolute), keep (the default with an ambient fluid, where p is relative to a hydrostatic state)",
      "", negp_names, 2, negp_names[negp_], &negp_, &negp_set_));
  PetscCall(PetscOptionsEList(
      "-sph_pair_density",
      "Density of a pair of particles of two phases: paper (eq. 7's 8 m_b / (rho_a + rho_b)^2 in the PPE, "
      "1 / rho_a in the gradient: Cummins & Rudman 1999; a seiche at the density ratio 10 blows up at step "
      "12), mean (the default: the pair's mean density (rho_a + rho_b) / 2 with the volumes V_b, in the "
      "PPE's coefficient 2 V_b / rho_ab, the difference gradient's (p_b - p_a) / rho_ab, and in Colagrossi's "
      "form the density-weighted pair pressure (rho_b p_a + rho_a p_b) / (rho_a + rho_b) of Hu & Adams 2006; "
      "one fluid: the same as paper to the bit)",
      "", pair_names, 2, pair_names[pair_rho_], &pair_rho_, NULL));
  PetscCall(PetscOptionsReal("-sph_cfl", "Courant number of the adaptive time step, |u|max dt / h", "", cfl_,
                             &cfl_, NULL));
  PetscCall(PetscOptionsReal("-sph_cfl_max",
                             "Courant number above which a step fails: a CFL blow-up under a fixed -dt, a "
                             "retry with half the step under the adaptive one (-dt_retry)",
                             "", cfl_max_, &cfl_max_, NULL));
  PetscCall(PetscOptionsReal("-sph_dt_growth", "Largest ratio of one adaptive step to the previous", "",
                             growth_, &growth_, NULL));
  PetscCall(PetscOptionsReal(
      "-sph_residual_time",
      "Time [s] over which the PPE removes the divergence that the start-of-step velocity keeps at the "
      "predicted positions (the last projection's residual, which comes back every step because eq. 8's "
      "gradient is not the one eq. 7's Laplacian stands for; removed whole, its pressure grows as 1/dt and "
      "the flow slows as the step shrinks). -1 (default): under a fixed -dt the adaptive step's own limit, "
      "under the adaptive step dt itself (nothing changes there); 0: every step (eq. 6 as written)",
      "", residual_time_, &residual_time_, NULL));
  PetscCall(PetscOptionsInt("-sph_search_every",
                            "Rebuild the neighbour lists at least every N steps (paper: 50); sooner when a "
                            "particle moved half the skin",
                            "", search_every_, &search_every_, NULL));
  PetscCall(PetscOptionsReal(
      "-sph_skin",
      "Neighbour-list skin beyond the kernel support, in particle spacings; the adaptive step "
      "keeps every particle within half of it (-sph_cfl 0.4 needs 1.3 to be the bound)",
      "", skin_, &skin_, NULL));
  PetscCall(
      PetscOptionsBool("-sph_check_neighbours",
                       "Check every step that the lists hold every pair inside the support (brute force)", "",
                       check_nbrs_, &check_nbrs_, NULL));
  PetscCall(PetscOptionsReal("-sph_free_surface",
                             "Free-surface threshold on div r (2 inside the fluid in 2D); below it p = 0", "",
                             fs_thresh_, &fs_thresh_, NULL));
  PetscCall(
      PetscOptionsReal("-sph_shift",
                       "Particle shifting coefficient A of D = A h |u| dt (Lind et al. 2012: 2); 0 = off, "
                       "the paper's",
                       "", shift_, &shift_, NULL));
  PetscCall(
      PetscOptionsBool("-sph_pressure_level",
                       "In a closed box (no free surface) keep the mean fluid pressure at its start "
                       "value after every solve (the level is free there and drifts otherwise; default: "
                       "on in a periodic channel without gravity along y; off with gravity, where the mean "
                       "follows the slumping column's hydrostatic pressure, and in a box walled on all "
                       "sides, where the outer wall layers carry it)",
                       "", relevel_, &relevel_, &relevel_set_));
  PetscCall(
      PetscOptionsReal("-sph_wall_beta_max",
                       "No-slip walls: the cap of the wall velocity factor beta = 1 + d_b / d_a (6: none "
                       "on the lattice of three layers; Morris et al. 1997's 1.5 lets the first fluid row "
                       "slip, a Poiseuille flow 4 % too fast)",
                       "", ctx_.beta_max, &ctx_.beta_max, NULL));
  PetscCall(PetscOptionsInt("-sph_wall_layers", "Layers of wall particles (paper: 3)", "", layers_, &layers_,
                            NULL));
  PetscCall(
      PetscOptionsEList("-sph_sgs",
                        "Sub-particle-scale turbulence: none (the paper's laminar viscosity), smagorinsky "
                        "(eddy viscosity (Cs dx)^2 |S| from the SPH velocity gradient, added to the Morris "
                        "term; Gotoh, Shibahara & Sakai 2001)",
                        "", sgs_names, 2, sgs_names[sgs_], &sgs_, NULL));
  PetscCall(
      PetscOptionsEList("-sph_wall_function",
                        "Shear of a no-slip wall: none (the viscous term's no-slip mirror, the paper's), "
                        "loglaw (the smooth-wall log law u / u_tau = ln(E y+) / kappa, kappa 0.41, E 9.8, "
                        "at each particle's wall distance, for spacings too coarse for the viscous "
                        "sublayer; Launder & Spalding 1974)",
                        "", wallfn_names, 2, wallfn_names[wallfn_], &wallfn_, NULL));
  PetscCall(PetscOptionsReal(
      "-sph_density_contrast",
      "The paper's device for a small density difference (Ghasemi et al. 2010, section 5-1): the method runs "
      "the dense fluid at K times the scene's density difference and g / K, so g' and t0 stay the scene's "
      "(1: the scene's fluids; methods/sph_paper_variant.opts sets 7)",
      "", contrast_, &contrast_, NULL));
  if (sgs_ == 1)
    PetscCall(PetscOptionsReal("-sph_sgs_cs",
                               "Smagorinsky constant of -sph_sgs smagorinsky (Dalrymple & Rogers 2006: 0.12)",
                               "", sgs_cs_, &sgs_cs_, NULL));
  PetscOptionsEnd();
  if (sgs_ == 1) PetscCall(OptionRequirePositive("-sph_sgs_cs", sgs_cs_));
  PetscCall(OptionRequirePositive("-sph_density_contrast", contrast_));
  PetscCall(OptionRequirePositive("-sph_dx", dx_));
  DcCheckInput(hfac_ >= 1 && hfac_ <= 2, "option -sph_h_factor: %.6g must be in [1, 2]", (double)hfac_);
  PetscCall(OptionRequirePositive("-sph_cfl", cfl_));
  DcCheckInput(cfl_ <= 1, "option -sph_cfl: %.6g must be <= 1", (double)cfl_);
  PetscCall(OptionRequirePositive("-sph_cfl_max", cfl_max_));
  DcCheckInput(growth_ >= 1, "option -sph_dt_growth: %.6g must be >= 1", (double)growth_);
  DcCheckInput(search_every_ >= 1, "option -sph_search_every: %d must be >= 1", (int)search_every_);
  DcCheckInput(skin_ >= 0 && skin_ <= 4, "option -sph_skin: %.6g must be in [0, 4]", (double)skin_);
  DcCheckInput(fs_thresh_ > 0 && fs_thresh_ < 2, "option -sph_free_surface: %.6g must be in (0, 2)",
               (double)fs_thresh_);
  PetscCall(OptionRequireNonNegative("-sph_shift", shift_));
  DcCheckInput(lapcorr_limit_ >= 0 && lapcorr_limit_ <= 1,
               "option -sph_laplacian_correction_limit: %.6g must be in [0, 1]", (double)lapcorr_limit_);
  DcCheckInput(ctx_.beta_max >= 1, "option -sph_wall_beta_max: %.6g must be >= 1", ctx_.beta_max);
  DcCheckInput(layers_ >= 1 && layers_ <= 6, "option -sph_wall_layers: %d must be in [1, 6]", (int)layers_);
  DcCheckInput(residual_time_ >= 0 || residual_time_ == -1,
               "option -sph_residual_time: %.6g must be >= 0 (or -1: auto)", (double)residual_time_);
  {
    PetscReal dt = 0;
    PetscBool set = PETSC_FALSE;
    PetscCall(PetscOptionsGetReal(NULL, NULL, "-dt", &dt, &set)); // the driver's; read here for the default
    fixed_dt_ = set && dt > 0;
  }
  PetscCall(ppe_.SetFromOptions());
  PetscFunctionReturn(PETSC_SUCCESS);
}

double SphMethod::Hydrostatic(double x, double y) const {
  // p' = g int_y^top (rho(x, s) - rho_ref) ds along the vertical through the (clamped) point.
  const Scene &s = *scene_;
  if (!gravity_) return 0;
  const double xc = std::clamp(x, 0.0, s.lx);
  auto rho = [&](double yy) {
    if (s.InDense(xc, yy)) return s.TwoPhase() || s.Void() ? s.dense.rho : s.ambient.rho;
    return s.Void() ? 0.0 : s.ambient.rho;
  };
  const double y0 = std::clamp(y, 0.0, s.ly);
  const int n = 400;
  double sum = 0;
  for (int k = 0; k < n; ++k) {
    const double yy = y0 + (s.ly - y0) * (k + 0.5) / n, r = rho(yy);
    if (r > 0) sum += (r - ctx_.RhoRef(yy)) * (s.ly - y0) / n;
  }
  // Below the floor / above the top: continue with the density at the boundary.
  const double yb = y0 == 0 ? 1e-12 : s.ly - 1e-12, rb = rho(yb);
  if (rb > 0) sum += (rb - ctx_.RhoRef(yb)) * (y0 - y);
  return s.gravity * sum;
}

PetscErrorCode SphMethod::SetUp(const Scene &scene_in) {
  PetscFunctionBeginUser;
  scene_ = &scene_in;
  if (contrast_ != 1) {
    DcCheckInput(scene_in.TwoPhase() && !scene_in.Void() && scene_in.effects.Has("gravity") &&
                     scene_in.gravity != 0,
                 "option -sph_density_contrast %.6g: needs two fluids under gravity (effects interface and "
                 "gravity, -ambient_rho > 0, -gravity != 0)",
                 (double)contrast_);
    // g' = g (rho_d - rho_a) / rho_a is unchanged, so are t0 and the reported scales; the viscosities stay
    // kinematic (the dense fluid's dynamic one grows with its density).
    contrasted_ = scene_in;
    contrasted_.dense.rho = scene_in.ambient.rho + contrast_ * (scene_in.dense.rho - scene_in.ambient.rho);
    contrasted_.gravity = scene_in.gravity / contrast_;
    contrasted_.gravity_x = scene_in.gravity_x / contrast_;
    // Only where the flow depends on g' alone, i.e. a near-Boussinesq pair (not a dam break's water under
    // air, which falls at g) and no periodic channel's drive along x, which is not buoyancy.
    const double rel = (contrasted_.dense.rho - contrasted_.ambient.rho) / contrasted_.ambient.rho;
    DcCheckInput(
        rel <= 0.5,
        "option -sph_density_contrast %.6g: the device keeps g' for a near-Boussinesq pair; K (rho_d - "
        "rho_a) / rho_a = %.4g must be <= 0.5",
        (double)contrast_, rel);
    DcCheckInput(!scene_in.PeriodicX() || scene_in.gravity_x == 0,
                 "option -sph_density_contrast %.6g: a periodic channel's drive -gravity_x is not buoyancy",
                 (double)contrast_);
    scene_ = &contrasted_;
    char line[256]; // PetscPrintf writes %g as "7."
    std::snprintf(line, sizeof line,
                  "dcflow: -sph_density_contrast %g: the ISPH runs %g / %g kg/m^3 at g = %.4g m/s^2 (g' %.4g "
                  "m/s^2, the scene's)\n",
                  (double)contrast_, (double)contrasted_.dense.rho, (double)contrasted_.ambient.rho,
                  (double)contrasted_.gravity, (double)scene_in.gprime);
    PetscCall(PetscPrintf(PETSC_COMM_WORLD, "%s", line));
  }
  const Scene &scene = *scene_;
  for (int k = 0; k < 4; ++k)
    DcCheckInput(
        scene.bc[k] != Bc::Outflow,
        "option -bc_%s outflow: method sph provides wall, slip and open (free surface) boundaries, and "
        "periodic ones left and right",
        SideName(k));
  for (int k = 0; k < 3; ++k)
    DcCheckInput(scene.bc[k] != Bc::Open, "option -bc_%s open: method sph has a free surface on the top only",
                 SideName(k));
  periodic_ = scene.PeriodicX();
  if (periodic_) {
    PetscMPIInt size;
    PetscCallMPI(MPI_Comm_size(PETSC_COMM_WORLD, &size));
    // DMSwarmMigrate reaches the neighbouring ranks of the cell DMDA only, and that DMDA is not periodic: the
    // last rank's particles that wrap to x = 0 reach rank 0 only when it is a neighbour.
    DcCheckInput(size <= 2,
                 "option -bc_left periodic: method sph runs periodic boundaries on 1 or 2 ranks "
                 "(yet); this run has %d",
                 (int)size);
  }
  DcCheckInput(scene.initial_flow == Scene::InitialFlow::None || !scene.Void(),
               "option -initial_flow: needs a fluid-filled box (-ambient_rho > 0)");
  for (const char *e : {"gravity", "viscosity", "interface", "surface_tension"})
    if (scene.effects.Has(e)) effects_.push_back(e);
  gravity_ = scene.effects.Has("gravity") && scene.gravity != 0;
  ctx_.gx = scene.effects.Has("gravity") ? scene.gravity_x : 0.0;
  // Held only in a periodic channel without gravity along y. With gravity the lock exchange (dummy walls,
  // Colagrossi's gradient) blew up at t = 1.6 s with the mean held (its mean p' falls as the column slumps).
  // In a box walled on all sides the outer wall layers hold the level, and holding the mean at 0 put the
  // ambient of a static drop under -1.3 Pa: Colagrossi's p_a + p_b then pulls the fluid off walls that only
  // push, and the first fluid row fell to -5 Pa within 4 steps (4 sigma / R below the rest).
  if (!relevel_set_) relevel_ = !gravity_ && periodic_ ? PETSC_TRUE : PETSC_FALSE;
  viscosity_ = scene.effects.Has("viscosity");
  DcCheckInput(
      sgs_ == 0 || viscosity_,
      "option -sph_sgs %s: a sub-particle-scale model needs effect viscosity in -effects (-effects %s)",
      sgs_names[sgs_], scene.effects.Joined().c_str());
  DcCheckInput(
      wallfn_ == 0 || viscosity_,
      "option -sph_wall_function %s: a wall function needs effect viscosity in -effects (-effects %s)",
      wallfn_names[wallfn_], scene.effects.Joined().c_str());
  DcCheckInput(wallfn_ == 0 || std::count(scene.bc.begin(), scene.bc.end(), Bc::Wall) > 0,
               "option -sph_wall_function %s: the scene has no no-slip wall (-bc_* wall)",
               wallfn_names[wallfn_]);
  ctx_.wall_function = wallfn_ == 1;
  free_surface_ = scene.Void() || scene.bc[Top] == Bc::Open;
  surface_tension_ = scene.effects.Has("surface_tension");
  DcCheckInput(!surface_tension_ || !scene.Void(),
               "option -effects surface_tension: method sph takes the capillary force from the colour of two "
               "fluids and needs an ambient fluid (-ambient_rho > 0)");
  // The lattice: as close to dx as divides the box.
  nx_ = std::max<PetscInt>(1, (PetscInt)std::lround(scene.lx / dx_));
  ny_ = std::max<PetscInt>(1, (PetscInt)std::lround(scene.ly / dx_));
  const PetscInt nx = nx_, ny = ny_;
  DcCheckInput(nx * (double)ny <= 2e8, "option -sph_dx %.6g: more than 2e8 particles", (double)dx_);
  ex_ = scene.lx / nx, ey_ = scene.ly / ny;
  DcCheckInput(
      std::fabs(ex_ / ey_ - 1) < 0.05,
      "option -sph_dx %.6g: the box %.6g x %.6g m gives spacings %.4g and %.4g m, more than 5 %% apart; "
      "pick a spacing that divides both sides",
      (double)dx_, (double)scene.lx, (double)scene.ly, ex_, ey_);
  h_ = hfac_ * std::sqrt(ex_ * ey_);
  // The PPE rows' scale under -sph_pair_density mean: the density of the fluid laid out as phase 0 (the
  // dense one; a single fluid with an ambient is laid out as phase 1), so that its rows are eq. 7's.
  rho_row_ = scene.TwoPhase() || scene.Void() ? scene.dense.rho : scene.ambient.rho;
  kernel_obj_ = std::make_unique<Kernel>((KernelType)kernel_, h_);
  for (int k = 0; k < 4; ++k)
    ctx_.wall[k] = scene.bc[k] == Bc::Wall || scene.bc[k] == Bc::Slip,
    ctx_.noslip[k] = scene.bc[k] == Bc::Wall;
  ctx_.scene = &scene, ctx_.P = &P_, ctx_.kernel = kernel_obj_.get(), ctx_.nl = &nl_;
  ctx_.V = ex_ * ey_, ctx_.eta2 = 0.01 * h_ * h_, ctx_.dx = ex_;
  // Without an ambient fluid nothing is removed: the default is then full (reduced would be the same).
  if (scene.Void() && !buoyancy_set_) buoyancy_ = 1;
  // A pull between particles (p_a + p_b < 0 in eqs. 8-9) pairs them up, and where a plunging jet closes
  // onto the bed the PPE puts -4e4 Pa next to +1.3e5 Pa: the ISPH dam break through its overturning wave
  // reached 34 m/s at t = 1 s with the pull kept, 3.4 m/s with it clipped (dx 4 mm).
  if (!negp_set_) negp_ = scene.Void() && grad_ != 0 ? 1 : 0;
  DcCheckInput(
      negp_ == 0 || scene.Void(),
      "option -sph_negative_pressure clip: needs a void ambient (-ambient_rho 0), where the pressure "
      "is absolute");
  DcCheckInput(negp_ == 0 || grad_ != 0,
               "option -sph_negative_pressure clip: the difference gradient has no pull to clip; use "
               "-sph_pressure_gradient colagrossi or symmetric");
  // Two phases far apart in density under gravity (measured on the seiche, bench/README): at the ratio 10 the
  // defaults hold (+1.2 % of Lamb's period); at 100 and 1000 only g on every particle without shifting does
  // (-0.2 % / -1.6 %), as the paper runs it: the stratified buoyancy gives a light particle among heavy ones
  // (rho_ref / rho_a - 1) g, which the pair-mean pressure gradient cannot balance, and shifting feeds the
  // interface's noise until the step collapses.
  const double rho_ratio = scene.Void() ? 1.0 : scene.dense.rho / scene.ambient.rho; // > 1 (scene check)
  if (gravity_ && scene.TwoPhase() && rho_ratio >= 30 && (buoyancy_ != 1 || shift_ > 0)) {
    char ratio[32], shift[32]; // PetscPrintf writes %g as "2."
    std::snprintf(ratio, sizeof ratio, "%.4g", rho_ratio);
    std::snprintf(shift, sizeof shift, "%g", (double)shift_);
    PetscCall(
        PetscPrintf(PETSC_COMM_WORLD,
                    "dcflow: warning: density ratio %s under gravity with -sph_buoyancy %s -sph_shift %s: "
                    "measured unstable from the ratio 100 on; add -options_file "
                    "petsc_options/methods/sph_large_ratio.opts (-sph_buoyancy full -sph_shift 0), or for "
                    "water under air -ambient_rho 0, a free surface (a dam break through air particles "
                    "collapses even so: bench/README)\n",
                    ratio, buoyancy_names[buoyancy_], shift));
  }
  ctx_.rho_ref = buoyancy_ == 0 && !scene.Void() ? scene.ambient.rho : 0.0;
  if (buoyancy_ == 2) {
    DcCheckInput(!scene.Void(), "option -sph_buoyancy stratified: needs an ambient fluid (-ambient_rho > 0)");
    // The initial horizontal-mean density in bins of a quarter spacing, sampled on 8 points per spacing (a
    // single fluid has no dense region: the ambient's density throughout).
    const PetscInt nb = 4 * ny_, nsx = 8 * nx_;
    ctx_.bg_dy = scene.ly / nb;
    ctx_.rho_bg.assign(nb, 0.0);
    for (PetscInt k = 0; k < nb; ++k) {
      double f = 0;
      for (PetscInt i = 0; i < nsx; ++i)
        f += scene.InDense((i + 0.5) * scene.lx / nsx, (k + 0.5) * ctx_.bg_dy) ? 1.0 : 0.0;
      f /= nsx;
      ctx_.rho_bg[k] = f * scene.dense.rho + (1 - f) * scene.ambient.rho;
    }
  }
  PetscCall(LogEvent("NbrSearch", &ev_nbr_));
  PetscCall(LogEvent("Continuity", &ev_cont_));
  PetscCall(LogEvent("PressureGrad", &ev_grad_));

  // Every rank lays out the same global list (ids in lattice order) and keeps what lies in its columns.
  const PetscInt L = layers_;
  const PetscInt ny_top = scene.bc[Top] == Bc::Open ? ny + ny / 2 : ny; // side walls rise above an open top
  struct Seed {
    double x, y;
    PetscInt kind, phase;
  };
  std::vector<Seed> seeds;
  const bool two = scene.TwoPhase() && !scene.Void();
  for (PetscInt j = -L; j < ny_top + L; ++j)
    for (PetscInt i = -L; i < nx + L; ++i) {
      const double x = (i + 0.5) * ex_, y = (j + 0.5) * ey_;
      const bool in = i >= 0 && i < nx && j >= 0 && j < ny;
      if (in) {
        const bool dense = scene.InDense(x, y);
        if (scene.Void() && !dense) continue;
        seeds.push_back({x, y, FluidParticle, (two || scene.Void()) ? (dense ? 0 : 1) : 1});
        if (scene.Void()) seeds.back().phase = 0;
        continue;
      }
      // Wall band: every side the point lies beyond must be a wall; the kind is the side it is farthest past.
      // Above the box: the top wall's L rows with their corner blocks, or under an open top the side walls
      // alone, rising to ny_top (before 2026-12-15 a closed top's two corner blocks were left out: the fluid
      // particle in a top corner saw a quarter of its support empty and was driven into the corner at
      // 0.2-0.4 m/s, reflected by the wall guard every step, in every closed box).
      const bool bl = i < 0, br = i >= nx, bb = j < 0, bt = j >= ny;
      if ((bl && !ctx_.wall[Left]) || (br && !ctx_.wall[Right]) || (bb && !ctx_.wall[Bottom])) continue;
      if (bt && (ctx_.wall[Top] ? j >= ny + L : !(bl || br) || j >= ny_top)) continue;
      const bool top_wall = bt && ctx_.wall[Top];
      const double pastx = bl ? -x : (br ? x - scene.lx : -1),
                   pasty = bb ? -y : (top_wall ? y - scene.ly : -1);
      const PetscInt kind = pasty >= pastx ? (bb ? WallBottom : WallTop) : (bl ? WallLeft : WallRight);
      const double xc = std::clamp(x, 0.5 * ex_, scene.lx - 0.5 * ex_),
                   yc = std::clamp(y, 0.5 * ey_, scene.ly - 0.5 * ey_);
      seeds.push_back({x, y, kind, two ? (scene.InDense(xc, yc) ? 0 : 1) : (scene.Void() ? 0 : 1)});
    }
  const double top = scene.bc[Top] == Bc::Open ? 2 * scene.ly + (L + 1) * ey_ : scene.ly + (L + 1) * ey_;
  P_.box = {-(L + 1) * ex_, -(L + 1) * ey_, scene.lx + (L + 1) * ex_, top};
  if (periodic_) {
    P_.period = scene.lx;
    DcCheckInput(
        scene.lx > 2 * Radius(),
        "option -domain_lx %.6g: a periodic box must be longer than twice the neighbour search radius "
        "%.4g m (-sph_dx %.6g)",
        (double)scene.lx, 2 * Radius(), (double)dx_);
  }
  std::vector<double> all_x(seeds.size());
  for (size_t k = 0; k < seeds.size(); ++k) all_x[k] = seeds[k].x;
  PetscCall(P_.Create(PETSC_COMM_WORLD, P_.box, Radius(), all_x));
  PetscInt n = 0;
  for (const auto &s : seeds)
    if (P_.InMyColumns(s.x)) ++n;
  P_.SetOwned(n);
  n = 0;
  for (size_t k = 0; k < seeds.size(); ++k) {
    const auto &s = seeds[k];
    if (!P_.InMyColumns(s.x)) continue;
    P_.x[n] = s.x, P_.y[n] = s.y, P_.kind[n] = s.kind, P_.phase[n] = s.phase, P_.gid[n] = (PetscInt)k;
    P_.u[n] = P_.v[n] = 0;
    if (s.kind == FluidParticle && scene.initial_flow == Scene::InitialFlow::TaylorGreen) {
      const double k0 = M_PI / scene.lx;
      P_.u[n] = scene.initial_u0 * std::sin(k0 * s.x) * std::cos(k0 * s.y);
      P_.v[n] = -scene.initial_u0 * std::cos(k0 * s.x) * std::sin(k0 * s.y);
    }
    ++n;
  }
  n_fluid_ = n_wall_ = 0;
  for (const auto &s : seeds) ++(s.kind == FluidParticle ? n_fluid_ : n_wall_);
  DcCheckInput(n_fluid_ > 0, "options -dense_region / -sph_dx %.6g: no fluid particle in the box",
               (double)dx_);
  // The hydrostatic pressure as the first guess of the pressure solve (the explicit iteration needs it).
  double lvl[2] = {0, 0}, glvl[2];
  for (PetscInt a = 0; a < P_.n_own; ++a) {
    P_.p[a] = Hydrostatic(P_.x[a], P_.y[a]);
    if (P_.kind[a] == FluidParticle) lvl[0] += P_.p[a], lvl[1] += 1;
  }
  PetscCallMPI(MPI_Allreduce(lvl, glvl, 2, MPI_DOUBLE, MPI_SUM, PETSC_COMM_WORLD));
  p_level_ = glvl[0] / std::max(1.0, glvl[1]);
  bool ok;
  std::string what;
  PetscCall(Rebuild(&ok, &what));
  DcCheckInput(ok, "initial particles: %s", what.c_str());
  // Set the PPE solver up on the initial configuration (reads every ppe_ option now).
  sys_.offset.assign(P_.n_own + 1, 0);
  sys_.diag.assign(P_.n_own, 1.0);
  sys_.rhs.assign(P_.n_own, 0.0);
  sys_.dirichlet.assign(P_.n_all, RowSolved);
  sys_.fixed.assign(P_.n_all, 0.0);
  sys_.col.clear(), sys_.coef.clear();
  PetscCall(ppe_.SetUp(P_, sys_));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SphMethod::Constants() {
  PetscFunctionBeginUser;
  const Scene &s = *scene_;
  const PetscInt n = P_.n_all;
  ctx_.rho0.resize(n), ctx_.mass.resize(n), ctx_.mu.resize(n);
  for (PetscInt a = 0; a < n; ++a) {
    const Fluid &f = P_.phase[a] == 0 ? s.dense : s.ambient;
    ctx_.rho0[a] = f.rho, ctx_.mass[a] = f.rho * ctx_.V, ctx_.mu[a] = viscosity_ ? f.Mu() : 0.0;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SphMethod::Rebuild(bool *ok, std::string *what) {
  PetscFunctionBeginUser;
  P_.SetOwned(P_.n_own); // drop the ghosts: the owned state is what migrates
  PetscCall(P_.Migrate(ok, what));
  if (!*ok) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(BuildLists());
  PetscFunctionReturn(PETSC_SUCCESS);
}

// The halo, the neighbour lists and the wall partners of the owned particles where they are now.
PetscErrorCode SphMethod::BuildLists() {
  PetscFunctionBeginUser;
  PetscCall(P_.BuildHalo(Radius()));
  PetscCall(Constants());
  PetscCall(PetscLogEventBegin(ev_nbr_, 0, 0, 0, 0));
  BuildNeighbours(P_.x, P_.y, (int)P_.n_own, Radius(), P_.box.x0, P_.box.y0, P_.box.x1, P_.box.y1, &nl_);
  PetscCall(PetscLogEventEnd(ev_nbr_, 0, 0, 0, 0));
  // Partners of the outer wall layers: the first-layer wall particle at the position clamped to the band next
  // to the fluid box (owned or ghost: within two spacings, so inside the halo).
  {
    const PetscInt nx = nx_, ny = ny_, W = nx + 2 * layers_ + 2;
    auto key = [&](PetscInt i, PetscInt j) { return (j + layers_ + 1) * W + (i + layers_ + 1); };
    std::unordered_map<PetscInt, PetscInt> at;
    std::vector<std::pair<PetscInt, PetscInt>> ij(P_.n_all, {0, 0});
    for (PetscInt a = 0; a < P_.n_all; ++a)
      if (P_.kind[a] != FluidParticle) {
        ij[a] = {(PetscInt)std::lround(P_.x[a] / ex_ - 0.5), (PetscInt)std::lround(P_.y[a] / ey_ - 0.5)};
        // A periodic ghost lies up to the search radius beyond the ends: outside the key's range, and never a
        // partner (partners share their column).
        if (ij[a].first < -layers_ - 1 || ij[a].first > nx + layers_) continue;
        at.emplace(key(ij[a].first, ij[a].second), a);
      }
    partner_.assign(P_.n_all, -1);
    for (PetscInt a = 0; a < P_.n_own; ++a) {
      if (P_.kind[a] == FluidParticle) continue;
      // (under an open top the side walls' rows above the box are their own first layer's)
      const PetscInt i = ij[a].first, j = ij[a].second, ic = std::clamp<PetscInt>(i, -1, nx),
                     jc = ctx_.wall[Top] ? std::clamp<PetscInt>(j, -1, ny) : std::max<PetscInt>(j, -1);
      if (ic == i && jc == j) continue; // the first layer solves the PPE
      auto it = at.find(key(ic, jc));
      PetscCheck(it != at.end(), PETSC_COMM_SELF, PETSC_ERR_PLIB,
                 "wall particle %lld: no first-layer partner", (long long)P_.gid[a]);
      partner_[a] = it->second;
    }
  }
  xb_.assign(P_.x.begin(), P_.x.begin() + P_.n_own);
  yb_.assign(P_.y.begin(), P_.y.begin() + P_.n_own);
  for (auto *f : {&us_, &vs_, &xs_, &ys_, &rhot_, &pn_, &un_, &vn_, &xn_, &yn_}) f->assign(P_.n_all, 0.0);
  since_build_ = 0, rebuild_next_ = false, ++rebuilds_;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SphMethod::MaxDisplacement(const std::vector<double> &x, const std::vector<double> &y,
                                          double *d) {
  PetscFunctionBeginUser;
  double m = 0;
  for (PetscInt a = 0; a < P_.n_own; ++a)
    m = std::max(m, (x[a] - xb_[a]) * (x[a] - xb_[a]) + (y[a] - yb_[a]) * (y[a] - yb_[a]));
  m = std::sqrt(m);
  PetscCallMPI(MPI_Allreduce(&m, d, 1, MPI_DOUBLE, MPI_MAX, P_.comm));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SphMethod::StableDt(DtLimit *lim) {
  PetscFunctionBeginUser;
  double loc[2] = {0, 0}, g[2];
  for (PetscInt a = 0; a < P_.n_own; ++a)
    if (P_.kind[a] == FluidParticle) {
      loc[0] = std::max(loc[0], std::sqrt(P_.u[a] * P_.u[a] + P_.v[a] * P_.v[a]));
      loc[1] = std::max(loc[1], std::hypot(gravity_ ? GravityAcceleration(ctx_, a) : 0.0, ctx_.gx));
    }
  PetscCallMPI(MPI_Allreduce(loc, g, 2, MPI_DOUBLE, MPI_MAX, P_.comm));
  // The fastest gravity wave bounds what the flow reaches within a step from rest. Between two layers of
  // depths h1 (rho_1, below) and h2 (rho_2) the long wave runs at c^2 = g (rho_1 - rho_2) / (rho_1 / h1 +
  // rho_2 / h2) <= g H |rho_d - rho_a| / max(rho_d, rho_a): the heavy fluid's reduced gravity, not g' of the
  // scales (on rho_a), which for water under air is 800 g and held the step ~30x below the water's own.
  double wave = 0;
  if (gravity_ && scene_->gprime != 0) { // two fluids, or one under void (g' = 0 otherwise)
    const double rho_d = scene_->dense.rho, rho_a = scene_->Void() ? 0.0 : scene_->ambient.rho;
    wave =
        std::sqrt(std::fabs(scene_->gravity) * scene_->H * std::fabs(rho_d - rho_a) / std::max(rho_d, rho_a));
  }
  const double speed = std::max(g[0], wave);
  if (speed > 0) lim->Min(cfl_ * h_ / speed, g[0] >= wave ? "cfl" : "wave");
  // A step must not carry a particle past half the skin, or the lists built at its start can miss pairs (at
  // Courant 0.4 with a skin of one spacing the fastest particle moved 0.52 spacings a step, and every step
  // was predicted twice for nothing: the list rebuilt from the same positions could not cover it either).
  if (skin_ > 0 && speed > 0) lim->Min(0.5 * skin_ * ex_ / (1.25 * speed), "skin");
  if (acc_max_ > 0) lim->Min(0.25 * std::sqrt(h_ / acc_max_), "force");
  body_max_ = g[1]; // the largest body force (the buoyancy under -sph_buoyancy reduced)
  if (g[1] > 0) lim->Min(0.25 * std::sqrt(h_ / g[1]), "gravity");
  if (surface_tension_) { // Brackbill et al. (1992): a capillary wave must not cross h in a step
    const double rho_m = 0.5 * (scene_->dense.rho + scene_->ambient.rho);
    lim->Min(0.25 * std::sqrt(rho_m * h_ * h_ * h_ / (2 * M_PI * scene_->sigma)), "capillary");
  }
  if (viscosity_) {
    const double nu = std::max(
        std::max(scene_->dense.nu, scene_->Void() ? 0.0 : scene_->ambient.nu) + nut_max_, nu_wall_max_);
    if (nu > 0) lim->Min(0.125 * h_ * h_ / nu, "viscous");
  }
  dt_stable_ = lim->dt < PETSC_MAX_REAL ? lim->dt : 0.1 * h_; // -sph_residual_time auto under a fixed -dt
  if (dt_prev_ > 0) lim->Min(growth_ * dt_prev_, "growth");
  if (!(lim->dt < PETSC_MAX_REAL)) lim->Min(0.1 * h_, "start"); // nothing moves and nothing acts
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SphMethod::CheckNeighbours() {
  PetscFunctionBeginUser;
  // Brute-force pairs inside the support at x~ against the lists.
  NeighbourList fresh;
  BuildNeighbours(xs_, ys_, (int)P_.n_own, kernel_obj_->Support(), P_.box.x0 - 1, P_.box.y0 - 1,
                  P_.box.x1 + 1, P_.box.y1 + 1, &fresh);
  PetscInt miss = 0;
  for (PetscInt a = 0; a < P_.n_own; ++a) {
    std::set<int> have(nl_.index.begin() + nl_.offset[a], nl_.index.begin() + nl_.offset[a + 1]);
    for (int k = fresh.offset[a]; k < fresh.offset[a + 1]; ++k) miss += have.count(fresh.index[k]) ? 0 : 1;
  }
  PetscInt gm;
  PetscCallMPI(MPI_Allreduce(&miss, &gm, 1, MPIU_INT, MPI_SUM, P_.comm));
  missed_ += gm;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SphMethod::Step(PetscReal t, PetscReal dt, StepResult *res) {
  PetscFunctionBeginUser;
  const double support = kernel_obj_->Support(), half_skin = 0.5 * skin_ * ex_;
  const Kernel &K = *kernel_obj_;
  const double V = ctx_.V;
  bool ok = true;
  std::string what;
  // 0. Neighbours: rebuild when due, or when the step could carry a particle past half the skin.
  {
    double umax = 0, gumax, disp;
    for (PetscInt a = 0; a < P_.n_own; ++a)
      umax = std::max(umax, std::sqrt(P_.u[a] * P_.u[a] + P_.v[a] * P_.v[a]));
    PetscCallMPI(MPI_Allreduce(&umax, &gumax, 1, MPI_DOUBLE, MPI_MAX, P_.comm));
    PetscCall(MaxDisplacement(P_.x, P_.y, &disp));
    const double reach = disp + 1.25 * dt * (gumax + (body_max_ + acc_max_) * dt);
    if (rebuild_next_ || since_build_ >= search_every_ || reach > half_skin) PetscCall(Rebuild(&ok, &what));
    if (!ok) {
      res->ok = false, res->what = what;
      PetscFunctionReturn(PETSC_SUCCESS);
    }
  }
  for (int attempt = 0;; ++attempt) {
    const PetscInt N = P_.n_all, n = P_.n_own;
    // 1. Predict (eqs. 1-4).
    for (PetscInt a = 0; a < N; ++a) {
      const bool fl = P_.kind[a] == FluidParticle;
      us_[a] = fl ? P_.u[a] : 0.0, vs_[a] = fl ? P_.v[a] : 0.0;
    }
    if (gravity_ || ctx_.gx != 0) PetscCall(GravityPredict(ctx_, dt, us_, vs_));
    if (viscosity_) {
      double nuw = 0;
      PetscCall(P_.Refresh(us_, vs_));
      if (sgs_ == 1) { // the eddy viscosity from the velocities at step n, added to mu for this step
        PetscLogEvent ev;
        PetscCall(LogEvent("SGSModel", &ev));
        PetscCall(PetscLogEventBegin(ev, 0, 0, 0, 0));
        nut_.assign(N, 0.0);
        BuildSupportPairs(ctx_, &sp_);
        PetscCall(SpsEddyViscosity(ctx_, sgs_cs_, P_.u, P_.v, nut_, &sp_));
        PetscCall(P_.Refresh(nut_));
        double loc = 0;
        for (PetscInt a = 0; a < n; ++a) loc = std::max(loc, nut_[a]);
        PetscCallMPI(MPI_Allreduce(&loc, &nut_max_, 1, MPI_DOUBLE, MPI_MAX, P_.comm));
        PetscCall(PetscLogEventEnd(ev, 0, 0, 0, 0));
        PetscCall(ViscosityPredict(ctx_, dt, us_, vs_, &nut_, &sp_, wallfn_ ? &nuw : nullptr));
      } else
        PetscCall(ViscosityPredict(ctx_, dt, us_, vs_, nullptr, nullptr, wallfn_ ? &nuw : nullptr));
      if (wallfn_) PetscCallMPI(MPI_Allreduce(&nuw, &nu_wall_max_, 1, MPI_DOUBLE, MPI_MAX, P_.comm));
    }
    if (surface_tension_) PetscCall(SurfaceTensionPredict(ctx_, scene_->sigma, dt, us_, vs_, st_));
    for (PetscInt a = 0; a < n; ++a) xs_[a] = P_.x[a] + dt * us_[a], ys_[a] = P_.y[a] + dt * vs_[a];
    double disp;
    PetscCall(MaxDisplacement(xs_, ys_, &disp));
    if (disp <= half_skin) break;
    if (attempt > 0 || since_build_ == 0) {
      // Lists built from this step's start cannot cover it (a fixed -dt, or an acceleration the step bound
      // did not foresee): go on, warn once, count it.
      ++skin_exceeded_;
      if (!skin_warned_) {
        skin_warned_ = true;
        char moved[32], skin[32]; // PetscPrintf writes %g as "2."
        std::snprintf(moved, sizeof moved, "%.3g", disp / ex_);
        std::snprintf(skin, sizeof skin, "%g", (double)skin_);
        PetscCall(
            PetscPrintf(P_.comm,
                        "dcflow: warning: a step moved a particle %s spacings, more than half the "
                        "neighbour skin (-sph_skin %s): pairs may be missed; raise -sph_skin or shorten "
                        "the step (all such steps are counted in summary.json: sph_skin_exceeded)\n",
                        moved, skin));
      }
      break;
    }
    PetscCall(Rebuild(&ok, &what)); // the estimate above missed an acceleration: rebuild and redo
    if (!ok) {
      res->ok = false, res->what = what;
      PetscFunctionReturn(PETSC_SUCCESS);
    }
  }
  const PetscInt N = P_.n_all, n = P_.n_own; // after any rebuild
  PetscCall(P_.Refresh(us_, vs_));
  PetscCall(P_.RefreshPositions(xs_, ys_));
  if (check_nbrs_) PetscCall(CheckNeighbours());

  // 2. Continuity (eq. 5) and the free surface, at x~; the pair geometry is kept for steps 3 and 4.
  PetscCall(PetscLogEventBegin(ev_cont_, 0, 0, 0, 0));
  const size_t npairs = nl_.index.size();
  pairF_.resize(npairs), pairGx_.resize(npairs), pairGy_.resize(npairs);
  // The pairs inside the support at x~ (pairF_ != 0), in list order: the later sums of this step walk these
  // only, not the skin's (at a skin of one spacing half the list; the same sums to the bit).
  act_off_.assign(n + 1, 0), act_k_.clear();
  std::vector<double> src(n);
  sys_.dirichlet.assign(N, RowSolved);
  double rho_err = 0;
  PetscInt nsurf = 0;
  const Scene &sc = *scene_;
  // -sph_residual_time tau > dt: of the divergence the start-of-step velocity u^n has at x~ (the last
  // projection's residual), the PPE removes the part dt / tau this step, the rest of div u~ (this step's
  // forces) whole.
  const double tau = residual_time_ >= 0 ? residual_time_ : (fixed_dt_ ? dt_stable_ : 0.0);
  const double keep = tau > dt ? 1 - dt / tau : 0.0;
  for (PetscInt a = 0; a < n; ++a) {
    double div = 0, divr = 0, divn = 0;
    const bool fluid_a = P_.kind[a] == FluidParticle;
    // The free surface is found from div r over the fluid and its mirror images in the walls next to it (not
    // the wall particles themselves: a wall above the water line would hide the surface at the wall).
    const double xa = xs_[a], ya = ys_[a];
    const int mx = ctx_.wall[Left] && xa < support ? 1 : (ctx_.wall[Right] && sc.lx - xa < support ? 2 : 0);
    const int my = ctx_.wall[Bottom] && ya < support ? 1 : (ctx_.wall[Top] && sc.ly - ya < support ? 2 : 0);
    auto image = [&](double xb, double yb) {
      const double xab = xa - xb, yab = ya - yb, r2 = xab * xab + yab * yab;
      if (r2 >= support * support) return;
      double gx, gy;
      K.Grad(xab, yab, &gx, &gy);
      divr -= V * (xab * gx + yab * gy);
    };
    auto images = [&](double xb, double yb) { // of a fluid particle in the one or two walls next to a
      const double xm = mx == 1 ? -xb : 2 * sc.lx - xb, ym = my == 1 ? -yb : 2 * sc.ly - yb;
      if (mx) image(xm, yb);
      if (my) image(xb, ym);
      if (mx && my) image(xm, ym);
    };
    if (free_surface_ && fluid_a) images(xa, ya); // the particle's own
    for (int k = nl_.offset[a]; k < nl_.offset[a + 1]; ++k) {
      const int b = nl_.index[k];
      const double xab = xs_[a] - xs_[b], yab = ys_[a] - ys_[b], r2 = xab * xab + yab * yab;
      double gx = 0, gy = 0;
      if (r2 < support * support) K.Grad(xab, yab, &gx, &gy);
      pairGx_[k] = gx, pairGy_[k] = gy, pairF_[k] = (xab * gx + yab * gy) / (r2 + ctx_.eta2);
      if (pairF_[k] != 0) act_k_.push_back(k);
      // Under -sph_wall_pressure neumann the walls enter through the Neumann condition of step 3 instead.
      if (wallp_ == 1 || P_.kind[b] == FluidParticle) {
        div += V * ((us_[a] - us_[b]) * gx + (vs_[a] - vs_[b]) * gy);
        if (keep > 0) divn += V * ((P_.u[a] - P_.u[b]) * gx + (P_.v[a] - P_.v[b]) * gy);
      }
      if (!free_surface_ || !fluid_a || P_.kind[b] != FluidParticle) continue;
      divr -= V * (xab * gx + yab * gy);
      images(xs_[b], ys_[b]);
    }
    act_off_[a + 1] = (int)act_k_.size();
    div -= keep * divn;
    rhot_[a] = ctx_.rho0[a] * (1 + dt * div);
    src[a] = -div / dt; // (rho0 - rho~) / (rho0 dt^2)
    rho_err = std::max(rho_err, std::fabs(dt * div));
    if (free_surface_ && fluid_a && divr < fs_thresh_) sys_.dirichlet[a] = RowSurface, ++nsurf;
  }
  PetscCall(P_.RefreshInt(sys_.dirichlet));
  // Walls: out of the fluid's reach, not in the system; next to free-surface fluid only (a wall above the
  // water line), p = 0 like the surface; otherwise the first layer solves the PPE and the outer layers are
  // given.
  for (PetscInt a = 0; a < n; ++a) {
    if (P_.kind[a] == FluidParticle) continue;
    bool fluid = false, interior = false;
    for (int j = act_off_[a]; j < act_off_[a + 1]; ++j) { // the pairs inside the support
      const int k = act_k_[j], b = nl_.index[k];
      if (P_.kind[b] != FluidParticle) continue;
      fluid = true, interior |= sys_.dirichlet[b] == RowSolved;
    }
    sys_.dirichlet[a] = !fluid || wallp_ == 0
                            ? RowOutside
                            : (!interior ? RowSurface : (partner_[a] >= 0 ? RowGiven : RowSolved));
  }
  // Pressures of the Dirichlet particles: 0 on the free surface; on an outer wall layer the last step's
  // pressure of its partner in the first layer plus the hydrostatic difference (the outer layers' own SPH
  // Laplacian is cut by the end of the wall, so they do not solve the PPE: Shao & Lo 2003's dummy particles).
  sys_.fixed.assign(N, 0.0);
  for (PetscInt a = 0; a < n; ++a)
    if (sys_.dirichlet[a] == RowGiven) {
      const PetscInt q = partner_[a];
      sys_.fixed[a] =
          P_.p[q] +
          (gravity_ ? scene_->gravity * (ctx_.rho0[a] - ctx_.RhoRef(P_.y[a])) * (P_.y[q] - P_.y[a]) : 0.0);
    }
  // A closed box under Neumann walls has no Dirichlet row: the pressure is fixed up to a constant. One
  // particle (the lowest id) is pinned at 0 and the right-hand side made consistent, which keeps the system
  // nonsingular for AMG (BoomerAMG with the constant null space gave CG an indefinite preconditioner); the
  // level is set after the solve.
  bool pinned = false;
  if (wallp_ == 0) {
    PetscInt nd = 0, gnd;
    for (PetscInt a = 0; a < n; ++a) nd += sys_.dirichlet[a] == RowSurface || sys_.dirichlet[a] == RowGiven;
    PetscCallMPI(MPI_Allreduce(&nd, &gnd, 1, MPIU_INT, MPI_SUM, P_.comm));
    if (gnd == 0) {
      PetscInt lo = PETSC_MAX_INT, glo;
      for (PetscInt a = 0; a < n; ++a)
        if (P_.kind[a] == FluidParticle && sys_.dirichlet[a] == RowSolved) lo = std::min(lo, P_.gid[a]);
      PetscCallMPI(MPI_Allreduce(&lo, &glo, 1, MPIU_INT, MPI_MIN, P_.comm));
      for (PetscInt a = 0; a < n; ++a)
        if (P_.gid[a] == glo && P_.kind[a] == FluidParticle) sys_.dirichlet[a] = RowGiven;
      pinned = glo != PETSC_MAX_INT;
    }
  }
  PetscCall(P_.Refresh(rhot_));
  PetscCall(P_.Refresh(sys_.fixed));
  PetscCall(P_.RefreshInt(sys_.dirichlet));
  if (lapcorr_ || (grad_ == 0 && correct_)) {
    corr_.assign(4 * n, 0.0), corr_det_.assign(n, 0.0);
    for (PetscInt a = 0; a < n; ++a) {
      double m[4] = {0, 0, 0, 0}, *L = &corr_[4 * a];
      for (int j = act_off_[a]; j < act_off_[a + 1]; ++j) { // the pairs inside the support
        const int k = act_k_[j], b = nl_.index[k];
        const double dxb = xs_[b] - xs_[a], dyb = ys_[b] - ys_[a];
        m[0] += V * pairGx_[k] * dxb, m[1] += V * pairGx_[k] * dyb;
        m[2] += V * pairGy_[k] * dxb, m[3] += V * pairGy_[k] * dyb;
      }
      const double det = m[0] * m[3] - m[1] * m[2];
      corr_det_[a] = det;
      // A support cut in half by the free surface has det ~0.39: corrected too (with 0.4 the surface row of a
      // tank fell at g / 2).
      if (det > 0.1)
        L[0] = m[3] / det, L[1] = -m[1] / det, L[2] = -m[2] / det, L[3] = m[0] / det;
      else
        L[0] = 1, L[3] = 1;
    }
  }
  PetscCall(PetscLogEventEnd(ev_cont_, 0, 0, 0, 0));

  // 3. Pressure (eqs. 6-7): rows scaled by -m_a, symmetric coefficients with the reference densities.
  sys_.offset.assign(n + 1, 0);
  sys_.col.clear(), sys_.coef.clear();
  sys_.diag.assign(n, 0), sys_.rhs.assign(n, 0);
  for (PetscInt a = 0; a < n; ++a) {
    if (sys_.dirichlet[a]) {
      sys_.offset[a + 1] = (PetscInt)sys_.col.size();
      continue;
    }
    // Rows scaled by -m_a (eq. 7 times the particle's mass, symmetric), or under -sph_pair_density mean by
    // -V rho_row, i.e. by s_a = rho_row / rho0_a more (1 in the dense phase and in a single fluid, which is
    // unchanged to the bit), which keeps the matrix symmetric with the pair density between two phases.
    const double sa = pair_rho_ ? rho_row_ / ctx_.rho0[a] : 1.0;
    double D = 0, rhs = -ctx_.mass[a] * src[a] * sa;
    // The pair coefficient of the Laplacian (0: not in the sum) for a pair inside the support (the act_ lists
    // hold only those, pairF_ != 0); a Neumann wall neighbour is a's mirror.
    auto pairC = [&](int k, int b, bool *mirror) {
      *mirror = wallp_ == 0 && P_.kind[b] != FluidParticle;
      if (*mirror) return -2 * V * V * pairF_[k] * sa;
      if (sys_.dirichlet[b] == RowOutside) return 0.0;
      if (pair_rho_ && ctx_.rho0[a] != ctx_.rho0[b]) return -2 * V * V * rho_row_ / PairRho(a, b) * pairF_[k];
      const double rs = ctx_.rho0[a] + ctx_.rho0[b];
      return -8 * ctx_.mass[a] * ctx_.mass[b] / (rs * rs) * pairF_[k] * sa;
    };
    // -sph_laplacian_correction: C_ab -> C_ab - M_a . G_ab with M_a = sum_b C_ab (x_b - x_a) and G_ab the
    // corrected gradient weights V L_a grad W_ab, so that the row is exact for a linear pressure also where
    // the support is cut (next to the free surface); on a full lattice M_a = 0 and the row is eq. 7's.
    double M[2] = {0, 0};
    const double *Lc = lapcorr_ ? &corr_[4 * a] : nullptr;
    auto weight = [&](int k) { // M_a . G_ab
      return V * (M[0] * (Lc[0] * pairGx_[k] + Lc[1] * pairGy_[k]) +
                  M[1] * (Lc[2] * pairGx_[k] + Lc[3] * pairGy_[k]));
    };
    if (lapcorr_) {
      for (int j = act_off_[a]; j < act_off_[a + 1]; ++j) { // the pairs inside the support
        const int k = act_k_[j];
        const int b = nl_.index[k];
        bool mirror;
        const double C = pairC(k, b, &mirror);
        M[0] += C * (xs_[b] - xs_[a]), M[1] += C * (ys_[b] - ys_[a]);
      }
      // Only where the support is mostly there (det >= 0.7; the second row under a flat surface has 0.90, the
      // surface row 0.39): a particle of the surface that the div r test missed keeps eq. 7's row (corrected,
      // a dam break at dx = 2 mm blew up at t = 0.15 s). Interior rows are corrected too: the predicted
      // positions are not a lattice (with the correction next to the surface and the walls only, the tank
      // grew a mode after 1.4 s).
      if (corr_det_[a] < 0.7) M[0] = M[1] = 0;
      // Only a moderate correction: a row whose couplings would change by more than
      // -sph_laplacian_correction_limit (or turn negative) is left as eq. 7's (unlimited, a dam break at dx =
      // 4 mm blew up at t = 0.1 s).
      double dsum = 0, csum = 0;
      for (int j = act_off_[a]; j < act_off_[a + 1]; ++j) { // the pairs inside the support
        const int k = act_k_[j];
        bool mirror;
        const double C = pairC(k, nl_.index[k], &mirror);
        if (C == 0) continue;
        const double w = weight(k);
        dsum += std::fabs(w), csum += C;
        if (C - w < 0) dsum = 1e300;
      }
      if (dsum > lapcorr_limit_ * csum) M[0] = M[1] = 0;
    }
    for (int j = act_off_[a]; j < act_off_[a + 1]; ++j) { // the pairs inside the support
      const int k = act_k_[j];
      const int b = nl_.index[k];
      bool mirror;
      double C = pairC(k, b, &mirror);
      if (C == 0) continue;
      if (lapcorr_) C -= weight(k);
      if (mirror) { // Neumann wall: p_b = p_a + WallJump: C (p_a - p_b) is known, on the right
        rhs += C * WallJump(a, b, dt);
        continue;
      }
      D += C;
      if (!sys_.dirichlet[b])
        sys_.col.push_back(b), sys_.coef.push_back(C);
      else
        rhs += C * sys_.fixed[b];
    }
    sys_.diag[a] = D;
    sys_.rhs[a] = rhs;
    sys_.offset[a + 1] = (PetscInt)sys_.col.size();
  }
  // Dirichlet rows (and any particle without neighbours): the identity, scaled like a typical row.
  {
    double dl = 0, dg;
    for (PetscInt a = 0; a < n; ++a) dl = std::max(dl, sys_.diag[a]);
    PetscCallMPI(MPI_Allreduce(&dl, &dg, 1, MPI_DOUBLE, MPI_MAX, P_.comm));
    PetscInt nd = 0, gnd;
    for (PetscInt a = 0; a < n; ++a)
      if (!sys_.dirichlet[a] && sys_.diag[a] <= 0) sys_.dirichlet[a] = RowSurface; // isolated: p = 0
    PetscCall(P_.RefreshInt(sys_.dirichlet));
    for (PetscInt a = 0; a < n; ++a)
      if (sys_.dirichlet[a]) {
        sys_.diag[a] = dg > 0 ? dg : 1.0, sys_.rhs[a] = sys_.diag[a] * sys_.fixed[a];
        nd += sys_.dirichlet[a] != RowOutside ? 1 : 0;
      }
    PetscCallMPI(MPI_Allreduce(&nd, &gnd, 1, MPIU_INT, MPI_SUM, P_.comm));
    sys_.singular = gnd == 0;
    if (pinned) PetscCall(RemoveSolvedMean(P_.comm, sys_, n, sys_.rhs.data())); // consistent
  }
  std::copy(P_.p.begin(), P_.p.end(), pn_.begin());
  PetscInt its = 0;
  double residual = 0;
  PetscCall(ppe_.Solve(P_, sys_, pn_, &its, &residual, &ok, &what));
  res->ppe_iterations = its;
  if (!ok) {
    res->ok = false, res->what = what;
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  if (sys_.singular || pinned || (relevel_ && !free_surface_)) {
    // A closed box fixes the pressure up to a constant, which the forms with p_a + p_b feel: keep the mean
    // fluid pressure at its hydrostatic value at the start. With dummy walls the outer layers hold the level
    // from one step to the next, and it drifts with the net compression of each step (2e-3 Pa in a Poiseuille
    // channel after 1 s, where it is p / (rho dx) = 0.04 m/s^2 against the drive of 1e-4: the flow stalled).
    // The outer wall layers (given rows) move with the rest: the pressure gradient reads them this step.
    auto levelled = [&](PetscInt a) {
      return sys_.dirichlet[a] == RowSolved || sys_.dirichlet[a] == RowGiven || P_.kind[a] == FluidParticle;
    };
    double loc[2] = {0, 0}, sum[2];
    for (PetscInt a = 0; a < n; ++a)
      if (P_.kind[a] == FluidParticle) loc[0] += pn_[a], loc[1] += 1;
    PetscCallMPI(MPI_Allreduce(loc, sum, 2, MPI_DOUBLE, MPI_SUM, P_.comm));
    const double shift = p_level_ - sum[0] / std::max(1.0, sum[1]);
    for (PetscInt a = 0; a < n; ++a)
      if (levelled(a)) pn_[a] += shift;
    PetscCall(P_.Refresh(pn_));
  }

  // 4. Correct (eqs. 8-11).
  PetscCall(PetscLogEventBegin(ev_grad_, 0, 0, 0, 0));
  double umax = 0, amax = 0;
  PetscInt cross = 0;
  for (PetscInt a = 0; a < n; ++a) {
    if (P_.kind[a] != FluidParticle) {
      un_[a] = vn_[a] = 0, xn_[a] = P_.x[a], yn_[a] = P_.y[a];
      continue;
    }
    // Kernel gradient correction (Bonet & Lok 1999) of the difference form: exact for a linear pressure, also
    // where the support is cut by the free surface.
    static const double identity[4] = {1, 0, 0, 1};
    const double *L = grad_ == 0 && correct_ ? &corr_[4 * a] : identity;
    double ax = 0, ay = 0;
    const double pa = negp_ == 1 ? std::max(pn_[a], 0.0) : pn_[a]; // -sph_negative_pressure
    for (int j = act_off_[a]; j < act_off_[a + 1]; ++j) {          // the pairs inside the support
      const int k = act_k_[j], b = nl_.index[k];
      const double gxk = L[0] * pairGx_[k] + L[1] * pairGy_[k], gyk = L[2] * pairGx_[k] + L[3] * pairGy_[k];
      const bool mirror = wallp_ == 0 && P_.kind[b] != FluidParticle;
      double pb = mirror ? pn_[a] + WallJump(a, b, dt) : pn_[b];
      const double rb = mirror ? rhot_[a] : rhot_[b], mb = mirror ? ctx_.mass[a] : ctx_.mass[b];
      if (negp_ == 1) pb = std::max(pb, 0.0);
      double c;
      if (grad_ == 0)
        c = V / rhot_[a] * (pb - pa) * (pair_rho_ && CrossPhase(a, b) ? ctx_.rho0[a] / PairRho(a, b) : 1.0);
      else if (grad_ == 1) {
        if (pair_rho_ && CrossPhase(a, b)) { // Hu & Adams 2006's pair pressure
          const double ra0 = ctx_.rho0[a], rb0 = ctx_.rho0[b];
          c = 2 * V / rhot_[a] * (rb0 * pa + ra0 * pb) / (ra0 + rb0);
        } else
          c = V / rhot_[a] * (pa + pb);
      } else
        c = mb * (pa / (rhot_[a] * rhot_[a]) + pb / (rb * rb));
      const double fx = -c * gxk, fy = -c * gyk;
      // Walls push only (paper section 5-1): in the forms with p_a + p_b a pull is a negative pressure,
      // dropped (the difference form has no such sign: it is the pressure gradient itself).
      if (grad_ != 0 && P_.kind[b] != FluidParticle && fx * (xs_[a] - xs_[b]) + fy * (ys_[a] - ys_[b]) < 0)
        continue;
      ax += fx, ay += fy;
    }
    un_[a] = us_[a] + dt * ax, vn_[a] = vs_[a] + dt * ay;
    xn_[a] = P_.x[a] + 0.5 * dt * (P_.u[a] + un_[a]);
    yn_[a] = P_.y[a] + 0.5 * dt * (P_.v[a] + vn_[a]);
    cross += WallGuard(a);
    umax = std::max(umax, std::sqrt(un_[a] * un_[a] + vn_[a] * vn_[a]));
    amax = std::max(amax, std::hypot(un_[a] - P_.u[a], vn_[a] - P_.v[a]) / dt);
  }
  // Particle shifting (Xu, Stansby & Laurence 2009; Lind et al. 2012, Fickian form): x += -D grad C with
  // D = A h |u| dt and grad C_a = sum_b V_b (1 + 0.2 (W_ab / W(dx))^4) grad_a W_ab (at x~). It keeps the
  // particles evenly spread, against the clumping and voids an ISPH projection builds up otherwise. Not at
  // the free surface, nor next to it (that would push particles out of the fluid). -sph_shift 0 is the
  // paper's.
  if (shift_ > 0) {
    const double w0 = K.W(ex_);
    for (PetscInt a = 0; a < n; ++a) {
      if (P_.kind[a] != FluidParticle || sys_.dirichlet[a]) continue;
      double cx = 0, cy = 0;
      bool near_surface = false;
      for (int j = act_off_[a]; j < act_off_[a + 1]; ++j) { // the pairs inside the support
        const int k = act_k_[j], b = nl_.index[k];
        near_surface |= sys_.dirichlet[b] == RowSurface && P_.kind[b] == FluidParticle;
        const double dxab = xs_[a] - xs_[b], dyab = ys_[a] - ys_[b];
        const double r = std::sqrt(dxab * dxab + dyab * dyab), q = K.W(r) / w0; // not hypot: 4 % of a step
        const double f = V * (1 + 0.2 * q * q * q * q);
        cx += f * pairGx_[k], cy += f * pairGy_[k];
      }
      if (near_surface) continue;
      const double D = shift_ * h_ * std::hypot(un_[a], vn_[a]) * dt;
      double sx = -D * cx, sy = -D * cy;
      const double len = std::hypot(sx, sy), cap = 0.1 * ex_;
      if (len > cap) sx *= cap / len, sy *= cap / len;
      // Never past a wall: a shift towards a wall covers at most half the particle's distance from it (the
      // guard above left it on the fluid side).
      if (ctx_.wall[Left]) sx = std::max(sx, -0.5 * xn_[a]);
      if (ctx_.wall[Right]) sx = std::min(sx, 0.5 * (sc.lx - xn_[a]));
      if (ctx_.wall[Bottom]) sy = std::max(sy, -0.5 * yn_[a]);
      if (ctx_.wall[Top]) sy = std::min(sy, 0.5 * (sc.ly - yn_[a]));
      xn_[a] += sx, yn_[a] += sy;
    }
  }
  PetscCall(PetscLogEventEnd(ev_grad_, 0, 0, 0, 0));

  // 5. Check, then commit.
  double loc[4] = {umax, rho_err, 0, amax}, glob[4];
  for (PetscInt a = 0; a < n; ++a)
    if (!std::isfinite(un_[a] + vn_[a] + pn_[a])) loc[2] = 1;
  PetscCallMPI(MPI_Allreduce(loc, glob, 4, MPI_DOUBLE, MPI_MAX, P_.comm));
  res->cfl = glob[0] * dt / h_;
  if (glob[2] > 0) {
    res->ok = false, res->what = "NaN in the particle velocity or pressure; try a smaller -dt or -sph_cfl";
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  if (res->cfl > cfl_max_) {
    char msg[256];
    PetscCall(
        PetscSNPrintf(msg, sizeof msg,
                      "CFL blow-up: Courant number %.3g > -sph_cfl_max %.3g with dt = %.3e s; use a smaller "
                      "-dt or drop -dt for the adaptive step",
                      res->cfl, (double)cfl_max_, (double)dt));
    res->ok = false, res->what = msg, res->cfl_blowup = true;
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscInt gcross, gsurf;
  PetscCallMPI(MPI_Allreduce(&cross, &gcross, 1, MPIU_INT, MPI_SUM, P_.comm));
  PetscCallMPI(MPI_Allreduce(&nsurf, &gsurf, 1, MPIU_INT, MPI_SUM, P_.comm));
  crossings_ += gcross, n_surface_ = gsurf, rho_err_ = glob[1], ppe_res_ = residual, acc_max_ = glob[3];
  for (PetscInt a = 0; a < n; ++a)
    P_.x[a] = xn_[a], P_.y[a] = yn_[a], P_.u[a] = un_[a], P_.v[a] = vn_[a], P_.p[a] = pn_[a];
  PetscCall(P_.RefreshPositions(P_.x, P_.y));
  PetscCall(P_.Refresh(P_.u, P_.v));
  PetscCall(P_.Refresh(P_.p));
  ++since_build_, dt_prev_ = dt;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SphMethod::Diagnose(Diagnostics *d) {
  PetscFunctionBeginUser;
  const Scene &s = *scene_;
  // Front (DESIGN.md): bins of two spacings along the floor strip (y < one spacing); a bin counts when the
  // dense particles fill more than half of its area, and the front is the edge (half a spacing ahead) of the
  // foremost dense particle of such a bin: at t = 0 exactly the edge of the initial column or lock.
  const double bw = 2 * ex_;
  const PetscInt nb = std::max<PetscInt>(1, (PetscInt)std::ceil(s.lx / bw));
  std::vector<double> cnt(2 * nb, 0), gcnt(2 * nb), bx(nb, -1e300), gbx(nb);
  // loc[2]: fluid particles beyond a wall (the step's guard and the shifting must leave none; issue 6).
  double loc[3] = {0, 0, 0}, sum[3], mx[4] = {-1e300, 0, -1e300, -1e300}, gmx[4];
  for (PetscInt a = 0; a < P_.n_own; ++a) {
    if (P_.kind[a] != FluidParticle) continue;
    const bool dense = P_.phase[a] == 0;
    const double m = ctx_.mass[a];
    if ((ctx_.wall[Left] && P_.x[a] < 0) || (ctx_.wall[Right] && P_.x[a] > s.lx) ||
        (ctx_.wall[Bottom] && P_.y[a] < 0) || (ctx_.wall[Top] && P_.y[a] > s.ly))
      loc[2] += 1;
    if (dense) loc[0] += m, mx[0] = std::max(mx[0], P_.x[a]);
    loc[1] += 0.5 * m * (P_.u[a] * P_.u[a] + P_.v[a] * P_.v[a]);
    mx[1] = std::max(mx[1], std::hypot(P_.u[a], P_.v[a]));
    mx[2] = std::max(mx[2], P_.p[a]);
    mx[3] = std::max(mx[3], P_.y[a]);
    if (P_.y[a] < ey_ && P_.x[a] >= 0 && P_.x[a] <= s.lx) {
      const PetscInt k = std::min(nb - 1, (PetscInt)(P_.x[a] / bw));
      cnt[2 * k] += 1, cnt[2 * k + 1] += dense ? 1 : 0;
      if (dense) bx[k] = std::max(bx[k], P_.x[a]);
    }
  }
  PetscCallMPI(MPI_Allreduce(loc, sum, 3, MPI_DOUBLE, MPI_SUM, P_.comm));
  PetscCallMPI(MPI_Allreduce(mx, gmx, 4, MPI_DOUBLE, MPI_MAX, P_.comm));
  PetscCallMPI(MPI_Allreduce(cnt.data(), gcnt.data(), 2 * (int)nb, MPI_DOUBLE, MPI_SUM, P_.comm));
  PetscCallMPI(MPI_Allreduce(bx.data(), gbx.data(), (int)nb, MPI_DOUBLE, MPI_MAX, P_.comm));
  double front = 0;
  for (PetscInt k = 0; k < nb; ++k)
    if (gcnt[2 * k + 1] * ctx_.V > 0.5 * bw * ey_)
      front = std::max(front, std::min(s.lx, gbx[k] + 0.5 * ex_));
  d->front_x = front;
  d->nose_x = gmx[0] > -1e299 ? gmx[0] : 0.0;
  d->mass_dense = sum[0];
  d->kinetic_energy = sum[1];
  // Particle spacing (issue 6): each fluid particle's nearest-neighbour distance over the initial spacing, as
  // a histogram in bins of 0.01 over [0, 3): tensile clumping shows as small values, voids and stray
  // particles as large ones. nn_min and nn_max are the extremes, nn_p01 and nn_p99 the 1st and 99th
  // percentiles.
  const int nbin = 300;
  std::vector<double> hist(nbin, 0.0), ghist(nbin);
  double ext[2] = {1e300, 1e300}, gext[2];
  const double margin = 2 * ex_; // the interior: two spacings from every wall (the wall guard jams corners)
  for (PetscInt a = 0; a < P_.n_own; ++a) {
    if (P_.kind[a] != FluidParticle) continue;
    if ((ctx_.wall[Left] && P_.x[a] < margin) || (ctx_.wall[Right] && P_.x[a] > s.lx - margin) ||
        (ctx_.wall[Bottom] && P_.y[a] < margin) || (ctx_.wall[Top] && P_.y[a] > s.ly - margin))
      continue;
    double best = 1e300;
    for (int k = nl_.offset[a]; k < nl_.offset[a + 1]; ++k) {
      const int b = nl_.index[k];
      best = std::min(best,
                      (P_.x[a] - P_.x[b]) * (P_.x[a] - P_.x[b]) + (P_.y[a] - P_.y[b]) * (P_.y[a] - P_.y[b]));
    }
    const double q = best < 1e299 ? std::sqrt(best) / ex_ : 3.0;
    hist[std::min(nbin - 1, (int)(q / 0.01))] += 1;
    ext[0] = std::min(ext[0], q), ext[1] = std::min(ext[1], -q);
  }
  // ext[1] holds min(-q): one MPI_MIN for both extremes.
  PetscCallMPI(MPI_Allreduce(hist.data(), ghist.data(), nbin, MPI_DOUBLE, MPI_SUM, P_.comm));
  PetscCallMPI(MPI_Allreduce(ext, gext, 2, MPI_DOUBLE, MPI_MIN, P_.comm));
  double total = 0, cum = 0, p01 = 0, p99 = 0;
  for (double h : ghist) total += h;
  for (int k = 0; k < nbin; ++k) {
    if (cum < 0.01 * total && cum + ghist[k] >= 0.01 * total) p01 = 0.01 * (k + 1);
    if (cum < 0.99 * total && cum + ghist[k] >= 0.99 * total) p99 = 0.01 * (k + 1);
    cum += ghist[k];
  }
  d->extra = {{"u_max", gmx[1]},
              {"p_max", gmx[2]},
              {"y_max", gmx[3]},
              {"rho_err_max", rho_err_},
              {"free_surface", (PetscReal)n_surface_},
              {"wall_crossings", (PetscReal)crossings_},
              {"in_wall", sum[2]},
              {"nbr_rebuilds", (PetscReal)rebuilds_},
              {"ppe_residual", ppe_res_},
              {"nn_min", gext[0]},
              {"nn_p01", p01},
              {"nn_p99", p99},
              {"nn_max", -gext[1]}};
  if (check_nbrs_) d->extra.emplace_back("nbr_missed", (PetscReal)missed_);
  PetscFunctionReturn(PETSC_SUCCESS);
}

// One Vec per field over the owned particles, in one HDF5 group (PETSC_3.18_NOTES.md: the swarm's own field
// output assumes a fixed count and a timestep sequence).
PetscErrorCode SphMethod::WriteFields(PetscViewer h5, const char *group, bool checkpoint) {
  PetscFunctionBeginUser;
  const PetscInt n = P_.n_own;
  std::vector<double> rho(n), ph(n), kd(n), id(n);
  for (PetscInt a = 0; a < n; ++a)
    rho[a] = ctx_.rho0[a], ph[a] = (double)P_.phase[a], kd[a] = (double)P_.kind[a], id[a] = (double)P_.gid[a];
  std::vector<std::pair<const char *, const double *>> f = {
      {"x", P_.x.data()}, {"y", P_.y.data()},   {"u", P_.u.data()},  {"v", P_.v.data()},
      {"p", P_.p.data()}, {"phase", ph.data()}, {"kind", kd.data()}, {"id", id.data()}};
  if (!checkpoint) f.emplace_back("rho", rho.data()); // a checkpoint derives it from the phase
  // Effect surface_tension: the curvature of the last step (0 away from the interface and before the first).
  std::vector<double> kappa;
  if (surface_tension_ && !checkpoint) {
    kappa = st_.kappa;
    kappa.resize(n, 0.0);
    f.emplace_back("kappa", kappa.data());
  }
  PetscCall(PetscViewerHDF5PushGroup(h5, group));
  for (auto &[name, data] : f) {
    Vec w;
    PetscCall(VecCreateMPIWithArray(P_.comm, 1, n, PETSC_DECIDE, data, &w));
    PetscCall(PetscObjectSetName((PetscObject)w, name));
    PetscCall(VecView(w, h5));
    PetscCall(VecDestroy(&w));
  }
  PetscCall(PetscViewerHDF5PopGroup(h5));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SphMethod::WriteSnapshot(PetscViewer h5, const std::string &name, std::string *xdmf) {
  static const char *const kind_legend = "0 fluid, 1 wall left, 2 wall right, 3 wall bottom, 4 wall top";
  static const char *const phase_legend = "0 dense fluid, 1 ambient fluid (one-fluid scene: 1, free-surface "
                                          "scene: 0); a wall particle: the fluid "
                                          "beside it";
  PetscFunctionBeginUser;
  const PetscInt n = P_.n_own;
  PetscCall(WriteFileInfo(h5, Name(), *scene_));
  PetscCall(WriteFields(h5, "/particles", false));
  // For ParaView (XdmfParticles): positions (n, 2), the velocity as a 3-vector and the vertex numbers.
  std::vector<double> xy(2 * n), vel(3 * n);
  for (PetscInt a = 0; a < n; ++a) {
    xy[2 * a] = P_.x[a], xy[2 * a + 1] = P_.y[a];
    vel[3 * a] = P_.u[a], vel[3 * a + 1] = P_.v[a], vel[3 * a + 2] = 0;
  }
  PetscInt first = 0;
  PetscCallMPI(MPI_Exscan(&n, &first, 1, MPIU_INT, MPI_SUM, P_.comm));
  IS vertex;
  PetscCall(ISCreateStride(P_.comm, n, first, 1, &vertex));
  PetscCall(ISToGeneral(vertex));
  PetscCall(PetscObjectSetName((PetscObject)vertex, "vertex"));
  PetscCall(PetscViewerHDF5PushGroup(h5, "/particles"));
  for (auto [field, bs, data] : {std::tuple{"xy", 2, xy.data()}, std::tuple{"velocity", 3, vel.data()}}) {
    Vec w;
    PetscCall(VecCreateMPIWithArray(P_.comm, bs, bs * n, PETSC_DECIDE, data, &w));
    PetscCall(PetscObjectSetName((PetscObject)w, field));
    PetscCall(VecView(w, h5));
    PetscCall(VecDestroy(&w));
  }
  PetscCall(ISView(vertex, h5));
  PetscCall(PetscViewerHDF5PopGroup(h5));
  PetscCall(ISDestroy(&vertex));
  std::vector<std::tuple<const char *, const char *, const char *>> info = {
      {"x", "m", nullptr},        {"y", "m", nullptr},        {"xy", "m", nullptr},
      {"u", "m/s", nullptr},      {"v", "m/s", nullptr},      {"velocity", "m/s", nullptr},
      {"p", "Pa", nullptr},       {"rho", "kg/m^3", nullptr}, {"phase", "1", phase_legend},
      {"kind", "1", kind_legend}, {"id", "1", nullptr},       {"vertex", "1", nullptr}};
  if (surface_tension_) info.emplace_back("kappa", "1/m", nullptr);
  for (auto [d, units, legend] : info)
    PetscCall(WriteDatasetInfo(h5, std::string("/particles/") + d, units, legend));
  std::vector<XdmfField> fields = {
      {"u"},  {"v"},          {"p"}, {"rho"}, {"phase", 1, phase_legend}, {"kind", 1, kind_legend},
      {"id"}, {"velocity", 3}};
  if (surface_tension_) fields.push_back({"kappa"});
  *xdmf = XdmfParticles(name, P_.Global(), fields);
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SphMethod::Checkpoint(PetscViewer h5) {
  PetscFunctionBeginUser;
  const PetscInt ng = P_.Global();
  PetscCall(PetscViewerHDF5WriteAttribute(h5, "/", "sph_dx", PETSC_REAL, &ex_));
  PetscCall(PetscViewerHDF5WriteAttribute(h5, "/", "sph_particles", PETSC_INT, &ng));
  PetscCall(PetscViewerHDF5WriteAttribute(h5, "/", "sph_dt_prev", PETSC_REAL, &dt_prev_));
  PetscCall(PetscViewerHDF5WriteAttribute(h5, "/", "sph_acc_max", PETSC_REAL, &acc_max_));
  PetscCall(PetscViewerHDF5WriteAttribute(h5, "/", "sph_rebuilds", PETSC_INT, &rebuilds_));
  PetscCall(PetscViewerHDF5WriteAttribute(h5, "/", "sph_wall_crossings", PETSC_INT, &crossings_));
  PetscCall(PetscViewerHDF5WriteAttribute(h5, "/", "sph_density_contrast", PETSC_REAL, &contrast_));
  // The last step's eddy and wall viscosities, which bound the next step (viscous): without them a restarted
  // run's first step could take a larger dt than the unbroken run's.
  PetscCall(PetscViewerHDF5WriteAttribute(h5, "/", "sph_nut_max", PETSC_REAL, &nut_max_));
  PetscCall(PetscViewerHDF5WriteAttribute(h5, "/", "sph_wall_nu_max", PETSC_REAL, &nu_wall_max_));
  // The run's counters (summary.json), so that a restarted run reports the whole run's.
  PetscCall(PetscViewerHDF5WriteAttribute(h5, "/", "sph_skin_exceeded", PETSC_INT, &skin_exceeded_));
  PetscCall(PetscViewerHDF5WriteAttribute(h5, "/", "sph_nbr_missed", PETSC_INT, &missed_));
  PetscCall(PetscViewerHDF5WriteAttribute(h5, "/", "sph_explicit_capped_steps", PETSC_INT, &ppe_.capped));
  PetscCall(PetscViewerHDF5WriteAttribute(h5, "/", "sph_explicit_worst_residual", PETSC_REAL,
                                          &ppe_.capped_residual));
  PetscCall(WriteFields(h5, "/sph", true));
  // The neighbour lists carry history: the positions they were built at (in the particles' order, which only
  // a rebuild changes), the steps since, and each rank's count, so that a restart on the same rank count
  // builds the same lists from the same particles in the same order and repeats the unbroken run to the bit.
  PetscCall(PetscViewerHDF5WriteAttribute(h5, "/", "sph_since_build", PETSC_INT, &since_build_));
  const double count = (double)P_.n_own;
  for (auto [group, name, data, n] : {std::tuple{"/sph", "xb", (const double *)xb_.data(), P_.n_own},
                                      std::tuple{"/sph", "yb", (const double *)yb_.data(), P_.n_own},
                                      std::tuple{"/", "sph_rank_count", &count, (PetscInt)1}}) {
    Vec w;
    PetscCall(PetscViewerHDF5PushGroup(h5, group));
    PetscCall(VecCreateMPIWithArray(P_.comm, 1, n, PETSC_DECIDE, data, &w));
    PetscCall(PetscObjectSetName((PetscObject)w, name));
    PetscCall(VecView(w, h5));
    PetscCall(VecDestroy(&w));
    PetscCall(PetscViewerHDF5PopGroup(h5));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SphMethod::Restart(PetscViewer h5) {
  PetscFunctionBeginUser;
  double dx;
  PetscInt ng;
  PetscCall(PetscViewerHDF5ReadAttribute(h5, "/", "sph_dx", PETSC_REAL, NULL, &dx));
  PetscCall(PetscViewerHDF5ReadAttribute(h5, "/", "sph_particles", PETSC_INT, NULL, &ng));
  DcCheckInput(
      std::fabs(dx - ex_) <= 1e-12 * ex_ && ng == P_.Global(),
      "option -restart: the checkpoint has %lld particles at spacing %.6g m, this run %lld at %.6g m "
      "(-sph_dx)",
      (long long)ng, dx, (long long)P_.Global(), ex_);
  PetscCall(PetscViewerHDF5ReadAttribute(h5, "/", "sph_dt_prev", PETSC_REAL, NULL, &dt_prev_));
  PetscCall(PetscViewerHDF5ReadAttribute(h5, "/", "sph_acc_max", PETSC_REAL, NULL, &acc_max_));
  PetscCall(PetscViewerHDF5ReadAttribute(h5, "/", "sph_rebuilds", PETSC_INT, NULL, &rebuilds_));
  PetscCall(PetscViewerHDF5ReadAttribute(h5, "/", "sph_wall_crossings", PETSC_INT, NULL, &crossings_));
  PetscBool has;
  // Each only when this run computes it too (else a stale value would bound every step); checkpoints from
  // before them carry none (the restarted run's first step then without them).
  for (auto [name, val, on] : {std::tuple{"sph_nut_max", &nut_max_, sgs_ == 1},
                               std::tuple{"sph_wall_nu_max", &nu_wall_max_, wallfn_ == 1}}) {
    PetscCall(PetscViewerHDF5HasAttribute(h5, "/", name, &has));
    if (has && on) PetscCall(PetscViewerHDF5ReadAttribute(h5, "/", name, PETSC_REAL, NULL, val));
  }
  // The counters; checkpoints from before them carry none (the restarted run then counts from 0).
  PetscCall(PetscViewerHDF5HasAttribute(h5, "/", "sph_skin_exceeded", &has));
  if (has) {
    PetscCall(PetscViewerHDF5ReadAttribute(h5, "/", "sph_skin_exceeded", PETSC_INT, NULL, &skin_exceeded_));
    PetscCall(PetscViewerHDF5ReadAttribute(h5, "/", "sph_nbr_missed", PETSC_INT, NULL, &missed_));
    PetscCall(
        PetscViewerHDF5ReadAttribute(h5, "/", "sph_explicit_capped_steps", PETSC_INT, NULL, &ppe_.capped));
    PetscCall(PetscViewerHDF5ReadAttribute(h5, "/", "sph_explicit_worst_residual", PETSC_REAL, NULL,
                                           &ppe_.capped_residual));
  }
  // Every rank reads the whole set (the file's order is the writing run's, rank by rank).
  PetscCall(PetscViewerHDF5PushGroup(h5, "/sph"));
  auto load = [&](const char *name, std::vector<double> *out) {
    Vec w, all;
    VecScatter sc;
    PetscFunctionBeginUser;
    PetscCall(VecCreate(P_.comm, &w));
    PetscCall(PetscObjectSetName((PetscObject)w, name));
    PetscCall(VecLoad(w, h5));
    PetscCall(VecScatterCreateToAll(w, &sc, &all));
    PetscCall(VecScatterBegin(sc, w, all, INSERT_VALUES, SCATTER_FORWARD));
    PetscCall(VecScatterEnd(sc, w, all, INSERT_VALUES, SCATTER_FORWARD));
    PetscInt m;
    PetscCall(VecGetLocalSize(all, &m));
    const PetscScalar *a;
    PetscCall(VecGetArrayRead(all, &a));
    out->assign(a, a + m);
    PetscCall(VecRestoreArrayRead(all, &a));
    PetscCall(VecScatterDestroy(&sc));
    PetscCall(VecDestroy(&all));
    PetscCall(VecDestroy(&w));
    PetscFunctionReturn(PETSC_SUCCESS);
  };
  std::vector<std::vector<double>> data(8);
  int k = 0;
  for (const char *name : {"x", "y", "u", "v", "p", "phase", "kind", "id"}) PetscCall(load(name, &data[k++]));
  std::vector<double> counts, xb, yb;
  PetscMPIInt rank, size;
  PetscCallMPI(MPI_Comm_rank(P_.comm, &rank));
  PetscCallMPI(MPI_Comm_size(P_.comm, &size));
  PetscCall(PetscViewerHDF5PopGroup(h5));
  PetscCall(PetscViewerHDF5HasDataset(h5, "/sph_rank_count", &has));
  if (has) PetscCall(load("sph_rank_count", &counts));
  // On the rank count that wrote it: each rank takes back its own particles in their order, and the lists
  // are built where the writing run built them.
  const bool exact = counts.size() == (size_t)size;
  if (exact) {
    PetscCall(PetscViewerHDF5PushGroup(h5, "/sph"));
    PetscCall(load("xb", &xb));
    PetscCall(load("yb", &yb));
    PetscCall(PetscViewerHDF5PopGroup(h5));
  }
  auto take = [&](PetscInt n, auto &&mine) {
    P_.SetOwned(n);
    n = 0;
    for (size_t k = 0; k < data[0].size(); ++k) {
      if (!mine(k)) continue;
      P_.x[n] = data[0][k], P_.y[n] = data[1][k], P_.u[n] = data[2][k], P_.v[n] = data[3][k];
      P_.p[n] = data[4][k], P_.phase[n] = (PetscInt)data[5][k], P_.kind[n] = (PetscInt)data[6][k];
      P_.gid[n] = (PetscInt)data[7][k];
      ++n;
    }
  };
  if (exact) {
    size_t lo = 0;
    for (PetscMPIInt r = 0; r < rank; ++r) lo += (size_t)counts[r];
    const size_t hi = lo + (size_t)counts[rank];
    take((PetscInt)(hi - lo), [&](size_t k) { return k >= lo && k < hi; });
    PetscCall(P_.Adopt());
    const PetscInt n = P_.n_own, builds = rebuilds_;
    std::vector<double> x(P_.x.begin(), P_.x.begin() + n), y(P_.y.begin(), P_.y.begin() + n);
    std::copy(xb.begin() + lo, xb.begin() + hi, P_.x.begin());
    std::copy(yb.begin() + lo, yb.begin() + hi, P_.y.begin());
    PetscCall(BuildLists());
    std::copy(x.begin(), x.end(), P_.x.begin());
    std::copy(y.begin(), y.end(), P_.y.begin());
    PetscCall(P_.RefreshPositions(P_.x, P_.y));
    rebuilds_ = builds;
    PetscCall(PetscViewerHDF5ReadAttribute(h5, "/", "sph_since_build", PETSC_INT, NULL, &since_build_));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  // Another rank count: each rank keeps what lies in its columns of cells and the particles are
  // re-partitioned (the run continues to solver tolerance).
  PetscInt n = 0;
  for (double x : data[0]) n += P_.InMyColumns(x) ? 1 : 0;
  take(n, [&](size_t k) { return P_.InMyColumns(data[0][k]); });
  bool ok;
  std::string what;
  PetscCall(Rebuild(&ok, &what));
  DcCheckInput(ok, "option -restart: %s", what.c_str());
  PetscFunctionReturn(PETSC_SUCCESS);
}

// Measured: 2.5-3 kB per particle resident (the fields, lists, halo, the PPE matrix and its preconditioner);
// a snapshot holds ~12 doubles per particle. Fluid particles fill the box (a void ambient: the dense
// regions), wall particles -sph_wall_layers rows round it.
Footprint SphMethod::Estimate(const Scene &s) const {
  double area = s.lx * s.ly;
  if (s.Void()) {
    area = 0;
    for (const auto &b : s.dense_regions) area += (b.x1 - b.x0) * (b.y1 - b.y0);
    for (const auto &c : s.dense_circles) area += M_PI * c.r * c.ry;
  }
  const double n = area / (dx_ * dx_) + 2.0 * layers_ * (s.lx + s.ly) / dx_ + 4.0 * layers_ * layers_;
  return {3200.0 * n, 100.0 * n};
}

void SphMethod::Define(Definition *d) const {
  d->Add("-method", "sph");
  d->Add("-sph_dx", ex_);
  d->Add("-sph_h_factor", hfac_);
  d->Add("-sph_kernel", kernel_names[kernel_]);
  d->Add("-sph_pressure_gradient", grad_names[grad_]);
  d->Add("-sph_buoyancy", buoyancy_names[buoyancy_]);
  d->Add("-sph_pair_density", pair_names[pair_rho_]);
  d->Add("-sph_density_contrast", contrast_);
  d->Add("-sph_wall_layers", std::to_string(layers_));
  d->Add("-sph_wall_pressure", wall_names[wallp_]);
  d->Add("-sph_negative_pressure", negp_names[negp_]);
  d->Add("-sph_sgs", sgs_names[sgs_]);
  d->Add("-sph_wall_function", wallfn_names[wallfn_]);
}

void SphMethod::Describe(Json *j) const {
  j->Int("particles", (long long)n_fluid_).Int("wall_particles", (long long)n_wall_);
  j->Num("sph_dx", ex_).Num("sph_h", h_).Str("sph_kernel", kernel_names[kernel_]);
  j->Str("sph_ppe", ppe_.TypeName()).Str("sph_pressure_gradient", grad_names[grad_]);
  if (ppe_.type == Ppe::Explicit)
    j->Num("sph_explicit_capped_steps", ppe_.capped).Num("sph_explicit_worst_residual", ppe_.capped_residual);
  j->Str("sph_negative_pressure", negp_names[negp_]);
  j->Str("sph_pair_density", pair_names[pair_rho_]);
  j->Str("sph_buoyancy", buoyancy_names[buoyancy_]).Num("sph_cfl", cfl_).Str("sph_sgs", sgs_names[sgs_]);
  char rt[40];
  std::snprintf(rt, sizeof rt, "%g", (double)residual_time_);
  j->Str("sph_residual_time",
         residual_time_ >= 0 ? rt : (fixed_dt_ ? "auto (the stable step)" : "auto (dt)"));
  if (contrast_ != 1)
    j->Num("sph_density_contrast", contrast_)
        .Num("sph_dense_rho", scene_->dense.rho)
        .Num("sph_gravity", scene_->gravity);
  if (sgs_ == 1) j->Num("sph_sgs_cs", sgs_cs_).Num("sph_sgs_nut_max", nut_max_);
  j->Str("sph_wall_function", wallfn_names[wallfn_]);
  if (wallfn_) j->Num("sph_wall_nu_max", nu_wall_max_);
  j->Num("sph_shift", shift_)
      .Int("sph_search_every", search_every_)
      .Num("sph_skin", skin_)
      .Int("sph_rebuilds", rebuilds_)
      .Int("sph_skin_exceeded", skin_exceeded_);
  j->Int("sph_migrations", P_.migrations).Int("sph_wall_crossings", crossings_);
  j->Str("ambient_model", scene_ && scene_->Void() ? "void" : "particles");
}

} // namespace

std::vector<std::string> SphProvidedEffects() {
  return {"gravity", "viscosity", "interface", "surface_tension"};
}
std::unique_ptr<Method> SphCreate() {
  return std::make_unique<SphMethod>();
}

} // namespace dcflow
