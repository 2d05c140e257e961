"""marey on the comparison chains, through its Python package: every solver, the 1000 targets
of a chain in one `marey.solve_ik` call (one thread by default), from the rest pose.

The hinge chain is marey's benchmark chain (`ik::bench_chain`): hinge limits on link0 ..
link{N-1}, the tip free; the ball chain frees every joint. The time per solve is the call's
time (the process's CPU time by default, `--clock wall` for elapsed time) over the number of
targets (best of `--repeat` calls), so it includes the Python
call's fixed cost spread over the batch. Writes one results file per solver and chain for
check.py. (The analytic two-bone solver takes chains of two bones only; its time is in the
criterion bench, crates/marey/benches/ik.rs.)

    python bench_marey.py targets.json results/ [--threads 1] [--repeat 3]
"""

from __future__ import annotations

import argparse
import json
import math
import os
import time

import numpy as np

import marey

SOLVERS = ["ccd", "fabrik", "jacobian-transpose", "jacobian-pinv", "jacobian-dls", "jacobian-sdls"]


def chain_skeleton(chain: dict) -> marey.Skeleton:
    n = chain["joints"]
    t = np.zeros((n + 1, 3))
    t[1:] = chain["link"]
    return marey.skeleton_from_parents(np.arange(-1, n), t, names=[f"link{i}" for i in range(n + 1)])


def limits(chain: dict, variant: str) -> list:
    if variant == "ball":
        return [None] * (chain["joints"] + 1)
    return [marey.Hinge(a, lo, hi) for a, (lo, hi) in zip(chain["axes"], chain["limits"])] + [None]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("targets")
    ap.add_argument("out")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--clock", choices=["cpu", "wall"], default="cpu",
                    help="cpu: the process's CPU time (all threads; robust on a loaded machine), wall: elapsed")
    ap.add_argument("--solvers", nargs="+", default=SOLVERS)
    ap.add_argument("--variants", nargs="+", default=["hinge", "ball"])
    args = ap.parse_args()
    with open(args.targets) as f:
        doc = json.load(f)
    os.makedirs(args.out, exist_ok=True)
    clock = time.process_time if args.clock == "cpu" else time.perf_counter
    for variant in args.variants:
        for chain in doc["chains"]:
            n = chain["joints"]
            sk = chain_skeleton(chain)
            lim = limits(chain, variant)
            targets = np.asarray(chain["targets"], dtype=float)
            for solver in args.solvers:
                best = math.inf
                for _ in range(args.repeat):
                    t0 = clock()
                    res = marey.solve_ik(sk, (0, n), targets, solver=solver, limits=lim, threads=args.threads)
                    best = min(best, clock() - t0)
                out = {
                    "solver": f"marey {solver}",
                    "variant": variant,
                    "joints": n,
                    "seconds_per_solve": best / len(targets),
                    "clock": args.clock,
                    "rotations": res.rotations[:, :n].tolist(),
                    "reported_reached": float(np.mean(res.reached)),
                    "mean_iterations": float(np.mean(res.iterations)),
                }
                with open(os.path.join(args.out, f"marey_{solver}_{variant}_{n}.json"), "w") as f:
                    json.dump(out, f)
                print(f"marey {solver} {variant} {n}: {1e6 * best / len(targets):.2f} us per solve, "
                      f"reached {100 * np.mean(res.reached):.1f}%, {np.mean(res.iterations):.1f} iterations", flush=True)


if __name__ == "__main__":
    main()
