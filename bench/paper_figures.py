#!/usr/bin/python3
"""The paper's figures (Ghasemi et al. 2010, ICHE), redrawn from dcflow runs made by this script.

  bench/paper_figures.py [--les-grid 800x80] [--misc-grid GRID] [--sph-dx 0.0075] [--dam-les-grid 160x60] [--dam-sph-dx 0.002]
                         [--ranks 2] [--reuse] [--tag TAG] [-- extra dcflow options for every run]

  Fig. 2  dam-break surge front Z = x/a against T = t sqrt(2g/a): SPH and LES against Martin & Moyce (1952)
  Fig. 4  density of the immiscible lock exchange, LES and SPH side by side, at t/t0 = 1.7, 2.7, 3.7, 4.7, 6.6, 8.6
  Fig. 5  front position x/H against t/t0 for LES and SPH, with the largest LES-SPH difference (paper: ~8 %)
  Fig. 6  the miscible LES at t/t0 = 3.7 and 6.6, with its Kelvin-Helmholtz billows

Runs go to out/paper[_TAG]/<name> (--reuse keeps a run whose summary.json says it finished), figures and the
table to bench/results/paper_fig{2,4,5,6}[_TAG].png and paper_figures[_TAG].md. The paper's own set-up is
--les-grid 1500x300 (methods/les_paper.opts's grid) and --sph-dx 0.0075 (its ~10 800 particles with the walls).
"""
import argparse, csv, json, os

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from benchlib import ROOT, dam_front, front_distances, interp, machine, martin_moyce, parse, results_path  # noqa: E402
from benchlib import run_or_reuse  # noqa: E402

OPTS = os.path.join(ROOT, "petsc_options")
FIG4_TIMES = [1.7, 2.7, 3.7, 4.7, 6.6, 8.6]  # t/t0 of the paper's Fig. 4
FIG6_TIMES = [3.7, 6.6]  # t/t0 of the paper's Fig. 6
T0 = 1.2055  # t0 = sqrt(H / g') of lock_exchange.opts (H = 0.2 m, g' = 0.1376 m/s^2): summary.json's scales


def run(name, opts, out_root, ranks, reuse, extra):
    return run_or_reuse(name, opts, out_root, ranks, reuse, extra, "paper")


def diag(out):
    rows = list(csv.DictReader(open(os.path.join(out, "diagnostics.csv"))))
    return {k: np.array([float(r[k]) for r in rows]) for k in ("t", "t_over_t0", "front_x", "nose_x")}


def summary(out):
    return json.load(open(os.path.join(out, "summary.json")))


def snapshots(out):
    rows = list(csv.DictReader(open(os.path.join(out, "snapshots.csv"))))
    return [(float(r["t_over_t0"]), os.path.join(out, r["file"])) for r in rows]


def nearest(snaps, want):
    return min(snaps, key=lambda s: abs(s[0] - want))


def draw_density(ax, path, lx, ly, vmin, vmax):
    with h5py.File(path, "r") as f:
        if "particles" in f:
            g = f["particles"]
            x, y, rho, kind = (np.ravel(g[k][()]) for k in ("x", "y", "rho", "kind"))
            m = kind == 0
            return ax.scatter(x[m], y[m], c=rho[m], s=2.0, cmap="viridis", vmin=vmin, vmax=vmax, linewidths=0)
        rho = np.squeeze(f["rho"][()])
    return ax.imshow(rho, origin="lower", extent=(0, lx, 0, ly), cmap="viridis", vmin=vmin, vmax=vmax,
                     interpolation="nearest", aspect="auto")


def density_panel(ax, snaps, want, lx, ly, title, fontsize):
    """The snapshot nearest to t/t0 = want in ax, titled "TITLE, t/t0 = ..."; returns the mappable."""
    tt, path = nearest(snaps, want)
    im = draw_density(ax, path, lx, ly, 998.0, 1012.0)
    ax.set_xlim(0, lx)
    ax.set_ylim(0, ly)
    ax.set_title(f"{title}, t/t0 = {tt:.2f}", fontsize=fontsize)
    ax.tick_params(labelsize=7)
    return im


