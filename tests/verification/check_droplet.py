#!/usr/bin/python3
"""Static droplet: surface tension (src/les/surface_tension.cpp) holds a circular drop at rest.

  check_droplet.py DCFLOW "MPIEXEC ..." OUTDIR [-n 2] --scene static_droplet.opts --reference CSV
                   --case 32:7.8:10000 [--case 64:1 ...]

The scene (petsc_options/scenes/static_droplet.opts) is Basilisk's src/test/spurious.c (Popinet 2009, J. Comput.
Phys. 228:5838): a disc of diameter D = 0.8, equal densities rho = 1, sigma = 1, La = sigma rho D / mu^2 = 12000,
slip walls. Each --case N:T[:S] runs N x N cells to t = T on -n ranks with the adaptive step, and with S it
also checks that the run took at least S steps (issue 6: a static drop stays round for 10^4 steps).

Exact solution: rest, with the Laplace jump p_in - p_out = sigma / R = 2.5 (2D). The reference CSV
(tests/data/static_droplet_basilisk_spurious.csv, from Basilisk's spurious.ref) gives Basilisk's numbers for
LEVEL = log2 N. Basilisk's drop is a QUARTER disc centred on the corner (0,0) of its unit box (default origin,
symmetry on the boundaries), ours a full disc in the middle of ours: the same radius in cells (R/h = 12.8 at
N = 32), but its box-averaged norms cover a quarter of the interface. Per unit interface length our mean
|f - f0| over the box compares with 4 x Basilisk's shape_err_avg, our rms with 2 x its rms; max is per cell.

Checks per case (each counted):
  (a) Laplace jump: mean p over the cells with f > 0.999 minus the mean over f < 0.001, at t = T, within 1 % of
      sigma/R = 2.5 (the issue's bar). Measured 0.30 % at N = 32 and 0.068 % at N = 64: second order, and the
      same size as Basilisk's curvature error (curv_err_max 7.79e-3 at LEVEL 5, ours |dp - 2.5| = 7.6e-3; the
      pressure jump equals the discrete equilibrium curvature, 2.50756 in every interfacial cell at N = 32).
  (b) spurious currents: Ca = max|u| sqrt(D/sigma) at t = T below CA_MAX[N], and u_max decayed: its last value
      below its maximum over the run (diagnostics.csv u_max, every step) by DECAY_MIN[N]. Basilisk's Ca
      (2.5e-15 at LEVEL 5, La 12000) is after t = D^2/mu = 78 (its other levels: until f is stationary to
      1e-10), ours after T = 7.8 (N = 32, 10 113 steps; 2.30e-7) or 1 (N = 64); it is printed next to ours, not asserted. The bounds are measured (2 ranks, adaptive step), see the table below.
  (c) the drop stays round: mean |f(T) - f(0)| over the box <= 4 x Basilisk's shape_err_avg at LEVEL log2 N
      (match or beat Basilisk at the same resolution, per unit interface length; Basilisk's is at its end time).
      Measured 0.28 of that bar at N = 32 and N = 64; 4.36e-5 at t = 5 and 4.38e-5 at t = 20 (N = 32), so the
      time difference does not matter here.
  (d) the run reaches t = T with exit 0, and the capillary step limit sets dt: every monitor line after step 0
      names "(capillary)" (or "(end)": the last two steps), and every step but the last two (the
      remainder to T in two halves, src/common/driver.cpp) has dt within 1e-5 (the CSV's 6 digits) of
      0.35 sqrt((rho_d + rho_a) h^3 / (4 pi sigma)), the limit documented in surface_tension.cpp (0.35 of
      Brackbill, Kothe & Zemach 1992, eq. 61); the last two are below it.
Prints "N passed, M failed"; exits 1 on any failure.
"""
import argparse, csv, json, math, os, shlex, shutil, subprocess, sys, time

import h5py
import numpy as np

