#!/usr/bin/python3
"""PPE solver sweep on frozen lock-exchange states at several sizes: iterations, PC set-up and solve time per step
on 1 and 2 ranks, and how the iterations grow under refinement.

  bench/solver_sweep.py [--method les|sph] [--sizes 400x80,800x160,1600x320 | 0.02,0.01,0.005] [--ranks 1,2]
                        [--t-freeze 4] [--steps 3] [--repeat 3] [--slow 2] [--only NAME,...] [--reuse-freeze]
                        [--patience 600] [--resume | --report] [--tag NAME]

Per size (LES: cells nx x ny; ISPH: -sph_dx) a run on 2 ranks to t = --t-freeze writes the state (checkpoint.h5);
every solver then restarts from it for --steps steps with the preconditioner built every step (LES:
-les_ppe_reuse_pc 0; the ISPH assembles a new matrix every step anyway), so a step is one full set-up and solve of
nearly the same operator. The timed runs are interleaved --repeat times and each time is the fastest of them; a
solver slower than --slow s a step is run once (its iterations are exact, its time is far from the winners').
Before every timed run the script waits until the machine is quiet (benchlib.wait_quiet). A solver that ends
otherwise (refused, diverged, failed) is a row with dcflow's one line. Writes
bench/results/solver_sweep_<method>[_TAG].{csv,md,png}: time per step against size and iterations against size.
"""
import argparse, csv, json, math, os, shutil, signal, subprocess, sys
from benchlib import DCFLOW, ENV, MPIEXEC, machine as machine_line, read_log_view, results_path, wait_quiet, write_csv

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
S = f"{root}/petsc_options/solvers"
BAMG = "-ppe_pc_hypre_boomeramg_"
# (name, dcflow options, methods it is for). Names say what differs from the default, CG + BoomerAMG.
SOLVERS = [
    ("CG + BoomerAMG (default)", [], "les,sph"),
    ("BoomerAMG coarsening HMIS", [BAMG + "coarsen_type", "HMIS"], "les,sph"),
    ("BoomerAMG coarsening PMIS", [BAMG + "coarsen_type", "PMIS"], "les,sph"),
    ("BoomerAMG strong threshold 0.25", [BAMG + "strong_threshold", "0.25"], "les,sph"),
    ("BoomerAMG strong threshold 0.5", [BAMG + "strong_threshold", "0.5"], "les,sph"),
    ("BoomerAMG aggressive coarsening (agg_nl 1)", [BAMG + "agg_nl", "1"], "les,sph"),
    ("BoomerAMG relax l1scaled-SOR/Jacobi", [BAMG + "relax_type_all", "l1scaled-SOR/Jacobi"], "les,sph"),
    ("BoomerAMG relax Chebyshev", [BAMG + "relax_type_all", "Chebyshev"], "les,sph"),
    ("BoomerAMG relax symmetric-SOR/Jacobi", [BAMG + "relax_type_all", "symmetric-SOR/Jacobi"], "les,sph"),
    ("CG + GAMG", ["-ppe_pc_type", "gamg"], "les,sph"),
    ("CG + geometric MG (solvers/ppe_mg.opts)", ["-options_file", f"{S}/ppe_mg.opts"], "les"),
    ("CG + geometric MG (-ppe_pc_type mg)", ["-ppe_pc_type", "mg"], "sph"),
    ("CG + block Jacobi / ICC(0)", ["-ppe_pc_type", "bjacobi", "-ppe_sub_pc_type", "icc"], "les,sph"),
    ("BiCGStab + block Jacobi / ILU(0)", ["-ppe_ksp_type", "bcgs", "-ppe_pc_type", "bjacobi", "-ppe_sub_pc_type",
                                          "ilu"], "les,sph"),
    ("paper: BiCGStab + ILU, rtol 1e-5 (solvers/paper_bcgs_ilu.opts)", ["-options_file", f"{S}/paper_bcgs_ilu.opts"],
     "les,sph"),
    ("MUMPS LU (preonly)", ["-ppe_ksp_type", "preonly", "-ppe_pc_type", "lu", "-ppe_pc_factor_mat_solver_type",
                            "mumps"], "les,sph"),
    ("paper: explicit Jacobi iteration of eq. 7", ["-sph_ppe", "explicit", "-sph_explicit_rtol", "1e-8",
                                                    "-sph_explicit_max_it", "100000"], "sph"),
]
DEFAULT_SIZES = {"les": "400x80,800x160,1600x320", "sph": "0.02,0.01,0.005"}

ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("--method", default="les", choices=["les", "sph"])
ap.add_argument("--sizes", default="")
ap.add_argument("--ranks", default="1,2")
ap.add_argument("--t-freeze", type=float, default=4.0)
ap.add_argument("--steps", type=int, default=3)
ap.add_argument("--repeat", type=int, default=3)
ap.add_argument("--slow", type=float, default=2.0, help="s a step above which a solver is run once")
ap.add_argument("--only", default="", help="comma list of solver-name substrings to run")
ap.add_argument("--reuse-freeze", action="store_true", help="keep a frozen state from an earlier call")
ap.add_argument("--resume", action="store_true", help="continue the sweep of the journal (implies --reuse-freeze)")
ap.add_argument("--report", action="store_true", help="write the results of the journal only")
ap.add_argument("--timeout", type=float, default=1200)
ap.add_argument("--patience", type=float, default=600, help="s to wait for a quiet machine before a timed run")
ap.add_argument("--tag", default="")
a = ap.parse_args()
sizes = (a.sizes or DEFAULT_SIZES[a.method]).split(",")
ranks = [int(r) for r in a.ranks.split(",")]
solvers = [s for s in SOLVERS if a.method in s[2].split(",")
           and (not a.only or any(k.lower() in s[0].lower() for k in a.only.split(",")))]
