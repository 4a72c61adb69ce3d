#!/usr/bin/python3
"""Nothing hangs, nothing is lost, nothing is silently wrong: run folders, bad checkpoints, a full disk.

  check_reliability.py DCFLOW "MPIEXEC" OUTDIR folder -n N -- OPTIONS...
      One run per folder: a second run into a folder in use is refused (exit 1) while the first goes on; a lock
      left by a dead process is taken over with a warning; a folder holding results is refused without
      -output_overwrite, and with it the earlier run's files (an extra snapshot) are gone; a restart of the
      folder's own checkpoint is accepted and leaves no stale summary.json.
  check_reliability.py DCFLOW "MPIEXEC" OUTDIR checkpoint -n N -- OPTIONS...
      A restart from a file that is no checkpoint of this run exits 1 with one line naming the file and what is
      wrong: missing, empty, a folder, random bytes, truncated, a snapshot, a checkpoint with 4 KiB of 0xff
      (NaN), a checkpoint of another domain, density or scene; never a hang, never exit 2.
  check_reliability.py DCFLOW "MPIEXEC" OUTDIR diskfull -n N -- OPTIONS...
      On a 2 MB tmpfs: exit 4 with one line naming the file, no temporary file left, the previous checkpoint
      whole, and a summary.json (exit_status 4) at the time of the last diagnostics row. Skipped (exit 77) where
      no tmpfs can be mounted.
"""
import json, os, re, shlex, shutil, signal, subprocess, sys, time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from dctest import check_args, check_parser, fail, ok, read_diag  # noqa: E402

ap = check_parser(__doc__)
ap.add_argument("what", choices=["folder", "checkpoint", "diskfull"])
a, opts = check_args(ap)
# The run stopped by SIGTERM gets the grace time the README tells users to set; no other run does (mpiexec waits
# twice that long after a rank that exits with an error).
ENV_TERM = dict(os.environ, OMPI_MCA_odls_base_sigkill_timeout="10")


def dcflow(out, extra, n=None, timeout=300):
    cmd = shlex.split(a.mpiexec) + ["-n", str(n or a.n), a.dcflow] + opts + extra + (["-output_dir", out] if out else [])
    print("run:", " ".join(cmd), flush=True)
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)


def expect(p, code, regex, label):
    errs = [l for l in p.stderr.splitlines() if l.startswith("dcflow: error:")]
    print(f"  {label}: exit {p.returncode}; " + (errs[0] if errs else "(no error line)"))
    if p.returncode != code:
        fail(f"{label}: exit {p.returncode}, expected {code}\n{p.stdout[-1500:]}\n{p.stderr[-1500:]}")
    if code not in (0, 3) and (len(errs) != 1 or not re.search(regex, errs[0])):
        fail(f"{label}: expected one 'dcflow: error:' line matching /{regex}/, got {errs}")


def fresh(d):
    shutil.rmtree(d, ignore_errors=True)
    return d


def folder():
    d = fresh(a.out + "-folder")
    # A run in progress holds the folder.
    cmd = shlex.split(a.mpiexec) + ["-n", str(a.n), a.dcflow] + opts + ["-t_end", "1e6", "-output_dir", d]
    first = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, env=ENV_TERM)
    t0 = time.time()
    while time.time() - t0 < 120 and first.poll() is None and not os.path.exists(os.path.join(d, "diagnostics.csv")):
        time.sleep(0.05)
    expect(dcflow(d, ["-max_steps", "2", "-output_overwrite"]), 1, r"is in use by another run", "second run")
    if first.poll() is not None:
        out, err = first.communicate()
        fail(f"the first run ended (exit {first.returncode}) when the second was refused: {err[-1500:]}")
    first.send_signal(signal.SIGTERM)
    first.communicate(timeout=120)
    if os.path.exists(os.path.join(d, ".dcflow.lock")):
        fail("the lock outlived its run")
    # The lock of a process that is gone is taken over.
    with open(os.path.join(d, ".dcflow.lock"), "w") as f:
        f.write(f"{os.uname().nodename} 999999999\n")
    p = dcflow(d, ["-max_steps", "2", "-output_overwrite"])
    expect(p, 3, "", "stale lock")
    if "taken over" not in p.stderr:
        fail("no warning on taking over a stale lock")
    # Results in the folder: refused; -output_overwrite removes them first.
    expect(dcflow(d, ["-max_steps", "2"]), 1, r"holds the results of another run.*-output_overwrite", "results")
    open(os.path.join(d, "snap_00042.h5"), "w").close()
    expect(dcflow(d, ["-max_steps", "2", "-output_overwrite"]), 3, "", "overwrite")
    if os.path.exists(os.path.join(d, "snap_00042.h5")):
        fail("-output_overwrite left the earlier run's snapshot snap_00042.h5")
    # Its own checkpoint continues in place; the summary is this run's.
    ck = os.path.join(d, "checkpoint.h5")
    expect(dcflow(d, ["-max_steps", "2", "-restart", ck]), 3, "", "restart in place")
    s = json.load(open(os.path.join(d, "summary.json")))
    if s["steps"] != 4 or s["exit_status"] != 3:
        fail(f"the restarted run's summary says steps {s['steps']}, exit {s['exit_status']}")
    expect(dcflow(None, ["-max_steps", "2", "-output_dir", ""]), 1, r"-output_dir: needs a folder name", "empty name")
    ok(7)


