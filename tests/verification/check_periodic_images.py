#!/usr/bin/python3
"""Periodic sides of the VOF-LES against images of the same flow. Two constructions:
  * mirror images: a flow symmetric about two lines of a periodic box is, between them, the flow of a box with
    slip walls on those lines (a slip wall is a symmetry line: zero normal velocity, zero normal gradient of the
    rest). Run A is the walled box, run B the periodic box of its mirror images, compared on A's cells.
  * translation: in a periodic box a flow moved by whole cells is the same flow moved. Run B moves run A's
    initial state so that the flow crosses the periodic seams where it has a normal velocity (in a mirror case
    the seam is a symmetry line, where it has none, so these are the cases that see the seam's own faces).
What differs between the runs is only what the periodic sides change: the DMDA's periodic ghosts, the wrapped
pressure and viscous stencils, the boundary face u(0, j) / v(i, 0) that becomes an interior face, the
multigrid's wrapped prolongation, the VOF fluxes and heights across the seam.

  check_periodic_images.py DCFLOW "MPIEXEC ..." OUT --case CASE [--cells N] [-n 2] [-- EXTRA dcflow OPTIONS]

Cases (EXTRA goes to both runs):
  tgv         Taylor-Green vortex (scenes/taylor_green.opts): the unit box with slip walls, N x N cells, against
              the periodic box of side 2 at 2N x 2N, where the vortex of wavenumber pi is odd or even about
              x = 0, 1 and y = 0, 1; compared on the cells [0, N) x [0, N). Both pairs of sides periodic.
  lock        Lock exchange (scenes/lock_exchange.opts, methods/les.opts, t = 4 s): a 0.6 m channel with slip
              end walls and the lock at 0.3 m, 3N x N cells, against a periodic 1.2 m channel with the dense
              fluid in [0.3, 0.9] m (symmetric about 0.6 m and 0 = 1.2 m); compared on [0.6, 1.2] m.
  lock_shift  The periodic 1.2 m channel of `lock` against itself moved 0.2 m to the right (dense fluid in
              [0.5, 1.1] m): the current that leaves 1.1 m crosses the seam at 1.2 m.
  drop_shift  The oscillating drop (scenes/oscillating_drop.opts: surface tension, no gravity) in its box made
              periodic both ways, N x N cells, the ellipse centred at (0.8, 0.8) m against the same centred at
              (0.2, 0.2) m, where it straddles both seams off-centre, oscillating through them (t = 0.1 s).

Checks: the largest difference of u, v and f over the compared cells, and of p less its mean over them (the
pure-Neumann pressure is defined up to a constant), each within TOL of the field's largest magnitude. Only the
solvers' tolerances (rtol 1e-8) and round-off separate the runs: measured 1e-13 of u (tgv), 1e-9 (lock,
lock_shift; f 2e-8), 1e-10 (drop_shift). With the periodic boundary face left uncorrected in the projection the
shift cases differ by O(1).
Not for -les_sgs dynamic in the mirror cases: its test filter extends fields past a wall by zero gradient, which
is not the mirror image of fields odd about the wall (u normal to it, u v, S_12), so the walled box's dynamic
coefficient near the walls differs from the periodic box's by construction (about 2e-3 in f at t = 4 s).
Prints each check; exits 1 on any failure.
"""
import argparse, csv, os, shlex, shutil, subprocess, sys

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
OPTS = os.path.join(HERE, "..", "..", "petsc_options")
TOL = {"u": 1e-7, "v": 1e-7, "p": 1e-6, "f": 1e-5}  # relative to the field's largest magnitude (see above)
PER = ["-bc_left", "periodic", "-bc_right", "periodic"]
PER_Y = ["-bc_bottom", "periodic", "-bc_top", "periodic"]


def boxes(*b):
    return ",".join(repr(float(x)) for x in b)


