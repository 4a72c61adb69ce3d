#!/usr/bin/python3
"""dcflow VOF-LES side by side with OpenFOAM interFoam: same scene, mesh, core count and end time (issue 5).

  bench/openfoam_compare.py [--case dam|lock|lock3d|both] [--dam-grid 160x60] [--lock-grid 400x40]
                            [--lock3d-grid 400x40x20] [--ranks 2] [--install] [--tag TAG]

--install installs Debian's `openfoam` package first (apt-get, as root); without it the script needs interFoam on
PATH. For each case it writes an interFoam case into out/openfoam[_TAG]/<case>/ (blockMesh, setFields,
decomposePar, `mpirun -np R interFoam -parallel`, reconstructPar), runs dcflow on the same grid and ranks
(methods/les.opts), and reports the wall time to the end time, the time per cell-step, the front position and
the ratios. The interFoam set-up is its damBreak tutorial's (OpenFOAM v1912: Euler, MULES with vanLeer, PCG + DIC,
maxCo 1, laminar, linearUpwind momentum) but for the lock exchange's momentum, bounded as dcflow's (limitedLinearV 1:
with linearUpwind interFoam's head rides over a film of fresh water on the floor, bench/openfoam_study.py), in the scene's closed box with no-slip walls and the scene's fluids, no surface tension (the
dcflow scenes have none). The front is the bottom cell row's last cell with a dense fraction above 1/2, for both
codes (docs/design.md's front_x). Dam break: error in Z against Martin & Moyce (1952) as in
tests/validation/check_dam_break.py; lock exchange: Fr fitted over t/t0 in [2, end]. lock3d: the lock exchange of
scenes/lock_exchange_3d.opts, 0.1 m deep with periodic front and back (cyclic patches in interFoam), dcflow's gate
flat (-dense_region_perturb 0) as interFoam's box; the front of the spanwise-averaged bottom row for both.
Results: bench/results/openfoam_compare[_TAG].{csv,md}, openfoam_compare[_TAG].png.
"""
import argparse, csv, json, os, re, shutil, subprocess, sys, time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from benchlib import DCFLOW, ENV, MPIEXEC, ROOT, front_distances, machine, martin_moyce, parse  # noqa: E402
from benchlib import results_path, write_csv  # noqa: E402

OPTS = os.path.join(ROOT, "petsc_options")
# The scenes as in petsc_options/scenes/{dam_break,lock_exchange}.opts (read by hand: keep in step).
SCENES = {
    "dam": dict(lx=0.8, ly=0.3, box=(0.0, 0.0, 0.1, 0.2), dense=(1000.0, 1e-6), light=(1.2, 1.5e-5), t_end=0.25,
                opts="dam_break.opts", write=0.005, top="wall", udiv="linearUpwind grad(U)"),
    "lock": dict(lx=2.0, ly=0.2, box=(0.0, 0.0, 0.3, 0.2), dense=(1012.0, 1e-6), light=(998.0, 1e-6), t_end=12.0,
                 opts="lock_exchange.opts", write=0.1, top="slip", udiv="limitedLinearV 1"),
    "lock3d": dict(lx=2.0, ly=0.2, lz=0.1, box=(0.0, 0.0, 0.3, 0.2), dense=(1012.0, 1e-6), light=(998.0, 1e-6),
                   t_end=12.0, opts="lock_exchange_3d.opts", write=0.1, top="slip", udiv="limitedLinearV 1"),
}
HEAD = """FoamFile
{
    version     2.0;
    format      ascii;
    class       %s;
    object      %s;
}
"""


def write(path, cls, obj, body):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(HEAD % (cls, obj) + body)


# The interFoam settings a --foam key=value list may change (the defaults are the bench's case, as described above):
# top: wall (no-slip) | slip (default: the scene's -bc_top); sigma [N/m]; model: laminar or an LES model of OpenFOAM's (Smagorinsky, WALE,
# dynamicKEqn) with the cube root of the cell volume as its width; calpha: MULES's interface compression; maxco;
# udiv: the momentum convection scheme (default: the scene's, below).
FOAM_DEFAULTS = dict(top="scene", sigma="0", model="laminar", calpha="1", maxco="1", udiv="scene")


