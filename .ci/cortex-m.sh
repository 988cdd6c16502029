#!/usr/bin/env bash
# The crate on Cortex-M: builds the firmware probes of examples/cortex-m for
# thumbv7em-none-eabihf (Cortex-M4F) and thumbv6m-none-eabi (Cortex-M0),
# proves at link time that no panic path is left, runs the test vectors
# under QEMU (mps2-an386 and microbit), and prints a size / stack /
# instruction-count report. With a nightly toolchain it also bounds the
# stack statically from the call graph (-Z emit-stack-sizes).
#
# Run from anywhere, as root, on a fresh machine: it installs what it needs
# (rustup targets, llvm-tools, QEMU unpacked from Debian's package into
# examples/cortex-m/target/qemu, its shared libraries) and skips what is
# already there. Fails on a panic path, a failing vector or a failed build.
set -euo pipefail

ROOT=$(cd "$(dirname "$0")/.." && pwd)
FW=$ROOT/examples/cortex-m
OUT=$FW/target/report
M4=thumbv7em-none-eabihf
M0=thumbv6m-none-eabi
export CARGO_TERM_COLOR=never
# Vectors run in well under a second each; this only stops a hung machine.
QEMU_TIMEOUT=300

step() { printf '\n--- [%3ds] %s\n' "$SECONDS" "$*"; }
fail() { echo "cortex-m: FAILED: $*" >&2; exit 1; }

mkdir -p "$OUT"

# ------------------------------------------------------------ installs --
step "installs"
rustup target add "$M4" "$M0" >/dev/null 2>&1 || rustup target add "$M4" "$M0"
rustup component add llvm-tools >/dev/null 2>&1 || rustup component add llvm-tools
HOST=$(rustc -vV | sed -n 's/^host: //p')
LLVM=$(rustc --print sysroot)/lib/rustlib/$HOST/bin
[ -x "$LLVM/llvm-size" ] || fail "llvm-tools not found in $LLVM"
SIZE=$LLVM/llvm-size
NM=$LLVM/llvm-nm

QEMU_DIR=$FW/target/qemu
QEMU=$QEMU_DIR/usr/bin/qemu-system-arm
if [ ! -x "$QEMU" ]; then
  # Debian's qemu-system-arm unpacked, not installed: installing it would
  # remove the machine's newer qemu-utils.
  apt-get update -qq
  rm -rf "$QEMU_DIR" && mkdir -p "$QEMU_DIR/deb"
  (cd "$QEMU_DIR/deb" && apt-get download -qq qemu-system-arm 2>/dev/null)
  dpkg-deb -x "$QEMU_DIR"/deb/qemu-system-arm_*.deb "$QEMU_DIR"
  UPDATED=1
fi
# Its shared libraries: the package's dependencies, less the qemu-system
# packages themselves.
if [ -z "${UPDATED:-}" ] && ! apt-cache depends qemu-system-arm >/dev/null 2>&1; then
  apt-get update -qq
  UPDATED=1
fi
missing=()
for dep in $(apt-cache depends qemu-system-arm 2>/dev/null | sed -n 's/^ *Depends: //p' | sort -u); do
  case "$dep" in qemu-*|"<"*) continue ;; esac
  dpkg-query -W -f='${Status}' "$dep" 2>/dev/null | grep -q "install ok installed" || missing+=("$dep")
