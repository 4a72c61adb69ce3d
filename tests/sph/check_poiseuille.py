#!/usr/bin/python3
"""ISPH plane Poiseuille start-up flow against the series solution (Morris, Fox & Zhu 1997, section 5.1).

  check_poiseuille.py DCFLOW "MPIEXEC" OUTDIR -n N [--steady-tol E] [--transient-tol E] [--wrap W] [--sgs]
                      -- OPTIONS...

Runs scenes/poiseuille.opts (or what OPTIONS make of it) with snapshots and compares the x velocity of every fluid
particle with the series solution at the snapshot's time (Morris et al. 1997, eq. 34; F, L and nu read from the
run's summary.json):

    u(y, t) = F y (L - y) / (2 nu) - sum_n 4 F L^2 / (nu pi^3 (2n+1)^3) sin((2n+1) pi y / L) e^{-(2n+1)^2 pi^2 nu t / L^2}

The error of a snapshot is max |u - u_exact| over the particles, relative to the steady centre-line speed
F L^2 / (8 nu). The last snapshot (t = t_end, steady to 5e-5 at t_end = 1 s) must be within --steady-tol (the
issue's 2 %); every snapshot at t >= 0.02 s (the start-up, Morris et al.'s Fig. 3 times 0.0225, 0.045, 0.1125,
0.225 s among them) within --transient-tol. With --wrap W the particles must have travelled at least W box lengths
on average (the periodic boundary is crossed, not only present). With --sgs (a run with -sph_sgs smagorinsky) the
last snapshot is compared with the steady profile of the mixing-length viscosity nu + (Cs dx)^2 |du/dy| instead.
"""
import json, os, sys
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from dctest import check_args, check_parser, fail, ok, particle_snapshots, run  # noqa: E402  (the harness's launcher)

ap = check_parser(__doc__)
ap.add_argument("--steady-tol", type=float, default=0.02)
ap.add_argument("--transient-tol", type=float, default=0.03)
ap.add_argument("--wrap", type=float, default=0.0)
ap.add_argument("--sgs", action="store_true",
                help="-sph_sgs smagorinsky: the steady profile of the mixing-length viscosity nu + (Cs dx)^2 |u'|")
a, opts = check_args(ap)

run(a.dcflow, a.mpiexec, a.n, a.out, opts)
with open(os.path.join(a.out, "summary.json")) as f:
    summ = json.load(f)
o = summ["options"]
F, L, nu = float(o["-gravity_x"]), float(o["-domain_ly"]), float(o["-ambient_nu"])
lx = float(o["-domain_lx"])
umax = F * L * L / (8 * nu)


def exact(y, t, terms=400):
    u = F * y * (L - y) / (2 * nu)
    for n in range(terms):
        k = 2 * n + 1
        u -= 4 * F * L**2 / (nu * np.pi**3 * k**3) * np.sin(k * np.pi * y / L) * np.exp(-k * k * np.pi**2 * nu * t / L**2)
    return u


if a.sgs:
    # Steady balance (nu + l^2 |u'|) u' = F (L/2 - y), l = Cs dx (the Smagorinsky eddy viscosity of a simple
    # shear, |S| = |u'|): u' = sign(s) (sqrt(nu^2 + 4 l^2 F |s|) - nu) / (2 l^2), s = L/2 - y, integrated from
    # the wall. The laminar profile must be off by more than three bounds, or the check could not fail.
    if summ.get("sph_sgs") != "smagorinsky":
        fail("--sgs needs a run with -sph_sgs smagorinsky")
    l = summ["sph_sgs_cs"] * summ["sph_dx"]
    yy = np.linspace(0, L, 20001)
    sv = L / 2 - yy
    du = np.sign(sv) * (np.sqrt(nu * nu + 4 * l * l * F * np.abs(sv)) - nu) / (2 * l * l)
    uu = np.concatenate([[0], np.cumsum(0.5 * (du[1:] + du[:-1]) * np.diff(yy))])
    t, (y, u, kind) = list(particle_snapshots(a.out, ("y", "u", "kind")))[-1]
    fl = kind == 0
    ue = np.interp(y[fl], yy, uu)
    ref = float(np.max(uu))
    err = float(np.max(np.abs(u[fl] - ue)) / ref)
    lam = umax / ref - 1
    print(f"t = {t:.3f} s: l = Cs dx = {l:.3e} m, nu_t max {summ['sph_sgs_nut_max']:.3e} (nu {nu:.1e}) m^2/s; "
          f"u_max {np.max(u[fl]):.5e} against the mixing-length {ref:.5e} (laminar {umax:.5e}: {100 * lam:+.1f} %) m/s; "
          f"max error {100 * err:.3f} % of it (bound {100 * a.steady_tol:g} %)")
    if not abs(lam) > 3 * a.steady_tol:
        fail("the laminar profile is within three bounds of the mixing-length one: the check cannot tell them apart")
    if not err <= a.steady_tol:
        fail(f"steady mixing-length profile off by {100 * err:.3f} % > {100 * a.steady_tol:g} %")
    ok(2)

rows = []
for t, (y, u, kind) in particle_snapshots(a.out, ("y", "u", "kind")):
    fl = kind == 0
    ue = exact(y[fl], t)
    err = float(np.max(np.abs(u[fl] - ue)) / umax)
    rows.append((t, err, float(np.max(u[fl])), float(np.max(ue))))
    print(f"t = {t:.4f} s: u_max {np.max(u[fl]):.5e} (series {np.max(ue):.5e}) m/s, max error {100 * err:.3f} % of F L^2/(8 nu)")
if not rows:
    fail("no snapshot")
t_end, steady = rows[-1][0], rows[-1][1]
trans = max(e for t, e, _, _ in rows if t >= 0.02)
print(f"steady (t = {t_end:.3f} s) error {100 * steady:.3f} % (bound {100 * a.steady_tol:g} %); worst start-up error "
      f"{100 * trans:.3f} % (bound {100 * a.transient_tol:g} %)")
if not steady <= a.steady_tol:
    fail(f"steady Poiseuille profile off by {100 * steady:.3f} % > {100 * a.steady_tol:g} %")
if not trans <= a.transient_tol:
    fail(f"start-up profile off by {100 * trans:.3f} % > {100 * a.transient_tol:g} %")
if a.wrap > 0:
    # Mean distance travelled: the bulk speed (2/3 of the centre-line speed) integrated over the snapshots.
    travelled = float(np.trapz([2 / 3 * r[2] for r in rows], [r[0] for r in rows]))
    print(f"mean distance travelled {travelled:.3e} m = {travelled / lx:.2f} box lengths (at least {a.wrap:g})")
    if not travelled >= a.wrap * lx:
        fail(f"the particles travelled {travelled / lx:.2f} box lengths < {a.wrap:g}: the periodic boundary is not crossed")
ok()
