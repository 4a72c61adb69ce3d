#!/usr/bin/python3
"""Test harness for dcflow's ctest suite (Debian's /usr/bin/python3: numpy and h5py).

  dctest.py error [--code N] --match REGEX [--out DIR] -- CMD ...
      CMD must fail with exit code N (default 1), print exactly one 'dcflow: error:' line on stderr that matches
      REGEX, not crash (no signal, no abort), and leave no result that looks valid in DIR.
  dctest.py ranks --dcflow BIN --mpiexec "mpiexec --oversubscribe" --out DIR [--rtol R] -- OPTIONS ...
      Runs OPTIONS on 1 and 2 ranks and compares the diagnostics rows (front_x, mass_dense, kinetic_energy).
  dctest.py restart --dcflow BIN --mpiexec M -n N [--n2 N2] --steps N --out DIR [--rtol R] -- OPTIONS ...
      2N unbroken steps against N steps, restart, N steps: the same checkpoint (rtol 0: bit for bit).
  dctest.py events --dcflow BIN --mpiexec M -n N --out DIR [--absent EV]... [--present EV]... -- OPTIONS ...
      The -log_view events of a run: an effect that is not listed registers no event (costs nothing).
  dctest.py signal --dcflow BIN --mpiexec M -n N --out DIR -- OPTIONS ...
      SIGTERM during a run: exit 143, a checkpoint, and that checkpoint restarts.
  dctest.py xdmf DIR [--file F] [--metadata]
      Every DataItem of DIR/snapshots.xmf names an existing HDF5 dataset with the stated dimensions; each grid's
      geometry is one XY/XYZ array (not X_Y, which crashes ParaView's Xdmf3 reader; no 2DCoRectMesh, which
      ParaView puts in the YZ plane); a Polyvertex topology has its connectivity; times increase. --metadata:
      every dataset of the files has a 'units' attribute, integer codes (kind, phase) a 'legend', and every snapshot file the
      root attributes method, scene, dcflow_version, git_commit.
  dctest.py paraview DIR --lx LX --ly LY [--lz LZ]
      Opens DIR/snapshots.xmf in ParaView (pvbatch) with both readers, XDMFReader and Xdmf3ReaderS, and checks
      against the HDF5 files: the time values, bounds (x in [0, LX], y in [0, LY], z = 0; ISPH: the fluid
      particles), point and cell counts, array names, the velocity as 3 components, values in place (cell
      centres / particle positions). Exits 77 (ctest's SKIP_RETURN_CODE) when pvbatch is not installed.
  dctest.py run --dcflow BIN --mpiexec M -n N --out DIR [--expect KEY=LO,HI ...] [--exit N] -- OPTIONS ...
      Runs and checks summary.json keys (dotted for nested) and diagnostics columns (diag.COL.max / .min /
      .last / .relchange) against bounds.
"""
import argparse, csv, json, math, os, re, shlex, shutil, subprocess, sys
import xml.etree.ElementTree as ET


def fail(msg):
    print("FAIL: " + msg)
    print("0 passed, 1 failed")
    sys.exit(1)


def ok(n=1):
    print(f"{n} passed, 0 failed")
    sys.exit(0)


def finish(bad, total):
    """A check script's end: a FAIL line for each of bad (what failed), the counts of total checks, exit 1 if any."""
    for b in bad:
        print("FAIL: " + b)
    print(f"{total - len(bad)} passed, {len(bad)} failed")
    sys.exit(1 if bad else 0)


def check_parser(doc):
    """The arguments every check script starts with: DCFLOW "MPIEXEC" OUTDIR -n N; add its own, then
    check_args()."""
    ap = argparse.ArgumentParser(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dcflow")
    ap.add_argument("mpiexec")
    ap.add_argument("out")
    ap.add_argument("-n", type=int, default=1)
    return ap


def check_args(ap):
    """The script's arguments, and the dcflow options after '--'."""
    argv = sys.argv[1:]
    k = argv.index("--")
    return ap.parse_args(argv[:k]), argv[k + 1:]


def read_diag(d):
    with open(os.path.join(d, "diagnostics.csv")) as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]} if rows else {}


