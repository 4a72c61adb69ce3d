#!/usr/bin/python3
"""What accuracy costs in time: every run a point (error against core-seconds), each method's Pareto front.

  bench/accuracy_cost.py [--les-lock 100x10,200x20,400x40,800x80] [--les-dam 80x30,160x60,240x90,320x120]
                         [--sph-lock 0.02,0.01,0.0075,0.005] [--sph-dam 0.005,0.004,0.003,0.002]
                         [--variants all|none|NAME,...] [--variant-les-lock 200x20,400x40,800x80]
                         [--variant-les-dam 80x30,160x60,320x120] [--explicit-lock 0.02]
                         [--explicit-dam 0.005,0.004,0.003,0.002] [--ranks 2] [--reuse] [--tag NAME]

Errors: lock exchange, the mean relative error of the nose position history against the finest VOF-LES run
(the last of --les-lock, for both methods; stated in the table), with the fitted Fr beside it; dam break, the
mean relative error in Z = x/a against Martin & Moyce (1952) over the tabulated T the tank allows
(tests/validation/check_dam_break.py's measure), both methods to t = 0.3 s (ISPH: void above the water, as the
paper's Fig. 2). The default settings are methods/les.opts (VOF-LES: CG + BoomerAMG PPE, no SGS model) and
methods/sph.opts (ISPH: assembled PPE, adaptive dt). The solver and scheme choices beside them (--variants):

  les_gamg      the PPE with CG + GAMG (solvers/ppe_gamg.opts)
  les_bcgs_ilu  the paper's BiCGStab + block-Jacobi ILU, rtol 1e-5 (solvers/paper_bcgs_ilu.opts)
  les_dynamic   the dynamic Smagorinsky model (-les_sgs dynamic)
  les_paper     the paper's schemes and solvers (methods/les_paper.opts: QUICK, BDF2, fourth-order gradient,
                implicit viscosity by BiCGStab + ILU, dynamic SGS with Van Driest), on the same grids
  sph_explicit  the paper's PPE in dcflow's ISPH: methods/sph.opts with the explicit Jacobi iteration of eq. 7
                (50 sweeps to 1e-4) at the paper's fixed dt = 2e-5 s; the solver choice alone
  sph_paper     the paper's ISPH at the real ratio (methods/sph_paper.opts: that PPE and dt, a search every
                50 steps, with the stratification's hydrostatic pressure out of the PPE and shifting); not yet
                in results/accuracy_cost.*
  sph_paper_literal  the paper's ISPH as written (with methods/sph_paper_literal.opts: g on every particle, no
                shifting)
All three take 600 000 steps to the lock exchange's t = 12 s, so their lock runs are only --explicit-lock.
The ISPH's own solver and step choices run on the default spacings (--sph-lock, --sph-dam):
  sph_icc       the PPE with CG + block-Jacobi ICC (solvers/ppe_bjacobi_icc.opts): a cheap set-up, more
                iterations
  sph_cfl04     the adaptive step at Courant 0.4 (-sph_cfl 0.4 -sph_cfl_max 0.6 -sph_skin 1.5: the skin that
                lets the Courant number, not the skin, bound the step)
  sph_sgs       the Smagorinsky sub-particle-scale model (-sph_sgs smagorinsky)
  sph_fast      the three together
  sph_fastest   the DFSPH comparison's setting: the SGS model, Courant 0.4 with the least skin it needs (1.3), CG +
                ICC stopped at 1e-4 (solvers/ppe_icc_rtol4.opts)

The LES variants run on --variant-les-lock / --variant-les-dam, the explicit ISPH on --explicit-lock /
--explicit-dam. --reuse keeps finished runs in bench/work/accuracy (their wall time is from when they ran).
Writes bench/results/accuracy_cost[_TAG].{csv,md,png}: core-seconds, wall time and peak memory (resident set
summed over the ranks) against the error, each method's Pareto front over all its settings.
"""
import argparse, csv, json, os, shlex, shutil, subprocess, sys
from benchlib import DCFLOW, ENV, MPIEXEC, dam_front, front_distances, machine as machine_line, martin_moyce
from benchlib import nose_error, results_path, write_csv

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("--les-lock", default="100x10,200x20,400x40,800x80")
ap.add_argument("--les-dam", default="80x30,160x60,240x90,320x120")
ap.add_argument("--sph-lock", default="0.02,0.01,0.0075,0.005")
ap.add_argument("--sph-dam", default="0.005,0.004,0.003,0.002")
ap.add_argument("--variants", default="all")
ap.add_argument("--variant-les-lock", default="200x20,400x40,800x80")
ap.add_argument("--variant-les-dam", default="80x30,160x60,320x120")
ap.add_argument("--explicit-lock", default="0.02")
ap.add_argument("--explicit-dam", default="0.005,0.004,0.003,0.002")
ap.add_argument("--ranks", type=int, default=2)
ap.add_argument("--reuse", action="store_true")
ap.add_argument("--tag", default="")
a = ap.parse_args()
OPT = os.path.join(root, "petsc_options")
LES_VARIANTS = {  # name: (label, options after the method file)
    "les_gamg": ("PPE CG+GAMG", ["-options_file", f"{OPT}/solvers/ppe_gamg.opts"]),
    "les_bcgs_ilu": ("PPE BiCGStab+ILU (paper)", ["-options_file", f"{OPT}/solvers/paper_bcgs_ilu.opts"]),
    "les_dynamic": ("SGS dynamic", ["-les_sgs", "dynamic"]),
    "les_paper": ("paper schemes", ["-options_file", f"{OPT}/methods/les_paper.opts"]),
}
SPH_VARIANTS = {
    "sph_explicit": ("explicit PPE, dt 2e-5", ["-options_file", f"{OPT}/methods/sph.opts", "-sph_ppe", "explicit",
                                               "-sph_explicit_max_it", "50", "-sph_explicit_rtol", "1e-4", "-dt",
                                               "2e-5"]),
    "sph_paper": ("paper ISPH, real ratio (sph_paper.opts)", ["-options_file", f"{OPT}/methods/sph_paper.opts"]),
    "sph_paper_literal": ("paper ISPH as written (sph_paper_literal.opts)", [
        "-options_file", f"{OPT}/methods/sph_paper.opts", "-options_file", f"{OPT}/methods/sph_paper_literal.opts"]),
}
ICC = ["-options_file", f"{OPT}/solvers/ppe_bjacobi_icc.opts"]
ICC4 = ["-options_file", f"{OPT}/solvers/ppe_icc_rtol4.opts"]
CFL04 = ["-sph_cfl", "0.4", "-sph_cfl_max", "0.6", "-sph_skin", "1.5"]
SGS = ["-sph_sgs", "smagorinsky"]
SPH_CHOICES = {  # on the default spacings, after methods/sph.opts
    "sph_icc": ("PPE CG+ICC", ICC),
    "sph_cfl04": ("Courant 0.4", CFL04),
    "sph_sgs": ("SGS Smagorinsky", SGS),
    "sph_fast": ("SGS + Courant 0.4 + ICC", SGS + CFL04 + ICC),
    "sph_fastest": ("SGS + Courant 0.4, skin 1.3 + ICC at 1e-4", SGS + CFL04[:-1] + ["1.3"] + ICC4),
}
ALL = list(LES_VARIANTS) + list(SPH_VARIANTS) + list(SPH_CHOICES)
variants = [] if a.variants == "none" else ALL if a.variants == "all" else a.variants.split(",")
for v in variants:
    if v not in ALL:
        sys.exit(f"accuracy: unknown --variants entry '{v}' (known: {', '.join(ALL)})")