LAPLACE_RTOL = 0.01  # (a): the 1 % bar
# (b) Measured on 2 ranks, adaptive step, La = 12000 (a factor of ~4 left as margin):
#   N = 32, T = 5: max u_max 1.10e-3 (t = 0.06), last 2.59e-7 (Ca 2.32e-7), decay 4230x. u_max is then on a
#     plateau (2.38e-7 at t = 10, 1.97e-7 at t = 20) at the 45-degree points of the interface, where advection
#     leaves cells with 1 - f ~ 2e-7, below the 1e-6 threshold under which Curvature() gives a cell no
#     curvature, so their faces carry no force (with a 1e-10 threshold u_max reaches 1.7e-10 at t = 10).
#   N = 64, T = 1: max 6.63e-3 (t = 0.003), last 2.98e-6 (Ca 2.67e-6), decay 2220x, still falling.
CA_MAX = {32: 1e-6, 64: 1e-5}
DECAY_MIN = {32: 1000.0, 64: 500.0}
DT_RTOL = 1e-5  # (d): diagnostics.csv prints dt with 6 significant digits


def reference(path):
    with open(path) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    return {(int(r["LEVEL"]), float(r["La"])): {k: float(v) for k, v in r.items()} for r in rows}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dcflow")
    ap.add_argument("mpiexec")
    ap.add_argument("out")
    ap.add_argument("-n", type=int, default=2)
    ap.add_argument("--scene", required=True)
    ap.add_argument("--reference", required=True)
    ap.add_argument("--case", action="append", required=True,
                    help="N:T[:S], N cells each way to t = T (and at least S steps)")
    ap.add_argument("opts", nargs="*", help="more dcflow options (after --)")
    a = ap.parse_args()
    ref = reference(a.reference)
    passed = failed = 0

    def check(ok, msg):
        nonlocal passed, failed
        print(("PASS: " if ok else "FAIL: ") + msg, flush=True)
        passed, failed = passed + bool(ok), failed + (not ok)

    for case in a.case:
        parts = case.split(":")
        n, t_end = int(parts[0]), float(parts[1])
        min_steps = int(parts[2]) if len(parts) > 2 else 0
        out = os.path.join(a.out, f"n{n}")
        if os.path.isdir(out):
            shutil.rmtree(out)
        cmd = shlex.split(a.mpiexec) + ["-n", str(a.n), a.dcflow, "-options_file", a.scene, "-les_nx", str(n),
                                        "-les_ny", str(n), "-t_end", repr(t_end), "-diagnostics_every", "1e-9",
                                        "-output_every", "1e9", "-output_dir", out] + a.opts
        print(f"--- N = {n}, t_end = {t_end}\nrun: " + " ".join(cmd), flush=True)
        t0 = time.time()
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
        wall = time.time() - t0
        print("\n".join(p.stdout.splitlines()[-1:] + p.stderr.splitlines()[-5:]))
        ok_run = p.returncode == 0 and os.path.exists(os.path.join(out, "summary.json"))
        s = json.load(open(os.path.join(out, "summary.json"))) if ok_run else {}
        check(ok_run and float(s["t"]) == t_end,
              f"(d) exit code {p.returncode} (expected 0), t = {s.get('t')} (expected {t_end}), wall {wall:.1f} s")
        if not ok_run:
            continue
        o = s["options"]
        sigma, rd, ra = float(o["-surface_tension_sigma"]), float(o["-dense_rho"]), float(o["-ambient_rho"])
        lx, ly = float(o["-domain_lx"]), float(o["-domain_ly"])
        cx, cy, r = (float(v) for v in o["-dense_circle"].split(","))
        mu = rd * float(o["-dense_nu"])
        diam, la = 2 * r, sigma * rd * 2 * r / mu**2
        level = int(round(math.log2(n)))
        b = ref.get((level, round(la)))
        print(f"D = {diam}, La = {la:.1f}; Basilisk reference LEVEL {level}: " + (str(b) if b else "none"))
        with open(os.path.join(out, "diagnostics.csv")) as f:
            rows = list(csv.DictReader(f))
        d = {k: np.array([float(x[k]) for x in rows]) for k in rows[0]}
        with open(os.path.join(out, "snapshots.csv")) as f:
            snaps = list(csv.DictReader(f))
        with h5py.File(os.path.join(out, snaps[0]["file"]), "r") as hf:
            f0 = np.squeeze(np.asarray(hf["f"]))
        with h5py.File(os.path.join(out, snaps[-1]["file"]), "r") as hf:
            f1, p1 = np.squeeze(np.asarray(hf["f"])), np.squeeze(np.asarray(hf["p"]))
        print(f"{int(s['steps'])} steps, snapshots at t = {snaps[0]['t']} and {snaps[-1]['t']}, "
              f"mass change {abs(d['mass_dense'][-1] / d['mass_dense'][0] - 1):.2e}")
        if min_steps:
            check(int(s["steps"]) >= min_steps, f"(d) {int(s['steps'])} steps >= {min_steps}")

        # (a) Laplace jump.
        dp = float(p1[f1 > 0.999].mean() - p1[f1 < 0.001].mean())
        exact = sigma / r
        err = abs(dp / exact - 1)
        cur = f"; Basilisk curv_err_max {b['curv_err_max']:.3g}" if b else ""
        check(err <= LAPLACE_RTOL, f"(a) Laplace jump {dp:.6f} vs sigma/R = {exact:g}: error {err:.3e} "
                                   f"(<= {LAPLACE_RTOL:g}); |dp - sigma/R| = {abs(dp - exact):.3g}{cur}")

        # (b) Spurious currents.
        um = d["u_max"]
        k = int(np.argmax(um))
        ca = float(um[-1]) * math.sqrt(diam / sigma)
        # spurious.c runs LEVEL 5 to t = D^2/mu, the other levels until f is stationary to 1e-10.
        until = f"t = D^2/mu = {diam**2 / mu:.1f}" if level == 5 else "f stationary to 1e-10"
        bca = f" (Basilisk, LEVEL {level}, run to {until}: {b['Ca_spurious']:.3g})" if b else ""
        check(np.all(np.isfinite(um)) and ca <= CA_MAX[n],
              f"(b) Ca = max|u| sqrt(D/sigma) at t = {t_end:g}: {ca:.3e} <= {CA_MAX[n]:g}{bca}")
        decay = float(um[k] / um[-1]) if um[-1] > 0 else math.inf
        check(decay >= DECAY_MIN[n], f"(b) u_max decays: max {um[k]:.3e} at t = {d['t'][k]:.4g}, last "
                                     f"{um[-1]:.3e}: factor {decay:.3g} >= {DECAY_MIN[n]:g}")
        for tq in (0.1, 0.5, 1, 2, 5, 10, 20):
            if tq < t_end:
                print(f"      u_max at t = {tq:g}: {um[np.searchsorted(d['t'], tq)]:.3e}")

        # (c) Shape.
        e = np.abs(f1 - f0)
        avg, rms, emax = float(e.mean()), float(np.sqrt((e**2).mean())), float(e.max())
        if b:
            bar = 4 * b["shape_err_avg"]
            check(avg <= bar, f"(c) shape error mean |f(T) - f(0)| = {avg:.3e} <= 4 x Basilisk's shape_err_avg "
                              f"{b['shape_err_avg']:.4g} = {bar:.3e} (ratio {avg / bar:.2f})")
            print(f"      rms {rms:.3e} (Basilisk x 2: {2 * b['shape_err_rms']:.3e}), max {emax:.3e} "
                  f"(Basilisk: {b['shape_err_max']:.3e})")
        else:
            check(False, f"(c) no Basilisk reference for LEVEL {level}, La {la:.0f}")

        # (d) The capillary limit sets the step.
        h = min(lx / n, ly / n)
        lim = 0.35 * math.sqrt((rd + ra) * h**3 / (4 * math.pi * sigma))
        dts = d["dt"][1:-2]
        off = float(np.abs(dts / lim - 1).max()) if len(dts) else math.inf
        check(off <= DT_RTOL and max(d["dt"][-2:]) <= lim * (1 + DT_RTOL),
              f"(d) dt = {dts.min():.6g} .. {dts.max():.6g} on every step but the last two ({d['dt'][-2]:.6g}, "
              f"{d['dt'][-1]:.6g}), "
              f"capillary limit 0.35 sqrt((rho_d + rho_a) h^3 / (4 pi sigma)) = {lim:.6g}: max |dt/limit - 1| "
              f"{off:.1e} <= {DT_RTOL:g}")
        mon = [ln for ln in p.stdout.splitlines() if ln.startswith("step") and not ln.startswith("step      0 ")]
        named = sum("(capillary)" in ln for ln in mon)
        end = sum("(end)" in ln for ln in mon)
        check(len(mon) > 0 and named + end == len(mon) and end <= 2,
              f"(d) {named} of {len(mon)} monitor lines say (capillary), {end} (end)")

    print(f"{passed} passed, {failed} failed")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
