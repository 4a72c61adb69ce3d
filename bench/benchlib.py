"""What the bench scripts share: the MPI launcher and its environment, the machine line, '--' splitting of the
command line, and linear interpolation of a time series."""
import os, platform, shlex, sys, time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# Set DCFLOW to bench another binary (a copy, so that a rebuild during a long bench does not change it).
DCFLOW = os.environ.get("DCFLOW", os.path.join(ROOT, "build", "dcflow"))
# Set MPIEXEC to run the same scripts on a cluster (e.g. "srun" or "mpiexec --hostfile hosts").
MPIEXEC = shlex.split(os.environ.get("MPIEXEC", "mpiexec -q --oversubscribe"))
ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")


def machine():
    cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
    return f"{cpu}, {os.cpu_count()} cores, {platform.node()}, {time.strftime('%Y-%m-%d')}"


def sph_speed_case(name, binary, dam_t=0.2, lock_t=6.0):
    """dcflow options of the ISPH's two speed cases, for the build `binary` under its own tree's petsc_options/
    (the binary's ../petsc_options, so each build runs its own defaults): "dam", the dam break at 20 000 fluid
    particles (dx 1 mm, void above) to dam_t; "lock", the paper's lock exchange at dx 7.5 mm to lock_t."""
    po = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(binary))), "petsc_options")
    if name == "dam":
        return ["-options_file", f"{po}/scenes/dam_break.opts", "-options_file", f"{po}/methods/sph.opts",
                "-ambient_rho", "0", "-sph_dx", "0.001", "-t_end", repr(dam_t)]
    return ["-options_file", f"{po}/scenes/lock_exchange.opts", "-options_file", f"{po}/methods/sph.opts",
            "-sph_dx", "0.0075", "-t_end", repr(lock_t)]


def parse(ap):
    """Parses the script's own arguments; what follows '--' is returned as extra dcflow options."""
    argv = sys.argv[1:]
    k = argv.index("--") if "--" in argv else len(argv)
    return ap.parse_args(argv[:k]), argv[k + 1:], argv


def interp(ts, xs, t):
    """x(t) by linear interpolation in the increasing series ts; None beyond its end."""
    for k in range(1, len(ts)):
        if ts[k] >= t:
            w = (t - ts[k - 1]) / (ts[k] - ts[k - 1])
            return xs[k - 1] + w * (xs[k] - xs[k - 1])
    return None


# Martin & Moyce (1952), the dam break's surge front for the column n^2 = 2 (tests/data, with its source lines).
MARTIN_MOYCE = os.path.join(ROOT, "tests", "data", "martin_moyce_1952_n2_2_front.csv")


def martin_moyce():
    """Martin & Moyce's tabulated front: [(T, Z)], T = t sqrt(2g/a), Z = x/a."""
    import csv
    rows = [l for l in open(MARTIN_MOYCE) if not l.startswith("#")]
    return [(float(r["T"]), float(r["Z"])) for r in csv.DictReader(rows)]


def dam_front(s, rows):
    """A dam-break run's front as T, Z (from its summary.json s and diagnostics rows), and the largest Z a
    comparison takes: one column width short of the far wall (tests/validation/check_dam_break.py's rule)."""
    a, ts, lx = s["scales"]["column_width"], s["scales"]["T_scale"], s["domain"]["lx"]
    return [float(r["t"]) * ts for r in rows], [float(r["front_x"]) / a for r in rows], lx / a - 1


def front_distances(T, Z, zmax, ref):
    """The relative distances (Z(t) - z) / z of the front (T, Z) from the points ref = [(t, z)] it covers while
    Z(t) <= zmax: [(t, distance)]."""
    d = []
    for t, z in ref:
        zs = interp(T, Z, t)
        if zs is not None and zs <= zmax:
            d.append((t, (zs - z) / z))
    return d


def nose_error(ts, xs, ref_ts, ref_xs, t_from=1.0):
    """The mean relative distance of a nose history (ts, xs) from a reference one at the reference's times after
    t_from that the history covers (the lock exchange's error measure); nan when it covers none."""
    e = [abs(interp(ts, xs, t) - x) / x for t, x in zip(ref_ts, ref_xs) if t > t_from and interp(ts, xs, t) is not None]
    return sum(e) / len(e) if e else float("nan")


