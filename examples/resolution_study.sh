#!/usr/bin/env bash
# A resolution study from the shell: the dam break (Martin & Moyce 1952) at several a/dx, run side by side,
# one numba thread each, every run scored with `wcsph compare`, one summary CSV at the end.
#
#   examples/resolution_study.sh [OUT_DIR] [A_OVER_DX ...]        e.g.  examples/resolution_study.sh runs/study 10 20 33
#
# Environment: WCSPH (the wcsph command, default: wcsph on PATH or .venv/bin/wcsph), JOBS (runs at once,
# default: the number of cores), DECK (default decks/dam_break_martin_moyce.toml), SETS (more --set options
# for every run, e.g. SETS="--set time.cfl=0.2"), A (the length that a/dx divides, default 0.057 m, the
# shipped dam break's column width: set it with another DECK).
# Exit status: 0 when every run finished and was scored, 1 otherwise; the summary lists every run either way.
set -u
here=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-runs/resolution_study}; shift || true
ratios=${*:-10 15 20}
deck=${DECK:-$here/decks/dam_break_martin_moyce.toml}
wcsph=${WCSPH:-$(command -v wcsph || echo "$here/.venv/bin/wcsph")}
jobs=${JOBS:-$(nproc 2>/dev/null || echo 2)}
a=${A:-0.057}                             # the column width of the shipped deck [m]
mkdir -p "$out"

# One numba thread per run, so JOBS runs share the cores without oversubscribing them (wcsph already asks
# OpenMP for its passive wait policy, so a run never spins on a core another run holds).
export NUMBA_NUM_THREADS=1

run_one() {  # $1 = a/dx
    local dir="$out/a_over_dx_$1" dx
    dx=$(awk -v a=$a -v n="$1" 'BEGIN { printf "%.6g", a / n }')
    "$wcsph" run "$deck" --out "$dir" --force --quiet --set particles.dx="$dx" ${SETS:-} 2> "$dir.log"
    echo $? > "$dir.rc"
}

for n in $ratios; do
    while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do sleep 0.5; done
    echo "a/dx = $n ..."
    run_one "$n" &
done
wait

status=0
summary="$out/summary.csv"
echo "a_over_dx,exit_code,status,n_particles,wall_s,rms,rms_shifted" > "$summary"
for n in $ratios; do
    dir="$out/a_over_dx_$n"; rc=$(cat "$dir.rc")
    if [ "$rc" = 0 ] && "$wcsph" compare "$dir" > /dev/null 2>> "$dir.log"; then
        python3 - "$dir" "$n" "$rc" >> "$summary" <<'PY'
import json, sys
d, n, rc = sys.argv[1:]
info = json.load(open(f"{d}/run.json")); m = json.load(open(f"{d}/metrics.json"))["metrics"]
print(f"{n},{rc},{info['status']},{info['n_particles']},{info['wall_s']:.2f},{m['rms']:.4f},{m['rms_shifted']:.4f}")
PY
    else
        # exit 3: the run went unstable (its log names step, time, particle and quantity); 2: a bad --set value
        echo "$n,$rc,failed,,,," >> "$summary"; status=1
        echo "a/dx = $n failed (exit $rc): $(tail -n 1 "$dir.log")" >&2
    fi
done
column -s, -t < "$summary" 2>/dev/null || cat "$summary"
exit $status