done
if [ ${#missing[@]} -gt 0 ]; then
  [ -n "${UPDATED:-}" ] || apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
if ldd "$QEMU" | grep -q "not found"; then
  ldd "$QEMU" | grep "not found"
  fail "qemu-system-arm is missing shared libraries"
fi
"$QEMU" --version | head -1
export PATH=$QEMU_DIR/usr/bin:$PATH

cd "$FW"
build() { cargo build -q --release "$@"; }
# Flash bytes: everything the image loads (vector table, code, read-only
# data, initialised data).
flash() { "$SIZE" -A "$1" | awk '$1==".vector_table"||$1==".text"||$1==".rodata"||$1==".data"{s+=$2} END{print s}'; }

# ------------------------------------------------ no panic, and sizes --
FUNCTIONS="point_to_point point_to_disk point_to_disk_visible point_to_polygon point_to_polygon_disks clip_polygon is_wholly_behind pair_is_culled with_visibility projected_solid_angle vec3"
FAST_FUNCTIONS="fast::point_to_point fast::point_to_disk fast::point_to_polygon fast::point_to_polygon_disks"
declare -A BYTES
for t in "$M4" "$M0"; do
  step "$t: probes (a panic path fails the link)"
  bin=target/$t/release
  build --target "$t" --bin probe --bin empty || fail "$t: probe does not link (a panic path?)"
  empty=$(flash $bin/empty)
  BYTES[$t,all]=$(( $(flash $bin/probe) - empty ))
  # The check itself: a probe with a deliberate out-of-bounds index must
  # fail to link on the undefined panic symbol.
  if FORMFACTOR_PROBE_ONLY=self_test_panic build --target "$t" --bin probe >"$OUT/selftest-$t.log" 2>&1; then
    fail "$t: the panic self-test linked: the no-panic check proves nothing"
  fi
  grep -q "undefined symbol: formfactor_has_a_panic_path" "$OUT/selftest-$t.log" ||
    { cat "$OUT/selftest-$t.log"; fail "$t: the panic self-test failed for another reason"; }
  for f in $FUNCTIONS; do
    FORMFACTOR_PROBE_ONLY=$f build --target "$t" --bin probe || fail "$t: probe of $f does not link"
    BYTES[$t,$f]=$(( $(flash $bin/probe) - empty ))
  done
  build --target "$t" --features fast --bin probe || fail "$t: fast probe does not link"
  BYTES[$t,fast]=$(( $(flash $bin/probe) - empty ))
  for f in $FAST_FUNCTIONS; do
    FORMFACTOR_PROBE_ONLY=$f build --target "$t" --features fast --bin probe || fail "$t: probe of $f does not link"
    BYTES[$t,$f]=$(( $(flash $bin/probe) - empty ))
  done
  echo "no panic path: every probe links; the self-test probe does not"

  step "$t: with the defmt feature"
  build --target "$t" --features defmt --bin probe --bin empty || fail "$t: defmt build"
  build --target "$t" --features defmt,fast --bin probe || fail "$t: defmt+fast build"
  echo "defmt builds link"
done

# -------------------------------------------------------------- vectors --
run_vectors() { # target, features, log
  local t=$1 feat=$2 log=$3
  build --target "$t" ${feat:+--features "$feat"} --bin vectors
  if ! timeout "$QEMU_TIMEOUT" cargo run -q --release --target "$t" ${feat:+--features "$feat"} --bin vectors >"$log" 2>&1 </dev/null; then
    grep -E "FAIL|PANIC" -A4 "$log" | head -60 || tail -40 "$log"
    fail "$t: test vectors (see $log)"
  fi
  grep -E "^(RESULT|ERROR|FAST)" "$log"
}
step "$M4 (mps2-an386): test vectors"
run_vectors "$M4" "" "$OUT/vectors-$M4.log"
step "$M0 (microbit): test vectors, with the fast module"
run_vectors "$M0" "fast" "$OUT/vectors-$M0.log"

# --------------------------------------------------- instruction counts --
icount() { # machine, cpu, elf, name
  local log=$OUT/trace-$4.log
  timeout "$QEMU_TIMEOUT" qemu-system-arm -cpu "$2" -machine "$1" -nographic \
    -semihosting-config enable=on,target=native -kernel "$3" \
    -singlestep -d exec,nochain -D "$log" >"$OUT/icount-$4.out" </dev/null || fail "icount run $4"
  "$NM" -S "$3" >"$OUT/icount-$4.nm"
  python3 scripts/icount.py "$3" "$log" "$OUT/icount-$4.out" "$OUT/icount-$4.nm" \
    "$OUT/profile-$4.txt" "$NM" >"$OUT/icount-$4.txt"
  rm -f "$log"
  cat "$OUT/icount-$4.txt"
  echo "where the instructions go (callees excluded; all in $OUT/profile-$4.txt):"
  grep -E "^PROFILE (kernel|disk|quad|clipped quad):" "$OUT/profile-$4.txt" | cut -c1-240
}
step "instruction counts, one evaluation each (QEMU, one instruction per block)"
build --target "$M4" --features fast --bin icount
build --target "$M0" --features fast --bin icount
echo "Cortex-M4F, libm:"
icount mps2-an386 cortex-m4 "target/$M4/release/icount" m4
echo "Cortex-M0 (soft float), libm and fast (micromath):"
icount microbit cortex-m0 "target/$M0/release/icount" m0

step "sqrt experiment: libm's sqrtf replaced by vsqrt.f32 on the Cortex-M4F"
# The real libm source the stand-in re-exports, from cargo's own metadata.
LIBM=$(cargo metadata -q --format-version 1 | python3 -c '
import json, sys
m = json.load(sys.stdin)
print([p["manifest_path"] for p in m["packages"] if p["name"] == "libm"][0].rsplit("/", 1)[0])')
ln -sfn "$LIBM" vsqrt/libm-upstream
# The parent's target folder: only what depends on libm is built again.
(cd vsqrt && cargo build -q --release --target "$M4" --features fast --bin icount-vsqrt --bin vectors-vsqrt \
  --target-dir ../target 2>"$OUT/vsqrt-build.log") || { cat "$OUT/vsqrt-build.log"; fail "vsqrt build"; }
icount mps2-an386 cortex-m4 "target/$M4/release/icount-vsqrt" m4-vsqrt
timeout "$QEMU_TIMEOUT" qemu-system-arm -cpu cortex-m4 -machine mps2-an386 -nographic \
  -semihosting-config enable=on,target=native -kernel "target/$M4/release/vectors-vsqrt" \
  >"$OUT/vectors-vsqrt.log" </dev/null || { grep -E "FAIL|PANIC" -A4 "$OUT/vectors-vsqrt.log" | head -40; fail "vectors with vsqrt"; }
grep -E "^RESULT" "$OUT/vectors-vsqrt.log" | sed 's/^/vectors with vsqrt: /'

# --------------------------------------------------- static stack bound --
step "static stack bound: call graph of the vectors binary (nightly -Z emit-stack-sizes)"
STATIC_OK=
if cargo +nightly --version >/dev/null 2>&1 && rustup +nightly target add "$M4" "$M0" >/dev/null 2>&1; then
  STATIC_OK=1
  for t in "$M4" "$M0"; do
    cargo +nightly build -q --release --target "$t" --bin vectors --target-dir target/stack-sizes \
      --config "target.$t.rustflags=[\"-Zemit-stack-sizes\"]" || fail "$t: nightly stack-sizes build"
    elf=target/stack-sizes/$t/release/vectors
    "$LLVM/llvm-readobj" --stack-sizes "$elf" >"$OUT/stack-sizes-$t.txt"
    "$LLVM/llvm-objdump" -d --no-show-raw-insn "$elf" >"$OUT/disassembly-$t.txt"
    python3 scripts/stack.py "$OUT/stack-sizes-$t.txt" "$OUT/disassembly-$t.txt" "$LLVM" "$elf" >"$OUT/static-$t.txt"
    echo "$t:"
    cat "$OUT/static-$t.txt"
    # The same binary painted: the bound must hold for it.
    case $t in "$M4") machine="-cpu cortex-m4 -machine mps2-an386" ;; *) machine="-cpu cortex-m0 -machine microbit" ;; esac
    # shellcheck disable=SC2086
    timeout "$QEMU_TIMEOUT" qemu-system-arm $machine -nographic -semihosting-config enable=on,target=native \
      -kernel "$elf" >"$OUT/vectors-nightly-$t.log" </dev/null || fail "$t: nightly vectors"
    python3 - "$OUT/vectors-nightly-$t.log" "$OUT/static-$t.txt" <<'PY' ||
import re, sys
painted = dict(re.findall(r"^STACK (\S+) +(\d+)$", open(sys.argv[1]).read(), re.M))
bound = dict(re.findall(r"^STATIC (\S+) +(\d+)[~ ]", open(sys.argv[2]).read(), re.M))
bad = [f for f in bound if f in painted and int(painted[f]) > int(bound[f])]
print("painted on this binary, at most the closed bounds: " + ("yes" if not bad else "NO for " + ", ".join(bad)))
sys.exit(1 if bad else 0)
PY
      echo "WARNING: $t: a painted stack exceeds its closed static bound: the call-graph analysis misses something"
  done
else
  echo "no nightly toolchain: static stack bound skipped (the painted figures stand)"
fi

# --------------------------------------------------------------- report --
stack() { sed -n "s/^STACK $2 \{1,\}\([0-9]\{1,\}\)$/\1/p" "$1"; }
bound() { [ -n "$STATIC_OK" ] && sed -n "s/^STATIC $2 \{1,\}\([0-9]\{1,\}[~?]\{0,1\}\) .*/\1/p" "$OUT/static-$1.txt"; }
V4=$OUT/vectors-$M4.log
V0=$OUT/vectors-$M0.log

step "REPORT"
echo "Flash bytes of the crate as the probe uses it (probe - empty probe), opt-level \"s\", fat LTO."
echo "Per function: that function alone; shared code (libm, validation) counts in each, so the rows do not add up."
echo "Stack bytes of one call: 'painted' is the high-water mark over the test vectors (stable build);"
echo "'bound' the worst path of the call graph (nightly build; ~ where a callee's size is read from its prologue)."
printf '\n%-30s %9s %9s %9s %9s %9s %9s\n' "" "M4F" "M0" "M4F stack" "M4F stack" "M0 stack" "M0 stack"
printf '%-30s %9s %9s %9s %9s %9s %9s\n' "function" "flash" "flash" "painted" "bound" "painted" "bound"
for f in $FUNCTIONS; do
  s4=$(stack "$V4" "$f"); s0=$(stack "$V0" "$f"); b4=$(bound "$M4" "$f" || true); b0=$(bound "$M0" "$f" || true)
  printf '%-30s %9s %9s %9s %9s %9s %9s\n' "$f" "${BYTES[$M4,$f]}" "${BYTES[$M0,$f]}" "${s4:--}" "${b4:--}" "${s0:--}" "${b0:--}"
done
printf '%-30s %9s %9s\n' "all of the above" "${BYTES[$M4,all]}" "${BYTES[$M0,all]}"
for f in $FAST_FUNCTIONS; do
  printf '%-30s %9s %9s\n' "$f" "${BYTES[$M4,$f]}" "${BYTES[$M0,$f]}"
done
printf '%-30s %9s %9s\n' "all, with fast::*" "${BYTES[$M4,fast]}" "${BYTES[$M0,fast]}"
w4=$(sed -n 's/^STACK [a-z_0-9]* *\([0-9]*\)/\1/p' "$V4" | sort -n | tail -1)
w0=$(sed -n 's/^STACK [a-z_0-9]* *\([0-9]*\)/\1/p' "$V0" | sort -n | tail -1)
printf '\nbudgets: flash <= 6144 (M4F) / 10240 (M0) bytes: %s / %s; worst stack <= 512 bytes: %s / %s painted' \
  "${BYTES[$M4,all]}" "${BYTES[$M0,all]}" "$w4" "$w0"
if [ -n "$STATIC_OK" ]; then
  printf ', %s / %s bound' "$(sed -n 's/^STATIC [a-z_0-9]* *\([0-9]*\).*/\1/p' "$OUT/static-$M4.txt" | sort -n | tail -1)" \
    "$(sed -n 's/^STATIC [a-z_0-9]* *\([0-9]*\).*/\1/p' "$OUT/static-$M0.txt" | sort -n | tail -1)"
fi
echo

printf '\nInstructions per evaluation (calibration subtracted):\n'
printf '%-44s %10s %10s %10s %10s\n' "evaluation" "M4F libm" "M4F vsqrt" "M0 libm" "M0 fast"
num() { sed -n "s/^ICOUNT $2 \{1,\}\([0-9]\{1,\}\) .*/\1/p" "$OUT/icount-$1.txt" | head -1; }
for e in "kernel" "disk" "quad" "clipped quad" "quad as disks, 2 subdivisions (8 disks)"; do
  printf '%-44s %10s %10s %10s %10s\n' "$e" "$(num m4 "$e")" "$(num m4-vsqrt "$e")" "$(num m0 "$e")" "$(num m0 "fast $e")"
done
printf '\nM4F with micromath (fast): '
sed -n 's/^ICOUNT fast \(kernel\|disk\|quad\|clipped quad\) \{1,\}\([0-9]\{1,\}\) .*/\1 \2/p' "$OUT/icount-m4.txt" | paste -sd ';' -
printf '\nAccuracy on the vectors (max relative error where F > 1e-3, max absolute error):\n'
grep -E "^ERROR" "$V4" | sed 's/^ERROR/  M4F libm/'
grep -E "^FAST" "$V0" | sed 's/^FAST/  M0 fast/'
grep -E "^RESULT" "$V4" | sed 's/^/  M4F: /'
grep -E "^RESULT" "$V0" | sed 's/^/  M0:  /'
grep -E "^RESULT" "$OUT/vectors-vsqrt.log" | sed 's/^/  M4F with vsqrt: /'
echo
echo "cortex-m: all checks passed"
