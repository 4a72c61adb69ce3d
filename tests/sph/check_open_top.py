#!/usr/bin/python3
"""The side walls of an ISPH box with an open top (-bc_top open) hold a run-up that climbs above the box.

  check_open_top.py DCFLOW "MPIEXEC" OUTDIR -n N --lx LX --ly LY --walls W -- OPTIONS...

Under an open top the particle generator lets the side walls rise to 1.5 times the box height: the free
surface may climb above the box, and the walls must go on holding it. The run (a dam break that hits the far
wall) must end normally with --walls wall particles (side walls that high), its water must climb above the box's
top by 10 % at least (otherwise the test shows nothing about the walls above it), and no fluid particle of any
snapshot may stand outside the side walls, 0 <= x <= LX.
"""
import json, os, sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from dctest import check_args, check_parser, fail, ok, particle_snapshots, read_diag, run  # noqa: E402

ap = check_parser(__doc__)
ap.add_argument("--lx", type=float, required=True)
ap.add_argument("--ly", type=float, required=True)
ap.add_argument("--walls", type=int, required=True)  # the wall particles of side walls rising to --rise LY
a, opts = check_args(ap)

run(a.dcflow, a.mpiexec, a.n, a.out, opts)
s = json.load(open(os.path.join(a.out, "summary.json")))
if int(s["wall_particles"]) != a.walls:
    fail(f"{s['wall_particles']} wall particles, not the {a.walls} of side walls that rise above the open top")
ymax = max(read_diag(a.out)["y_max"])
print(f"highest fluid particle over the run: y = {ymax:.4f} m (box top {a.ly} m)")
if not ymax > 1.1 * a.ly:
    fail(f"the run-up reached y = {ymax:.4f} m only: it never climbed above the box (top {a.ly} m)")
worst = 0.0
for t, (x, kind) in particle_snapshots(a.out, ("x", "kind")):
    fx = x[kind == 0]
    worst = max(worst, -fx.min(), fx.max() - a.lx)
print(f"farthest fluid particle outside the side walls over the snapshots: {worst:.2e} m")
if worst > 0:
    fail(f"a fluid particle stood {worst:.3e} m outside a side wall")
ok()