mpiexec, env = MPIEXEC, ENV
work = os.path.join(root, "bench", "work", "accuracy")
os.makedirs(work, exist_ok=True)
dcflow = DCFLOW
machine = machine_line()


def run(name, opts):
    out = os.path.join(work, name)
    if a.reuse and os.path.isfile(os.path.join(out, "summary.json")):
        s = json.load(open(os.path.join(out, "summary.json")))
        if s.get("exit_status") == 0:
            return s, list(csv.DictReader(open(os.path.join(out, "diagnostics.csv"))))
        if s.get("exit_status", 1) > 1:  # a run that stopped cleanly (blow-up, diverged solve) stays a failure
            failures.append(f"{name}: exit {s['exit_status']}, dcflow: error: {s.get('exit_message', '')}")
            return None, None
    if os.path.isdir(out):
        shutil.rmtree(out)
    p = subprocess.run(mpiexec + ["-n", str(a.ranks), dcflow] + opts + ["-output_dir", out, "-output_overwrite"], capture_output=True,
                       text=True, env=env)
    if p.returncode:  # a run that stopped (a diverged solve, a NaN) is a result too: listed, not plotted
        msg = [l for l in p.stderr.splitlines() if l.startswith("dcflow: error:")] or [p.stderr[-300:]]
        failures.append(f"{name}: exit {p.returncode}, {msg[0]}")
        print(f"accuracy: {name} failed: {msg[0]}", flush=True)
        return None, None
    s = json.load(open(os.path.join(out, "summary.json")))
    d = list(csv.DictReader(open(os.path.join(out, "diagnostics.csv"))))
    return s, d


