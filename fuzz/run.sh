#!/usr/bin/env bash
# Runs every fuzz target (or the ones named) for SECONDS each, one after the other:
#
#   fuzz/run.sh [SECONDS] [TARGET...]       # default 600 s, every target
#
# Seeds the corpora (seed.sh), builds the targets (cargo-fuzz, on stable through
# RUSTC_BOOTSTRAP=1), and runs each with libFuzzer's limits: 2 GB of memory, 10 s per
# input (a hang is a crash), and an input length that suits its format. Prints the
# executions of each target and the crash files it wrote (fuzz/artifacts/TARGET/), and
# exits 1 if any target crashed. The libFuzzer logs are in fuzz/logs/.
#
# FUZZ_KEEP_GOING=1 runs each target in libFuzzer's fork mode, which records a crash and
# goes on, instead of stopping at the first one.
set -uo pipefail
fuzz=$(cd "$(dirname "$0")" && pwd)
seconds=${1:-600}
shift || true
all=(scene_toml scene_json scene_nff mesh_ply mesh_obj texture_png texture_exr)
targets=("${@:-${all[@]}}")

max_len() {
    case $1 in
        scene_*) echo 65536 ;;   # a scene of a few hundred objects
        mesh_*) echo 65536 ;;    # a mesh of a thousand triangles
        texture_*) echo 65536 ;; # an image of 128×128 and header bombs
        *) echo "unknown target: $1" >&2; return 1 ;;
    esac
}

for t in "${targets[@]}"; do max_len "$t" > /dev/null || exit 2; done

"$fuzz"/seed.sh > /dev/null || exit 2
(cd "$fuzz" && RUSTC_BOOTSTRAP=1 cargo fuzz build) || exit 2
bin=$fuzz/target/x86_64-unknown-linux-gnu/release

# The directory the targets write their input files into (fuzz/src/lib.rs), removed
# at the end.
RAGGIO_FUZZ_DIR=$(mktemp -d -p /dev/shm raggio-fuzz.XXXXXX 2>/dev/null || mktemp -d)
export RAGGIO_FUZZ_DIR
trap 'rm -rf "$RAGGIO_FUZZ_DIR"' EXIT

mkdir -p "$fuzz"/logs
failed=0
printf '%-12s %12s %8s  %s\n' target executions exec/s crashes
for t in "${targets[@]}"; do
    mkdir -p "$fuzz/artifacts/$t"
    stamp=$(mktemp)
    log=$fuzz/logs/$t.log
    extra=()
    if [ "${FUZZ_KEEP_GOING:-0}" = 1 ]; then
        extra=(-fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1)
    fi
    (cd "$fuzz" && "$bin/$t" "corpus/$t" \
        -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 \
        -max_len="$(max_len "$t")" -dict="dict/$t.dict" -print_final_stats=1 \
        -artifact_prefix="artifacts/$t/" "${extra[@]}") > "$log" 2>&1
    rc=$?
    # The final statistics, or else the last status line (`#N ...`) libFuzzer printed.
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
    [ -n "$execs" ] || execs=$(grep -o '^#[0-9]*' "$log" | tail -1 | tr -d '#')
    [ -n "$execs" ] || execs=0
    # Executions per second over the whole run; a run that stopped at a crash has no
    # `Done` line, and then libFuzzer's last reported rate is taken.
    secs=$(grep -o 'Done [0-9]* runs in [0-9]* second' "$log" | awk '{print $5}' | tail -1)
    if [ -n "$secs" ] && [ "$secs" -gt 0 ]; then
        rate=$((execs / secs))
    else
        rate=$(grep -o 'exec/s: [0-9]*' "$log" | tail -1 | awk '{print $2}')
    fi
    crashes=$(find "$fuzz/artifacts/$t" -type f -newer "$stamp" | sort)
    rm -f "$stamp"
    printf '%-12s %12s %8s  %s\n' "$t" "$execs" "${rate:-0}" \
        "$( [ -n "$crashes" ] && echo "$crashes" | wc -l || echo 0)"
    if [ "$rc" != 0 ] || [ -n "$crashes" ]; then
        failed=1
        [ -n "$crashes" ] && echo "$crashes" | sed 's/^/    /'
        grep -m1 -E '^(==[0-9]+==|thread .* panicked|ERROR: libFuzzer)' "$log" | sed 's/^/    /'
    fi
done
exit "$failed"
