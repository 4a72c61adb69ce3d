#!/usr/bin/python3
"""The VOF-LES lock exchange in 3D: the front's Froude number against the DNS, and the head's lobes and clefts.

  bench/lock_exchange_3d.py [--grids 30,40] [--gr 1.5e6] [--sigma 0] [--lx 1.4] [--lz 0.2] [--perturb 0.004]
                            [--t-end 12] [--ranks 2] [--with-2d] [--reuse] [--replot] [--tag NAME]
                            [-- extra dcflow options]

scenes/lock_exchange_3d.opts (saltwater 1012 into fresh water 998 kg/m^3, H = 0.2 m, no-slip floor, symmetry
top, periodic span) with methods/les.opts at each of --grids cells across H, shortened to --lx (the front
reaches x ~ 1.2 m by t = 12 s) and --lz wide. --gr sets the viscosity of both fluids from the Grashof number of
Haertel, Meiburg & Necker (2000), Gr = (u_b H / (2 nu))^2 with u_b = sqrt(g' H); their DNS of the lock exchange
over a no-slip floor at Gr = 1.5e6 gives the front Froude number u_f / u_b = 0.407, as does Cantero et al.
(2007)'s at the same Gr. --gr 0 keeps the scene's water (nu = 1e-6 m^2/s: the paper's case at Gr ~ 2.7e8).
--sigma > 0 adds the paper's surface tension (effect surface_tension; Ghasemi et al. 2010 use 0.07 N/m).
The gate is perturbed (-dense_region_perturb --perturb, eight spanwise modes): a flat gate on a periodic span
stays two-dimensional. The sub-grid model is dynamic with Lilly's average along the span (-les_sgs dynamic
-les_sgs_average spanwise) unless the extra options say otherwise. --with-2d runs the same case in 2D
(scenes/lock_exchange.opts, same grid, viscosity and length) beside it. --replot redraws from bench/work.

Writes bench/results/lock_exchange_3d[_TAG].{csv,md,png} and _lobes.png: the fitted Froude numbers of the
spanwise-averaged bottom-row front and of the farthest lobe tip, the spanwise spread of the front and its count
of lobes at the end, the cost; the front histories against Fr = 0.407, and the dense fraction just above the
floor seen from below at the snapshot times (the lobes and clefts).
"""
import argparse, csv, glob, json, math, os
from benchlib import machine as machine_line, parse, results_path, run_or_reuse, write_csv

FR_DNS = 0.407  # Haertel, Meiburg & Necker 2000 (JFM 418), no-slip floor, Gr = 1.5e6; Cantero et al. 2007
root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("--grids", default="30,40")
ap.add_argument("--gr", type=float, default=1.5e6)
ap.add_argument("--sigma", type=float, default=0.0)
ap.add_argument("--lx", type=float, default=1.4)
ap.add_argument("--lz", type=float, default=0.2)
ap.add_argument("--perturb", type=float, default=0.004)
ap.add_argument("--t-end", type=float, default=12)
ap.add_argument("--ranks", type=int, default=2)
ap.add_argument("--with-2d", action="store_true")
ap.add_argument("--reuse", action="store_true")
ap.add_argument("--replot", action="store_true")
ap.add_argument("--tag", default="")
a, extra, argv = parse(ap)
work = os.path.join(root, "bench", "work", "lock3d" + a.tag)
os.makedirs(work, exist_ok=True)
H, gprime = 0.2, 9.81 * (1012 - 998) / 998  # the scene's (scenes/lock_exchange_3d.opts)
ub = math.sqrt(gprime * H)
nu = ub * H / (2 * math.sqrt(a.gr)) if a.gr > 0 else 1e-6

common = ["-options_file", f"{root}/petsc_options/methods/les.opts", "-domain_lx", repr(a.lx), "-t_end",
          repr(a.t_end), "-dense_nu", repr(nu), "-ambient_nu", repr(nu), "-output_every", "2",
          "-les_sgs", "dynamic"]
if a.sigma > 0:
    common += ["-effects", "gravity,viscosity,interface,surface_tension", "-surface_tension_sigma", repr(a.sigma)]
cases = []
for n in (int(g) for g in a.grids.split(",")):
    cases.append((f"3d_{n}", n, ["-options_file", f"{root}/petsc_options/scenes/lock_exchange_3d.opts"] + common
                  + ["-domain_lz", repr(a.lz), "-les_resolution", str(n), "-les_sgs_average", "spanwise",
                     "-dense_region_perturb", repr(a.perturb)]))
    if a.with_2d:
        cases.append((f"2d_{n}", n, ["-options_file", f"{root}/petsc_options/scenes/lock_exchange.opts"] + common
                      + ["-les_resolution", str(n)]))


