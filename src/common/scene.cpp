#include "common/scene.hpp"
#include "common/options.hpp"
#include <cmath>

namespace dcflow {

static const char *const bc_names[] = {"wall", "slip", "outflow", "open", "periodic"};
static const char *const flow_names[] = {"none", "taylor_green"};
static const char *const side_names[] = {"left", "right", "bottom", "top"};

const char *BcName(Bc b) {
  return bc_names[(int)b];
}
const char *SideName(int side) {
  return side_names[side];
}

bool Scene::InDense(PetscReal x, PetscReal y) const {
  // Across a periodic pair of sides a shape wraps: the point's images one period away count too.
  const int ni = PeriodicX() ? 1 : 0, nj = PeriodicY() ? 1 : 0;
  for (int dj = -nj; dj <= nj; ++dj)
    for (int di = -ni; di <= ni; ++di) {
      const PetscReal xi = x + di * lx, yj = y + dj * ly;
      for (const auto &b : dense_regions)
        if (b.Contains(xi, yj)) return true;
      for (const auto &c : dense_circles)
        if (c.Contains(xi, yj)) return true;
    }
  return false;
}

namespace {
// Whether [c - r, c + r] fits in [0, L]: inside it, or, along a periodic direction, centred inside it and no
// longer than a period (the part past a side wraps to the other).
bool Fits(double c, double r, double L, bool periodic) {
  return periodic ? c >= 0 && c <= L && 2 * r <= L : c - r >= 0 && c + r <= L;
}
} // namespace

PetscErrorCode SceneFromOptions(Scene *s) {
  static const char *reals[] = {"-domain_lx",       "-domain_ly",   "-gravity",      "-dense_rho",
                                "-dense_nu",        "-ambient_rho", "-ambient_nu",   "-surface_tension_sigma",
                                "-diffusion_kappa", "-t_end",       "-length_scale", "-gravity_x"};
  char name[256] = "custom", effects[1024] = "";
  PetscReal region[64] = {0}, circle[63] = {0},
            ellipse[64] = {0}; // zeros: -help prints the first as the default
  PetscInt nregion = 64, ncircle = 63, nellipse = 64;
  PetscBool set_circle = PETSC_FALSE, set_ellipse = PETSC_FALSE;
  PetscBool set_lx = PETSC_FALSE, set_ly = PETSC_FALSE, set_tend = PETSC_FALSE, set_region = PETSC_FALSE,
            set_H = PETSC_FALSE;
  PetscInt bc[4] = {0, 0, 0, 0}, flow = 0;
  PetscBool set_u0 = PETSC_FALSE;
  PetscReal H = 0;
  PetscFunctionBeginUser;
  for (const char *o : reals) PetscCall(OptionCheckReal(o));
  PetscCall(OptionCheckRealArray("-dense_region"));
  PetscCall(OptionCheckRealArray("-dense_circle"));
  PetscCall(OptionCheckRealArray("-dense_ellipse"));

  s->dense = {1000.0, 1e-6};
  s->ambient = {1000.0, 1e-6};
  s->gravity = 9.81;
  PetscOptionsBegin(PETSC_COMM_WORLD, NULL, "Scene: the physics of the run (petsc_options/scenes/)", "Scene");
  PetscCall(PetscOptionsString("-scene", "Scene name (names the default output folder)", "", name, name,
                               sizeof name, NULL));
  PetscCall(PetscOptionsReal("-domain_lx", "Domain length [m] (x from 0 to lx)", "", s->lx, &s->lx, &set_lx));
  PetscCall(PetscOptionsReal("-domain_ly", "Domain height [m] (y from 0 to ly)", "", s->ly, &s->ly, &set_ly));
  for (int k = 0; k < 4; ++k) {
    char opt[32], help[256];
    PetscCall(PetscSNPrintf(opt, sizeof opt, "-bc_%s", side_names[k]));
    PetscCall(PetscSNPrintf(help, sizeof help,
                            "Boundary on the %s side: wall (no-slip), slip (free-slip/symmetry), outflow "
                            "(convective), open (free surface), periodic (with the opposite side)",
                            side_names[k]));
    PetscCall(PetscOptionsEList(opt, help, "", bc_names, 5, bc_names[bc[k]], &bc[k], NULL));
  }
  PetscCall(PetscOptionsString("-effects",
                               "Comma list of effects: gravity,viscosity,interface,surface_tension,diffusion",
                               "", effects, effects, sizeof effects, NULL));
  PetscCall(PetscOptionsReal("-gravity", "Gravity [m/s^2], acting in -y (effect gravity)", "", s->gravity,
                             &s->gravity, NULL));
  PetscCall(
      PetscOptionsReal("-gravity_x",
                       "Body force along +x [m/s^2] (effect gravity): a tilted channel, or the drive of "
                       "a periodic channel flow",
                       "", s->gravity_x, &s->gravity_x, NULL));
  PetscCall(PetscOptionsReal("-dense_rho", "Density of the dense fluid [kg/m^3]", "", s->dense.rho,
                             &s->dense.rho, NULL));
  PetscCall(PetscOptionsReal("-dense_nu", "Kinematic viscosity of the dense fluid [m^2/s] (effect viscosity)",
                             "", s->dense.nu, &s->dense.nu, NULL));
  PetscCall(PetscOptionsReal("-ambient_rho", "Density of the ambient fluid [kg/m^3]; 0 = void (free surface)",
                             "", s->ambient.rho, &s->ambient.rho, NULL));
  PetscCall(PetscOptionsReal("-ambient_nu",
                             "Kinematic viscosity of the ambient fluid [m^2/s] (effect viscosity)", "",
                             s->ambient.nu, &s->ambient.nu, NULL));
  PetscCall(OptionsRealArray(PetscOptionsObject, "-dense_region",
                             "Box(es) of dense fluid x0,y0,x1,y1[,x0,y0,x1,y1...] [m]", region, 0, &nregion,
                             &set_region));
  PetscCall(OptionsRealArray(PetscOptionsObject, "-dense_circle",
                             "Disc(s) of dense fluid cx,cy,r[,cx,cy,r...] [m]", circle, 0, &ncircle,
                             &set_circle));
  PetscCall(
      OptionsRealArray(PetscOptionsObject, "-dense_ellipse",
                       "Ellipse(s) of dense fluid cx,cy,rx,ry[,...], semi-axes rx along x and ry along y [m] "
                       "(an oscillating drop)",
                       ellipse, 0, &nellipse, &set_ellipse));
  PetscCall(PetscOptionsReal("-surface_tension_sigma",
                             "Surface tension coefficient [N/m] (effect surface_tension)", "", s->sigma,
                             &s->sigma, NULL));
  PetscCall(PetscOptionsReal("-diffusion_kappa",
                             "Diffusivity of the density scalar [m^2/s] (effect diffusion)", "", s->kappa,
                             &s->kappa, NULL));
  PetscCall(PetscOptionsReal("-t_end", "End time [s]", "", s->t_end, &s->t_end, &set_tend));
  PetscCall(PetscOptionsReal("-length_scale", "Length scale H [m] (default: height of the dense region)", "",
                             H, &H, &set_H));
  PetscCall(PetscOptionsEList(
      "-initial_flow",
      "Initial velocity: none (rest), taylor_green (square box, slip walls or periodic sides)", "",
      flow_names, 2, flow_names[flow], &flow, NULL));
  PetscCall(PetscOptionsReal("-initial_flow_u0", "Velocity scale U0 of the initial flow [m/s]", "",
                             s->initial_u0, &s->initial_u0, &set_u0));
  PetscOptionsEnd();

  s->name = name;
  s->initial_flow = (Scene::InitialFlow)flow;
  for (int k = 0; k < 4; ++k) s->bc[k] = (Bc)bc[k];
  for (const auto &e : SplitList(effects)) s->effects.Add(e);
  PetscCall(EffectsValidate(s->effects));

  DcCheckInput(set_lx && set_ly, "options -domain_lx and -domain_ly are required: give a scene, e.g. "
                                 "-options_file petsc_options/scenes/lock_exchange.opts");
  PetscCall(OptionRequirePositive("-domain_lx", s->lx));
  PetscCall(OptionRequirePositive("-domain_ly", s->ly));
  DcCheckInput(set_tend, "option -t_end is required (end time [s])");
  PetscCall(OptionRequirePositive("-t_end", s->t_end));
  PetscCall(OptionRequirePositive("-dense_rho", s->dense.rho));
  PetscCall(OptionRequireNonNegative("-ambient_rho", s->ambient.rho));
  PetscCall(OptionRequireNonNegative("-dense_nu", s->dense.nu));
  PetscCall(OptionRequireNonNegative("-ambient_nu", s->ambient.nu));
  // Physically sane, not merely finite: beyond these g', t0 and the stable step lose their meaning (a 1e10 m
  // channel made the pressure solve's set-up hang; 1e300 kg/m^3 collapsed the step to 1e-151 s).
  const struct {
    const char *name;
    PetscReal v, lo, hi;
    const char *range;
  } sane[] = {{"-domain_lx", s->lx, 1e-6, 1e6, "1e-6 to 1e6 m"},
              {"-domain_ly", s->ly, 1e-6, 1e6, "1e-6 to 1e6 m"},
              {"-dense_rho", s->dense.rho, 1e-3, 1e5, "1e-3 to 1e5 kg/m^3"},
              {"-dense_nu", s->dense.nu, 0, 1e2, "0 to 100 m^2/s"},
              {"-ambient_nu", s->ambient.nu, 0, 1e2, "0 to 100 m^2/s"},
              {"-gravity", s->gravity, 0, 1e4, "0 to 1e4 m/s^2"},
              {"-gravity_x", std::fabs(s->gravity_x), 0, 1e4, "-1e4 to 1e4 m/s^2"},
              {"-surface_tension_sigma", s->sigma, 0, 1e2, "0 to 100 N/m"},
              {"-diffusion_kappa", s->kappa, 0, 1e2, "0 to 100 m^2/s"},
              {"-t_end", s->t_end, 0, 1e9, "up to 1e9 s"}};
  for (const auto &c : sane)
    DcCheckInput(c.v >= c.lo && c.v <= c.hi, "option %s: %.6g lies outside the sane range, %s", c.name,
                 (double)c.v, c.range);
  DcCheckInput(s->ambient.rho == 0 || (s->ambient.rho >= 1e-3 && s->ambient.rho <= 1e5),
               "option -ambient_rho: %.6g lies outside the sane range, 1e-3 to 1e5 kg/m^3 (or 0: void)",
               (double)s->ambient.rho);
  DcCheckInput(s->lx / s->ly <= 1e5 && s->ly / s->lx <= 1e5,
               "options -domain_lx %.6g, -domain_ly %.6g: an aspect ratio above 1e5", (double)s->lx,
               (double)s->ly);
  if (!s->effects.Has("viscosity")) s->dense.nu = s->ambient.nu = 0;
  if (s->effects.Has("gravity")) {
    PetscCall(OptionRequireNonNegative("-gravity", s->gravity));
    DcCheckInput(s->gravity > 0 || s->gravity_x != 0,
                 "options -gravity 0 and -gravity_x 0: effect gravity needs a body force (or drop it from "
                 "-effects)");
  } else
    s->gravity = s->gravity_x = 0;
  // Periodic boundaries pair up: left with right, bottom with top (which pairs a method provides, it checks).
  for (int k : {(int)Left, (int)Bottom})
    DcCheckInput((s->bc[k] == Bc::Periodic) == (s->bc[k + 1] == Bc::Periodic),
                 "options -bc_%s %s and -bc_%s %s: periodic needs both sides periodic", side_names[k],
                 bc_names[(int)s->bc[k]], side_names[k + 1], bc_names[(int)s->bc[k + 1]]);
  if (s->effects.Has("surface_tension")) PetscCall(OptionRequirePositive("-surface_tension_sigma", s->sigma));
  if (s->effects.Has("diffusion")) PetscCall(OptionRequirePositive("-diffusion_kappa", s->kappa));

  if (s->TwoPhase()) {
    DcCheckInput(
        set_region || set_circle || set_ellipse,
        "option -dense_region (or -dense_circle, -dense_ellipse) is required with effect interface or "
        "diffusion");
    DcCheckInput(
        !s->effects.Has("gravity") || s->dense.rho > s->ambient.rho,
        "options -dense_rho %.6g and -ambient_rho %.6g: the dense fluid must be denser than the ambient",
        (double)s->dense.rho, (double)s->ambient.rho);
  } else {
    DcCheckInput(!set_region && !set_circle && !set_ellipse,
                 "option -dense_region/-dense_circle/-dense_ellipse needs effect interface or diffusion in "
                 "-effects (-effects %s)",
                 s->effects.Joined().c_str());
    DcCheckInput(s->ambient.rho > 0,
                 "option -ambient_rho: a single-fluid scene needs a fluid (got 0 = void)");
  }
  if (set_region) {
    DcCheckInput(nregion > 0 && nregion % 4 == 0,
                 "option -dense_region: needs 4 numbers per box x0,y0,x1,y1 (got %d numbers)", (int)nregion);
    for (PetscInt k = 0; k < nregion; k += 4) {
      Box b{region[k], region[k + 1], region[k + 2], region[k + 3]};
      DcCheckInput(b.x0 < b.x1 && b.y0 < b.y1,
                   "option -dense_region: box %.6g,%.6g,%.6g,%.6g needs x0 < x1 and y0 < y1", (double)b.x0,
                   (double)b.y0, (double)b.x1, (double)b.y1);
      DcCheckInput(b.x0 >= 0 && b.y0 >= 0 && b.x1 <= s->lx && b.y1 <= s->ly,
                   "option -dense_region: box %.6g,%.6g,%.6g,%.6g lies outside the domain [0,%.6g]x[0,%.6g]",
                   (double)b.x0, (double)b.y0, (double)b.x1, (double)b.y1, (double)s->lx, (double)s->ly);
      s->dense_regions.push_back(b);
    }
  }

  if (s->initial_flow == Scene::InitialFlow::TaylorGreen) {
    DcCheckInput(
        std::fabs(s->lx - s->ly) <= 1e-12 * s->lx,
        "option -initial_flow taylor_green: needs a square domain (-domain_lx %.6g, -domain_ly %.6g)",
        (double)s->lx, (double)s->ly);
    // Slip walls are the symmetry lines of one vortex (k = pi / L); periodic sides hold a period of four
    // (k = 2 pi / L; Scene::TaylorGreenK).
    const Bc kind = s->bc[0] == Bc::Periodic ? Bc::Periodic : Bc::Slip;
    for (int k = 0; k < 4; ++k)
      DcCheckInput(s->bc[k] == kind,
                   "option -initial_flow taylor_green: needs -bc_%s %s like -bc_left (is %s): slip walls or "
                   "periodic sides all round",
                   side_names[k], bc_names[(int)kind], bc_names[(int)s->bc[k]]);
    PetscCall(OptionRequirePositive("-initial_flow_u0", s->initial_u0));
  } else
    DcCheckInput(!set_u0, "option -initial_flow_u0 needs -initial_flow taylor_green");

  if (set_circle) {
    DcCheckInput(ncircle > 0 && ncircle % 3 == 0,
                 "option -dense_circle: needs 3 numbers per disc cx,cy,r (got %d numbers)", (int)ncircle);
    for (PetscInt k = 0; k < ncircle; k += 3) {
      Circle c{circle[k], circle[k + 1], circle[k + 2], circle[k + 2]};
      DcCheckInput(c.r > 0, "option -dense_circle: radius %.6g must be > 0", (double)c.r);
      DcCheckInput(
          Fits(c.cx, c.r, s->lx, s->PeriodicX()) && Fits(c.cy, c.r, s->ly, s->PeriodicY()),
          "option -dense_circle: disc %.6g,%.6g,%.6g lies outside the domain [0,%.6g]x[0,%.6g] (across "
          "a periodic side: centre inside, diameter at most the period)",
          (double)c.cx, (double)c.cy, (double)c.r, (double)s->lx, (double)s->ly);
      s->dense_circles.push_back(c);
    }
  }
  if (set_ellipse) {
    DcCheckInput(nellipse > 0 && nellipse % 4 == 0,
                 "option -dense_ellipse: needs 4 numbers per ellipse cx,cy,rx,ry (got %d numbers)",
                 (int)nellipse);
    for (PetscInt k = 0; k < nellipse; k += 4) {
      Circle c{ellipse[k], ellipse[k + 1], ellipse[k + 2], ellipse[k + 3]};
      DcCheckInput(c.r > 0 && c.ry > 0, "option -dense_ellipse: semi-axes %.6g,%.6g must be > 0", (double)c.r,
                   (double)c.ry);
      DcCheckInput(
          Fits(c.cx, c.r, s->lx, s->PeriodicX()) && Fits(c.cy, c.ry, s->ly, s->PeriodicY()),
          "option -dense_ellipse: ellipse %.6g,%.6g,%.6g,%.6g lies outside the domain [0,%.6g]x[0,%.6g] "
          "(across a periodic side: centre inside, axis at most the period)",
          (double)c.cx, (double)c.cy, (double)c.r, (double)c.ry, (double)s->lx, (double)s->ly);
      s->dense_circles.push_back(c);
    }
  }

  // Derived scales.
  if (set_H) {
    PetscCall(OptionRequirePositive("-length_scale", H));
    s->H = H;
  } else if (!s->dense_circles.empty() && s->dense_regions.empty()) {
    s->H = s->dense_circles[0].r + s->dense_circles[0].ry;
  } else if (!s->dense_regions.empty()) {
    PetscReal y0 = s->ly, y1 = 0, x0 = s->lx, x1 = 0;
    for (const auto &b : s->dense_regions) {
      y0 = PetscMin(y0, b.y0), y1 = PetscMax(y1, b.y1), x0 = PetscMin(x0, b.x0), x1 = PetscMax(x1, b.x1);
    }
    s->H = y1 - y0;
  } else
    s->H = s->ly;
  // Dam-break scales apply to a free-surface release (an ambient at least 100x lighter, or void).
  if (!s->dense_regions.empty() && s->dense.rho >= 100 * s->ambient.rho) {
    PetscReal x0 = s->lx, x1 = 0;
    for (const auto &b : s->dense_regions) x0 = PetscMin(x0, b.x0), x1 = PetscMax(x1, b.x1);
    s->column_width = x1 - x0;
  }
  if (s->gravity > 0 && s->TwoPhase()) {
    DcCheckInput(
        s->Void() || s->dense.rho - s->ambient.rho >= 1e-7 * s->ambient.rho,
        "options -dense_rho %.9g and -ambient_rho %.9g: a density difference below 1e-7 of the ambient "
        "makes g' and t0 meaningless",
        (double)s->dense.rho, (double)s->ambient.rho);
    s->gprime = s->Void() ? s->gravity : s->gravity * (s->dense.rho - s->ambient.rho) / s->ambient.rho;
    s->t0 = std::sqrt(s->H / s->gprime);
    if (s->column_width > 0) s->T_scale = std::sqrt(2 * s->gravity / s->column_width);
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

void SceneDefine(const Scene &s, Definition *d) {
  d->Add("-scene", s.name);
  d->Add("-domain_lx", s.lx);
  d->Add("-domain_ly", s.ly);
  for (int k = 0; k < 4; ++k) d->Add(std::string("-bc_") + side_names[k], bc_names[(int)s.bc[k]]);
  d->Add("-effects", s.effects.Joined());
  d->Add("-gravity", s.gravity);
  d->Add("-gravity_x", s.gravity_x);
  d->Add("-dense_rho", s.dense.rho);
  d->Add("-dense_nu", s.dense.nu);
  d->Add("-ambient_rho", s.ambient.rho);
  d->Add("-ambient_nu", s.ambient.nu);
  auto list = [](const std::vector<double> &v) {
    std::string t;
    char b[64];
    for (double x : v) std::snprintf(b, sizeof b, "%s%.17g", t.empty() ? "" : ",", x), t += b;
    return t.empty() ? std::string("none") : t;
  };
  std::vector<double> boxes, ellipses;
  for (const auto &b : s.dense_regions) boxes.insert(boxes.end(), {b.x0, b.y0, b.x1, b.y1});
  for (const auto &c : s.dense_circles) ellipses.insert(ellipses.end(), {c.cx, c.cy, c.r, c.ry});
  d->Add("-dense_region", list(boxes));
  d->Add("-dense_ellipse", list(ellipses)); // discs too, as ellipses of equal semi-axes
  d->Add("-surface_tension_sigma", s.sigma);
  d->Add("-diffusion_kappa", s.kappa);
  d->Add("-initial_flow", flow_names[(int)s.initial_flow]);
  d->Add("-initial_flow_u0", s.initial_u0);
  d->Add("-length_scale", s.H);
}

} // namespace dcflow
