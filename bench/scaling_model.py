#!/usr/bin/python3
"""A weak-scaling model of both methods from the measured costs (issue 5: stated as a model, not a measurement).

  bench/scaling_model.py [--ranks 1,2,64,1024] [--latency 2e-6] [--p2p 5e-6] [--bandwidth 5e9] [--exchanges 20]

Per step on P ranks, each rank holding the same n cells or particles as the largest case measured here (the
VOF-LES in 2D and in 3D, the ISPH in 2D):

  T(P) = t1 n  +  O2  +  [R alpha ceil(log2 P)  +  K L(P) 2 beta  +  M(P) S(P) 8 / bw]  -  [the same at P = 2]

  t1 n    the single-rank time per step of that case (bench/results/les_bench.csv, sph_bench.csv)
  O2      the measured extra time of the 2-rank run over half the 1-rank one (halo exchange, the partition's
          imbalance, and on this VM the two cores' shared memory bandwidth), kept per rank: in weak scaling every
          rank keeps the same neighbours and halo
  R       global reductions per step: 3 per Krylov iteration (two dot products and the norm; 1 per sweep of the
          explicit PPE) and 10 for the
          rest of the step (time-step limits, checks, diagnostics); alpha the latency of one stage of an
          allreduce tree (--latency)
  K L(P)  the AMG V-cycles: K iterations, L(P) = log2(N(P))/2 levels for N(P) = P n unknowns, a neighbour
          exchange down and up on each level at latency beta (--p2p), one per sweep for the explicit PPE; the
          coarse levels' own work is neglected. O2 already holds the 2-rank share of the last three terms.
  M S 8/bw  the halo's bytes: M(P) = 2 K L(P) + E exchanges a step (E for the rest of the step, --exchanges), each
          sending one 8-byte value per cell of the busiest rank's faces S(P) at bandwidth bw (--bandwidth). The
          P ranks are a grid as near square (2D) or cubic (3D) as P's factors allow, each rank holding the whole
          measured grid, so a rank amid its neighbours has two faces in each direction split three ways or more
          and one in a direction split in two; S(P) sums their areas in cells (the measured 2-rank run: one face
          across x). The VOF-LES in 3D is where this grows: its faces are planes, not lines. The ISPH's halo is
          not modelled by faces (its particles within 2h of a neighbour), so it keeps O2's.

The measured t1, O2 and K are in the table; alpha, beta, bw and E are assumptions (typical InfiniBand figures), so the
64- and 1024-rank efficiencies are predictions. Writes bench/results/scaling_model.{csv,md}.
"""
import argparse, csv, math
from benchlib import machine, results_path, write_csv

ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("--ranks", default="1,2,64,1024")
ap.add_argument("--latency", type=float, default=2e-6)
ap.add_argument("--p2p", type=float, default=5e-6)
ap.add_argument("--bandwidth", type=float, default=5e9, help="bytes/s of one rank's halo exchange")
ap.add_argument("--exchanges", type=int, default=20, help="halo exchanges a step besides the multigrid's")
a = ap.parse_args()


def read(name):
    return list(csv.DictReader(l for l in open(results_path(name) + ".csv") if not l.startswith("#")))


cases = []  # (method, size, n, t1, t2, iterations, AMG, grid dims or None)
for name, label in (("les_bench", "VOF-LES"), ("les_bench_3d", "VOF-LES 3D")):
    les = read(name)
    big = max(int(r["cells"]) for r in les)
    r1 = next(r for r in les if int(r["cells"]) == big and r["ranks"] == "1")
    r2 = next(r for r in les if int(r["cells"]) == big and r["ranks"] == "2")
    cases.append((label, f"{r1['grid']} cells", big, float(r1["s_per_step"]), float(r2["s_per_step"]),
                  float(r2["ppe_its_mean"]), True, [int(v) for v in r1["grid"].split("x")]))
sph = read("sph_bench")
for ppe in ("assembled", "explicit"):
    rows = [r for r in sph if r["ppe"] == ppe]
    big = max(int(r["particles"]) for r in rows)
    r1 = next(r for r in rows if int(r["particles"]) == big and r["ranks"] == "1")
    r2 = next(r for r in rows if int(r["particles"]) == big and r["ranks"] == "2")
    cases.append((f"ISPH {ppe} PPE", f"{big} particles", big, float(r1["s_per_step"]), float(r2["s_per_step"]),
                  float(r2["ppe_its_mean"]), ppe == "assembled", None))


