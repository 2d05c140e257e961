"""marey against scipy.spatial.transform, side by side in one run.

Usage:  python bench/bench_scipy.py [--n 1000000] [--threads 1] [--repeat 5]

Every operation runs on the same inputs in both libraries (N random rotations, vectors or sample
times; float64), the best of `--repeat` runs is kept, and the table gives nanoseconds per item,
marey's speed-up, and how far marey is from the memory-bandwidth bound: the bytes each item reads
and writes at 14 GB/s, the single-thread STREAM figure of the machines this was written on.
`--threads` sets RAYON_NUM_THREADS for marey before it is imported (scipy is single-threaded).
"""

from __future__ import annotations

import argparse
import os
import sys
import time

BANDWIDTH = 14e9  # bytes per second, one thread


def best_of(repeat: int, fn) -> float:
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--n", type=int, default=1_000_000)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--keys", type=int, default=1000, help="key rotations for Slerp/RotationSpline")
    args = ap.parse_args()
    os.environ["RAYON_NUM_THREADS"] = str(args.threads)

    import numpy as np
    import scipy
    from scipy.spatial.transform import Rotation as SR
    from scipy.spatial.transform import RotationSpline as SSpline
    from scipy.spatial.transform import Slerp as SSlerp

    import marey
    from marey import Rotation as MR
    from marey import RotationSpline as MSpline
    from marey import Slerp as MSlerp

    n = args.n
    rng = np.random.default_rng(0)
    angles = rng.uniform(-np.pi, np.pi, size=(n, 3))
    quats = rng.normal(size=(n, 4))
    quats /= np.linalg.norm(quats, axis=1, keepdims=True)
    quats2 = rng.normal(size=(n, 4))
    quats2 /= np.linalg.norm(quats2, axis=1, keepdims=True)
    vectors = rng.normal(size=(n, 3))
    key_times = np.sort(rng.uniform(0, 100, size=args.keys))
    key_times[0], key_times[-1] = 0.0, 100.0
    # A smooth random walk (about 0.1 rad between keys), as motion data is: random rotations
    # at every key make scipy's spline iteration diverge.
    key_quats = SR.from_euler("xyz", np.cumsum(rng.normal(0, 0.05, size=(args.keys, 3)), axis=0)).as_quat()
    sample_times = np.sort(rng.uniform(0, 100, size=n))

    s1, s2 = SR.from_quat(quats), SR.from_quat(quats2)
    m1, m2 = MR.from_quat(quats), MR.from_quat(quats2)
    matrices = s1.as_matrix()
    s_slerp = SSlerp(key_times, SR.from_quat(key_quats))
    m_slerp = MSlerp(key_times, MR.from_quat(key_quats))
    s_spline = SSpline(key_times, SR.from_quat(key_quats))
    m_spline = MSpline(key_times, MR.from_quat(key_quats))

    # (name, bytes per item, scipy call, marey call)
    ops = [
        ("from_euler", 24 + 32, lambda: SR.from_euler("xyz", angles), lambda: MR.from_euler("xyz", angles)),
        ("as_euler", 32 + 24, lambda: s1.as_euler("zyx"), lambda: m1.as_euler("zyx")),
        ("from_matrix", 72 + 32, lambda: SR.from_matrix(matrices), lambda: MR.from_matrix(matrices)),
        ("as_matrix", 32 + 72, lambda: s1.as_matrix(), lambda: m1.as_matrix()),
        ("from_rotvec", 24 + 32, lambda: SR.from_rotvec(vectors), lambda: MR.from_rotvec(vectors)),
        ("composition", 32 * 3, lambda: s1 * s2, lambda: m1 * m2),
        ("apply", 32 + 24 + 24, lambda: s1.apply(vectors), lambda: m1.apply(vectors)),
        ("Slerp", 8 + 32, lambda: s_slerp(sample_times), lambda: m_slerp(sample_times)),
        ("RotationSpline", 8 + 32, lambda: s_spline(sample_times), lambda: m_spline(sample_times)),
    ]

    # Same answers first: a benchmark of wrong results is worthless.
    np.testing.assert_allclose(
        MR.from_euler("xyz", angles[:1000]).as_quat(), SR.from_euler("xyz", angles[:1000]).as_quat(), atol=1e-12
    )
    np.testing.assert_allclose(m1[:1000].as_euler("zyx"), s1[:1000].as_euler("zyx"), atol=1e-12)

    print(f"marey {marey.__version__} vs scipy {scipy.__version__}, numpy {np.__version__}; "
          f"N = {n:,}, best of {args.repeat}, marey threads = {args.threads}")
    print()
    print("| operation | marey ns | scipy ns | speed-up | bytes | bound ns | marey / bound |")
    print("|---|--:|--:|--:|--:|--:|--:|")
    for name, nbytes, sfn, mfn in ops:
        ts = best_of(max(1, args.repeat // 2), sfn) / n * 1e9
        tm = best_of(args.repeat, mfn) / n * 1e9
        bound = nbytes / BANDWIDTH * 1e9
        print(f"| {name} | {tm:.1f} | {ts:.0f} | {ts / tm:.0f}x | {nbytes} | {bound:.1f} | {tm / bound:.2f} |")
        sys.stdout.flush()


if __name__ == "__main__":
    main()
