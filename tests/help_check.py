#!/usr/bin/python3
"""`dcflow -help` under each method says what each of dcflow's options is, in full and without PETSc's leftovers.

  help_check.py DCFLOW "MPIEXEC" OUTDIR [-n N] -- OPTIONS ...

For -method les and -method sph (with OPTIONS, a scene): exit 0 and, on stdout,
- no option line that ends with an empty manual page "()" (PETSc's format closes each line with one; dcflow's
  options have none, and common/options.cpp's HelpFilter drops it);
- the list options with every current value: -froude_fit with both of its defaults, -dense_region with the four
  numbers of the scene's box, -dense_circle as <none> (not an entry of an uninitialised buffer);
- the options a method reads at set-up listed too (-les_ppe_reuse_pc, -les_ppe_reuse_growth);
- dcflow's own lines whole: each of the sections dcflow opens ("Run:", "Scene:", "VOF-LES method", "ISPH method")
  present, and no line cut inside a value ("<" without its ">").
"""
import os, re, shlex, subprocess, sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from dctest import check_args, check_parser, finish  # noqa: E402


def main():
    a, opts = check_args(check_parser(__doc__))
    bad, checks = [], 0
    for method in ("les", "sph"):
        cmd = shlex.split(a.mpiexec) + ["-n", str(a.n), a.dcflow, "-help", "-method", method] + opts
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
        out = p.stdout
        os.makedirs(a.out, exist_ok=True)
        open(os.path.join(a.out, f"help_{method}.txt"), "w").write(out)

        def need(cond, what):
            nonlocal checks
            checks += 1
            if not cond:
                bad.append(f"-method {method}: {what}")

        need(p.returncode == 0, f"exit {p.returncode}")
        empty = [l for l in out.splitlines() if re.match(r"\s+-\w", l) and l.rstrip().endswith(" ()")]
        need(not empty, f"{len(empty)} option lines end with an empty '()', e.g. {empty[:2]}")
        need(re.search(r"^  -froude_fit <2\.,12\.>: ", out, re.M), "-froude_fit does not show <2.,12.>")
        need(re.search(r"^  -dense_region <0\.,0\.,0\.3,0\.2>: ", out, re.M),
             "-dense_region does not show the scene's box <0.,0.,0.3,0.2>")
        need(re.search(r"^  -dense_circle <none>: ", out, re.M), "-dense_circle does not show <none>")
        for o in ("-les_ppe_reuse_pc", "-les_ppe_reuse_growth"):
            need(re.search(rf"^  {o}[:< ]", out, re.M), f"{o} is not listed")
        for s in ("Run: method", "Scene: the physics", "VOF-LES method", "ISPH method"):
            need(s in out, f"no section '{s}'")
        cut = [l for l in out.splitlines() if re.match(r"\s+-(?!ppe_|mom_)\w", l) and l.count("<") > l.count(">")]
        need(not cut, f"lines cut inside a value: {cut[:2]}")
    finish(bad, checks)


if __name__ == "__main__":
    main()
