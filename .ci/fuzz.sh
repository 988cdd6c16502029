#!/usr/bin/env bash
# Fuzz smoke run: builds every cargo-fuzz target in fuzz/ and runs each one
# for FUZZ_SECONDS (default 35) from the committed seeds, one after another;
# fails on the first crash (libFuzzer exits non-zero and leaves the input in
# fuzz/artifacts/<target>/, which this script prints).
#
# Runs on stable with `-s none` (no sanitizer: the crate forbids `unsafe`)
# and `-a` (debug assertions, so integer overflow panics). The crate fuzzed
# is the one in the checkout this script sits in: running a copy's
# .ci/fuzz.sh fuzzes the copy.
#
# Environment: FUZZ_SECONDS (per target), FUZZ_SEED (libFuzzer's -seed,
# fixed by default), FUZZ_TARGETS (space-separated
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

secs="${FUZZ_SECONDS:-35}"
# A fixed libFuzzer seed makes the smoke run explore the same inputs every
# time (a prefix of them on a slower machine), so CI is not a lottery; long
# campaigns (fuzz/long_run.sh) use random seeds. FUZZ_SEED overrides it.
seed="${FUZZ_SEED:-20261214}"
read -r -a targets <<< "${FUZZ_TARGETS:-$(cargo fuzz list | tr '\n' ' ')}"
corpus="${FUZZ_CORPUS:-$(mktemp -d)}"

echo "--- cargo fuzz $(cargo fuzz --version | awk '{print $2}'), crate at $root"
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
  echo "--- $t, ${secs}s"
  if ! cargo fuzz run -s none -a "$t" "$corpus/$t" "seeds/$t" -- \
      -max_total_time="$secs" -seed="$seed" -print_final_stats=1 > "$corpus/$t.log" 2>&1; then
    tail -n 60 "$corpus/$t.log"
    echo "fuzz.sh: $t failed; artifacts:" >&2
    ls -l "artifacts/$t" >&2 || true
    exit 1
  fi
  grep -E '^Done|^#[0-9]+.*cov: ' "$corpus/$t.log" | tail -n 2
done
echo "--- all ${#targets[@]} targets passed ($(( $(date +%s) - start ))s of fuzzing)"
