"""Judge every solver's answers the same way, with forward kinematics of our own (numpy).

Each harness writes, per chain, the local rotation of every joint for every target (unit
quaternions, scalar last) and its time per solve. This module recomputes the tip from those
rotations and counts a solve as a success when the tip is within `tolerance * joints` of the
target and, on the hinge chain, every rotation is a rotation about the joint's hinge axis within
its limits. Nobody's own FK or own `reached` flag is trusted.

    python check.py targets.json results/*.json       # prints the table
"""

from __future__ import annotations

import argparse
import json
import sys

import numpy as np

SLACK = 1e-6  # on the angle limits and on the off-axis part of a hinge rotation (radians)


def quat_to_matrix(q: np.ndarray) -> np.ndarray:
    """(..., 4) unit quaternions (x, y, z, w) -> (..., 3, 3) matrices."""
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    x, y, z, w = np.moveaxis(q, -1, 0)
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], -1),
            np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], -1),
            np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], -1),
        ],
        -2,
    )


def tips(rotations: np.ndarray, link: np.ndarray) -> np.ndarray:
    """(count, N, 4) local rotations of the chain -> (count, 3) tip positions."""
    mats = quat_to_matrix(rotations)
    world = np.broadcast_to(np.eye(3), (rotations.shape[0], 3, 3))
    p = np.zeros((rotations.shape[0], 3))
    for j in range(rotations.shape[1]):
        world = world @ mats[:, j]
        p = p + world @ link
    return p


def hinge_violation(rotations: np.ndarray, axes: np.ndarray, limits: np.ndarray) -> np.ndarray:
    """(count,) the largest excess over the hinge model: off-axis part or angle outside limits."""
    q = rotations * np.where(rotations[..., 3:] < 0, -1.0, 1.0)  # w >= 0
    v, w = q[..., :3], q[..., 3]
    along = np.einsum("cjk,jk->cj", v, axes)
    off = np.linalg.norm(v - along[..., None] * axes, axis=-1)
    off_angle = 2 * np.arcsin(np.clip(off, 0, 1))
    angle = 2 * np.arctan2(along, w)
    excess = np.maximum(limits[:, 0] - angle, angle - limits[:, 1])
    return np.max(np.maximum(off_angle, np.maximum(excess, 0)), axis=1)


def judge(chain: dict, result: dict, tolerance: float) -> dict:
    rot = np.asarray(result["rotations"], dtype=float)
    targets = np.asarray(chain["targets"], dtype=float)[: len(rot)]  # a run may solve the first few only
    n = chain["joints"]
    if rot.shape != (len(targets), n, 4):
        raise SystemExit(f"{result['solver']}: rotations of shape {rot.shape}, expected {(len(targets), n, 4)}")
    finite = np.all(np.isfinite(rot), axis=(1, 2))
    rot = np.where(finite[:, None, None], rot, [0, 0, 0, 1])
    err = np.linalg.norm(tips(rot, np.asarray(chain["link"], dtype=float)) - targets, axis=1)
    err = np.where(finite, err, np.inf)
    ok = err <= tolerance * n
    violation = np.zeros(len(targets))
    if result["variant"] == "hinge":
        violation = hinge_violation(rot, np.asarray(chain["axes"], dtype=float), np.asarray(chain["limits"], dtype=float))
        ok &= violation <= SLACK
    return {
        "success": float(np.mean(ok)),
        "median_error": float(np.median(err)),
        "within_limits": float(np.mean(violation <= SLACK)),
        "nonfinite": int(np.sum(~finite)),
    }


def fmt_time(seconds: float) -> str:
    if seconds >= 1e-3:
        return f"{seconds * 1e3:.2f} ms"
    if seconds >= 1e-6:
        return f"{seconds * 1e6:.2f} us"
    return f"{seconds * 1e9:.0f} ns"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("targets")
    ap.add_argument("results", nargs="+")
    ap.add_argument("--markdown", action="store_true", help="print a Markdown table")
    args = ap.parse_args()
    with open(args.targets) as f:
        doc = json.load(f)
    chains = {c["joints"]: c for c in doc["chains"]}
    rows = []
    for path in args.results:
        with open(path) as f:
            result = json.load(f)
        chain = chains[result["joints"]]
        if not 0 < len(result["rotations"]) <= len(chain["targets"]):
            print(f"{path}: {len(result['rotations'])} answers for {len(chain['targets'])} targets", file=sys.stderr)
            continue
        rows.append((result, judge(chain, result, doc["tolerance"])))
    rows.sort(key=lambda r: (r[0]["variant"], r[0]["solver"], r[0]["joints"]))
    head = ["solver", "joints", "variant", "targets", "time per solve", "success", "within limits", "median error"]
    table = [
        [
            r["solver"],
            str(r["joints"]),
            r["variant"],
            str(len(r["rotations"])),
            fmt_time(r["seconds_per_solve"]),
            f"{100 * j['success']:.1f}%",
            f"{100 * j['within_limits']:.1f}%" if r["variant"] == "hinge" else "-",
            f"{j['median_error']:.1e}" + (f" ({j['nonfinite']} NaN)" if j["nonfinite"] else ""),
        ]
        for r, j in rows
    ]
    if args.markdown:
        print("| " + " | ".join(head) + " |")
        print("|" + "|".join(["---"] * 3 + ["--:"] * 5) + "|")
        for row in table:
            print("| " + " | ".join(row) + " |")
    else:
        widths = [max(len(x) for x in col) for col in zip(head, *table)]
        for row in [head] + table:
            print("  ".join(x.rjust(w) if i >= 3 else x.ljust(w) for i, (x, w) in enumerate(zip(row, widths))))
    clocks = sorted({r.get("clock", "wall") for r, _ in rows})
    print(f"\ntime: {' and '.join(clocks)} clock (cpu: the process's CPU time)")
    print(f"success: tip within {doc['tolerance']} x chain length of the target (FK recomputed here)"
          + " and, on hinges, rotation about the hinge axis within its limits (slack 1e-6 rad)")


if __name__ == "__main__":
    main()
