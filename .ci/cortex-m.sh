#!/usr/bin/env bash
# The crate on Cortex-M: builds the firmware probes of examples/cortex-m for
# thumbv7em-none-eabihf (Cortex-M4F) and thumbv6m-none-eabi (Cortex-M0),
# proves at link time that no panic path is left, runs the test vectors
# under QEMU (mps2-an386 and microbit), and prints a size / stack /
# instruction-count report against the crate's budgets (the table BUDGETS
# below). With a nightly toolchain it also bounds the stack statically from
# the call graph (-Z emit-stack-sizes).
#
# Run from anywhere, as root, on a fresh machine: it installs what it needs
# (rustup targets, llvm-tools, QEMU unpacked from Debian's package into
# examples/cortex-m/target/qemu, its shared libraries) and skips what is
# already there. Fails on a panic path, a failing vector, a failed build,
# or a measurement over its budget (where a figure is still over its
# budget, over its recorded ceiling instead: CEILINGS below).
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

# -------------------------------------------------------------- budgets --
# One row per budget: name | probe functions (FORMFACTOR_PROBE_ONLY; "A - B"
# measures A on top of B) | flash M4F | flash M0 | stack M4F | stack M0
# (painted and static bound, bytes) | instructions M4F | instructions M0
# (evaluations of the icount binary, "name=limit;..."). "-" is no budget.
# The stack columns are read for the last function of the probe list (a
# row "A,B - A" is B's stack). Every probe must also link no f64 helper
# (F64_SYMBOLS below): software double precision or an f64 libm function.
# A row whose functions the probe does not know (src/probe.rs, FUNCTIONS)
# is skipped, so rows for functions still to come can stand here.
BUDGETS='
point_to_point|point_to_point|1536|2560|128|192|kernel=300|kernel=6000
point_to_disk|point_to_disk|2048|3072|160|256|disk=400|disk=8000
point_to_polygon|point_to_polygon|6144|9216|512|768|quad=1200;clipped quad=1800|quad=35000
kernel + disk + polygon + clip_polygon|point_to_point,point_to_disk,point_to_polygon,clip_polygon|10240|14336|-|-|-|-
point_to_disk_exact|point_to_disk_exact|4096|6144|512|768|exact front=600;exact straddling=2500;exact straddling small=2500|exact front=12000
polygon_to_polygon (on top of point_to_polygon)|point_to_polygon,polygon_to_polygon - point_to_polygon|4096|6144|2048|2048|-|-
point_to_polygon_occluded (on top of point_to_polygon)|point_to_polygon,point_to_polygon_occluded - point_to_polygon|4096|6144|-|-|-|-
'
# Recorded ceilings (a ratchet): for a figure still over its budget, the
# most it may measure until it is brought within the budget. One line per
# figure, "label=bytes or instructions", the label as the over-budget list
# below prints it (row name, then "flash M4F", "stack painted M0",
# "instructions quad M4F", ...). Such a figure is reported as OVER BUDGET
# (ceiling X) and fails only above X; a figure with no ceiling fails above
# its budget. Lower a ceiling whenever a change shrinks its figure (about
# the new figure + 2 %); remove it once the figure is within its budget
# (the report says so). Recorded at e696f7f (the first report of this
# table), each the measurement + 2 %, rounded up; the point_to_polygon,
# together and polygon_to_polygon M4F rows lowered at ef71a07 the same way;
# every row lowered (polygon_to_polygon raised, point_to_disk_exact added)
# to the figures after the lean, fields, diskexact and surfaces merges;
# polygon_to_polygon raised again for issue 16's unresolved-triangle bound
# (the distance to the source's boundary): 13616 -> 14976 B M4F, 14720 ->
# 16064 B M0 (probes FORMFACTOR_PROBE_ONLY=point_to_polygon[,polygon_to_polygon]).
# Issue 17 (branch diskf32): the exact disk's flash lowered to its
# double-f32 figures + 2 %, its stack and instruction ceilings added at
# the branch's final figures + 2 %, polygon_to_polygon's stack at its
# first measurement + 2 %; the M4F stack of
# point_to_point and point_to_disk raised by 32-40 B: the fused
# multiply-add's inline assembly (values through core registers) enlarges
# dot_split's frame (docs/firmware.md, "Budgets (issue 17)").
# After merging both: polygon_to_polygon's static stack bound with issue
# 16's 52-byte leaves (48 before) is 6824~ / 7068~ B (this script on the
# merged main); its ceilings are those + 2 %.
# Issue 17 (branch p2pfirm): polygon_to_polygon's rows lowered to its
# figures + 2 % after 36-byte leaves built in place and no memcpy/memmove
# linked: flash 12392 / 14772 B, stack painted 3852 / 4092 B, bound
# 4624~ / 4884~ B (M4F / M0; docs/firmware.md, "polygon_to_polygon budget").
# Issue 19 (branch occlusion4): point_to_polygon_occluded's flash on top of
# point_to_polygon (the goal 4 / 6 KiB), first recorded: 17664 / 17940 B
# (probes FORMFACTOR_PROBE_ONLY=point_to_polygon[,point_to_polygon_occluded]
# built as this script builds them), ceilings + 2 %; raised after the
# merge with issue 16's located errors (the occluder's index on the error
# path): 18184 / 18300 B (this script on the merged main), + 2 %.
# Issue 17 (branch smallfirm): point_to_point and point_to_disk take one
# path for every input; their ceilings lowered to this script's figures +
# 2 % (point_to_point 1864 / 4564 B, stacks 396 / 384 and 556 / 556~ B;
# point_to_disk 4608 B on the M0, same stacks), point_to_disk's M4F flash
# ceiling removed (2016 B, within its 2048 B budget).
# After merging the session's five branches (a clean clone's .ci/run):
# point_to_polygon's flash, painted stacks, M0 bound and clipped-quad
# count, and the kernel + disk + polygon + clip_polygon flash lowered to
# their figures + 2 % (11144 / 18128, 772 / 1044, 1188~, 2716, 15492 /
# 22328); the rest stays where figure + 2 % is above its ceiling.
CEILINGS='
point_to_polygon_occluded (on top of point_to_polygon) flash M4F=18548
point_to_polygon_occluded (on top of point_to_polygon) flash M0=18666
point_to_point flash M4F=1902
point_to_point flash M0=4656
point_to_point stack painted M4F=404
point_to_point stack bound M4F=392
point_to_point stack painted M0=568
point_to_point stack bound M0=568
point_to_disk flash M0=4701
point_to_disk stack painted M4F=404
point_to_disk stack bound M4F=392
point_to_disk stack painted M0=568
point_to_disk stack bound M0=568
point_to_polygon flash M4F=11367
point_to_polygon flash M0=18491
point_to_polygon stack painted M4F=788
point_to_polygon stack bound M4F=955
point_to_polygon stack painted M0=1065
point_to_polygon stack bound M0=1212
point_to_polygon instructions quad M4F=1691
point_to_polygon instructions clipped quad M4F=2771
point_to_polygon instructions quad M0=54240
kernel + disk + polygon + clip_polygon flash M4F=15802
kernel + disk + polygon + clip_polygon flash M0=22775
polygon_to_polygon (on top of point_to_polygon) flash M4F=12640
polygon_to_polygon (on top of point_to_polygon) flash M0=15068
point_to_disk_exact flash M4F=9115
point_to_disk_exact flash M0=11963
point_to_disk_exact stack painted M4F=943
point_to_disk_exact stack bound M4F=931
point_to_disk_exact stack painted M0=1212
point_to_disk_exact stack bound M0=1196
point_to_disk_exact instructions exact straddling M4F=9002
point_to_disk_exact instructions exact straddling small M4F=4673
point_to_disk_exact instructions exact front M0=13983
polygon_to_polygon (on top of point_to_polygon) stack painted M4F=3930
polygon_to_polygon (on top of point_to_polygon) stack bound M4F=4717
polygon_to_polygon (on top of point_to_polygon) stack painted M0=4174
polygon_to_polygon (on top of point_to_polygon) stack bound M0=4982
'
# A row stands here before its function does: the flash loop below skips a
# row whose probe functions are not in src/probe.rs (FUNCTIONS) yet, and the
# table leaves it out. To measure a new function, add its name to FUNCTIONS
# in src/probe.rs with an `if !EMPTY && const { on("name") } { ... }` call
# in the probe (see the existing entries), a STACK line in the vectors
# binary for its stack columns, and an ICOUNT evaluation for instructions.
known() { # every name of a comma-separated list is in the probe's FUNCTIONS
  local n
  for n in ${1//,/ }; do grep -q "^ *\"$n\",\$" src/probe.rs || return 1; done
}
# Software double precision (compiler-builtins' helpers, under their AEABI
# and libgcc names) and the f64 functions of libm: none may be linked into
# any probe (an f32 crate on an f32 core).
F64_SYMBOLS='^(__aeabi_(d[a-z0-9]+|f2d|u?i2d|u?l2d)|__[a-z]*df[a-z0-9]*|libm::math::(acos|asin|atan|atan2|cbrt|ceil|cos|cosh|exp|exp2|expm1|floor|fma|fmod|hypot|log|log10|log1p|log2|pow|round|sin|sinh|sqrt|tan|tanh|trunc)::.*)$'
no_f64() { # elf, label
  local found
  found=$("$NM" -C "$1" | awk '{print $NF}' | grep -E "$F64_SYMBOLS" | sed 's/::h[0-9a-f]\{16\}$//' | sort -u | tr '\n' ' ' || true)
  [ -z "$found" ] || fail "$2 links f64 code: $found"
}
MEASURE=$OUT/measurements.txt
: >"$MEASURE"

# ------------------------------------------------ no panic, and sizes --
FUNCTIONS="point_to_point point_to_disk point_to_disk_exact point_to_disk_visible point_to_polygon point_to_polygon_disks clip_polygon is_wholly_behind pair_is_culled with_visibility projected_solid_angle vec3 polygon_normal polygon_normal_in"
FAST_FUNCTIONS="fast::point_to_point fast::point_to_disk fast::point_to_polygon fast::point_to_polygon_disks"
declare -A BYTES
probe_bytes() { # target, features, FORMFACTOR_PROBE_ONLY (empty: all); sets B
  local t=$1 feat=$2 only=$3 key="$1,$2,$3"
  if [ -z "${BYTES[$key]:-}" ]; then
    if [ -n "$only" ]; then
      FORMFACTOR_PROBE_ONLY=$only build --target "$t" ${feat:+--features "$feat"} --bin probe
    else
      env -u FORMFACTOR_PROBE_ONLY cargo build -q --release --target "$t" ${feat:+--features "$feat"} --bin probe
    fi || fail "$t: probe of ${only:-everything}${feat:+ ($feat)} does not link (a panic path?)"
    no_f64 "target/$t/release/probe" "$t: probe of ${only:-everything}${feat:+ ($feat)}"
    BYTES[$key]=$(( $(flash "target/$t/release/probe") - empty ))
  fi
  B=${BYTES[$key]}
}
for t in "$M4" "$M0"; do
  step "$t: probes (a panic path fails the link)"
  bin=target/$t/release
  env -u FORMFACTOR_PROBE_ONLY cargo build -q --release --target "$t" --bin empty || fail "$t: empty probe"
  empty=$(flash $bin/empty)
  probe_bytes "$t" "" ""
  # The check itself: a probe with a deliberate out-of-bounds index must
  # fail to link on the undefined panic symbol.
  if FORMFACTOR_PROBE_ONLY=self_test_panic build --target "$t" --bin probe >"$OUT/selftest-$t.log" 2>&1; then
    fail "$t: the panic self-test linked: the no-panic check proves nothing"
  fi
  grep -q "undefined symbol: formfactor_has_a_panic_path" "$OUT/selftest-$t.log" ||
    { cat "$OUT/selftest-$t.log"; fail "$t: the panic self-test failed for another reason"; }
  for f in $FUNCTIONS; do probe_bytes "$t" "" "$f"; done
  probe_bytes "$t" fast ""
  for f in $FAST_FUNCTIONS; do probe_bytes "$t" fast "$f"; done
  # The budget rows.
  while IFS='|' read -r name only _; do
    [ -n "$name" ] || continue
    on=${only%% - *}; base=
    [ "$on" = "$only" ] || base=${only#* - }
    known "$on" || { echo "budget row '$name': not in the probe yet, skipped"; continue; }
    probe_bytes "$t" "" "$on"; b=$B
    [ -z "$base" ] || { probe_bytes "$t" "" "$base"; b=$(( b - B )); }
    echo "FLASH|$t|$name|$b" >>"$MEASURE"
  done <<<"$BUDGETS"
  echo "no panic path: every probe links; the self-test probe does not"
  echo "no f64: no probe links software double precision or an f64 libm function"

  step "$t: with the defmt feature"
  env -u FORMFACTOR_PROBE_ONLY cargo build -q --release --target "$t" --features defmt --bin probe --bin empty || fail "$t: defmt build"
  env -u FORMFACTOR_PROBE_ONLY cargo build -q --release --target "$t" --features defmt,fast --bin probe || fail "$t: defmt+fast build"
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
# The build users get (no `fast` feature linked in) for the figures and the
# budgets; a second build with the `fast` module for its own figures.
for t in "$M4" "$M0"; do
  build --target "$t" --bin icount
  cp "target/$t/release/icount" "target/$t/release/icount-default"
  build --target "$t" --features fast --bin icount
done
echo "Cortex-M4F, libm:"
icount mps2-an386 cortex-m4 "target/$M4/release/icount-default" m4
echo "Cortex-M0 (soft float), libm:"
icount microbit cortex-m0 "target/$M0/release/icount-default" m0
echo "with the fast module linked in (micromath):"
icount mps2-an386 cortex-m4 "target/$M4/release/icount" m4-fast
icount microbit cortex-m0 "target/$M0/release/icount" m0-fast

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
step "REPORT"
echo "Flash bytes of the crate as the probe uses it (probe - empty probe), opt-level \"s\", fat LTO."
echo "Per function: that function alone; shared code (libm, validation) counts in each, so the rows do not add up."
echo "Stack bytes of one call: 'painted' is the high-water mark over the test vectors (stable build);"
echo "'bound' the worst path of the call graph (nightly build; ~ where a callee's size is read from its prologue,"
echo "? where recursion or an indirect call leaves it open)."
bound() { [ -n "$STATIC_OK" ] && sed -n "s/^STATIC $2 \{1,\}\([0-9]\{1,\}[~?]\{0,1\}\) .*/\1/p" "$OUT/static-$1.txt"; }
stack() { sed -n "s/^STACK $2 \{1,\}\([0-9]\{1,\}\)$/\1/p" "$1"; }
V4=$OUT/vectors-$M4.log
V0=$OUT/vectors-$M0.log
printf '\n%-30s %9s %9s %9s %9s %9s %9s\n' "" "M4F" "M0" "M4F stack" "M4F stack" "M0 stack" "M0 stack"
printf '%-30s %9s %9s %9s %9s %9s %9s\n' "function" "flash" "flash" "painted" "bound" "painted" "bound"
for f in $FUNCTIONS; do
  s4=$(stack "$V4" "$f"); s0=$(stack "$V0" "$f"); b4=$(bound "$M4" "$f" || true); b0=$(bound "$M0" "$f" || true)
  printf '%-30s %9s %9s %9s %9s %9s %9s\n' "$f" "${BYTES[$M4,,$f]}" "${BYTES[$M0,,$f]}" "${s4:--}" "${b4:--}" "${s0:--}" "${b0:--}"
done
printf '%-30s %9s %9s\n' "all of the above" "${BYTES[$M4,,]}" "${BYTES[$M0,,]}"
for f in $FAST_FUNCTIONS; do
  printf '%-30s %9s %9s\n' "$f" "${BYTES[$M4,fast,$f]}" "${BYTES[$M0,fast,$f]}"
done
printf '%-30s %9s %9s\n' "all, with fast::*" "${BYTES[$M4,fast,]}" "${BYTES[$M0,fast,]}"

printf '\nInstructions per evaluation (calibration subtracted; the M4F takes its square roots from vsqrt.f32):\n'
printf '%-44s %10s %10s %10s %10s\n' "evaluation" "M4F" "M4F fast" "M0" "M0 fast"
num() { sed -n "s/^ICOUNT $2 \{1,\}\([0-9]\{1,\}\) .*/\1/p" "$OUT/icount-$1.txt" | head -1; }
for e in "kernel" "disk" "quad" "clipped quad" "quad as disks, 2 subdivisions (8 disks)" \
  "exact front" "exact straddling" "exact straddling small"; do
  printf '%-44s %10s %10s %10s %10s\n' "$e" "$(num m4 "$e")" "$(num m4-fast "fast $e")" "$(num m0 "$e")" "$(num m0-fast "fast $e")"
done
printf '\nAccuracy on the vectors (max relative error where F > 1e-3, max absolute error):\n'
grep -E "^ERROR" "$V4" | sed 's/^ERROR/  M4F libm/'
grep -E "^FAST" "$V0" | sed 's/^FAST/  M0 fast/'
grep -E "^RESULT" "$V4" | sed 's/^/  M4F: /'
grep -E "^RESULT" "$V0" | sed 's/^/  M0:  /'

# The budgets: every figure beside its limit, as a Markdown table (the
# one in docs/firmware.md), and a failure for any figure over its limit.
step "BUDGETS (each function alone in a probe, fat LTO, opt-level \"s\", minus an empty probe; M4F / M0)"
python3 - "$MEASURE" "$V4" "$V0" "$OUT/static-$M4.txt" "$OUT/static-$M0.txt" \
  "$OUT/icount-m4.txt" "$OUT/icount-m0.txt" "${STATIC_OK:-0}" <<PY || fail "a figure exceeds its budget, or its recorded ceiling (table above)"
import re, sys
measure, v4, v0, st4, st0, ic4, ic0, static_ok = sys.argv[1:9]
budgets = [l.split("|") for l in """$BUDGETS""".strip().splitlines()]
flash = {}
for l in open(measure):
    _, t, name, b = l.rstrip("\n").split("|")
    flash[(t, name)] = int(b)
def grab(path, pat):
    try:
        return dict(re.findall(pat, open(path).read(), re.M))
    except OSError:
        return {}
painted = [grab(v4, r"^STACK (\S+) +(\d+)$"), grab(v0, r"^STACK (\S+) +(\d+)$")]
bound = [grab(st4, r"^STATIC (\S+) +(\d+[~?]?)"), grab(st0, r"^STATIC (\S+) +(\d+[~?]?)")]
counts = [grab(ic4, r"^ICOUNT (.+?) +(\d+)  \("), grab(ic0, r"^ICOUNT (.+?) +(\d+)  \(")]
ceilings = dict(l.rsplit("=", 1) for l in """$CEILINGS""".strip().splitlines())
over = []      # failures: over the budget with no ceiling, or over the ceiling
ratchet = []   # over the budget, within the recorded ceiling
spare = []     # within the budget, a ceiling still recorded
seen = []      # every label measured against a budget
def cell(value, limit, what):
    """'value / limit', marked when over (or unknown)."""
    if limit == "-":
        return None
    seen.append(what)
    if value is None:
        over.append(what + ": not measured")
        return "? / %s **not measured**" % limit
    v = int(str(value).rstrip("~?"))
    ceiling = ceilings.get(what)
    if str(value).endswith("?"):
        over.append("%s: %s (open bound) > %s" % (what, value, limit))
        return "%s / %s **open**" % (value, limit)
    if v <= int(limit):
        if ceiling is not None:
            spare.append(what)
        return "%s / %s" % (value, limit)
    if ceiling is not None and v <= int(ceiling):
        ratchet.append("%s: %s > %s, ceiling %s" % (what, value, limit, ceiling))
        return "%s / %s **OVER BUDGET** (ceiling %s)" % (value, limit, ceiling)
    if ceiling is not None:
        over.append("%s: %s > %s and > its ceiling %s" % (what, value, limit, ceiling))
        return "%s / %s **OVER CEILING** %s" % (value, limit, ceiling)
    over.append("%s: %s > %s" % (what, value, limit))
    return "%s / %s **OVER BUDGET**" % (value, limit)
rows = []
for name, only, f4, f0, s4, s0, i4, i0 in budgets:
    if ("$M4", name) not in flash:
        continue
    cells = []
    fl = [cell(flash.get(("$M4", name)), f4, name + " flash M4F"), cell(flash.get(("$M0", name)), f0, name + " flash M0")]
    cells.append(" · ".join(c for c in fl if c))
    st = []
    for k, (lim, core) in enumerate(((s4, "M4F"), (s0, "M0"))):
        if lim == "-":
            continue
        # The stack of the row's last function (B of "A,B - A").
        key = only.split(" - ")[0].split(",")[-1]
        p = painted[k].get(key)
        st.append("%s painted %s" % (core, cell(p, lim, "%s stack painted %s" % (name, core))))
        if static_ok == "1":
            st.append("%s bound %s" % (core, cell(bound[k].get(key), lim, "%s stack bound %s" % (name, core))))
    cells.append(" · ".join(st) or "")
    ins = []
    for k, (lims, core) in enumerate(((i4, "M4F"), (i0, "M0"))):
        if lims == "-":
            continue
        for item in lims.split(";"):
            e, lim = item.split("=")
            ins.append("%s %s %s" % (core, e, cell(counts[k].get(e), lim, "%s instructions %s %s" % (name, e, core))))
    cells.append(" · ".join(ins) or "")
    rows.append("| %s | %s |" % (name, " | ".join(cells)))
print("| | flash, bytes (measured / budget; ceiling where over) | stack, bytes | instructions per call |")
print("|---|---|---|---|")
for r in rows:
    print(r)
if static_ok != "1":
    print("(no nightly toolchain: static stack bounds not measured)")
unknown = sorted(set(ceilings) - set(seen))
if ratchet:
    print("\nOVER BUDGET, within the recorded ceiling (CEILINGS in .ci/cortex-m.sh):")
    for o in ratchet:
        print("  " + o)
if spare:
    print("\nwithin budget with a ceiling still recorded (remove it from CEILINGS):")
    for o in spare:
        print("  " + o)
if unknown:
    print("\nceilings for no measured figure (a row skipped, or a label misspelt):")
    for o in unknown:
        print("  " + o)
if over:
    print("\nFAILED, over the budget with no ceiling, or over the ceiling:")
    for o in over:
        print("  " + o)
    sys.exit(1)
if ratchet:
    print("\nno figure above its budget or, where over it, above its recorded ceiling")
else:
    print("\nevery figure within its budget")
PY
echo
echo "cortex-m: all checks passed"
