// The scene parser, derived scales and effect checks (src/common/scene.cpp, effects.cpp), on any rank count.
#include "common/effects.hpp"
#include "common/method.hpp"
#include "common/scene.hpp"
#include "unit/check.hpp"
#include "unit/scene_options.hpp"
#include <string>

using namespace dcflow;

static const char *lock =
    "-domain_lx 2 -domain_ly 0.2 -effects gravity,viscosity,interface -gravity 9.81 -dense_rho 1012 "
    "-ambient_rho 998 -dense_nu 1e-6 -ambient_nu 1e-6 -dense_region 0,0,0.3,0.2 -t_end 12 -bc_top slip";

static PetscErrorCode Parse(const std::string &opts, Scene *s) {
  return dctest::ParseScene(opts, s);
}

int main(int argc, char **argv) {
  PetscCall(PetscInitialize(&argc, &argv, NULL, NULL));
  Scene s;
  CHECK(Parse(lock, &s) == 0);
  // Paper section 4: g' = g (1012 - 998)/998; H = the lock height 0.2 m; t0 = sqrt(H/g').
  CHECK_NEAR(s.gprime, 9.81 * 14.0 / 998.0, 1e-12);
  CHECK_NEAR(s.H, 0.2, 1e-15);
  CHECK_NEAR(s.t0, std::sqrt(0.2 / (9.81 * 14.0 / 998.0)), 1e-12);
  CHECK(s.bc[Top] == Bc::Slip && s.bc[Bottom] == Bc::Wall);
  CHECK(s.effects.Has("interface") && !s.effects.Has("diffusion"));
  CHECK(s.InDense(0.1, 0.1) && !s.InDense(0.5, 0.1));
  CHECK(Parse(std::string(lock) + " -length_scale 0.1", &s) == 0);
  CHECK_NEAR(s.H, 0.1, 1e-15);
  // Dam break with a void ambient: g' = g, column width a and T = t sqrt(2g/a) (Martin & Moyce 1952 scaling).
  CHECK(Parse("-domain_lx 0.8 -domain_ly 0.3 -effects gravity,interface -dense_rho 1000 -ambient_rho 0 "
              "-dense_region 0,0,0.1,0.2 -t_end 1",
              &s) == 0);
  CHECK_NEAR(s.gprime, 9.81, 1e-12);
  CHECK_NEAR(s.column_width, 0.1, 1e-15);
  CHECK_NEAR(s.T_scale, std::sqrt(2 * 9.81 / 0.1), 1e-12);
  CHECK(s.Void());

  // A 3D scene (-domain_lz): a box through the whole depth from 4 numbers, a 3D box from 6; a sphere from 4
  // numbers, one cylinder along z from 3; ellipsoids from 6; front/back periodic wraps the shapes in z.
  const std::string lock3 = std::string(lock) + " -domain_lz 0.1";
  CHECK(Parse(lock3, &s) == 0);
  CHECK(s.ThreeD() && s.bc[Front] == Bc::Wall && s.bc[Back] == Bc::Wall);
  CHECK(s.InDense(0.1, 0.1, 0.0) && s.InDense(0.1, 0.1, 0.1) && !s.InDense(0.5, 0.1, 0.05));
  CHECK(Parse(lock3 + " -dense_region 0,0,0.02,0.3,0.2,0.05", &s) == 0);
  CHECK(s.InDense(0.1, 0.1, 0.03) && !s.InDense(0.1, 0.1, 0.01) && !s.InDense(0.1, 0.1, 0.06));
  CHECK_NEAR(s.H, 0.2, 1e-15);
  CHECK(Parse(lock3 + " -dense_region 0,0,0,0.3,0.2,0.05,1,0,0.05,1.3,0.2,0.1", &s) == 0); // two 3D boxes
  CHECK(s.dense_regions.size() == 2 && s.InDense(1.1, 0.1, 0.07) && !s.InDense(1.1, 0.1, 0.02));
  const std::string drop3 =
      "-domain_lx 1 -domain_ly 1 -domain_lz 1 -effects interface -dense_rho 1 -ambient_rho 1 "
      "-t_end 1 ";
  CHECK(Parse(drop3 + "-dense_circle 0.5,0.5,0.5,0.2", &s) == 0); // a sphere
  CHECK(s.InDense(0.5, 0.5, 0.65) && !s.InDense(0.5, 0.5, 0.75) && !s.InDense(0.65, 0.65, 0.65));
  CHECK(Parse(drop3 + "-dense_circle 0.5,0.5,0.2", &s) == 0); // one cylinder along z
  CHECK(s.InDense(0.5, 0.5, 0.01) && s.InDense(0.5, 0.65, 0.99) && !s.InDense(0.5, 0.75, 0.5));
  CHECK(Parse(drop3 + "-dense_ellipse 0.5,0.5,0.5,0.3,0.2,0.1", &s) == 0); // an ellipsoid
  CHECK(s.InDense(0.75, 0.5, 0.5) && s.InDense(0.5, 0.65, 0.5) && !s.InDense(0.5, 0.5, 0.65));
  CHECK(Parse(drop3 + "-dense_circle 0.5,0.5,0.05,0.2 -bc_front periodic -bc_back periodic", &s) == 0);
  CHECK(s.InDense(0.5, 0.5, 0.9) && !s.InDense(0.5, 0.5, 0.7)); // wrapped across z = 0
  CHECK(Parse(drop3 + "-initial_flow taylor_green -initial_flow_u0 1 -effects viscosity -bc_left periodic "
                      "-bc_right periodic -bc_bottom periodic -bc_top periodic -bc_front periodic "
                      "-bc_back periodic",
              &s) == 0);

  // Bad input is refused (the CLI tests check the messages).
  PetscCall(PetscPushErrorHandler(PetscIgnoreErrorHandler, NULL));
  const char *bad[] = {
      "-domain_lx -2",                                                        // negative size
      "-domain_lx 0",                                                         // zero size
      "-domain_lx abc",                                                       // not a number
      "-dense_region 0,0,2.5,0.2",                                            // outside the domain
      "-dense_region 0.3,0,0.1,0.2",                                          // swapped corners
      "-dense_region 0,0,0.3",                                                // not 4 numbers
      "-effects gravity,viscosity,interfaec",                                 // unknown effect
      "-effects gravity,viscosity,interface,interface",                       // repeated
      "-effects gravity,viscosity,interface,diffusion -diffusion_kappa 1e-9", // mutually exclusive
      "-surface_tension_sigma 0.07",                       // option of an effect that is not listed
      "-dense_rho 990",                                    // dense lighter than ambient
      "-t_end -1",                                         // negative end time
      "-ambient_rho -1",                                   // negative density
      "-gravity 0",                                        // gravity listed but zero
      "-bc_front slip",                                    // a 3D side in a 2D scene
      "-domain_lz -0.1",                                   // negative depth
      "-domain_lz 0.1 -dense_region 0,0,0,0.3,0.2",        // neither 4 nor 6 numbers a box
      "-domain_lz 0.1 -dense_region 0,0,0.05,0.3,0.2,0.2", // outside in z
      "-domain_lz 0.1 -dense_circle 0.5,0.1,0.05,0.1",     // a sphere outside in z
      "-domain_lz 0.1 -bc_front periodic",                 // periodic alone
      "-domain_lz 0.1 -initial_flow taylor_green -initial_flow_u0 1", // not a cube
  };
  for (const char *b : bad) {
    PetscErrorCode ierr = Parse(std::string(lock) + " " + b, &s);
    char what[256];
    std::snprintf(what, sizeof what, "refused: %s", b);
    dctest::Report(ierr == DCFLOW_ERR_INPUT, what, __FILE__, __LINE__);
  }
  PetscCall(PetscPopErrorHandler());

  // The method registry: every method's effects are known effects; a method refuses an effect it lacks, and
  // both take surface tension and diffusion.
  for (const auto &m : MethodRegistry())
    for (const auto &e : m.effects) CHECK(FindEffect(e) != nullptr);
  EffectSet st, diff;
  st.Add("surface_tension");
  diff.Add("diffusion");
  PetscCall(PetscPushErrorHandler(PetscIgnoreErrorHandler, NULL));
  CHECK(MethodCheckEffects("sph", {"gravity", "viscosity"}, diff) == DCFLOW_ERR_INPUT);
  CHECK(MethodCheckEffects("sph", FindMethod("sph")->effects, diff) == 0);
  CHECK(MethodCheckEffects("les", FindMethod("les")->effects, diff) == 0);
  CHECK(MethodCheckEffects("sph", FindMethod("sph")->effects, st) == 0);
  CHECK(MethodCheckEffects("les", FindMethod("les")->effects, st) == 0);
  PetscCall(PetscPopErrorHandler());
  int code = dctest::Finish();
  PetscCall(PetscFinalize());
  return code;
}
