#!/usr/bin/python3
"""Miscible against immiscible lock exchange (Ghasemi et al. 2010, section 7): run both scenes on the same grid and
ranks, then check that the miscible front is at least as fast as the paper's immiscible one.

  check_miscible.py DCFLOW "MPIEXEC" OUTDIR -n 2 --opts PETSC_OPTIONS_DIR [--band 0.40,0.50] [--slack 0]
                    [--immiscible-scene lock_exchange_paper] -- OPTIONS...

The immiscible scene is the paper's, scenes/lock_exchange_paper.opts: VOF with the surface tension it names,
sigma = 0.07 N/m ("the value for the pure water", its section 2-2). The miscible one is
scenes/lock_exchange_miscible.opts: the density a scalar diffusing with kappa = 1.5e-9 m^2/s. OPTIONS (method,
grid) go to both. The paper found its miscible front the faster one, closer to Hacker et al.'s (1996)
experiment (its section 7); here the nose Froude number Fr = U / sqrt(g'H), fitted over the slumping phase, of
the miscible run must be at least the immiscible one's less --slack, both in --band (Benjamin 1968 / Shin,
Dalziel & Linden 2004: 0.5 for the energy-conserving current, real ones a few percent to ~15 % slower), and the
miscible scalar must stay in [0, 1] with its dense mass conserved (the bounded transport of effect diffusion).
"""
import json, os, sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from dctest import check_args, check_parser, fail, ok, read_diag, run  # noqa: E402  (the harness's launcher)

ap = check_parser(__doc__)
ap.add_argument("--opts", required=True, help="the petsc_options folder")
ap.add_argument("--band", default="0.40,0.50")
ap.add_argument("--slack", type=float, default=0.0)
ap.add_argument("--immiscible-scene", default="lock_exchange_paper",
                help="the scene to race (lock_exchange: the same VOF without surface tension)")
a, opts = check_args(ap)
lo, hi = (float(v) for v in a.band.split(","))
res = {}
for name, scene in (("immiscible", a.immiscible_scene), ("miscible", "lock_exchange_miscible")):
    out = os.path.join(a.out, name)
    run(a.dcflow, a.mpiexec, a.n, out, ["-options_file", os.path.join(a.opts, "scenes", scene + ".opts")] + opts)
    s = json.load(open(os.path.join(out, "summary.json")))
    res[name] = (s, read_diag(out))
    print(f"{name:10s} ({scene}): effects {','.join(s['effects'])}; nose Fr {s['nose_fr']:.4f}, bottom-row Fr "
          f"{s['front_fr']:.4f}, nose at the end {s['nose_x']:.4f} m, {s['steps']} steps, wall {s['wall_s']:.1f} s")
(si, di), (sm, dm) = res["immiscible"], res["miscible"]
if "interface" not in si["effects"] or "diffusion" not in sm["effects"]:
    fail("the scenes do not list interface (immiscible) and diffusion (miscible)")
for name, (s, d) in res.items():
    if not lo <= s["nose_fr"] <= hi:
        fail(f"{name} nose Fr {s['nose_fr']:.4f} outside [{lo}, {hi}]")
fmin, fmax = min(dm["f_min"]), max(dm["f_max"])
m0, m1 = dm["mass_dense"][0], dm["mass_dense"][-1]
print(f"miscible scalar in [{fmin:.3e}, 1 + {fmax - 1:.3e}]; dense mass change {abs(m1 - m0) / m0:.2e}")
if fmin < -1e-12 or fmax > 1 + 1e-12:
    fail("the miscible scalar left [0, 1]")
if abs(m1 - m0) > 1e-9 * m0:
    fail("the miscible dense mass changed by more than 1e-9")
diff = sm["nose_fr"] / si["nose_fr"] - 1
print(f"miscible / immiscible nose Fr - 1 = {100 * diff:+.2f} % (at least {-100 * a.slack:.2f} %)")
if diff < -a.slack:
    fail(f"the miscible front (Fr {sm['nose_fr']:.4f}) is slower than the immiscible one ({si['nose_fr']:.4f})")
ok(4)