def snapshots(d):
    """(t, open h5py.File) for every snapshot snap_*.h5 of run folder d, in time order (h5py is imported here:
    the other commands do not need it)."""
    import glob
    import h5py
    for fn in sorted(glob.glob(os.path.join(d, "snap_*.h5"))):
        with h5py.File(fn, "r") as f:
            yield float(f.attrs["time"]), f


def particle_snapshots(d, fields):
    """(t, [array per field]) for every ISPH snapshot of run folder d, in time order."""
    import numpy as np
    for t, f in snapshots(d):
        g = f["particles"]
        yield t, [np.asarray(g[k]).ravel() for k in fields]


def cmd_error(a):
    if a.out and os.path.isdir(a.out):
        shutil.rmtree(a.out)
    p = subprocess.run(a.cmd, capture_output=True, text=True, timeout=300)
    lines = [l for l in p.stderr.splitlines() if l.strip()]
    errs = [l for l in lines if l.startswith("dcflow: error:")]
    print("exit", p.returncode, "stderr:", *lines, sep="\n  ")
    if p.returncode < 0 or p.returncode in (134, 139):
        fail(f"crashed (exit {p.returncode})")
    if p.returncode != a.code:
        fail(f"exit code {p.returncode}, expected {a.code}")
    if len(errs) != 1:
        fail(f"expected exactly one 'dcflow: error:' line, got {len(errs)}")
    if not re.search(a.match, errs[0]):
        fail(f"error line does not match /{a.match}/")
    if a.out:
        s = os.path.join(a.out, "summary.json")
        if os.path.exists(s) and json.load(open(s)).get("exit_status") == 0:
            fail("a summary.json with exit_status 0 was written")
        if a.code == 1 and os.path.exists(os.path.join(a.out, "diagnostics.csv")):
            fail("bad input, yet diagnostics.csv was written")
    ok()


def run(dcflow, mpiexec, n, out, opts, expect_exit=0):
    if os.path.isdir(out):
        shutil.rmtree(out)
    cmd = shlex.split(mpiexec) + ["-n", str(n), dcflow] + opts + ["-output_dir", out]
    print("run:", " ".join(cmd), flush=True)
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=3000)
    tail = "\n".join(p.stdout.splitlines()[-3:] + p.stderr.splitlines()[-5:])
    print(tail)
    if p.returncode != expect_exit:
        fail(f"exit code {p.returncode}, expected {expect_exit}")
    return p


def cmd_ranks(a):
    d1, d2 = a.out + "-n1", a.out + "-n2"
    run(a.dcflow, a.mpiexec, 1, d1, a.opts)
    run(a.dcflow, a.mpiexec, 2, d2, a.opts)
    x1, x2 = read_diag(d1), read_diag(d2)
    if len(x1["step"]) != len(x2["step"]):
        fail(f"row counts differ: {len(x1['step'])} vs {len(x2['step'])}")
    worst = 0.0
    for col in ("t", "front_x", "mass_dense", "kinetic_energy"):
        scale = max(max(abs(v) for v in x1[col]), 1e-300)
        err = max(abs(p - q) for p, q in zip(x1[col], x2[col])) / scale
        print(f"{col}: max relative difference 1 vs 2 ranks {err:.3e}")
        worst = max(worst, err)
    if worst > a.rtol:
        fail(f"1 and 2 ranks differ by {worst:.3e} > {a.rtol}")
    ok()


