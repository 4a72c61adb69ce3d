#!/usr/bin/python3
"""PPE solver sweep on a frozen lock-exchange state: -ppe_ksp_type x -ppe_pc_type (and BoomerAMG variants),
iterations, set-up and solve time, on 1 and 2 ranks; the best choice named.

  bench/solver_sweep.py [--method les|sph] [--grid 750x150] [--dx 0.005] [--ranks 1,2] [--t-freeze 4]
                        [--steps 3] [--tag NAME]

A run to t = --t-freeze writes the state (checkpoint.h5); every solver then restarts from it for --steps steps
with the preconditioner rebuilt each step (LES: -les_ppe_reuse_pc 0; the ISPH assembles a new matrix every
step anyway), so each step is one full set-up and solve of nearly the same operator. For the ISPH the paper's
explicit (Jacobi) iteration to the same tolerance is a row too. Writes bench/results/solver_sweep[_TAG].{csv,md}
(TAG defaults to "sph" for --method sph).
"""
import argparse, csv, os, shutil, subprocess, sys
from benchlib import DCFLOW, ENV, MPIEXEC, machine as machine_line, read_log_view, results_path, write_csv

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("--method", default="les", choices=["les", "sph"])
ap.add_argument("--grid", default="750x150")
ap.add_argument("--dx", default="0.005")
ap.add_argument("--ranks", default="1,2")
ap.add_argument("--t-freeze", type=float, default=4.0)
ap.add_argument("--steps", type=int, default=3)
ap.add_argument("--tag", default="")
a = ap.parse_args()
mpiexec, env = MPIEXEC, ENV
size = a.grid if a.method == "les" else f"dx {a.dx} m"
work = os.path.join(root, "bench", "work", f"sweep_{a.method}_{size.replace(' ', '')}")
dcflow = DCFLOW
base = ["-options_file", f"{root}/petsc_options/scenes/lock_exchange.opts", "-options_file",
        f"{root}/petsc_options/methods/{a.method}.opts"]
if a.method == "les":
    base += ["-les_nx", a.grid.split("x")[0], "-les_ny", a.grid.split("x")[1]]
    per_step = ["-les_ppe_reuse_pc", "0"]
else:
    base += ["-sph_dx", a.dx]
    per_step = []
tag = a.tag or ("sph" if a.method == "sph" else "")
machine = machine_line()

freeze = os.path.join(work, "freeze")
if os.path.isdir(work):
    shutil.rmtree(work)
p = subprocess.run(mpiexec + ["-n", "2", dcflow] + base + ["-t_end", str(a.t_freeze), "-output_dir", freeze, "-output_overwrite"],
                   capture_output=True, text=True, env=env)
if p.returncode:
    sys.exit("sweep: freezing run failed: " + p.stderr[-500:])
ckpt = os.path.join(freeze, "checkpoint.h5")

SOLVERS = [
    ("cg", "hypre", []), ("cg", "hypre", ["-ppe_pc_hypre_boomeramg_coarsen_type", "HMIS",
                                          "-ppe_pc_hypre_boomeramg_interp_type", "ext+i"]),
    ("cg", "hypre", ["-ppe_pc_hypre_boomeramg_strong_threshold", "0.5"]),
    ("cg", "gamg", []), ("cg", "bjacobi", ["-ppe_sub_pc_type", "icc"]), ("cg", "jacobi", []),
    ("gmres", "hypre", []), ("gmres", "gamg", []), ("gmres", "bjacobi", ["-ppe_sub_pc_type", "ilu"]),
    ("bcgs", "hypre", []), ("bcgs", "gamg", []), ("bcgs", "bjacobi", ["-ppe_sub_pc_type", "ilu"]),
]
if a.method == "sph":  # the paper's iteration to the KSPs' tolerance: the relative residual of eq. 7 at 1e-8
    SOLVERS.append(("explicit", "jacobi", ["-sph_explicit_rtol", "1e-8", "-sph_explicit_max_it", "100000"]))
