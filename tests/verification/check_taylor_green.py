#!/usr/bin/python3
"""Taylor-Green vortex: grid convergence of the VOF-LES solver (-method les) against the exact solution.

  check_taylor_green.py DCFLOW "MPIEXEC ..." OUTROOT [--grids 16,32,64,128] [--dt 5e-4] [-n 2]
                        [--scene petsc_options/scenes/taylor_green.opts] [-- EXTRA dcflow OPTIONS]

Scene (petsc_options/scenes/taylor_green.opts): unit box, slip walls, one fluid, nu = 0.01 m^2/s, U0 = 1 m/s,
t_end = 0.5 s. The exact Navier-Stokes solution (Taylor & Green 1937; slip walls are its symmetry lines)
    u =  U0 sin(k x) cos(k y) exp(-2 k^2 nu t),   v = -U0 cos(k x) sin(k y) exp(-2 k^2 nu t),
k = pi / L, so the kinetic energy decays as exp(-4 k^2 nu t), rate 4 pi^2 nu = 0.394784 1/s. Between periodic
sides (petsc_options/scenes/taylor_green_periodic.opts, a box of side 2 pi) the box holds a period: k = 2 pi / L.

For each grid N x N the script runs dcflow on 2 ranks with one FIXED time step for all grids (default
dt = 5e-4 s, 1000 steps). Why that dt: the explicit viscous term limits the step to dx^2 / (8 nu) = 7.6e-4 s at
N = 128 (src/les/effects.cpp, Viscosity::StableDt), and at dt = 5e-4 s the BDF2 time error is negligible: halving
dt (5e-4 -> 2.5e-4 s) changes the final velocity by 3.2e-9 rms at N = 16 and N = 64 alike (Richardson: time
error ~4e-9), four orders below the finest spatial error (~6e-5 at N = 128). The same dt on every grid keeps the
time error identical across grids, so it cannot masquerade as spatial convergence.

Checks (each counted):
  * L2 error (rms over the cells of (u - ue)^2 + (v - ve)^2) of the cell-centred velocity of the final snapshot
    against the exact solution at the snapshot's time (root attribute `time`, cross-checked with snapshots.csv);
    the observed order log2(e_N / e_2N) between successive grids must be >= 1.8 (the scheme is second order:
    MAC grid, central viscous stresses, QUICK convection).
  * The kinetic-energy decay rate, the least-squares slope of log(KE) against t over all rows of
    diagnostics.csv, is printed for every grid and must be within 2 % of 4 k^2 nu on the finest grid.
Prints the table and "N passed, M failed"; exits 1 on any failure.
"""
import argparse, csv, math, os, shlex, shutil, subprocess, sys, time

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
NU = 0.01  # m^2/s, -ambient_nu of taylor_green.opts (read back from summary.json below)
U0 = 1.0   # m/s, -initial_flow_u0 of taylor_green.opts (read back from summary.json below)
ORDER_MIN = 1.8   # second-order scheme (brief: >= 1.8 between successive grids)
KE_RTOL = 0.02    # brief: KE decay rate within 2 % of 4 k^2 nu on the finest grid


def run(a, n, out):
    if os.path.isdir(out):
        shutil.rmtree(out)
    cmd = shlex.split(a.mpiexec) + ["-n", str(a.n), a.dcflow, "-options_file", a.scene, "-method", "les",
                                    "-les_nx", str(n), "-les_ny", str(n), "-dt", repr(a.dt),
                                    "-output_every", "1e9", "-output_dir", out] + a.extra
    print("run:", " ".join(cmd), flush=True)
    t0 = time.time()
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    if p.returncode != 0:
        print("\n".join(p.stdout.splitlines()[-3:] + p.stderr.splitlines()[-5:]))
        raise RuntimeError(f"dcflow exited with {p.returncode} at N = {n}")
    return time.time() - t0