def cmd_xdmf(a):
    import h5py
    path = os.path.join(a.dir, a.file)
    root = ET.parse(path).getroot()
    items = [e for e in root.iter("DataItem") if e.get("Format") == "HDF"]
    if not items:
        fail("no HDF DataItem in " + path)
    for e in items:
        fname, dset = e.text.strip().split(":")
        dims = tuple(int(x) for x in e.get("Dimensions").split())
        with h5py.File(os.path.join(a.dir, fname), "r") as h:
            if dset not in h:
                fail(f"{fname} has no dataset {dset}")
            shape = tuple(s for s in h[dset].shape if s != 1) or (1,)
            if shape != tuple(s for s in dims if s != 1):
                fail(f"{fname}:{dset} has shape {h[dset].shape}, XDMF says {dims}")
            if a.metadata and "units" not in h[dset].attrs:
                fail(f"{fname}:{dset} has no 'units' attribute")
    grids = [g for g in root.iter("Grid") if g.get("GridType") == "Uniform"]
    for g in grids:
        topo, geo = g.find("Topology"), g.find("Geometry")
        if topo is None or geo is None:
            fail(f"grid {g.get('Name')} lacks a Topology or Geometry")
        # A 3D image by origin and spacing (both readers open it; tests/CMakeLists.txt, output_les3d_paraview).
        image = topo.get("TopologyType") == "3DCoRectMesh" and geo.get("GeometryType") == "ORIGIN_DXDYDZ"
        if geo.get("GeometryType") not in ("XY", "XYZ") and not image:
            fail(f"grid {g.get('Name')}: GeometryType {geo.get('GeometryType')} (ParaView's Xdmf3 reader needs "
                 "one XY or XYZ array; X_Y crashes it)")
        if image and any(i.get("Precision") != "8" for i in geo.iter("DataItem")):
            fail(f"grid {g.get('Name')}: origin and spacing without Precision 8 (read as single precision)")
        if topo.get("TopologyType") == "2DCoRectMesh":
            fail(f"grid {g.get('Name')}: a 2DCoRectMesh lands in ParaView's YZ plane")
        if topo.get("TopologyType") == "Polyvertex" and topo.find("DataItem") is None:
            fail(f"grid {g.get('Name')}: a Polyvertex without connectivity has no cells under the Xdmf3 reader")
        for at in g.iter("Attribute"):
            leg = [i for i in at.iter("Information") if i.get("Name") == "legend"]
            if a.metadata and at.get("Name") in ("kind", "phase") and not leg:
                fail(f"grid {g.get('Name')}: attribute {at.get('Name')} has no legend")
    if a.metadata:
        for fname in sorted({e.text.strip().split(":")[0] for e in items}):
            with h5py.File(os.path.join(a.dir, fname), "r") as h:
                miss = [k for k in ("method", "scene", "dcflow_version", "git_commit", "time") if k not in h.attrs]
                if miss:
                    fail(f"{fname}: no root attribute {', '.join(miss)}")
                bare = []  # every dataset, also those the XDMF does not name (particles/x, particles/y)
                h.visititems(lambda name, o: bare.append(name) if hasattr(o, "shape") and "units" not in o.attrs
                             else None)
                if bare:
                    fail(f"{fname}: datasets without a 'units' attribute: {', '.join(bare)}")
                for k in ("kind", "phase"):
                    if f"particles/{k}" in h and "legend" not in h[f"particles/{k}"].attrs:
                        fail(f"{fname}: particles/{k} has no 'legend' attribute")
    times = [float(t.get("Value")) for t in root.iter("Time")]
    if times != sorted(times):
        fail("XDMF times are not increasing")
    print(f"{len(items)} data items in {len(grids)} grids, {len(times)} steps check out")
    ok()


def cmd_paraview(a):
    """Each reader's view of the snapshots (tests/paraview/pv_extract.py under pvbatch) against the HDF5 files."""
    pvbatch = shutil.which("pvbatch")
    if not pvbatch:
        print("SKIP: pvbatch not found (Debian: apt-get install paraview python3-paraview, or scripts/setup.sh)")
        sys.exit(77)
    import h5py, numpy as np
    d = os.path.abspath(a.dir)
    snaps = [r["file"] for r in csv.DictReader(open(os.path.join(d, "snapshots.csv")))]
    script = os.path.join(os.path.dirname(os.path.abspath(__file__)), "paraview", "pv_extract.py")
    tol = 1e-9
    n = 0
    problems = []
    import tempfile
    with tempfile.TemporaryDirectory() as tmp:
        for reader in ("XDMFReader", "Xdmf3ReaderS"):
            try:
                n += paraview_reader(reader, pvbatch, script, d, snaps, a.lx, a.ly, a.lz, tol, tmp)
            except Problem as e:
                print("FAIL:", e)
                problems.append(str(e))
    if problems:
        print(f"0 passed, {len(problems)} failed")
        sys.exit(1)
    ok(n)


