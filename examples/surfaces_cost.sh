#!/usr/bin/env bash
# The cost of polygon_to_polygon in units of one point_to_polygon call on a
# quad, from exact instruction counts (callgrind, the difference between two
# call counts so start-up cancels), then the wall-clock ratios of the same
# build. Needs valgrind. Run from anywhere.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet --example surfaces_cost
bin=target/release/examples/surfaces_cost

count() { # case n -> total instructions
  valgrind --tool=callgrind --callgrind-out-file=/dev/null "$bin" count "$1" "$2" 2>&1 |
    sed -n 's/.*Collected : \([0-9]*\).*/\1/p'
}

q=$(( ($(count quad 11000) - $(count quad 1000)) / 10000 ))
echo "instructions per point_to_polygon call on a quad: $q"
printf '%-10s %14s %18s\n' case instructions "quad calls' worth"
for c in d1 touching d0.1 d10 strip disks; do
  per=$(( $(count "$c" 3) - $(count "$c" 1) ))
  per=$(( per / 2 ))
  printf '%-10s %14d %18s\n' "$c" "$per" "$(awk -v a="$per" -v b="$q" 'BEGIN { printf "%.0f", a / b }')"
done
echo
"$bin"
