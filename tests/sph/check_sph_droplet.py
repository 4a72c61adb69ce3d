#!/usr/bin/python3
"""The ISPH surface tension (effect surface_tension, src/sph/surface_tension.cpp) on a drop at rest.

  check_sph_droplet.py DCFLOW "MPIEXEC" OUTDIR -n N --sigma S --mu MU --dx DX [--from T] [bounds] -- OPTIONS...

Runs OPTIONS (a drop of the dense phase; static_droplet.opts, or a square of it that relaxes) with snapshots and,
over the snapshots from t >= --from (not the last: the step that lands on t_end is short, and an ISPH pressure
carries the residual divergence over dt), measures against Young-Laplace in 2D, with R the drop's
area-equivalent radius sqrt(N_dense dx^2 / pi) and its centre the dense particles' centroid:
  - the pressure jump: mean p of the fluid with r < R - 3h minus that with r > R + 3h, against sigma / R
    (time mean; --jump-tol relative);
  - the curvature the CSF computes on the particles within h/2 of r = R, against 1 / R (time mean;
    --kappa-tol relative);
  - the drop's roundness: the spread max - min of the outermost dense particle's radius in 30 angular sectors,
    in spacings (largest over the snapshots; --round-max);
  - the spurious currents: the capillary number Ca = u_max mu / sigma of the diagnostics from --from on
    (--ca-max).
h = 1.3 dx (sph.opts). Prints every figure.
"""
import os, sys
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from dctest import check_args, check_parser, fail, ok, particle_snapshots, read_diag, run  # noqa: E402

ap = check_parser(__doc__)
ap.add_argument("--sigma", type=float, required=True)
ap.add_argument("--mu", type=float, required=True)  # the dynamic viscosity, for Ca
ap.add_argument("--dx", type=float, required=True)
ap.add_argument("--h-factor", type=float, default=1.3)
ap.add_argument("--from", dest="t_from", type=float, default=0.1)
ap.add_argument("--jump-tol", type=float, default=0.02)
ap.add_argument("--kappa-tol", type=float, default=0.03)
ap.add_argument("--round-max", type=float, default=0.5)
ap.add_argument("--ca-max", type=float, default=2e-3)
a, opts = check_args(ap)

run(a.dcflow, a.mpiexec, a.n, a.out, opts)
h = a.h_factor * a.dx
snaps = list(particle_snapshots(a.out, ("x", "y", "p", "kind", "phase", "kappa")))[:-1]
jumps, kappas, rounds = [], [], []
for t, (x, y, p, kind, phase, kappa) in snaps:
    if t < a.t_from:
        continue
    fl = kind == 0
    dense = fl & (phase == 0)
    R = np.sqrt(dense.sum() * a.dx * a.dx / np.pi)
    cx, cy = x[dense].mean(), y[dense].mean()
    r = np.hypot(x - cx, y - cy)
    jump = p[fl & (r < R - 3 * h)].mean() - p[fl & (r > R + 3 * h)].mean()
    band = fl & (np.abs(r - R) < 0.5 * h)
    k = kappa[band].mean()
    th = np.arctan2(y - cy, x - cx)
    edge = [r[dense & (np.abs(np.angle(np.exp(1j * (th - s)))) < np.pi / 30)].max()
            for s in np.linspace(-np.pi, np.pi, 30, endpoint=False)]
    spread = (max(edge) - min(edge)) / a.dx
    print(f"t = {t:.3f}: R {R:.4f}, jump {jump:.4f} (sigma/R {a.sigma / R:.4f}, {jump * R / a.sigma - 1:+.2%}), "
          f"kappa {k:.4f} ({k * R - 1:+.2%}, sd {kappa[band].std():.3f}), roundness {spread:.2f} dx")
    jumps.append(jump * R / a.sigma)
    kappas.append(k * R)
    rounds.append(spread)
if len(jumps) < 2:
    fail(f"fewer than 2 snapshots at t >= {a.t_from} (before the last)")
d = read_diag(a.out)
umax = max(u for t, u in zip(d["t"], d["u_max"]) if t >= a.t_from)
ca = umax * a.mu / a.sigma
jm, km, rm = float(np.mean(jumps)), float(np.mean(kappas)), max(rounds)
print(f"over {len(jumps)} snapshots: jump / (sigma/R) {jm:.4f}, kappa R {km:.4f}, roundness <= {rm:.2f} dx; "
      f"u_max {umax:.4e} m/s, Ca {ca:.3e}")
if not abs(jm - 1) <= a.jump_tol:
    fail(f"Laplace jump {jm:.4f} sigma/R, more than {a.jump_tol:.0%} off")
if not abs(km - 1) <= a.kappa_tol:
    fail(f"curvature {km:.4f} / R, more than {a.kappa_tol:.0%} off")
if not rm <= a.round_max:
    fail(f"drop not round: radius spread {rm:.2f} dx > {a.round_max}")
if not ca <= a.ca_max:
    fail(f"spurious currents: Ca {ca:.3e} > {a.ca_max:g}")
ok()
