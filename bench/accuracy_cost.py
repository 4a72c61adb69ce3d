#!/usr/bin/python3
"""What accuracy costs in time: every run a point (error against core-seconds), each method's Pareto front.

  bench/accuracy_cost.py [--les-lock 100x10,200x20,400x40,800x80] [--les-dam 80x30,160x60,240x90,320x120]
                         [--sph-lock 0.02,0.01,0.0075,0.005] [--sph-dam 0.005,0.004,0.003,0.002]
                         [--ranks 2] [--tag NAME]

Errors: lock exchange, the mean relative error of the nose position history against the finest VOF-LES run
(the last of --les-lock, for both methods; stated in the table), with the fitted Fr beside it; dam break, the
mean relative error in Z = x/a against Martin & Moyce (1952) over the tabulated T the tank allows
(tests/validation/check_dam_break.py's measure), both methods to t = 0.3 s (ISPH: void above the water, as the
paper's Fig. 2). ISPH runs use methods/sph.opts (assembled PPE, adaptive dt). Writes
bench/results/accuracy_cost[_TAG].{csv,md,png}.
"""
import argparse, csv, json, os, shutil, subprocess, sys
from benchlib import DCFLOW, ENV, MPIEXEC, interp, machine as machine_line, results_path, write_csv

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("--les-lock", default="100x10,200x20,400x40,800x80")
ap.add_argument("--les-dam", default="80x30,160x60,240x90,320x120")
ap.add_argument("--sph-lock", default="0.02,0.01,0.0075,0.005")
ap.add_argument("--sph-dam", default="0.005,0.004,0.003,0.002")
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
    lock.append(("les", g, s, [float(r["t"]) for r in d], [float(r["nose_x"]) for r in d]))
for dx in a.sph_lock.split(","):
    s, d = run(f"lock_sph_{dx}", ["-options_file", f"{root}/petsc_options/scenes/lock_exchange.opts", "-options_file",
                                  f"{root}/petsc_options/methods/sph.opts", "-sph_dx", dx])
    lock.append(("sph", f"dx {dx}", s, [float(r["t"]) for r in d], [float(r["nose_x"]) for r in d]))
fin = [q for q in lock if q[0] == "les"][-1]  # the reference: the finest VOF-LES run
for method, g, s, ts, xs in lock:
    e = [abs(interp(ts, xs, t) - x) / x for t, x in zip(fin[3], fin[4]) if t > 1.0 and interp(ts, xs, t) is not None]
    size = s.get("cells") or s["particles"]
    rows.append({"case": "lock_exchange", "method": method, "resolution": g, "cells": size,
                 "core_s": s["wall_s"] * a.ranks, "wall_s": s["wall_s"],
                 "error": sum(e) / len(e) if (method, g) != (fin[0], fin[1]) and e else float("nan"),
                 "error_of": f"nose history vs les {fin[1]}", "fr": s["nose_fr"] or float("nan"),
                 "fr_error": abs((s["nose_fr"] or float("nan")) - 0.45) / 0.45})
    print(f"  lock {method} {g}: {rows[-1]['core_s']:.1f} core-s, error {rows[-1]['error']:.4f}, Fr {s['nose_fr']:.4f}",
          flush=True)
# Dam break.
ref = [l for l in open(os.path.join(root, "tests", "data", "martin_moyce_1952_n2_2_front.csv")) if not l.startswith("#")]
ref = [(float(r["T"]), float(r["Z"])) for r in csv.DictReader(ref)]
dams = [("les", g, ["-les_nx", g.split("x")[0], "-les_ny", g.split("x")[1]]) for g in a.les_dam.split(",")]
dams += [("sph", f"dx {dx}", ["-options_file", f"{root}/petsc_options/methods/sph.opts", "-ambient_rho", "0", "-sph_dx", dx])
         for dx in a.sph_dam.split(",")]
for method, g, opts in dams:
    s, d = run(f"dam_{method}_{g.replace(' ', '')}",
               ["-options_file", f"{root}/petsc_options/scenes/dam_break.opts"] + opts + ["-t_end", "0.3"])
    A, TS, LX = s["scales"]["column_width"], s["scales"]["T_scale"], s["domain"]["lx"]
    T = [float(r["t"]) * TS for r in d]
    Z = [float(r["front_x"]) / A for r in d]
    e = []
    for t, z in ref:
        zs = interp(T, Z, t)
        if zs is not None and zs <= LX / A - 1:
            e.append(abs(zs - z) / z)
    rows.append({"case": "dam_break", "method": method, "resolution": g, "cells": s.get("cells") or s["particles"],
                 "core_s": s["wall_s"] * a.ranks,
                 "wall_s": s["wall_s"], "error": sum(e) / len(e), "error_of": "Z vs Martin & Moyce 1952",
                 "fr": float("nan"), "fr_error": float("nan")})
    print(f"  dam {method} {g}: {rows[-1]['core_s']:.1f} core-s, error {rows[-1]['error']:.4f}", flush=True)

name = results_path("accuracy_cost", a.tag)
write_csv(name + ".csv", rows, [f"machine: {machine}; {a.ranks} ranks",
                                 f"command: bench/accuracy_cost.py {' '.join(sys.argv[1:])}"], digits=5)
with open(name + ".md", "w") as f:
    f.write(f"Machine: {machine}; {a.ranks} ranks.\n\n| case | method | resolution | cells or particles | core-s | error "
            "| error of | Fr (nose) |\n|---|---|---|---|---|---|---|---|\n")
    for r in rows:
        f.write(f"| {r['case']} | {r['method']} | {r['resolution']} | {r['cells']} | {r['core_s']:.1f} | "
                f"{100 * r['error']:.2f} % | {r['error_of']} | {r['fr']:.4f} |\n")
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
fig, ax = plt.subplots(figsize=(7, 5))
NAMES = {"les": "VOF-LES", "sph": "ISPH"}
for (case, method), mk in ((("lock_exchange", "les"), "o"), (("dam_break", "les"), "s"), (("lock_exchange", "sph"), "^"),
                           (("dam_break", "sph"), "D")):
    pts = sorted([(r["core_s"], r["error"], r["resolution"]) for r in rows
                  if r["case"] == case and r["method"] == method and r["error"] == r["error"]])
    if not pts:
        continue
    ax.loglog([p[0] for p in pts], [p[1] for p in pts], mk, label=f"{NAMES[method]} {case.replace('_', ' ')}")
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
