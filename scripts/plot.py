#!/usr/bin/python3
"""Post-process a dcflow run directory (or several, side by side) into PNG figures.

Usage:
    plot.py OUTDIR [--froude FR]... [--reference CSV] [--compare DIR]...
                   [--times LIST] [--out DIR] [--only front|density|diagnostics]

OUTDIR must hold summary.json, diagnostics.csv and (optionally) snapshots.csv
plus the HDF5 snapshots it lists.  Figures written (into OUTDIR, or --out DIR;
with --compare into a folder of their own, compare-RUN-OTHER..., beside OUTDIR):

  front.png        front position vs time, nondimensional when scales exist:
                   front_x/H vs t/t0 (lock exchange) or Z = front_x/a vs
                   T = t*T_scale (dam break: scene contains "dam" or
                   scales.column_width is set).  --froude adds the line
                   x = x_lock + Fr*sqrt(g'H)*t, --reference adds a two-column
                   CSV (already nondimensional, '#' comments then a header),
                   every --compare run is overlaid.
  density.png      up to 6 snapshots of rho (grid: image; particles: discs of
                   the particle spacing -sph_dx, fluid particles only), at
                   --times (t/t0 values, nearest snapshot) or evenly spaced;
                   one column for thin domains (lx/ly >= 3), else two; with
                   --compare one column per run.  The colour scale runs from
                   the ambient to the dense density (-ambient_rho, -dense_rho
                   of summary.json's options; 0 for a void ambient), the same
                   in every panel.
  diagnostics.png  kinetic energy, relative dense-mass change, dt and PPE
                   iterations against t, every run overlaid.

Examples:
    plot.py out/lock_exchange-les --froude 0.45 --froude 0.5 --times 0,2,4,6,8,10
    plot.py out/dam_break-les --reference tests/data/martin_moyce_1952_n2_2_front.csv \
            --compare out/dam_break-sph

Needs Debian's python3 with numpy, matplotlib and h5py.  Exit status 2 on a
missing OUTDIR, diagnostics.csv or reference file.
"""
import argparse
import csv
import json
import os
import sys

import h5py
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

MAX_PANELS = 6


def die(msg):
    print(f"plot: error: {msg}", file=sys.stderr)
    sys.exit(2)


def note(msg):
    print(f"plot: note: {msg}", file=sys.stderr)


def read_table(path):
    """Read a CSV with a header row into {name: array}; numeric columns as
    float (blank/unparsable -> nan), anything else as str."""
    with open(path, newline="") as fh:
        rows = [r for r in csv.reader(fh) if r and not r[0].lstrip().startswith("#")]
    if not rows:
        return {}
    names = [h.strip() for h in rows[0]]
    cols = {}
    for k, name in enumerate(names):
        vals = [r[k].strip() if k < len(r) else "" for r in rows[1:]]
        try:
            cols[name] = np.array([float(v) if v else np.nan for v in vals])
        except ValueError:
            cols[name] = np.array(vals, dtype=str)
    return cols


