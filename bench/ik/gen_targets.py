"""Write the IK comparison's chains and reachable targets to a JSON file (seeded, stdlib only).

The chain (the same for marey, ikpy and three.js): N joints j0..j(N-1) and a tip, N unit links.
j0 sits at the origin; j(i+1) is at local translation (0, 1, 0) from j(i), the tip at (0, 1, 0)
from j(N-1); the rest pose (every angle 0) is straight along +Y. The hinge variant turns joint i
about local Z (even i) or local X (odd i) within [-pi/2, pi/2]; the ball variant frees every joint.
A target is the tip's world position after forward kinematics of angles drawn uniformly within
the limits, so every target is reachable within the limits (by the hinge chain, hence also by
the ball chain). This is marey's `ik::bench` definition (crates/marey/src/real/ik/bench.rs), with
the same generator: SplitMix64, `angle = -pi/2 + pi * u`, joints in order, targets in order, so
that for the same seed the targets are those of `bench_targets(n, count, seed)` and of the
criterion bench.

    python gen_targets.py --out targets.json [--seed 2024] [--count 1000] [--lengths 3 7 20]
"""

from __future__ import annotations

import argparse
import json
import math

LIMIT = math.pi / 2
MASK = (1 << 64) - 1


class SplitMix64:
    """SplitMix64 (Steele, Lea and Flood 2014), as marey's `ik::bench::SplitMix64`."""

    def __init__(self, seed: int) -> None:
        self.state = seed & MASK

    def next_u64(self) -> int:
        self.state = (self.state + 0x9E3779B97F4A7C15) & MASK
        z = self.state
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK
        return z ^ (z >> 31)

    def unit(self) -> float:
        """A number in [0, 1): the top 53 bits over 2**53."""
        return (self.next_u64() >> 11) / float(1 << 53)


def axis_of(i: int) -> list[float]:
    """The hinge axis of joint i, in its parent's frame (equal to its own at rest)."""
    return [0.0, 0.0, 1.0] if i % 2 == 0 else [1.0, 0.0, 0.0]


def rotation(axis: list[float], angle: float) -> list[list[float]]:
    """The 3x3 matrix of a rotation by `angle` about the unit `axis` (Rodrigues)."""
    x, y, z = axis
    c, s = math.cos(angle), math.sin(angle)
    t = 1.0 - c
    return [
        [t * x * x + c, t * x * y - s * z, t * x * z + s * y],
        [t * x * y + s * z, t * y * y + c, t * y * z - s * x],
        [t * x * z - s * y, t * y * z + s * x, t * z * z + c],
    ]


def matmul(a: list[list[float]], b: list[list[float]]) -> list[list[float]]:
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def tip_position(angles: list[float]) -> list[float]:
    """Forward kinematics of the hinge chain: the tip's world position."""
    world = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
    p = [0.0, 0.0, 0.0]
    for i, angle in enumerate(angles):
        world = matmul(world, rotation(axis_of(i), angle))
        p = [p[r] + world[r][1] for r in range(3)]  # + world * (0, 1, 0)
    return p


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default="targets.json")
    ap.add_argument("--seed", type=int, default=2024)  # benches/ik.rs: bench_targets(n, 1000, 2024)
    ap.add_argument("--count", type=int, default=1000)
    ap.add_argument("--lengths", type=int, nargs="+", default=[3, 7, 20])
    args = ap.parse_args()
    chains = []
    for n in args.lengths:
        rng = SplitMix64(args.seed)  # one generator per chain length, as bench_targets(n, count, seed)
        angles = [[-LIMIT + math.pi * rng.unit() for _ in range(n)] for _ in range(args.count)]
        chains.append(
            {
                "joints": n,
                "link": [0.0, 1.0, 0.0],
                "axes": [axis_of(i) for i in range(n)],
                "limits": [[-LIMIT, LIMIT] for _ in range(n)],
                "angles": angles,
                "targets": [tip_position(a) for a in angles],
            }
        )
    doc = {"seed": args.seed, "tolerance": 1e-3, "tolerance_note": "success: |tip - target| <= tolerance * joints", "chains": chains}
    with open(args.out, "w") as f:
        json.dump(doc, f)
    print(f"wrote {args.out}: {len(chains)} chains x {args.count} targets, seed {args.seed}")


if __name__ == "__main__":
    main()
