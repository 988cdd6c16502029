#!/usr/bin/env bash
# The accuracy report's short check (examples/accuracy): the crate against a
# 256-bit MPFR reference on the same f32 inputs, failing on any NaN,
# infinity, out-of-range value, Err for valid input, or nonzero result where
# the reference is zero by construction. Installs GMP and MPFR (idempotent).
set -euo pipefail
cd "$(dirname "$0")/.."

missing=()
for pkg in libgmp-dev libmpfr-dev; do
  dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "ok installed" || missing+=("$pkg")
done
if [ ${#missing[@]} -gt 0 ]; then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}"
fi

cd examples/accuracy
cargo build --release --bins
# The reference's own checks: published values, and agreement with the
# crate's f64 quadrature oracle.
cargo test --release --test reference
./target/release/report --short
# The batch function (point_to_polygon_many) on a short run of its own
# families and of the report's, every goal checked.
./target/release/batch --groups 50 --cases 5000 --check-goals