work = os.path.join(root, "bench", "work", f"sweep_{a.method}")
machine = machine_line()
command = f"bench/solver_sweep.py {' '.join(sys.argv[1:])}"


def base_options(size):
    o = ["-options_file", f"{root}/petsc_options/scenes/lock_exchange.opts", "-options_file",
         f"{root}/petsc_options/methods/{a.method}.opts"]
    if a.method == "les":
        nx, ny = size.split("x")
        return o + ["-les_nx", nx, "-les_ny", ny]
    return o + ["-sph_dx", size]


def run(cmd, timeout):
    """(exit code, stderr) of a run in its own process group, killed whole at the timeout."""
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=ENV,
                         start_new_session=True)
    try:
        out, err = p.communicate(timeout=timeout)
        return p.returncode, err
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        p.communicate()
        return "timeout", f"no end within {timeout:.0f} s"


def freeze(size):
    d = os.path.join(work, size, "freeze")
    ckpt = os.path.join(d, "checkpoint.h5")
    if (a.reuse_freeze or a.resume) and os.path.isfile(ckpt):
        print(f"sweep: reusing {ckpt}", flush=True)
        return ckpt, json.load(open(os.path.join(d, "summary.json")))
    shutil.rmtree(d, ignore_errors=True)
    cmd = MPIEXEC + ["-n", "2", DCFLOW] + base_options(size) + ["-t_end", str(a.t_freeze), "-output_dir", d,
                                                                "-output_overwrite"]
    print("sweep: freezing:", " ".join(cmd), flush=True)
    code, err = run(cmd, 4 * 3600)
    if code != 0:
        sys.exit(f"sweep: freezing run failed (exit {code}): {err[-500:]}")
    return ckpt, json.load(open(os.path.join(d, "summary.json")))


def unknowns(summary):
    if a.method == "les":
        return int(summary["cells"])
    return int(summary["particles"]) + int(summary.get("wall_particles", 0))


def one_line(err):
    lines = [l for l in err.splitlines() if l.startswith("dcflow:")]
    return (lines[0] if lines else (err.strip().splitlines() or ["?"])[-1])[:300]


def timed(size, ckpt, n, name, extra, k):
    out = os.path.join(work, size, f"s{k}_n{n}")
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(out)
    shutil.copy(ckpt, os.path.join(out, "restart.h5"))
    log = out + "_log.csv"
    per_step = ["-les_ppe_reuse_pc", "0"] if a.method == "les" else []
    cmd = MPIEXEC + ["-n", str(n), DCFLOW] + base_options(size) + [
        "-restart", os.path.join(out, "restart.h5"), "-max_steps", str(a.steps), "-output_dir", out,
        "-output_overwrite", "-diagnostics_every", "1e-12", "-log_view", f":{log}:ascii_csv"] + per_step + extra
    if "preonly" not in extra and "-sph_ppe" not in extra:  # PREONLY reads no tolerances, explicit has no KSP
        cmd += ["-ppe_ksp_max_it", "20000"]
    busy, quiet = wait_quiet(patience=a.patience, poll=min(60, a.patience), who="sweep")
    code, err = run(cmd, a.timeout)
    r = {"method": a.method, "size": size, "solver": name, "ranks": n}
    if code != 3:
        status = "refused" if code == 1 else "diverged" if code == 2 and "diverged" in err else f"exit {code}"
        return dict(r, status=status, message=one_line(err))
    t = {e: v for (stage, e), v in read_log_view(log).items() if stage == "Step"}
    d = list(csv.DictReader(open(os.path.join(out, "diagnostics.csv"))))[-a.steps:]
    its = sum(float(x["ppe_iterations"]) for x in d) / len(d)
    # dcflow's PPESolve event holds the whole solve; PETSc logs PCSetUp (the outermost) inside it.
    total = t.get("PPESolve", 0.0) / a.steps
    setup = min(t.get("PCSetUp", 0.0) / a.steps, total)
    return dict(r, status="ok", message="", iterations=its, setup_s=setup, solve_s=total - setup, total_s=total,
                busy_cores=busy, quiet=quiet)


