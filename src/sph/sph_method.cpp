// ISPH: the three-step projection of Ghasemi et al. (2010) section 2-1 (after Cummins & Rudman 1999 and Shao
// & Lo 2003). One step, as Step() below reads, each phase a room of its own (rooms.hpp) and each force an
// effect (effects.hpp):
//   0. Neighbours   rebuilt every -sph_search_every steps, or sooner when a particle could move half the skin
//   1. Predict      u~ = u + dt (g + viscous + capillary)  (eqs. 1-3, the effects)   x~ = x + u~ dt   (eq. 4)
//   2. Continuity   rho~ and the free surface at x~                                                    (eq.
//   5)
//   3. Pressure     the PPE's rows and solve                                       (eqs. 6-7, -sph_ppe)
//   4. Correct      u^{n+1} from the pressure gradient, x^{n+1}                    (eqs. 8-11)
//   5. Shift        particle shifting (-sph_shift)
//   6. Check        NaN, CFL; commit only a good step (the driver relies on it).
#include "sph/sph_method.hpp"
#include "common/log.hpp"
#include "common/options.hpp"
#include "sph/effects.hpp"
#include "sph/rooms.hpp"
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <tuple>
#include <utility>

namespace dcflow {

namespace {

using namespace sph;

const char *const kernel_names[] = {"cubic", "wendland"};
const char *const wall_names[] = {"neumann", "dummy"};             // -sph_wall_pressure
const char *const pair_names[] = {"paper", "mean"};                // -sph_pair_density
const char *const ambient_names[] = {"auto", "particles", "void"}; // -sph_ambient

class SphMethod : public Method {
public:
  const char *Name() const override { return "sph"; }
  PetscErrorCode SetFromOptions() override;
  PetscErrorCode SetUp(const Scene &scene) override;
  PetscErrorCode StableDt(DtLimit *lim) override;
  PetscErrorCode Step(PetscReal t, PetscReal dt, StepResult *res) override;
  PetscErrorCode Diagnose(Diagnostics *d) override;
  PetscErrorCode KeepState(bool keep) override {
    PetscFunctionBeginUser;
    if (keep)
      s_.P.Keep();
    else
      s_.P.Release();
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscErrorCode WriteSnapshot(PetscViewer h5, const std::string &name, PetscReal theta,
                               std::string *xdmf) override;
  PetscErrorCode WriteState(PetscViewer h5, const std::string &name, std::string *xdmf);
  PetscErrorCode Checkpoint(PetscViewer h5) override;
  PetscErrorCode Restart(PetscViewer h5) override;
  void Describe(Json *j) const override;
  Footprint Estimate(const Scene &scene) const override;
  void Define(Definition *d) const override;
  std::vector<std::string> ConstructedEffects() const override { return effect_names_; }

private:
  // Options of the method as a whole (each room and effect reads its own).
  PetscReal dx_ = 0, hfac_ = 1.3, cfl_ = 0.2, cfl_max_ = 1.0, growth_ = 1.2;
  PetscBool dx_set_ = PETSC_FALSE;
  PetscInt resolution_ = 40; // -sph_resolution: particles across the scene's length scale H
  PetscReal contrast_ = 1.0; // -sph_density_contrast
  PetscInt kernel_ = 0;
  // -sph_ambient: how the ambient fluid is carried (auto: particles, or none where it is a gas under a
  // liquid)
  enum Ambient : PetscInt { AmbientAuto = 0, AmbientParticles = 1, AmbientVoid = 2 };
  PetscInt ambient_ = AmbientAuto;
  std::string ambient_reason_; // why auto chose what it chose (summary.json)
  const Scene *scene_ = nullptr;
  // The scene as the ISPH runs it: with K times its density difference and g / K (-sph_density_contrast K !=
  // 1), or without its ambient fluid (-sph_ambient void).
  Scene contrasted_;
  // The initial spacing: -sph_dx where given, else H / -sph_resolution.
  double Spacing(const Scene &s) const { return dx_set_ ? dx_ : s.H / resolution_; }
  SphState s_;
  Search search_;
  Continuity continuity_;
  Pressure pressure_;
  Correct correct_;
  Shifting shifting_;
  std::vector<std::unique_ptr<SphEffect>> effects_;
  SphGravity *gravity_ = nullptr; // effect gravity, if listed
  std::vector<std::string> effect_names_;
  PetscInt n_fluid_ = 0, n_wall_ = 0;
  double dt_prev_ = 0;
  // The step's stable limit without the growth bound (StableDt): the residual time under a fixed -dt.
  double dt_stable_ = 0;
  // Diagnostics of the last step and the run's counters.
  PetscInt n_surface_ = 0, crossings_ = 0, skin_exceeded_ = 0;
  bool skin_warned_ = false; // the warning once per run, a restarted one too
  double rho_err_ = 0, ppe_res_ = 0, acc_max_ = 0;

  double Hydrostatic(double x, double y) const;
  PetscErrorCode ChooseAmbient(const Scene &scene);
  PetscErrorCode Neighbours(double dt, bool *ok, std::string *what);
  PetscErrorCode Predict(double dt, bool *ok, std::string *what);
  PetscErrorCode Commit(double dt, double umax, double rho_err, double amax, PetscInt cross, PetscInt nsurf,
                        double residual, StepResult *res);
  PetscErrorCode WriteFields(PetscViewer h5, const char *group, bool checkpoint,
                             std::vector<ParticleField> *extra = nullptr);
};

PetscErrorCode SphMethod::SetFromOptions() {
  PetscFunctionBeginUser;
  for (const char *o :
       {"-sph_dx", "-sph_h_factor", "-sph_cfl", "-sph_cfl_max", "-sph_dt_growth", "-sph_density_contrast"})
    PetscCall(OptionCheckReal(o));
  PetscCall(OptionCheckInt("-sph_wall_layers"));
  PetscInt wallp = (PetscInt)s_.wallp, pair = (PetscInt)s_.pair_rho;
  PetscOptionsBegin(PETSC_COMM_WORLD, NULL, "ISPH method (-method sph; petsc_options/methods/sph*.opts)",
                    "SPH");
  PetscCall(
      PetscOptionsInt("-sph_resolution",
                      "Particles across the scene's length scale H (-length_scale): the initial spacing "
                      "H / N unless -sph_dx gives it",
                      "", resolution_, &resolution_, NULL));
  PetscCall(PetscOptionsReal("-sph_dx", "Initial particle spacing [m] (default: from -sph_resolution)", "",
                             dx_, &dx_, &dx_set_));
  PetscCall(PetscOptionsEList(
      "-sph_ambient",
      "The ambient fluid: particles (a second phase), void (none: a free surface; the paper's SPH dam break "
      "is "
      "water alone), auto (the default: void for a gas under a liquid, a density ratio of 100 or more under "
      "gravity without surface tension, where the air's inertia is below 1 % of the water's and air "
      "particles "
      "need the slower methods/sph_large_ratio.opts to stay stable; particles otherwise)",
      "", ambient_names, 3, ambient_names[ambient_], &ambient_, NULL));
  PetscCall(PetscOptionsReal("-sph_h_factor", "Smoothing length h over the particle spacing (paper: 1.3)", "",
                             hfac_, &hfac_, NULL));
  PetscCall(PetscOptionsEList("-sph_kernel", "Kernel: cubic (spline, the paper's), wendland (C2)", "",
                              kernel_names, 2, kernel_names[kernel_], &kernel_, NULL));
  PetscCall(PetscOptionsEList(
      "-sph_wall_pressure",
      "Wall pressure: dummy (Shao & Lo 2003: the first wall layer solves the PPE, the outer layers continue "
      "it hydrostatically; default), neumann (each wall neighbour of a fluid particle carries that "
      "particle's pressure continued by the projection's Neumann condition dp/dn = rho u~.n / dt across the "
      "wall and by the body force along it: a hydrostatic tank is then a discrete rest state)",
      "", wall_names, 2, wall_names[wallp], &wallp, NULL));
  PetscCall(PetscOptionsEList(
      "-sph_pair_density",
      "Density of a pair of particles of two phases: paper (eq. 7's 8 m_b / (rho_a + rho_b)^2 in the PPE, "
      "1 / rho_a in the gradient: Cummins & Rudman 1999; a seiche at the density ratio 10 blows up), mean "
      "(the default: the pair's mean density (rho_a + rho_b) / 2 with the volumes V_b, in the PPE's "
      "coefficient 2 V_b / rho_ab, the difference gradient's (p_b - p_a) / rho_ab, and in Colagrossi's form "
      "the density-weighted pair pressure (rho_b p_a + rho_a p_b) / (rho_a + rho_b) of Hu & Adams 2006; one "
      "fluid: the same as paper to the bit)",
      "", pair_names, 2, pair_names[pair], &pair, NULL));
  PetscCall(PetscOptionsReal("-sph_cfl", "Courant number of the adaptive time step, |u|max dt / h", "", cfl_,
                             &cfl_, NULL));
  PetscCall(PetscOptionsReal("-sph_cfl_max",
                             "Courant number above which a step fails: a CFL blow-up under a fixed -dt, a "
                             "retry with half the step under the adaptive one (-dt_retry)",
                             "", cfl_max_, &cfl_max_, NULL));
  PetscCall(PetscOptionsReal("-sph_dt_growth", "Largest ratio of one adaptive step to the previous", "",
                             growth_, &growth_, NULL));
  PetscCall(PetscOptionsInt("-sph_wall_layers", "Layers of wall particles (paper: 3)", "", s_.layers,
                            &s_.layers, NULL));
  PetscCall(PetscOptionsReal(
      "-sph_density_contrast",
      "The paper's device for a small density difference (Ghasemi et al. 2010, section 5-1): the method runs "
      "the dense fluid at K times the scene's density difference and g / K, so g' and t0 stay the scene's "
      "(1: the scene's fluids; methods/sph_paper_variant.opts sets 7)",
      "", contrast_, &contrast_, NULL));
  PetscOptionsEnd();
  s_.wallp = (WallPressure)wallp, s_.pair_rho = (PairDensity)pair;
  PetscCall(OptionRequirePositive("-sph_density_contrast", contrast_));
  if (dx_set_) PetscCall(OptionRequirePositive("-sph_dx", dx_));
  DcCheckInput(resolution_ >= 1, "option -sph_resolution: %d must be >= 1", (int)resolution_);
  DcCheckInput(hfac_ >= 1 && hfac_ <= 2, "option -sph_h_factor: %.6g must be in [1, 2]", (double)hfac_);
  PetscCall(OptionRequirePositive("-sph_cfl", cfl_));
  DcCheckInput(cfl_ <= 1, "option -sph_cfl: %.6g must be <= 1", (double)cfl_);
  PetscCall(OptionRequirePositive("-sph_cfl_max", cfl_max_));
  DcCheckInput(growth_ >= 1, "option -sph_dt_growth: %.6g must be >= 1", (double)growth_);
  DcCheckInput(s_.layers >= 1 && s_.layers <= 6, "option -sph_wall_layers: %d must be in [1, 6]",
               (int)s_.layers);
  PetscCall(search_.SetFromOptions(s_));
  PetscCall(continuity_.SetFromOptions());
  PetscCall(pressure_.SetFromOptions());
  PetscCall(correct_.SetFromOptions(s_));
  PetscCall(shifting_.SetFromOptions());
  PetscBool help = PETSC_FALSE;
  PetscCall(PetscOptionsHasHelp(NULL, &help));
  if (help) PetscCall(SphEffectsHelp()); // the effects read their options once the scene lists them
  PetscFunctionReturn(PETSC_SUCCESS);
}

double SphMethod::Hydrostatic(double x, double y) const {
  // p' = g int_y^top (rho(x, s) - rho_ref) ds along the vertical through the (clamped) point.
  const Scene &s = *scene_;
  if (!s_.gravity) return 0;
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
    if (r > 0) sum += (r - s_.ctx.RhoRef(yy)) * (s.ly - y0) / n;
  }
  // Below the floor / above the top: continue with the density at the boundary.
  const double yb = y0 == 0 ? 1e-12 : s.ly - 1e-12, rb = rho(yb);
  if (rb > 0) sum += (rb - s_.ctx.RhoRef(yb)) * (y0 - y);
  return s.gravity * sum;
}
// -sph_ambient. A gas over a liquid (water under air: 1000 / 1.2) weighs and resists nothing the liquid feels
// to 1 %, and as particles it needs g on every particle without shifting (methods/sph_large_ratio.opts) and a
// step several times shorter to stay stable; carried as a void it is a free surface, as in the paper's SPH
// dam break.
PetscErrorCode SphMethod::ChooseAmbient(const Scene &scene) {
  PetscFunctionBeginUser;
  if (scene.Void()) PetscFunctionReturn(PETSC_SUCCESS);
  const double ratio = scene.dense.rho / scene.ambient.rho;
  char r[32];
  std::snprintf(r, sizeof r, "%.4g", ratio);
  bool to_void = ambient_ == AmbientVoid;
  if (ambient_ == AmbientAuto) {
    const bool gas = scene.TwoPhase() && scene.effects.Has("gravity") && scene.gravity != 0 && ratio >= 100 &&
                     !scene.effects.Has("surface_tension") && contrast_ == 1;
    to_void = gas;
    ambient_reason_ =
        std::string("density ratio ") + r + (gas ? " >= 100 under gravity: void" : ": particles");
  }
  if (!to_void) PetscFunctionReturn(PETSC_SUCCESS);
  DcCheckInput(contrast_ == 1, "option -sph_ambient void: -sph_density_contrast needs the ambient fluid");
  DcCheckInput(!scene.effects.Has("surface_tension"),
               "option -sph_ambient void: the capillary force needs the ambient fluid's particles");
  DcCheckInput(
      !scene.effects.Has("diffusion"),
      "option -sph_ambient void: effect diffusion mixes the dense fluid with the ambient's particles");
  DcCheckInput(scene.initial_flow == Scene::InitialFlow::None,
               "option -sph_ambient void: -initial_flow needs a fluid-filled box");
  contrasted_ = scene;
  contrasted_.ambient = Fluid{};
  scene_ = &contrasted_;
  PetscCall(PetscPrintf(
      PETSC_COMM_WORLD,
      "dcflow: -sph_ambient %s: the ISPH carries the ambient (density ratio %s) as a void, a free "
      "surface (-sph_ambient particles keeps its particles)\n",
      ambient_names[ambient_], r));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SphMethod::SetUp(const Scene &scene_in) {
  PetscFunctionBeginUser;
  scene_ = &scene_in;
  PetscCall(ChooseAmbient(scene_in));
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
  s_.scene = scene_;
  for (int k = 0; k < 4; ++k)
    DcCheckInput(
        scene.bc[k] != Bc::Outflow,
        "option -bc_%s outflow: method sph provides wall, slip and open (free surface) boundaries, and "
        "periodic ones left and right",
        SideName(k));
  for (int k = 0; k < 3; ++k)
    DcCheckInput(scene.bc[k] != Bc::Open, "option -bc_%s open: method sph has a free surface on the top only",
                 SideName(k));
  DcCheckInput(!scene.ThreeD(),
               "option -domain_lz %.6g: method sph runs 2D scenes (a 3D scene runs under -method les)",
               (double)scene.lz);
  DcCheckInput(!scene.PeriodicY(),
               "option -bc_bottom periodic: method sph provides periodic sides left and right only");
  s_.periodic = scene.PeriodicX();
  if (s_.periodic) {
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
  for (const char *e : {"gravity", "viscosity", "interface", "surface_tension", "diffusion"})
    if (scene.effects.Has(e)) effect_names_.push_back(e);
  s_.gravity = scene.effects.Has("gravity") && scene.gravity != 0;
  s_.ctx.gx = scene.effects.Has("gravity") ? scene.gravity_x : 0.0;
  s_.free_surface = scene.Void() || scene.bc[Top] == Bc::Open;
  // The lattice: as close to dx as divides the box.
  const double dx = Spacing(scene);
  s_.nx = std::max<PetscInt>(1, (PetscInt)std::lround(scene.lx / dx));
  s_.ny = std::max<PetscInt>(1, (PetscInt)std::lround(scene.ly / dx));
  const PetscInt nx = s_.nx, ny = s_.ny;
  DcCheckInput(nx * (double)ny <= 2e8, "option -sph_dx %.6g: more than 2e8 particles", dx);
  const double ex = s_.ex = scene.lx / nx, ey = s_.ey = scene.ly / ny;
  DcCheckInput(
      std::fabs(ex / ey - 1) < 0.05,
      "option -sph_dx %.6g: the box %.6g x %.6g m gives spacings %.4g and %.4g m, more than 5 %% apart; "
      "pick a spacing that divides both sides",
      dx, (double)scene.lx, (double)scene.ly, ex, ey);
  s_.h = hfac_ * std::sqrt(ex * ey);
  // The PPE rows' scale under -sph_pair_density mean: the density of the fluid laid out as phase 0 (the
  // dense one; a single fluid with an ambient is laid out as phase 1), so that its rows are eq. 7's.
  s_.rho_row = scene.TwoPhase() || scene.Void() ? scene.dense.rho : scene.ambient.rho;
  s_.kernel = std::make_unique<Kernel>((KernelType)kernel_, s_.h);
  Context &ctx = s_.ctx;
  for (int k = 0; k < 4; ++k)
    ctx.wall[k] = scene.bc[k] == Bc::Wall || scene.bc[k] == Bc::Slip, ctx.noslip[k] = scene.bc[k] == Bc::Wall;
  ctx.scene = &scene, ctx.P = &s_.P, ctx.kernel = s_.kernel.get(), ctx.nl = &s_.nl;
  ctx.V = ex * ey, ctx.eta2 = 0.01 * s_.h * s_.h, ctx.dx = ex;
  PetscCall(SphRegisterAll(scene, &effects_, &gravity_));
  for (auto &e : effects_) PetscCall(e->SetUp(s_));
  PetscCall(search_.SetUp(s_));
  PetscCall(correct_.SetUp(s_));
  PetscCall(shifting_.SetUp());
  // Two phases far apart in density under gravity (measured on the seiche, bench/README): at the ratio 10 the
  // defaults hold; at 100 and 1000 only g on every particle without shifting does, as the paper runs it: the
  // stratified buoyancy gives a light particle among heavy ones (rho_ref / rho_a - 1) g, which the pair-mean
  // pressure gradient cannot balance, and shifting feeds the interface's noise until the step collapses.
  const double rho_ratio = scene.Void() ? 1.0 : scene.dense.rho / scene.ambient.rho; // > 1 (scene check)
  if (s_.gravity && scene.TwoPhase() && rho_ratio >= 30 && (!gravity_->full || shifting_.coefficient > 0)) {
    char ratio[32], shift[32]; // PetscPrintf writes %g as "2."
    std::snprintf(ratio, sizeof ratio, "%.4g", rho_ratio);
    std::snprintf(shift, sizeof shift, "%g", shifting_.coefficient);
    PetscCall(
        PetscPrintf(PETSC_COMM_WORLD,
                    "dcflow: warning: density ratio %s under gravity with -sph_buoyancy %s -sph_shift %s: "
                    "measured unstable from the ratio 100 on; add -options_file "
                    "petsc_options/methods/sph_large_ratio.opts (-sph_buoyancy full -sph_shift 0), or for "
                    "water under air -ambient_rho 0, a free surface (a dam break through air particles "
                    "collapses even so: bench/README)\n",
                    ratio, gravity_->buoyancy, shift));
  }

  // Every rank lays out the same global list (ids in lattice order) and keeps what lies in its columns.
  Particles &P = s_.P;
  const PetscInt L = s_.layers;
  const PetscInt ny_top = scene.bc[Top] == Bc::Open ? ny + ny / 2 : ny; // side walls rise above an open top
  struct Seed {
    double x, y;
    PetscInt kind, phase;
  };
  std::vector<Seed> seeds;
  const bool two = scene.TwoPhase() && !scene.Void();
  for (PetscInt j = -L; j < ny_top + L; ++j)
    for (PetscInt i = -L; i < nx + L; ++i) {
      const double x = (i + 0.5) * ex, y = (j + 0.5) * ey;
      const bool in = i >= 0 && i < nx && j >= 0 && j < ny;
      if (in) {
        const bool dense = scene.InDense(x, y);
        if (scene.Void() && !dense) continue;
        seeds.push_back({x, y, FluidParticle, (two || scene.Void()) ? (dense ? 0 : 1) : 1});
        if (scene.Void()) seeds.back().phase = 0;
        continue;
      }
      // Wall band: every side the point lies beyond must be a wall; the kind is the side it is farthest past.
      // Above the box: the top wall's L rows with their corner blocks (without them the fluid particle in a
      // top corner saw a quarter of its support empty and was driven into the corner), or under an open top
      // the side walls alone, rising to ny_top.
      const bool bl = i < 0, br = i >= nx, bb = j < 0, bt = j >= ny;
      if ((bl && !ctx.wall[Left]) || (br && !ctx.wall[Right]) || (bb && !ctx.wall[Bottom])) continue;
      if (bt && (ctx.wall[Top] ? j >= ny + L : !(bl || br) || j >= ny_top)) continue;
      const bool top_wall = bt && ctx.wall[Top];
      const double pastx = bl ? -x : (br ? x - scene.lx : -1),
                   pasty = bb ? -y : (top_wall ? y - scene.ly : -1);
      const PetscInt kind = pasty >= pastx ? (bb ? WallBottom : WallTop) : (bl ? WallLeft : WallRight);
      const double xc = std::clamp(x, 0.5 * ex, scene.lx - 0.5 * ex),
                   yc = std::clamp(y, 0.5 * ey, scene.ly - 0.5 * ey);
      seeds.push_back({x, y, kind, two ? (scene.InDense(xc, yc) ? 0 : 1) : (scene.Void() ? 0 : 1)});
    }
  const double top = scene.bc[Top] == Bc::Open ? 2 * scene.ly + (L + 1) * ey : scene.ly + (L + 1) * ey;
  P.box = {-(L + 1) * ex, -(L + 1) * ey, scene.lx + (L + 1) * ex, top};
  if (s_.periodic) {
    P.period = scene.lx;
    DcCheckInput(
        scene.lx > 2 * s_.Radius(),
        "option -domain_lx %.6g: a periodic box must be longer than twice the neighbour search radius "
        "%.4g m (-sph_dx %.6g)",
        (double)scene.lx, 2 * s_.Radius(), dx);
  }
  std::vector<double> all_x(seeds.size());
  for (size_t k = 0; k < seeds.size(); ++k) all_x[k] = seeds[k].x;
  PetscCall(P.Create(PETSC_COMM_WORLD, P.box, s_.Radius(), all_x));
  PetscInt n = 0;
  for (const auto &sd : seeds)
    if (P.InMyColumns(sd.x)) ++n;
  P.SetOwned(n);
  n = 0;
  for (size_t k = 0; k < seeds.size(); ++k) {
    const auto &sd = seeds[k];
    if (!P.InMyColumns(sd.x)) continue;
    P.x[n] = sd.x, P.y[n] = sd.y, P.kind[n] = sd.kind, P.phase[n] = sd.phase, P.gid[n] = (PetscInt)k;
    if (P.carry_c) P.c[n] = sd.phase == 0 ? 1.0 : 0.0; // effect diffusion: the dense fraction
    P.u[n] = P.v[n] = 0;
    if (sd.kind == FluidParticle && scene.initial_flow == Scene::InitialFlow::TaylorGreen) {
      const double k0 = scene.TaylorGreenK();
      P.u[n] = scene.initial_u0 * std::sin(k0 * sd.x) * std::cos(k0 * sd.y);
      P.v[n] = -scene.initial_u0 * std::cos(k0 * sd.x) * std::sin(k0 * sd.y);
    }
    ++n;
  }
  n_fluid_ = n_wall_ = 0;
  for (const auto &sd : seeds) ++(sd.kind == FluidParticle ? n_fluid_ : n_wall_);
  DcCheckInput(n_fluid_ > 0, "options -dense_region / -sph_dx %.6g: no fluid particle in the box", dx);
  // The hydrostatic pressure as the first guess of the pressure solve (the explicit iteration needs it).
  double lvl[2] = {0, 0}, glvl[2];
  for (PetscInt a = 0; a < P.n_own; ++a) {
    P.p[a] = Hydrostatic(P.x[a], P.y[a]);
    if (P.kind[a] == FluidParticle) lvl[0] += P.p[a], lvl[1] += 1;
  }
  PetscCallMPI(MPI_Allreduce(lvl, glvl, 2, MPI_DOUBLE, MPI_SUM, PETSC_COMM_WORLD));
  bool ok;
  std::string what;
  PetscCall(search_.Rebuild(s_, &ok, &what));
  DcCheckInput(ok, "initial particles: %s", what.c_str());
  PetscCall(pressure_.SetUp(s_, glvl[0] / std::max(1.0, glvl[1])));
  PetscFunctionReturn(PETSC_SUCCESS);
}

// The adaptive step: the Courant number -sph_cfl on the fastest particle or gravity wave, half the skin per
// step, a quarter of h under the largest acceleration of the last step, each effect's own limit, and the
// growth bound.
PetscErrorCode SphMethod::StableDt(DtLimit *lim) {
  PetscFunctionBeginUser;
  const Particles &P = s_.P;
  const double h = s_.h;
  double loc = 0, umax;
  for (PetscInt a = 0; a < P.n_own; ++a)
    if (s_.Fluid(a)) loc = std::max(loc, std::sqrt(P.u[a] * P.u[a] + P.v[a] * P.v[a]));
  PetscCallMPI(MPI_Allreduce(&loc, &umax, 1, MPI_DOUBLE, MPI_MAX, P.comm));
  // The fastest gravity wave bounds what the flow reaches within a step from rest. Between two layers of
  // depths h1 (rho_1, below) and h2 (rho_2) the long wave runs at c^2 = g (rho_1 - rho_2) / (rho_1 / h1 +
  // rho_2 / h2) <= g H |rho_d - rho_a| / max(rho_d, rho_a): the heavy fluid's reduced gravity, not g' of the
  // scales (on rho_a), which for water under air is 800 g and held the step ~30x below the water's own.
  double wave = 0;
  if (s_.gravity && scene_->gprime != 0) { // two fluids, or one under void (g' = 0 otherwise)
    const double rho_d = scene_->dense.rho, rho_a = scene_->Void() ? 0.0 : scene_->ambient.rho;
    wave =
        std::sqrt(std::fabs(scene_->gravity) * scene_->H * std::fabs(rho_d - rho_a) / std::max(rho_d, rho_a));
  }
  const double speed = std::max(umax, wave);
  if (speed > 0) lim->Min(cfl_ * h / speed, umax >= wave ? "cfl" : "wave");
  // A step must not carry a particle past half the skin, or the lists built at its start can miss pairs (at
  // Courant 0.4 with a skin of one spacing the fastest particle moved 0.52 spacings a step, and every step
  // was predicted twice for nothing: the list rebuilt from the same positions could not cover it either).
  if (s_.skin > 0 && speed > 0) lim->Min(0.5 * s_.skin * s_.ex / (1.25 * speed), "skin");
  if (acc_max_ > 0) lim->Min(0.25 * std::sqrt(h / acc_max_), "force");
  for (auto &e : effects_) PetscCall(e->StableDt(s_, lim));
  dt_stable_ = lim->dt < PETSC_MAX_REAL ? lim->dt : 0.1 * h; // -sph_residual_time auto under a fixed -dt
  if (dt_prev_ > 0) lim->Min(growth_ * dt_prev_, "growth");
  if (!(lim->dt < PETSC_MAX_REAL)) lim->Min(0.1 * h, "start"); // nothing moves and nothing acts
  PetscFunctionReturn(PETSC_SUCCESS);
}

// 0. Neighbours: rebuilt when due, or when the step could carry a particle past half the skin.
PetscErrorCode SphMethod::Neighbours(double dt, bool *ok, std::string *what) {
  PetscFunctionBeginUser;
  const Particles &P = s_.P;
  double umax = 0, gumax, disp;
  for (PetscInt a = 0; a < P.n_own; ++a) umax = std::max(umax, std::sqrt(P.u[a] * P.u[a] + P.v[a] * P.v[a]));
  PetscCallMPI(MPI_Allreduce(&umax, &gumax, 1, MPI_DOUBLE, MPI_MAX, P.comm));
  PetscCall(search_.MaxDisplacement(s_, P.x, P.y, &disp));
  const double body = gravity_ ? gravity_->body_max : 0.0;
  const double reach = disp + 1.25 * dt * (gumax + (body + acc_max_) * dt);
  *ok = true;
  if (search_.rebuild_next || search_.since_build >= search_.every || reach > 0.5 * s_.skin * s_.ex)
    PetscCall(search_.Rebuild(s_, ok, what));
  PetscFunctionReturn(PETSC_SUCCESS);
}

// 1. Predict (eqs. 1-4): u~ from the effects at x^n, x~ = x^n + dt u~; redone once after a rebuild when x~
// lies farther from the lists' positions than half the skin.
PetscErrorCode SphMethod::Predict(double dt, bool *ok, std::string *what) {
  PetscFunctionBeginUser;
  Particles &P = s_.P;
  const double half_skin = 0.5 * s_.skin * s_.ex;
  for (int attempt = 0;; ++attempt) {
    const PetscInt N = P.n_all, n = P.n_own;
    for (PetscInt a = 0; a < N; ++a) {
      const bool fl = s_.Fluid(a);
      s_.us[a] = fl ? P.u[a] : 0.0, s_.vs[a] = fl ? P.v[a] : 0.0;
    }
    for (auto &e : effects_) PetscCall(e->Predict(s_, dt, s_.us, s_.vs));
    for (PetscInt a = 0; a < n; ++a) s_.xs[a] = P.x[a] + dt * s_.us[a], s_.ys[a] = P.y[a] + dt * s_.vs[a];
    double disp;
    PetscCall(search_.MaxDisplacement(s_, s_.xs, s_.ys, &disp));
    if (disp <= half_skin) break;
    if (attempt > 0 || search_.since_build == 0) {
      // Lists built from this step's start cannot cover it (a fixed -dt, or an acceleration the step bound
      // did not foresee): go on, warn once, count it.
      ++skin_exceeded_;
      if (!skin_warned_) {
        skin_warned_ = true;
        char moved[32], skin[32]; // PetscPrintf writes %g as "2."
        std::snprintf(moved, sizeof moved, "%.3g", disp / s_.ex);
        std::snprintf(skin, sizeof skin, "%g", s_.skin);
        PetscCall(
            PetscPrintf(P.comm,
                        "dcflow: warning: a step moved a particle %s spacings, more than half the "
                        "neighbour skin (-sph_skin %s): pairs may be missed; raise -sph_skin or shorten "
                        "the step (all such steps are counted in summary.json: sph_skin_exceeded)\n",
                        moved, skin));
      }
      break;
    }
    PetscCall(search_.Rebuild(s_, ok, what)); // the estimate missed an acceleration: rebuild and redo
    if (!*ok) PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscCall(P.Refresh(s_.us, s_.vs));
  PetscCall(P.RefreshPositions(s_.xs, s_.ys));
  if (search_.check) PetscCall(search_.Check(s_));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SphMethod::Step(PetscReal t, PetscReal dt, StepResult *res) {
  PetscFunctionBeginUser;
  bool ok = true;
  std::string what;
  auto failed = [&] { res->ok = false, res->what = what; };
  PetscCall(Neighbours(dt, &ok, &what));
  if (ok) PetscCall(Predict(dt, &ok, &what));
  if (!ok) {
    failed();
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  double rho_err;
  PetscInt nsurf;
  PetscCall(continuity_.Run(s_, dt, dt_stable_, &rho_err, &nsurf));
  if (s_.need_corr) PetscCall(KernelCorrection(s_));
  PetscInt its = 0;
  double residual = 0;
  PetscCall(pressure_.Solve(s_, dt, &its, &residual, &ok, &what));
  res->ppe_iterations = its;
  if (!ok) {
    failed();
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  double umax, amax;
  PetscInt cross;
  PetscCall(correct_.Run(s_, dt, &umax, &amax, &cross));
  PetscCall(shifting_.Run(s_, dt));
  PetscCall(Commit(dt, umax, rho_err, amax, cross, nsurf, residual, res));
  PetscFunctionReturn(PETSC_SUCCESS);
}

// 6. Check, then commit.
PetscErrorCode SphMethod::Commit(double dt, double umax, double rho_err, double amax, PetscInt cross,
                                 PetscInt nsurf, double residual, StepResult *res) {
  PetscFunctionBeginUser;
  Particles &P = s_.P;
  const PetscInt n = P.n_own;
  double loc[4] = {umax, rho_err, 0, amax}, glob[4];
  for (PetscInt a = 0; a < n; ++a)
    if (!std::isfinite(s_.un[a] + s_.vn[a] + s_.pn[a])) loc[2] = 1;
  PetscCallMPI(MPI_Allreduce(loc, glob, 4, MPI_DOUBLE, MPI_MAX, P.comm));
  res->cfl = glob[0] * dt / s_.h;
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
  PetscCallMPI(MPI_Allreduce(&cross, &gcross, 1, MPIU_INT, MPI_SUM, P.comm));
  PetscCallMPI(MPI_Allreduce(&nsurf, &gsurf, 1, MPIU_INT, MPI_SUM, P.comm));
  crossings_ += gcross, n_surface_ = gsurf, rho_err_ = glob[1], ppe_res_ = residual, acc_max_ = glob[3];
  for (PetscInt a = 0; a < n; ++a)
    P.x[a] = s_.xn[a], P.y[a] = s_.yn[a], P.u[a] = s_.un[a], P.v[a] = s_.vn[a], P.p[a] = s_.pn[a];
  PetscCall(P.RefreshPositions(P.x, P.y));
  PetscCall(P.Refresh(P.u, P.v));
  PetscCall(P.Refresh(P.p));
  ++search_.since_build, dt_prev_ = dt;
  for (auto &e : effects_) PetscCall(e->Commit(s_));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SphMethod::Diagnose(Diagnostics *d) {
  PetscFunctionBeginUser;
  const Scene &s = *scene_;
  // Front (docs/design.md): bins of two spacings along the floor strip (y < one spacing); a bin counts when
  // the dense particles fill more than half of its area, and the front is the edge (half a spacing ahead) of
  // the foremost dense particle of such a bin: at t = 0 exactly the edge of the initial column or lock.
  const double bw = 2 * s_.ex;
  const PetscInt nb = std::max<PetscInt>(1, (PetscInt)std::ceil(s.lx / bw));
  std::vector<double> cnt(2 * nb, 0), gcnt(2 * nb), bx(nb, -1e300), gbx(nb);
  // loc[2]: fluid particles beyond a wall (the step's guard and the shifting must leave none).
  double loc[3] = {0, 0, 0}, sum[3], mx[4] = {-1e300, 0, -1e300, -1e300}, gmx[4];
  double crange[2] = {-1e300, -1e300}, gcrange[2]; // effect diffusion: max c, max -c
  const bool mixing = s_.P.carry_c;
  for (PetscInt a = 0; a < s_.P.n_own; ++a) {
    if (s_.P.kind[a] != FluidParticle) continue;
    const bool dense = s_.P.phase[a] == 0;
    const double m = s_.ctx.mass[a];
    if ((s_.ctx.wall[Left] && s_.P.x[a] < 0) || (s_.ctx.wall[Right] && s_.P.x[a] > s.lx) ||
        (s_.ctx.wall[Bottom] && s_.P.y[a] < 0) || (s_.ctx.wall[Top] && s_.P.y[a] > s.ly))
      loc[2] += 1;
    if (mixing) { // the dense fluid's share of every particle
      loc[0] += s_.P.c[a] * s.dense.rho * s_.ctx.V;
      crange[0] = std::max(crange[0], s_.P.c[a]), crange[1] = std::max(crange[1], -s_.P.c[a]);
    } else if (dense)
      loc[0] += m;
    if (dense) mx[0] = std::max(mx[0], s_.P.x[a]);
    loc[1] += 0.5 * m * (s_.P.u[a] * s_.P.u[a] + s_.P.v[a] * s_.P.v[a]);
    mx[1] = std::max(mx[1], std::hypot(s_.P.u[a], s_.P.v[a]));
    mx[2] = std::max(mx[2], s_.P.p[a]);
    mx[3] = std::max(mx[3], s_.P.y[a]);
    if (s_.P.y[a] < s_.ey && s_.P.x[a] >= 0 && s_.P.x[a] <= s.lx) {
      const PetscInt k = std::min(nb - 1, (PetscInt)(s_.P.x[a] / bw));
      cnt[2 * k] += 1, cnt[2 * k + 1] += dense ? 1 : 0;
      if (dense) bx[k] = std::max(bx[k], s_.P.x[a]);
    }
  }
  PetscCallMPI(MPI_Allreduce(loc, sum, 3, MPI_DOUBLE, MPI_SUM, s_.P.comm));
  PetscCallMPI(MPI_Allreduce(mx, gmx, 4, MPI_DOUBLE, MPI_MAX, s_.P.comm));
  PetscCallMPI(MPI_Allreduce(cnt.data(), gcnt.data(), 2 * (int)nb, MPI_DOUBLE, MPI_SUM, s_.P.comm));
  PetscCallMPI(MPI_Allreduce(bx.data(), gbx.data(), (int)nb, MPI_DOUBLE, MPI_MAX, s_.P.comm));
  double front = 0;
  for (PetscInt k = 0; k < nb; ++k)
    if (gcnt[2 * k + 1] * s_.ctx.V > 0.5 * bw * s_.ey)
      front = std::max(front, std::min(s.lx, gbx[k] + 0.5 * s_.ex));
  d->front_x = front;
  d->nose_x = gmx[0] > -1e299 ? gmx[0] : 0.0;
  d->mass_dense = sum[0];
  d->kinetic_energy = sum[1];
  // Particle spacing: each fluid particle's nearest-neighbour distance over the initial spacing, as
  // a histogram in bins of 0.01 over [0, 3): tensile clumping shows as small values, voids and stray
  // particles as large ones. nn_min and nn_max are the extremes, nn_p01 and nn_p99 the 1st and 99th
  // percentiles.
  const int nbin = 300;
  std::vector<double> hist(nbin, 0.0), ghist(nbin);
  double ext[2] = {1e300, 1e300}, gext[2];
  const double margin = 2 * s_.ex; // the interior: two spacings from every wall (the wall guard jams corners)
  for (PetscInt a = 0; a < s_.P.n_own; ++a) {
    if (s_.P.kind[a] != FluidParticle) continue;
    if ((s_.ctx.wall[Left] && s_.P.x[a] < margin) || (s_.ctx.wall[Right] && s_.P.x[a] > s.lx - margin) ||
        (s_.ctx.wall[Bottom] && s_.P.y[a] < margin) || (s_.ctx.wall[Top] && s_.P.y[a] > s.ly - margin))
      continue;
    double best = 1e300;
    for (int k = s_.nl.offset[a]; k < s_.nl.offset[a + 1]; ++k) {
      const int b = s_.nl.index[k];
      best = std::min(best, (s_.P.x[a] - s_.P.x[b]) * (s_.P.x[a] - s_.P.x[b]) +
                                (s_.P.y[a] - s_.P.y[b]) * (s_.P.y[a] - s_.P.y[b]));
    }
    const double q = best < 1e299 ? std::sqrt(best) / s_.ex : 3.0;
    hist[std::min(nbin - 1, (int)(q / 0.01))] += 1;
    ext[0] = std::min(ext[0], q), ext[1] = std::min(ext[1], -q);
  }
  // ext[1] holds min(-q): one MPI_MIN for both extremes.
  PetscCallMPI(MPI_Allreduce(hist.data(), ghist.data(), nbin, MPI_DOUBLE, MPI_SUM, s_.P.comm));
  PetscCallMPI(MPI_Allreduce(ext, gext, 2, MPI_DOUBLE, MPI_MIN, s_.P.comm));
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
              {"nbr_rebuilds", (PetscReal)search_.rebuilds},
              {"ppe_residual", ppe_res_},
              {"ppe_pc_rebuilt", pressure_.ppe.rebuilt ? 1.0 : 0.0},
              {"nn_min", gext[0]},
              {"nn_p01", p01},
              {"nn_p99", p99},
              {"nn_max", -gext[1]}};
  if (search_.check) d->extra.emplace_back("nbr_missed", (PetscReal)search_.missed);
  if (mixing) {
    PetscCallMPI(MPI_Allreduce(crange, gcrange, 2, MPI_DOUBLE, MPI_MAX, s_.P.comm));
    d->extra.emplace_back("f_min", -gcrange[1]);
    d->extra.emplace_back("f_max", gcrange[0]);
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

// One Vec per field over the owned particles, in one HDF5 group (docs/petsc_notes.md: the swarm's own field
// output assumes a fixed count and a timestep sequence).
PetscErrorCode SphMethod::WriteFields(PetscViewer h5, const char *group, bool checkpoint,
                                      std::vector<ParticleField> *extra) {
  PetscFunctionBeginUser;
  const PetscInt n = s_.P.n_own;
  std::vector<double> rho(n), ph(n), kd(n), id(n);
  for (PetscInt a = 0; a < n; ++a)
    rho[a] = s_.ctx.rho0[a], ph[a] = (double)s_.P.phase[a], kd[a] = (double)s_.P.kind[a],
    id[a] = (double)s_.P.gid[a];
  std::vector<std::pair<const char *, const double *>> f = {
      {"x", s_.P.x.data()}, {"y", s_.P.y.data()}, {"u", s_.P.u.data()}, {"v", s_.P.v.data()},
      {"p", s_.P.p.data()}, {"phase", ph.data()}, {"kind", kd.data()},  {"id", id.data()}};
  if (!checkpoint) f.emplace_back("rho", rho.data()); // a checkpoint derives it from the phase
  if (checkpoint && s_.P.carry_c) f.emplace_back("c", s_.P.c.data()); // effect diffusion's dense fraction
  if (extra)                                                          // the effects' fields
    for (const auto &e : *extra) f.emplace_back(e.name, e.values.data());
  PetscCall(PetscViewerHDF5PushGroup(h5, group));
  for (auto &[name, data] : f) PetscCall(WriteArray(h5, s_.P.comm, name, 1, n, data));
  PetscCall(PetscViewerHDF5PopGroup(h5));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SphMethod::WriteSnapshot(PetscViewer h5, const std::string &name, PetscReal theta,
                                        std::string *xdmf) {
  PetscFunctionBeginUser;
  if (theta >= 1) {
    PetscCall(WriteState(h5, name, xdmf));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  Particles &P = s_.P;
  PetscCheck(P.keep && P.kept.size() == 5 * (size_t)P.n_own, PETSC_COMM_SELF, PETSC_ERR_PLIB,
             "a snapshot between two steps without the kept state");
  // Each particle's position, velocity and pressure linear in time between the two steps (a particle that
  // crossed a periodic end in between, along the short way); the rest of its fields at the second.
  std::array<std::vector<double> *, 5> cur = {&P.x, &P.y, &P.u, &P.v, &P.p};
  std::array<std::vector<double>, 5> mix;
  for (int f = 0; f < 5; ++f) {
    mix[f] = *cur[f];
    for (PetscInt a = 0; a < P.n_own; ++a) {
      const double k = P.kept[5 * a + f];
      double d = (*cur[f])[a] - k;
      if (f == 0 && P.period > 0) d -= P.period * std::round(d / P.period);
      mix[f][a] = k + theta * d;
    }
    std::swap(*cur[f], mix[f]);
  }
  const PetscErrorCode e = WriteState(h5, name, xdmf);
  for (int f = 0; f < 5; ++f) std::swap(*cur[f], mix[f]);
  PetscCall(e);
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SphMethod::WriteState(PetscViewer h5, const std::string &name, std::string *xdmf) {
  static const char *const kind_legend = "0 fluid, 1 wall left, 2 wall right, 3 wall bottom, 4 wall top";
  static const char *const phase_legend = "0 dense fluid, 1 ambient fluid (one-fluid scene: 1, free-surface "
                                          "scene: 0; effect diffusion: 0 where c >= 1/2); a wall particle: "
                                          "the fluid beside it";
  PetscFunctionBeginUser;
  const PetscInt n = s_.P.n_own;
  PetscCall(WriteFileInfo(h5, Name(), *scene_));
  std::vector<ParticleField> extra;
  for (const auto &e : effects_) e->Fields(s_, &extra);
  PetscCall(WriteFields(h5, "/particles", false, &extra));
  // For ParaView (XdmfParticles): positions (n, 2), the velocity as a 3-vector and the vertex numbers.
  std::vector<double> xy(2 * n), vel(3 * n);
  for (PetscInt a = 0; a < n; ++a) {
    xy[2 * a] = s_.P.x[a], xy[2 * a + 1] = s_.P.y[a];
    vel[3 * a] = s_.P.u[a], vel[3 * a + 1] = s_.P.v[a], vel[3 * a + 2] = 0;
  }
  PetscInt first = 0;
  PetscCallMPI(MPI_Exscan(&n, &first, 1, MPIU_INT, MPI_SUM, s_.P.comm));
  IS vertex;
  PetscCall(ISCreateStride(s_.P.comm, n, first, 1, &vertex));
  PetscCall(ISToGeneral(vertex));
  PetscCall(PetscObjectSetName((PetscObject)vertex, "vertex"));
  PetscCall(PetscViewerHDF5PushGroup(h5, "/particles"));
  PetscCall(WriteArray(h5, s_.P.comm, "xy", 2, 2 * n, xy.data()));
  PetscCall(WriteArray(h5, s_.P.comm, "velocity", 3, 3 * n, vel.data()));
  PetscCall(ISView(vertex, h5));
  PetscCall(PetscViewerHDF5PopGroup(h5));
  PetscCall(ISDestroy(&vertex));
  std::vector<std::tuple<const char *, const char *, const char *>> info = {
      {"x", "m", nullptr},        {"y", "m", nullptr},        {"xy", "m", nullptr},
      {"u", "m/s", nullptr},      {"v", "m/s", nullptr},      {"velocity", "m/s", nullptr},
      {"p", "Pa", nullptr},       {"rho", "kg/m^3", nullptr}, {"phase", "1", phase_legend},
      {"kind", "1", kind_legend}, {"id", "1", nullptr},       {"vertex", "1", nullptr}};
  for (const auto &e : extra) info.emplace_back(e.name, e.units, nullptr);
  for (auto [d, units, legend] : info)
    PetscCall(WriteDatasetInfo(h5, std::string("/particles/") + d, units, legend));
  std::vector<XdmfField> fields = {
      {"u"},  {"v"},          {"p"}, {"rho"}, {"phase", 1, phase_legend}, {"kind", 1, kind_legend},
      {"id"}, {"velocity", 3}};
  for (const auto &e : extra) fields.push_back({e.name});
  *xdmf = XdmfParticles(name, s_.P.Global(), fields);
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode SphMethod::Checkpoint(PetscViewer h5) {
  PetscFunctionBeginUser;
  const PetscInt ng = s_.P.Global();
  PetscCall(PetscViewerHDF5WriteAttribute(h5, "/", "sph_dx", PETSC_REAL, &s_.ex));
  PetscCall(PetscViewerHDF5WriteAttribute(h5, "/", "sph_particles", PETSC_INT, &ng));
  PetscCall(PetscViewerHDF5WriteAttribute(h5, "/", "sph_dt_prev", PETSC_REAL, &dt_prev_));
  PetscCall(PetscViewerHDF5WriteAttribute(h5, "/", "sph_acc_max", PETSC_REAL, &acc_max_));
  PetscCall(PetscViewerHDF5WriteAttribute(h5, "/", "sph_rebuilds", PETSC_INT, &search_.rebuilds));
  PetscCall(PetscViewerHDF5WriteAttribute(h5, "/", "sph_wall_crossings", PETSC_INT, &crossings_));
  PetscCall(PetscViewerHDF5WriteAttribute(h5, "/", "sph_density_contrast", PETSC_REAL, &contrast_));
  for (const auto &e : effects_) PetscCall(e->Checkpoint(h5));
  PetscCall(pressure_.ppe.Checkpoint(h5));
  // The run's counters (summary.json), so that a restarted run reports the whole run's.
  PetscCall(PetscViewerHDF5WriteAttribute(h5, "/", "sph_skin_exceeded", PETSC_INT, &skin_exceeded_));
  PetscCall(PetscViewerHDF5WriteAttribute(h5, "/", "sph_nbr_missed", PETSC_INT, &search_.missed));
  PetscCall(
      PetscViewerHDF5WriteAttribute(h5, "/", "sph_explicit_capped_steps", PETSC_INT, &pressure_.ppe.capped));
  PetscCall(PetscViewerHDF5WriteAttribute(h5, "/", "sph_explicit_worst_residual", PETSC_REAL,
                                          &pressure_.ppe.capped_residual));
  PetscCall(WriteFields(h5, "/sph", true));
  // The neighbour lists carry history: the positions they were built at (in the particles' order, which only
  // a rebuild changes), the steps since, and each rank's count, so that a restart on the same rank count
  // builds the same lists from the same particles in the same order and repeats the unbroken run to the bit.
  PetscCall(PetscViewerHDF5WriteAttribute(h5, "/", "sph_since_build", PETSC_INT, &search_.since_build));
  const double count = (double)s_.P.n_own;
  for (auto [group, name, data, n] : {std::tuple{"/sph", "xb", (const double *)search_.xb.data(), s_.P.n_own},
                                      std::tuple{"/sph", "yb", (const double *)search_.yb.data(), s_.P.n_own},
                                      std::tuple{"/", "sph_rank_count", &count, (PetscInt)1}}) {
    PetscCall(PetscViewerHDF5PushGroup(h5, group));
    PetscCall(WriteArray(h5, s_.P.comm, name, 1, n, data));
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
      std::fabs(dx - s_.ex) <= 1e-12 * s_.ex && ng == s_.P.Global(),
      "option -restart: the checkpoint has %lld particles at spacing %.6g m, this run %lld at %.6g m "
      "(-sph_dx)",
      (long long)ng, dx, (long long)s_.P.Global(), s_.ex);
  PetscCall(PetscViewerHDF5ReadAttribute(h5, "/", "sph_dt_prev", PETSC_REAL, NULL, &dt_prev_));
  PetscCall(PetscViewerHDF5ReadAttribute(h5, "/", "sph_acc_max", PETSC_REAL, NULL, &acc_max_));
  PetscCall(PetscViewerHDF5ReadAttribute(h5, "/", "sph_rebuilds", PETSC_INT, NULL, &search_.rebuilds));
  PetscCall(PetscViewerHDF5ReadAttribute(h5, "/", "sph_wall_crossings", PETSC_INT, NULL, &crossings_));
  PetscBool has;
  for (auto &e : effects_) PetscCall(e->Restart(h5));
  // The counters; checkpoints from before them carry none (the restarted run then counts from 0).
  PetscCall(PetscViewerHDF5HasAttribute(h5, "/", "sph_skin_exceeded", &has));
  if (has) {
    PetscCall(PetscViewerHDF5ReadAttribute(h5, "/", "sph_skin_exceeded", PETSC_INT, NULL, &skin_exceeded_));
    PetscCall(PetscViewerHDF5ReadAttribute(h5, "/", "sph_nbr_missed", PETSC_INT, NULL, &search_.missed));
    PetscCall(PetscViewerHDF5ReadAttribute(h5, "/", "sph_explicit_capped_steps", PETSC_INT, NULL,
                                           &pressure_.ppe.capped));
    PetscCall(PetscViewerHDF5ReadAttribute(h5, "/", "sph_explicit_worst_residual", PETSC_REAL, NULL,
                                           &pressure_.ppe.capped_residual));
  }
  // Every rank reads the whole set (the file's order is the writing run's, rank by rank).
  PetscCall(PetscViewerHDF5PushGroup(h5, "/sph"));
  auto load = [&](const char *name, std::vector<double> *out) {
    Vec w, all;
    VecScatter sc;
    PetscFunctionBeginUser;
    PetscCall(VecCreate(s_.P.comm, &w));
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
  std::vector<const char *> names = {"x", "y", "u", "v", "p", "phase", "kind", "id"};
  if (s_.P.carry_c) names.push_back("c"); // effect diffusion's dense fraction
  std::vector<std::vector<double>> data(names.size());
  int k = 0;
  for (const char *name : names) PetscCall(load(name, &data[k++]));
  std::vector<double> counts, xb, yb;
  PetscMPIInt rank, size;
  PetscCallMPI(MPI_Comm_rank(s_.P.comm, &rank));
  PetscCallMPI(MPI_Comm_size(s_.P.comm, &size));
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
    s_.P.SetOwned(n);
    n = 0;
    for (size_t k = 0; k < data[0].size(); ++k) {
      if (!mine(k)) continue;
      s_.P.x[n] = data[0][k], s_.P.y[n] = data[1][k], s_.P.u[n] = data[2][k], s_.P.v[n] = data[3][k];
      s_.P.p[n] = data[4][k], s_.P.phase[n] = (PetscInt)data[5][k], s_.P.kind[n] = (PetscInt)data[6][k];
      s_.P.gid[n] = (PetscInt)data[7][k];
      if (s_.P.carry_c) s_.P.c[n] = data[8][k];
      ++n;
    }
  };
  if (exact) {
    size_t lo = 0;
    for (PetscMPIInt r = 0; r < rank; ++r) lo += (size_t)counts[r];
    const size_t hi = lo + (size_t)counts[rank];
    take((PetscInt)(hi - lo), [&](size_t k) { return k >= lo && k < hi; });
    PetscCall(s_.P.Adopt());
    const PetscInt n = s_.P.n_own, builds = search_.rebuilds;
    std::vector<double> x(s_.P.x.begin(), s_.P.x.begin() + n), y(s_.P.y.begin(), s_.P.y.begin() + n);
    std::copy(xb.begin() + lo, xb.begin() + hi, s_.P.x.begin());
    std::copy(yb.begin() + lo, yb.begin() + hi, s_.P.y.begin());
    PetscCall(search_.BuildLists(s_));
    std::copy(x.begin(), x.end(), s_.P.x.begin());
    std::copy(y.begin(), y.end(), s_.P.y.begin());
    PetscCall(s_.P.RefreshPositions(s_.P.x, s_.P.y));
    search_.rebuilds = builds;
    PetscCall(
        PetscViewerHDF5ReadAttribute(h5, "/", "sph_since_build", PETSC_INT, NULL, &search_.since_build));
    PetscCall(pressure_.ppe.Restart(h5, s_.P)); // the kept preconditioner, rebuilt from its matrix
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  // Another rank count: each rank keeps what lies in its columns of cells and the particles are
  // re-partitioned (the run continues to solver tolerance).
  PetscInt n = 0;
  for (double x : data[0]) n += s_.P.InMyColumns(x) ? 1 : 0;
  take(n, [&](size_t k) { return s_.P.InMyColumns(data[0][k]); });
  bool ok;
  std::string what;
  PetscCall(search_.Rebuild(s_, &ok, &what));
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
  const double dx = Spacing(s);
  const double n = area / (dx * dx) + 2.0 * s_.layers * (s.lx + s.ly) / dx + 4.0 * s_.layers * s_.layers;
  return {3200.0 * n, 100.0 * n};
}
void SphMethod::Define(Definition *d) const {
  d->Add("-method", "sph");
  d->Add("-sph_dx", s_.ex);
  d->Add("-sph_h_factor", hfac_);
  d->Add("-sph_kernel", kernel_names[kernel_]);
  d->Add("-sph_pressure_gradient", GradientName(s_.grad));
  d->Add("-sph_pair_density", pair_names[(int)s_.pair_rho]);
  d->Add("-sph_density_contrast", contrast_);
  d->Add("-sph_ambient", scene_ && scene_->Void() ? "void" : "particles");
  d->Add("-sph_wall_layers", std::to_string(s_.layers));
  d->Add("-sph_wall_pressure", wall_names[(int)s_.wallp]);
  correct_.Define(d);
  for (const auto &e : effects_) e->Define(d);
}

void SphMethod::Describe(Json *j) const {
  j->Int("particles", (long long)n_fluid_).Int("wall_particles", (long long)n_wall_);
  j->Num("sph_dx", s_.ex).Num("sph_h", s_.h).Str("sph_kernel", kernel_names[kernel_]);
  j->Str("sph_pressure_gradient", GradientName(s_.grad));
  j->Str("sph_pair_density", pair_names[(int)s_.pair_rho])
      .Str("sph_wall_pressure", wall_names[(int)s_.wallp]);
  j->Num("sph_cfl", cfl_);
  if (contrast_ != 1)
    j->Num("sph_density_contrast", contrast_)
        .Num("sph_dense_rho", scene_->dense.rho)
        .Num("sph_gravity", scene_->gravity);
  pressure_.Describe(j);
  correct_.Describe(j);
  continuity_.Describe(j);
  shifting_.Describe(j);
  for (const auto &e : effects_) e->Describe(j);
  search_.Describe(j);
  j->Num("sph_skin", s_.skin).Int("sph_skin_exceeded", skin_exceeded_);
  j->Int("sph_migrations", s_.P.migrations).Int("sph_wall_crossings", crossings_);
  j->Str("ambient_model", scene_ && scene_->Void() ? "void" : "particles");
  j->Str("sph_ambient", ambient_reason_.empty() ? ambient_names[ambient_]
                                                : (std::string("auto (") + ambient_reason_ + ")").c_str());
}

} // namespace

std::vector<std::string> SphProvidedEffects() {
  return {"gravity", "viscosity", "interface", "surface_tension", "diffusion"};
}
std::unique_ptr<Method> SphCreate() {
  return std::make_unique<SphMethod>();
}

} // namespace dcflow
