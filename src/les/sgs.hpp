// Sub-grid scale models, the LES slot -les_sgs none|smagorinsky|dynamic (paper section 2-2).
//   nu_t = (C_s D Delta)^2 |S|,  |S| = sqrt(2 S_ij S_ij),  Delta = (dx dy dz)^(1/3)  ("cube root of the
//   volume"; dz = -les_sgs_dz, default dx), D = 1 - exp(-y+/A+) the Van Driest damping at no-slip walls (A+ =
//   26).
// smagorinsky: a fixed C_s (-les_sgs_cs, default 0.17, Lilly 1967).
// dynamic: Germano et al. (1991) with Lilly's (1992) least squares, the paper's eqs. 12-16:
//   L_ij = hat(u_i u_j) - hat(u_i) hat(u_j),  M_ij = Delta^2 (hat(|S| S_ij) - alpha^2 |hat S| hat S_ij),
//   (C_s Delta)^2 = Delta^2 <L_ij M_ij> / (2 <M_kl M_kl>),
// with a top-hat test filter of twice the grid filter (alpha = 2; weights 1/4, 1/2, 1/4 each way) and <.> the
// same filter applied to the numerator and denominator (no homogeneous direction in a lock exchange).
// Negative coefficients (backscatter) are kept but the total viscosity is clipped at zero: nu + nu_t >= 0.
// In 3D (Apply3): the same with the nine-component strain, Delta = (dx dy dz)^(1/3), a 27-point test filter,
// and, with -les_sgs_average spanwise, Lilly's (1992) averaging of <L M> and <M M> along z, the homogeneous
// direction of a spanwise-periodic lock exchange (a periodic z is not homogeneous in general: the 3D
// Taylor-Green vortex), the test filter's local average otherwise; Van Driest damping by the nearest no-slip
// wall of six.
// The model adds rho nu_t to the cell viscosity used by the viscous stress (momentum.hpp). "none" allocates
// nothing.
#pragma once
#include "les/grid.hpp"
#include <vector>

namespace dcflow {

enum class SgsModel { None = 0, Smagorinsky = 1, Dynamic = 2 };

class Sgs {
public:
  PetscErrorCode SetFromOptions(SgsModel model);
  PetscErrorCode SetUp(const LesGrid &g, const Scene &s);
  PetscErrorCode Destroy();
  // MUl (ghosted) holds the molecular viscosity on entry and mu + rho nu_t on exit; Ul, Vl ghosted
  // velocities.
  PetscErrorCode Apply(const LesGrid &g, Vec Ul, Vec Vl, Vec RHOl, Vec MUl);
  // The same on a 3D grid, Xl = the ghosted u, v, w.
  PetscErrorCode Apply3(const LesGrid &g, const Vec Xl[3], Vec RHOl, Vec MUl);
  SgsModel Model() const { return model_; }
  PetscReal NutRatioMax() const { return nut_ratio_max_; } // max nu_t / nu over the cells, last Apply
  PetscReal NutMax() const { return nut_max_; }
  void SetNutMax(PetscReal v) { nut_max_ = v; }     // a restart: the last step's, which bounds the next step
  PetscReal CoefMean() const { return coef_mean_; } // mean (C_s D)^2 over the cells, last Apply
  PetscReal cs = 0.17, dz = 0, aplus = 26;
  PetscBool van_driest = PETSC_TRUE;
  PetscBool spanwise = PETSC_FALSE; // -les_sgs_average spanwise
  // Velocity gradients of the strain rate: second-order compact, or the paper's fourth-order central
  // (staggered: (27 (a_{k+1} - a_k) - (a_{k+2} - a_{k-1})) / 24h). The pressure gradient stays second-order
  // compact on the MAC faces: the projection must make the velocity exactly solenoidal for the VOF.
  PetscBool fourth_order = PETSC_FALSE;

private:
  SgsModel model_ = SgsModel::None;
  const Scene *scene_ = nullptr;
  PetscReal delta_ = 0, nu_ = 0, nut_ratio_max_ = 0, nut_max_ = 0, coef_mean_ = 0;
  PetscLogEvent ev_ = 0;
  std::vector<Vec> w_; // global work fields
  Vec wl_ = nullptr;   // local (ghosted) work field
  Vec nutl_ = nullptr; // ghosted nu_t
  PetscErrorCode Filter(const LesGrid &g, Vec in, Vec out);
  PetscErrorCode WallShear(const LesGrid &g, Vec Ul, Vec Vl, std::vector<double> *ut);
  // 3D: the test filter, the friction velocity of each wall cell of the six sides, the z-line average, and
  // the coefficient, nu_t and mu of the cells from |S| (in w_) and, with the dynamic model, <LM> and <MM>.
  PetscErrorCode Filter3(const LesGrid &g, Vec in, Vec out);
  PetscErrorCode WallShear3(const LesGrid &g, const Vec Xl[3], std::vector<double> *ut);
  PetscErrorCode AverageZ(const LesGrid &g, Vec a);
  PetscErrorCode Viscosity3(const LesGrid &g, const Vec Xl[3], Vec RHOl, Vec MUl);
  bool lilly_z_ = false;
  PetscInt average_ = 0;
  PetscBool average_set_ = PETSC_FALSE;
};

} // namespace dcflow
