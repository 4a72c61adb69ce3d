#!/usr/bin/python3
"""Snapshots at their own times: a snapshot time between two steps gets the state interpolated to it, and the
steps are not moved to land on it.

  check_snapshot_times.py DCFLOW "MPIEXEC ..." OUT --method les|sph [-n 2] --every T -- OPTIONS ...

Runs OPTIONS with -output_every T (run A), and the same OPTIONS stopped by -max_steps at the two steps around
A's first snapshot between steps (runs B at step n, C at n + 1: their checkpoints are the states S_n, S_n+1).
Checks:
  * every snapshot of A is at a multiple of T (the file's `time` exactly k T, snapshots.csv to its 10 digits),
    the last at t_end;
  * A's first snapshot between steps, at time t with weight theta = (t - t_n) / (t_n+1 - t_n), holds
    (1 - theta) S_n + theta S_n+1: the VOF-LES's f and p per cell, u and v per cell from the checkpoint's face
    velocities (cell centre: the mean of its two faces); the ISPH's x, y, u, v, p per particle, matched by id;
    within 1e-12 of each field's largest magnitude (round-off of the blend);
  * A's steps are the unbroken run's: its diagnostics rows equal those of the same run without snapshots
    (-output_every 0), wall_s aside.
Prints each check; exits 1 on any failure.
"""
import argparse, csv, os, shlex, shutil, subprocess, sys

import h5py
import numpy as np

RTOL = 1e-12


def run(a, opts, out, expect=0):
    if os.path.isdir(out):
        shutil.rmtree(out)
    cmd = shlex.split(a.mpiexec) + ["-n", str(a.n), a.dcflow] + opts + ["-output_dir", out]
    print("run:", " ".join(cmd), flush=True)
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=900)
    if p.returncode != expect:
        print("\n".join(p.stdout.splitlines()[-3:] + p.stderr.splitlines()[-5:]))
        raise RuntimeError(f"dcflow exited with {p.returncode} (expected {expect}) in {out}")


def rows(out):
    with open(os.path.join(out, "diagnostics.csv")) as f:
        r = list(csv.reader(f))
    w = r[0].index("wall_s")
    return [[x for k, x in enumerate(row) if k != w] for row in r[1:]]


def les_state(path):
    """Cell fields of an LES checkpoint: f, p, and u, v at the cell centres from the face velocities."""
    with h5py.File(path, "r") as h:
        uf, vf = np.asarray(h["u_face"]), np.asarray(h["v_face"])
        s = {k: np.asarray(h[k]) for k in ("f", "p")}
    # Face u(i) is the left face of cell i; the right boundary face is a wall's (0) in these scenes.
    ue = np.concatenate([uf[:, 1:], np.zeros((uf.shape[0], 1))], axis=1)
    vn = np.concatenate([vf[1:, :], np.zeros((1, vf.shape[1]))], axis=0)
    s["u"], s["v"] = 0.5 * (uf + ue), 0.5 * (vf + vn)
    return s


def sph_state(path, group):
    with h5py.File(path, "r") as h:
        g = h[group]
        order = np.argsort(np.asarray(g["id"]))
        return {k: np.asarray(g[k])[order] for k in ("x", "y", "u", "v", "p")}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dcflow")
    ap.add_argument("mpiexec")
    ap.add_argument("out")
    ap.add_argument("--method", required=True, choices=["les", "sph"])
    ap.add_argument("--every", type=float, required=True)
    ap.add_argument("-n", type=int, default=2)
    argv = sys.argv[1:]
    cut = argv.index("--") if "--" in argv else len(argv)
    a = ap.parse_args(argv[:cut])
    opts = argv[cut + 1:]
    passed = failed = 0

    def check(good, what):
        nonlocal passed, failed
        print(f"{'PASS' if good else 'FAIL'}: {what}")
        passed, failed = passed + bool(good), failed + (not good)

    try:
        A, Z = os.path.join(a.out, "a"), os.path.join(a.out, "plain")
        run(a, opts + ["-output_every", repr(a.every)], A)
        run(a, opts + ["-output_every", "0"], Z)
        with open(os.path.join(A, "snapshots.csv")) as f:
            snaps = list(csv.DictReader(f))
        with open(os.path.join(A, "summary.json")) as f:
            t_end = float(__import__("json").load(f)["t_end"])
        want = [k * a.every for k in range(len(snaps))]
        if abs(float(snaps[-1]["t"]) - t_end) <= 1e-12 * t_end:
            want[-1] = t_end
        first = None
        for k, s in enumerate(snaps):
            with h5py.File(os.path.join(A, s["file"]), "r") as h:
                t = float(h.attrs["time"])
                # The file's time is the multiple itself (k T in double precision); the csv's, printed to 10
                # digits.
                check(t == want[k] and abs(float(s["t"]) - t) <= 1e-9 * max(t, 1),
                      f"{s['file']}: time {t!r} = {k} x {a.every} (snapshots.csv: {s['t']})")
                if first is None and "theta" in h.attrs:
                    first = (s["file"], int(h.attrs["step_before"]), float(h.attrs["theta"]))
        if first is None:
            raise RuntimeError("no snapshot between two steps: choose --every off the steps")
        name, n, theta = first
        print(f"{name}: between steps {n} and {n + 1}, theta = {theta:.6f}")
        B, C = os.path.join(a.out, "b"), os.path.join(a.out, "c")
        run(a, opts + ["-output_every", "0", "-max_steps", str(n)], B, expect=3)
        run(a, opts + ["-output_every", "0", "-max_steps", str(n + 1)], C, expect=3)
        if a.method == "les":
            s0, s1 = les_state(os.path.join(B, "checkpoint.h5")), les_state(os.path.join(C, "checkpoint.h5"))
            with h5py.File(os.path.join(A, name), "r") as h:
                snap = {k: np.asarray(h[k]) for k in ("f", "p", "u", "v")}
        else:
            s0, s1 = sph_state(os.path.join(B, "checkpoint.h5"), "sph"), sph_state(os.path.join(C, "checkpoint.h5"), "sph")
            snap = sph_state(os.path.join(A, name), "particles")
        for k in snap:
            blend = (1 - theta) * s0[k] + theta * s1[k]
            scale = max(float(np.abs(s1[k]).max()), 1e-300)
            d = float(np.abs(snap[k] - blend).max())
            check(d <= RTOL * scale, f"{k}: snapshot - blend of the two steps = {d:.3e} ({d / scale:.1e} of max |{k}|)")
            # Not the state of either step (else the test could not tell).
            d1 = float(np.abs(snap[k] - s1[k]).max())
            if k != "f" or d1 > 0:
                print(f"      ({k}: the second step's state differs by {d1:.3e})")
        check(rows(A) == rows(Z), f"diagnostics rows with snapshots = without ({len(rows(A))} rows)")
    except (RuntimeError, subprocess.TimeoutExpired, OSError, KeyError, ValueError) as e:
        print("FAIL:", e)
        failed += 1
    print(f"{passed} passed, {failed} failed")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
