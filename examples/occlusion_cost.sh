#!/usr/bin/env bash
# Exact instruction counts (callgrind) of point_to_polygon_occluded per
# call, as ratios to point_to_polygon on a quad in the same build:
# each case run 0 and N times, the difference divided by N x 64 receivers.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --example occlusion_cost >/dev/null 2>&1
bin=target/release/examples/occlusion_cost
N=${N:-10}
count() {
  valgrind --tool=callgrind --callgrind-out-file=/dev/null "$bin" count "$1" "$2" 2>&1 \
    | sed -n 's/.*Collected : \([0-9]*\).*/\1/p'
}
base=$(count quad 0)
unit=$(( ($(count quad "$N") - base) / (N * 64) ))
echo "point_to_polygon on a quad: $unit instructions"
for c in none one baffle far1000 near1000 tree100k; do
  per=$(( ($(count "$c" "$N") - base) / (N * 64) ))
  awk -v c="$c" -v p="$per" -v u="$unit" 'BEGIN { printf "%9s: %8d instructions  %6.2f x\n", c, p, p / u }'
done