class Problem(Exception):
    pass


def paraview_reader(reader, pvbatch, script, d, snaps, lx, ly, lz, tol, tmp):
    """One reader's checks (raises Problem); returns the number of snapshots checked."""
    import h5py, numpy as np
    n = 0
    out = os.path.join(tmp, f"{reader}.npz")
    p = subprocess.run([pvbatch, script, os.path.join(d, "snapshots.xmf"), reader, out], capture_output=True,
                       text=True, timeout=600)
    if p.returncode != 0 or not os.path.exists(out):
        err = [l for l in p.stderr.splitlines() if "ERR" in l or "FATL" in l or "Error" in l][-4:]
        raise Problem(f"{reader}: pvbatch exit {p.returncode}, no result; " + " | ".join(err))
    z = np.load(out)
    times = z["times"]
    with_t = []
    for k, fn in enumerate(snaps):
        with h5py.File(os.path.join(d, fn), "r") as h:
            with_t.append(float(h.attrs["time"]))
    if len(snaps) == 1 and len(times) == 0:  # Xdmf3ReaderS reports no time for a one-member collection
        times = np.array(with_t)
    if len(times) != len(snaps) or np.max(np.abs(times - with_t)) > 1e-9 * max(1.0, max(with_t)):
        raise Problem(f"{reader}: time values {list(times)}, the snapshots' {with_t}")
    for k, fn in enumerate(snaps):
        b = z[f"{k}/bounds"]
        npts, ncells = int(z[f"{k}/points"]), int(z[f"{k}/cells"])
        arrays = {key.split("/", 2)[1] + ":" + key.split("/", 2)[2]: z[key] for key in z.files
                  if key.startswith(f"{k}/point/") or key.startswith(f"{k}/cell/")}
        where = f"{reader}, {fn}"
        if abs(b[4]) > tol or abs(b[5] - (lz or 0)) > tol:
            raise Problem(f"{where}: z bounds [{b[4]}, {b[5]}], not " +
                          (f"[0, {lz}]" if lz else "the plane z = 0"))
        with h5py.File(os.path.join(d, fn), "r") as h:
            if "particles" in h:
                g = h["particles"]
                x, y = np.asarray(g["x"]).ravel(), np.asarray(g["y"]).ravel()
                N = x.size
                want = [f"point:{f}" for f in ("u", "v", "p", "rho", "phase", "kind", "id", "velocity")]
                if npts != N or ncells != N:
                    raise Problem(f"{where}: {npts} points and {ncells} cells, the file has {N} particles")
                xyz = z[f"{k}/xyz"]
                if np.max(np.abs(xyz[:, 0] - x)) > tol or np.max(np.abs(xyz[:, 1] - y)) > tol:
                    raise Problem(f"{where}: point positions differ from particles/x, particles/y")
                fluid = np.asarray(g["kind"]).ravel() == 0
                if (xyz[fluid, 0].min() < -tol or xyz[fluid, 0].max() > lx + tol or
                        xyz[fluid, 1].min() < -tol or xyz[fluid, 1].max() > ly + tol):
                    raise Problem(f"{where}: fluid particles outside [0, {lx}] x [0, {ly}]")
                vel = arrays.get("point:velocity")
                ref = {"u": g["u"], "v": g["v"]}
                kinds = np.asarray(g["kind"]).ravel()
                if "point:kind" in arrays and np.any(arrays["point:kind"].ravel() != kinds):
                    raise Problem(f"{where}: kind differs from particles/kind")
            elif lz:  # a 3D grid: datasets (nz, ny, nx), the velocity (u, v, w)
                nz, ny, nx = h["rho"].shape
                want = [f"cell:{f}" for f in ("rho", "f", "u", "v", "w", "p", "velocity")]
                if npts != (nx + 1) * (ny + 1) * (nz + 1) or ncells != nx * ny * nz:
                    raise Problem(f"{where}: {npts} points and {ncells} cells, "
                                  f"expected {(nx + 1) * (ny + 1) * (nz + 1)} and {nx * ny * nz}")
                if np.max(np.abs(np.array(b) - [0, lx, 0, ly, 0, lz])) > tol:
                    raise Problem(f"{where}: bounds {list(b)}, expected [0, {lx}] x [0, {ly}] x [0, {lz}]")
                c = z[f"{k}/centres"]
                i = np.floor(c[:, 0] / (lx / nx)).astype(int)
                j = np.floor(c[:, 1] / (ly / ny)).astype(int)
                kk = np.floor(c[:, 2] / (lz / nz)).astype(int)
                rho = np.asarray(h["rho"])
                for f in ("rho", "w"):
                    a3 = np.asarray(h[f])
                    if (f"cell:{f}" in arrays and
                            np.max(np.abs(arrays[f"cell:{f}"].ravel() - a3[kk, j, i])) > tol * max(np.abs(a3).max(), 1e-30)):
                        raise Problem(f"{where}: {f} is not where the HDF5 file has it (cell centres vs (nz, ny, nx))")
                vel = arrays.get("cell:velocity")
                ref = {f: np.asarray(h[f])[kk, j, i] for f in ("u", "v", "w")}
            else:
                ny, nx = h["rho"].shape
                want = [f"cell:{f}" for f in ("rho", "f", "u", "v", "p", "velocity")]
                if npts != (nx + 1) * (ny + 1) or ncells != nx * ny:
                    raise Problem(f"{where}: {npts} points and {ncells} cells, "
                                  f"expected {(nx + 1) * (ny + 1)} and {nx * ny}")
                if abs(b[0]) > tol or abs(b[1] - lx) > tol or abs(b[2]) > tol or abs(b[3] - ly) > tol:
                    raise Problem(f"{where}: bounds x [{b[0]}, {b[1]}], y [{b[2]}, {b[3]}], "
                                  f"expected [0, {lx}] x [0, {ly}]")
                # Each cell's value where its centre is: the dataset is (ny, nx), x fastest.
                c = z[f"{k}/centres"]
                i = np.floor(c[:, 0] / (lx / nx)).astype(int)
                j = np.floor(c[:, 1] / (ly / ny)).astype(int)
                rho = np.asarray(h["rho"])
                if "cell:rho" in arrays and np.max(np.abs(arrays["cell:rho"].ravel() - rho[j, i])) > tol * rho.max():
                    raise Problem(f"{where}: rho is not where the HDF5 file has it (cell centres vs (ny, nx) order)")
                vel = arrays.get("cell:velocity")
                ref = {"u": np.asarray(h["u"])[j, i], "v": np.asarray(h["v"])[j, i]}
            missing = [w for w in want if w not in arrays]
            if missing:
                raise Problem(f"{where}: arrays {missing} missing (has {sorted(arrays)})")
            if vel.ndim != 2 or vel.shape[1] != 3:
                raise Problem(f"{where}: velocity has shape {vel.shape}, not 3 components")
            scale = max(float(np.max(np.abs(vel))), 1e-30)
            wz = np.ravel(ref["w"]) if "w" in ref else 0
            if (np.max(np.abs(vel[:, 0] - np.ravel(ref["u"]))) > tol * scale or
                    np.max(np.abs(vel[:, 1] - np.ravel(ref["v"]))) > tol * scale or
                    np.max(np.abs(vel[:, 2] - wz)) > tol * scale):
                raise Problem(f"{where}: velocity is not " + ("(u, v, w)" if "w" in ref else "(u, v, 0)"))
        n += 1
    last = len(snaps) - 1
    names = sorted(k.split("/", 1)[1] for k in z.files
                   if k.startswith(f"{last}/point/") or k.startswith(f"{last}/cell/"))
    print(f"{reader}: {len(times)} times {[round(float(t), 6) for t in times]}; last: {z[f'{last}/class']} bounds "
          f"{[round(float(v), 6) for v in z[f'{last}/bounds']]}, {int(z[f'{last}/points'])} points, "
          f"{int(z[f'{last}/cells'])} cells, arrays {names}")
    return n


