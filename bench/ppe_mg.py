#!/usr/bin/python3
"""Geometric multigrid for the VOF-LES PPE (-ppe_pc_type mg, src/les/ppe_multigrid.cpp) against CG + BoomerAMG.

  bench/ppe_mg.py [--grids 400x40,1500x300] [--ranks 1] [--steps 10] [--repeat 3] [--tag NAME]

The lock exchange from rest for --steps steps per solver recipe (-les_ppe_reuse_pc on, the default), -log_view:
CG iterations per step (diagnostics.csv, steps 1..N), preconditioner builds (summary.json ppe_pc_builds),
PCSetUp time (all stages: the set-up's build and the rebuilds), and PPESolve time in the Step stage (its
KSPSolve, rebuilds included). The runs are interleaved --repeat times and each time is the fastest of them (on
this shared VM a neighbour's load moved one recipe's time by 50 % between two sets). Writes bench/results/ppe_mg[_TAG].{csv,md}.
"""
import argparse, csv, json, os, shutil, subprocess, sys
from benchlib import DCFLOW, ENV, MPIEXEC, machine, read_log_view, results_path, write_csv

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
RECIPES = {
    "cg + boomeramg (default)": [],
    "cg + mg, coarse lu": ["-ppe_pc_type", "mg"],
    "cg + mg, coarse boomeramg": ["-ppe_pc_type", "mg", "-ppe_mg_coarse_ksp_type", "preonly",
                                  "-ppe_mg_coarse_pc_type", "hypre"],
    "solvers/ppe_mg.opts": ["-options_file", f"{ROOT}/petsc_options/solvers/ppe_mg.opts"],
}

ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("--grids", default="400x40,1500x300")
ap.add_argument("--ranks", default="1")
ap.add_argument("--steps", type=int, default=10)
ap.add_argument("--repeat", type=int, default=3)
ap.add_argument("--tag", default="")
a = ap.parse_args()
work = os.path.join(ROOT, "bench", "work", "ppe_mg")
best = {}
for rep in range(a.repeat):
    for grid in a.grids.split(","):
        nx, ny = grid.split("x")
        for ranks in (int(r) for r in a.ranks.split(",")):
            for name, opts in RECIPES.items():
                out = os.path.join(work, f"{grid}_n{ranks}_{list(RECIPES).index(name)}")
                shutil.rmtree(out, ignore_errors=True)
                log = out + ".log.csv"
                cmd = MPIEXEC + ["-n", str(ranks), DCFLOW, "-options_file",
                                 f"{ROOT}/petsc_options/scenes/lock_exchange.opts", "-options_file",
                                 f"{ROOT}/petsc_options/methods/les.opts", "-les_nx", nx, "-les_ny", ny, "-max_steps",
                                 str(a.steps), "-output_dir", out, "-output_overwrite", "-log_view", f":{log}:ascii_csv"] + opts
                print("bench:", " ".join(cmd), flush=True)
                p = subprocess.run(cmd, capture_output=True, text=True, env=ENV)
                if p.returncode not in (0, 3):
                    print(p.stdout[-2000:], p.stderr[-2000:])
                    sys.exit(f"bench: run failed with exit {p.returncode}")
                t = read_log_view(log)
                s = json.load(open(os.path.join(out, "summary.json")))
                its = [int(r["ppe_iterations"]) for r in csv.DictReader(open(os.path.join(out, "diagnostics.csv")))][1:]
                pcsetup = sum(v for (stage, ev), v in t.items() if ev == "PCSetUp" and stage in ("Setup", "Step"))
                solve = t.get(("Step", "PPESolve"), float("nan")) / len(its)
                r = dict(grid=grid, ranks=ranks, recipe=name, its_mean=sum(its) / len(its), its_max=max(its),
                         pc_builds=s.get("ppe_pc_builds", -1), pcsetup_s=pcsetup, ppesolve_per_step_s=solve)
                print(r, flush=True)
                key = (grid, ranks, name)
                if key in best:
                    r["pcsetup_s"] = min(r["pcsetup_s"], best[key]["pcsetup_s"])
                    r["ppesolve_per_step_s"] = min(r["ppesolve_per_step_s"], best[key]["ppesolve_per_step_s"])
                best[key] = r
rows = list(best.values())
commit = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
header = [f"machine: {machine()}", f"commit: {commit}", f"command: bench/ppe_mg.py {' '.join(sys.argv[1:])}"]
write_csv(results_path("ppe_mg", a.tag) + ".csv", rows, header)
with open(results_path("ppe_mg", a.tag) + ".md", "w") as f:
    f.write("# LES PPE: geometric multigrid against CG + BoomerAMG\n\n")
    f.write("\n".join(f"- {h}" for h in header) + "\n")
    f.write(f"- lock exchange from rest, {a.steps} steps, CG to 1e-8 on the true residual, preconditioner reuse on "
            "(-les_ppe_reuse_pc); PCSetUp over the set-up and step stages, PPESolve over the steps (-log_view, slowest "
            f"rank), each the fastest of {a.repeat} interleaved runs\n\n")
    f.write("| grid | ranks | recipe | CG its/step (mean, max) | PC builds | PCSetUp [s] | PPESolve [s/step] |\n")
    f.write("|---|---|---|---|---|---|---|\n")
    for r in rows:
        f.write(f"| {r['grid']} | {r['ranks']} | {r['recipe']} | {r['its_mean']:.1f}, {r['its_max']} | "
                f"{r['pc_builds']} | {r['pcsetup_s']:.3f} | {r['ppesolve_per_step_s']:.3f} |\n")
print("bench: wrote", results_path("ppe_mg", a.tag) + ".md")