class Run:
    """One output directory: summary, diagnostics and snapshot list."""

    def __init__(self, outdir):
        if not os.path.isdir(outdir):
            die(f"output directory not found: {outdir}")
        self.dir = outdir
        self.name = os.path.basename(os.path.normpath(outdir))
        dpath = os.path.join(outdir, "diagnostics.csv")
        if not os.path.isfile(dpath):
            die(f"diagnostics.csv not found in {outdir}")
        self.summary = {}
        spath = os.path.join(outdir, "summary.json")
        if os.path.isfile(spath):
            try:
                with open(spath) as fh:
                    self.summary = json.load(fh) or {}
            except (OSError, ValueError) as exc:
                note(f"cannot read {spath}: {exc}")
        else:
            note(f"no summary.json in {outdir}; plotting in dimensional units")
        self.diag = read_table(dpath)
        if "t" not in self.diag or len(self.diag["t"]) == 0:
            die(f"{dpath} has no rows or no 't' column")
        snap = os.path.join(outdir, "snapshots.csv")
        self.snaps = read_table(snap) if os.path.isfile(snap) else {}
        self.scales = self.summary.get("scales") or {}
        self.domain = self.summary.get("domain") or {}
        self.scene = str(self.summary.get("scene", "?"))
        self.method = str(self.summary.get("method", "?"))

    def scale(self, key):
        v = self.scales.get(key)
        return float(v) if isinstance(v, (int, float)) and v > 0 else None

    def is_dam_break(self):
        return "dam" in self.scene.lower() or self.scales.get("column_width") is not None

    def axes_transform(self, dam):
        """Return (tfun, xfun, tlabel, xlabel) mapping seconds/metres to the
        plotting units (nondimensional where the scales allow)."""
        if dam:
            ts, xs = self.scale("T_scale"), self.scale("column_width")
            tl = ("T = t T_scale", lambda t: t * ts) if ts else ("t [s]", lambda t: t)
            xl = ("Z = x_front / a", lambda x: x / xs) if xs else ("x_front [m]", lambda x: x)
        else:
            t0, h = self.scale("t0"), self.scale("H")
            tl = ("t / t0", lambda t: t / t0) if t0 else ("t [s]", lambda t: t)
            xl = ("x_front / H", lambda x: x / h) if h else ("x_front [m]", lambda x: x)
        return tl[1], xl[1], tl[0], xl[0]

    def option(self, name):
        """A number from summary.json's options (-name), or None."""
        try:
            return float((self.summary.get("options") or {}).get("-" + name))
        except (TypeError, ValueError):
            return None

    def rho_range(self):
        """(ambient, dense) density [kg/m^3] from the options, or None (a void ambient: 0)."""
        lo, hi = self.option("ambient_rho"), self.option("dense_rho")
        if lo is None or hi is None or not hi > lo:
            return None
        return lo, hi

    def spacing(self):
        """The ISPH's initial particle spacing [m], or None."""
        v = self.summary.get("sph_dx")
        return float(v) if isinstance(v, (int, float)) and v > 0 else self.option("sph_dx")

    def t_over_t0(self, t):
        t0 = self.scale("t0")
        return t / t0 if t0 else np.full_like(t, np.nan)


def plot_front(run, args, outdir):
    dam = run.is_dam_break()
    tfun, xfun, tlabel, xlabel = run.axes_transform(dam)
    t, x = run.diag["t"], run.diag.get("front_x")
    if x is None or not np.any(np.isfinite(x)):
        note("no front_x data; skipping front.png")
        return
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.plot(tfun(t), xfun(x), "-", lw=2, marker="o" if len(t) < 3 else None,
            label=f"{run.method} {run.scene} ({run.name})")

    for other in args.compare_runs:
        cdir = other.dir
        cx = other.diag.get("front_x")
        if cx is None:
            note(f"{cdir}: no front_x column; not overlaid")
            continue
        ct, cxf, ctl, cxl = other.axes_transform(dam)
        if (ctl, cxl) != (tlabel, xlabel):
            note(f"{cdir}: scales differ from {run.dir} ({ctl}, {cxl}); overlay is not comparable")
        ax.plot(ct(other.diag["t"]), cxf(cx), "--", lw=1.5,
                label=f"{other.method} {other.scene} ({other.name})")

    gp, h = run.scale("gprime"), run.scale("H")
    if args.froude:
        if gp and h:
            x_lock = x[np.isfinite(x)][0]
            tt = np.linspace(t[0], t[-1], 100)
            for fr in args.froude:
                ax.plot(tfun(tt), xfun(x_lock + fr * np.sqrt(gp * h) * tt), ":", lw=1.8,
                        zorder=3, label=f"Fr = {fr:g}")
        else:
            note("summary.json lacks scales.gprime/H; --froude lines skipped")

    if args.reference:
        ref = read_table(args.reference)
        cols = [c for c in ref.values() if c.dtype.kind == "f"]
        if len(cols) < 2:
            die(f"reference file {args.reference} needs two numeric columns")
        ax.plot(cols[0], cols[1], "ko", ms=4, mfc="none",
                label=os.path.basename(args.reference))

    fr_fit = run.summary.get("front_fr")
    title = f"{run.scene} ({run.method})"
    if isinstance(fr_fit, (int, float)):
        title += f", fitted Fr = {fr_fit:.3f}"
    ax.set(xlabel=tlabel, ylabel=xlabel, title=title)
    ax.grid(True, alpha=0.4)
    ax.legend(fontsize=8)
    fig.tight_layout()
    save(fig, outdir, "front.png")


