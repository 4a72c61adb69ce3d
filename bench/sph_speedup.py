#!/usr/bin/python3
"""ISPH cost against a reference build of dcflow, back to back in one run: CPU-seconds per simulated second,
steps per simulated second, microseconds per particle-step and the front, for the dam break at 20 000 fluid
particles (dx 1 mm, void above) and the paper's lock exchange at dx 7.5 mm, each under the defaults
(methods/sph.opts) of its build.

  bench/sph_speedup.py --reference OLD_DCFLOW [--dcflow NEW] [--ranks 1] [--dam-t 0.2] [--lock-t 6]
                       [--repeat 1] [--tag NAME] [--cases dam,lock] [--opts "OPTIONS for NEW only"]

OLD_DCFLOW is a dcflow binary built from the reference commit (e.g. `git worktree add /tmp/old 357e4b2` and a
Release build there); each build reads the petsc_options/ of its own tree (the binary's ../petsc_options), so
each runs its own defaults. CPU time is the run's user + system time (all ranks), from the kernel. Writes
bench/results/sph_speedup[_TAG].{csv,md} with the machine line. With --repeat R each case runs R times per
build, interleaved old/new, and the fastest counts.
"""
import argparse, csv, json, os, resource, shutil, subprocess, sys, time
from benchlib import DCFLOW, ENV, MPIEXEC, machine, results_path, sph_speed_case, write_csv

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("--reference", required=True)
ap.add_argument("--dcflow", default=DCFLOW)
ap.add_argument("--ranks", type=int, default=1)
ap.add_argument("--dam-t", type=float, default=0.2)
ap.add_argument("--lock-t", type=float, default=6.0)
ap.add_argument("--repeat", type=int, default=1)
ap.add_argument("--cases", default="dam,lock")
ap.add_argument("--tag", default="")
ap.add_argument("--opts", default="", help="extra dcflow options for this build only (e.g. a candidate default)")
a = ap.parse_args()


def run(name, which, binary, rep):
    out = os.path.join(root, "bench", "work", f"speedup_{name}_{which}_{rep}")
    extra = a.opts.split() if which == "this" else []
    shutil.rmtree(out, ignore_errors=True)  # a fresh folder (older builds have no -output_overwrite)
    cmd = MPIEXEC + ["-n", str(a.ranks), binary] + sph_speed_case(name, binary, a.dam_t, a.lock_t) + extra + [
        "-output_dir", out, "-output_every", "1000"]
    print("bench:", " ".join(cmd), flush=True)
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.time()
    p = subprocess.run(cmd, capture_output=True, text=True, env=ENV)
    wall = time.time() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if p.returncode != 0:
        print(p.stdout[-2000:], p.stderr[-2000:])
        sys.exit(f"bench: {name} ({which}) failed with exit {p.returncode}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    s = json.load(open(os.path.join(out, "summary.json")))
    rows = list(csv.DictReader(open(os.path.join(out, "diagnostics.csv"))))
    steps, t = int(s["steps"]), float(s["t"])
    n = int(s.get("particles", 0)) + int(s.get("wall_particles", 0))
    its = sum(float(r["ppe_iterations"]) for r in rows[1:]) / max(1, len(rows) - 1)
    return {"case": name, "build": which, "ranks": a.ranks, "t": t, "steps": steps, "particles": n,
            "wall_s": wall, "cpu_s": cpu, "cpu_per_sim_s": cpu / t, "steps_per_sim_s": steps / t,
            "us_per_particle_step": 1e6 * cpu / (steps * n), "ppe_its": its, "front_x": float(rows[-1]["front_x"])}


results = []
for name in a.cases.split(","):
    best = {}
    for rep in range(a.repeat):
        for which, binary in (("reference", a.reference), ("this", a.dcflow)):
            r = run(name, which, binary, rep)
            if which not in best or r["cpu_s"] < best[which]["cpu_s"]:
                best[which] = r
    ref, new = best["reference"], best["this"]
    new["speedup"] = ref["cpu_per_sim_s"] / new["cpu_per_sim_s"]
    new["front_change"] = new["front_x"] / ref["front_x"] - 1
    ref["speedup"], ref["front_change"] = 1.0, 0.0
    results += [ref, new]

columns = ["case", "build", "ranks", "t", "steps", "particles", "wall_s", "cpu_s", "cpu_per_sim_s", "steps_per_sim_s",
           "us_per_particle_step", "ppe_its", "front_x", "speedup", "front_change"]
command = (f"bench/sph_speedup.py --reference {a.reference} --ranks {a.ranks} --dam-t {a.dam_t:g} --lock-t {a.lock_t:g} "
           f"--repeat {a.repeat}" + (f" --opts '{a.opts}'" if a.opts else ""))
write_csv(results_path("sph_speedup", a.tag) + ".csv", [{k: r[k] for k in columns} for r in results],
          [machine(), command])
label = {"dam": f"dam break, dx 1 mm, void above, to t = {a.dam_t:g} s",
         "lock": f"lock exchange, dx 7.5 mm, to t = {a.lock_t:g} s"}
with open(results_path("sph_speedup", a.tag) + ".md", "w") as f:
    f.write(f"{machine()}. `{command}`; each build with its own methods/sph.opts; CPU = user + "
            f"system time of all ranks; fastest of {a.repeat}.\n\n")
    f.write("| case | build | steps | particles | CPU [s] | CPU s per simulated s | steps per simulated s | "
            "µs per particle-step | PPE its | front [m] | speed-up | front change |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n")
    for r in results:
        f.write(f"| {label[r['case']]} | {r['build']} | {r['steps']} | {r['particles']} | {r['cpu_s']:.1f} | "
                f"{r['cpu_per_sim_s']:.3g} | {r['steps_per_sim_s']:.0f} | {r['us_per_particle_step']:.2f} | "
                f"{r['ppe_its']:.1f} | {r['front_x']:.4f} | {r['speedup']:.2f}x | {100 * r['front_change']:+.2f} % |\n")
print(open(results_path("sph_speedup", a.tag) + ".md").read())
