#!/usr/bin/python3
"""scripts/plot.py on two finished runs (the output fixtures: an LES lock exchange and an ISPH void dam break).

  check_plot.py LES_DIR SPH_DIR WORK_DIR

--compare writes every figure into a folder of its own beside the first run, not over the first run's PNGs,
with one density column per run; the density colour scale runs from the ambient to the dense density of each
run's options (the void dam break: 0 to 1000 kg/m^3, not one colour for vmin == vmax); the particles are drawn
as discs of the spacing -sph_dx in data units.
"""
import importlib.util

import matplotlib
matplotlib.use("Agg")
import os
import shutil
import subprocess
import sys

les, sph, work = sys.argv[1:4]
plot = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts", "plot.py")
spec = importlib.util.spec_from_file_location("plot", plot)
P = importlib.util.module_from_spec(spec)
spec.loader.exec_module(P)
failed = []


def check(cond, what):
    print(("ok  " if cond else "FAIL") + " " + what)
    if not cond:
        failed.append(what)


# Copies, so that the runs' folders stay as the fixtures left them.
if os.path.isdir(work):
    shutil.rmtree(work)
a, b = os.path.join(work, "les"), os.path.join(work, "sph")
shutil.copytree(les, a)
shutil.copytree(sph, b)
before = set(os.listdir(a))
p = subprocess.run([sys.executable, plot, a, "--compare", b], capture_output=True, text=True)
print(p.stdout + p.stderr)
check(p.returncode == 0, "plot.py --compare exits 0")
folder = os.path.join(work, "compare-les-sph")
got = sorted(os.listdir(folder)) if os.path.isdir(folder) else []
check(got == ["density.png", "diagnostics.png", "front.png"], f"{folder} holds the three figures (has {got})")
check(set(os.listdir(a)) == before, "the first run's folder is left as it was")

r = P.Run(b)
check(r.rho_range() == (0.0, 1000.0), f"void dam break colour range {r.rho_range()} is (0, 1000)")
check(P.Run(a).rho_range() == (998.0, 1012.0), f"lock exchange colour range {P.Run(a).rho_range()}")
check(r.spacing() == 0.004, f"particle spacing {r.spacing()} is -sph_dx 0.004")

# The particles as discs in data units: an EllipseCollection of width dx on the axes' data transform.
import matplotlib.pyplot as plt
from matplotlib.collections import EllipseCollection
fig, ax = plt.subplots()
norm = plt.Normalize(0, 1000)
c = P.draw_particles(ax, [0.1, 0.2], [0.1, 0.1], [1000.0, 1000.0], 0.004, plt.get_cmap("viridis"), norm)
check(isinstance(c, EllipseCollection) and c._units == "xy" and abs(float(max(c._widths)) * 2 - 0.004) < 1e-15,
      "particles drawn as discs of diameter dx in data units")
print(f"{9 - len(failed)} passed, {len(failed)} failed")
sys.exit(1 if failed else 0)
