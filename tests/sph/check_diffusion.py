#!/usr/bin/python3
"""Effect diffusion under the ISPH (src/sph/diffusion.cpp): the dense fraction c of the particles' snapshots.

  check_diffusion.py DCFLOW "MPIEXEC" OUTDIR -n N [--step-x X0] [--profile-tol TOL] [--mass-tol TOL] -- OPTIONS...

Runs OPTIONS with snapshots and checks at every snapshot that c stays in [0, 1] (the explicit update is a convex
combination under the step's limit; to round-off, 1e-12) and that the dense fluid's volume sum_a V c_a over the fluid particles (its
mass over rho_dense; V the particles' common volume) stays that of the first snapshot to --mass-tol relative: the
pairwise form passes from particle a to b exactly what b loses, so only the sums' round-off is left.

--step-x X0: the fluid is at rest, dense (c = 1) for x < X0 and ambient above it at t = 0, and the last snapshot's
c is compared with the exact solution of two half-spaces, c = erfc((x - X0) / (2 sqrt(kappa t))) / 2 (Crank
1975, The Mathematics of Diffusion, 2nd ed., section 2.3, eq. 2.14), kappa the run's (summary.json
sph_diffusion_kappa): the largest difference over the fluid particles must stay below --profile-tol. The box's
end walls must lie several diffusion lengths 2 sqrt(kappa t) from X0 (their images change c by less than
erfc(distance / (2 sqrt(kappa t))) / 2). Also printed: the kappa whose erfc profile fits best (least squares).
"""
import json, math, os, sys
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from dctest import check_args, check_parser, fail, ok, particle_snapshots, run  # noqa: E402  (the harness's launcher)

ap = check_parser(__doc__)
ap.add_argument("--step-x", type=float, default=None)
ap.add_argument("--profile-tol", type=float, default=0.005)
ap.add_argument("--mass-tol", type=float, default=1e-13)
a, opts = check_args(ap)

run(a.dcflow, a.mpiexec, a.n, a.out, opts)
s = json.load(open(os.path.join(a.out, "summary.json")))
if "diffusion" not in s["effects"]:
    fail("the run does not list effect diffusion")
kappa = s["sph_diffusion_kappa"]
erfc = np.vectorize(math.erfc)
v0, worst, last, n = None, 0.0, None, 0
cmin, cmax = 1.0, 0.0
for t, (x, c, kind) in particle_snapshots(a.out, ("x", "c", "kind")):
    fluid = kind == 0
    v = float(np.sum(c[fluid]))  # sum_a c_a: the dense volume over V
    v0 = v if v0 is None else v0
    drift = abs(v / v0 - 1)
    worst = max(worst, drift)
    cmin, cmax = min(cmin, float(c[fluid].min())), max(cmax, float(c[fluid].max()))
    print(f"t = {t:.4f} s: sum c {v:.15g} (relative change {drift:.2e}), c in [{c[fluid].min():.3e}, "
          f"1 + {c[fluid].max() - 1:.3e}]")
    last, n = (t, x[fluid], c[fluid]), n + 1
if n < 2:
    fail(f"{n} snapshots: need the initial one and at least one more")
print(f"dense volume: largest relative change {worst:.2e} (bound {a.mass_tol:.1e}); "
      f"sph_diffusion_weight_max {s['sph_diffusion_weight_max']:.4f}")
if cmin < -1e-12 or cmax > 1 + 1e-12:  # round-off allowed, as for the LES's scalar (check_miscible.py)
    fail(f"c left [0, 1]: [{cmin:.3e}, 1 + {cmax - 1:.3e}]")
if worst > a.mass_tol:
    fail(f"the dense volume changed by {worst:.2e} > {a.mass_tol:.1e}")
checks = 2
if a.step_x is not None:
    t, x, c = last
    L = 2 * math.sqrt(kappa * t)
    exact = lambda k: 0.5 * erfc((x - a.step_x) / (2 * math.sqrt(k * t)))
    err = float(np.max(np.abs(c - exact(kappa))))
    ks = kappa * np.linspace(0.5, 2.0, 1501)
    fit = ks[int(np.argmin([np.sum((c - exact(k)) ** 2) for k in ks]))]
    print(f"t = {t:.4f} s, kappa {kappa:.4g} m^2/s, diffusion length 2 sqrt(kappa t) = {L:.4g} m: largest "
          f"|c - erfc profile| {err:.4f} (bound {a.profile_tol}); best-fitting kappa {fit / kappa:.4f} kappa")
    if err > a.profile_tol:
        fail(f"the profile differs from the exact one by {err:.4f} > {a.profile_tol}")
    checks += 1
ok(checks)
