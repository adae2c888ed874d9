#!/usr/bin/env bash
# The project's tests: the core's (cargo test), then the Python package's
# (built into a virtual environment under target/, then pytest).
#
# The Python tests need the packages of python/requirements-test.txt
# (`python3 -m pip install -r python/requirements-test.txt`); the virtual
# environment sees them (--system-site-packages) and holds only shoal.
set -euo pipefail
cd "$(dirname "$0")"

cargo test --release --locked

venv=target/venv
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv --system-site-packages "$venv"
fi
if ! python3 -c "import maturin" 2>/dev/null || ! "$venv/bin/python" -c "import pytest" 2>/dev/null; then
  echo "the Python tests need maturin and pytest: python3 -m pip install -r python/requirements-test.txt" >&2
  exit 1
fi
rm -rf target/wheels
python3 -m maturin build --release --locked --manifest-path python/Cargo.toml \
  --interpreter "$venv/bin/python" --out target/wheels
"$venv/bin/python" -m pip install --quiet --force-reinstall --no-deps target/wheels/shoal-*.whl
"$venv/bin/python" -m pytest python/tests -q