def analyse(out, n):
    summary = json_load(os.path.join(out, "summary.json"))
    opts = summary["options"]
    nu, u0 = float(opts.get("-ambient_nu", NU)), float(opts.get("-initial_flow_u0", U0))
    lx, ly = float(opts["-domain_lx"]), float(opts["-domain_ly"])
    with open(os.path.join(out, "snapshots.csv")) as f:
        snaps = list(csv.DictReader(f))
    last = snaps[-1]
    with h5py.File(os.path.join(out, last["file"]), "r") as h:
        t = float(h.attrs["time"])
        u = np.squeeze(np.asarray(h["u"]))
        v = np.squeeze(np.asarray(h["v"]))
    if abs(t - float(last["t"])) > 1e-12 * max(1.0, t):
        raise RuntimeError(f"snapshot time {t} differs from snapshots.csv {last['t']}")
    if u.shape != (n, n) or v.shape != (n, n):
        raise RuntimeError(f"snapshot u/v shape {u.shape}/{v.shape}, expected ({n}, {n})")
    # Cell centres; row j from the bottom, column i from the left.
    x = (np.arange(n) + 0.5) * lx / n
    y = (np.arange(n) + 0.5) * ly / n
    X, Y = np.meshgrid(x, y)  # X[j, i] = x_i, Y[j, i] = y_j
    k = wavenumber(opts, lx)
    decay = math.exp(-2 * k ** 2 * nu * t)
    ue = u0 * np.sin(k * X) * np.cos(k * Y) * decay
    ve = -u0 * np.cos(k * X) * np.sin(k * Y) * decay
    err = float(np.sqrt(np.mean((u - ue) ** 2 + (v - ve) ** 2)))
    with open(os.path.join(out, "diagnostics.csv")) as f:
        rows = list(csv.DictReader(f))
    tt = np.array([float(r["t"]) for r in rows])
    ke = np.array([float(r["kinetic_energy"]) for r in rows])
    rate = -float(np.polyfit(tt, np.log(ke), 1)[0])
    return t, err, rate, 4 * k ** 2 * nu, len(rows)


def wavenumber(opts, lx):
    """k of the initial flow: one vortex between slip walls (pi / L), a period of four between periodic
    sides (2 pi / L; src/common/scene.hpp, Scene::TaylorGreenK)."""
    return (2 if opts.get("-bc_left") == "periodic" else 1) * math.pi / lx


def json_load(path):
    import json
    with open(path) as f:
        return json.load(f)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dcflow")
    ap.add_argument("mpiexec", help='e.g. "mpiexec -q --oversubscribe"')
    ap.add_argument("outroot")
    ap.add_argument("--grids", default="16,32,64,128")
    ap.add_argument("--dt", type=float, default=5e-4, help="fixed time step [s] on every grid (see above)")
    ap.add_argument("-n", type=int, default=2, help="MPI ranks")
    ap.add_argument("--scene", default=os.path.join(HERE, "..", "..", "petsc_options", "scenes",
                                                    "taylor_green.opts"))
    ap.add_argument("extra", nargs="*", help="further dcflow options (after --)")
    a = ap.parse_args()
    grids = [int(g) for g in a.grids.split(",")]
    passed = failed = 0
    rows = []
    try:
        for n in grids:
            out = os.path.join(a.outroot, f"tg_n{n}")
            wall = run(a, n, out)
            rows.append((n,) + analyse(out, n) + (wall,))
    except (RuntimeError, subprocess.TimeoutExpired, KeyError, OSError) as e:
        print("FAIL:", e)
        print(f"{passed} passed, {failed + 1} failed")
        sys.exit(1)

    print(f"\n{'N':>5} {'t [s]':>8} {'L2 error':>12} {'order':>7} {'KE rate':>10} {'exact':>10} "
          f"{'rel.err':>10} {'rows':>6} {'wall[s]':>8}")
    orders = []
    for k, (n, t, err, rate, exact, nrows, wall) in enumerate(rows):
        order = math.log(rows[k - 1][2] / err) / math.log(n / rows[k - 1][0]) if k else float("nan")
        orders.append(order)
        print(f"{n:5d} {t:8.4f} {err:12.4e} {order:7.3f} {rate:10.6f} {exact:10.6f} "
              f"{rate / exact - 1:+10.2e} {nrows:6d} {wall:8.1f}")
    print()
    for k in range(1, len(rows)):
        ok = orders[k] >= ORDER_MIN
        print(f"{'PASS' if ok else 'FAIL'}: order {rows[k - 1][0]}->{rows[k][0]} = {orders[k]:.3f} "
              f"(need >= {ORDER_MIN})")
        passed, failed = passed + ok, failed + (not ok)
    n, _, _, rate, exact, _, _ = rows[-1]
    rel = abs(rate / exact - 1)
    ok = rel <= KE_RTOL
    print(f"{'PASS' if ok else 'FAIL'}: KE decay rate at N = {n}: {rate:.6f} 1/s vs 4 k^2 nu = {exact:.6f} 1/s, "
          f"relative error {rel:.2e} (need <= {KE_RTOL})")
    passed, failed = passed + ok, failed + (not ok)
    print(f"{passed} passed, {failed} failed")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
