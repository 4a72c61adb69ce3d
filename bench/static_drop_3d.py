#!/usr/bin/python3
"""The static drop's spurious currents over time, in 3D and in 2D (issue 35): does the balanced-force surface
tension with height-function curvature bring the 3D drop to rest, as Popinet (2009) shows it must, or do its
currents persist?

  bench/static_drop_3d.py [--grids 16,32] [--t-end 5] [--ranks 2] [--tag NAME] [--replot] [-- extra options]

Each grid N runs scenes/static_droplet_3d.opts (a sphere of D = 0.8 in the unit box, sigma = 1, rho = 1,
La = sigma rho D / mu^2 = 12000; methods/les.opts) on N^3 cells and scenes/static_droplet.opts (the circle) on N^2,
to --t-end (the capillary time sqrt(rho D^3 / sigma) is 0.72 s, the viscous one D^2 / nu 78 s). Per run: the
spurious currents' capillary number Ca = max |u| sqrt(D / sigma) (Basilisk's spurious.c measure; diagnostics
u_max) at t = 0.2 s, its largest and its last value; the Laplace jump (the mean pressure where f > 0.999 less the
mean where f < 0.001, in the last snapshot) against 2 sigma / R in 3D and sigma / R in 2D; the dense volume's
drift. --replot redraws from the runs already in bench/work. Writes bench/results/static_drop_3d[_TAG].{csv,md,png} (Ca against t, log scale).
"""
import argparse, csv, os, subprocess, sys, time

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from benchlib import DCFLOW, ENV, MPIEXEC, ROOT, machine, parse, results_path, write_csv  # noqa: E402

D, SIGMA = 0.8, 1.0
ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("--grids", default="16,32")
ap.add_argument("--t-end", type=float, default=5.0)
ap.add_argument("--ranks", type=int, default=2)
ap.add_argument("--tag", default="")
ap.add_argument("--replot", action="store_true", help="the table and plot from the runs already in bench/work")
a, extra, argv = parse(ap)
old = {}  # --replot: the wall times of the runs, from the table they made
if a.replot and os.path.isfile(results_path("static_drop_3d", a.tag) + ".csv"):
    old = {r["grid"]: float(r["wall_s"]) for r in csv.DictReader(
        l for l in open(results_path("static_drop_3d", a.tag) + ".csv") if not l.startswith("#"))}
work = os.path.join(ROOT, "bench", "work")
rows, curves = [], []
for n in (int(v) for v in a.grids.split(",")):
    for dim in (3, 2):
        scene = "static_droplet_3d.opts" if dim == 3 else "static_droplet.opts"
        out = os.path.join(work, f"static_drop_{dim}d_{n}{a.tag}")
        cells = ["-les_nx", str(n), "-les_ny", str(n)] + (["-les_nz", str(n)] if dim == 3 else [])
        cmd = MPIEXEC + ["-n", str(a.ranks), DCFLOW, "-options_file", os.path.join(ROOT, "petsc_options", "scenes",
                                                                                  scene),
                         "-options_file", os.path.join(ROOT, "petsc_options", "methods", "les.opts")] + cells + [
            "-t_end", repr(a.t_end), "-output_every", repr(a.t_end), "-output_dir", out, "-output_overwrite"] + extra
        if a.replot:
            wall = old.get(f"{n}^{dim}", float("nan"))
        else:
            print("bench:", " ".join(cmd), flush=True)
            w0 = time.time()
            p = subprocess.run(cmd, capture_output=True, text=True, env=ENV)
            if p.returncode != 0:
                sys.exit(f"static_drop_3d: dcflow exit {p.returncode}: {p.stderr[-400:]}")
            wall = time.time() - w0
        d = list(csv.DictReader(open(os.path.join(out, "diagnostics.csv"))))
        t = np.array([float(r["t"]) for r in d])
        ca = np.array([float(r["u_max"]) for r in d]) * np.sqrt(D / SIGMA)
        m = np.array([float(r["mass_dense"]) for r in d])
        snaps = list(csv.DictReader(open(os.path.join(out, "snapshots.csv"))))
        with h5py.File(os.path.join(out, snaps[-1]["file"]), "r") as h:
            f, pr = np.asarray(h["f"]), np.asarray(h["p"])
        jump = pr[f > 0.999].mean() - pr[f < 0.001].mean()
        exact = (2 if dim == 3 else 1) * SIGMA / (D / 2)
        k02 = int(np.argmin(np.abs(t - 0.2)))
        rows.append({"dim": dim, "grid": f"{n}^{dim}", "R_over_h": D / 2 * n, "steps": len(d), "wall_s": wall,
                     "ca_t02": ca[k02], "ca_max": ca.max(), "t_ca_max": t[int(np.argmax(ca))], "ca_end": ca[-1],
                     "t_end": t[-1], "jump_error": jump / exact - 1, "volume_drift": float(np.abs(m / m[0] - 1).max())})
        curves.append((dim, n, t, ca))
        print(rows[-1], flush=True)
base = results_path("static_drop_3d", a.tag)
head = [f"Machine: {machine()}; {a.ranks} ranks, methods/les.opts, to t = {a.t_end:g} s",
        f"Command: bench/static_drop_3d.py {' '.join(argv)}"]
write_csv(base + ".csv", rows, head)
fig, ax = plt.subplots(figsize=(6.5, 4.2), layout="constrained")
for dim, n, t, ca in curves:
    ax.semilogy(t[1:], ca[1:], "-" if dim == 3 else ":", label=f"{n}^{dim}")  # after the still start
ax.set_xlabel("t [s] (capillary time 0.72 s)")
ax.set_ylabel("Ca = max |u| sqrt(D / sigma)")
ax.set_title("Static drop, La = 12000: spurious currents", fontsize=10)
ax.grid(alpha=0.3, which="both")
ax.legend(fontsize=8)
fig.savefig(base + ".png", dpi=120)
with open(base + ".md", "w") as fo:
    fo.write("\n".join(head) + "\n\n| grid | R / h | steps | Ca at t = 0.2 s | largest Ca (at t [s]) | Ca at the end | "
             "Laplace jump vs exact | volume drift | wall [s] |\n|---|---|---|---|---|---|---|---|---|\n")
    for r in rows:
        fo.write(f"| {r['grid']} | {r['R_over_h']:.1f} | {r['steps']} | {r['ca_t02']:.2e} | {r['ca_max']:.2e} "
                 f"({r['t_ca_max']:.2f}) | {r['ca_end']:.2e} | {100 * r['jump_error']:+.2f} % | "
                 f"{r['volume_drift']:.1e} | {r['wall_s']:.1f} |\n")
print(open(base + ".md").read())
