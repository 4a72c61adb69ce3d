#!/usr/bin/python3
"""The paper's lock exchange to t/t0 = 15 under the ISPH with the explicit PPE at the paper's dt = 2e-5 s, against
the assembled PPE with the adaptive dt and a VOF-LES reference: the wall time and the front error of each (issue 4's
first point of "what accuracy costs in time").

  bench/lock_explicit.py [--explicit sph|paper|paper_literal|paper_variant] [--dx 0.0075] [--ranks 2]
                         [--les 800x80] [--t-end 18.1] [--tag NAME] [--seed DIR [DIR ...]] [--analyse-only]

The three runs (scenes/lock_exchange.opts, the real density ratio 1012/998 at g = 9.81; methods/sph.opts):
  assembled  the PPE by CG + BoomerAMG, adaptive dt (sph.opts)
  explicit   the paper's Jacobi iteration of eq. 7, 50 sweeps to rtol 1e-4, dt = 2e-5 s: ~900 000 steps, hours;
             --explicit sph (default): sph.opts with that PPE and dt (the solver choice alone); --explicit paper:
             methods/sph_paper.opts, the paper's ISPH at the real ratio (also a neighbour search every 50 steps,
             with the stratification's hydrostatic pressure out of the PPE and shifting), in its own folder and
             results (tag 'paper' unless --tag); --explicit paper_literal: with methods/sph_paper_literal.opts on
             top, the paper's ISPH as written (g on every particle, no shifting); --explicit paper_variant: the
             literal one with methods/sph_paper_variant.opts on top, the paper's own device (section 5-1: 7 times
             the density difference under g / 7, the same g'; tag 'paper_variant')
  les        methods/les.opts on --les, the reference of the nose history (as bench/accuracy_cost.py)
Both ISPH runs take the paper's eq. 7 / eq. 8 pair coupling (-sph_pair_density paper; at the ratio 1.014 the
pair-mean default differs from it by the ratio's 0.7 %).

The explicit run is resumable: it runs in segments bench/work/lock_explicit[_TAG]/explicit/seg00, seg01, ... with a
checkpoint every simulated second; stop it with Ctrl-C or SIGTERM (it writes a checkpoint and exits) and run the
same command again to continue from the newest checkpoint. --seed adopts run folders made by hand with the same
options (each continuing the one before by -restart) as the first segments; their options are checked, except the
end time: a seed that ended earlier than --t-end (a shorter run of the same set, e.g. --tag paper_t5) is continued
from its final checkpoint, so a longer run need not repeat the steps of a shorter one.

Errors: the mean relative error of the nose history against the LES for t > 1 s (accuracy_cost.py's measure), the
Froude number from the nose's slope over t/t0 in [2, end]. Wall time: the assembled and LES runs' own; the explicit
run's segments may include pauses, so its time is also given as its steps times the median ms per step over its
diagnostic intervals (a paused interval is an outlier the median ignores).
Writes bench/results/lock_explicit[_TAG].{csv,md,png}.
"""
import argparse, csv, json, os, signal, subprocess, sys
import numpy as np
from benchlib import DCFLOW, ENV, MPIEXEC, machine as machine_line, nose_error, results_path, write_csv

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
# The method files of each --explicit choice after sph (each choice the one before it plus one file).
PAPER_FILES = {"paper": ["sph_paper"], "paper_literal": ["sph_paper", "sph_paper_literal"],
               "paper_variant": ["sph_paper", "sph_paper_literal", "sph_paper_variant"]}
ap.add_argument("--explicit", choices=["sph"] + list(PAPER_FILES), default="sph")
ap.add_argument("--dx", default="0.0075")
ap.add_argument("--ranks", type=int, default=2)
ap.add_argument("--les", default="800x80")
ap.add_argument("--t-end", default="18.1", help="t/t0 = 15 at the scene's t0 = 1.206 s")
ap.add_argument("--tag", default="")
ap.add_argument("--seed", nargs="+", default=[])
ap.add_argument("--analyse-only", action="store_true", help="no runs: the table and plot from what is there")
a = ap.parse_args()
if a.explicit != "sph" and not a.tag:
    a.tag = a.explicit