def read_log_view(path):
    """-log_view's ascii_csv: {(stage, event): time in s of the slowest rank}."""
    import csv
    t = {}
    for r in csv.reader(open(path)):
        if len(r) < 5 or r[0] == "Stage Name":
            continue
        t[(r[0], r[1])] = max(t.get((r[0], r[1]), 0.0), float(r[4]))
    return t


def add_speedups(rows, group):
    """Speed-up and efficiency of every row against the fewest ranks of its group (rows with the same group(row));
    nan when the group ran on one rank count only."""
    for r in rows:
        same = [q for q in rows if group(q) == group(r)]
        base = min(same, key=lambda q: q["ranks"])
        single = len({q["ranks"] for q in same}) == 1
        r["speedup"] = float("nan") if single else base["s_per_step"] / r["s_per_step"] * base["ranks"]
        r["efficiency"] = r["speedup"] / r["ranks"]


def core_probe():
    """Per-core speed at this moment: a memory-streaming numpy loop pinned to each CPU in turn (taskset), best of
    three, in seconds. This VM's two vCPUs have differed by up to 40 % from minute to minute, which a 2-rank run
    pays in full; the benchmarks print this before and after their runs. '' when taskset is missing."""
    import shutil, subprocess
    if not shutil.which("taskset") or not hasattr(os, "sched_getaffinity"):
        return ""
    code = ("import time, numpy as np\na = np.ones(1 << 23)\nbest = 1e9\nfor _ in range(3):\n"
            "    t = time.perf_counter()\n    for _ in range(10): a += 1.0001\n"
            "    best = min(best, time.perf_counter() - t)\nprint(best)")
    out = []
    for c in sorted(os.sched_getaffinity(0)):
        p = subprocess.run(["taskset", "-c", str(c), sys.executable, "-c", code], capture_output=True, text=True)
        out.append(f"cpu{c} {float(p.stdout):.3f} s" if p.returncode == 0 else f"cpu{c} ?")
    return "core probe (numpy stream, best of 3): " + ", ".join(out)