def foam_settings(text):
    opt = dict(FOAM_DEFAULTS)
    for kv in filter(None, (text or "").split(";")):
        k, _, v = kv.partition("=")
        if k.strip() not in opt:
            sys.exit(f"openfoam: --foam: unknown setting '{k.strip()}' (known: {', '.join(opt)})")
        opt[k.strip()] = v.strip()
    return opt


def make_case(d, sc, nx, ny, ranks, nz=0, opt=None):
    """An interFoam case; nz > 0: a 3D box nz cells deep with cyclic front and back, else one cell, empty."""
    opt = opt or dict(FOAM_DEFAULTS)
    lx, ly, dz = sc["lx"], sc["ly"], sc.get("lz", sc["lx"] / nx)
    x0, y0, x1, y1 = sc["box"]
    slip = (sc["top"] if opt["top"] == "scene" else opt["top"]) == "slip"
    sides = ("front { type cyclic; neighbourPatch back; faces ((0 3 2 1)); }\n    "
             "back { type cyclic; neighbourPatch front; faces ((4 5 6 7)); }") if nz else \
        "frontAndBack { type empty; faces ((0 3 2 1) (4 5 6 7)); }"
    write(f"{d}/system/blockMeshDict", "dictionary", "blockMeshDict", f"""convertToMeters 1;
vertices ((0 0 0) ({lx} 0 0) ({lx} {ly} 0) (0 {ly} 0) (0 0 {dz}) ({lx} 0 {dz}) ({lx} {ly} {dz}) (0 {ly} {dz}));
blocks (hex (0 1 2 3 4 5 6 7) ({nx} {ny} {max(nz, 1)}) simpleGrading (1 1 1));
boundary
(
    walls {{ type wall; faces ((0 4 7 3) (1 2 6 5) (0 1 5 4){"" if slip else " (3 7 6 2)"}); }}
    {"top { type patch; faces ((3 7 6 2)); }" if slip else ""}
    {sides}
);
""")
    write(f"{d}/system/controlDict", "dictionary", "controlDict", f"""application interFoam;
startFrom startTime; startTime 0; stopAt endTime; endTime {sc['t_end']}; deltaT 1e-5;
writeControl adjustableRunTime; writeInterval {sc['write']}; purgeWrite 0; writeFormat ascii; writePrecision 8;
writeCompression off; timeFormat general; timePrecision 8; runTimeModifiable no;
adjustTimeStep yes; maxCo {opt['maxco']}; maxAlphaCo {opt['maxco']}; maxDeltaT 1;
""")
    write(f"{d}/system/fvSchemes", "dictionary", "fvSchemes", """ddtSchemes { default Euler; }
wallDist { method meshWave; }
gradSchemes { default Gauss linear; }
divSchemes
{
    div(rhoPhi,U) Gauss %s;
    div(phi,k) Gauss limitedLinear 1;
    div(phi,alpha) Gauss vanLeer;
    div(phirb,alpha) Gauss linear;
    div(((rho*nuEff)*dev2(T(grad(U))))) Gauss linear;
}
laplacianSchemes { default Gauss linear corrected; }
interpolationSchemes { default linear; }
snGradSchemes { default corrected; }
""" % (sc["udiv"] if opt["udiv"] == "scene" else opt["udiv"]))
    write(f"{d}/system/fvSolution", "dictionary", "fvSolution", """solvers
{
    "alpha.dense.*" { nAlphaCorr 2; nAlphaSubCycles 1; cAlpha %s; MULESCorr yes; nLimiterIter 3;
                      solver smoothSolver; smoother symGaussSeidel; tolerance 1e-8; relTol 0; }
    "pcorr.*" { solver PCG; preconditioner DIC; tolerance 1e-5; relTol 0; }
    p_rgh { solver PCG; preconditioner DIC; tolerance 1e-7; relTol 0.05; }
    p_rghFinal { $p_rgh; relTol 0; }
    "(U|k).*" { solver smoothSolver; smoother symGaussSeidel; tolerance 1e-6; relTol 0; }
}
PIMPLE { momentumPredictor no; nOuterCorrectors 1; nCorrectors 3; nNonOrthogonalCorrectors 0;
         pRefCell 0; pRefValue 0; }
relaxationFactors { equations { ".*" 1; } }
""" % opt["calpha"])
    write(f"{d}/system/setFieldsDict", "dictionary", "setFieldsDict", f"""defaultFieldValues
(volScalarFieldValue alpha.dense 0);
regions
(
    boxToCell {{ box ({x0} {y0} -1) ({x1} {y1} 1); fieldValues (volScalarFieldValue alpha.dense 1); }}
);
""")
    write(f"{d}/system/decomposeParDict", "dictionary", "decomposeParDict", f"""numberOfSubdomains {ranks};
method simple;
simpleCoeffs {{ n ({ranks} 1 1); delta 0.001; }}
""")
    (rd, nd), (rl, nl) = sc["dense"], sc["light"]
    write(f"{d}/constant/transportProperties", "dictionary", "transportProperties", f"""phases (dense light);
dense {{ transportModel Newtonian; nu {nd}; rho {rd}; }}
light {{ transportModel Newtonian; nu {nl}; rho {rl}; }}
sigma {opt['sigma']};
""")
    write(f"{d}/constant/g", "uniformDimensionedVectorField", "g",
          "dimensions [0 1 -2 0 0 0 0];\nvalue (0 -9.81 0);\n")
    les = opt["model"] != "laminar"
    write(f"{d}/constant/turbulenceProperties", "dictionary", "turbulenceProperties",
          f"""simulationType LES;
LES {{ LESModel {opt['model']}; turbulence on; printCoeffs on; delta cubeRootVol;
      cubeRootVolCoeffs {{ deltaCoeff 1; }} {opt['model']}Coeffs {{ filter simple; }} }}
""" if les else "simulationType laminar;\n")
    empty = "front { type cyclic; } back { type cyclic; }" if nz else "frontAndBack { type empty; }"
    top = "top { type slip; }" if slip else ""
    top0 = "top { type zeroGradient; }" if slip else ""
    write(f"{d}/0/alpha.dense.orig", "volScalarField", "alpha.dense", f"""dimensions [0 0 0 0 0 0 0];
internalField uniform 0;
boundaryField {{ walls {{ type zeroGradient; }} {top0} {empty} }}
""")
    write(f"{d}/0/U", "volVectorField", "U", f"""dimensions [0 1 -1 0 0 0 0];
internalField uniform (0 0 0);
boundaryField {{ walls {{ type noSlip; }} {top} {empty} }}
""")
    write(f"{d}/0/p_rgh", "volScalarField", "p_rgh", f"""dimensions [1 -1 -2 0 0 0 0];
internalField uniform 0;
boundaryField {{ walls {{ type fixedFluxPressure; value uniform 0; }} {top.replace("slip", "fixedFluxPressure; value uniform 0")} {empty} }}
""")
    if les:
        write(f"{d}/0/k", "volScalarField", "k", f"""dimensions [0 2 -2 0 0 0 0];
internalField uniform 0;
boundaryField {{ walls {{ type fixedValue; value uniform 0; }} {top0} {empty} }}
""")
        write(f"{d}/0/nut", "volScalarField", "nut", f"""dimensions [0 2 -1 0 0 0 0];
internalField uniform 0;
boundaryField {{ walls {{ type zeroGradient; }} {top0} {empty} }}
""")
    shutil.copy(f"{d}/0/alpha.dense.orig", f"{d}/0/alpha.dense")


