#!/usr/bin/env bash
# The IK comparison (issue 4, item 9), run by hand, not in CI: marey against ikpy (PyPI) and
# three.js's CCDIKSolver (npm) on the same chains and the same 1000 reachable targets per chain.
# Installs the peers into bench/ik/.venv and bench/ik/node_modules (both pinned), builds marey's
# wheel into the same venv, then prints one table (check.py judges every answer the same way).
#
#     bash bench/ik/run.sh [--count N] [--ikpy-ball] [--iterations K] [--threads T] [--rust]
#
# --count N      solve only the first N targets with ikpy (it takes seconds per 100), default all
# --ikpy-ball    also the ball chains with ikpy (three revolutes per joint: minutes)
# --iterations K three.js's `iteration` per solve (default 100; it stops early only when no link turns)
# --threads T    marey's batch threads (default 1)
# --clock C      cpu (default: each process's CPU time, so a loaded machine's waiting does not
#                count) or wall
# --rust         also run marey's criterion bench (the same chains and targets, in Rust, with the
#                analytic two-bone solver): cargo bench -p marey --bench ik
# --marey-python P   use this Python, which already has marey installed (e.g. build/venv/bin/python
#                after `maturin develop --release`), instead of building the wheel into .venv
set -euo pipefail
COUNT=""
IKPY_VARIANTS=(hinge)
ITERATIONS=100
THREADS=1
MAREY_PY=""
RUST=0
CLOCK=cpu
while [ $# -gt 0 ]; do
    case "$1" in
        --count) COUNT="--count $2"; shift 2 ;;
        --ikpy-ball) IKPY_VARIANTS=(hinge ball); shift ;;
        --iterations) ITERATIONS="$2"; shift 2 ;;
        --threads) THREADS="$2"; shift 2 ;;
        --rust) RUST=1; shift ;;
        --clock) CLOCK="$2"; shift 2 ;;
        --marey-python) MAREY_PY="$(cd "$(dirname "$2")" && pwd)/$(basename "$2")"; shift 2 ;;
        *) echo "run.sh: unknown option $1" >&2; exit 1 ;;
    esac
done
cd "$(dirname "$0")"

echo "== peers: ikpy into .venv, three into node_modules (pinned)"
[ -x .venv/bin/python ] || python3 -m venv .venv
.venv/bin/pip install -q --disable-pip-version-check -r requirements.txt
npm ci --silent --no-audit --no-fund

if [ -z "$MAREY_PY" ]; then
    echo "== marey's wheel into .venv"
    rm -rf .wheels
    (cd ../.. && bench/ik/.venv/bin/maturin build --release --locked --quiet -i bench/ik/.venv/bin/python -o bench/ik/.wheels)
    .venv/bin/pip install -q --disable-pip-version-check --force-reinstall --no-deps .wheels/marey-*.whl
    rm -rf .wheels
    MAREY_PY=.venv/bin/python
fi

echo "== targets (seeded), then each solver"
.venv/bin/python gen_targets.py --out targets.json
rm -rf results
"$MAREY_PY" bench_marey.py targets.json results --threads "$THREADS" --clock "$CLOCK"
node bench_three.mjs targets.json results --iterations "$ITERATIONS" --clock "$CLOCK"
# shellcheck disable=SC2086
OPENBLAS_NUM_THREADS=1 .venv/bin/python bench_ikpy.py targets.json results --variants "${IKPY_VARIANTS[@]}" --clock "$CLOCK" $COUNT

echo "== the table ($(uname -m), $(nproc) cores; load $(cut -d' ' -f1-3 /proc/loadavg))"
.venv/bin/python check.py targets.json results/*.json

if [ "$RUST" = 1 ]; then
    echo "== marey's criterion bench (Rust, as benches/ik.rs describes)"
    (cd ../.. && cargo bench -p marey --bench ik -- --warm-up-time 1 --measurement-time 3)
fi
