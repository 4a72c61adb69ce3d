#!/usr/bin/python3
"""Geometric multigrid for the VOF-LES PPE (-ppe_pc_type mg, src/les/ppe_multigrid.cpp) against CG + BoomerAMG.

  bench/ppe_mg.py [--scene lock_exchange|dam_break] [--grids 400x40,1500x300] [--ranks 1] [--steps 10]
                  [--recipes default,mg_lu,mg_hypre,mg_opts] [--repeat 3] [--tag NAME]

The scene from rest (methods/les.opts) for --steps steps per solver recipe (0: to the scene's t_end), with the
preconditioner reuse on (-les_ppe_reuse_pc, the default), -log_view: CG iterations per step (diagnostics.csv, steps
1..N), preconditioner builds (summary.json ppe_pc_builds), PCSetUp time (all stages: the set-up's build and the
rebuilds), and PPESolve time in the Step stage (its KSPSolve, rebuilds included). A recipe whose run fails
(diverged) is a row with dcflow's line. The runs are interleaved --repeat times and each time is the fastest of
them, waiting for a quiet machine before each (benchlib.wait_quiet). Writes bench/results/ppe_mg[_TAG].{csv,md}.
"""
import argparse, csv, json, os, shutil, subprocess, sys
from benchlib import DCFLOW, ENV, MPIEXEC, machine, read_log_view, results_path, wait_quiet, write_csv

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
RECIPES = {
    "default": ("cg + boomeramg (default)", []),
    "mg_lu": ("cg + mg, coarse lu", ["-ppe_pc_type", "mg"]),
    "mg_hypre": ("cg + mg, coarse boomeramg", ["-ppe_pc_type", "mg", "-ppe_mg_coarse_ksp_type", "preonly",
                                               "-ppe_mg_coarse_pc_type", "hypre"]),
    "mg_opts": ("solvers/ppe_mg.opts", ["-options_file", f"{ROOT}/petsc_options/solvers/ppe_mg.opts"]),
}

ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("--scene", default="lock_exchange")
ap.add_argument("--grids", default="400x40,1500x300")
ap.add_argument("--ranks", default="1")
ap.add_argument("--steps", type=int, default=10)
ap.add_argument("--recipes", default=",".join(RECIPES))
ap.add_argument("--repeat", type=int, default=3)
ap.add_argument("--patience", type=float, default=600, help="s to wait for a quiet machine before a run")
ap.add_argument("--tag", default="")
a = ap.parse_args()
work = os.path.join(ROOT, "bench", "work", "ppe_mg" + (f"_{a.tag}" if a.tag else ""))
recipes = {k: RECIPES[k] for k in a.recipes.split(",")}
best = {}
for rep in range(a.repeat):
    for grid in a.grids.split(","):
        nx, ny = grid.split("x")
        for ranks in (int(r) for r in a.ranks.split(",")):
            for key, (name, opts) in recipes.items():
                prev = best.get((grid, ranks, name))
                if prev and prev["status"] != "ok":
                    continue
                out = os.path.join(work, f"{grid}_n{ranks}_{key}")
                shutil.rmtree(out, ignore_errors=True)
                log = out + ".log.csv"
                cmd = MPIEXEC + ["-n", str(ranks), DCFLOW, "-options_file",
                                 f"{ROOT}/petsc_options/scenes/{a.scene}.opts", "-options_file",
                                 f"{ROOT}/petsc_options/methods/les.opts", "-les_nx", nx, "-les_ny", ny, "-output_dir", out,
                                 "-output_overwrite", "-log_view", f":{log}:ascii_csv"] + (
                    ["-max_steps", str(a.steps)] if a.steps else []) + opts
                busy, quiet = wait_quiet(patience=a.patience, poll=min(60, a.patience), who="bench")
                print("bench:", " ".join(cmd), flush=True)
                p = subprocess.run(cmd, capture_output=True, text=True, env=ENV)
                r = dict(grid=grid, ranks=ranks, recipe=name, status="ok", message="", quiet=quiet)
                if p.returncode not in (0, 3):
                    lines = [l for l in p.stderr.splitlines() if l.startswith("dcflow:")]
                    r.update(status=f"exit {p.returncode}", message=(lines or [p.stderr.strip()[-300:]])[0])
                    best[(grid, ranks, name)] = r
                    print(r, flush=True)
                    continue
                t = read_log_view(log)
                s = json.load(open(os.path.join(out, "summary.json")))
                its = [int(x["ppe_iterations"]) for x in csv.DictReader(open(os.path.join(out, "diagnostics.csv")))][1:]
                pcsetup = sum(v for (stage, ev), v in t.items() if ev == "PCSetUp" and stage in ("Setup", "Step"))
                r.update(steps=len(its), its_mean=sum(its) / len(its), its_max=max(its),
                         pc_builds=s.get("ppe_pc_builds", -1), pcsetup_s=pcsetup,
                         ppesolve_per_step_s=t.get(("Step", "PPESolve"), float("nan")) / len(its),
                         step_s=t[("Step", "summary")] / len(its))
                print(r, flush=True)
                if prev and (prev["quiet"], -prev["ppesolve_per_step_s"]) > (quiet, -r["ppesolve_per_step_s"]):
                    r = prev  # the fastest quiet run
                elif prev and quiet == prev["quiet"]:
                    for c in ("pcsetup_s", "ppesolve_per_step_s", "step_s"):
                        r[c] = min(r[c], prev[c])
                best[(grid, ranks, name)] = r
rows = list(best.values())
cols = ["grid", "ranks", "recipe", "status", "steps", "its_mean", "its_max", "pc_builds", "pcsetup_s",
        "ppesolve_per_step_s", "step_s", "quiet", "message"]
rows = [{c: r.get(c, "") for c in cols} for r in rows]
commit = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
header = [f"machine: {machine()}", f"commit: {commit}", f"command: bench/ppe_mg.py {' '.join(sys.argv[1:])}"]
write_csv(results_path("ppe_mg", a.tag) + ".csv", rows, header)
length = f"{a.steps} steps" if a.steps else "to the scene's t_end"
with open(results_path("ppe_mg", a.tag) + ".md", "w") as f:
    f.write(f"# LES PPE: geometric multigrid against CG + BoomerAMG ({a.scene})\n\n")
    f.write("\n".join(f"- {h}" for h in header) + "\n")
    f.write(f"- {a.scene} from rest, {length}, CG to 1e-8 on the true residual, preconditioner reuse on "
            "(-les_ppe_reuse_pc); PCSetUp over the set-up and step stages, PPESolve and the whole step over the steps "
            f"(-log_view, slowest rank), each the fastest of {a.repeat} interleaved runs"
            + ("" if all(r["quiet"] in (True, "") for r in rows) else " (quiet False: no quiet machine for any run)")
            + "\n\n")
    f.write("| grid | ranks | recipe | steps | CG its/step (mean, max) | PC builds | PCSetUp [s] | PPESolve [s/step] | "
            "step [s] |\n|---|---|---|---|---|---|---|---|---|\n")
    for r in rows:
        if r["status"] != "ok":
            f.write(f"| {r['grid']} | {r['ranks']} | {r['recipe']} | {r['status']}: {r['message']} | | | | | |\n")
            continue
        f.write(f"| {r['grid']} | {r['ranks']} | {r['recipe']} | {r['steps']} | {r['its_mean']:.1f}, {r['its_max']} | "
                f"{r['pc_builds']} | {r['pcsetup_s']:.3f} | {r['ppesolve_per_step_s']:.4f} | {r['step_s']:.4f} |\n")
print("bench: wrote", results_path("ppe_mg", a.tag) + ".md")