def pinned_pair(cmds, logs):
    """The machine's own ceiling for a 2-rank speed-up, measured: two independent 1-rank runs started together,
    each pinned to one CPU (taskset, no mpiexec, as Open MPI binds a 2-rank run's ranks to a core each). cmds[i]
    is run i's dcflow command line (without a launcher), logs[i] its -log_view csv file.
    Returns the two runs' Step-stage times in seconds, or None when taskset is missing. The ceiling is then
    t1 / t_a + t1 / t_b for a 1-rank run alone taking t1: what two cores deliver together here, in units of one.
    On this VM it has been well below 2 (shared caches, memory bandwidth or SMT siblings), and no 2-rank run of
    any code beats it."""
    import shutil, subprocess
    cpus = sorted(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else []
    if not shutil.which("taskset") or len(cpus) < 2:
        return None
    procs = []
    for c, cmd in zip(cpus[:2], cmds):
        full = ["taskset", "-c", str(c)] + cmd
        print("bench:", " ".join(full), flush=True)
        procs.append(subprocess.Popen(full, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=ENV))
    outputs = [p.communicate()[0] for p in procs]
    for p, o in zip(procs, outputs):
        if p.returncode not in (0, 3):
            print(o[-2000:])
            sys.exit(f"bench: pinned run failed with exit {p.returncode}")
    return [read_log_view(log)[("Step", "summary")] for log in logs]


def ceiling_repetition(pairs, key, t1, steps, cmd_of, out_base):
    """One repetition of --ceiling: pinned_pair of cmd_of(out, log) into out_base + "_pinned0" / "_pinned1", their
    step times (over steps steps) appended to pairs[key] after t1, this repetition's 1-rank step time alone, and
    printed."""
    outs = [f"{out_base}_pinned{c}" for c in (0, 1)]
    logs = [o + "_log.csv" for o in outs]
    tp = pinned_pair([cmd_of(o, g) for o, g in zip(outs, logs)], logs)
    if tp:
        ta, tb = tp[0] / steps, tp[1] / steps
        pairs.setdefault(key, []).append((t1, ta, tb))
        print(f"  two 1-rank runs pinned at once: {ta * 1e3:.2f} / {tb * 1e3:.2f} ms/step, ceiling "
              f"{t1 / ta + t1 / tb:.2f}", flush=True)


def ceiling_text(reps, speedup):
    """Markdown on the measured ceiling of a 2-rank speed-up (pinned_pair): reps, per repetition the 1-rank step
    time alone and the two pinned runs' (as ceiling_repetition stores them); speedup, the 2-rank speed-up of the
    fastest runs. The ceiling compares like with like: the fastest 1-rank run alone against the fastest pinned run
    on each CPU."""
    per_rep = [t / ta + t / tb for t, ta, tb in reps]
    best = min(r[0] for r in reps) * (1 / min(r[1] for r in reps) + 1 / min(r[2] for r in reps))
    return (f" the machine's ceiling for a 2-rank speed-up, measured in the same window (`--ceiling`): two 1-rank "
            f"runs at once, each pinned to its own CPU, deliver **{best:.2f}** times the throughput of one run alone "
            f"(fastest runs; per repetition " + ", ".join(f"{c:.2f}" for c in per_rep) + "). The 2-rank speed-up "
            f"of the fastest runs, {speedup:.2f}, is {speedup / best:.2f} of it.\n")


def fastest_of(runs):
    """The fastest of repeated runs of one configuration (rows with s_per_step), with the number of runs, the
    median and the slowest step time added: on a shared VM the neighbours only ever add time."""
    times = sorted(r["s_per_step"] for r in runs)
    k = len(times) // 2
    best = dict(min(runs, key=lambda r: r["s_per_step"]))
    best["repeats"] = len(runs)
    best["s_per_step_median"] = times[k] if len(times) % 2 else 0.5 * (times[k - 1] + times[k])
    best["s_per_step_max"] = times[-1]
    return best


def add_median_speedups(rows, group):
    """Speed-up of every row's median step time against the fewest ranks of its group (after fastest_of)."""
    for r in rows:
        base = min((q for q in rows if group(q) == group(r)), key=lambda q: q["ranks"])
        r["speedup_median"] = base["s_per_step_median"] / r["s_per_step_median"] * base["ranks"]


def repeat_table(rows, label, key, repeats):
    """Markdown: each row's fastest, median and slowest step time and both speed-ups (after fastest_of); the
    first column is key(row), headed label."""
    out = (f"\nEach row above is the fastest of {repeats} interleaved runs (its split too); the median and the "
           f"slowest:\n\n| {label} | ranks | fastest ms/step | median | slowest | speed-up (fastest) | "
           "speed-up (median) |\n|---|---|---|---|---|---|---|\n")
    for r in rows:
        out += (f"| {key(r)} | {r['ranks']} | {1e3 * r['s_per_step']:.1f} | {1e3 * r['s_per_step_median']:.1f} | "
                f"{1e3 * r['s_per_step_max']:.1f} | {r['speedup']:.2f} | {r['speedup_median']:.2f} |\n")
    return out


def write_csv(path, rows, header, digits=4):
    """rows (dicts with the same keys) to path, after '# ' comment lines of header; floats to digits figures."""
    import csv
    with open(path, "w") as f:
        for line in header:
            f.write(f"# {line}\n")
        w = csv.DictWriter(f, list(rows[0].keys()))
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.{digits}g}" if isinstance(v, float) else v) for k, v in r.items()})


def run_timed(cmd, out, log):
    """Runs a dcflow command line (exit 0, or 3 at -max_steps) and returns its -log_view times (read_log_view of
    log), summary.json and diagnostics rows from the output folder out; exits the script when the run failed."""
    import csv, json, subprocess
    print("bench:", " ".join(cmd), flush=True)
    p = subprocess.run(cmd, capture_output=True, text=True, env=ENV)
    if p.returncode not in (0, 3):
        print(p.stdout[-2000:], p.stderr[-2000:])
        sys.exit(f"bench: run failed with exit {p.returncode}")
    s = json.load(open(os.path.join(out, "summary.json")))
    return read_log_view(log), s, list(csv.DictReader(open(os.path.join(out, "diagnostics.csv"))))


