#!/usr/bin/env python3
"""Bytes of one function of a firmware probe by inlining chain.

Usage, from examples/cortex-m after a probe build, e.g.
  FORMFACTOR_PROBE_ONLY=point_to_polygon cargo build --release \
      --target thumbv7em-none-eabihf --bin probe
  python3 scripts/inlined.py target/thumbv7em-none-eabihf/release/probe \
      cortex_m_rt_main 4

Disassembles the symbol whose name contains the second argument
(llvm-objdump of the rust toolchain's llvm-tools), asks llvm-symbolizer
(on PATH) for the inlining chain of every instruction, and prints the
bytes per chain, cut to the given depth below the symbol itself (default
1), largest first.
"""
import collections
import re
import subprocess
import sys


def main():
    elf, sym = sys.argv[1], sys.argv[2]
    depth = int(sys.argv[3]) if len(sys.argv) > 3 else 1
    sysroot = subprocess.run(["rustc", "--print", "sysroot"], capture_output=True, text=True).stdout.strip()
    host = re.search(r"host: (\S+)", subprocess.run(["rustc", "-vV"], capture_output=True, text=True).stdout).group(1)
    objdump = f"{sysroot}/lib/rustlib/{host}/bin/llvm-objdump"
    dis = subprocess.run([objdump, "-d", "--no-show-raw-insn", elf], capture_output=True, text=True).stdout
    addrs, inside = [], False
    for line in dis.splitlines():
        if re.match(r"^[0-9a-f]+ <", line):
            inside = sym in line
            continue
        m = re.match(r"^\s+([0-9a-f]+):", line)
        if inside and m:
            addrs.append(int(m.group(1), 16))
    if not addrs:
        sys.exit(f"no symbol containing {sym!r} in {elf}")
    sizes = [b - a for a, b in zip(addrs, addrs[1:])] + [2]
    out = subprocess.run(
        ["llvm-symbolizer", "--obj=" + elf, "--inlines", "--functions=short", "--demangle"],
        input="".join(f"{a:#x}\n" for a in addrs),
        capture_output=True,
        text=True,
    ).stdout
    tally = collections.Counter()
    for block, size in zip(out.strip("\n").split("\n\n"), sizes):
        lines = block.splitlines()
        chain = list(reversed(lines[0::2]))  # outermost first
        tally[" > ".join(chain[1 : 1 + depth]) or chain[0]] += size
    for key, n in tally.most_common():
        print(n, key)
    print("total", sum(sizes))


main()
