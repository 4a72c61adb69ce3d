#!/usr/bin/python3
"""The 3D Taylor-Green vortex at Re = 1600 (scenes/taylor_green_3d.opts) against the spectral DNS: the
dissipation rate -dE/dt (per unit mass) over t in [0, T], on each grid with each sub-grid model, the wall time,
the cost per cell-step, and the error of the dissipation history against the DNS's published landmarks.

  bench/taylor_green_3d.py [--grids 32,64] [--sgs none,smagorinsky,dynamic] [--convection vanleer]
                           [--ranks 2] [--t-end 14] [--tag NAME] [--replot] [-- extra dcflow options]

The reference: the 512^3 pseudo-spectral DNS of van Rees et al. (2011, J. Comput. Phys. 230, 2794), also the
International Workshop on High-Order CFD Methods' case C3.5 (Brachet et al. 1983 at lower resolution): the
dissipation peaks at 0.0127 m^2/s^3 near t = 9.0 s, from 6 nu E0 = 4.69e-4 at t = 0 (E0 = 1/8 m^2/s^2, exact).
The measures: the peak's value and time against the DNS's (its whole history is not reproduced here).

Writes bench/results/taylor_green_3d[_TAG].csv, .md and .png (the dissipation histories against the DNS points).
"""
import argparse, csv, json, os, subprocess, sys

import numpy as np

from benchlib import DCFLOW, ENV, MPIEXEC, machine as machine_line, parse, results_path, write_csv

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PEAK, T_PEAK = 0.0127, 9.0  # van Rees et al. (2011), 512^3 spectral DNS
EPS0 = 6 / 1600 / 8  # 6 nu E0: the laminar vortex's exact initial dissipation

ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("--grids", default="32,64")
ap.add_argument("--sgs", default="none,smagorinsky,dynamic")
ap.add_argument("--convection", default="vanleer")
ap.add_argument("--ranks", type=int, default=2)
ap.add_argument("--t-end", type=float, default=14)
ap.add_argument("--tag", default="")
ap.add_argument("--replot", action="store_true", help="the table and plot from the runs already in bench/work")
a, extra, argv = parse(ap)
work = os.path.join(ROOT, "bench", "work")
os.makedirs(work, exist_ok=True)
machine = machine_line()

runs = []
for n in (int(v) for v in a.grids.split(",")):
    for sgs in a.sgs.split(","):
        out = os.path.join(work, f"tgv3d_{n}_{sgs}_{a.convection}{a.tag}")
        cmd = MPIEXEC + ["-n", str(a.ranks), DCFLOW, "-options_file", f"{ROOT}/petsc_options/scenes/taylor_green_3d.opts",
                         "-options_file", f"{ROOT}/petsc_options/methods/les.opts", "-les_nx", str(n), "-les_ny",
                         str(n), "-les_nz", str(n), "-les_sgs", sgs, "-les_convection", a.convection, "-t_end",
                         str(a.t_end), "-output_every", str(a.t_end), "-output_dir", out, "-output_overwrite"] + extra
        if not a.replot:
            print("bench:", " ".join(cmd), flush=True)
            p = subprocess.run(cmd, capture_output=True, text=True, env=ENV)
            if p.returncode:
                sys.exit(f"bench: exit {p.returncode}: {p.stderr[-800:]}")
        s = json.load(open(os.path.join(out, "summary.json")))
        d = list(csv.DictReader(open(os.path.join(out, "diagnostics.csv"))))
        t = np.array([float(r["t"]) for r in d])
        e = np.array([float(r["kinetic_energy"]) for r in d]) / (2 * np.pi) ** 3  # rho = 1 kg/m^3
        eps = -np.gradient(e, t)
        k = int(np.argmax(eps))
        cells = n ** 3
        runs.append({"grid": f"{n}^3", "cells": cells, "sgs": sgs, "convection": a.convection, "ranks": a.ranks,
                     "steps": s["steps"], "wall_s": s["wall_s"],
                     "us_per_cell_step": 1e6 * s["wall_s"] * a.ranks / (cells * s["steps"]),
                     "eps_peak": float(eps[k]), "t_peak": float(t[k]), "peak_err": float(eps[k] / PEAK - 1),
                     "t_peak_err": float(t[k] / T_PEAK - 1), "t": t, "eps": eps})
        r = runs[-1]
        print(f"  {n}^3 {sgs}: peak {r['eps_peak']:.5f} ({100 * r['peak_err']:+.1f} %) at t {r['t_peak']:.2f} s "
              f"({100 * r['t_peak_err']:+.1f} %), {r['wall_s']:.1f} s, {r['us_per_cell_step']:.3f} core-us per "
              "cell-step", flush=True)

name = results_path("taylor_green_3d", a.tag)
keys = ["grid", "cells", "sgs", "convection", "ranks", "steps", "wall_s", "us_per_cell_step", "eps_peak", "t_peak",
        "peak_err", "t_peak_err"]
write_csv(name + ".csv", [{k: r[k] for k in keys} for r in runs],
          [f"machine: {machine}", f"command: bench/taylor_green_3d.py {' '.join(argv)}",
           f"reference: van Rees et al. (2011) 512^3 spectral DNS, peak {PEAK} at t = {T_PEAK} s"], digits=5)
with open(name + ".md", "w") as f:
    f.write(f"Machine: {machine}; the 3D Taylor-Green vortex at Re = 1600 to t = {a.t_end} s on {a.ranks} ranks, "
            f"methods/les.opts, -les_convection {a.convection}" + (f" + `{' '.join(extra)}`" if extra else "") +
            f". DNS (van Rees et al. 2011): peak {PEAK} m^2/s^3 at t = {T_PEAK} s.\n\n")
    f.write("| grid | sgs | peak -dE/dt [m^2/s^3] | vs DNS | at t [s] | vs DNS | wall [s] | steps "
            "| core-us / cell-step |\n|---|---|---|---|---|---|---|---|---|\n")
    for r in runs:
        f.write(f"| {r['grid']} | {r['sgs']} | {r['eps_peak']:.5f} | {100 * r['peak_err']:+.1f} % | {r['t_peak']:.2f} | "
                f"{100 * r['t_peak_err']:+.1f} % | {r['wall_s']:.1f} | {r['steps']} | {r['us_per_cell_step']:.3f} |\n")
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
fig, ax = plt.subplots(figsize=(8, 4.5))
styles = {"none": "-", "smagorinsky": "--", "dynamic": ":"}
for r in runs:
    ax.plot(r["t"], r["eps"], ls=styles.get(r["sgs"], "-"), label=f"{r['grid']} {r['sgs']} ({r['wall_s']:.0f} s)")
ax.plot([0, T_PEAK], [EPS0, PEAK], "ko", ms=5, label="DNS 512^3: t = 0 and the peak (van Rees et al. 2011)")
ax.set_xlabel("t [s]")
ax.set_ylabel("-dE/dt [m^2/s^3]")
ax.grid(alpha=0.3)
ax.legend(fontsize=8)
ax.set_title("3D Taylor-Green vortex, Re = 1600: dissipation rate against the spectral DNS")
fig.tight_layout()
fig.savefig(name + ".png", dpi=120)
print(f"bench: wrote {name}.csv, .md, .png")