rows, info = {}, {}


def merge(key, r):
    """Adds run r of solver key to rows: the fastest of the runs on a quiet machine; of all of them when none was
    (marked)."""
    prev = rows.get(key)
    r["runs"] = (prev["runs"] + 1) if prev else 1
    if prev and r["status"] == "ok" and (prev["quiet"], -prev["total_s"]) > (r["quiet"], -r["total_s"]):
        r = dict(prev, runs=r["runs"])
    rows[key] = r


# Every run goes into a journal as it ends: --resume continues an interrupted sweep, --report writes the results
# of the journal without running anything.
journal = os.path.join(work, "journal.jsonl")
done = set()
if (a.resume or a.report) and os.path.isfile(journal):
    for line in open(journal):
        j = json.loads(line)
        if j["row"]["size"] in sizes and any(s[0] == j["row"]["solver"] for s in solvers):
            merge((j["row"]["size"], j["row"]["ranks"], j["row"]["solver"]), j["row"])
            info[j["row"]["size"]] = j["row"]["unknowns"]
            done.add((j["row"]["size"], j["row"]["ranks"], j["row"]["solver"], j["rep"]))
elif os.path.isfile(journal):
    os.remove(journal)
for size in [] if a.report else sizes:
    ckpt, summ = freeze(size)
    info[size] = unknowns(summ)
    for rep in range(a.repeat):
        for n in ranks:
            for k, (name, extra, _) in enumerate(solvers):
                key = (size, n, name)
                prev = rows.get(key)
                if (size, n, name, rep) in done or (prev and (prev["status"] != "ok" or prev["total_s"] > a.slow)):
                    continue
                r = timed(size, ckpt, n, name, extra, k)
                r["unknowns"] = info[size]
                with open(journal, "a") as f:
                    f.write(json.dumps({"rep": rep, "row": r}) + "\n")
                merge(key, dict(r))
                msg = (f"{r['iterations']:.1f} its, set-up {r['setup_s']:.4f} s, solve {r['solve_s']:.4f} s"
                       if r["status"] == "ok" else f"{r['status']}: {r['message']}")
                print(f"  {size} n{n} rep {rep}: {name}: {msg}", flush=True)
sizes = [s for s in sizes if s in info]

# --- output ---------------------------------------------------------------------------------------------------
cols = ["method", "size", "unknowns", "solver", "ranks", "status", "iterations", "setup_s", "solve_s", "total_s",
        "runs", "busy_cores", "quiet", "message"]
table = [{c: r.get(c, "") for c in cols} for r in rows.values()]
name = results_path(f"solver_sweep_{a.method}", a.tag)
header = [f"machine: {machine}", f"command: {command}",
          f"lock exchange frozen at t = {a.t_freeze} s on 2 ranks, then {a.steps} steps per solver from it; per-step "
          f"means; times the fastest of up to {a.repeat} interleaved runs (runs column)"]
write_csv(name + ".csv", table, header)

