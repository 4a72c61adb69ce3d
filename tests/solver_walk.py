#!/usr/bin/python3
"""Every pressure-solver choice runs or is refused in one line (issue 32).

  solver_walk.py DCFLOW "MPIEXEC" OUTDIR [-n N] [--timeout S] [--only les|sph]

Walks every preconditioner this PETSc registers (the -ppe_pc_type list that `dcflow -help` prints) with the
default Krylov method, every Krylov method it registers (the -ppe_ksp_type list) with the default preconditioner,
and preonly + lu and preonly + cholesky, on a small case per method (the VOF-LES lock exchange at 40 x 8 cells, the
ISPH one at -sph_dx 0.02; 2 steps each). Each run must end cleanly: exit 0 or 3 (ran) without an error line, or 1
with exactly one 'dcflow: error:' line (refused as bad input, before the run or when PETSc says inside a solve
that the solver chosen cannot do it), or 2 with exactly one 'dcflow: error:' line from the driver that names the
step and says the last good state was written (a solve that diverged or that PETSc stopped: numerics). Never a
signal, an MPI_Abort (Open MPI's banner, a PETSc trace, or a "(... at file:line, rank N)" line per rank) or a hang
(a timeout per run).
"""
import os, re, shlex, shutil, subprocess, sys, time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from dctest import check_parser, finish  # noqa: E402  (the arguments every check script starts with)
OPTS = os.path.join(os.path.dirname(HERE), "petsc_options")
CASES = {
    "les": ["-options_file", f"{OPTS}/scenes/lock_exchange.opts", "-options_file", f"{OPTS}/methods/les_coarse.opts",
            "-les_nx", "40", "-les_ny", "8"],
    "sph": ["-options_file", f"{OPTS}/scenes/lock_exchange.opts", "-options_file", f"{OPTS}/methods/sph.opts",
            "-sph_dx", "0.02"],
}
FACTOR = [["preonly", "lu"], ["preonly", "cholesky"]]


def types(dcflow, mpiexec, kind):
    """The -ppe_<kind>_type list of `dcflow -help`."""
    p = subprocess.run(shlex.split(mpiexec) + ["-n", "1", dcflow, "-help"], capture_output=True, text=True,
                       timeout=120)
    m = re.search(rf"-ppe_{kind}_type <[^>]*>.*?\(one of\) ([^(\n]*)", p.stdout)
    if not m:
        print(f"FAIL: `dcflow -help` lists no -ppe_{kind}_type types")
        sys.exit(1)
    return m.group(1).split()


def verdict(code, stderr):
    """None when the outcome is one the issue allows, else what is wrong."""
    errs = [l for l in stderr.splitlines() if l.startswith("dcflow: error:")]
    if "PETSC ERROR" in stderr:
        return "a PETSc trace on stderr"
    if "MPI_ABORT" in stderr:
        return "an MPI_Abort"
    if code in (0, 3):
        return None if not errs else f"exit {code} with an error line"
    if code in (1, 2) and len(errs) != 1:
        return f"exit {code} with {len(errs)} 'dcflow: error:' lines"
    if re.search(r"\(\) at \S+:\d+, rank \d+\)", errs[0] if errs else ""):
        return f"exit {code} through main's handler (an error nobody caught)"
    if code == 1:
        return None
    if code == 2 and re.search(r"at step \d+, t = \S+ s \(all ranks\); last good state written", errs[0]):
        return None
    return f"exit {code}" + (" (signal)" if code < 0 or code > 128 else "")


def main():
    ap = check_parser(__doc__)
    ap.add_argument("--timeout", type=float, default=60)
    ap.add_argument("--only", choices=sorted(CASES))
    a = ap.parse_args()
    runs = [["-ppe_pc_type", pc] for pc in types(a.dcflow, a.mpiexec, "pc")]
    runs += [["-ppe_ksp_type", k] for k in types(a.dcflow, a.mpiexec, "ksp")]
    runs += [["-ppe_ksp_type", k, "-ppe_pc_type", pc] for k, pc in FACTOR]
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
    finish(bad, sum(counts.values()))


if __name__ == "__main__":
    main()
