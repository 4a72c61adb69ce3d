#include "common/columns.hpp"

namespace dcflow {

const std::vector<Column> &DiagnosticsColumns() {
  static const std::vector<Column> cols = {
      // Every run.
      {"step", "1", "step number"},
      {"t", "s", "simulated time", true},
      {"t_over_t0", "1", "t / t0, t0 = sqrt(H / g') (0 where the scene has no g')", true},
      {"dt", "s", "the step just taken"},
      {"front_x", "m",
       "front: the largest x where the bottom cell row's dense fraction is above 1/2 (ISPH: the dense "
       "particles "
       "within a spacing of the floor)",
       true},
      {"mass_dense", "kg/m", "mass of the dense fluid, per metre of depth", true},
      {"kinetic_energy", "J/m",
       "kinetic energy of both fluids, per metre of depth (LES: the staggered grid's, each face's velocity "
       "squared)",
       true},
      {"ppe_iterations", "1", "iterations of the step's pressure solve"},
      {"wall_s", "s", "wall-clock time since the run started (a restart goes on from the checkpoint's)"},
      {"cfl", "1", "advective Courant number of the step"},
      {"nose_x", "m", "the foremost point of the dense fluid over every row (0 without a dense fluid)", true},
      // VOF-LES.
      {"f_min", "1",
       "smallest dense fraction of a cell (ISPH, effect diffusion: of a particle; 0 when bounded)", true},
      {"f_max", "1",
       "largest dense fraction of a cell (ISPH, effect diffusion: of a particle; 1 when bounded)", true},
      {"u_max", "m/s", "largest speed (LES: cell-centred; ISPH: of a fluid particle)", true},
      {"p_max", "Pa", "largest pressure (LES: less the ambient's hydrostatic part)", true},
      {"div_max", "1/s", "LES: largest |div u| of a cell after the projection", true},
      {"mom_iterations", "1", "LES: iterations of the implicit momentum solves (-les_viscous implicit)"},
      {"f_clip", "1", "LES: largest excursion outside [0, 1] the step's VOF transport clipped"},
      {"ppe_pc_rebuilt", "1",
       "1 when the step built a new pressure preconditioner (-les_ppe_reuse_pc, -sph_ppe_reuse_pc)"},
      {"nut_ratio_max", "1", "LES: largest eddy viscosity over the molecular one, nu_t / nu (-les_sgs)",
       true},
      {"sgs_coef_mean", "1", "LES: mean (C_s D)^2 over the cells, D the Van Driest damping (-les_sgs)", true},
      // ISPH.
      {"y_max", "m", "ISPH: height of the highest fluid particle", true},
      {"rho_err_max", "1", "ISPH: largest density deviation |rho* - rho0| / rho0 of the step (eq. 5)"},
      {"free_surface", "1", "ISPH: particles held at p = 0 as free surface"},
      {"wall_crossings", "1", "ISPH: particles the wall guard put back so far"},
      {"in_wall", "1", "ISPH: fluid particles beyond a wall (always 0)"},
      {"nbr_rebuilds", "1", "ISPH: neighbour-list builds so far"},
      {"ppe_residual", "1", "ISPH: relative residual ||r|| / ||b|| of the step's pressure solve"},
      {"nn_min", "1", "ISPH: smallest nearest-neighbour distance of an interior particle, over dx", true},
      {"nn_p01", "1", "ISPH: 1st percentile of the nearest-neighbour distance over dx (clumping)", true},
      {"nn_p99", "1", "ISPH: 99th percentile of the nearest-neighbour distance over dx (gaps)", true},
      {"nn_max", "1", "ISPH: largest nearest-neighbour distance of an interior particle, over dx", true},
      {"nbr_missed", "1", "ISPH: pairs inside the support the lists missed, so far (-sph_check_neighbours)"},
  };
  return cols;
}

const Column *FindColumn(const std::string &name) {
  for (const auto &c : DiagnosticsColumns())
    if (name == c.name) return &c;
  return nullptr;
}

std::string ColumnsMarkdown() {
  std::string s = "| column | unit | meaning | in a row between two steps |\n|---|---|---|---|\n";
  for (const auto &c : DiagnosticsColumns())
    s += std::string("| `") + c.name + "` | " + c.unit + " | " + c.meaning + " | " +
         (c.state ? "interpolated" : "the step's") + " |\n";
  return s;
}

} // namespace dcflow