def pick_snapshots(run, times):
    """Indices into snapshots.csv rows: nearest to each requested t/t0, or
    up to MAX_PANELS evenly spaced ones including the last."""
    n = len(run.snaps["file"])
    if times:
        tt0 = run.snaps.get("t_over_t0")
        if tt0 is None or not np.any(np.isfinite(tt0)):
            tt0 = run.t_over_t0(run.snaps["t"])
        if not np.any(np.isfinite(tt0)):
            die("--times needs t_over_t0 in snapshots.csv or scales.t0 in summary.json")
        if len(times) > MAX_PANELS:
            note(f"only the first {MAX_PANELS} of --times are used")
        idx = []
        for want in times[:MAX_PANELS]:
            k = int(np.nanargmin(np.abs(tt0 - want)))
            if k not in idx:
                idx.append(k)
        return idx
    return sorted(set(np.linspace(0, n - 1, min(MAX_PANELS, n)).round().astype(int)))


def load_snapshot(path):
    """Return ('grid', rho2d) or ('particles', (x, y, rho)) (fluid particles only), or None."""
    try:
        with h5py.File(path, "r") as f:
            if "particles" in f:
                g = f["particles"]
                x, y, rho = (np.ravel(g[k][()]) for k in ("x", "y", "rho"))
                if "kind" in g:  # 0 fluid, 1-4 wall particles (the dataset's legend)
                    fluid = np.ravel(g["kind"][()]) == 0
                    x, y, rho = x[fluid], y[fluid], rho[fluid]
                return "particles", (x, y, rho)
            rho = np.squeeze(f["rho"][()])
    except (OSError, KeyError) as exc:
        note(f"cannot read {path}: {exc}")
        return None
    if rho.ndim == 3:  # a 3D grid (nz, ny, nx): the spanwise (z) average, what the 2D figures compare with
        rho = rho.mean(axis=0)
    if rho.ndim != 2:
        note(f"{path}: rho has shape {rho.shape}, expected (ny, nx) or (nz, ny, nx)")
        return None
    return "grid", rho


def density_panels(run, args):
    """[(snapshot index, data)] of the snapshots drawn for run."""
    if "file" not in run.snaps or len(run.snaps["file"]) == 0:
        return []
    panels = []
    for k in pick_snapshots(run, args.times):
        data = load_snapshot(os.path.join(run.dir, run.snaps["file"][k]))
        if data is not None:
            panels.append((k, data))
    return panels


def draw_particles(ax, x, y, rho, dx, cmap, norm):
    """Particles as discs of diameter dx in data units (a scatter in points gives moire at a fixed size)."""
    from matplotlib.collections import EllipseCollection
    coll = EllipseCollection(dx, dx, 0.0, units="xy", offsets=np.column_stack([x, y]),
                             offset_transform=ax.transData, cmap=cmap, norm=norm, linewidths=0)
    coll.set_array(rho)
    ax.add_collection(coll)
    return coll