def rank_grid(P, d):
    """P ranks as a d-dimensional grid as near square or cubic as P's factors allow (largest count first)."""
    best = None
    for px in range(1, P + 1):
        if P % px:
            continue
        rest = [P // px] if d == 2 else [(py, P // px // py) for py in range(1, P // px + 1) if (P // px) % py == 0]
        for r in rest:
            g = sorted([px] + ([r] if d == 2 else list(r)), reverse=True)
            if best is None or max(g) < max(best) or (max(g) == max(best) and g < best):
                best = g
    return best


def face_cells(P, dims):
    """S(P): the cells of the busiest rank's faces, each rank holding the grid dims, split along the longest
    directions first; P = 2: the one face across x of the measured run."""
    if P == 1:
        return 0
    order = sorted(range(len(dims)), key=lambda k: -dims[k])  # the most ranks along the longest direction
    split = dict(zip(order, rank_grid(P, len(dims)))) if P > 2 else {0: 2}
    total = 0
    for k, p in split.items():
        faces = 0 if p == 1 else (1 if p == 2 else 2)
        total += faces * math.prod(dims[j] for j in range(len(dims)) if j != k)
    return total

out = []
for method, size, n, t1, t2, its, amg, dims in cases:
    o2 = max(0.0, t2 - t1 / 2)  # T2 = t1 / 2 + O2: what 2 ranks cost beyond perfect halving
    def red(P):  # a Krylov iteration has 3 reductions, a Jacobi sweep 1 (its residual norm)
        return ((3 if amg else 1) * its + 10) * a.latency * math.ceil(math.log2(P)) if P > 1 else 0.0

    def exch(P):  # AMG: down and up every level; Jacobi: one exchange per sweep
        return (its * math.log2(P * n) / 2 * 2 if amg else its) * a.p2p if P > 1 else 0.0

    def halo(P):  # the halo's bytes at the bandwidth; the ISPH keeps O2's
        if P == 1 or dims is None:
            return 0.0
        m = 2 * its * math.log2(P * n) / 2 + a.exchanges
        return m * face_cells(P, dims) * 8 / a.bandwidth

    for P in (int(p) for p in a.ranks.split(",")):
        # O2 holds what 2 ranks cost (their reductions and exchanges included); the model adds what more ranks add.
        extra_red, extra_exch = (red(P) - red(2), exch(P) - exch(2)) if P > 1 else (0.0, 0.0)
        extra_halo = halo(P) - halo(2) if P > 1 else 0.0
        T = t1 + (o2 if P > 1 else 0.0) + extra_red + extra_exch + extra_halo
        out.append({"method": method, "per_rank": size, "ranks": P, "t1_s": t1, "o2_s": o2 if P > 1 else 0.0,
                    "reductions_s": extra_red, "exchanges_s": extra_exch, "halo_s": extra_halo,
                    "ranks_grid": "x".join(map(str, rank_grid(P, len(dims)))) if dims and P > 2 else "",
                    "step_s": T, "efficiency": t1 / T,
                    "measured": "measured" if P == 1 else ("from the 2-rank run" if P == 2 else "model")})

name = results_path("scaling_model")
write_csv(name + ".csv", out, [f"machine (t1, O2): {machine()}",
                               f"model: bench/scaling_model.py --latency {a.latency} --p2p {a.p2p} --bandwidth "
                               f"{a.bandwidth:g} --exchanges {a.exchanges}"])
with open(name + ".md", "w") as f:
    f.write(f"Weak scaling, each rank keeping the largest case measured here (t1, O2, iterations measured on "
            f"{machine()}; assumed: allreduce stage {a.latency:g} s, neighbour exchange {a.p2p:g} s, halo bandwidth "
            f"{a.bandwidth:g} B/s, {a.exchanges} exchanges a step besides the multigrid's).\n\n")
    f.write("| method | per rank | ranks | rank grid | step [ms] | of which: overhead O2 | more reductions | "
            "more exchanges | more halo bytes | efficiency | |\n|---|---|---|---|---|---|---|---|---|---|---|\n")
    for r in out:
        f.write(f"| {r['method']} | {r['per_rank']} | {r['ranks']} | {r['ranks_grid']} | {1e3 * r['step_s']:.1f} | "
                f"{1e3 * r['o2_s']:.1f} | {1e3 * r['reductions_s']:.2f} | {1e3 * r['exchanges_s']:.2f} | "
                f"{1e3 * r['halo_s']:.2f} | {100 * r['efficiency']:.0f} % | {r['measured']} |\n")
print(f"scaling: wrote {name}.csv and {name}.md")
