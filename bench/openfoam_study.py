#!/usr/bin/python3
"""Why interFoam's lock-exchange front lagged dcflow's: one setting changed at a time (issue 37).

  bench/openfoam_study.py [--grid 400x40] [--ranks 2] [--runs 0,8] [--tag TAG]

The lock exchange of scenes/lock_exchange.opts in interFoam as bench/openfoam_compare.py writes it, first as that
bench first ran it (every wall no-slip, the top too; laminar, no surface tension, MULES with cAlpha 1, maxCo 1,
linearUpwind momentum), then with one setting changed from it at a time, then with dcflow's physics together (the scene's slip
top, and with surface tension and an LES model as the paper runs it); dcflow beside it with its defaults and with
the same changes. Each row: the front at t = 12 s (the bottom row's last cell with a dense fraction above 1/2), the
nose (the foremost such cell in any row), the Froude numbers fitted over t/t0 in [2, 12], and the wall time.
--runs picks rows of the list by number (from 0; all by default).
Results: bench/results/openfoam_study[_TAG].{csv,md,png}.
"""
import argparse, os, shutil, sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from benchlib import ROOT, machine, parse, results_path, write_csv  # noqa: E402
from openfoam_compare import SCENES, fit_fr, foam_settings, run_dcflow, run_foam  # noqa: E402

# (label, code, settings): interFoam's as --foam settings, dcflow's as extra options.
BENCH = "top=wall;udiv=linearUpwind grad(U)"  # the case as bench/openfoam_compare.py first ran it
RUNS = [
    ("bench's case, top wall", "interFoam", BENCH),
    ("top slip", "interFoam", BENCH + ";top=slip"),
    ("sigma 0.07 N/m", "interFoam", BENCH + ";sigma=0.07"),
    ("LES dynamicKEqn", "interFoam", BENCH + ";model=dynamicKEqn"),
    ("no interface compression (cAlpha 0)", "interFoam", BENCH + ";calpha=0"),
    ("maxCo 0.3", "interFoam", BENCH + ";maxco=0.3"),
    ("momentum limitedLinearV 1", "interFoam", BENCH + ";udiv=limitedLinearV 1"),
    ("momentum vanLeerV (dcflow's limiter)", "interFoam", BENCH + ";udiv=vanLeerV"),
    ("top slip, momentum vanLeerV", "interFoam", BENCH + ";top=slip;udiv=vanLeerV"),
    ("top slip, sigma 0.07, LES dynamicKEqn", "interFoam", BENCH + ";top=slip;sigma=0.07;model=dynamicKEqn"),
    ("defaults (top slip)", "dcflow", ""),
    ("top wall", "dcflow", "-bc_top wall"),
    ("sigma 0.07 N/m", "dcflow", "-effects gravity,viscosity,interface,surface_tension -surface_tension_sigma 0.07"),
    ("dynamic SGS", "dcflow", "-les_sgs dynamic"),
    ("sigma 0.07, dynamic SGS", "dcflow",
     "-effects gravity,viscosity,interface,surface_tension -surface_tension_sigma 0.07 -les_sgs dynamic"),
]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--grid", default="400x40")
    ap.add_argument("--ranks", type=int, default=2)
    ap.add_argument("--runs", default="", help="the rows of RUNS to run, by number (default: all)")
    ap.add_argument("--tag", default="")
    a, extra, argv = parse(ap)
    picked = [int(k) for k in a.runs.split(",")] if a.runs else range(len(RUNS))
    if not shutil.which("interFoam"):
        sys.exit("openfoam_study: interFoam not found; bench/openfoam_compare.py --install installs it")
    sc = SCENES["lock"]
    # The scene's scales: g' = g (rho_d - rho_a) / rho_a, t0 = sqrt(H / g'), the front speed's sqrt(g' H).
    gp = 9.81 * (sc["dense"][0] - sc["light"][0]) / sc["light"][0]
    t0, gh = np.sqrt(sc["ly"] / gp), np.sqrt(gp * sc["ly"])
    nx, ny = (int(v) for v in a.grid.split("x"))
    root = os.path.join(ROOT, "out", "openfoam_study" + ("_" + a.tag if a.tag else ""))
    rows, curves, petsc = [], [], "?"
    for i in picked:
        label, code, setting = RUNS[i]
        d = os.path.join(root, f"run{i:02d}")
        if code == "interFoam":
            wall, _, _, t, x, n = run_foam(d, sc, nx, ny, 0, a.ranks, foam_settings(setting))
        else:
            wall, s, t, x, n = run_dcflow(d, sc, nx, ny, 0, a.ranks, setting.split() + extra)
            petsc = s.get("petsc_version", petsc)
        rows.append({"code": code, "setting": label, "front_end": float(x[-1]), "nose_end": float(n[-1]),
                     "fr": fit_fr(t, x, t0, gh), "nose_fr": fit_fr(t, n, t0, gh), "wall_s": wall})
        curves.append((code, label, t / t0, x / sc["ly"]))
        print(rows[-1], flush=True)
    base = results_path("openfoam_study", a.tag)
    head = [f"Machine: {machine()}; {petsc}; interFoam (OpenFOAM v1912, Debian)",
            f"Command: bench/openfoam_study.py {' '.join(argv)}"]
    write_csv(base + ".csv", rows, head)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), layout="constrained", sharey=True)
    for ax, code in zip(axes, ("interFoam", "dcflow")):
        for c, label, t, x in curves:
            if c == code:
                ax.plot(t, x, label=label)
        ax.set_title(f"{code}, lock exchange {a.grid}", fontsize=10)
        ax.set_xlabel("t/t0")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    axes[0].set_ylabel("front x/H (bottom row)")
    fig.savefig(base + ".png", dpi=120)
    with open(base + ".md", "w") as f:
        f.write("\n".join(head) + f"\n\nThe lock exchange, {a.grid}, {a.ranks} ranks, to t = 12 s (the cost of each "
                "code: bench/openfoam_compare.py; the wall times are in the CSV):\n\n"
                "| code | setting | front at 12 s [m] | Fr | nose at 12 s [m] | nose Fr |\n"
                "|---|---|---|---|---|---|\n")
        for r in rows:
            f.write(f"| {r['code']} | {r['setting']} | {r['front_end']:.3f} | {r['fr']:.3f} | {r['nose_end']:.3f} | "
                    f"{r['nose_fr']:.3f} |\n")
    print(open(base + ".md").read())


if __name__ == "__main__":
    main()
