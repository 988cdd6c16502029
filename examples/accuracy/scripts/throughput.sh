#!/usr/bin/env bash
# Throughput of point_to_polygon_many against the plain scalar yardstick
# and a loop of point_to_polygon (src/bin/throughput.rs), built three ways:
# the default target (x86-64: SSE2), x86-64-v3 (AVX2), x86-64-v4
# (AVX-512, where the CPU has it) and -C target-cpu=native. Instructions
# per receiver-quad from callgrind (the difference between 3 and 1
# repetitions of each workload, so set-up cancels) for the first two
# (valgrind has no AVX-512); then wall-clock.
# Needs valgrind for the counts. Run from anywhere.
set -euo pipefail
cd "$(dirname "$0")/.."
grep -o -m1 'avx512f\|avx2' /proc/cpuinfo | head -1 | sed 's/^/cpu has: /' || true
build() { # name rustflags
  RUSTFLAGS="$2" cargo build --release --quiet --bin throughput --target-dir "target/tp-$1"
}
build default ""
build v3 "-C target-cpu=x86-64-v3"
grep -q avx512f /proc/cpuinfo && build v4 "-C target-cpu=x86-64-v4"
build native "-C target-cpu=native"

count() { # binary workload impl reps
  valgrind --tool=callgrind --callgrind-out-file=/dev/null "$1" count "$2" "$3" "$4" 2>&1 |
    sed -n 's/.*Collected : \([0-9]*\).*/\1/p'
}
if command -v valgrind >/dev/null; then
  echo "instructions per receiver-quad (callgrind)"
  printf '%-8s %-5s %10s %10s %10s\n' build work batch scalar yardstick
  for b in default v3; do
    for w in a b; do
      pairs=$([ "$w" = a ] && echo 262144 || echo 65536)
      row=""
      for i in batch scalar yardstick; do
        one=$(count "target/tp-$b/release/throughput" "$w" "$i" 1)
        three=$(count "target/tp-$b/release/throughput" "$w" "$i" 3)
        row="$row $(( (three - one) / 2 / pairs ))"
      done
      printf '%-8s %-5s %10s %10s %10s\n' "$b" "$w" $row
    done
  done
  echo
fi
for b in default v3 v4 native; do
  [ -x "target/tp-$b/release/throughput" ] || continue
  echo "--- $b build"
  "target/tp-$b/release/throughput"
done