def checkpoint():
    d = fresh(a.out + "-source")
    p = dcflow(d, ["-max_steps", "3"])
    expect(p, 3, "", "source run")
    ck = os.path.join(d, "checkpoint.h5")
    data = open(ck, "rb").read()
    bad = fresh(a.out + "-files")
    os.makedirs(bad)
    files = {"empty": b"", "random": os.urandom(60000), "truncated": data[: len(data) // 3]}
    for k, v in files.items():
        open(os.path.join(bad, k + ".h5"), "wb").write(v)
    cases = [("missing", os.path.join(bad, "none.h5"), r"cannot read it"),
             ("folder", bad, r"is a folder"),
             ("empty", os.path.join(bad, "empty.h5"), r"is empty"),
             ("random", os.path.join(bad, "random.h5"), r"not an HDF5 file"),
             ("truncated", os.path.join(bad, "truncated.h5"), r"truncated|damaged|does not read"),
             ("snapshot", os.path.join(d, "snap_00000.h5"), r"snapshot, not a checkpoint"),
             ("summary", os.path.join(d, "summary.json"), r"not an HDF5 file")]
    # 4 KiB of 0xff bytes (NaN as doubles) over the datasets, at three places.
    for frac in (0.45, 0.7, 0.95):
        b = bytearray(data)
        o = int(len(b) * frac)
        b[o:o + 4096] = b"\xff" * 4096
        path = os.path.join(bad, f"nan{int(frac * 100)}.h5")
        open(path, "wb").write(bytes(b))
        cases.append((f"0xff at {frac:.0%}", path, r"non-finite value|does not read|damaged"))
    n = 0
    for label, path, regex in cases:
        expect(dcflow(fresh(a.out + "-restart"), ["-max_steps", "2", "-restart", path], timeout=120), 1,
               r"option -restart: '.*': .*" + regex, label)
        if os.path.exists(os.path.join(a.out + "-restart", "checkpoint.h5")):
            fail(f"{label}: a checkpoint was written from a bad restart")
        n += 1
    # Another run's checkpoint: the first difference named.
    for extra, regex in ((["-domain_lx", "4"], r"-domain_lx is 2 there, 4 in this run"),
                         (["-dense_rho", "1020"], r"-dense_rho is 1012 there, 1020 in this run"),
                         (["-scene", "other"], r"-scene is .* there, other in this run")):
        expect(dcflow(fresh(a.out + "-restart"), ["-max_steps", "2", "-restart", ck] + extra), 1, regex,
               " ".join(extra))
        n += 1
    # What may change: the end time, output cadences, solver options.
    expect(dcflow(fresh(a.out + "-restart"), ["-max_steps", "2", "-restart", ck, "-t_end", "5", "-output_every",
                                              "0.1", "-ppe_ksp_rtol", "1e-9"]), 3, "", "allowed changes")
    ok(n + 1)


def diskfull():
    mnt = fresh(a.out + "-tmpfs")
    os.makedirs(mnt)
    m = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=2m", "tmpfs", mnt], capture_output=True, text=True)
    if m.returncode != 0:
        print(f"SKIP: cannot mount a tmpfs here ({m.stderr.strip()}): the full-disk test needs root")
        sys.exit(77)
    try:
        d = os.path.join(mnt, "run")
        p = dcflow(d, ["-t_end", "100", "-output_every", "0.5", "-checkpoint_every", "1"], timeout=240)
        expect(p, 4, r"cannot write .*(snap_\d+\.h5|checkpoint\.h5|diagnostics\.csv|summary\.json).*"
                     r"no space left on device", "full disk")
        left = [f for f in os.listdir(d) if f.endswith(".tmp")]
        if left:
            fail(f"temporary files left: {left}")
        s = json.load(open(os.path.join(d, "summary.json")))
        rows = read_diag(d)
        print(f"  summary: exit {s['exit_status']}, t = {s['t']}; last row t = {rows['t'][-1]}")
        if s["exit_status"] != 4 or abs(s["t"] - rows["t"][-1]) > 1e-9 * max(1.0, s["t"]):
            fail("summary.json is not the failed run's")
        import h5py
        with h5py.File(os.path.join(d, "checkpoint.h5"), "r") as f:
            if f.attrs["dcflow_file"] not in ("checkpoint", b"checkpoint") or float(f.attrs["time"]) <= 0:
                fail("the previous checkpoint is not whole")
            print(f"  checkpoint whole at t = {float(f.attrs['time'])}")
    finally:
        subprocess.run(["umount", mnt])
    ok(4)


{"folder": folder, "checkpoint": checkpoint, "diskfull": diskfull}[a.what]()
