#!/usr/bin/python3
"""The internal seiche (scenes/internal_seiche.opts) at several resolutions of both methods: the period's error
against linear theory (Lamb 1932, art. 231: T = 10.59 s at saltwater), the damping of the swing, and the cost.

  bench/seiche_bench.py [--les 40x20,80x40,160x80] [--sph 0.005,0.0025] [--sph-buoyancy stratified,reduced]
                        [--sph-cfl 0.2] [--sph-shift 2] [--ranks 2] [--tag NAME] [-- extra dcflow options]

--sph-cfl lists ISPH Courant numbers and --sph-shift ISPH shifting coefficients (-sph_shift A); each pair runs at
every ISPH spacing and buoyancy. The extra options go last, e.g. another density ratio: -- -dense_rho 1000 -ambient_rho 100 -output_every 0.025 -t_end 2.

Each run is tests/verification/check_seiche.py's (the same period measure, from the dense fluid's centre of mass).
Writes bench/results/seiche[_TAG].csv, .md and .png (the signed period error against core-seconds).
"""
import argparse, json, math, os, re, subprocess, sys
from benchlib import DCFLOW, ENV, MPIEXEC, machine as machine_line, parse, results_path, write_csv

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("--les", default="40x20,80x40,160x80")
ap.add_argument("--sph", default="0.005,0.0025")
ap.add_argument("--sph-buoyancy", default="stratified,reduced")
ap.add_argument("--sph-cfl", default="", help="ISPH Courant numbers, comma-separated (default: sph.opts's)")
ap.add_argument("--sph-shift", default="", help="ISPH shifting coefficients A, comma-separated (default: sph.opts's)")
ap.add_argument("--ranks", type=int, default=2)
ap.add_argument("--tag", default="")
a, extra, argv = parse(ap)
work = os.path.join(root, "bench", "work")
os.makedirs(work, exist_ok=True)
scene = ["-options_file", f"{root}/petsc_options/scenes/internal_seiche.opts", "-output_every", "0.25"]
check = os.path.join(root, "tests", "verification", "check_seiche.py")
python = "/usr/bin/python3"  # Debian's, with numpy and h5py

configs = []
for g in filter(None, a.les.split(",")):
    nx, ny = g.split("x")
    configs.append(("les", g, "-", "-", "-", ["-method", "les", "-les_nx", nx, "-les_ny", ny]))
for b in filter(None, a.sph_buoyancy.split(",")):
    for dx in filter(None, a.sph.split(",")):
        if b != "stratified" and dx != a.sph.split(",")[0]:
            continue  # the default buoyancy at the coarsest spacing only
        for sh in a.sph_shift.split(","):
            for c in a.sph_cfl.split(","):
                configs.append(("sph", dx, b, c or "-", sh or "-",
                                ["-options_file", f"{root}/petsc_options/methods/sph.opts", "-sph_dx", dx, "-sph_buoyancy", b]
                                + (["-sph_cfl", c] if c else []) + (["-sph_shift", sh] if sh else [])))
