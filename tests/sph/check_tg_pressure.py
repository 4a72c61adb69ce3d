#!/usr/bin/python3
"""The ISPH pressure solve's scale: the first-step pressure of a Taylor-Green vortex against Taylor & Green's.

  check_tg_pressure.py DCFLOW "MPIEXEC" OUTDIR -n N --band LO,HI [--margin M] -- OPTIONS...

Runs one step (-max_steps 1) of scenes/taylor_green.opts (u = U0 sin(pi x) cos(pi y), v = -U0 cos(pi x) sin(pi y),
unit box, slip walls) and fits p = c + A (cos 2 pi x + cos 2 pi y) over the fluid particles at least --margin
from the walls. The exact pressure of the vortex is that with A = rho U0^2 / 4 (Taylor & Green 1937, the 2D
vortex: p = rho U0^2/4 (cos 2kx + cos 2ky), k = pi). From a solenoidal start the interior pressure comes from
the PPE's source (rho0 - rho~)/(rho0 dt^2) = -div u~ / dt: the particles moved to x~ = x + dt u make the
discrete divergence -dt du_i/dx_j du_j/dx_i, whose Poisson solution is the vortex's pressure (the walls'
Neumann condition adds a little: a source scaled by 0.9 scaled A by 0.904). The ratio A / (rho U0^2/4) must lie in --band; the fit's rms
residual relative to A is printed (and must stay below --resid: the field is the vortex's pattern).
"""
import os, sys
import h5py, numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from dctest import check_args, check_parser, fail, ok, run  # noqa: E402  (the harness's launcher)

ap = check_parser(__doc__)
ap.add_argument("--band", required=True)
ap.add_argument("--margin", type=float, default=0.2)  # [m]: fluid particles this far from every wall
ap.add_argument("--rho", type=float, default=1000.0)  # scenes/taylor_green.opts: -ambient_rho 1000
ap.add_argument("--u0", type=float, default=1.0)  # scenes/taylor_green.opts: -initial_flow_u0 1
ap.add_argument("--resid", type=float, default=0.15)
a, opts = check_args(ap)
lo, hi = (float(x) for x in a.band.split(","))

run(a.dcflow, a.mpiexec, a.n, a.out, opts + ["-max_steps", "1"], expect_exit=3)  # 3: stopped at -max_steps
with h5py.File(os.path.join(a.out, "checkpoint.h5"), "r") as f:
    g = f["sph"]
    x, y, p, kind = (np.asarray(g[k]).ravel() for k in ("x", "y", "p", "kind"))
m = a.margin
sel = (kind == 0) & (x > m) & (x < 1 - m) & (y > m) & (y < 1 - m)
basis = np.cos(2 * np.pi * x[sel]) + np.cos(2 * np.pi * y[sel])
A = np.vstack([np.ones(sel.sum()), basis]).T
coef = np.linalg.lstsq(A, p[sel], rcond=None)[0]
resid = float(np.sqrt(np.mean((p[sel] - A @ coef) ** 2)) / abs(coef[1]))
ref = a.rho * a.u0**2 / 4
ratio = float(coef[1] / ref)
print(f"{int(sel.sum())} fluid particles >= {m} m from the walls: amplitude {coef[1]:.2f} Pa, "
      f"rho U0^2/4 = {ref:.2f} Pa, ratio {ratio:.4f} (band [{lo}, {hi}]); rms residual / amplitude {resid:.3f}")
if not (lo <= ratio <= hi):
    fail(f"first-step pressure amplitude / (rho U0^2/4) = {ratio:.4f} outside [{lo}, {hi}]")
if resid > a.resid:
    fail(f"the pressure is not the vortex's pattern: rms residual {resid:.3f} of the amplitude > {a.resid}")
ok()