rows, failures = [], []
# Lock exchange.
lock = []
LOCK = ["-options_file", f"{OPT}/scenes/lock_exchange.opts"]


def lock_run(method, setting, g, name, opts):
    s, d = run(name, LOCK + opts)
    if s is None:
        return
    lock.append((method, setting, g, s, [float(r["t"]) for r in d], [float(r["nose_x"]) for r in d]))


def les_grid(g):
    return ["-les_nx", g.split("x")[0], "-les_ny", g.split("x")[1]]


for g in a.les_lock.split(","):
    lock_run("les", "default", g, f"lock_{g}", ["-options_file", f"{OPT}/methods/les.opts"] + les_grid(g))
fin = lock[-1]  # the reference: the finest default VOF-LES run
for dx in a.sph_lock.split(","):
    lock_run("sph", "default", f"dx {dx}", f"lock_sph_{dx}", ["-options_file", f"{OPT}/methods/sph.opts", "-sph_dx", dx])
for v in variants:
    if v in LES_VARIANTS:
        for g in a.variant_les_lock.split(","):
            lock_run("les", LES_VARIANTS[v][0], g, f"lock_{v}_{g}",
                     ["-options_file", f"{OPT}/methods/les.opts"] + LES_VARIANTS[v][1] + les_grid(g))
    elif v in SPH_CHOICES:
        for dx in a.sph_lock.split(","):
            lock_run("sph", SPH_CHOICES[v][0], f"dx {dx}", f"lock_{v}_{dx}",
                     ["-options_file", f"{OPT}/methods/sph.opts"] + SPH_CHOICES[v][1] + ["-sph_dx", dx])
    elif a.explicit_lock:
        for dx in a.explicit_lock.split(","):
            lock_run("sph", SPH_VARIANTS[v][0], f"dx {dx}", f"lock_{v}_{dx}", SPH_VARIANTS[v][1] + ["-sph_dx", dx])
