#!/usr/bin/python3
"""ISPH cost per step: particle-steps per second (per core), the split between neighbours, halo, migration,
continuity, PPE assembly, PPE solve and pressure gradient from -log_view, PPE iterations per step and memory per
particle, for each particle spacing, rank count and PPE; strong-scaling speed-up.

  bench/sph_bench.py [--scene lock_exchange] [--dx 0.0075,0.003] [--ranks 1,2] [--steps 40]
                     [--ppe assembled,explicit] [--repeat 1] [--ceiling] [--tag NAME] [-- extra dcflow options]

Runs the scene (petsc_options/scenes/SCENE.opts with methods/sph.opts) from rest for --steps steps (step 1, with
the solver set-up, is in the count: the time is the Step stage over all steps). "explicit" adds the paper's PPE
of methods/sph_paper.opts (-sph_ppe explicit, 50 sweeps to 1e-4) and its fixed dt 2e-5 s. Writes
bench/results/sph_bench[_TAG].csv and .md with the machine line. The rank list is free, so the same script runs
on a cluster (set MPIEXEC). --repeat R runs each rank count R times, interleaved, and reports the fastest run
with the median and the slowest (as bench/les_bench.py; this VM's two vCPUs differ by up to 40 % at times).
--ceiling adds to each repetition two 1-rank runs at once, each pinned to its own CPU: what the two cores deliver
together, the ceiling of any 2-rank speed-up on this machine (benchlib.pinned_pair).
"""
import argparse, os
from benchlib import (DCFLOW, MPIEXEC, add_median_speedups, add_speedups, ceiling_repetition, ceiling_text,
                      core_probe, event_fractions, fastest_of, machine, parse, repeat_table, results_path, run_timed,
                      write_csv)

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("--scene", default="lock_exchange")
ap.add_argument("--dx", default="0.0075,0.003")
ap.add_argument("--ranks", default="1,2")
ap.add_argument("--steps", type=int, default=40)
ap.add_argument("--ppe", default="assembled")
ap.add_argument("--repeat", type=int, default=1)
ap.add_argument("--ceiling", action="store_true")
ap.add_argument("--tag", default="")
a, extra, argv = parse(ap)
work = os.path.join(root, "bench", "work")
os.makedirs(work, exist_ok=True)
PPE = {"assembled": [],
       "explicit": ["-sph_ppe", "explicit", "-sph_explicit_max_it", "50", "-sph_explicit_rtol", "1e-4", "-dt", "2e-5"]}
PARTS = ["NbrSearch", "Halo", "Migrate", "Continuity", "PPEAssemble", "PPESolve", "PressureGrad", "Gravity",
         "Viscosity"]
if a.scene == "dam_break":
    extra = ["-ambient_rho", "0"] + extra  # void above the water, as the paper's Fig. 2 run

def command(dx, ppe, out, log):
    """The dcflow command line (without its launcher) of spacing dx with PPE ppe into folder out, log its
    -log_view csv."""
    return [DCFLOW, "-options_file", f"{root}/petsc_options/scenes/{a.scene}.opts", "-options_file",
            f"{root}/petsc_options/methods/sph.opts", "-sph_dx", dx, "-max_steps", str(a.steps),
            "-diagnostics_every", "1e-12", "-output_dir", out, "-output_overwrite", "-log_view", f":{log}:ascii_csv"] + PPE[ppe] + extra


def run_one(dx, ppe, n, rep):
    """One run of spacing dx with PPE ppe on n ranks: its row and summary.json."""
    out = os.path.join(work, f"sph_{a.scene}_{dx}_{ppe}_n{n}{a.tag}")
    log = out + "_log.csv"
    t, s, d = run_timed(MPIEXEC + ["-n", str(n)] + command(dx, ppe, out, log), out, log)
    its = [float(x["ppe_iterations"]) for x in d[1:]]
    dts = [float(x["dt"]) for x in d[1:]]  # the last: the adaptive step reached after the start-up
    npart = int(s["particles"]) + int(s["wall_particles"])
    step = t[("Step", "summary")] / a.steps
    row = {"scene": a.scene, "dx": float(dx), "fluid_particles": int(s["particles"]), "particles": npart,
           "ppe": ppe, "ranks": n, "steps": a.steps, "s_per_step": step,
           "particle_steps_per_s": npart / step, "particle_steps_per_core_s": npart / step / n,
           "dt_last": dts[-1], "ppe_its_mean": sum(its) / len(its), "ppe_its_max": max(its),
           "rebuilds": float(d[-1]["nbr_rebuilds"]), "setup_s": t[("Setup", "summary")],
           "mem_bytes_per_particle": s.get("memory_max_bytes", 0) / npart}
    # Wall time per simulated second at the last step size: for the adaptive dt the start-up limit (the
    # wave speed sqrt(g'H) at Courant 0.2), which holds through the slumping phase; for the explicit PPE
    # the paper's fixed 2e-5 s.
    row["s_per_sim_s"] = step / row["dt_last"]
    row.update(event_fractions(t, PARTS + ["PCSetUp", "KSPSolve"]))
    row["frac_rest"] = 1 - sum(row["frac_" + q] for q in PARTS)
    print(f"  dx {dx} ({npart} particles) {ppe} on {n} (run {rep + 1} of {a.repeat}): {step * 1e3:.2f} ms/step, "
          f"{row['particle_steps_per_core_s'] / 1e6:.3f} M particle-steps/core-s, PPE "
          f"{row['ppe_its_mean']:.1f} its, {row['mem_bytes_per_particle']:.0f} B/particle", flush=True)
    return row, s


