#!/usr/bin/python3
"""The assembled and the explicit SPH pressure solve give the same pressure on the same particles.

  check_ppe.py DCFLOW "MPIEXEC" OUTDIR --rtol R -- OPTIONS...

Runs one step with -sph_ppe assembled (KSP to 1e-12) and one with -sph_ppe explicit (Jacobi sweeps to 1e-10)
from the same initial particles, then compares the pressures of the fluid and first-layer wall particles by
particle id: max |p_assembled - p_explicit| / max |p| must be below --rtol (the explicit tolerance, amplified by
the conditioning of the SPH Laplacian). Fails too if the two are identical by construction (no sweeps done).
"""
import os, sys
import h5py, numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from dctest import check_args, check_parser, fail, ok, read_diag, run  # noqa: E402  (the harness's launcher)

ap = check_parser(__doc__)
ap.add_argument("--rtol", type=float, default=1e-6)
ap.add_argument("--explicit-rtol", default="1e-10", help="-sph_explicit_rtol of the explicit solve")
a, opts = check_args(ap)


def solve(tag, extra):
    out = a.out + "-" + tag
    run(a.dcflow, a.mpiexec, a.n, out, opts + extra + ["-max_steps", "1"], expect_exit=3)  # 3: -max_steps
    with h5py.File(os.path.join(out, "checkpoint.h5"), "r") as f:
        g = f["sph"]
        ids = np.asarray(g["id"]).ravel()
        o = np.argsort(ids)
        its = int(read_diag(out)["ppe_iterations"][-1])
        return ids[o], np.asarray(g["p"]).ravel()[o], np.asarray(g["kind"]).ravel()[o], its


ia, pa, ka, itsa = solve("assembled", ["-sph_ppe", "assembled", "-ppe_ksp_rtol", "1e-12"])
ie, pe, ke, itse = solve("explicit", ["-sph_ppe", "explicit", "-sph_explicit_rtol", a.explicit_rtol,
                                    "-sph_explicit_max_it", "200000"])
assert (ia == ie).all()
scale = np.max(np.abs(pa))
d = np.max(np.abs(pa - pe)) / scale
print(f"{len(ia)} particles; assembled {itsa} KSP iterations, explicit {itse} sweeps; "
      f"max |p_a - p_e| / max |p| = {d:.3e} (bar {a.rtol:g}); max p = {scale:.6g} Pa")
if itse < 2 or d > a.rtol:
    fail(f"the two solves differ by {d:.3e} (bar {a.rtol:g}) or the explicit one did not iterate ({itse} sweeps)")
ok()