def lookup(summary, diag, key):
    if key.startswith("diag."):
        _, col, what = key.split(".")
        v = diag[col]
        return {"max": max(v), "min": min(v), "last": v[-1], "first": v[0],
                "relchange": max(abs(x / v[0] - 1) for x in v) if v[0] else max(abs(x) for x in v)}[what]
    x = summary
    for k in key.split("."):
        x = x[k]
    return x


def cmd_run(a):
    run(a.dcflow, a.mpiexec, a.n, a.out, a.opts, a.exit)
    summary = json.load(open(os.path.join(a.out, "summary.json")))
    diag = read_diag(a.out)
    n = 0
    for e in a.expect:
        key, rng = e.split("=")
        lo, hi = (float(x) for x in rng.split(","))
        v = lookup(summary, diag, key)
        print(f"{key} = {v} (expected in [{lo}, {hi}])")
        if v is None or not (lo <= v <= hi):
            fail(f"{key} = {v} outside [{lo}, {hi}]")
        n += 1
    ok(max(n, 1))


def pairs(f, g, skip=()):
    """The datasets of two HDF5 files, side by side; a group holding particles ("id") is compared by id; the
    groups named in skip are left out."""
    import numpy as np
    out = []
    def walk(a, b, prefix):
        keys = sorted(a.keys())
        order = None
        if "id" in keys:
            ia, ib = np.asarray(a["id"]).ravel(), np.asarray(b["id"]).ravel()
            if sorted(ia) != sorted(ib):
                fail(f"{prefix}: the particle ids differ")
            order = (np.argsort(ia), np.argsort(ib))
        for k in keys:
            if k not in b:
                fail(f"{prefix}/{k} missing in the restarted checkpoint")
            if hasattr(a[k], "keys"):
                if k not in skip:
                    walk(a[k], b[k], prefix + "/" + k)
                continue
            x, y = np.asarray(a[k]).ravel(), np.asarray(b[k]).ravel()
            if order is not None:
                x, y = x[order[0]], y[order[1]]
            out.append((prefix + "/" + k, x, y))
    walk(f, g, "")
    return out


