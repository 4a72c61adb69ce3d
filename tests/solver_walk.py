#!/usr/bin/python3
"""Every pressure-solver choice runs or is refused in one line (issue 32).

  solver_walk.py DCFLOW "MPIEXEC" OUTDIR [-n N] [--timeout S] [--only les|sph]

Walks every preconditioner this PETSc registers (the -ppe_pc_type list that `dcflow -help` prints) with the
default Krylov method, and the Krylov methods cg, gmres, fgmres, bcgs, pipecg, minres, richardson, chebyshev,
preonly + lu and preonly + cholesky with the default preconditioner, on a small case per method (the VOF-LES lock
exchange at 40 x 8 cells, the ISPH one at -sph_dx 0.02; 2 steps each). Each run must exit 0 or 3 (ran), or 1 with
exactly one 'dcflow: error:' line (refused as bad input), or 2 with exactly one 'dcflow: error:' line from the
driver that says the pressure solve diverged (ran and did not converge: numerics, not input). Never a signal, an
MPI_Abort (exit 2 with a PETSc trace or a "(... at file:line, rank N)" line) or a hang (a timeout per run).
"""
import os, re, shlex, shutil, subprocess, sys, time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from dctest import check_parser  # noqa: E402  (the arguments every check script starts with)
OPTS = os.path.join(os.path.dirname(HERE), "petsc_options")
CASES = {
    "les": ["-options_file", f"{OPTS}/scenes/lock_exchange.opts", "-options_file", f"{OPTS}/methods/les_coarse.opts",
            "-les_nx", "40", "-les_ny", "8"],
    "sph": ["-options_file", f"{OPTS}/scenes/lock_exchange.opts", "-options_file", f"{OPTS}/methods/sph.opts",
            "-sph_dx", "0.02"],
}
KSPS = [["cg"], ["gmres"], ["fgmres"], ["bcgs"], ["pipecg"], ["minres"], ["richardson"], ["chebyshev"],
        ["preonly", "lu"], ["preonly", "cholesky"]]


def pc_types(dcflow, mpiexec):
    p = subprocess.run(shlex.split(mpiexec) + ["-n", "1", dcflow, "-help"], capture_output=True, text=True,
                       timeout=120)
    m = re.search(r"-ppe_pc_type <[^>]*>.*?\(one of\) ([^(\n]*)", p.stdout)
    if not m:
        print("FAIL: `dcflow -help` lists no -ppe_pc_type types")
        sys.exit(1)
    return m.group(1).split()


def verdict(code, stderr):
    """None when the outcome is one the issue allows, else what is wrong."""
    errs = [l for l in stderr.splitlines() if l.startswith("dcflow: error:")]
    if "PETSC ERROR" in stderr:
        return "a PETSc trace on stderr"
    if code in (0, 3):
        return None if not errs else f"exit {code} with an error line"
    if code == 1:
        return None if len(errs) == 1 else f"exit 1 with {len(errs)} 'dcflow: error:' lines"
    if code == 2 and len(errs) == 1 and "diverged" in errs[0] and not re.search(r"\(\) at \S+:\d+", errs[0]):
        return None
    return f"exit {code}" + (" (signal)" if code < 0 or code > 128 else "")


def main():
    ap = check_parser(__doc__)
    ap.add_argument("--timeout", type=float, default=60)
    ap.add_argument("--only", choices=sorted(CASES))
    a = ap.parse_args()
    runs = []
    for pc in pc_types(a.dcflow, a.mpiexec):
        runs.append(["-ppe_pc_type", pc])
    for k in KSPS:
        runs.append(["-ppe_ksp_type", k[0]] + (["-ppe_pc_type", k[1]] if len(k) > 1 else []))
    bad, counts, t0 = [], {}, time.time()
    for method in [a.only] if a.only else sorted(CASES):
        for extra in runs:
            out = os.path.join(a.out, method + "_" + "_".join(x.lstrip("-") for x in extra[1::2]))
            shutil.rmtree(out, ignore_errors=True)
            # One rank as an MPI singleton: mpiexec -n 1 costs 2 s more a run here (0.8 s against 2.8 s).
            launch = [a.dcflow] if a.n == 1 else shlex.split(a.mpiexec) + ["-n", str(a.n), a.dcflow]
            cmd = (launch + CASES[method] + extra +
                   ["-max_steps", "2", "-output_dir", out])
            t = time.time()
            try:
                p = subprocess.run(cmd, capture_output=True, text=True, timeout=a.timeout)
                code, err = p.returncode, p.stderr
                why = verdict(code, err)
            except subprocess.TimeoutExpired as e:
                code, err = "timeout", (e.stderr or b"").decode(errors="replace")
                why = f"no end within {a.timeout:.0f} s (hang?)"
            line = next((l for l in err.splitlines() if l.startswith("dcflow: error:")), "")
            print(f"{method} {' '.join(extra):40s} exit {code} {time.time() - t:5.1f} s  {line[:160]}", flush=True)
            counts[code] = counts.get(code, 0) + 1
            if why:
                bad.append(f"{method} {' '.join(extra)}: {why}")
                print("  " + "\n  ".join(err.splitlines()[-6:]))
    print(f"{sum(counts.values())} runs in {time.time() - t0:.0f} s; exit codes {counts}")
    for b in bad:
        print("FAIL: " + b)
    print(f"{sum(counts.values()) - len(bad)} passed, {len(bad)} failed")
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
