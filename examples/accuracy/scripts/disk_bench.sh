#!/usr/bin/env bash
# The cost of point_to_disk_exact against point_to_disk on the same inputs:
# instructions per call (callgrind, the difference between two call counts
# so start-up cancels; each mix's 1002 inputs go round exactly 10 times
# between them), then wall-clock time per call. Needs valgrind. Run from
# anywhere.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet --bin disk_bench
bin=target/release/disk_bench
lo=1002
hi=11022

count() { # mix impl n -> total instructions
  valgrind --tool=callgrind --callgrind-out-file=/dev/null "$bin" count "$1" "$2" "$3" 2>&1 |
    sed -n 's/.*Collected : \([0-9]*\).*/\1/p'
}

echo "instructions per call (callgrind, ($hi - $lo) calls)"
printf '%-11s %9s %9s %7s\n' mix exact approx ratio
for mix in front straddling; do
  declare -A per
  for impl in exact approx; do
    a=$(count "$mix" "$impl" "$lo")
    b=$(count "$mix" "$impl" "$hi")
    per[$impl]=$(( (b - a) / (hi - lo) ))
  done
  ratio=$(awk -v c="${per[exact]}" -v b="${per[approx]}" 'BEGIN { printf "%.3f", c / b }')
  printf '%-11s %9d %9d %7s\n' "$mix" "${per[exact]}" "${per[approx]}" "$ratio"
  unset per
done
echo
"$bin"
