#!/usr/bin/env bash
# Sets up the benchmark's throwaway Python environment: a venv in bench/.venv with
# Mitsuba 3 and embreex (both pinned) and numpy, and Debian's libLLVM 19 for Dr.Jit's
# LLVM backend (the `llvm_ad_rgb` variant). Idempotent: a second run only checks.
#
#   bash bench/setup.sh            # then: bench/mitsuba/compare.py … (see README.md)
#
# Environment: BENCH_VENV overrides the venv's location; PYTHON the interpreter
# (3.11 or newer: the scene reader uses tomllib).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
venv="${BENCH_VENV:-$here/.venv}"
python="${PYTHON:-python3}"
mitsuba_version="3.9.1"
embreex_version="4.4.0.post1"
llvm_pkg="libllvm19"
llvm_lib="/usr/lib/x86_64-linux-gnu/libLLVM-19.so"

# 1. libLLVM for Dr.Jit's LLVM backend (scalar_rgb works without it).
if [ ! -e "$llvm_lib" ] && ! ls /usr/lib/x86_64-linux-gnu/libLLVM-19.so* >/dev/null 2>&1; then
    if command -v apt-get >/dev/null 2>&1; then
        sudo=""
        [ "$(id -u)" -eq 0 ] || sudo="sudo"
        echo "setup: installing $llvm_pkg (apt-get)" >&2
        $sudo apt-get update -qq
        DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "$llvm_pkg" >/dev/null
    else
        echo "setup: warning: no apt-get; without $llvm_lib only scalar_rgb works" >&2
    fi
fi
# Debian's package ships libLLVM-19.so.1 (and libLLVM.so.19.1); the unversioned name
# comes with llvm-19-dev. Point Dr.Jit at whichever exists.
if [ ! -e "$llvm_lib" ]; then
    for cand in /usr/lib/x86_64-linux-gnu/libLLVM-19.so.1 /usr/lib/x86_64-linux-gnu/libLLVM.so.19.1 /usr/lib/llvm-19/lib/libLLVM.so.1 /usr/lib/llvm-19/lib/libLLVM-19.so; do
        if [ -e "$cand" ]; then llvm_lib="$cand"; break; fi
    done
fi

# 2. The venv with Mitsuba, embreex (Embree 4 for Python, bench/bench.py's rays) and numpy.
if [ ! -x "$venv/bin/python" ]; then
    echo "setup: creating $venv" >&2
    "$python" -m venv "$venv"
fi
if ! "$venv/bin/python" - "$mitsuba_version" "$embreex_version" <<'PY' 2>/dev/null
import sys, importlib.metadata as md
assert md.version("mitsuba") == sys.argv[1]
assert md.version("embreex") == sys.argv[2]
md.version("numpy")
PY
then
    echo "setup: installing mitsuba==$mitsuba_version, embreex==$embreex_version and numpy" >&2
    "$venv/bin/python" -m pip install -q --disable-pip-version-check \
        "mitsuba==$mitsuba_version" "embreex==$embreex_version" numpy
fi

# 3. Record where libLLVM is, for compare.py (it also looks by itself), and check the
#    variants load.
echo "$llvm_lib" > "$venv/llvm-path"
DRJIT_LIBLLVM_PATH="$llvm_lib" "$venv/bin/python" - <<'PY'
import mitsuba as mi
ok = []
for v in ("scalar_rgb", "llvm_ad_rgb"):
    try:
        mi.set_variant(v)
        mi.Float(1.0)
        ok.append(v)
    except Exception as e:  # noqa: BLE001
        print(f"setup: warning: variant {v} unusable: {e}")
import importlib.metadata as md
print(f"setup: mitsuba {mi.__version__}, variants: {', '.join(ok)}; embreex {md.version('embreex')}")
PY