def front_along_span(f0, dx):
    """The bottom row's front in each z column: the largest x whose cell is more than half dense [m]."""
    import numpy as np
    nz, nx = f0.shape
    xf = np.zeros(nz)
    for k in range(nz):
        dense = np.nonzero(f0[k] > 0.5)[0]
        xf[k] = (dense[-1] + 1) * dx if len(dense) else 0
    return xf


def lobe_count(xf):
    """Local maxima of the periodic spanwise front x_f(z) that stand a cell's width above both neighbouring
    minima: the lobes."""
    import numpy as np
    n, lobes = len(xf), 0
    d = np.median(np.abs(np.diff(xf))) if n > 2 else 0
    for k in range(n):
        if xf[k] >= xf[k - 1] and xf[k] > xf[(k + 1) % n]:
            # the lowest point on each side before the front rises above this tip again
            lo = []
            for step in (-1, 1):
                m, q = xf[k], k
                for _ in range(n - 1):
                    q = (q + step) % n
                    if xf[q] > xf[k]:
                        break
                    m = min(m, xf[q])
                lo.append(m)
            if xf[k] - max(lo) > max(d, 1e-12):
                lobes += 1
    return lobes


import numpy as np
import h5py

runs = []
for name, n, opts in cases:
    out = os.path.join(work, name)
    if not a.replot:
        run_or_reuse(name, opts, work, a.ranks, a.reuse, extra)
    s = json.load(open(os.path.join(out, "summary.json")))
    d = list(csv.DictReader(open(os.path.join(out, "diagnostics.csv"))))
    g = s["grid"]
    r = {"case": name, "dim": 3 if name.startswith("3d") else 2, "grid": f"{g['nx']}x{g['ny']}" +
         (f"x{g['nz']}" if "nz" in g else ""), "cells": s["cells"], "ranks": s["ranks"], "steps": s["steps"],
         # the time loop's cost per cell-step: the rows' wall clock from the first row (after the set-up) to the last
         "wall_s": s["wall_s"], "setup_s": float(d[0]["wall_s"]),
         "core_us_per_cell_step": 1e6 * (float(d[-1]["wall_s"]) - float(d[0]["wall_s"])) * s["ranks"]
         / (s["cells"] * s["steps"]),
         "front_fr": s.get("front_fr") or float("nan"), "nose_fr": s.get("nose_fr") or float("nan"),
         "t": np.array([float(q["t_over_t0"]) for q in d]), "front": np.array([float(q["front_x"]) / H for q in d]),
         "nose": np.array([float(q["nose_x"]) / H for q in d]), "out": out, "dx": g["dx"]}
    r["fr_err"] = r["front_fr"] / FR_DNS - 1
    r["spread_over_H"], r["lobes"] = float("nan"), 0
    if r["dim"] == 3:
        snaps = sorted(glob.glob(os.path.join(out, "snap_*.h5")))
        with h5py.File(snaps[-1]) as h:
            xf = front_along_span(h["f"][:, 0, :], g["dx"])
        r["spread_over_H"], r["lobes"] = float(np.std(xf) / H), lobe_count(xf)
    runs.append(r)
    print(f"  {name} {r['grid']}: Fr {r['front_fr']:.4f} (nose {r['nose_fr']:.4f}, DNS {FR_DNS}), "
          f"spread {r['spread_over_H']:.3f} H, {r['lobes']} lobes, {r['wall_s']:.0f} s", flush=True)

machine = machine_line()
res = results_path("lock_exchange_3d", a.tag)
keys = ["case", "grid", "cells", "ranks", "steps", "wall_s", "setup_s", "core_us_per_cell_step", "front_fr", "nose_fr", "fr_err",
        "spread_over_H", "lobes"]
write_csv(res + ".csv", [{k: r[k] for k in keys} for r in runs],
          [f"machine: {machine}", f"command: bench/lock_exchange_3d.py {' '.join(argv)}",
           f"Gr {a.gr:g} (nu {nu:.4g} m^2/s), sigma {a.sigma:g} N/m, lx {a.lx:g} m, lz {a.lz:g} m, "
           f"perturbation {a.perturb:g} m, DNS Fr {FR_DNS} (Haertel et al. 2000)"], digits=5)