OPT = os.path.join(root, "petsc_options")
work = os.path.join(root, "bench", "work", "lock_explicit" + (("_" + a.tag) if a.tag else ""))
segdir = os.path.join(work, "explicit")
os.makedirs(segdir, exist_ok=True)
SCENE = ["-options_file", f"{OPT}/scenes/lock_exchange.opts", "-t_end", a.t_end]
SPH = SCENE + ["-options_file", f"{OPT}/methods/sph.opts", "-sph_dx", a.dx, "-sph_pair_density", "paper"]
SEGMENT = ["-diagnostics_every", "0.01", "-output_every", "3", "-checkpoint_every", "1"]
if a.explicit == "sph":
    EXPLICIT = SPH + ["-sph_ppe", "explicit", "-sph_explicit_max_it", "50", "-sph_explicit_rtol", "1e-4", "-dt",
                      "2e-5"] + SEGMENT
else:  # sph_paper.opts sets the PPE, its sweeps, dt, the coupling, buoyancy, shifting and search interval itself
    files = [x for f in PAPER_FILES[a.explicit] for x in ("-options_file", f"{OPT}/methods/{f}.opts")]
    EXPLICIT = SCENE + files[:2] + ["-sph_dx", a.dx] + SEGMENT + files[2:]
nx, ny = a.les.split("x")
LES = SCENE + ["-options_file", f"{OPT}/methods/les.opts", "-les_nx", nx, "-les_ny", ny]
# Options that may differ between the segments of one run (where it writes, what it continues from).
# -t_end: a segment may end before --t-end (a seed from a shorter run); the run goes on until one reaches --t-end.
PER_SEGMENT = {"-output_dir", "-restart", "-log_view", "-checkpoint_every", "-diagnostics_every", "-output_every",
               "-t_end"}


def summary(d):
    p = os.path.join(d, "summary.json")
    return json.load(open(p)) if os.path.isfile(p) else None


def launch(opts, out):
    """Runs dcflow in the foreground; SIGINT / SIGTERM to this script reach the ranks, which checkpoint and exit."""
    cmd = MPIEXEC + ["-n", str(a.ranks), DCFLOW] + opts + ["-output_dir", out, "-output_overwrite"]
    print("bench:", " ".join(cmd), flush=True)
    p = subprocess.Popen(cmd, env=ENV, stdout=open(os.path.join(work, os.path.basename(out) + ".log"), "w"),
                         stderr=subprocess.STDOUT, start_new_session=True)
    stop = lambda sig, frame: os.killpg(p.pid, signal.SIGTERM)  # noqa: E731
    old = signal.signal(signal.SIGINT, stop), signal.signal(signal.SIGTERM, stop)
    rc = p.wait()
    signal.signal(signal.SIGINT, old[0]), signal.signal(signal.SIGTERM, old[1])
    return rc


def once(name, opts):
    out = os.path.join(work, name)
    s = summary(out)
    if s and s["exit_status"] == 0:
        return
    rc = launch(opts, out)
    if rc:
        sys.exit(f"bench: {name} failed with exit {rc} (see {out}.log)")