for method, setting, g, s, ts, xs in lock:
    size = s.get("cells") or s["particles"]
    # A VOF-LES run on the reference's own grid differs from it by its solver or scheme only: listed, not
    # plotted as an error.
    same = method == "les" and g == fin[2]
    rows.append({"case": "lock_exchange", "method": method, "setting": setting, "resolution": g, "cells": size,
                 "core_s": s["wall_s"] * a.ranks, "wall_s": s["wall_s"], "steps": s["steps"],
                 "memory_mb": s["memory_max_bytes"] / 2**20,
                 "error": nose_error(ts, xs, fin[4], fin[5]) if (method, setting, g) != fin[:3] else float("nan"),
                 "on_reference_grid": int(same),
                 "error_of": f"nose history vs les {fin[2]}", "fr": s["nose_fr"] or float("nan"),
                 "fr_error": abs((s["nose_fr"] or float("nan")) - 0.45) / 0.45})
    print(f"  lock {method} {setting} {g}: {rows[-1]['core_s']:.1f} core-s, error {rows[-1]['error']:.4f}, Fr {s['nose_fr']:.4f}",
          flush=True)
# Dam break.
ref = martin_moyce()
dams = [("les", "default", g, "", les_grid(g)) for g in a.les_dam.split(",") if g]  # --les-dam "": none
dams += [("sph", "default", f"dx {dx}", "", ["-options_file", f"{OPT}/methods/sph.opts", "-ambient_rho", "0", "-sph_dx", dx])
         for dx in a.sph_dam.split(",")]
for v in variants:
    if v in LES_VARIANTS:
        dams += [("les", LES_VARIANTS[v][0], g, v + "_", LES_VARIANTS[v][1] + les_grid(g))
                 for g in a.variant_les_dam.split(",")]
    elif v in SPH_CHOICES:
        dams += [("sph", SPH_CHOICES[v][0], f"dx {dx}", v + "_", ["-options_file", f"{OPT}/methods/sph.opts"] +
                  SPH_CHOICES[v][1] + ["-ambient_rho", "0", "-sph_dx", dx]) for dx in a.sph_dam.split(",")]
    elif a.explicit_dam:
        dams += [("sph", SPH_VARIANTS[v][0], f"dx {dx}", v + "_", SPH_VARIANTS[v][1] + ["-ambient_rho", "0", "-sph_dx", dx])
                 for dx in a.explicit_dam.split(",")]
for method, setting, g, tag, opts in dams:
    s, d = run(f"dam_{method}_{tag}{g.replace(' ', '')}",
               ["-options_file", f"{OPT}/scenes/dam_break.opts"] + opts + ["-t_end", "0.3"])
    if s is None:
        continue
    T, Z, zmax = dam_front(s, d)
    e = [abs(x) for _, x in front_distances(T, Z, zmax, ref)]
    rows.append({"case": "dam_break", "method": method, "setting": setting, "resolution": g,
                 "cells": s.get("cells") or s["particles"], "core_s": s["wall_s"] * a.ranks, "wall_s": s["wall_s"],
                 "steps": s["steps"], "memory_mb": s["memory_max_bytes"] / 2**20,
                 "error": sum(e) / len(e), "on_reference_grid": 0, "error_of": "Z vs Martin & Moyce 1952",
                 "fr": float("nan"), "fr_error": float("nan")})
    print(f"  dam {method} {setting} {g}: {rows[-1]['core_s']:.1f} core-s, error {rows[-1]['error']:.4f}", flush=True)

name = results_path("accuracy_cost", a.tag)
write_csv(name + ".csv", rows, [f"machine: {machine}; {a.ranks} ranks",
                                 f"command: bench/accuracy_cost.py {shlex.join(sys.argv[1:])}"], digits=5)
NAMES = {"les": "VOF-LES", "sph": "ISPH"}


def plotted(case, method):
    """The runs of a case and method that are points: an error, and not on the reference's own grid."""
    return [r for r in rows if r["case"] == case and r["method"] == method and r["error"] == r["error"]
            and not r["on_reference_grid"]]


def pareto(rs):
    """The Pareto front of runs rs: each one cheaper than every run that is more accurate."""
    front, best = [], 1e300
    for r in sorted(rs, key=lambda r: (r["core_s"], r["error"])):
        if r["error"] < best:
            front.append(r)
            best = r["error"]
    return front


