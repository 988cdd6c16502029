#!/usr/bin/env bash
# Side-by-side view-factor matrices: this crate against View3D 3.2 built
# from its public source (not part of this repository; never run in CI).
#
#   bash examples/view3d_compare.sh /path/to/View3D-3.2
#
# Builds View3D (gcc -O2) into target/view3d/, writes the enclosures as
# .vs3 files (examples/view3d_compare.rs), runs View3D on each (best CPU
# time of 3 runs, its own "seconds to compute view factors", printed with
# more digits by a patched copy of its log line), then prints the table of
# docs/matrices.md. Single thread on both sides.
set -euo pipefail
src="${1:-}"
if [ -z "$src" ] || [ ! -d "$src/src" ]; then
    echo "view3d_compare: no View3D source folder given (usage: $0 VIEW3D_SOURCE_DIR); skipped."
    exit 0
fi
root="$(cd "$(dirname "$0")/.." && pwd)"
out="$root/target/view3d"
mkdir -p "$out/build" "$out/cases"
cp "$src"/src/*.c "$src"/src/*.h "$out/build/"
# Widen the compute-time line from 2 to 6 decimals (the build copy only).
sed -i 's/%7.2f seconds to compute view factors/%12.6f seconds to compute view factors/' "$out/build/v3main.c"
(cd "$out/build" && gcc -O2 -D_MAX_PATH=260 -Dstrcmpi=strcasecmp -o "$out/view3d" \
    ctrans.c getdat.c heap.c misc.c polygn.c savevf.c test3d.c v3main.c view3d.c \
    viewobs.c viewpp.c viewunob.c -lm)
cd "$root"
cargo build --release --example view3d_compare
bin="$root/target/release/examples/view3d_compare"
"$bin" write "$out/cases"
for f in "$out"/cases/*.vs3; do
    name="$(basename "$f" .vs3)"
    best=""
    for _ in 1 2 3; do
        (cd "$out/cases" && "$out/view3d" "$name.vs3" "$name.vf" > /dev/null 2>&1)
        t="$(grep 'seconds to compute view factors' "$out/cases/VIEW3D.LOG" | awk '{print $1}')"
        if [ -z "$best" ] || awk -v a="$t" -v b="$best" 'BEGIN{exit !(a<b)}'; then best="$t"; fi
    done
    echo "$best" > "$out/cases/$name.seconds"
    echo "View3D $name: $best s"
done
"$bin" compare "$out/cases"
lscpu | head -n 20