def cmd_restart(a):
    """Unbroken 2N steps against N steps + restart + N steps: identical checkpoints (same rank count)."""
    import h5py, numpy as np
    n = a.steps
    full, half = a.out + "-full", a.out + "-half"
    run(a.dcflow, a.mpiexec, a.n, full, a.opts + ["-max_steps", str(2 * n)], 3)
    run(a.dcflow, a.mpiexec, a.n, half, a.opts + ["-max_steps", str(n)], 3)
    ck = os.path.join(half, "checkpoint.h5")
    # Restart into the same folder (the usual use): do not wipe it.
    cmd = shlex.split(a.mpiexec) + ["-n", str(a.n2 or a.n), a.dcflow] + a.opts + [
        "-max_steps", str(n), "-restart", ck, "-output_dir", half]
    print("run:", " ".join(cmd), flush=True)
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=3000)
    print("\n".join(p.stdout.splitlines()[-2:] + p.stderr.splitlines()[-5:]))
    if p.returncode != 3:
        fail(f"restarted run exit code {p.returncode}, expected 3")
    worst = 0.0
    with h5py.File(os.path.join(full, "checkpoint.h5"), "r") as f, h5py.File(ck, "r") as g:
        if int(f.attrs["step"]) != int(g.attrs["step"]):
            fail(f"steps differ: {f.attrs['step']} vs {g.attrs['step']}")
        # /sph_ppe, the ISPH's kept preconditioner's matrix, is numbered by the writing run's ranks: on another
        # rank count the same rows come in another order (the state it leads to is compared).
        skip = ("sph_ppe",) if a.n2 and a.n2 != a.n else ()
        for name, x, y in pairs(f, g, skip):
            if name.endswith("rank_count") and a.n2 and a.n2 != a.n:
                continue  # how the particles were shared among the ranks: not state
            d = float(np.max(np.abs(x - y)))
            scale = float(np.max(np.abs(x))) or 1.0
            print(f"{name}: max |difference| {d:.3e} (relative {d / scale:.3e})")
            worst = max(worst, d / scale)
    if worst > a.rtol:
        fail(f"restarted state differs by {worst:.3e} > {a.rtol}")
    d1, d2 = read_diag(full), read_diag(half)
    if d1["step"] != d2["step"]:
        fail("diagnostics rows of the restarted run differ from the unbroken one")
    # The run's counters in summary.json: the restarted run reports the whole run's, as the unbroken one does.
    s1 = json.load(open(os.path.join(full, "summary.json")))
    s2 = json.load(open(os.path.join(half, "summary.json")))
    lo, hi = (float(v) for v in a.same_range.split(",")) if a.same_range else (-math.inf, math.inf)
    for k in a.same:
        print(f"summary {k}: unbroken {s1.get(k)}, restarted {s2.get(k)}")
        if k not in s1 or s1[k] != s2.get(k):
            fail(f"summary.json {k}: the restarted run's {s2.get(k)} differs from the unbroken run's {s1.get(k)}")
        if not lo <= float(s1[k]) <= hi:
            fail(f"summary.json {k} = {s1[k]} outside [{lo}, {hi}]: the case does not exercise it")
    ok()