with open(res + ".md", "w") as f:
    f.write(f"Machine: {machine}. Lock exchange, VOF-LES (methods/les.opts, -les_sgs dynamic, "
            f"averaged along the span in 3D) to t = {a.t_end:g} s on {a.ranks} ranks; Gr = {a.gr:g} "
            f"(nu = {nu:.4g} m^2/s), sigma = {a.sigma:g} N/m, {a.lx:g} m long, 3D runs {a.lz:g} m wide with the "
            f"gate perturbed by {a.perturb:g} m" + (f"; `{' '.join(extra)}`" if extra else "") +
            f". Reference: Fr = {FR_DNS} (Haertel, Meiburg & Necker 2000, DNS, no-slip floor, Gr = 1.5e6).\n\n")
    f.write("| run | grid | cells | steps | wall [s] | of which set-up [s] | core-us / cell-step | Fr bottom row | "
            "Fr lobe tip | against 0.407 | front spread / H | lobes |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n")
    for r in runs:
        three = r["dim"] == 3
        f.write(f"| {r['case']} | {r['grid']} | {r['cells']} | {r['steps']} | {r['wall_s']:.0f} | {r['setup_s']:.0f} | "
                f"{r['core_us_per_cell_step']:.2f} | {r['front_fr']:.4f} | {r['nose_fr']:.4f} | "
                f"{100 * r['fr_err']:+.1f} % | {r['spread_over_H']:.3f} | {r['lobes'] if three else '-'} |\n"
                .replace("| nan |", "| - |"))

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
fig, ax = plt.subplots(figsize=(8, 4.5))
for r in runs:
    lab = f"{r['case']} {r['grid']} (Fr {r['front_fr']:.3f})"
    line, = ax.plot(r["t"], r["front"], ls="-" if r["dim"] == 3 else "--", label=lab)
    if r["dim"] == 3:
        ax.plot(r["t"], r["nose"], ls=":", color=line.get_color(), lw=0.8)
x0, t1 = runs[0]["front"][0], max(runs[0]["t"])
ax.plot([0, t1], [x0, x0 + FR_DNS * t1], "k-.", lw=0.8, label=f"Fr = {FR_DNS} (DNS)")
ax.set_xlabel("t / t0")
ax.set_ylabel("front x / H")
ax.grid(alpha=0.3)
ax.legend(fontsize=8)
ax.set_title(f"VOF-LES lock exchange, Gr = {a.gr:g}, sigma = {a.sigma:g} N/m: the bottom row's front "
             "(3D: its spanwise mean; dotted: the farthest lobe tip)", fontsize=9)
fig.tight_layout()
fig.savefig(res + ".png", dpi=120)

three = [r for r in runs if r["dim"] == 3]
if three:
    r = max(three, key=lambda q: q["cells"])
    snaps = sorted(glob.glob(os.path.join(r["out"], "snap_*.h5")))[1:]
    fig, axes = plt.subplots(len(snaps), 1, figsize=(7, 0.6 + 1.45 * len(snaps) * a.lz / 0.2), squeeze=False)
    for axk, sp in zip(axes[:, 0], snaps):
        with h5py.File(sp) as h:
            t = float(h.attrs["time"])
            f0 = h["f"][:, 0, :]
            dz = a.lz / f0.shape[0]
            xf = front_along_span(f0, r["dx"])
            x1 = min(a.lx, xf.max() + 0.15)
            axk.imshow(f0, origin="lower", extent=[0, f0.shape[1] * r["dx"], 0, f0.shape[0] * dz], cmap="Blues",
                       vmin=0, vmax=1, aspect="equal", interpolation="nearest")
            axk.set_xlim(x1 - 0.6, x1)
            axk.set_ylabel("z [m]")
            axk.text(0.01, 0.8, f"t = {t:.0f} s, lobes: {lobe_count(xf)}", transform=axk.transAxes, fontsize=8)
    axes[-1, 0].set_xlabel("x [m]")
    axes[0, 0].set_title(f"The floor's cell row seen from below: dense fraction\n{r['grid']}, Gr = {a.gr:g}, "
                         f"sigma = {a.sigma:g} N/m", fontsize=10)
    fig.tight_layout()
    fig.savefig(res + "_lobes.png", dpi=120)
print(f"bench: wrote {res}.csv, .md, .png" + (", _lobes.png" if three else ""))