rows = []
for method, res, buoy, cfl, shift, opts in configs:
    out = os.path.join(work, f"seiche_{method}_{res}_{buoy}{'' if cfl == '-' else '_cfl' + cfl}"
                             f"{'' if shift == '-' else '_shift' + shift}{a.tag}")
    cmd = [python, check, DCFLOW, " ".join(MPIEXEC), out, "-n", str(a.ranks), "--tol", "1", "--"] + scene + opts + extra
    print("bench:", " ".join(cmd), flush=True)
    p = subprocess.run(cmd, capture_output=True, text=True, env=ENV)
    txt = p.stdout
    m = re.search(r"seiche period ([\d.]+) s, ([+-][\d.]+) %", txt)
    d = re.search(r"last period / the first: ([\d.]+)", txt)
    th = re.search(r"linear theory T = ([\d.]+) s", txt)
    summary = os.path.join(out, "summary.json")
    s = json.load(open(summary)) if os.path.exists(summary) else {}
    if (p.returncode or not m) and not s.get("exit_status"):
        sys.exit(f"bench: {method} {res}: {txt[-800:]}")
    row = {"method": method, "resolution": res, "buoyancy": buoy, "cfl": cfl, "shift": shift,
           "size": s.get("cells") or s.get("particles"), "steps": s["steps"], "wall_s": s["wall_s"],
           "core_s": s["wall_s"] * a.ranks, "theory_s": float(th.group(1)) if th else math.nan,
           "period_s": math.nan, "error_pct": math.nan, "swing_last_over_first": math.nan, "stopped_at_s": math.nan}
    if not m:  # the run stopped (a collapsed step): a row that says where, no period
        row["stopped_at_s"] = s["t"]
        print(f"  {method} {res} {buoy} cfl {cfl} shift {shift}: stopped at t = {s['t']:.3f} s: {s.get('exit_message', '')}",
              flush=True)
    else:
        row.update(period_s=float(m.group(1)), error_pct=float(m.group(2)),
                   swing_last_over_first=float(d.group(1)) if d else math.nan)
        print(f"  {method} {res} {buoy} cfl {cfl} shift {shift}: T {m.group(1)} s ({m.group(2)} %), swing ratio "
              f"{row['swing_last_over_first']}, {s['wall_s']:.1f} s", flush=True)
    rows.append(row)

base = results_path("seiche", a.tag)
theory = next((r["theory_s"] for r in rows if not math.isnan(r["theory_s"])), math.nan)
machine = machine_line()
header = [f"machine: {machine}; ranks {a.ranks}", "command: bench/seiche_bench.py " + " ".join(argv),
          f"period error against linear theory T = {theory} s (Lamb 1932, art. 231); swing ratio: the last period's largest "
          "centre-of-mass excursion over the first's (1 = undamped)"]
write_csv(base + ".csv", rows, header)
with open(base + ".md", "w") as f:
    f.write(f"Machine: {machine}; {a.ranks} ranks. `bench/seiche_bench.py {' '.join(argv)}`\n\n")
    f.write(f"Linear theory (Lamb 1932, art. 231): T = {theory} s.\n\n")
    f.write("| method | resolution | buoyancy | Courant | shifting A | cells / particles | steps | wall s | core-s | period s | "
            "error | swing last/first |\n")
    f.write("|---|---|---|---|---|---|---|---|---|---|---|---|\n")
    for r in rows:
        f.write(f"| {r['method']} | {r['resolution']} | {r['buoyancy']} | {r['cfl']} | {r['shift']} | {r['size']} | {r['steps']} | "
                f"{r['wall_s']:.1f} | "
                f"{r['core_s']:.1f} | " + (f"{r['period_s']:.3f} | {r['error_pct']:+.2f} % | {r['swing_last_over_first']:.2f} |\n"
                                           if math.isnan(r["stopped_at_s"]) else
                                           f"step collapsed at t = {r['stopped_at_s']:.3f} s | | |\n"))
import matplotlib  # noqa: E402
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
fig, ax = plt.subplots(figsize=(6, 4))
for method, mk in (("les", "o"), ("sph", "s")):
    for buoy in sorted({r["buoyancy"] for r in rows if r["method"] == method}):
        rr = [r for r in rows if r["method"] == method and r["buoyancy"] == buoy and not math.isnan(r["error_pct"])]
        ax.plot([r["core_s"] for r in rr], [r["error_pct"] for r in rr], mk,
                label=f"{method.upper()}" + ("" if buoy == "-" else f" ({buoy})"))
        for r in rr:
            ax.annotate(r["resolution"] + ("" if r["cfl"] == "-" else f", C {r['cfl']}")
                        + ("" if r["shift"] == "-" else f", A {r['shift']}"), (r["core_s"], r["error_pct"]), fontsize=7)
ax.axhline(0, color="k", lw=0.6)
ax.set_xscale("log")
ax.set_xlabel("core-seconds")
ax.set_ylabel("period error [%] vs linear theory")
ax.set_title("Internal seiche: accuracy against cost", fontsize=10)
ax.legend(fontsize=8)
ax.text(0.01, 0.01, machine, transform=ax.transAxes, fontsize=5)
fig.tight_layout()
fig.savefig(base + ".png", dpi=130)
print("bench: wrote", base + ".md")
