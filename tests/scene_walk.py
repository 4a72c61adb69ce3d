#!/usr/bin/python3
"""Every shipped scene under a method file alone: each scene of petsc_options/scenes/ runs with
-options_file methods/METHOD.opts and nothing else, to its own -t_end (or, in CI, to the shorter end time of
the table below), and ends cleanly: exit 0, summary.json at that time with exit status 0, finite diagnostics.
A scene that needs what the method does not provide (an effect, a boundary, an ambient) must be refused in
one line and be named in --not-provided; one that runs must not be.

  scene_walk.py DCFLOW "MPIEXEC" OUT -n N --method sph|les [--not-provided a,b] [--full] [--only a,b]

--full runs every scene to its own -t_end (minutes to hours; for a release, not for CI).
"""
import glob, json, math, os, re, shlex, shutil, subprocess, sys, time

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, here)
from dctest import check_parser, check_args, fail, ok, read_diag

# CI end times [s] where a scene's own -t_end costs more than a few seconds on 2 cores; every other scene runs
# to its own end. A new scene is walked whole until it is added here.
CI_END = {
    "sph": {"hydrostatic_tank": 0.1, "internal_seiche": 0.5, "lock_exchange": 0.5, "lock_exchange_miscible": 0.5,
            "lock_exchange_paper": 0.3, "oscillating_drop": 0.02, "static_droplet": 0.03, "stratified_rest": 0.5,
            "taylor_green": 0.1, "poiseuille": 0.02},
    "les": {"hydrostatic_tank": 0.3, "internal_seiche": 2.0, "lock_exchange": 2.0, "lock_exchange_miscible": 2.0,
            "lock_exchange_paper": 1.0, "oscillating_drop": 0.05, "static_droplet": 0.05, "stratified_rest": 2.0,
            "taylor_green": 0.2, "taylor_green_periodic": 1.0, "taylor_green_3d": 0.5, "poiseuille": 0.05,
            "lock_exchange_3d": 0.3, "static_droplet_3d": 0.005},
}

ap = check_parser(__doc__)
ap.add_argument("--method", required=True, choices=["sph", "les"])
ap.add_argument("--not-provided", default="")
ap.add_argument("--full", action="store_true")
ap.add_argument("--only", default="")
ap.add_argument("--scenes", default=os.path.join(here, "..", "petsc_options", "scenes"))
a, extra = check_args(ap)
method_file = os.path.join(here, "..", "petsc_options", "methods", a.method + ".opts")
expected_refused = set(s for s in a.not_provided.split(",") if s)
only = set(s for s in a.only.split(",") if s)
scenes = sorted(os.path.basename(f)[:-5] for f in glob.glob(os.path.join(a.scenes, "*.opts")))
if not scenes:
    fail("no scene in " + a.scenes)
if os.path.isdir(a.out):
    shutil.rmtree(a.out)
os.makedirs(a.out)
problems, passed = [], 0
for name in scenes:
    if only and name not in only:
        continue
    out = os.path.join(a.out, name)
    opts = ["-options_file", os.path.join(a.scenes, name + ".opts"), "-options_file", method_file]
    end = None if a.full else CI_END[a.method].get(name)
    if end is not None:
        opts += ["-t_end", repr(end)]
    cmd = shlex.split(a.mpiexec) + ["-n", str(a.n), a.dcflow] + opts + extra + ["-output_dir", out]
    t0 = time.time()
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=3600)
    wall = time.time() - t0
    errors = [l for l in p.stderr.splitlines() if l.startswith("dcflow: error:")]
    # Refused in one line as beyond the method (an effect, a boundary or an ambient it does not provide).
    if p.returncode == 1 and len(errors) == 1 and re.search(f"method '?{a.method}'? ", errors[0]):
        print(f"{name:24s} not provided: {errors[0]}")
        if name not in expected_refused:
            problems.append(f"{name}: refused, but not listed in --not-provided ({errors[0]})")
        expected_refused.discard(name)
        continue
    if name in expected_refused:
        problems.append(f"{name}: listed in --not-provided, but ran (exit {p.returncode})")
        expected_refused.discard(name)
        continue
    tail = (p.stdout.splitlines() + p.stderr.splitlines())[-2:]
    if p.returncode != 0:
        problems.append(f"{name}: exit {p.returncode} after {wall:.1f} s: " + " | ".join(tail))
        print(f"{name:24s} FAILED exit {p.returncode}: " + " | ".join(tail))
        continue
    try:
        summary = json.load(open(os.path.join(out, "summary.json")))
        diag = read_diag(out)
    except (OSError, ValueError) as e:
        problems.append(f"{name}: no readable summary.json / diagnostics.csv ({e})")
        continue
    t_end = summary.get("t_end")
    bad = [k for k, v in diag.items() if not all(math.isfinite(x) for x in v)]
    if summary.get("exit_status") != 0 or abs(summary.get("t", -1) - t_end) > 1e-9 * max(1.0, t_end):
        problems.append(f"{name}: summary exit_status {summary.get('exit_status')}, t {summary.get('t')} "
                        f"of t_end {t_end}")
    elif bad:
        problems.append(f"{name}: non-finite diagnostics in " + ", ".join(bad))
    else:
        passed += 1
        print(f"{name:24s} ran to t = {t_end:g} s in {summary.get('steps')} steps, {wall:.1f} s")
for name in sorted(expected_refused):
    problems.append(f"{name}: listed in --not-provided, but there is no such scene")
for pr in problems:
    print("FAIL: " + pr)
if problems:
    print(f"{passed} passed, {len(problems)} failed")
    sys.exit(1)
ok(passed)