def cases(n):
    """name: (options of run A, options of run B, the map from B's cell arrays onto A's cells)."""
    tg = ["-options_file", os.path.join(OPTS, "scenes", "taylor_green.opts"), "-method", "les"]
    lock = ["-options_file", os.path.join(OPTS, "scenes", "lock_exchange.opts"),
            "-options_file", os.path.join(OPTS, "methods", "les.opts"), "-t_end", "4", "-output_every", "4"]
    lock_per = lock + ["-domain_lx", "1.2"] + PER + ["-les_nx", str(6 * n), "-les_ny", str(n)]
    drop = ["-options_file", os.path.join(OPTS, "scenes", "oscillating_drop.opts"), "-method", "les",
            "-les_nx", str(n), "-les_ny", str(n), "-t_end", "0.1", "-output_every", "0.1"] + PER + PER_Y
    side2 = ["-domain_lx", "2", "-domain_ly", "2"]
    return {
        "tgv": (tg + ["-les_nx", str(n), "-les_ny", str(n), "-dt", "5e-4"],
                tg + side2 + PER + PER_Y + ["-les_nx", str(2 * n), "-les_ny", str(2 * n), "-dt", "5e-4"],
                lambda y: y[:n, :n]),
        "lock": (lock + ["-domain_lx", "0.6", "-bc_left", "slip", "-bc_right", "slip", "-les_nx", str(3 * n),
                         "-les_ny", str(n)],
                 lock_per + ["-dense_region", boxes(0.3, 0, 0.9, 0.2)],
                 lambda y: y[:, 3 * n:]),
        # B is A moved by 0.2 m (n cells) to the right: the seam, a symmetry line of A, is one of nothing in B.
        "lock_shift": (lock_per + ["-dense_region", boxes(0.3, 0, 0.9, 0.2)],
                       lock_per + ["-dense_region", boxes(0.5, 0, 1.1, 0.2)],
                       lambda y: np.roll(y, -n, axis=1)),
        # B is A moved by -0.6 m (3n/8 cells) both ways: its drop straddles both seams, off-centre.
        "drop_shift": (drop + ["-dense_ellipse", "0.8,0.8,0.22,0.18181818"],
                       drop + ["-dense_ellipse", "0.2,0.2,0.22,0.18181818"],
                       lambda y: np.roll(y, (3 * n // 8, 3 * n // 8), axis=(0, 1))),
    }


def run(a, opts, out):
    if os.path.isdir(out):
        shutil.rmtree(out)
    cmd = shlex.split(a.mpiexec) + ["-n", str(a.n), a.dcflow] + opts + ["-output_dir", out] + a.extra
    print("run:", " ".join(cmd), flush=True)
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=900)
    if p.returncode != 0:
        print("\n".join(p.stdout.splitlines()[-3:] + p.stderr.splitlines()[-5:]))
        raise RuntimeError(f"dcflow exited with {p.returncode} in {out}")


def last_snapshot(out):
    with open(os.path.join(out, "snapshots.csv")) as f:
        name = list(csv.DictReader(f))[-1]["file"]
    with h5py.File(os.path.join(out, name), "r") as h:
        return float(h.attrs["time"]), {k: np.squeeze(np.asarray(h[k])) for k in ("u", "v", "p", "f")}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dcflow")
    ap.add_argument("mpiexec")
    ap.add_argument("out")
    ap.add_argument("--case", required=True, choices=["tgv", "lock", "lock_shift", "drop_shift"])
    ap.add_argument("--cells", type=int, default=0, help="N (default: 32 tgv, 40 lock and lock_shift, "
                    "64 drop_shift)")
    ap.add_argument("-n", type=int, default=2, help="MPI ranks")
    argv = sys.argv[1:]
    cut = argv.index("--") if "--" in argv else len(argv)
    a = ap.parse_args(argv[:cut])
    a.extra = argv[cut + 1:]  # further dcflow options for both runs
    n = a.cells or {"tgv": 32, "lock": 40, "lock_shift": 40, "drop_shift": 64}[a.case]
    opts_a, opts_b, onto_a = cases(n)[a.case]
    passed = failed = 0
    try:
        run(a, opts_a, os.path.join(a.out, "a"))
        run(a, opts_b, os.path.join(a.out, "b"))
        tw, w = last_snapshot(os.path.join(a.out, "a"))
        tp, p = last_snapshot(os.path.join(a.out, "b"))
    except (RuntimeError, subprocess.TimeoutExpired, OSError, KeyError, ValueError) as e:
        print("FAIL:", e)
        print("0 passed, 1 failed")
        sys.exit(1)
    ok = abs(tw - tp) <= 1e-12 * max(1.0, tw)
    print(f"{'PASS' if ok else 'FAIL'}: both last snapshots at t = {tw:.10g} s ({tp:.10g} s)")
    passed, failed = passed + ok, failed + (not ok)
    for k in ("u", "v", "f", "p"):
        x, y = w[k], onto_a(p[k])
        if x.shape != y.shape:
            print(f"FAIL: {k}: run A's {x.shape} against run B's {y.shape}")
            failed += 1
            continue
        if k == "p":
            x, y = x - x.mean(), y - y.mean()
        # A one-fluid run's f is 0 everywhere: its scale is then 1 (the fraction's own).
        scale = float(np.abs(x).max()) or (1.0 if k == "f" else 0.0)
        d = float(np.abs(x - y).max())
        ok = scale > 0 and d <= TOL[k] * scale
        print(f"{'PASS' if ok else 'FAIL'}: {k}: max |A - B| = {d:.3e}, {d / scale:.3e} of "
              f"max |{k}| = {scale:.4g} (need <= {TOL[k]:.0e})")
        passed, failed = passed + ok, failed + (not ok)
    print(f"{passed} passed, {failed} failed")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
