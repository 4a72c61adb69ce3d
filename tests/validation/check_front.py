#!/usr/bin/python3
"""A density current's front against a reference run's, the same scene under another method.

  check_front.py DCFLOW "MPIEXEC" OUTDIR -n N --reference-opts "OPTIONS" [--at 3.7,6.6] [--tol 0.05] -- OPTIONS...

Runs the reference (--reference-opts, e.g. the VOF-LES on a grid) and the run (OPTIONS), both on N ranks, and
compares their bottom-row fronts (summary.json front_fr: the Froude number U / sqrt(g'H) of the front speed
fitted over the driver's window in t/t0; diagnostics.csv front_x at each t/t0 of --at, interpolated between
rows): each relative difference must stay within --tol. Both runs must be of one scene and reach the last --at.
"""
import csv, json, os, shlex, sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from dctest import check_args, check_parser, fail, ok, run  # noqa: E402  (the harness's launcher)

ap = check_parser(__doc__)
ap.add_argument("--reference-opts", required=True)
ap.add_argument("--at", default="3.7,6.6", help="t/t0 at which the front positions are compared")
ap.add_argument("--tol", type=float, default=0.05)
a, opts = check_args(ap)
at = [float(v) for v in a.at.split(",") if v]


def result(o, out):
    run(a.dcflow, a.mpiexec, a.n, out, o)
    s = json.load(open(os.path.join(out, "summary.json")))
    rows = list(csv.DictReader(open(os.path.join(out, "diagnostics.csv"))))
    return s, [float(r["t_over_t0"]) for r in rows], [float(r["front_x"]) for r in rows]


def interp(T, X, t):
    for k in range(1, len(T)):
        if T[k] >= t:
            w = (t - T[k - 1]) / (T[k] - T[k - 1])
            return X[k - 1] + w * (X[k] - X[k - 1])
    return None


(sr, Tr, Xr), (s, T, X) = result(shlex.split(a.reference_opts), a.out + "_reference"), result(opts, a.out)
if s["scene"] != sr["scene"]:
    fail(f"the scenes differ: {s['scene']} against the reference's {sr['scene']}")
for name, x in ((sr["method"] + " (reference)", sr), (s["method"], s)):
    print(f"{name}: {x['steps']} steps, wall {x['wall_s']:.1f} s, front Fr {x['front_fr']:.4f} (t/t0 "
          f"{x['froude_fit_t0_from']} to {x['froude_fit_t0_to']}), nose Fr {x['nose_fr']:.4f}")
bad = []
d = s["front_fr"] / sr["front_fr"] - 1
print(f"front Fr: {s['front_fr']:.4f} against {sr['front_fr']:.4f}: {100 * d:+.2f} % (within {100 * a.tol:.1f} %)")
if abs(d) > a.tol:
    bad.append(f"front Fr {100 * d:+.2f} %")
for t in at:
    xr, x = interp(Tr, Xr, t), interp(T, X, t)
    if xr is None or x is None:
        fail(f"a run ends before t/t0 = {t}")
    d = x / xr - 1
    print(f"t/t0 = {t}: front at {x:.4f} m against {xr:.4f} m: {100 * d:+.2f} %")
    if abs(d) > a.tol:
        bad.append(f"front at t/t0 = {t} {100 * d:+.2f} %")
if bad:
    fail("; ".join(bad) + f" (more than {100 * a.tol:.1f} % from the reference)")
ok(1 + len(at))
