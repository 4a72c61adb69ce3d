#!/usr/bin/python3
"""The assembled and the explicit SPH pressure solve give the same pressure on the same particles.

  check_ppe.py DCFLOW "MPIEXEC" OUTDIR --rtol R -- OPTIONS...

Runs one step with -sph_ppe assembled (KSP to 1e-12) and one with -sph_ppe explicit (Jacobi sweeps to 1e-10)
from the same initial particles, then compares the pressures of the fluid and first-layer wall particles by
particle id: max |p_assembled - p_explicit| / max |p| must be below --rtol (the explicit tolerance, amplified by
the conditioning of the SPH Laplacian). Fails too if the two are identical by construction (no sweeps done).
"""
import argparse, os, shlex, shutil, subprocess, sys
import h5py, numpy as np

ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("dcflow")
ap.add_argument("mpiexec")
ap.add_argument("out")
ap.add_argument("-n", type=int, default=1)
ap.add_argument("--rtol", type=float, default=1e-6)
argv = sys.argv[1:]
opts = argv[argv.index("--") + 1:]
a = ap.parse_args(argv[:argv.index("--")])


def run(tag, extra):
    out = a.out + "-" + tag
    if os.path.isdir(out):
        shutil.rmtree(out)
    cmd = shlex.split(a.mpiexec) + ["-n", str(a.n), a.dcflow] + opts + extra + ["-max_steps", "1", "-output_dir", out]
    print("run:", " ".join(cmd), flush=True)
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 3:
        print(p.stdout[-2000:], p.stderr[-2000:])
        print(f"FAIL: exit {p.returncode}, expected 3 (-max_steps)\n0 passed, 1 failed")
        sys.exit(1)
    with h5py.File(os.path.join(out, "checkpoint.h5"), "r") as f:
        g = f["sph"]
        ids = np.asarray(g["id"]).ravel()
        o = np.argsort(ids)
        its = [l for l in open(os.path.join(out, "diagnostics.csv"))][-1].split(",")[7]
        return ids[o], np.asarray(g["p"]).ravel()[o], np.asarray(g["kind"]).ravel()[o], int(its)


ia, pa, ka, itsa = run("assembled", ["-sph_ppe", "assembled", "-ppe_ksp_rtol", "1e-12"])
ie, pe, ke, itse = run("explicit", ["-sph_ppe", "explicit", "-sph_explicit_rtol", "1e-10",
                                    "-sph_explicit_max_it", "200000"])
assert (ia == ie).all()
scale = np.max(np.abs(pa))
d = np.max(np.abs(pa - pe)) / scale
print(f"{len(ia)} particles; assembled {itsa} KSP iterations, explicit {itse} sweeps; "
      f"max |p_a - p_e| / max |p| = {d:.3e} (bar {a.rtol:g}); max p = {scale:.6g} Pa")
if itse < 2 or d > a.rtol:
    print("FAIL\n0 passed, 1 failed")
    sys.exit(1)
print("1 passed")
