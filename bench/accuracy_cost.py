#!/usr/bin/python3
"""What accuracy costs in time: every run a point (error against core-seconds), each method's Pareto front.

  bench/accuracy_cost.py [--les-lock 100x10,200x20,400x40,800x80] [--les-dam 80x30,160x60,320x120,640x240]
                         [--ranks 2] [--tag NAME]

Errors: lock exchange, the mean relative front-history error against the finest run of the same method (stated
in the table), and |Fr - 0.45| / 0.45 beside it; dam break, the mean relative error in Z = x/a against Martin &
Moyce (1952) over the tabulated T the tank allows (tests/validation/check_dam_break.py's measure). Writes
bench/results/accuracy_cost[_TAG].{csv,md,png}. SPH points join when the ISPH method lands.
"""
import argparse, csv, json, os, shutil, subprocess, sys
from benchlib import DCFLOW, ENV, MPIEXEC, interp, machine as machine_line, write_csv

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("--les-lock", default="100x10,200x20,400x40,800x80")
ap.add_argument("--les-dam", default="80x30,160x60,320x120,640x240")
ap.add_argument("--ranks", type=int, default=2)
ap.add_argument("--tag", default="")
a = ap.parse_args()
mpiexec, env = MPIEXEC, ENV
work = os.path.join(root, "bench", "work", "accuracy")
os.makedirs(work, exist_ok=True)
dcflow = DCFLOW
machine = machine_line()


def run(name, opts):
    out = os.path.join(work, name)
    if os.path.isdir(out):
        shutil.rmtree(out)
    p = subprocess.run(mpiexec + ["-n", str(a.ranks), dcflow] + opts + ["-output_dir", out], capture_output=True,
                       text=True, env=env)
    if p.returncode:
        sys.exit(f"accuracy: {name} failed: {p.stderr[-400:]}")
    s = json.load(open(os.path.join(out, "summary.json")))
    d = list(csv.DictReader(open(os.path.join(out, "diagnostics.csv"))))
    return s, d


rows = []
# Lock exchange.
lock = []
for g in a.les_lock.split(","):
    nx, ny = g.split("x")
    s, d = run(f"lock_{g}", ["-options_file", f"{root}/petsc_options/scenes/lock_exchange.opts", "-options_file",
                             f"{root}/petsc_options/methods/les.opts", "-les_nx", nx, "-les_ny", ny])
    lock.append((g, s, [float(r["t"]) for r in d], [float(r["nose_x"]) for r in d]))
fin = lock[-1]
for g, s, ts, xs in lock:
    e = [abs(interp(ts, xs, t) - x) / x for t, x in zip(fin[2], fin[3]) if t > 1.0 and interp(ts, xs, t) is not None]
    rows.append({"case": "lock_exchange", "method": "les", "resolution": g, "cells": s["cells"],
                 "core_s": s["wall_s"] * a.ranks, "wall_s": s["wall_s"],
                 "error": sum(e) / len(e) if g != fin[0] and e else float("nan"),
                 "error_of": f"front history vs les {fin[0]}", "fr": s["nose_fr"] or float("nan"),
                 "fr_error": abs((s["nose_fr"] or float("nan")) - 0.45) / 0.45})
    print(f"  lock {g}: {rows[-1]['core_s']:.1f} core-s, error {rows[-1]['error']:.4f}, Fr {s['nose_fr']:.4f}", flush=True)
# Dam break.
ref = [l for l in open(os.path.join(root, "tests", "data", "martin_moyce_1952_n2_2_front.csv")) if not l.startswith("#")]
ref = [(float(r["T"]), float(r["Z"])) for r in csv.DictReader(ref)]
for g in a.les_dam.split(","):
    nx, ny = g.split("x")
    s, d = run(f"dam_{g}", ["-options_file", f"{root}/petsc_options/scenes/dam_break.opts", "-les_nx", nx, "-les_ny", ny,
                            "-t_end", "0.3"])
    A, TS, LX = s["scales"]["column_width"], s["scales"]["T_scale"], s["domain"]["lx"]
    T = [float(r["t"]) * TS for r in d]
    Z = [float(r["front_x"]) / A for r in d]
    e = []
    for t, z in ref:
        zs = interp(T, Z, t)
        if zs is not None and zs <= LX / A - 1:
            e.append(abs(zs - z) / z)
    rows.append({"case": "dam_break", "method": "les", "resolution": g, "cells": s["cells"], "core_s": s["wall_s"] * a.ranks,
                 "wall_s": s["wall_s"], "error": sum(e) / len(e), "error_of": "Z vs Martin & Moyce 1952",
                 "fr": float("nan"), "fr_error": float("nan")})
    print(f"  dam {g}: {rows[-1]['core_s']:.1f} core-s, error {rows[-1]['error']:.4f}", flush=True)

name = os.path.join(root, "bench", "results", "accuracy_cost" + (("_" + a.tag) if a.tag else ""))
write_csv(name + ".csv", rows, [f"machine: {machine}; {a.ranks} ranks",
                                 f"command: bench/accuracy_cost.py {' '.join(sys.argv[1:])}"], digits=5)
with open(name + ".md", "w") as f:
    f.write(f"Machine: {machine}; {a.ranks} ranks.\n\n| case | method | resolution | core-s | error | error of | Fr (nose) |\n"
            "|---|---|---|---|---|---|---|\n")
    for r in rows:
        f.write(f"| {r['case']} | {r['method']} | {r['resolution']} | {r['core_s']:.1f} | {100 * r['error']:.2f} % | "
                f"{r['error_of']} | {r['fr']:.4f} |\n")
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
fig, ax = plt.subplots(figsize=(7, 5))
for case, mk in (("lock_exchange", "o"), ("dam_break", "s")):
    pts = sorted([(r["core_s"], r["error"], r["resolution"]) for r in rows if r["case"] == case and r["error"] == r["error"]])
    if not pts:
        continue
    ax.loglog([p[0] for p in pts], [p[1] for p in pts], mk, label=f"VOF-LES {case.replace('_', ' ')}")
    front, best = [], 1e300
    for p in pts:  # Pareto front: each point cheaper than all that are more accurate
        if p[1] < best:
            front.append(p)
            best = p[1]
    ax.loglog([p[0] for p in front], [p[1] for p in front], "-", lw=1, color=ax.lines[-1].get_color())
    for c, e, g in pts:
        ax.annotate(g, (c, e), fontsize=7, xytext=(3, 3), textcoords="offset points")
ax.set_xlabel("core-seconds to the end time")
ax.set_ylabel("mean relative error")
ax.grid(alpha=0.3, which="both")
ax.legend(fontsize=8)
ax.set_title("What accuracy costs (each method's Pareto front)")
fig.tight_layout()
fig.savefig(name + ".png", dpi=120)
print(f"accuracy: wrote {name}.csv, .md, .png")
