#!/usr/bin/python3
"""Lock-exchange front speed against resolution: the fitted Froude number Fr = U/sqrt(g'H) (band [0.40, 0.50]:
Benjamin 1968 / Shin, Dalziel & Linden 2004 give 0.5 for the energy-conserving current; real currents at Re ~ 1e4
run a few percent to ~15 % slower), the wall time, and the front history against the finest run.

  bench/les_froude.py [--grids 200x20,400x40,800x80] [--scenes lock_exchange,lock_exchange_miscible] [--ranks 2]
                      [--t-end 12] [--tag NAME] [-- extra dcflow options]

Writes bench/results/les_froude[_TAG].csv, .md and .png (front x/H against t/t0 for every run).
"""
import argparse, csv, json, os, subprocess, sys
from benchlib import DCFLOW, ENV, MPIEXEC, machine as machine_line, parse, results_path, write_csv

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("--grids", default="200x20,400x40,800x80")
ap.add_argument("--scenes", default="lock_exchange,lock_exchange_miscible")
ap.add_argument("--ranks", type=int, default=2)
ap.add_argument("--t-end", type=float, default=12)
ap.add_argument("--tag", default="")
a, extra, argv = parse(ap)
mpiexec, env = MPIEXEC, ENV
work = os.path.join(root, "bench", "work")
os.makedirs(work, exist_ok=True)
machine = machine_line()

runs = []
for scene in a.scenes.split(","):
    for grid in a.grids.split(","):
        nx, ny = (int(v) for v in grid.split("x"))
        out = os.path.join(work, f"froude_{scene}_{grid}{a.tag}")
        cmd = mpiexec + ["-n", str(a.ranks), DCFLOW, "-options_file",
                         f"{root}/petsc_options/scenes/{scene}.opts", "-options_file",
                         f"{root}/petsc_options/methods/les.opts", "-les_nx", str(nx), "-les_ny", str(ny),
                         "-t_end", str(a.t_end), "-output_dir", out, "-output_overwrite"] + extra
        print("bench:", " ".join(cmd), flush=True)
        p = subprocess.run(cmd, capture_output=True, text=True, env=env)
        if p.returncode:
            sys.exit(f"bench: exit {p.returncode}: {p.stderr[-500:]}")
        s = json.load(open(os.path.join(out, "summary.json")))
        d = list(csv.DictReader(open(os.path.join(out, "diagnostics.csv"))))
        runs.append({"scene": scene, "grid": grid, "cells": nx * ny, "ranks": a.ranks, "steps": s["steps"],
                     "wall_s": s["wall_s"], "core_s": s["wall_s"] * a.ranks, "front_fr": s["front_fr"] or float("nan"),
                     "nose_fr": s.get("nose_fr") or float("nan"),
                     "front_x_over_H": s["front_x_over_H"], "mass_change": abs(float(d[-1]["mass_dense"]) /
                                                                             float(d[0]["mass_dense"]) - 1),
                     "t": [float(r["t_over_t0"]) for r in d], "x": [float(r["front_x"]) / s["scales"]["H"] for r in d]})
        r = runs[-1]
        print(f"  {scene} {grid}: Fr {r['front_fr']:.4f} (nose {r['nose_fr']:.4f}), x/H {r['front_x_over_H']:.3f}, {r['wall_s']:.1f} s", flush=True)


def err_vs(ref, r):
    """Mean |x - x_ref| / x_ref over the reference times within the run (front history error)."""
    import bisect
    e = []
    for t, x in zip(ref["t"], ref["x"]):
        k = bisect.bisect_left(r["t"], t)
        if 0 < k < len(r["t"]) and t > 0.5:
            w = (t - r["t"][k - 1]) / (r["t"][k] - r["t"][k - 1])
            e.append(abs(r["x"][k - 1] + w * (r["x"][k] - r["x"][k - 1]) - x) / x)
    return sum(e) / len(e) if e else float("nan")


name = results_path("les_froude", a.tag)
for scene in a.scenes.split(","):
    rs = [r for r in runs if r["scene"] == scene]
    finest = max(rs, key=lambda r: r["cells"])
    for r in rs:
        r["front_err_vs_finest"] = err_vs(finest, r)
keys = ["scene", "grid", "cells", "ranks", "steps", "wall_s", "core_s", "front_fr", "nose_fr", "front_x_over_H",
        "front_err_vs_finest", "mass_change"]
write_csv(name + ".csv", [{k: r[k] for k in keys} for r in runs],
          [f"machine: {machine}", f"command: bench/les_froude.py {' '.join(argv)}"], digits=5)
with open(name + ".md", "w") as f:
    f.write(f"Machine: {machine}; lock exchange to t = {a.t_end} s on {a.ranks} ranks, methods/les.opts"
            + (f" + `{' '.join(extra)}`" if extra else "") + "\n\n")
    f.write("| scene | grid | Fr (bottom row) | Fr (nose) | x/H at end | front error vs finest | wall [s] | steps "
            "| mass change |\n|---|---|---|---|---|---|---|---|---|\n")
    for r in runs:
        f.write(f"| {r['scene']} | {r['grid']} | {r['front_fr']:.4f} | {r['nose_fr']:.4f} | {r['front_x_over_H']:.3f} | "
                f"{100 * r['front_err_vs_finest']:.2f} % | {r['wall_s']:.1f} | {r['steps']} | {r['mass_change']:.1e} |\n")
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
fig, ax = plt.subplots(figsize=(8, 4.5))
for r in runs:
    ax.plot(r["t"], r["x"], ls="-" if r["scene"] == "lock_exchange" else "--",
            label=f"{r['scene'].replace('lock_exchange', 'LE')} {r['grid']} (Fr {r['front_fr']:.3f})")
t = [0, max(runs[0]["t"])]
x0 = runs[0]["x"][0]
for fr, ls in ((0.5, ":"), (0.4, "-.")):
    ax.plot(t, [x0, x0 + fr * t[1]], "k" + ls, lw=0.8, label=f"Fr = {fr}")
ax.set_xlabel("t / t0")
ax.set_ylabel("front x / H")
ax.grid(alpha=0.3)
ax.legend(fontsize=8)
ax.set_title("VOF-LES lock exchange: front position against resolution")
fig.tight_layout()
fig.savefig(name + ".png", dpi=120)
print(f"bench: wrote {name}.csv, .md, .png")
