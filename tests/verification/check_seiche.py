#!/usr/bin/python3
"""The internal seiche of two layers in a closed box against linear theory (both methods).

  check_seiche.py DCFLOW "MPIEXEC" OUTDIR -n N [--tol E] -- OPTIONS...

Runs scenes/internal_seiche.opts (dense layer below a light one, the interface released from a step) with
snapshots and follows the dense fluid's centre of mass x_c(t): ISPH, the mean x of the dense particles; VOF-LES,
sum f x / sum f over the cells. The fundamental standing wave moves x_c back and forth; its period T is twice the
mean time between successive crossings of the time-mean of x_c (at least three crossings), against the linear
theory of two layers under a rigid lid (Lamb 1932, Hydrodynamics, art. 231; Kundu & Cohen 2008, Fluid Mechanics,
internal waves at an interface):

    omega^2 = g k (rho_d - rho_a) / (rho_d coth(k h_d) + rho_a coth(k h_a)),   k = pi / L.

h_d, h_a are the mean layer depths from -dense_region (the two boxes), rho, g and L from the run's options.
|T / T_theory - 1| must be <= --tol. A buoyancy of the wrong size shows directly: T scales as 1 / sqrt(g').
"""
import json, os, sys
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from dctest import check_args, check_parser, fail, ok, run, snapshots  # noqa: E402  (the harness's launcher)

ap = check_parser(__doc__)
ap.add_argument("--tol", type=float, default=0.05)
a, opts = check_args(ap)

run(a.dcflow, a.mpiexec, a.n, a.out, opts)
with open(os.path.join(a.out, "summary.json")) as f:
    o = json.load(f)["options"]
L, D, g = float(o["-domain_lx"]), float(o["-domain_ly"]), float(o["-gravity"])
rd, ra = float(o["-dense_rho"]), float(o["-ambient_rho"])
boxes = np.array([float(v) for v in o["-dense_region"].split(",")]).reshape(-1, 4)
hd = float(np.sum((boxes[:, 2] - boxes[:, 0]) * (boxes[:, 3] - boxes[:, 1])) / L)
ha = D - hd
k = np.pi / L
omega = np.sqrt(g * k * (rd - ra) / (rd / np.tanh(k * hd) + ra / np.tanh(k * ha)))
T_th = 2 * np.pi / omega

ts, xc = [], []
for t, h in snapshots(a.out):
    ts.append(t)
    if "particles" in h:
        x, ph, kind = (np.asarray(h["particles"][q]).ravel() for q in ("x", "phase", "kind"))
        m = (kind == 0) & (ph == 0)
        xc.append(float(np.mean(x[m])))
    else:
        f = np.squeeze(np.asarray(h["f"]))  # (ny, nx), cell centres
        nx = f.shape[-1]
        xcell = (np.arange(nx) + 0.5) * L / nx
        xc.append(float(np.sum(f * xcell[None, :]) / np.sum(f)))
ts, xc = np.array(ts), np.array(xc)
s = xc - np.mean(xc[ts > 0])
cross = []
for i in range(1, len(s)):
    if s[i - 1] != 0 and np.sign(s[i]) != np.sign(s[i - 1]):
        cross.append(ts[i - 1] + (ts[i] - ts[i - 1]) * s[i - 1] / (s[i - 1] - s[i]))
print(f"layers {hd:.4f} / {ha:.4f} m, g' {g * (rd - ra) / ra:.4f} m/s^2: linear theory T = {T_th:.3f} s")
print(f"centre of mass swing {np.ptp(xc):.3e} m over {len(ts)} snapshots; crossings at " + ", ".join(f"{c:.2f}" for c in cross))
if len(cross) < 3:
    fail(f"only {len(cross)} crossings of the mean: no seiche (or the run is too short)")
T = 2 * float(np.mean(np.diff(cross)))
# The damping: the largest swing of the last period against that of the first (printed, not checked).
first, last = np.abs(s[ts <= T]).max(), np.abs(s[ts >= ts[-1] - T]).max()
print(f"swing of the last period / the first: {last / first:.3f}")
err = T / T_th - 1
print(f"seiche period {T:.3f} s, {100 * err:+.2f} % from linear theory (bound {100 * a.tol:g} %)")
if not abs(err) <= a.tol:
    fail(f"seiche period {T:.3f} s is {100 * err:+.2f} % from the theory's {T_th:.3f} s")
ok()