def check_seed(d, k):
    s = summary(d)
    if s is None:
        sys.exit(f"bench: --seed {d}: no summary.json there")
    mine = dict(zip(EXPLICIT[::2], EXPLICIT[1::2]))
    theirs = s["options"]  # what the options files set shows there too; compared where both name an option
    for key in (set(mine) & set(theirs)) - PER_SEGMENT:
        if str(theirs[key]) != str(mine[key]):
            sys.exit(f"bench: --seed {d}: option {key} {theirs[key]} differs from this script's {mine[key]}")
    for key in ("-sph_ppe", "-dt", "-sph_dx", "-sph_explicit_max_it", "-sph_explicit_rtol"):
        if key not in theirs:
            sys.exit(f"bench: --seed {d}: option {key} missing (the explicit run sets it)")
    if k > 0 and not theirs.get("-restart"):
        sys.exit(f"bench: --seed {d}: a later segment must continue the one before (-restart)")
    if float(s["t"]) > float(a.t_end) + 1e-9:
        sys.exit(f"bench: --seed {d}: it reached t = {s['t']}, past --t-end {a.t_end}")


def segments():
    return sorted(os.path.join(segdir, e) for e in os.listdir(segdir) if e.startswith("seg"))


if a.seed:
    if segments():
        sys.exit(f"bench: --seed: {segdir} already has segments")
    for k, d in enumerate(a.seed):
        check_seed(os.path.abspath(d), k)
        os.symlink(os.path.abspath(d), os.path.join(segdir, f"seg{k:02d}"))

if not a.analyse_only:
    once("assembled", SPH)
    once(f"les_{a.les}", LES)
    while True:
        segs = segments()
        last = segs[-1] if segs else None
        s = summary(last) if last else None
        if s and s["exit_status"] == 0 and float(s["t"]) >= float(a.t_end) - 1e-9:
            break
        # The newest checkpoint: of the last segment, else of the one before (a segment killed before writing one).
        ck = next((os.path.join(d, "checkpoint.h5") for d in reversed(segs)
                   if os.path.isfile(os.path.join(d, "checkpoint.h5"))), None)
        nxt = os.path.join(segdir, f"seg{len(segs):02d}")
        rc = launch(EXPLICIT + (["-restart", ck] if ck else []), nxt)
        # mpiexec may return 1 for ranks stopped by SIGTERM; dcflow's own status (143) is in the summary
        if rc == 143 or (rc and (summary(nxt) or {}).get("exit_status") == 143):
            sys.exit(f"bench: explicit run stopped with a checkpoint in {nxt}; run the same command to continue")
        if rc:
            sys.exit(f"bench: explicit run failed with exit {rc} (see {work}/{os.path.basename(nxt)}.log)")


def history(dirs):
    """t, nose_x, step, wall_s joined over the segments (rows after a restart that repeat a time are skipped)."""
    t, x, st, w = [], [], [], []
    for d in dirs:
        p = os.path.join(d, "diagnostics.csv")
        if not os.path.isfile(p):
            continue
        for r in csv.DictReader(open(p)):
            if t and float(r["t"]) <= t[-1]:
                continue
            t.append(float(r["t"])), x.append(float(r["nose_x"])), st.append(int(r["step"]))
            w.append(float(r["wall_s"]))
    return np.array(t), np.array(x), np.array(st), np.array(w)


runs = {"assembled": [os.path.join(work, "assembled")], "explicit": segments(), "les": [os.path.join(work, f"les_{a.les}")]}
if not all(summary(d[-1]) for d in runs.values() if d):
    sys.exit("bench: nothing to analyse yet (a run has no summary.json)")
ref = summary(runs["les"][0])
t0, H = ref["scales"]["t0"], ref["scales"]["H"]
R = history(runs["les"])
rows, hist = [], {}
for name, dirs in runs.items():
    t, x, st, w = history(dirs)
    s = summary(dirs[-1])
    tt = t / t0
    m = tt >= 2
    fr = float(np.polyfit(tt[m], x[m] / H, 1)[0])
    steps = int(s["steps"])
    ds, dw = np.diff(st), np.diff(w)
    rate = float(np.median(dw[ds > 0] / ds[ds > 0]))  # s per step over the diagnostic intervals
    wall = float(s["wall_s"])
    rows.append({"run": name, "segments": len(dirs), "t_over_t0_end": float(tt[-1]), "steps": steps,
                 "dt": "2e-5" if name == "explicit" else "adaptive", "wall_s": wall,
                 "ms_per_step_median": 1e3 * rate, "wall_s_from_rate": rate * steps,
                 "nose_error_vs_les": nose_error(list(t), list(x), R[0], R[1]) if name != "les" else 0.0, "fr_nose": fr,
                 "nose_at_t0_10": float(np.interp(10 * t0, t, x)) if t[-1] >= 10 * t0 else float("nan")})
    hist[name] = (tt, x / H)

