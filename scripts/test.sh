#!/usr/bin/env bash
# The whole test suite: Rust (format, lints, tests, docs) and Python (wheel built into a fresh
# virtual environment, stubs checked against the binary, pytest against scipy).
# Tests that read ../shared/data skip when it is missing.
set -euo pipefail
cd "$(dirname "$0")/.."

echo "== the Khronos glTF-Validator (npm, pinned by package-lock.json) for marey-io's write tests"
if command -v npm >/dev/null; then
    (cd crates/marey-io/tests/validator && npm ci --silent --no-audit --no-fund)
else
    echo "npm not found: the glTF-Validator checks will say they skipped"
fi

echo "== rust: fmt, clippy, test, doc"
cargo fmt --all --check
cargo clippy --workspace --all-targets --locked -- -D warnings
cargo test --workspace --exclude marey-py --locked
RUSTDOCFLAGS="-D warnings" cargo doc -p marey -p marey-io -p marey-plot -p marey-render --no-deps --locked

echo "== python: wheel into a fresh venv"
VENV=build/venv
python3 -m venv --clear "$VENV"
"$VENV/bin/pip" install -q --disable-pip-version-check -r requirements-test.txt
rm -rf build/wheels
"$VENV/bin/maturin" build --release --locked --quiet -i "$VENV/bin/python" -o build/wheels
"$VENV/bin/pip" install -q --disable-pip-version-check --force-reinstall --no-deps build/wheels/marey-*.whl

echo "== python: stubs, tests"
(cd build && ../"$VENV/bin/python" -m mypy.stubtest marey._marey --allowlist ../python/stubtest-allowlist.txt)
(cd build && ../"$VENV/bin/python" -m pytest ../tests/python -q -p no:cacheprovider)