def cmd_events(a):
    """Run with -log_view as CSV; the listed events must (--present) or must not (--absent) appear."""
    log = a.out + "_log.csv"
    run(a.dcflow, a.mpiexec, a.n, a.out, a.opts + ["-log_view", f":{log}:ascii_csv"], a.exit)
    seen = {}
    for r in csv.reader(open(log)):
        if len(r) > 4 and r[0] != "Stage Name":
            seen[r[1]] = seen.get(r[1], 0) + int(float(r[3]))
    bad = [e for e in a.absent if e in seen] + [e for e in a.present if seen.get(e, 0) == 0]
    for e in a.absent + a.present:
        print(f"event {e}: {'registered, ' + str(seen[e]) + ' calls' if e in seen else 'not registered'}")
    if bad:
        fail("unexpected: " + ", ".join(bad))
    ok(len(a.absent) + len(a.present))


def cmd_signal(a):
    """SIGTERM (or SIGINT) during a run: exit 143 (130) in summary.json, a checkpoint that restarts, every indexed
    snapshot complete and no temporary file left."""
    import signal, time
    if os.path.isdir(a.out):
        shutil.rmtree(a.out)
    cmd = shlex.split(a.mpiexec) + ["-n", str(a.n), a.dcflow] + a.opts + ["-output_dir", a.out]
    print("run:", " ".join(cmd), flush=True)
    # Open MPI's mpiexec passes the signal on to the ranks as SIGTERM and SIGKILLs them odls_base_sigkill_timeout
    # (1 s) later; on a loaded machine the checkpoint can take longer than that (a CI run lost its ranks
    # mid-write), so give them the grace time the README tells users to set (mpiexec waits it out up to twice).
    env = dict(os.environ, OMPI_MCA_odls_base_sigkill_timeout="10")
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    # Wait until the run is stepping (its diagnostics have rows), then interrupt it.
    diag = os.path.join(a.out, "diagnostics.csv")
    t0 = time.time()
    while time.time() - t0 < 120 and p.poll() is None:
        if os.path.exists(diag) and sum(1 for _ in open(diag)) > 3:
            break
        time.sleep(0.05)
    sig = signal.SIGINT if a.signal == "INT" else signal.SIGTERM
    # Open MPI's mpiexec forwards a SIGINT to the ranks as SIGTERM, so an interrupted run may say 143 either way.
    codes = (130, 143) if a.signal == "INT" else (143,)
    p.send_signal(sig)
    out, err = p.communicate(timeout=120)
    print(out.splitlines()[-1:] if out else "", err)
    # dcflow exits 143 / 130; mpiexec, signalled itself, may report its own non-zero code instead.
    if p.returncode == 0:
        fail(f"exit 0 after SIG{a.signal}")
    if not os.path.exists(os.path.join(a.out, "summary.json")):
        fail(f"no summary.json after SIG{a.signal} (mpiexec exit {p.returncode}; {a.out} has "
             f"{sorted(os.listdir(a.out))})")
    s = json.load(open(os.path.join(a.out, "summary.json")))
    if s.get("exit_status") not in codes or not os.path.exists(os.path.join(a.out, "checkpoint.h5")):
        fail(f"no summary exit_status in {codes} or no checkpoint after SIG{a.signal}")
    # Atomic outputs: no temporary file left, and every indexed snapshot opens with all its datasets.
    import h5py
    left = [f for f in os.listdir(a.out) if f.endswith(".tmp")]
    if left:
        fail(f"half-written files left: {left}")
    for row in csv.DictReader(open(os.path.join(a.out, "snapshots.csv"))):
        with h5py.File(os.path.join(a.out, row["file"]), "r") as h:
            if "f" not in h or "p" not in h:
                fail(f"{row['file']} lacks datasets")
    step = s["steps"]
    run_restart = shlex.split(a.mpiexec) + ["-n", str(a.n), a.dcflow] + a.opts + [
        "-output_dir", a.out, "-restart", os.path.join(a.out, "checkpoint.h5"), "-max_steps", "3"]
    q = subprocess.run(run_restart, capture_output=True, text=True)
    s2 = json.load(open(os.path.join(a.out, "summary.json")))
    print(f"interrupted at step {step}; restarted to step {s2['steps']} (exit {q.returncode})")
    if q.returncode != 3 or s2["steps"] != step + 3:
        fail("the checkpoint written at SIGTERM does not restart")
    ok(2)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="what", required=True)
    e = sub.add_parser("error")
    e.add_argument("--code", type=int, default=1)
    e.add_argument("--match", required=True)
    e.add_argument("--out")
    e.add_argument("cmd", nargs="+")
    for name in ("ranks", "run", "restart", "events", "signal"):
        r = sub.add_parser(name)
        r.add_argument("--dcflow", required=True)
        r.add_argument("--mpiexec", required=True)
        r.add_argument("--out", required=True)
        r.add_argument("--rtol", type=float, default=1e-6)
        r.add_argument("-n", type=int, default=2)
        r.add_argument("--exit", type=int, default=0)
        r.add_argument("--expect", action="append", default=[])
        r.add_argument("--steps", type=int, default=20)
        r.add_argument("--absent", action="append", default=[])
        r.add_argument("--signal", choices=["TERM", "INT"], default="TERM")
        r.add_argument("--present", action="append", default=[])
        r.add_argument("--n2", type=int, default=0, help="rank count of the restarted run")
        r.add_argument("--same", action="append", default=[], help="restart: a summary.json key that must match")
        r.add_argument("--same-range", default="", help="restart: lo,hi that each --same value must lie in")
        r.add_argument("opts", nargs="*")
    x = sub.add_parser("xdmf")
    x.add_argument("dir")
    x.add_argument("--file", default="snapshots.xmf")
    x.add_argument("--metadata", action="store_true")
    pv = sub.add_parser("paraview")
    pv.add_argument("dir")
    pv.add_argument("--lx", type=float, required=True)
    pv.add_argument("--ly", type=float, required=True)
    pv.add_argument("--lz", type=float, default=None, help="a 3D grid's depth (absent: 2D, the plane z = 0)")
    a = ap.parse_args()
    {"error": cmd_error, "ranks": cmd_ranks, "xdmf": cmd_xdmf, "paraview": cmd_paraview, "run": cmd_run,
     "restart": cmd_restart, "events": cmd_events, "signal": cmd_signal}[a.what](a)


if __name__ == "__main__":
    main()
