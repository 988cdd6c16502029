#!/usr/bin/env bash
# The long campaign: every target, one after another (one core each, one at
# a time), for SECONDS seconds each (default 600), from its corpus and the
# committed seeds. Writes logs/<target>.out (libFuzzer's output) and a
# summary per target in logs/long-run.log (gitignored): exit status, exec
# count, wall time and the last coverage line (`cov:` edges, `ft:`
# features, corpus size).
#
#   fuzz/long_run.sh [SECONDS] [TARGET...]
set -u
cd "$(dirname "$0")"
secs=${1:-600}
shift || true
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
    mapfile -t targets < <(cargo fuzz list)
fi
mkdir -p logs
summary=logs/long-run.log
echo "# $(date -u +%FT%TZ) crate $(git -C .. rev-parse --short HEAD 2>/dev/null || echo '?'), ${secs}s per target, stable -s none -a" >> "$summary"
cargo fuzz build -s none -a >> logs/build.out 2>&1 || { echo "build failed" >> "$summary"; exit 1; }
status=0
for t in "${targets[@]}"; do
    mkdir -p "corpus/$t"
    start=$(date +%s)
    cargo fuzz run -s none -a "$t" "corpus/$t" "seeds/$t" -- \
        -max_total_time="$secs" -print_final_stats=1 > "logs/$t.out" 2>&1
    rc=$?
    wall=$(( $(date +%s) - start ))
    runs=$(grep -o 'stat::number_of_executed_units: [0-9]*' "logs/$t.out" | grep -o '[0-9]*$')
    cov=$(grep -E '^#[0-9]+.*cov: ' "logs/$t.out" | tail -1 | grep -oE 'cov: [0-9]+ ft: [0-9]+ corp: [0-9]+/[0-9]+[a-zA-Z]*')
    echo "$t rc=$rc runs=${runs:-?} wall=${wall}s $cov" >> "$summary"
    [ $rc -eq 0 ] || status=1
done
exit $status
