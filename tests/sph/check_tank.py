#!/usr/bin/python3
"""The pressure level of an ISPH hydrostatic tank: the bed pressure against rho g (H - dx/2).

  check_tank.py DCFLOW "MPIEXEC" OUTDIR -n N --depth H --dx DX --band LO,HI -- OPTIONS...

Runs the tank with snapshots, and over the snapshots from t >= --from (the start-up transient excluded) takes the
mean pressure of the lowest row of fluid particles. The reference is hydrostatic, rho g (H - dx/2 - y): the free
surface particles, held at p = 0, sit half a spacing below the water line H. The ratio must lie in --band. Prints
the ratio per snapshot. With --umax, the largest particle speed of the whole run (diagnostics u_max) must stay
below it: particles at rest stay at rest.

Two uses (tests/sph/sph.cmake). With the default ISPH (dummy walls, Colagrossi gradient) the tank is not at rest
and the bar is a regression guard on the pressure level: a gradient with the wrong scale fails, and the
front-based tests do not see it. With the Neumann walls, the corrected gradient and the corrected Laplacian the
tank is a discrete rest state, and the bars are the issue's: 1 % and a speed bound.
"""
import os, sys
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from dctest import check_args, check_parser, fail, ok, particle_snapshots, read_diag, run  # noqa: E402  (the harness's launcher)

ap = check_parser(__doc__)
ap.add_argument("--depth", type=float, required=True)
ap.add_argument("--dx", type=float, required=True)  # the particle spacing, -sph_dx
ap.add_argument("--rho", type=float, default=1000.0)
ap.add_argument("--gravity", type=float, default=9.81)
ap.add_argument("--from", dest="t_from", type=float, default=0.2)
ap.add_argument("--band", default="0.95,1.30")
ap.add_argument("--umax", type=float, default=None)  # [m/s]: bound on the largest speed over the run
a, opts = check_args(ap)
lo, hi = (float(x) for x in a.band.split(","))

run(a.dcflow, a.mpiexec, a.n, a.out, opts)
ratios = []
for t, (y, p, kind) in particle_snapshots(a.out, ("y", "p", "kind")):
    fluid = kind == 0
    dx = a.dx
    low = fluid & (y < 0.5 * dx + 0.5 * dx)  # the lowest row, its particles at y = dx/2 initially
    ref = a.rho * a.gravity * np.mean(a.depth - 0.5 * dx - y[low])
    r = float(np.mean(p[low]) / ref)
    print(f"t = {t:.3f} s: bed pressure {np.mean(p[low]):.1f} Pa, hydrostatic {ref:.1f} Pa, ratio {r:.4f}")
    if t >= a.t_from:
        ratios.append(r)
if not ratios:
    fail(f"no snapshot at t >= {a.t_from}")
mean = float(np.mean(ratios))
print(f"time-mean ratio over {len(ratios)} snapshots from t = {a.t_from} s: {mean:.4f} (band [{lo}, {hi}])")
if not (lo <= mean <= hi):
    fail(f"bed pressure / rho g (H - dx/2) = {mean:.4f} outside [{lo}, {hi}]")
if a.umax is not None:
    d = read_diag(a.out)
    umax, steps = max(d["u_max"]), int(d["step"][-1])
    print(f"largest particle speed over {steps} steps: {umax:.3e} m/s (bound {a.umax:g})")
    if not umax <= a.umax:
        fail(f"particles at rest moved: u_max {umax:.3e} m/s > {a.umax:g} over {steps} steps")
ok()