ok = [r for r in rows.values() if r["status"] == "ok"]
unit = "cells" if a.method == "les" else "particles (fluid + wall)"
label = {s: (f"{s} ({info[s]} cells)" if a.method == "les" else f"dx {s} m ({info[s]} particles)") for s in sizes}
with open(name + ".md", "w") as f:
    title = "VOF-LES" if a.method == "les" else "ISPH"
    f.write(f"# {title} PPE solver sweep: the lock exchange at {len(sizes)} sizes\n\n")
    f.write("\n".join(f"- {h}" for h in header) + "\n")
    f.write("- rtol 1e-8 on the true residual (CG; BiCGStab its default norm) except the paper's BiCGStab + ILU "
            "(its file's rtol 1e-5); the preconditioner built every step; PC set-up = PETSc's PCSetUp, solve = the "
            "rest of dcflow's PPESolve event, total = PPESolve, per step (slowest rank)\n")
    f.write("- the BoomerAMG rows change one setting of the default: " +
            ("the VOF-LES's default smoother is Chebyshev and its strong threshold hypre's 0.25, so those two rows "
             "repeat the default" if a.method == "les" else
             "the ISPH's default smoother is hypre's symmetric-SOR/Jacobi and its strong threshold 0.25, so those "
             "two rows repeat the default") + "\n")
    if any(not r["quiet"] for r in ok):
        f.write("- rows marked * ran after the wait for a quiet machine timed out (other work kept busy_cores "
                "busy; see the csv)\n")
    for size in sizes:
        f.write(f"\n## {label[size]}\n\n| solver | ranks | iterations | PC set-up [s] | solve [s] | total per step [s] |"
                "\n|---|---|---|---|---|---|\n")
        for n in ranks:
            here = [r for r in rows.values() if r["size"] == size and r["ranks"] == n]
            good = [r for r in here if r["status"] == "ok"]
            best = min(good, key=lambda r: r["total_s"]) if good else None
            for r in here:
                if r["status"] != "ok":
                    f.write(f"| {r['solver']} | {n} | {r['status']}: {r['message'].replace('|', '/')} | | | |\n")
                    continue
                b = "**" if r is best else ""
                star = "" if r["quiet"] else "*"
                f.write(f"| {b}{r['solver']}{b} | {n} | {r['iterations']:.1f} | {r['setup_s']:.4f} | "
                        f"{r['solve_s']:.4f} | {b}{r['total_s']:.4f}{b}{star} |\n")
    f.write(f"\n## Growth under refinement ({label[sizes[0]]} to {label[sizes[-1]]})\n\n"
            "Iteration growth = iterations at the finest size over those at the coarsest (1 = flat, optimal); the "
            "time exponent p of total ~ N^p over the same range (1 = linear in the unknowns, optimal).\n\n"
            "| solver | ranks | " + " | ".join(f"its {s}" for s in sizes) + " | iteration growth | time exponent |\n"
            "|---|---|" + "---|" * len(sizes) + "---|---|\n")
    for sname, _, _ in solvers:
        for n in ranks:
            rr = [rows.get((s, n, sname)) for s in sizes]
            if not any(r and r["status"] == "ok" for r in rr):
                continue
            its = [f"{r['iterations']:.1f}" if r and r["status"] == "ok" else (r["status"] if r else "") for r in rr]
            lo, hi = rr[0], rr[-1]
            both = lo and hi and lo["status"] == "ok" and hi["status"] == "ok"
            growth = f"{hi['iterations'] / lo['iterations']:.2f}" if both and lo["iterations"] > 0 else ""
            expo = (f"{math.log(hi['total_s'] / lo['total_s']) / math.log(hi['unknowns'] / lo['unknowns']):.2f}"
                    if both and lo["total_s"] > 0 and hi["unknowns"] != lo["unknowns"] else "")
            f.write(f"| {sname} | {n} | " + " | ".join(its) + f" | {growth} | {expo} |\n")
    f.write("\n")
    for size in sizes:
        for n in ranks:
            good = [r for r in ok if r["size"] == size and r["ranks"] == n]
            if good:
                b = min(good, key=lambda r: r["total_s"])
                f.write(f"- fastest at {label[size]} on {n} rank(s): **{b['solver']}**, {b['total_s']:.4f} s a step "
                        f"({b['iterations']:.1f} its)\n")
    f.write(f"\n![time per step and iterations against size]({os.path.basename(name)}.png)\n")

import matplotlib  # noqa: E402
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
fig, ax = plt.subplots(1, 2, figsize=(14, 6))
cmap = plt.get_cmap("tab20")
for k, (sname, _, _) in enumerate(solvers):
    for n, style in zip(ranks, ["-o", "--s"]):
        pts = [(rows[(s, n, sname)]["unknowns"], rows[(s, n, sname)]) for s in sizes
               if (s, n, sname) in rows and rows[(s, n, sname)]["status"] == "ok"]
        if not pts:
            continue
        xs = [p[0] for p in pts]
        lab = f"{sname}" if n == ranks[0] else None
        ax[0].plot(xs, [p[1]["total_s"] for p in pts], style, color=cmap(k % 20), label=lab, ms=4)
        ax[1].plot(xs, [p[1]["iterations"] for p in pts], style, color=cmap(k % 20), ms=4)
for x in ax:
    x.set_xscale("log")
    x.set_yscale("log")
    x.set_xlabel(unit)
    x.grid(True, which="both", alpha=0.3)
ax[0].set_ylabel("PPE time per step (set-up + solve) [s]")
ax[1].set_ylabel("iterations per step")
ax[0].set_title(f"{'VOF-LES' if a.method == 'les' else 'ISPH'} lock exchange; solid 1 rank, dashed 2 ranks")
ax[1].set_title("iterations (flat = optimal)")
fig.legend(loc="lower center", ncol=3, fontsize=7)
fig.text(0.01, 0.005, f"{machine}; {command}", fontsize=6)
fig.tight_layout(rect=(0, 0.17, 1, 1))
fig.savefig(name + ".png", dpi=110)
print(f"sweep: wrote {name}.csv, .md and .png")