def plot_density(runs, args, outdir):
    """One column per run when comparing (rows: its snapshots), else one run in 1 or 2 columns."""
    drawn = [(run, density_panels(run, args)) for run in runs]
    drawn = [(run, panels) for run, panels in drawn if panels]
    if not drawn:
        note("no readable snapshots; skipping density.png")
        return
    run = drawn[0][0]
    lx, ly = run.domain.get("lx"), run.domain.get("ly")
    if not (lx and ly):  # fall back to cell units / particle bounds
        kind, d = drawn[0][1][0][1]
        if kind == "grid":
            ly, lx = d.shape
        else:
            lx, ly = float(np.max(d[0])), float(np.max(d[1]))
        note("summary.json lacks domain.lx/ly; extent guessed")
    for r, panels in drawn:
        for k, (kind, d) in panels:
            if kind == "grid":
                ny, nx = d.shape
                cell_aspect = (lx / nx) / (ly / ny)
                if not 0.25 < cell_aspect < 4:
                    note(f"{r.snaps['file'][k]}: cells are {cell_aspect:.2g}:1 (dx:dy) "
                         f"for shape {d.shape} in {lx}x{ly}; is rho really (ny, nx)?")
                    break
    # The colour scale: ambient to dense density (the same in every panel and run), else the data's range.
    ranges = [r.rho_range() for r, _ in drawn]
    if all(ranges):
        vmin, vmax = min(lo for lo, _ in ranges), max(hi for _, hi in ranges)
    else:
        vals = np.concatenate([np.ravel(d if kind == "grid" else d[2])
                               for _, panels in drawn for _, (kind, d) in panels])
        vmin, vmax = float(np.nanmin(vals)), float(np.nanmax(vals))
        note("summary.json lacks -dense_rho/-ambient_rho; colour scale from the data")
        if not vmax > vmin:  # one fluid: no range in the data either
            vmin = 0.0 if vmax > 0 else vmax - 1.0
    norm = matplotlib.colors.Normalize(vmin=vmin, vmax=vmax)
    cmap = plt.get_cmap("viridis")

    # Size from the physical aspect: thin domains (lock exchange) get one
    # column ~8.5 in wide; squarer ones (dam-break tank) a 2-column grid.
    if len(drawn) > 1:
        ncol, nrow = len(drawn), max(len(p) for _, p in drawn)
        cells = [[(r, p[i]) if i < len(p) else None for r, p in drawn] for i in range(nrow)]
    else:
        panels = drawn[0][1]
        n = len(panels)
        ncol = 1 if lx / ly >= 3 or n == 1 else 2
        nrow = -(-n // ncol)
        flat = [(run, q) for q in panels] + [None] * (nrow * ncol - n)
        cells = [flat[i * ncol:(i + 1) * ncol] for i in range(nrow)]
    pw = 8.5 / ncol if len(drawn) == 1 else min(8.5, 16.0 / ncol)
    ph = lambda w: w * ly / lx + 0.45  # noqa: E731  panel height incl. title
    while nrow * ph(pw) > 14 and pw > 2:
        pw -= 0.25
    fig, axes = plt.subplots(nrow, ncol, figsize=(ncol * pw + 1.5, nrow * ph(pw) + 0.6),
                             sharex=True, sharey=True, squeeze=False, layout="constrained")
    used = []
    for i in range(nrow):
        for j in range(ncol):
            ax, c = axes[i][j], cells[i][j]
            if c is None:
                ax.set_axis_off()
                continue
            r, (k, (kind, d)) = c
            used.append(ax)
            if kind == "grid":
                ax.imshow(d, origin="lower", extent=(0, lx, 0, ly), cmap=cmap, norm=norm,
                          interpolation="nearest")
            else:
                dx = r.spacing() or float(np.sqrt(lx * ly / max(len(d[0]), 1)))
                draw_particles(ax, d[0], d[1], d[2], dx, cmap, norm)
                ax.set_xlim(0, lx)
                ax.set_ylim(0, ly)
            ax.set_aspect("equal")
            t = r.snaps["t"][k]
            tt0 = r.snaps.get("t_over_t0", r.t_over_t0(r.snaps["t"]))[k]
            head = f"{r.method} ({r.name}): " if len(drawn) > 1 else ""
            ax.set_title(f"{head}t = {t:.3g} s,  t/t0 = {tt0:.3g}", fontsize=9)
            ax.tick_params(labelsize=8)
            if j == 0:
                ax.set_ylabel("y [m]")
            if i == nrow - 1 or cells[i + 1][j] is None:
                ax.set_xlabel("x [m]")
                ax.tick_params(labelbottom=True)
    sm = matplotlib.cm.ScalarMappable(norm=norm, cmap=cmap)
    fig.colorbar(sm, ax=used, label=r"$\rho$ [kg m$^{-3}$]", shrink=min(1.0, 3.0 / nrow + 0.3))
    what = " vs ".join(f"{r.method}" for r, _ in drawn)
    fig.suptitle(f"{run.scene} ({what}): density", fontsize=11)
    save(fig, outdir, "density.png")


def plot_diagnostics(runs, outdir):
    fig, axes = plt.subplots(2, 2, figsize=(10, 6.5), sharex=True)
    labels = [("kinetic_energy", "kinetic energy"), ("mass_dense", "mass_dense / mass_dense[0] - 1"),
              ("dt", "dt [s]"), ("ppe_iterations", "PPE iterations")]
    for ax, (name, label) in zip(axes.ravel(), labels):
        drawn = 0
        for run in runs:
            d, t = run.diag, run.diag["t"]
            y = d.get(name)
            if name == "mass_dense" and y is not None:
                y = y / y[0] - 1.0 if np.isfinite(y[0]) and y[0] != 0 else None
            if y is None or not np.any(np.isfinite(y)):
                continue
            ax.plot(t, y, "-", lw=1.2, label=f"{run.method} ({run.name})" if len(runs) > 1 else None)
            drawn += 1
        if not drawn:
            ax.text(0.5, 0.5, f"no {name} data", ha="center", va="center",
                    transform=ax.transAxes, color="gray")
        elif len(runs) > 1:
            ax.legend(fontsize=7)
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.4)
        ax.ticklabel_format(axis="y", style="sci", scilimits=(-3, 4), useOffset=False)
    for ax in axes[1]:
        ax.set_xlabel("t [s]")
    run = runs[0]
    bad = [f"{r.name}: exit_status {r.summary.get('exit_status')}" for r in runs
           if r.summary.get("exit_status") not in (0, None)]
    extra = f"  [{', '.join(bad)}: did not reach t_end]" if bad else ""
    what = " vs ".join(r.method for r in runs)
    fig.suptitle(f"{run.scene} ({what}): diagnostics{extra}", fontsize=11)
    fig.tight_layout()
    save(fig, outdir, "diagnostics.png")


