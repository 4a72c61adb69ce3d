#!/usr/bin/python3
"""The VOF-LES on a 3D grid, by the Taylor-Green vortex (scenes/taylor_green_3d.opts: a periodic cube of side
2 pi, u = sin x cos y cos z, v = -cos x sin y cos z, w = 0; one fluid) and the lock exchange
(scenes/lock_exchange.opts, lock_exchange_3d.opts: the interface, gravity).

  check_les3d.py DCFLOW "MPIEXEC ..." OUT --case CASE [-n 2] [-- EXTRA dcflow OPTIONS]

Cases:
  plane       A 3D grid one cell deep with periodic front and back is the 2D grid: the 2D periodic vortex
              (scenes/taylor_green_periodic.opts, 32 x 32) against the same box given -domain_lz 2 pi and
              -les_nz 1, whose cell sits at z = pi (cos z = -1: the 2D vortex with its sign changed, which
              is the vortex moved by pi along x). The 3D run's u, v, p at t = 1 s against the 2D run's moved
              by half the box (16 cells), w = 0, to 1e-8 (u, v) and 1e-7 (p) of their largest magnitude:
              the solvers' tolerances only (measured 2.3e-10 and 1.6e-9). With the pressure matrix's entries
              inserted instead of added (a one-cell periodic direction names one column twice) max |div u|
              after the projection is 1.3e-3 (bound 1e-6).
  decay       At Re = 1 (nu = 1 m^2/s) the vortex decays as a Stokes flow: E(t) = E0 exp(-6 nu t) (each
              component an eigenfunction of the Laplacian with eigenvalue -3 k^2, k = 1; the nonlinear
              transfer is of order Re^2 here). The decay rate over E/E0 = exp(-1/2) on 24^3 cells within 1 %
              of 6 nu (measured 0.9960; the discrete Laplacian's own 3 k^2 (1 - (k h)^2 / 12) is 0.9943).
              Without the z terms of the viscous stress the rate is 2/3 of it.
  transition  At Re = 1600 on 32^3 cells to t = 10 s the vortex stretches (the z terms of the convection) and
              breaks down: the dissipation rate -dE/dt (per unit mass) rises from 6 nu E0 = 4.7e-4 to a peak
              in [0.009, 0.016] m^2/s^3 (the 512^3 spectral DNS peaks at 0.0127 near t = 9 s: van Rees et
              al. 2011, Brachet et al. 1983) at t in [4, 10] s (the coarse grid's peak comes early: measured
              0.0127 at t = 5.7 s). Without the z terms of the convection and the viscous stress the
              peak is 0.036 m^2/s^3.
  central     -les_convection central on the vortex without viscosity (nu = 1e-9, 16^3 cells, t = 4 s, the
              cascade to the grid scale under way): the staggered grid's kinetic energy (each face's square, half
              in each of its cells) kept to 1e-3 at Courant 0.15 (measured +3.0e-4), four times less at half the
              step (measured 4.1: the drift is BDF2's with extrapolated convection alone), where van Leer's
              limiter dissipates 20 %. Upwinded faces or the energy of the cell-centred mean velocities
              (-5.6 %: the mean filters out the grid-scale waves the cascade fills) fail it.
  lock_plane  The 2D lock exchange (100 x 10 cells, t = 3 s) against the same channel given a one-cell periodic
              depth: f, u, v, p at the end, the front and the dense mass, to 1e-8 of their largest magnitude (p:
              1e-7). This is the 3D interface (Youngs' normal from the 3x3x3 block, the plane-cube relations with
              a zero component, three sweeps whose x and y order alternates as the 2D sweeps do), gravity and
              the diagnostics on a 3D grid against the 2D code. Measured 4e-15 (f), 3e-14 (p).
  lock_plane_z  The same 2D lock exchange turned to run along z: a grid two periodic cells across x (the DMDA
              wants as many as its stencil width there), the channel along z (100 cells, walls front and back, the lock at z < 0.3 m). The 3D run's f, w, v, p on its
              (z, y) plane against the 2D run's f, u, v, p on (x, y), to the same tolerances: the z terms of
              the convection, the viscous stress, the projection and the VOF sweep against the 2D code's x
              terms. Measured 7e-10 (the pressure solve's tolerance: the two x cells differ by as much).
  miscible_plane, miscible_plane_z  The same two comparisons for the miscible lock exchange
              (scenes/lock_exchange_miscible.opts, effect diffusion): the 3D scalar's three TVD sweeps and
              7-point diffusion against the 2D code's, f, u, v, p to the same tolerances.
  lock        The 3D lock exchange (scenes/lock_exchange_3d.opts) on 100 x 10 x 6 cells to t = 5 s: the front's
              Froude number U / sqrt(g'H) in [0.40, 0.50] (Benjamin 1968's energy-conserving 0.5; the no-slip
              floor's DNS 0.407, Haertel et al. 2000), the dense mass kept to 1e-9, f in [0, 1] up to round-off.
  gate        The lock's gate perturbed along the span (-dense_region_perturb 0.02 on 60 x 20 x 10 cells of
              1 cm, the channel 0.6 m long and 0.1 m wide): each z column's dense volume per row puts the gate at
              0.3 m + 0.02 m times the documented shape (spanwise modes 1..8 of equal amplitude, phases from the
              linear congruential sequence of Numerical Recipes seeded 20070524, scaled to a largest magnitude
              of 1; evaluated here apart from the code), averaged over the column's 16 sample planes, to 0.05
              of a cell; the dense volume that of the flat lock to 1e-3 (the modes' mean is 0); the flat gate
              (-dense_region_perturb 0) puts every column at 0.3 m. A shape dropped, halved or not periodic fails it.
  drop        The static drop in 3D (scenes/static_droplet_3d.opts: a sphere of D = 0.8, sigma = 1, La = 12000)
              on 32^3 cells to t = 0.2 s: the Laplace jump (mean p where f > 0.999 less the mean where f <
              0.001) within 2 % of 2 sigma / R = 5 (measured -0.54 %; a wrong sign or factor in the mean
              curvature fails it), the volume kept to 1e-10, and the spurious currents' capillary number Ca =
              max |u| sqrt(D / sigma) at t = 0.2 s below 0.15: measured 0.064 (0.090 at most), where the 2D
              drop has 2e-7. The heights' curvature spreads by +-2 % over the interfacial cells (4.91..5.09
              at R / h = 12.8, the same with 160^3 samples of the initial fractions instead of 64^3), and
              that imbalance drives the currents; the bound records the present state, not a target.
  pfmg        hypre's structured multigrid (-ppe_pc_type pfmg, smg on a hypre struct matrix) on the 3D lock
              exchange walled on every side (60 x 10 x 6, t = 2 s): the front, kinetic energy and mass of every row
              BoomerAMG's to 1e-6 (the solves' tolerance; measured identical to 8 digits). PETSc 3.18's
              MatZeroEntries on that matrix clears only its ghost layer, so an assembly added to it doubles the
              operator on the second step: the front then runs 13 % off. Refused in one line with a periodic side
              and in 2D, where PETSc 3.18 builds no struct matrix.
Prints each check; exits 1 on any failure.
"""
import argparse, csv, json, os, shlex, shutil, subprocess, sys

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
OPTS = os.path.join(HERE, "..", "..", "petsc_options")
TWO_PI = "6.283185307179586"
failures, passes = [], []


