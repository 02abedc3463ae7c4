#!/usr/bin/env bash
# Every test, Rust and Python, in one command (the README's test command; CI runs it
# through .ci/run). The Python package is installed with `pip install .` into a venv
# under target/, so a clean clone stays clean; the venv is reused when it is there.
#
#   tests/run_all.sh            # cargo test --workspace, then pytest python/tests
#
# PYTHON picks the interpreter for the venv (python3 by default).
set -euo pipefail
cd "$(dirname "$0")/.."

venv=target/pyenv
if [ ! -x "$venv/bin/python" ]; then
    "${PYTHON:-python3}" -m venv "$venv"
fi
py="$venv/bin/python"
# tqdm is optional for users; here both progress bars are tested (with and without it).
"$py" -m pip install --quiet --disable-pip-version-check pytest numpy tqdm
# The package as users install it: maturin builds the extension in release mode.
"$py" -m pip install --quiet --disable-pip-version-check .

# Both suites run whatever the first says, and the script fails if either fails.
status=0
cargo test --workspace || status=$?
# After cargo test, which built target/debug/raggio: the tests compare against it.
"$py" -m pytest -q python/tests || status=$?
exit "$status"