def save(fig, outdir, name):
    path = os.path.join(outdir, name)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    print(f"plot: wrote {path}")


def parse_times(text):
    try:
        return [float(s) for s in text.split(",") if s.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected comma-separated numbers, got {text!r}")


def main(argv=None):
    p = argparse.ArgumentParser(prog="plot.py", description=__doc__.split("\n\n")[0],
                                epilog=__doc__.split("\n\n", 2)[2],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("outdir", metavar="OUTDIR", help="run output directory (holds summary.json, "
                   "diagnostics.csv, snapshots.csv)")
    p.add_argument("--froude", metavar="FR", type=float, action="append", default=[],
                   help="draw the reference front x_lock + FR*sqrt(g'H)*t (repeatable)")
    p.add_argument("--reference", metavar="CSV", help="reference front curve: '#' comments, "
                   "header, two nondimensional columns (e.g. T,Z of Martin & Moyce)")
    p.add_argument("--compare", metavar="DIR", action="append", default=[],
                   help="draw another run directory beside OUTDIR in every figure (repeatable); "
                   "the figures go to a folder of their own")
    p.add_argument("--times", metavar="LIST", type=parse_times,
                   help="comma-separated t/t0 values for density.png panels (nearest "
                   f"snapshot each, at most {MAX_PANELS}); default: evenly spaced")
    p.add_argument("--out", metavar="DIR", help="write PNGs here instead of OUTDIR")
    p.add_argument("--only", choices=("front", "density", "diagnostics"),
                   help="write just this figure")
    args = p.parse_args(argv)

    run = Run(args.outdir)
    args.compare_runs = [Run(d) for d in args.compare]
    if args.reference and not os.path.isfile(args.reference):
        die(f"reference file not found: {args.reference}")
    runs = [run] + args.compare_runs
    outdir = args.out or args.outdir
    if args.compare and not args.out:  # not over OUTDIR's own figures
        outdir = os.path.join(os.path.dirname(os.path.abspath(args.outdir)),
                              "compare-" + "-".join(r.name for r in runs))
    os.makedirs(outdir, exist_ok=True)
    if args.only in (None, "front"):
        plot_front(run, args, outdir)
    if args.only in (None, "density"):
        plot_density(runs, args, outdir)
    if args.only in (None, "diagnostics"):
        plot_diagnostics(runs, outdir)
    return 0


if __name__ == "__main__":
    sys.exit(main())