def err_text(r):
    if r["error"] != r["error"]:
        return "reference" if r["on_reference_grid"] else "—"
    return f"{100 * r['error']:.2g} % (same grid)" if r["on_reference_grid"] else f"{100 * r['error']:.2f} %"


with open(name + ".md", "w") as f:
    f.write(f"Machine: {machine}; {a.ranks} ranks. Command: `bench/accuracy_cost.py {shlex.join(sys.argv[1:])}`.\n\n"
            "| case | method | setting | resolution | cells or particles | steps | core-s | peak memory MB | error "
            "| error of | Fr (nose) |\n|---|---|---|---|---|---|---|---|---|---|---|\n")
    for r in rows:
        f.write(f"| {r['case']} | {NAMES[r['method']]} | {r['setting']} | {r['resolution']} | {r['cells']} | "
                f"{r['steps']} | {r['core_s']:.1f} | {r['memory_mb']:.0f} | {err_text(r)} | "
                f"{r['error_of']} | {r['fr']:.4f} |\n")
    if failures:
        f.write("\nRuns that stopped (not plotted):\n\n" + "".join(f"- {m}\n" for m in failures))
    f.write("\nErrors of VOF-LES runs on the reference's own grid (to 2 figures) are their difference from it, "
            "from the solver or scheme alone; they are not plotted and not on the Pareto fronts.\n")
    f.write("\nPareto front of each method and case (no cheaper run of that method is as accurate):\n\n")
    for case in ("lock_exchange", "dam_break"):
        for method in ("les", "sph"):
            front = pareto(plotted(case, method))
            if not front:
                continue
            f.write(f"- {case.replace('_', ' ')}, {NAMES[method]}: " + "; ".join(
                f"{r['setting']} {r['resolution']} ({100 * r['error']:.2f} % in {r['core_s']:.1f} core-s)"
                for r in front) + "\n")
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
fig, axes = plt.subplots(1, 2, figsize=(13, 5.5))
MARK = ["o", "s", "^", "v", "D", "P", "X", "<", ">"]
for ax, case in zip(axes, ("lock_exchange", "dam_break")):
    for method, ls in (("les", "-"), ("sph", "--")):
        mine = plotted(case, method)
        settings = list(dict.fromkeys(r["setting"] for r in mine))
        for k, st in enumerate(settings):
            pts = sorted((r["core_s"], r["error"], r["resolution"]) for r in mine if r["setting"] == st)
            ax.loglog([p[0] for p in pts], [p[1] for p in pts], MARK[k % len(MARK)] + ":", lw=0.6, ms=6,
                      color=("C0" if method == "les" else "C3"), alpha=0.45 + 0.55 * (k == 0),
                      mfc="none" if k else None, label=f"{NAMES[method]} {st}")
            for c, e, g in pts:
                ax.annotate(g.replace("dx ", ""), (c, e), fontsize=6, xytext=(3, 3), textcoords="offset points")
        front = pareto(mine)  # over all the method's settings
        if front:
            ax.loglog([r["core_s"] for r in front], [r["error"] for r in front], ls, lw=2, color=("C0" if method == "les" else "C3"),
                      alpha=0.35, label=f"{NAMES[method]} Pareto front")
    ax.set_xlabel("core-seconds to the end time")
    ax.set_ylabel("mean relative error")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
    ax.set_title({"lock_exchange": f"lock exchange to t = 12 s (nose vs VOF-LES {fin[2]})",
                  "dam_break": "dam break to t = 0.3 s (Z vs Martin & Moyce 1952)"}[case], fontsize=10)
fig.suptitle(f"What accuracy costs: every run a point ({machine}; {a.ranks} ranks)", fontsize=9)
fig.tight_layout()
fig.savefig(name + ".png", dpi=120)
print(f"accuracy: wrote {name}.csv, .md, .png")