def mm_front():
    ref = martin_moyce()
    return np.array([t for t, _ in ref]), np.array([z for _, z in ref])


def dam_error(out):
    """Mean relative error in Z over the tabulated T before the front is one column width short of the far wall
    (tests/validation/check_dam_break.py's rule)."""
    T, Z, zmax = dam_front(summary(out), list(csv.DictReader(open(os.path.join(out, "diagnostics.csv")))))
    T, Z = np.array(T), np.array(Z)
    errs = [abs(e) for _, e in front_distances(T, Z, zmax, martin_moyce())]
    return T, Z, float(np.mean(errs)) if errs else float("nan"), len(errs)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--les-grid", default="800x80")
    ap.add_argument("--misc-grid", default=None, help="grid of the miscible LES (Fig. 6); default --les-grid")
    ap.add_argument("--sph-dx", type=float, default=0.0075)
    ap.add_argument("--dam-les-grid", default="160x60")
    ap.add_argument("--dam-sph-dx", type=float, default=0.002)
    ap.add_argument("--ranks", type=int, default=2)
    ap.add_argument("--reuse", action="store_true", help="keep finished runs in out/paper[_TAG]")
    ap.add_argument("--tag", default="")
    a, extra, argv = parse(ap)
    out_root = os.path.join(ROOT, "out", "paper" + ("_" + a.tag if a.tag else ""))
    nx, ny = (int(v) for v in a.les_grid.split("x"))
    dnx, dny = (int(v) for v in a.dam_les_grid.split("x"))
    a.misc_grid = a.misc_grid or a.les_grid
    mnx, mny = (int(v) for v in a.misc_grid.split("x"))
    t_end = 8.8 * T0
    every = ["-output_every", f"{0.1 * T0:.6g}"]
    les = ["-options_file", f"{OPTS}/methods/les.opts", "-les_nx", str(nx), "-les_ny", str(ny)]
    sph = ["-options_file", f"{OPTS}/methods/sph.opts", "-sph_dx", str(a.sph_dx)]
    lock = ["-options_file", f"{OPTS}/scenes/lock_exchange.opts", "-t_end", f"{t_end:.6g}"] + every
    misc = ["-options_file", f"{OPTS}/scenes/lock_exchange_miscible.opts", "-t_end", f"{t_end:.6g}"] + every
    dam = ["-options_file", f"{OPTS}/scenes/dam_break.opts"]
    runs = {
        "lock_les": run("lock_les", lock + les, out_root, a.ranks, a.reuse, extra),
        "lock_sph": run("lock_sph", lock + sph, out_root, a.ranks, a.reuse, extra),
        "misc_les": run("misc_les", misc + les[:2] + ["-les_nx", str(mnx), "-les_ny", str(mny)], out_root, a.ranks,
                        a.reuse, extra),
        "dam_les": run("dam_les", dam + ["-options_file", f"{OPTS}/methods/les.opts", "-les_nx", str(dnx),
                                         "-les_ny", str(dny)], out_root, a.ranks, a.reuse, extra),
        "dam_sph": run("dam_sph", dam + sph[:2] + ["-sph_dx", str(a.dam_sph_dx), "-ambient_rho", "0"], out_root,
                       a.ranks, a.reuse, extra),
        "dam_sph_fs": run("dam_sph_fs", dam + sph[:2] + ["-options_file", f"{OPTS}/methods/sph_free_surface.opts",
                                                          "-sph_dx", str(a.dam_sph_dx), "-ambient_rho", "0"],
                          out_root, a.ranks, a.reuse, extra),
    }
    S = {k: summary(v) for k, v in runs.items()}
    head = f"Machine: {machine()}; {S['lock_les'].get('petsc_version', '?')}; {a.ranks} ranks"
    tag = a.tag
    lines = [head, "", f"Command: `bench/paper_figures.py {' '.join(argv)}`", ""]

    # Fig. 2: the dam break.
    fig, ax = plt.subplots(figsize=(6, 4.2), layout="constrained")
    Tm, Zm = mm_front()
    ax.plot(Tm, Zm, "ks", ms=5, mfc="none", label="Martin & Moyce (1952)")
    lines += ["## Fig. 2: dam-break front against Martin & Moyce (1952)", "",
              "| method | resolution | mean error in Z | points | wall [s] |", "|---|---|---|---|---|"]
    for key, lab, res in (("dam_sph", "ISPH", f"dx = {a.dam_sph_dx * 1e3:g} mm ({S['dam_sph'].get('particles')} particles)"),
                          ("dam_sph_fs", "ISPH (sph_free_surface.opts)", f"dx = {a.dam_sph_dx * 1e3:g} mm"),
                          ("dam_les", "VOF-LES", f"{a.dam_les_grid} cells")):
        T, Z, err, npts = dam_error(runs[key])
        ax.plot(T, Z, "-", lw=1.5, label=f"dcflow {lab}, {res}: {100 * err:.1f} %")
        lines.append(f"| {lab} | {res} | {100 * err:.1f} % | {npts} | {S[key]['wall_s']:.1f} |")
    ax.set_xlabel(r"$T = t\,\sqrt{2g/a}$")
    ax.set_ylabel(r"$Z = x_{front}/a$")
    ax.set_xlim(0, 4.0)
    ax.set_ylim(0.5, 6.5)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title("Fig. 2: dam break, surge front", fontsize=10)
    fig.savefig(results_path("paper_fig2", tag) + ".png", dpi=130)
    plt.close(fig)

    # Fig. 4: density, LES | SPH.
    lx, ly = S["lock_les"]["domain"]["lx"], S["lock_les"]["domain"]["ly"]
    fig, axes = plt.subplots(len(FIG4_TIMES), 2, figsize=(12, 1.25 * len(FIG4_TIMES) + 0.8), sharex=True,
                             sharey=True, layout="constrained")
    for col, key, lab in ((0, "lock_les", f"VOF-LES {a.les_grid}"),
                          (1, "lock_sph", f"ISPH dx = {a.sph_dx * 1e3:g} mm ({S['lock_sph'].get('particles')} particles)")):
        snaps = snapshots(runs[key])
        for row, want in enumerate(FIG4_TIMES):
            im = density_panel(axes[row, col], snaps, want, lx, ly, lab, 8)
    fig.colorbar(im, ax=axes, label=r"$\rho$ [kg m$^{-3}$]", shrink=0.6)
    fig.suptitle("Fig. 4: immiscible lock exchange, density (1012 / 998 kg/m$^3$, g = 9.81)", fontsize=10)
    fig.savefig(results_path("paper_fig4", tag) + ".png", dpi=110)
    plt.close(fig)

    # Fig. 5: front position, and the largest LES-SPH difference over t/t0 in [1, 8.6].
    H = S["lock_les"]["scales"]["H"]
    dl, ds = diag(runs["lock_les"]), diag(runs["lock_sph"])
    grid = np.linspace(1.0, 8.6, 200)

    def rel_diff(col):
        xl = np.array([interp(dl["t_over_t0"], dl[col], g) for g in grid])
        xs = np.array([interp(ds["t_over_t0"], ds[col], g) for g in grid])
        rel = np.abs(xs - xl) / xl
        return rel, int(np.argmax(rel))

    rel, k = rel_diff("front_x")
    reln, kn = rel_diff("nose_x")
    fig, ax = plt.subplots(figsize=(6.5, 4.2), layout="constrained")
    ax.plot(dl["t_over_t0"], dl["nose_x"] / H, "-", color="C0",
            label=f"VOF-LES {a.les_grid}, nose (Fr {S['lock_les'].get('nose_fr', float('nan')):.3f})")
    ax.plot(ds["t_over_t0"], ds["nose_x"] / H, "--", color="C1",
            label=f"ISPH dx = {a.sph_dx * 1e3:g} mm, nose (Fr {S['lock_sph'].get('nose_fr', float('nan')):.3f})")
    ax.plot(dl["t_over_t0"], dl["front_x"] / H, ":", color="C0", lw=0.8,
            label=f"VOF-LES {a.les_grid}, bottom cell row")
    ax.text(0.97, 0.04, f"largest ISPH-LES nose difference over t/t0 in [1, 8.6]:\n{100 * reln[kn]:.1f} % at t/t0 = "
            f"{grid[kn]:.1f} (bottom row: {100 * rel[k]:.1f} %)", transform=ax.transAxes, ha="right", va="bottom",
            fontsize=8)
    ax.set_xlabel("t / t0")
    ax.set_ylabel("x_front / H")
    ax.set_xlim(0, 8.8)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper left")
    ax.set_title("Fig. 5: lock exchange, front position (paper: LES and SPH within ~8 %)", fontsize=10)
    fig.savefig(results_path("paper_fig5", tag) + ".png", dpi=130)
    plt.close(fig)
    lines += ["", "## Fig. 4 and 5: immiscible lock exchange, LES and SPH", "",
              "| method | resolution | Fr (bottom row) | Fr (nose) | x_nose/H at t/t0 = 8.6 | wall [s] |", "|---|---|---|---|---|---|"]
    for key, lab, res in (("lock_les", "VOF-LES", a.les_grid), ("lock_sph", "ISPH", f"dx = {a.sph_dx * 1e3:g} mm")):
        d = dl if key == "lock_les" else ds
        lines.append(f"| {lab} | {res} | {S[key].get('front_fr', float('nan')):.4f} | "
                     f"{S[key].get('nose_fr', float('nan')):.4f} | {interp(d['t_over_t0'], d['nose_x'], 8.6) / H:.3f} | "
                     f"{S[key]['wall_s']:.1f} |")
    lines += ["", f"Largest ISPH-LES difference of the nose (the foremost dense point) over t/t0 in [1, 8.6]: "
              f"**{100 * reln[kn]:.1f} %** at t/t0 = {grid[kn]:.2f} (mean {100 * np.mean(reln):.1f} %); the paper: about "
              f"8 %. On the bottom-row front (docs/design.md's front_x): {100 * rel[k]:.1f} % at t/t0 = {grid[k]:.2f}; the "
              f"LES's bottom cell row lags and jumps once the no-slip floor lifts the nose above it, the more the "
              f"thinner the row (its Fr is then not a front speed)."]

    # Fig. 6: the miscible LES.
    snaps = snapshots(runs["misc_les"])
    fig, axes = plt.subplots(len(FIG6_TIMES), 1, figsize=(10, 1.6 * len(FIG6_TIMES) + 0.6), sharex=True,
                             layout="constrained")
    for ax, want in zip(np.atleast_1d(axes), FIG6_TIMES):
        im = density_panel(ax, snaps, want, lx, ly, f"miscible VOF-LES {a.misc_grid}", 9)
    fig.colorbar(im, ax=axes, label=r"$\rho$ [kg m$^{-3}$]", shrink=0.8)
    fig.suptitle("Fig. 6: miscible lock exchange, Kelvin-Helmholtz billows", fontsize=10)
    fig.savefig(results_path("paper_fig6", tag) + ".png", dpi=120)
    plt.close(fig)
    lines += ["", f"## Fig. 6: miscible lock exchange (LES {a.misc_grid})", "",
              f"Fr (bottom row) {S['misc_les'].get('front_fr', float('nan')):.4f}, nose "
              f"{S['misc_les'].get('nose_fr', float('nan')):.4f}, wall {S['misc_les']['wall_s']:.1f} s."]
    with open(results_path("paper_figures", tag) + ".md", "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
