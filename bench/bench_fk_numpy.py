"""marey's batch forward kinematics on CMU 01_01.bvh against a vectorised numpy implementation.

Usage:  python bench/bench_fk_numpy.py [--file PATH] [--threads N] [--repeat 15] [--clock wall|cpu]

Issue 3, item 10: Python batch FK over all frames of 01_01.bvh (goal: 30x numpy), loading the
file into a Scene (goal: under 15 ms) and the world positions of all its joint-frames (goal:
under 2 ms). The local poses are the clip sampled at every frame time; numpy composes them frame
by frame in one vectorised pass per joint (quaternion to matrix for all joint-frames at once,
then ``W[:, j] = W[:, parent] @ L[:, j]``, batched over the frames), float64 like marey's Python
face. Both answers are compared before timing; each operation then runs ``--repeat`` times in a
row and the best is kept (as timeit does: the allocator reuses the previous result's memory, so
neither side pays the kernel's page faults for fresh output memory; in a fresh process, or after
other large allocations, a first call does, for marey's 13 MB of matrices 3 to 8 ms on this VM).
``--threads`` sets RAYON_NUM_THREADS for marey before it is imported, and numpy's
OPENBLAS_NUM_THREADS (numpy's batched matmul here is single-threaded anyway, but idle BLAS
threads spin and count as CPU time). Needs ../shared/data (or ``--file``).
"""

from __future__ import annotations

import argparse
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT = os.path.join(HERE, "..", "..", "shared", "data", "bvh", "cmu-cgspeed", "01_01.bvh")


CLOCK = time.perf_counter


def best_of(repeat: int, fn) -> float:
    best = float("inf")
    for _ in range(repeat):
        t0 = CLOCK()
        fn()
        best = min(best, CLOCK() - t0)
    return best


def parent_first(parents):
    """The joints with every parent before its children: marey's arrays are in the file's joint
    order, in which a child may come first (glTF; a BVH file lists parents first)."""
    order, placed = [], [False] * len(parents)

    def place(i):
        if not placed[i]:
            if parents[i] >= 0:
                place(parents[i])
            placed[i] = True
            order.append(i)

    for i in range(len(parents)):
        place(i)
    return order


def numpy_fk(np, parents, t, r, s):
    """World matrices (F, J, 4, 4) of local poses t (F, J, 3), r (F, J, 4) xyzw, s (F, J, 3),
    joints in the file's order (``parents`` as ``Skeleton.parents`` gives them)."""
    f, j = t.shape[:2]
    x, y, z, w = r[..., 0], r[..., 1], r[..., 2], r[..., 3]
    local = np.zeros((f, j, 4, 4))
    local[..., 0, 0] = 1 - 2 * (y * y + z * z)
    local[..., 0, 1] = 2 * (x * y - w * z)
    local[..., 0, 2] = 2 * (x * z + w * y)
    local[..., 1, 0] = 2 * (x * y + w * z)
    local[..., 1, 1] = 1 - 2 * (x * x + z * z)
    local[..., 1, 2] = 2 * (y * z - w * x)
    local[..., 2, 0] = 2 * (x * z - w * y)
    local[..., 2, 1] = 2 * (y * z + w * x)
    local[..., 2, 2] = 1 - 2 * (x * x + y * y)
    local[..., :3, :3] *= s[..., None, :]
    local[..., :3, 3] = t
    local[..., 3, 3] = 1.0
    world = np.empty_like(local)
    for i in parent_first(parents):
        p = parents[i]
        if p < 0:
            world[:, i] = local[:, i]
        else:
            np.matmul(world[:, p], local[:, i], out=world[:, i])
    return world


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--file", default=DEFAULT)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--repeat", type=int, default=15)
    ap.add_argument(
        "--clock",
        choices=["wall", "cpu"],
        default="wall",
        help="wall time, or this process's CPU time (all threads summed: use it with --threads 1 "
        "on a shared machine)",
    )
    args = ap.parse_args()
    global CLOCK
    CLOCK = time.process_time if args.clock == "cpu" else time.perf_counter
    if not os.path.exists(args.file):
        print(f"skipped: {args.file} is missing")
        return
    os.environ["RAYON_NUM_THREADS"] = str(args.threads)
    # numpy's BLAS threads spin for a while after each call, and that counts as this process's
    # CPU time: give them the same thread count.
    for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS"):
        os.environ.setdefault(var, str(args.threads))

    import numpy as np

    import marey

    scene = marey.load(args.file)
    sk, clip = scene.skeleton, scene.clips[0]
    frames = int(round(clip.duration / scene.frame_time)) + 1
    times = np.arange(frames) * scene.frame_time
    pose = clip.sample(times)
    t, r, s = pose.translations, pose.rotations, pose.scales
    parents = [int(p) for p in sk.parents]
    jf = frames * sk.num_joints

    ours = sk.world_matrices(pose)
    ref = numpy_fk(np, parents, t, r, s)
    err = float(np.max(np.abs(ours - ref)))
    scale = float(np.max(np.abs(ref)))
    assert err <= 1e-9 * scale, f"marey and numpy disagree by {err}"
    pos = sk.world_positions(clip, times)
    assert np.max(np.abs(pos - ref[..., :3, 3])) <= 1e-9 * scale

    t_np = best_of(args.repeat, lambda: numpy_fk(np, parents, t, r, s))
    t_fk = best_of(args.repeat, lambda: sk.world_matrices(pose))
    t_fk_pos = best_of(args.repeat, lambda: sk.world_positions(pose))
    t_clip_pos = best_of(args.repeat, lambda: sk.world_positions(clip, times))
    t_load = best_of(args.repeat, lambda: marey.load(args.file))

    print(
        f"{os.path.basename(args.file)}: {sk.num_joints} joints x {frames} frames = {jf} joint-frames; "
        f"marey {marey.__version__}, numpy {np.__version__}, Python {sys.version.split()[0]}, "
        f"RAYON_NUM_THREADS={args.threads}, {args.clock} time, best of {args.repeat}; max |marey - numpy| = {err:.1e}"
    )
    print()
    print("| operation | total | ns per joint-frame | goal |")
    print("|---|--:|--:|---|")
    print(f"| numpy FK, local poses to world matrices | {t_np * 1e3:.1f} ms | {t_np / jf * 1e9:.1f} | |")
    print(
        f"| marey `Skeleton.world_matrices(pose)` | {t_fk * 1e3:.2f} ms | {t_fk / jf * 1e9:.1f} "
        f"| 30x numpy: **{t_np / t_fk:.0f}x** |"
    )
    print(f"| marey `Skeleton.world_positions(pose)` | {t_fk_pos * 1e3:.2f} ms | {t_fk_pos / jf * 1e9:.1f} | |")
    print(
        f"| marey `Skeleton.world_positions(clip, times)` (sample + FK) | {t_clip_pos * 1e3:.2f} ms "
        f"| {t_clip_pos / jf * 1e9:.1f} | under 2 ms |"
    )
    print(f"| `marey.load` (whole Scene) | {t_load * 1e3:.1f} ms | | under 15 ms |")


if __name__ == "__main__":
    main()