probe_before = core_probe()
print("bench:", probe_before, flush=True)
rows, pairs = [], {}  # pairs: (dx, ppe) -> per repetition (1-rank alone, pinned a, pinned b) s/step
for dx in a.dx.split(","):
    for ppe in a.ppe.split(","):
        runs = {}
        for rep in range(a.repeat):
            for n in (int(r) for r in a.ranks.split(",")):
                row, s = run_one(dx, ppe, n, rep)
                runs.setdefault(n, []).append(row)
            if a.ceiling and 1 in runs:
                ceiling_repetition(pairs, (dx, ppe), runs[1][-1]["s_per_step"], a.steps,
                                   lambda o, g: command(dx, ppe, o, g),
                                   os.path.join(work, f"sph_{a.scene}_{dx}_{ppe}{a.tag}"))
        rows += [fastest_of(rs) for rs in runs.values()]

add_speedups(rows, lambda r: (r["dx"], r["ppe"]))
add_median_speedups(rows, lambda r: (r["dx"], r["ppe"]))

probe_after = core_probe()
print("bench:", probe_after, flush=True)
name = results_path("sph_bench", a.tag)
write_csv(name + ".csv", rows, [f"machine: {machine()}; PETSc {s.get('petsc_version', '?').strip()}",
                                 f"command: bench/sph_bench.py {' '.join(argv)}"])
with open(name + ".md", "w") as f:
    f.write(f"Machine: {machine()}; {s.get('petsc_version', '?').strip()}\n\n")
    f.write(f"Before the runs: {probe_before}; after: {probe_after}\n\n")
    f.write("| scene | dx [m] | particles | PPE | ranks | ms/step | M particle-steps/core-s | speed-up | PPE its | "
            "dt [s] | wall s per simulated s | neighbours | halo + migrate | continuity | PPE assembly | PPE solve | "
            "gradient | rest | B/particle |\n|" + "---|" * 19 + "\n")
    for r in rows:
        f.write(f"| {r['scene']} | {r['dx']:g} | {r['particles']} | {r['ppe']} | {r['ranks']} | "
                f"{1e3 * r['s_per_step']:.2f} | {r['particle_steps_per_core_s'] / 1e6:.3f} | {r['speedup']:.2f} | "
                f"{r['ppe_its_mean']:.1f} | {r['dt_last']:.2e} | {r['s_per_sim_s']:.0f} | "
                f"{100 * r['frac_NbrSearch']:.0f} % | {100 * (r['frac_Halo'] + r['frac_Migrate']):.0f} % | "
                f"{100 * r['frac_Continuity']:.0f} % | {100 * r['frac_PPEAssemble']:.0f} % | "
                f"{100 * r['frac_PPESolve']:.0f} % | {100 * r['frac_PressureGrad']:.0f} % | "
                f"{100 * r['frac_rest']:.0f} % | {r['mem_bytes_per_particle']:.0f} |\n")
    if a.repeat > 1:
        f.write(repeat_table(rows, "dx [m], PPE", lambda r: f"{r['dx']:g}, {r['ppe']}", a.repeat))
    for (dx, ppe), p in pairs.items():
        two = [r for r in rows if r["dx"] == float(dx) and r["ppe"] == ppe and r["ranks"] == 2]
        f.write(f"\ndx {dx}, {ppe} PPE:" + ceiling_text(p, two[0]["speedup"] if two else float("nan")))
print(f"bench: wrote {name}.csv and {name}.md")