def check(ok, what):
    print(("PASS " if ok else "FAIL ") + what)
    (passes if ok else failures).append(what)


def run(a, name, opts):
    out = os.path.join(a.out, name)
    shutil.rmtree(out, ignore_errors=True)
    cmd = shlex.split(a.mpiexec) + ["-n", str(a.n), a.dcflow] + opts + a.extra + ["-output_dir", out]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        print(p.stdout[-2000:], p.stderr[-2000:])
        sys.exit(f"FAIL: {name}: dcflow exit {p.returncode}")
    rows = list(csv.DictReader(open(os.path.join(out, "diagnostics.csv"))))
    return out, {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def last_snapshot(out):
    rows = list(csv.DictReader(open(os.path.join(out, "snapshots.csv"))))
    with h5py.File(os.path.join(out, rows[-1]["file"]), "r") as h:
        return {k: np.squeeze(np.asarray(h[k])) for k in ("u", "v", "p") + (("w",) if "w" in h else ())}


def energy(d):
    return d["kinetic_energy"] / (2 * np.pi) ** 3  # per unit volume (rho = 1 kg/m^3)


def case_plane(a):
    scene = ["-options_file", os.path.join(OPTS, "scenes", "taylor_green_periodic.opts"),
             "-options_file", os.path.join(OPTS, "methods", "les.opts"), "-les_nx", "32", "-les_ny", "32",
             "-t_end", "1", "-output_every", "1"]
    o2, _ = run(a, "plane_2d", scene)
    o3, d3 = run(a, "plane_3d", scene + ["-domain_lz", TWO_PI, "-bc_front", "periodic", "-bc_back", "periodic",
                                         "-les_nz", "1"])
    s2, s3 = last_snapshot(o2), last_snapshot(o3)
    for f, tol in (("u", 1e-8), ("v", 1e-8), ("p", 1e-7)):
        moved = np.roll(s2[f], -s2[f].shape[1] // 2, axis=1)  # f(x + pi, y)
        err = np.abs(s3[f] - moved).max() / np.abs(s2[f]).max()
        check(err <= tol, f"plane: {f} of the one-cell 3D grid = {f}(x + pi, y) of the 2D grid: "
                          f"{err:.2e} of max |{f}| <= {tol:.0e}")
    check(np.abs(s3["w"]).max() <= 1e-12, f"plane: w = 0 (max |w| {np.abs(s3['w']).max():.1e})")
    check(d3["div_max"].max() <= 1e-6, f"plane: max |div u| {d3['div_max'].max():.1e} <= 1e-6")


def case_lock_plane(a, scene_file="lock_exchange.opts", name="lock_plane"):
    scene = ["-options_file", os.path.join(OPTS, "scenes", scene_file),
             "-options_file", os.path.join(OPTS, "methods", "les.opts"), "-les_nx", "100", "-les_ny", "10",
             "-t_end", "3", "-output_every", "3"]
    o2, d2 = run(a, name + "_2d", scene)
    o3, d3 = run(a, name + "_3d", scene + ["-domain_lz", "0.05", "-bc_front", "periodic", "-bc_back", "periodic",
                                        "-les_nz", "1"])
    s2, s3 = last_snapshot(o2), last_snapshot(o3)
    with h5py.File(os.path.join(o2, "snap_00001.h5"), "r") as h:
        s2["f"] = np.asarray(h["f"])
    with h5py.File(os.path.join(o3, "snap_00001.h5"), "r") as h:
        s3["f"] = np.squeeze(np.asarray(h["f"]))
    for f, tol in (("f", 1e-8), ("u", 1e-8), ("v", 1e-8), ("p", 1e-7)):
        err = np.abs(s3[f] - s2[f]).max() / np.abs(s2[f]).max()
        check(err <= tol, f"{name}: {f} of the one-cell 3D grid = the 2D grid's: {err:.2e} of max |{f}| "
                          f"<= {tol:.0e}")
    check(len(d2["t"]) == len(d3["t"]), f"{name}: the same steps ({len(d2['t'])}, {len(d3['t'])})")
    for c, scale in (("front_x", 1), ("mass_dense", 0.05)):  # the 3D mass: per 0.05 m of depth
        err = np.abs(d3[c] - scale * d2[c]).max() / (scale * np.abs(d2[c]).max())
        check(err <= 1e-8, f"{name}: {c} = the 2D run's{' x 0.05 m' if scale != 1 else ''}: {err:.2e}")


def case_lock_plane_z(a, scene_file="lock_exchange.opts", name="lock_plane_z"):
    base = ["-options_file", os.path.join(OPTS, "scenes", scene_file),
            "-options_file", os.path.join(OPTS, "methods", "les.opts"), "-t_end", "3", "-output_every", "3"]
    o2, d2 = run(a, name + "_2d", base + ["-les_nx", "100", "-les_ny", "10"])
    o3, d3 = run(a, name + "_3d", base + ["-domain_lx", "0.04", "-domain_lz", "2.0", "-bc_left", "periodic",
                                        "-bc_right", "periodic", "-bc_front", "wall", "-bc_back", "wall",
                                        "-dense_region", "0,0,0,0.04,0.2,0.3", "-les_nx", "2", "-les_ny", "10",
                                        "-les_nz", "100"])
    fields = {}
    for o, key in ((o2, "2d"), (o3, "3d")):
        with h5py.File(os.path.join(o, "snap_00001.h5"), "r") as h:
            fields[key] = {k: np.squeeze(np.asarray(h[k])) for k in ("f", "u", "v", "p") + (("w",) if key == "3d" else ())}
    f2, f3 = fields["2d"], fields["3d"]
    for f2n, f3n, tol in (("f", "f", 1e-8), ("u", "w", 1e-8), ("v", "v", 1e-8), ("p", "p", 1e-7)):
        a3 = f3[f3n][:, :, 0].T  # (nz, ny, x = 0) -> (ny, nz): the 2D (ny, nx)
        err = np.abs(a3 - f2[f2n]).max() / np.abs(f2[f2n]).max()
        check(err <= tol, f"{name}: {f3n} on the 3D grid's (z, y) plane = {f2n} of the 2D grid: {err:.2e} "
                          f"of max |{f2n}| <= {tol:.0e}")
        spread = np.abs(f3[f3n][:, :, 1] - f3[f3n][:, :, 0]).max() / np.abs(f2[f2n]).max()
        check(spread <= tol, f"{name}: {f3n} the same in both x cells to {spread:.1e} <= {tol:.0e}")
    check(len(d2["t"]) == len(d3["t"]), f"{name}: the same steps ({len(d2['t'])}, {len(d3['t'])})")
    err = np.abs(d3["mass_dense"] - 0.04 * d2["mass_dense"]).max() / (0.04 * d2["mass_dense"].max())
    check(err <= 1e-8, f"{name}: mass_dense = the 2D run's x 0.04 m: {err:.2e}")


def case_lock(a):
    _, d = run(a, "lock", ["-options_file", os.path.join(OPTS, "scenes", "lock_exchange_3d.opts"),
                           "-options_file", os.path.join(OPTS, "methods", "les.opts"), "-les_nx", "100",
                           "-les_ny", "10", "-les_nz", "6", "-t_end", "5"])
    summary = json.load(open(os.path.join(a.out, "lock", "summary.json")))
    fr = summary["front_fr"]
    check(fr is not None and 0.40 <= fr <= 0.50, f"lock: front Froude number {fr} in [0.40, 0.50]")
    m = d["mass_dense"]
    check(np.abs(m / m[0] - 1).max() <= 1e-9, f"lock: dense mass kept to {np.abs(m / m[0] - 1).max():.1e}")
    check(d["f_min"].min() >= -1e-12 and d["f_max"].max() <= 1 + 1e-12,
          f"lock: f in [{d['f_min'].min():.2e}, {d['f_max'].max():.6f}]")


def gate_shape(z, lz):
    """-dense_region_perturb's spanwise shape (src/common/scene.cpp, Scene::GateShape), from its description."""
    def raw(z):
        r, s = 20070524, np.zeros_like(z)
        for m in range(1, 9):
            r = (1664525 * r + 1013904223) % 4294967296
            s = s + np.cos(2 * np.pi * m * z / lz + 2 * np.pi * r / 4294967296.0)
        return s
    return raw(z) / np.abs(raw((np.arange(4096) + 0.5) * lz / 4096)).max()


def case_gate(a):
    base = ["-options_file", os.path.join(OPTS, "scenes", "lock_exchange_3d.opts"),
            "-options_file", os.path.join(OPTS, "methods", "les.opts"), "-domain_lx", "0.6", "-les_nx", "60",
            "-les_ny", "20", "-les_nz", "10", "-t_end", "1e-3", "-output_every", "1"]
    dx, lz, nz, amp = 0.01, 0.1, 10, 0.02
    z = (np.arange(nz)[:, None] + (np.arange(16)[None, :] + 0.5) / 16) * lz / nz
    expected = 0.3 + amp * gate_shape(z, lz).mean(axis=1)
    for name, opts, want in (("gate", ["-dense_region_perturb", repr(amp)], expected),
                             ("gate_flat", ["-dense_region_perturb", "0"], np.full(nz, 0.3))):
        out, _ = run(a, name, base + opts)
        with h5py.File(os.path.join(out, "snap_00000.h5"), "r") as h:
            f = np.asarray(h["f"])  # (nz, ny, nx)
        x_gate = f.sum(axis=2) * dx  # per (z, y): the dense length of the row
        err = np.abs(x_gate - want[:, None]).max() / dx
        check(err <= 0.05, f"{name}: each column's gate at 0.3 m + {amp if opts else 0} m x the shape, to "
                           f"{err:.3f} of a cell (bound 0.05); the gate spans {x_gate.min():.4f}..{x_gate.max():.4f} m")
        vol = f.sum() * dx ** 3
        check(abs(vol / (0.3 * 0.2 * 0.1) - 1) <= 1e-3, f"{name}: dense volume {vol:.6e} m^3, "
                                                           f"{abs(vol / 0.006 - 1):.1e} from the flat lock's")


def case_drop(a):
    out, d = run(a, "drop", ["-options_file", os.path.join(OPTS, "scenes", "static_droplet_3d.opts"),
                             "-options_file", os.path.join(OPTS, "methods", "les.opts"), "-les_nx", "32", "-les_ny",
                             "32", "-les_nz", "32", "-t_end", "0.2", "-output_every", "0.2"])
    with h5py.File(os.path.join(out, "snap_00001.h5"), "r") as h:
        f, p = np.asarray(h["f"]), np.asarray(h["p"])
    jump = p[f > 0.999].mean() - p[f < 0.001].mean()
    check(abs(jump / 5 - 1) <= 0.02, f"drop: Laplace jump {jump:.4f}, {100 * (jump / 5 - 1):+.2f} % of 2 sigma / R = 5 "
                                     "(bound 2 %)")
    ca = d["u_max"][-1] * np.sqrt(0.8)
    check(ca <= 0.15, f"drop: Ca = max |u| sqrt(D / sigma) = {ca:.2e} at t = 0.2 s (bound 0.15; the largest over "
                      f"the run {d['u_max'].max() * np.sqrt(0.8):.2e})")
    m = d["mass_dense"]
    check(np.abs(m / m[0] - 1).max() <= 1e-10, f"drop: volume kept to {np.abs(m / m[0] - 1).max():.1e}")


def case_pfmg(a):
    walled = ["-options_file", os.path.join(OPTS, "scenes", "lock_exchange_3d.opts"), "-options_file",
              os.path.join(OPTS, "methods", "les.opts"), "-les_nx", "60", "-les_ny", "10", "-les_nz", "6",
              "-t_end", "2", "-bc_front", "wall", "-bc_back", "wall"]
    _, ref = run(a, "pfmg_hypre", walled)
    for pc in ("pfmg", "smg"):
        _, d = run(a, f"pfmg_{pc}", walled + ["-ppe_pc_type", pc])
        for k in ("front_x", "kinetic_energy", "mass_dense"):
            err = np.abs(d[k] - ref[k]).max() / np.abs(ref[k]).max()
            check(len(d[k]) == len(ref[k]) and err <= 1e-6,
                  f"pfmg: {k} under -ppe_pc_type {pc} = BoomerAMG's to {err:.1e} (bound 1e-6, the solves' "
                  f"tolerance)")
        check(d["ppe_iterations"].max() < 100, f"pfmg: {pc} at most {d['ppe_iterations'].max():.0f} iterations "
                                                "a step")
    # Where PETSc 3.18 builds no struct matrix: refused in one line, no results.
    for name, opts, want in (("periodic", ["-options_file", os.path.join(OPTS, "scenes", "lock_exchange_3d.opts")],
                              "has no periodic sides"),
                             ("2d", ["-options_file", os.path.join(OPTS, "scenes", "lock_exchange.opts")],
                              "takes a 3D grid")):
        out = os.path.join(a.out, f"pfmg_{name}")
        shutil.rmtree(out, ignore_errors=True)
        cmd = shlex.split(a.mpiexec) + ["-n", str(a.n), a.dcflow] + opts + [
            "-options_file", os.path.join(OPTS, "methods", "les.opts"), "-ppe_pc_type", "pfmg", "-output_dir", out]
        p = subprocess.run(cmd, capture_output=True, text=True)
        errors = [l for l in p.stderr.splitlines() if l.startswith("dcflow: error:")]
        check(p.returncode == 1 and len(errors) == 1 and want in errors[0]
              and not os.path.exists(os.path.join(out, "diagnostics.csv")),
              f"pfmg: {name}: refused in one line, no results (exit {p.returncode}: {errors[:1]})")


def case_decay(a):
    nu = 1.0
    t_end = 0.5 / (6 * nu)
    _, d = run(a, "decay", ["-options_file", os.path.join(OPTS, "scenes", "taylor_green_3d.opts"),
                            "-options_file", os.path.join(OPTS, "methods", "les.opts"),
                            "-les_nx", "24", "-les_ny", "24", "-les_nz", "24", "-ambient_nu", str(nu),
                            "-t_end", repr(t_end)])
    e = energy(d)
    rate = -np.log(e[-1] / e[0]) / d["t"][-1]
    check(abs(rate / (6 * nu) - 1) <= 0.01, f"decay: energy decay rate / (6 nu) = {rate / (6 * nu):.4f}, "
                                            "within 1 % of 1 (the Stokes decay)")


def case_transition(a):
    _, d = run(a, "transition", ["-options_file", os.path.join(OPTS, "scenes", "taylor_green_3d.opts"),
                                 "-options_file", os.path.join(OPTS, "methods", "les.opts"),
                                 "-les_nx", "32", "-les_ny", "32", "-les_nz", "32", "-t_end", "10"])
    t, e = d["t"], energy(d)
    eps = -np.gradient(e, t)
    k = int(np.argmax(eps))
    check(abs(e[0] / 0.125 - 1) <= 0.02, f"transition: E0 = {e[0]:.5f} within 2 % of 1/8 (the staggered "
                                         "grid's energy of the face values)")
    check(0.009 <= eps[k] <= 0.016, f"transition: peak dissipation {eps[k]:.5f} m^2/s^3 in [0.009, 0.016] "
                                    "(DNS 0.0127, van Rees et al. 2011)")
    check(4 <= t[k] <= 10, f"transition: the peak at t = {t[k]:.2f} s in [4, 10] s (DNS: 9 s)")
    check(eps[k] >= 10 * 6 * 6.25e-4 * e[0], f"transition: the peak {eps[k] / (6 * 6.25e-4 * e[0]):.1f} times "
                                              "the laminar 6 nu E0, at least 10")


def case_central(a):
    base = ["-options_file", os.path.join(OPTS, "scenes", "taylor_green_3d.opts"), "-options_file",
            os.path.join(OPTS, "methods", "les.opts"), "-les_nx", "16", "-les_ny", "16", "-les_nz", "16",
            "-ambient_nu", "1e-9", "-t_end", "4"]
    drift = {}
    for scheme, cfl in (("central", 0.15), ("central", 0.075), ("vanleer", 0.15)):
        _, d = run(a, f"central_{scheme}_{cfl}", base + ["-les_convection", scheme, "-les_cfl", str(cfl)])
        drift[(scheme, cfl)] = d["kinetic_energy"][-1] / d["kinetic_energy"][0] - 1
    c1, c2, v = drift[("central", 0.15)], drift[("central", 0.075)], drift[("vanleer", 0.15)]
    check(abs(c1) <= 1e-3, f"central: the inviscid vortex's energy kept to {c1:+.1e} at t = 4 s (bound 1e-3)")
    check(abs(c1) >= 3 * abs(c2), f"central: half the step, {abs(c1 / c2):.1f} times less drift (at least 3: the "
                                  "time scheme's second order, so the space discretisation conserves it)")
    check(v <= -0.1, f"central: van Leer's limiter dissipates {-v:.0%} of the same energy (at least 10 %)")


def main():
    p = argparse.ArgumentParser()
    p.add_argument("dcflow")
    p.add_argument("mpiexec")
    p.add_argument("out")
    p.add_argument("--case", required=True, choices=["plane", "decay", "transition", "lock_plane", "lock_plane_z",
                                                       "lock", "gate", "drop", "pfmg", "miscible_plane", "miscible_plane_z",
                                                       "central"])
    p.add_argument("-n", type=int, default=2)
    argv = sys.argv[1:]
    k = argv.index("--") if "--" in argv else len(argv)  # what follows '--' goes to every run
    a = p.parse_args(argv[:k])
    a.extra = argv[k + 1:]
    os.makedirs(a.out, exist_ok=True)
    {"plane": case_plane, "decay": case_decay, "transition": case_transition, "lock_plane": case_lock_plane,
     "lock_plane_z": case_lock_plane_z, "lock": case_lock, "gate": case_gate,
     "miscible_plane": lambda a: case_lock_plane(a, "lock_exchange_miscible.opts", "miscible_plane"),
     "miscible_plane_z": lambda a: case_lock_plane_z(a, "lock_exchange_miscible.opts", "miscible_plane_z"), "drop": case_drop, "pfmg": case_pfmg,
     "central": case_central}[a.case](a)
    print(f"{len(passes)} passed, {len(failures)} failed")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
