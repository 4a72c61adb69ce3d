// The wall particles of the ISPH: -sph_wall_layers rows of fixed particles behind each wall side (Shao & Lo
// 2003's dummy particles under -sph_wall_pressure dummy, the default):
//   - the first layer solves the PPE like the fluid wherever a fluid particle's support reaches it;
//   - the outer layers, whose own SPH Laplacian the end of the wall cuts, carry their first-layer partner's
//     pressure continued hydrostatically, p_a = p_q + g (rho0_a - rho_ref(y_a)) (y_q - y_a), as Dirichlet
//     rows;
//   - a wall particle next to free-surface fluid only (above the water line) has p = 0 like the surface; one
//     out of the fluid's reach is not in the system at all.
// Under -sph_wall_pressure neumann a wall particle instead stands in as each fluid neighbour's mirror
// (SphState::WallJump). The guard reflects a fluid particle that a step carried past a wall line.
#include "sph/rooms.hpp"
#include <algorithm>
#include <unordered_map>
#include <utility>

namespace dcflow::sph {

// The projection's Neumann condition dp/dn = rho u~.n / dt (n into the wall; the corrected velocity then has
// no normal component there) across the offset from a to b in each direction b lies beyond a wall (both in a
// corner: one normal per corner particle put a jump of ~5e4 Pa between neighbours where a dam-break front hit
// the side wall); along a side wall the body force's hydrostatic variation. At rest u~ = g dt and this is the
// hydrostatic rho g (y_a - y_b).
double SphState::WallJump(PetscInt a, PetscInt b, double dt) const {
  const Scene &sc = *scene;
  const bool bx = (ctx.wall[Left] && xs[b] < 0) || (ctx.wall[Right] && xs[b] > sc.lx),
             by = (ctx.wall[Bottom] && ys[b] < 0) || (ctx.wall[Top] && ys[b] > sc.ly);
  const double dxw = xs[b] - xs[a], dyw = ys[b] - ys[a];
  const double fy = gravity ? GravityAcceleration(ctx, a) : 0.0, fx = periodic ? 0.0 : ctx.gx;
  return ctx.rho0[a] * ((bx ? dxw * us[a] / dt : dxw * fx) + (by ? dyw * vs[a] / dt : dyw * fy));
}

// The first-layer wall particle at the position clamped to the band next to the fluid box (owned or ghost:
// within two spacings, so inside the halo).
PetscErrorCode WallPartners(SphState &s) {
  PetscFunctionBeginUser;
  const Particles &P = s.P;
  const PetscInt nx = s.nx, ny = s.ny, L = s.layers, W = nx + 2 * L + 2;
  auto key = [&](PetscInt i, PetscInt j) { return (j + L + 1) * W + (i + L + 1); };
  std::unordered_map<PetscInt, PetscInt> at;
  std::vector<std::pair<PetscInt, PetscInt>> ij(P.n_all, {0, 0});
  for (PetscInt a = 0; a < P.n_all; ++a)
    if (!s.Fluid(a)) {
      ij[a] = {(PetscInt)std::lround(P.x[a] / s.ex - 0.5), (PetscInt)std::lround(P.y[a] / s.ey - 0.5)};
      // A periodic ghost lies up to the search radius beyond the ends: outside the key's range, and never a
      // partner (partners share their column).
      if (ij[a].first < -L - 1 || ij[a].first > nx + L) continue;
      at.emplace(key(ij[a].first, ij[a].second), a);
    }
  s.partner.assign(P.n_all, -1);
  for (PetscInt a = 0; a < P.n_own; ++a) {
    if (s.Fluid(a)) continue;
    // (under an open top the side walls' rows above the box are their own first layer's)
    const PetscInt i = ij[a].first, j = ij[a].second, ic = std::clamp<PetscInt>(i, -1, nx),
                   jc = s.ctx.wall[Top] ? std::clamp<PetscInt>(j, -1, ny) : std::max<PetscInt>(j, -1);
    if (ic == i && jc == j) continue; // the first layer solves the PPE
    auto it = at.find(key(ic, jc));
    PetscCheck(it != at.end(), PETSC_COMM_SELF, PETSC_ERR_PLIB, "wall particle %lld: no first-layer partner",
               (long long)P.gid[a]);
    s.partner[a] = it->second;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode WallRows(SphState &s) {
  PetscFunctionBeginUser;
  const Particles &P = s.P;
  PpeSystem &sys = s.sys;
  const PetscInt n = P.n_own;
  for (PetscInt a = 0; a < n; ++a) {
    if (s.Fluid(a)) continue;
    bool fluid = false, interior = false;
    for (int j = s.act_off[a]; j < s.act_off[a + 1]; ++j) { // the pairs inside the support
      const int b = s.nl.index[s.act_k[j]];
      if (!s.Fluid(b)) continue;
      fluid = true, interior |= sys.dirichlet[b] == RowSolved;
    }
    sys.dirichlet[a] = !fluid || s.wallp == WallPressure::Neumann
                           ? RowOutside
                           : (!interior ? RowSurface : (s.partner[a] >= 0 ? RowGiven : RowSolved));
  }
  // 0 on the free surface; on an outer wall layer the last step's pressure of its partner in the first layer
  // plus the hydrostatic difference.
  sys.fixed.assign(P.n_all, 0.0);
  for (PetscInt a = 0; a < n; ++a)
    if (sys.dirichlet[a] == RowGiven) {
      const PetscInt q = s.partner[a];
      sys.fixed[a] =
          P.p[q] +
          (s.gravity ? s.scene->gravity * (s.ctx.rho0[a] - s.ctx.RhoRef(P.y[a])) * (P.y[q] - P.y[a]) : 0.0);
    }
  PetscFunctionReturn(PETSC_SUCCESS);
}

int WallGuard(SphState &s, PetscInt a) {
  const Scene &sc = *s.scene;
  const bool *w = s.ctx.wall;
  auto &xn = s.xn, &yn = s.yn, &un = s.un, &vn = s.vn;
  int c = 0;
  if (w[Left] && xn[a] < 0) xn[a] = -xn[a], un[a] = std::max(un[a], 0.0), ++c;
  if (w[Right] && xn[a] > sc.lx) xn[a] = 2 * sc.lx - xn[a], un[a] = std::min(un[a], 0.0), ++c;
  if (w[Bottom] && yn[a] < 0) yn[a] = -yn[a], vn[a] = std::max(vn[a], 0.0), ++c;
  if (w[Top] && yn[a] > sc.ly) yn[a] = 2 * sc.ly - yn[a], vn[a] = std::min(vn[a], 0.0), ++c;
  return c;
}

} // namespace dcflow::sph
