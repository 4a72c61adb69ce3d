#!/usr/bin/python3
"""How far the ISPH's front moves under changes that should not matter, against changes that are meant to save
time: the yardstick for "the fronts within 1 % of the reference's" in bench/sph_speedup.py.

  bench/sph_front_spread.py --reference OLD_DCFLOW [--dcflow NEW] [--reuse] [--tag NAME]

The two cases of bench/sph_speedup.py (the dam break at dx 1 mm, void above, to t = 0.2 s; the paper's lock
exchange at dx 7.5 mm to t = 6 s), each run by the reference build (e.g. 357e4b2) under its own defaults, on 1
and 2 ranks (a round-off perturbation: the same equations, other sums) and at Courant 0.1 / 0.3 / 0.4 (the
step), then by this build with candidate defaults. For each run three front measures against the reference's
1-rank run: the front at the end (the farthest fluid particle: what sph_speedup.py reports), the front speed
fitted over t = 2-6 s (the lock exchange) and the mean distance from Martin & Moyce's front over the points the
run covers (the dam break; tests/validation/check_dam_break.py's measure). With --reuse, runs whose
summary.json exists in bench/work/spread_<case>_<name> are read, not run. Writes
bench/results/sph_front_spread[_TAG].{csv,md} with the machine line.
"""
import argparse, csv, json, os, subprocess, sys
import numpy as np
from benchlib import (DCFLOW, ENV, MPIEXEC, dam_front, front_distances, machine, martin_moyce, results_path,
                      sph_speed_case, write_csv)

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("--reference", required=True)
ap.add_argument("--dcflow", default=DCFLOW)
ap.add_argument("--reuse", action="store_true")
ap.add_argument("--tag", default="")
a = ap.parse_args()

CHEBY = "-ppe_pc_hypre_boomeramg_relax_type_all Chebyshev"
# (name, build, ranks, options, what it changes)
VARIANTS = [
    ("ref", "reference", 1, "", "the reference, 1 rank"),
    ("ref_n2", "reference", 2, "", "the reference, 2 ranks (round-off)"),
    ("ref_c01", "reference", 1, "-sph_cfl 0.1", "the reference, Courant 0.1"),
    ("ref_c03", "reference", 1, "-sph_cfl 0.3", "the reference, Courant 0.3"),
    ("ref_c04", "reference", 1, "-sph_cfl 0.4 -sph_skin 1.3", "the reference, Courant 0.4, skin 1.3"),
    ("new_reuse_c03", "this", 1, "-sph_ppe_reuse_pc -sph_cfl 0.3", "this, kept PC, Courant 0.3"),
    ("new_reuse_c03_cheby", "this", 1, f"-sph_ppe_reuse_pc -sph_cfl 0.3 {CHEBY}", "this, kept PC, Courant 0.3, Chebyshev"),
    ("new_reuse_c04_cheby", "this", 1, f"-sph_ppe_reuse_pc -sph_cfl 0.4 -sph_skin 1.3 {CHEBY}",
     "this, kept PC, Courant 0.4, skin 1.3, Chebyshev"),
    ("new_reuse_rtol6", "this", 1, "-sph_ppe_reuse_pc -ppe_ksp_rtol 1e-6", "this, kept PC, PPE rtol 1e-6"),
]


def run(case, name, build, ranks, opts):
    out = os.path.join(root, "bench", "work", f"spread_{case}_{name}")
    if not (a.reuse and os.path.isfile(os.path.join(out, "summary.json"))):
        binary = a.reference if build == "reference" else a.dcflow
        cmd = MPIEXEC + ["-n", str(ranks), binary] + sph_speed_case(case, binary) + opts.split() + [
            "-output_dir", out, "-output_every", "1000"]
        subprocess.run(["rm", "-rf", out])
        print("spread:", " ".join(cmd), flush=True)
        p = subprocess.run(cmd, capture_output=True, text=True, env=ENV)
        if p.returncode != 0:
            sys.exit(f"spread: {case} {name} failed with exit {p.returncode}: {p.stderr[-500:]}")
    s = json.load(open(os.path.join(out, "summary.json")))
    rows = list(csv.DictReader(open(os.path.join(out, "diagnostics.csv"))))
    return s, rows


results = []
for case in ("dam", "lock"):
    base = None
    for name, build, ranks, opts, what in VARIANTS:
        s, rows = run(case, name, build, ranks, opts)
        t = np.array([float(r["t"]) for r in rows])
        x = np.array([float(r["front_x"]) for r in rows])
        r = {"case": case, "variant": name, "what": what, "steps": int(s["steps"]), "front_end": x[-1]}
        if case == "lock":
            m = (t >= 2) & (t <= 6)
            r["front_speed"] = float(np.polyfit(t[m], x[m], 1)[0])
        else:
            T, Z, zmax = dam_front(s, rows)
            d = front_distances(T, Z, zmax, martin_moyce())
            r["mm_error"] = sum(abs(e) for _, e in d) / len(d)
        base = base or r
        r["end_change"] = r["front_end"] / base["front_end"] - 1
        if case == "lock":
            r["speed_change"] = r["front_speed"] / base["front_speed"] - 1
        results.append(r)

keys = ["case", "variant", "what", "steps", "front_end", "end_change", "front_speed", "speed_change", "mm_error"]
write_csv(results_path("sph_front_spread", a.tag) + ".csv", [{k: r.get(k, "") for k in keys} for r in results],
          [machine(), f"bench/sph_front_spread.py --reference {a.reference}"])
with open(results_path("sph_front_spread", a.tag) + ".md", "w") as f:
    f.write(f"{machine()}. `bench/sph_front_spread.py --reference {a.reference}`: the reference and this build, "
            "each with its own methods/sph.opts plus the options named; changes against the reference's 1-rank "
            "run.\n\n")
    f.write("| case | run | steps | front at the end [m] | change | front speed, t = 2-6 s [m/s] | change | "
            "Martin & Moyce distance |\n|---|---|---|---|---|---|---|---|\n")
    for r in results:
        lock = r["case"] == "lock"
        f.write(f"| {'dam break, 1 mm, to 0.2 s' if not lock else 'lock exchange, 7.5 mm, to 6 s'} | {r['what']} | "
                f"{r['steps']} | {r['front_end']:.4f} | {100 * r['end_change']:+.2f} % | "
                + (f"{r['front_speed']:.5f} | {100 * r['speed_change']:+.2f} % | |\n" if lock else
                   f" | | {100 * r['mm_error']:.2f} % |\n"))
print(open(results_path("sph_front_spread", a.tag) + ".md").read())