rows = []
for n in (int(r) for r in a.ranks.split(",")):
    for ksp, pc, extra in SOLVERS:
        out = os.path.join(work, f"{ksp}_{pc}_{len(rows)}_n{n}")
        os.makedirs(out, exist_ok=True)
        shutil.copy(ckpt, os.path.join(out, "restart.h5"))
        log = out + "_log.csv"
        solver = (["-sph_ppe", "explicit"] if ksp == "explicit" else
                  ["-ppe_ksp_type", ksp, "-ppe_pc_type", pc, "-ppe_ksp_max_it", "20000"])
        cmd = mpiexec + ["-n", str(n), dcflow] + base + [
            "-restart", os.path.join(out, "restart.h5"), "-max_steps", str(a.steps), "-output_dir", out, "-output_overwrite",
            "-diagnostics_every", "1e-12", "-log_view", f":{log}:ascii_csv"] + per_step + solver + extra
        p = subprocess.run(cmd, capture_output=True, text=True, env=env)
        name = f"{ksp} + {pc}" + (" (" + " ".join(x for x in extra if not x.startswith("-")) + ")" if extra else "")
        if ksp == "explicit":
            name = "explicit (the paper's Jacobi iteration of eq. 7)"
        if p.returncode not in (0, 3):
            rows.append({"solver": name, "ranks": n, "iterations": "failed", "setup_s": "", "solve_s": "",
                         "total_s": ""})
            print(f"  {name} on {n}: failed ({p.stderr.strip().splitlines()[-1] if p.stderr.strip() else p.returncode})")
            continue
        t = {e: v for (stage, e), v in read_log_view(log).items() if stage == "Step"}
        d = list(csv.DictReader(open(os.path.join(out, "diagnostics.csv"))))[-a.steps:]
        its = sum(float(x["ppe_iterations"]) for x in d) / len(d)
        # dcflow's PPESolve event holds the whole solve; PETSc logs PCSetUp before its KSPSolve event begins.
        setup, solve = t.get("PCSetUp", 0.0) / a.steps, (t.get("PPESolve", 0.0) - t.get("PCSetUp", 0.0)) / a.steps
        rows.append({"solver": name, "ranks": n, "iterations": f"{its:.1f}", "setup_s": f"{setup:.4f}",
                     "solve_s": f"{solve:.4f}", "total_s": f"{setup + solve:.4f}"})
        print(f"  {name} on {n}: {its:.1f} its, set-up {setup:.3f} s, solve {solve:.3f} s", flush=True)

name = results_path("solver_sweep", tag)
write_csv(name + ".csv", rows, [f"machine: {machine}", f"command: bench/solver_sweep.py {' '.join(sys.argv[1:])}"])
ok = [r for r in rows if r["iterations"] != "failed"]
with open(name + ".md", "w") as f:
    f.write(f"Machine: {machine}. Frozen lock exchange ({a.method}) at t = {a.t_freeze} s, {size}, rtol 1e-8 on the "
            f"true residual (CG; GMRES and BiCGStab their default norms), preconditioner built every step; per step.\n\n")
    f.write("| solver | ranks | PPE iterations | PC set-up [s] | solve [s] | total [s] |\n|---|---|---|---|---|---|\n")
    for r in rows:
        f.write(f"| {r['solver']} | {r['ranks']} | {r['iterations']} | {r['setup_s']} | {r['solve_s']} | {r['total_s']} |\n")
    for n in sorted({r["ranks"] for r in ok}):
        best = min((r for r in ok if r["ranks"] == n), key=lambda r: float(r["total_s"]))
        f.write(f"\nBest on {n} rank(s): **{best['solver']}**, {best['total_s']} s per solve ({best['iterations']} its).\n")
print(f"sweep: wrote {name}.csv and {name}.md")
