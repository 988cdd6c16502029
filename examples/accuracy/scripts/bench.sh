#!/usr/bin/env bash
# The cost benchmark: instructions per call of formfactor::point_to_polygon
# and of the plain edge-vector baseline (callgrind, the difference between
# two call counts so start-up cancels; the generic mix's 1000 inputs go round
# exactly 10 times between them), then wall-clock time per call.
# Needs valgrind (apt-get install -y valgrind). Run from anywhere.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet --bin bench
bin=target/release/bench
lo=1000
hi=11000

count() { # case impl n -> total instructions
  valgrind --tool=callgrind --callgrind-out-file=/dev/null "$bin" count "$1" "$2" "$3" 2>&1 |
    sed -n 's/.*Collected : \([0-9]*\).*/\1/p'
}

echo "instructions per call (callgrind, ($hi - $lo) calls)"
printf '%-8s %12s %12s %8s\n' case crate baseline ratio
for case in quad clipped generic; do
  declare -A per
  for impl in crate baseline; do
    a=$(count "$case" "$impl" "$lo")
    b=$(count "$case" "$impl" "$hi")
    per[$impl]=$(( (b - a) / (hi - lo) ))
  done
  ratio=$(awk -v c="${per[crate]}" -v b="${per[baseline]}" 'BEGIN { printf "%.3f", c / b }')
  printf '%-8s %12d %12d %8s\n' "$case" "${per[crate]}" "${per[baseline]}" "$ratio"
  unset per
done
echo
echo "polygon_normal, the checked way in (validation and the simplicity test), per call"
printf '%-8s %12s %22s\n' case check "share of point_to_polygon"
for case in quad generic; do
  a=$(count "$case" check "$lo"); b=$(count "$case" check "$hi")
  c=$(( (b - a) / (hi - lo) ))
  a=$(count "$case" crate "$lo"); b=$(count "$case" crate "$hi")
  f=$(( (b - a) / (hi - lo) ))
  printf '%-8s %12d %22s\n' "$case" "$c" "$(awk -v c="$c" -v f="$f" 'BEGIN { printf "%.2f", c / f }')"
done

echo
"$bin"
