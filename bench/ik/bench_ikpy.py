"""ikpy on the comparison chains: one `Chain.inverse_kinematics` call per target, from rest.

The hinge chain is one revolute URDF link per joint with bounds [-pi/2, pi/2]; the ball chain is
three unbounded revolute links (X, then Y, then Z) per joint, ikpy having no ball joint. ikpy's
defaults otherwise (scipy least_squares). Writes one results file per chain for check.py.

    python bench_ikpy.py targets.json results/ [--variants hinge ball] [--count N]
"""

from __future__ import annotations

import argparse
import json
import math
import os
import time
import warnings

import numpy as np
from ikpy.chain import Chain
from ikpy.link import OriginLink, URDFLink


def build(chain: dict, variant: str) -> Chain:
    links = [OriginLink()]
    for i, axis in enumerate(chain["axes"]):
        offset = [0.0, 0.0, 0.0] if i == 0 else chain["link"]
        if variant == "hinge":
            links.append(URDFLink(f"j{i}", offset, [0, 0, 0], rotation=axis, bounds=tuple(chain["limits"][i])))
        else:
            for k, name in enumerate("xyz"):
                links.append(URDFLink(f"j{i}{name}", offset if k == 0 else [0, 0, 0], [0, 0, 0], rotation=np.eye(3)[k]))
    links.append(URDFLink("tip", chain["link"], [0, 0, 0], joint_type="fixed"))
    mask = [False] + [True] * (len(links) - 2) + [False]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return Chain(links, active_links_mask=mask)


def quat(axis: np.ndarray, angle: float) -> np.ndarray:
    return np.append(np.asarray(axis) * math.sin(angle / 2), math.cos(angle / 2))


def qmul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    x1, y1, z1, w1 = a
    x2, y2, z2, w2 = b
    return np.array([w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2, w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
                     w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2, w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2])


def rotations(chain: dict, variant: str, angles: np.ndarray) -> list:
    """ikpy's joint angles (one per link) -> one local quaternion per joint."""
    active = angles[1:-1]
    if variant == "hinge":
        return [quat(a, t).tolist() for a, t in zip(chain["axes"], active)]
    eye = np.eye(3)
    return [qmul(qmul(quat(eye[0], x), quat(eye[1], y)), quat(eye[2], z)).tolist() for x, y, z in active.reshape(-1, 3)]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("targets")
    ap.add_argument("out")
    ap.add_argument("--variants", nargs="+", default=["hinge"])
    ap.add_argument("--count", type=int, default=None, help="solve only the first N targets")
    ap.add_argument("--clock", choices=["cpu", "wall"], default="cpu",
                    help="cpu: the process's CPU time (robust on a loaded machine), wall: elapsed time")
    args = ap.parse_args()
    with open(args.targets) as f:
        doc = json.load(f)
    os.makedirs(args.out, exist_ok=True)
    clock = time.process_time if args.clock == "cpu" else time.perf_counter
    for variant in args.variants:
        for chain in doc["chains"]:
            targets = chain["targets"][: args.count]
            ik = build(chain, variant)
            start = np.zeros(len(ik.links))
            answers, elapsed = [], 0.0
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                for t in targets:
                    t0 = clock()
                    angles = ik.inverse_kinematics(t, initial_position=start)
                    elapsed += clock() - t0
                    answers.append(rotations(chain, variant, angles))
            n = chain["joints"]
            doc_out = {"solver": "ikpy", "variant": variant, "joints": n, "seconds_per_solve": elapsed / len(targets),
                       "clock": args.clock, "rotations": answers}
            with open(os.path.join(args.out, f"ikpy_{variant}_{n}.json"), "w") as f:
                json.dump(doc_out, f)
            print(f"ikpy {variant} {n}: {1e3 * elapsed / len(targets):.2f} ms per solve over {len(targets)} targets", flush=True)


if __name__ == "__main__":
    main()