path = results_path("lock_explicit", a.tag)
machine = machine_line()
write_csv(path + ".csv", rows, [f"bench/lock_explicit.py, {machine}", f"ISPH dx {a.dx}, {a.ranks} ranks, LES {a.les}"])
with open(path + ".md", "w") as f:
    what = ("sph.opts with the paper PPE and dt" if a.explicit == "sph" else
            "methods/" + " + ".join(f + ".opts" for f in PAPER_FILES[a.explicit]))
    f.write(f"Machine: {machine}; ISPH dx = {a.dx} m, {a.ranks} ranks; reference VOF-LES {a.les}; t0 = {t0:.4g} s; "
            f"explicit run: {what}\n\n")
    f.write("| run | dt | t/t0 reached | steps | wall s | ms/step (median) | steps x median | nose error vs LES "
            "(t > 1 s) | Fr (nose, t/t0 >= 2) | nose x at t/t0 = 10 [m] |\n|---|---|---|---|---|---|---|---|---|---|\n")
    for r in rows:
        err = "reference" if r["run"] == "les" else f"{100 * r['nose_error_vs_les']:.2f} %"
        f.write(f"| {r['run']}{' (' + str(r['segments']) + ' segments)' if r['segments'] > 1 else ''} | {r['dt']} | "
                f"{r['t_over_t0_end']:.2f} | {r['steps']} | {r['wall_s']:.0f} | {r['ms_per_step_median']:.2f} | "
                f"{r['wall_s_from_rate']:.0f} | {err} | {r['fr_nose']:.4f} | {r['nose_at_t0_10']:.3f} |\n")
    if len(runs["explicit"]) > 1:
        f.write("\nThe explicit run's wall s sums its segments, pauses included; 'steps x median' is its cost on "
                "an idle machine.\n")
import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

fig, ax = plt.subplots(1, 2, figsize=(11, 4))
for r in rows:
    tt, xh = hist[r["run"]]
    ax[0].plot(tt, xh, label=f"{r['run']} (Fr {r['fr_nose']:.3f})")
    if r["run"] != "les":
        ax[1].plot(r["wall_s_from_rate"], 100 * r["nose_error_vs_les"], "o", label=r["run"])
        ax[1].annotate(f"{r['steps']} steps", (r["wall_s_from_rate"], 100 * r["nose_error_vs_les"]),
                       textcoords="offset points", xytext=(8, -4), ha="left")
ax[0].set(xlabel="t / t0", ylabel="nose x / H", title=f"lock exchange, ISPH dx {a.dx} m vs VOF-LES {a.les}")
ax[0].legend()
# A log time axis (the runs differ by orders of magnitude), a linear error axis from 0: the errors may lie within
# a fraction of a point, where a log axis prints overlapping tick labels.
ax[1].set_xscale("log")
xs = [r["wall_s_from_rate"] for r in rows if r["run"] != "les"]
ax[1].set_xlim(min(xs) / 2, max(xs) * 8)
ax[1].set_ylim(0, 1.3 * max([100 * r["nose_error_vs_les"] for r in rows if r["run"] != "les"] + [1.0]))
ax[1].set(xlabel="wall time on an idle machine [s]", ylabel="nose error vs LES [%]", title="what accuracy costs")
ax[1].legend()
fig.tight_layout()
fig.savefig(path + ".png", dpi=110)
print(f"bench: wrote {path}.csv, .md and .png")
print(open(path + ".md").read())
