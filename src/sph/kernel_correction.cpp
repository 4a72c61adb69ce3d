// The kernel-gradient correction of Bonet & Lok (1999) at the predicted positions x~: for each owned particle
// the moment matrix M_a = sum_b V_b grad_a W_ab (x_b - x_a)^T (the identity on a full lattice) and L_a its
// inverse, so that the corrected gradient sum_b V_b f_ab L_a grad_a W_ab is exact for a linear f also where
// the support is cut (the free surface). Needed by the difference gradient (-sph_pressure_gradient difference
// with -sph_gradient_correction) and the PPE's -sph_laplacian_correction; computed only for them.
#include "common/log.hpp"
#include "sph/rooms.hpp"

namespace dcflow::sph {

PetscErrorCode KernelCorrection(SphState &s) {
  PetscLogEvent ev;
  PetscFunctionBeginUser;
  PetscCall(LogEvent("KernelCorrection", &ev));
  PetscCall(PetscLogEventBegin(ev, 0, 0, 0, 0));
  const PetscInt n = s.P.n_own;
  const double V = s.ctx.V;
  s.corr.assign(4 * n, 0.0), s.corr_det.assign(n, 0.0);
  for (PetscInt a = 0; a < n; ++a) {
    double m[4] = {0, 0, 0, 0}, *L = &s.corr[4 * a];
    for (int j = s.act_off[a]; j < s.act_off[a + 1]; ++j) { // the pairs inside the support
      const int k = s.act_k[j], b = s.nl.index[k];
      const double dxb = s.xs[b] - s.xs[a], dyb = s.ys[b] - s.ys[a];
      m[0] += V * s.pairGx[k] * dxb, m[1] += V * s.pairGx[k] * dyb;
      m[2] += V * s.pairGy[k] * dxb, m[3] += V * s.pairGy[k] * dyb;
    }
    const double det = m[0] * m[3] - m[1] * m[2];
    s.corr_det[a] = det;
    // A support cut in half by the free surface has det ~0.39: corrected too (with 0.4 the surface row of a
    // tank fell at g / 2).
    if (det > 0.1)
      L[0] = m[3] / det, L[1] = -m[1] / det, L[2] = -m[2] / det, L[3] = m[0] / det;
    else
      L[0] = 1, L[3] = 1;
  }
  PetscCall(PetscLogEventEnd(ev, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace dcflow::sph