# Debian's OpenFOAM finds its etc/ (the global controlDict) through WM_PROJECT_DIR.
FOAM_ENV = dict(ENV, WM_PROJECT_DIR=os.environ.get("WM_PROJECT_DIR", "/usr/share/openfoam"))


def sh(cmd, cwd, log):
    with open(log, "w") as f:
        p = subprocess.run(cmd, cwd=cwd, stdout=f, stderr=subprocess.STDOUT, env=FOAM_ENV)
    if p.returncode != 0:
        sys.exit(f"openfoam: {' '.join(cmd)} failed (exit {p.returncode}); see {log}")


def foam_front(d, nx, ny, lx, nz=1):
    """(t, front_x) from the reconstructed alpha.dense of every written time: the bottom row's last cell above 1/2
    (blockMesh numbers cells x fastest, then y, then z; in 3D the bottom row averaged along z)."""
    out = []
    for name in os.listdir(d):
        try:
            t = float(name)
        except ValueError:
            continue
        path = os.path.join(d, name, "alpha.dense")
        if not os.path.isfile(path):
            continue
        txt = open(path).read()
        m = re.search(r"internalField\s+nonuniform\s+List<scalar>\s*\n?(\d+)\s*\(", txt)
        if m:
            start = m.end()
            vals = np.array(txt[start:txt.index(")", start)].split(), dtype=float)
        else:
            v = float(re.search(r"internalField\s+uniform\s+([-\d.eE+]+)", txt).group(1))
            vals = np.full(nx * ny * nz, v)
        cube = vals.reshape(nz, ny, nx)
        row = cube[:, 0, :].mean(axis=0)
        idx = np.nonzero(row > 0.5)[0]
        cols = np.nonzero((cube > 0.5).any(axis=(0, 1)))[0]  # the nose: the foremost dense cell, any row
        out.append((t, (idx.max() + 1) * lx / nx if len(idx) else 0.0, (cols.max() + 1) * lx / nx if len(cols) else 0.0))
    out.sort()
    return np.array([o[0] for o in out]), np.array([o[1] for o in out]), np.array([o[2] for o in out])


