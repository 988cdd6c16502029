#!/usr/bin/env bash
# Fuzz smoke run: builds every cargo-fuzz target in fuzz/ and runs each one
# from the committed seeds, one after another (90 s for the two surface
# targets, polygon_to_polygon and view_factor_matrix, 20 s for the others:
# 6 minutes in all); fails on the first crash (libFuzzer exits non-zero and
# leaves the input in fuzz/artifacts/<target>/, which this script prints).
#
# Runs on stable with `-s none` (no sanitizer: the crate forbids `unsafe`)
# and `-a` (debug assertions, so integer overflow panics). The crate fuzzed
# is the one in the checkout this script sits in: running a copy's
# .ci/fuzz.sh fuzzes the copy.
#
# Environment: FUZZ_SECONDS (per target, every target), FUZZ_SEED
# (libFuzzer's -seed; by default a new one per run, from the clock, printed
# so that a failure replays with FUZZ_SEED=<it>), FUZZ_TARGETS (space-separated
# subset), FUZZ_CORPUS (a corpus folder to keep; default a fresh temporary
# one), FUZZ_STRICT=1 (known findings fail too, see fuzz/README.md).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root/fuzz"
export CARGO_TERM_COLOR=never

CARGO_FUZZ_VERSION=0.13.2
if ! cargo fuzz --version 2>/dev/null | grep -qF "$CARGO_FUZZ_VERSION"; then
  cargo install cargo-fuzz --version "$CARGO_FUZZ_VERSION" --locked
fi
# libfuzzer-sys compiles libFuzzer's C++ sources.
if ! command -v c++ >/dev/null 2>&1; then
  if command -v apt-get >/dev/null 2>&1; then
    apt-get update -qq && apt-get install -y -qq --no-install-recommends g++
  else
    echo "fuzz.sh: a C++ compiler (c++) is needed to build libFuzzer" >&2
    exit 1
  fi
fi

# A seed per run: a fixed one replayed the same mutations on every commit,
# and the close-plate findings of issue 16 took seconds with any other
# seed. The seed is printed; FUZZ_SEED=<seed> replays a run.
seed="${FUZZ_SEED:-$(date +%s)}"
# Seconds per target: FUZZ_SECONDS for all, else more for the surface
# targets (their properties need an oracle per input: thousands of inputs
# a second, against millions for the point targets).
seconds_for() {
  if [ -n "${FUZZ_SECONDS:-}" ]; then
    echo "$FUZZ_SECONDS"
  else
    case "$1" in
      polygon_to_polygon | view_factor_matrix) echo 90 ;;
      *) echo 20 ;;
    esac
  fi
}
read -r -a targets <<< "${FUZZ_TARGETS:-$(cargo fuzz list | tr '\n' ' ')}"
corpus="${FUZZ_CORPUS:-$(mktemp -d)}"

echo "--- cargo fuzz $(cargo fuzz --version | awk '{print $2}'), crate at $root, seed $seed"
echo "--- seed generator is in sync with the committed seeds"
scratch="$(mktemp -d)"
cp -r seeds "$scratch/seeds"
cargo run --quiet --release --example seed_corpus > /dev/null
if ! diff -r "$scratch/seeds" seeds > /dev/null; then
  echo "fuzz.sh: seeds/ differs from what examples/seed_corpus.rs writes; rerun it and commit" >&2
  exit 1
fi

echo "--- build (${#targets[@]} targets)"
cargo fuzz build -s none -a

start=$(date +%s)
for t in "${targets[@]}"; do
  mkdir -p "$corpus/$t"
  secs="$(seconds_for "$t")"
  echo "--- $t, ${secs}s, seed $seed"
  if ! cargo fuzz run -s none -a "$t" "$corpus/$t" "seeds/$t" -- \
      -max_total_time="$secs" -seed="$seed" -print_final_stats=1 > "$corpus/$t.log" 2>&1; then
    tail -n 60 "$corpus/$t.log"
    echo "--- the failure:" >&2
    grep -A3 -m1 "panicked at" "$corpus/$t.log" | cut -c1-2000 >&2 || true
    echo "fuzz.sh: $t failed with seed $seed (replay: FUZZ_SEED=$seed FUZZ_TARGETS=$t bash .ci/fuzz.sh); artifacts:" >&2
    ls -l "artifacts/$t" >&2 || true
    exit 1
  fi
  grep -E '^Done|^#[0-9]+.*cov: ' "$corpus/$t.log" | tail -n 2
done
echo "--- all ${#targets[@]} targets passed ($(( $(date +%s) - start ))s of fuzzing, seed $seed)"
