#!/usr/bin/python3
"""The period of an oscillating drop (scenes/oscillating_drop.opts) against Lamb's, either method.

  check_oscillating_drop.py DCFLOW "MPIEXEC" OUTDIR -n N --period-tol TOL -- OPTIONS...

Runs OPTIONS with snapshots (-output_every), and from each snapshot takes the drop's deformation
D = (Ixx - Iyy) / (Ixx + Iyy), I the second moments of the dense fluid about its centroid (the dense particles
under -method sph, the volume fractions f of the cells under -method les). D swings through 0 twice a period;
the period is twice the mean spacing of its zero crossings (linearly interpolated between snapshots). The
reference is Lamb's n = 2 mode in 2D (Hydrodynamics, 1932, art. 275, the cylindrical form):
omega^2 = n (n^2 - 1) sigma / ((rho_in + rho_out) R^3), R the area-equivalent radius of the initial ellipse
(from -dense_ellipse), sigma and the densities from the run's options. The measured period must lie within
--period-tol (relative) of it, with at least --min-crossings crossings. Also printed: the amplitude of each
half-swing and the damping rate it gives, against the viscous estimate 4 nu / R^2. With --rate-tol the rate
must lie within that (relative) of 4 nu / R^2: the decay of the n = 2 mode of a free drop (void outside) by Lamb's
dissipation method (Hydrodynamics, 1932, art. 355, for the sphere; in 2D the potential A r^n cos n theta
dissipates 2 mu oint d|grad phi|^2/dr ds = 4 pi mu n^2 (n - 1) A^2 R^(2n-2) against a kinetic energy
pi rho n A^2 R^(2n) / 2, so the amplitude decays at 2 n (n - 1) nu / R^2), valid while nu / (omega R^2) << 1.
"""
import json, os, sys
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from dctest import check_args, check_parser, fail, ok, run, snapshots  # noqa: E402

ap = check_parser(__doc__)
ap.add_argument("--period-tol", type=float, required=True)
ap.add_argument("--min-crossings", type=int, default=3)
ap.add_argument("--rate-tol", type=float, default=None)
a, opts = check_args(ap)

run(a.dcflow, a.mpiexec, a.n, a.out, opts)
s = json.load(open(os.path.join(a.out, "summary.json")))
o = s["options"]
sigma, rin, rout = float(o["-surface_tension_sigma"]), float(o["-dense_rho"]), float(o["-ambient_rho"])
cx, cy, rx, ry = (float(v) for v in o["-dense_ellipse"].split(","))
lx, ly = float(o["-domain_lx"]), float(o["-domain_ly"])
R = np.sqrt(rx * ry)
n = 2
omega = np.sqrt(n * (n * n - 1) * sigma / ((rin + rout) * R ** 3))
T_ref = 2 * np.pi / omega
nu = float(o["-dense_nu"])

ts, Ds = [], []
for t, f in snapshots(a.out):
    if "particles" in f:
        g = f["particles"]
        x, y = np.asarray(g["x"]).ravel(), np.asarray(g["y"]).ravel()
        kind, phase = np.asarray(g["kind"]).ravel(), np.asarray(g["phase"]).ravel()
        m = (kind == 0) & (phase == 0)
        x, y, w = x[m], y[m], np.ones(m.sum())
    else:
        frac = np.squeeze(np.asarray(f["f"]))
        ny, nx = frac.shape
        X, Y = np.meshgrid((np.arange(nx) + 0.5) * lx / nx, (np.arange(ny) + 0.5) * ly / ny)
        x, y, w = X.ravel(), Y.ravel(), frac.ravel()
    xc, yc = np.average(x, weights=w), np.average(y, weights=w)
    ixx, iyy = np.average((x - xc) ** 2, weights=w), np.average((y - yc) ** 2, weights=w)
    ts.append(t)
    Ds.append((ixx - iyy) / (ixx + iyy))
ts, Ds = np.array(ts), np.array(Ds)
print(f"{len(ts)} snapshots, D(0) = {Ds[0]:+.4f}; Lamb: R = {R:.5f}, omega = {omega:.4f} 1/s, period {T_ref:.5f} s")
cross = [ts[k] - Ds[k] * (ts[k + 1] - ts[k]) / (Ds[k + 1] - Ds[k])
         for k in range(len(ts) - 1) if Ds[k] * Ds[k + 1] < 0]
print("zero crossings at t =", ", ".join(f"{c:.4f}" for c in cross))
if len(cross) < a.min_crossings:
    fail(f"{len(cross)} zero crossings of the deformation, fewer than {a.min_crossings}: the drop does not oscillate")
T = 2 * float(np.mean(np.diff(cross)))
amps = [float(np.max(np.abs(Ds[(ts >= c0) & (ts <= c1)]))) for c0, c1 in zip([0.0] + cross[:-1], cross)]
rate = -np.polyfit(np.arange(len(amps)) * T / 2, np.log(amps), 1)[0] if len(amps) > 1 else float("nan")
print(f"half-swing amplitudes {', '.join(f'{x:.4f}' for x in amps)}: damping {rate:.3f} 1/s "
      f"(viscous estimate 4 nu / R^2 = {4 * nu / R ** 2:.3f})")
print(f"period {T:.5f} s against Lamb's {T_ref:.5f} s: {T / T_ref - 1:+.2%} (tolerance {a.period_tol:.0%})")
if not abs(T / T_ref - 1) <= a.period_tol:
    fail(f"period {T:.5f} s is {T / T_ref - 1:+.2%} off Lamb's {T_ref:.5f} s")
if a.rate_tol is not None:
    rate_ref = 2 * n * (n - 1) * nu / R ** 2
    print(f"damping {rate:.4f} 1/s against 2 n (n - 1) nu / R^2 = {rate_ref:.4f}: {rate / rate_ref - 1:+.2%} "
          f"(tolerance {a.rate_tol:.0%})")
    if not abs(rate / rate_ref - 1) <= a.rate_tol:
        fail(f"damping {rate:.4f} 1/s is {rate / rate_ref - 1:+.2%} off 2 n (n - 1) nu / R^2 = {rate_ref:.4f}")
ok(1 if a.rate_tol is None else 2)
