#!/usr/bin/python3
"""VOF-LES cost per step: time per step and per cell-step, the split between its parts from -log_view, PPE
iterations per step and memory per cell, for each grid and rank count; strong-scaling speed-up.

  bench/les_bench.py [--grids 1500x300,750x150] [--ranks 1,2] [--steps 40] [--repeat 1] [--ceiling]
                     [--tag NAME] [-- extra dcflow options]

A grid NXxNYxNZ is a 3D one (with a 3D scene: --scene lock_exchange_3d). Runs the lock exchange
(petsc_options/scenes/lock_exchange.opts, methods/les.opts) from rest for --steps steps
after --warmup steps ... (the first steps include the solver set-up); writes bench/results/les_bench[_TAG].csv and
.md with the machine line. The rank list is free, so the same script runs on a cluster (set MPIEXEC).

--repeat R runs every rank count R times, interleaved (1, 2, 1, 2, ...), and reports the fastest run of each
(its -log_view split too), with the median and the slowest beside it: on a shared VM the neighbours only ever
add time, and the same step times have come out 290-425 ms on one rank within ten minutes. The speed-up is
given from the fastest runs and from the medians. --ceiling adds to each repetition two 1-rank runs at once,
each pinned to its own CPU: what the two cores deliver together, the ceiling of any 2-rank speed-up on this
machine (benchlib.pinned_pair).
"""
import argparse, os
from benchlib import (DCFLOW, MPIEXEC, add_median_speedups, add_speedups, ceiling_repetition, ceiling_text,
                      core_probe, event_fractions, fastest_of, machine, parse, repeat_table, results_path, run_timed,
                      write_csv)

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("--grids", default="1500x300")
ap.add_argument("--ranks", default="1,2")
ap.add_argument("--steps", type=int, default=40)
ap.add_argument("--repeat", type=int, default=1)
ap.add_argument("--ceiling", action="store_true")
ap.add_argument("--tag", default="")
ap.add_argument("--scene", default="lock_exchange")
ap.add_argument("--method", default="les")
a, extra, argv = parse(ap)
mpiexec, dcflow = MPIEXEC, DCFLOW
work = os.path.join(root, "bench", "work")
os.makedirs(work, exist_ok=True)


PARTS = ["PPESolve", "PPEAssemble", "VOFAdvect", "MomConvect", "Viscosity", "MomSolve", "SGSModel", "Gravity",
         "SurfaceTension", "Curvature", "Diffusion", "Outflow"]


def command(n, out, log):
    """The dcflow command line (without its launcher) of grid n = (nx, ny[, nz]) into folder out, log its -log_view
    csv."""
    cells = [opt for o, c in zip(("-les_nx", "-les_ny", "-les_nz"), n) for opt in (o, str(c))]
    return [dcflow, "-options_file", f"{root}/petsc_options/scenes/{a.scene}.opts", "-options_file",
            f"{root}/petsc_options/methods/{a.method}.opts"] + cells + ["-max_steps",
            str(a.steps), "-output_dir", out, "-output_overwrite", "-log_view", f":{log}:ascii_csv"] + extra


def run_one(grid, dims, n, rep):
    """One run of grid on n ranks: its row (time per step, split, PPE iterations, memory) and summary.json."""
    out = os.path.join(work, f"les_{grid}_n{n}{a.tag}")
    log = out + "_log.csv"
    t, s, d = run_timed(mpiexec + ["-n", str(n)] + command(dims, out, log), out, log)
    cells = 1
    for c in dims:
        cells *= c
    its = [float(x["ppe_iterations"]) for x in d[1:]]
    step = t[("Step", "summary")] / a.steps
    row = {"grid": grid, "cells": cells, "ranks": n, "steps": a.steps, "s_per_step": step,
           "us_per_cell_step": 1e6 * step / cells, "core_us_per_cell_step": 1e6 * step * n / cells,
           "ppe_its_mean": sum(its) / len(its), "ppe_its_max": max(its),
           "setup_s": t[("Setup", "summary")], "mem_bytes_per_cell": s.get("memory_max_bytes", 0) / cells}
    row.update(event_fractions(t, PARTS + ["PCSetUp", "KSPSolve"]))
    print(f"  {grid} on {n} (run {rep + 1} of {a.repeat}): {step * 1e3:.2f} ms/step, "
          f"{row['us_per_cell_step']:.3f} us/cell-step, PPE {row['ppe_its_mean']:.1f} its, "
          f"{row['mem_bytes_per_cell']:.0f} B/cell", flush=True)
    return row, s


probe_before = core_probe()
print("bench:", probe_before, flush=True)
rows, pairs = [], {}  # pairs: grid -> per repetition (1-rank alone, pinned a, pinned b) s/step
for grid in a.grids.split(","):
    dims = [int(v) for v in grid.split("x")]
    runs = {}
    for rep in range(a.repeat):
        for n in (int(r) for r in a.ranks.split(",")):
            row, s = run_one(grid, dims, n, rep)
            runs.setdefault(n, []).append(row)
        if a.ceiling and 1 in runs:
            ceiling_repetition(pairs, grid, runs[1][-1]["s_per_step"], a.steps, lambda o, g: command(dims, o, g),
                               os.path.join(work, f"les_{grid}{a.tag}"))
    rows += [fastest_of(rs) for rs in runs.values()]
version = s.get("petsc_version", "?").strip()

add_speedups(rows, lambda r: r["grid"])
add_median_speedups(rows, lambda r: r["grid"])

probe_after = core_probe()
print("bench:", probe_after, flush=True)
name = results_path("les_bench", a.tag)
write_csv(name + ".csv", rows, [f"machine: {machine()}; PETSc {version}",
                                 f"command: bench/les_bench.py {' '.join(argv)}"])
with open(name + ".md", "w") as f:
    f.write(f"Machine: {machine()}; {version}\n\n")
    f.write(f"Before the runs: {probe_before}; after: {probe_after}\n\n")
    f.write("| grid | ranks | ms/step | µs/cell-step | core-µs/cell-step | speed-up | PPE its | PPE solve | PPE PC set-up "
            "| VOF | convection | viscous | SGS | B/cell |\n|" + "---|" * 14 + "\n")
    for r in rows:
        f.write(f"| {r['grid']} | {r['ranks']} | {1e3 * r['s_per_step']:.2f} | {r['us_per_cell_step']:.3f} | "
                f"{r['core_us_per_cell_step']:.3f} | {r['speedup']:.2f} | {r['ppe_its_mean']:.1f} | "
                f"{100 * r['frac_KSPSolve']:.0f} % | {100 * r['frac_PCSetUp']:.0f} % | {100 * r['frac_VOFAdvect']:.0f} % | "
                f"{100 * r['frac_MomConvect']:.0f} % | {100 * (r['frac_Viscosity'] + r['frac_MomSolve']):.0f} % | "
                f"{100 * r['frac_SGSModel']:.0f} % | {r['mem_bytes_per_cell']:.0f} |\n")
    if a.repeat > 1:
        f.write(repeat_table(rows, "grid", lambda r: r["grid"], a.repeat))
    for grid, p in pairs.items():
        two = [r for r in rows if r["grid"] == grid and r["ranks"] == 2]
        f.write(f"\n{grid}:" + ceiling_text(p, two[0]["speedup"] if two else float("nan")))
print(f"bench: wrote {name}.csv and {name}.md")