def foam_cost(log):
    txt = open(log).read()
    steps = len(re.findall(r"^Time = ", txt, re.M))
    ex = re.findall(r"ExecutionTime = ([\d.eE+-]+) s\s+ClockTime = ([\d.eE+-]+) s", txt)
    return steps, float(ex[-1][1]) if ex else float("nan")


def dam_error(T, Z, lx_over_a):
    errs = [abs(e) for _, e in front_distances(list(T), list(Z), lx_over_a - 1, martin_moyce())]
    return float(np.mean(errs)) if errs else float("nan"), len(errs)


def fit_fr(t, x, t0, gh, lo=2.0):
    m = t / t0 >= lo
    return float(np.polyfit(t[m], x[m], 1)[0] / gh) if m.sum() > 2 else float("nan")


def run_foam(d, sc, nx, ny, nz, ranks, opt):
    """interFoam on case sc in folder d: (wall s, steps, its ClockTime s, t, bottom-row front, nose)."""
    shutil.rmtree(d, ignore_errors=True)
    make_case(d, sc, nx, ny, ranks, nz, opt)
    print(f"openfoam: interFoam {nx}x{ny}{f'x{nz}' if nz else ''} on {ranks} ranks in {d}", flush=True)
    sh(["blockMesh"], d, f"{d}/log.blockMesh")
    sh(["setFields"], d, f"{d}/log.setFields")
    sh(["decomposePar", "-force"], d, f"{d}/log.decomposePar")
    w0 = time.time()
    sh(["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(ranks), "interFoam", "-parallel"], d,
       f"{d}/log.interFoam")
    wall = time.time() - w0
    sh(["reconstructPar"], d, f"{d}/log.reconstructPar")
    steps, clock = foam_cost(f"{d}/log.interFoam")
    return (wall, steps, clock) + foam_front(d, nx, ny, sc["lx"], max(nz, 1))


def run_dcflow(out, sc, nx, ny, nz, ranks, extra):
    """dcflow's VOF-LES on the same grid, ranks and end time: (wall s, summary, t, front, nose)."""
    cmd = MPIEXEC + ["-n", str(ranks), DCFLOW, "-options_file", f"{OPTS}/scenes/{sc['opts']}", "-options_file",
                     f"{OPTS}/methods/les.opts", "-les_nx", str(nx), "-les_ny", str(ny), "-t_end", str(sc["t_end"]),
                     "-output_dir", out, "-output_overwrite"] + (
                         ["-les_nz", str(nz), "-dense_region_perturb", "0"] if nz else []) + extra
    print("openfoam: dcflow", " ".join(cmd), flush=True)
    w0 = time.time()
    p = subprocess.run(cmd, capture_output=True, text=True, env=ENV)
    wall = time.time() - w0
    if p.returncode != 0:
        sys.exit(f"openfoam: dcflow failed (exit {p.returncode}): {p.stderr[-500:]}")
    s = json.load(open(os.path.join(out, "summary.json")))
    dr = list(csv.DictReader(open(os.path.join(out, "diagnostics.csv"))))
    col = lambda k: np.array([float(r[k]) for r in dr])  # noqa: E731
    return wall, s, col("t"), col("front_x"), col("nose_x")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--case", default="both", choices=["dam", "lock", "lock3d", "both"])
    ap.add_argument("--dam-grid", default="160x60")
    ap.add_argument("--lock-grid", default="400x40")
    ap.add_argument("--lock3d-grid", default="400x40x20")
    ap.add_argument("--ranks", type=int, default=2)
    ap.add_argument("--install", action="store_true", help="apt-get install openfoam first (as root)")
    ap.add_argument("--foam", default="", help="interFoam settings, key=value;key=value (see FOAM_DEFAULTS)")
    ap.add_argument("--tag", default="")
    a, extra, argv = parse(ap)
    if a.install:
        subprocess.run(["apt-get", "install", "-y", "-q", "openfoam"], check=True,
                       env=dict(ENV, DEBIAN_FRONTEND="noninteractive"))
    if not shutil.which("interFoam"):
        sys.exit("openfoam: interFoam not found; rerun with --install (Debian package openfoam)")
    root = os.path.join(ROOT, "out", "openfoam" + ("_" + a.tag if a.tag else ""))
    rows, curves = [], {}
    for case in (["dam", "lock"] if a.case == "both" else [a.case]):
        sc = SCENES[case]
        dims = [int(v) for v in {"dam": a.dam_grid, "lock": a.lock_grid, "lock3d": a.lock3d_grid}[case].split("x")]
        nx, ny, nz = dims[0], dims[1], (dims[2] if len(dims) > 2 else 0)
        foam_wall, f_steps, f_clock, ft, fx, fn = run_foam(os.path.join(root, case), sc, nx, ny, nz, a.ranks,
                                                           foam_settings(a.foam))
        dc_wall, s, dt_, dx_, dn_ = run_dcflow(os.path.join(root, case + "_dcflow"), sc, nx, ny, nz, a.ranks, extra)
        cells = nx * ny * max(nz, 1)
        row = {"case": case, "grid": "x".join(map(str, dims)), "ranks": a.ranks, "t_end": sc["t_end"],
               "foam_wall_s": foam_wall, "foam_clock_s": f_clock, "foam_steps": f_steps,
               "foam_core_us_per_cell_step": f_clock * a.ranks / (cells * max(f_steps, 1)) * 1e6,
               "dcflow_wall_s": dc_wall, "dcflow_run_s": s["wall_s"], "dcflow_steps": s["steps"],
               "dcflow_core_us_per_cell_step": s["wall_s"] * a.ranks / (cells * max(s["steps"], 1)) * 1e6,
               "speedup_dcflow": foam_wall / dc_wall,
               "foam_front_end": float(fx[-1]), "dcflow_front_end": float(dx_[-1]),
               "foam_error": float("nan"), "dcflow_error": float("nan"), "foam_fr": float("nan"),
               "dcflow_fr": float("nan"), "foam_nose_fr": float("nan"), "dcflow_nose_fr": float("nan")}
        if case == "dam":
            A, TS = s["scales"]["column_width"], s["scales"]["T_scale"]
            row["foam_error"], _ = dam_error(ft * TS, fx / A, sc["lx"] / A)
            row["dcflow_error"], _ = dam_error(dt_ * TS, dx_ / A, sc["lx"] / A)
            curves[case] = (ft * TS, fx / A, dt_ * TS, dx_ / A, "T", "Z = x/a")
        else:
            t0, H, gp = s["scales"]["t0"], s["scales"]["H"], s["scales"]["gprime"]
            gh = np.sqrt(gp * H)
            row["foam_fr"] = fit_fr(ft, fx, t0, gh)
            row["dcflow_fr"] = fit_fr(dt_, dx_, t0, gh)
            row["foam_nose_fr"] = fit_fr(ft, fn, t0, gh)
            row["dcflow_nose_fr"] = fit_fr(dt_, dn_, t0, gh)
            curves[case] = (ft / t0, fx / H, dt_ / t0, dx_ / H, "t/t0", "x/H")
        rows.append(row)
        print(row, flush=True)
    base = results_path("openfoam_compare", a.tag)
    head = [f"Machine: {machine()}; {s.get('petsc_version', '?')}; interFoam (OpenFOAM v1912, Debian)",
            f"Command: bench/openfoam_compare.py {' '.join(argv)}"]
    write_csv(base + ".csv", rows, head)
    fig, axes = plt.subplots(1, len(curves), figsize=(5.5 * len(curves), 4), layout="constrained", squeeze=False)
    for ax, (case, (t1, x1, t2, x2, tl, xl)) in zip(axes[0], curves.items()):
        ax.plot(t1, x1, "o-", ms=2, label="interFoam")
        ax.plot(t2, x2, "-", label="dcflow VOF-LES")
        if case == "dam":
            ref = martin_moyce()
            ax.plot([r[0] for r in ref], [r[1] for r in ref], "ks", mfc="none", ms=5, label="Martin & Moyce 1952")
            ax.set_xlim(0, 4)
            ax.set_ylim(0.5, 7)
        ax.set_xlabel(tl)
        ax.set_ylabel(xl)
        ax.set_title(case, fontsize=10)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.savefig(base + ".png", dpi=120)
    with open(base + ".md", "w") as f:
        f.write("\n".join(head) + "\n\n| case | grid | ranks | t_end | interFoam wall [s] | steps | core-µs/cell-step "
                "| dcflow wall [s] | steps | core-µs/cell-step | interFoam / dcflow time | front: interFoam | dcflow "
                "| accuracy: interFoam | dcflow |\n" + "|---" * 15 + "|\n")
        for r in rows:
            acc = (f"{100 * r['foam_error']:.1f} % | {100 * r['dcflow_error']:.1f} %" if r["case"] == "dam"
                   else f"Fr {r['foam_fr']:.3f} (nose {r['foam_nose_fr']:.3f}) | Fr {r['dcflow_fr']:.3f} "
                   f"(nose {r['dcflow_nose_fr']:.3f})")
            f.write(f"| {r['case']} | {r['grid']} | {r['ranks']} | {r['t_end']} | {r['foam_wall_s']:.1f} | "
                    f"{r['foam_steps']} | {r['foam_core_us_per_cell_step']:.2f} | {r['dcflow_wall_s']:.1f} | "
                    f"{r['dcflow_steps']} | {r['dcflow_core_us_per_cell_step']:.2f} | {r['speedup_dcflow']:.2f} | "
                    f"{r['foam_front_end']:.3f} | {r['dcflow_front_end']:.3f} | {acc} |\n")
        f.write("\nWall times are the whole mpirun (start-up included) for both codes; core-µs per cell-step from each "
                "code's own run time (interFoam's ClockTime, whole seconds).\n")
    print(open(base + ".md").read())


if __name__ == "__main__":
    main()