def run_or_reuse(name, opts, out_root, ranks, reuse, extra, who="bench"):
    """Runs dcflow on ranks with opts + extra into out_root/name and returns that folder; with reuse, a run whose
    summary.json says it finished is kept. Exits the script when the run failed."""
    import json, subprocess
    out = os.path.join(out_root, name)
    summ = os.path.join(out, "summary.json")
    if reuse and os.path.isfile(summ) and json.load(open(summ)).get("exit_status") == 0:
        print(f"{who}: reusing {out}", flush=True)
        return out
    cmd = MPIEXEC + ["-n", str(ranks), DCFLOW] + opts + extra + ["-output_dir", out, "-output_overwrite"]
    print(f"{who}:", " ".join(cmd), flush=True)
    p = subprocess.run(cmd, capture_output=True, text=True, env=ENV)
    if p.returncode != 0:
        print(p.stdout[-2000:], p.stderr[-2000:])
        sys.exit(f"{who}: run {name} failed with exit {p.returncode}")
    return out


def event_fractions(t, events, stage="Step"):
    """Each event's share of a stage's time, from read_log_view's table: {"frac_" + event: share}."""
    return {"frac_" + e: t.get((stage, e), 0.0) / t[(stage, "summary")] for e in events}


def results_path(name, tag=""):
    """bench/results/NAME[_TAG], without the extension; under $DCFLOW_BENCH_RESULTS instead where it is set (bench/run.py
    gathers the benchmarks it runs for bench/REPORT.md in bench/results/report)."""
    folder = os.environ.get("DCFLOW_BENCH_RESULTS") or os.path.join(ROOT, "bench", "results")
    os.makedirs(folder, exist_ok=True)
    return os.path.join(folder, name + (("_" + tag) if tag else ""))


def busy_cores(seconds=2.0):
    """How many cores the machine's other work keeps busy now: the non-idle share of /proc/stat's CPU time over
    `seconds`, times the core count (call it between runs: the bench's own runs are not running then)."""
    def sample():
        f = [float(x) for x in open("/proc/stat").readline().split()[1:]]
        return f[3] + f[4], sum(f)  # idle + iowait, all
    i0, a0 = sample()
    time.sleep(seconds)
    i1, a1 = sample()
    return (os.cpu_count() or 1) * (1 - (i1 - i0) / max(a1 - a0, 1e-9))


_patience_spent = False  # the last wait ran out: the load is long, later runs only check until it is quiet again


def wait_quiet(limit=0.5, patience=600, poll=60, who="bench"):
    """Waits (polling every `poll` s, at most `patience` s) until other work keeps fewer than `limit` cores busy
    (busy_cores). The 1-minute load average cannot say this between a bench's own back-to-back runs: on two cores
    its own 2-rank runs keep it near 2. After a wait that ran out, the next calls only check (a long load would
    otherwise cost `patience` a run) until one finds the machine quiet. Returns (busy cores at the start of the
    run, True when quiet). BENCH_NO_WAIT=1 in the environment: no wait (a trial of a script, marked not quiet)."""
    global _patience_spent
    if os.environ.get("BENCH_NO_WAIT"):  # a trial run of a script, not a measurement
        return busy_cores(0.2), False
    t0 = time.time()
    while True:
        b = busy_cores()
        if b < limit:
            _patience_spent = False
            return b, True
        if _patience_spent or time.time() - t0 >= patience:
            if not _patience_spent:
                print(f"{who}: still {b:.2f} cores busy after {patience:.0f} s; running anyway (marked)", flush=True)
            _patience_spent = True
            return b, False
        print(f"{who}: {b:.2f} cores busy (load {os.getloadavg()[0]:.2f}); waiting {poll:.0f} s", flush=True)
        time.sleep(poll)
