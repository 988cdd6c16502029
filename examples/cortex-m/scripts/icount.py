#!/usr/bin/env python3
"""Instruction counts from a QEMU execution trace.

Usage: icount.py ELF TRACE STDOUT NM

TRACE is QEMU's `-singlestep -d exec,nochain` log of the `icount` binary
(one line per executed instruction), STDOUT what the binary printed (the
`ICOUNT <name>` lines, one per measurement, in order), NM the output of
`nm -S` on ELF. Prints one line per measurement: the instructions executed
between `icount_start` and `icount_stop` less the `calibration`
measurement, and how many of them were spent in libm's sqrtf and atan2f
(with the atanf it calls) and in the soft-float helpers.
"""
import re
import sys

elf, trace, stdout, nm = sys.argv[1:5]

names = [l.split(" ", 1)[1].strip() for l in open(stdout) if l.startswith("ICOUNT ")]
names = [n for n in names if n != "end"]

# Symbol ranges (start, end, name) from `nm -S`.
ranges = []
for line in open(nm):
    parts = line.split()
    if len(parts) >= 4 and parts[2] in "tTwW":
        start, size = int(parts[0], 16) & ~1, int(parts[1], 16)
        ranges.append((start, start + size, parts[3]))
ranges.sort()


def sym(name_part):
    return [(a, b) for a, b, n in ranges if name_part in n]


def one(name_part):
    r = sym(name_part)
    if len(r) != 1:
        sys.exit("symbol %s: %d matches" % (name_part, len(r)))
    return r[0]


start_fn = one("icount_start")
stop_fn = one("icount_stop")
groups = {
    "sqrtf": sym("4sqrt5sqrtf"),
    "atan2f": sym("6atan2f6atan2f") + sym("5atanf5atanf"),
    "softfloat": [(a, b) for a, b, n in ranges if n.startswith("__aeabi_") or "compiler_builtins" in n
                  and ("float" in n or "mul" in n or "div" in n or "add" in n or "cmp" in n or "conv" in n)
                  or n.startswith(("__addsf3", "__subsf3", "__mulsf3", "__divsf3", "__adddf3", "__muldf3",
                                   "__divdf3", "__subdf3", "__lesf2", "__gesf2", "__eqsf2", "__unordsf2",
                                   "__fixsfsi", "__floatsisf", "__floatunsisf", "__extendsfdf2",
                                   "__truncdfsf2", "__fixunssfsi"))],
    "micromath": sym("micromath"),
}
entries = {"sqrtf": sym("4sqrt5sqrtf")[:1], "atan2f": sym("6atan2f6atan2f")[:1]}


def inside(pc, rs):
    return any(a <= pc < b for a, b in rs)


pc_re = re.compile(r"\[[0-9a-f]+/([0-9a-f]+)/")
windows = []
current = None
for line in open(trace):
    m = pc_re.search(line)
    if not m:
        continue
    pc = int(m.group(1), 16)
    if current is None:
        if pc == start_fn[0]:
            current = {"total": 0, "sqrtf": 0, "atan2f": 0, "softfloat": 0, "micromath": 0,
                       "sqrtf_calls": 0, "atan2f_calls": 0}
        continue
    if pc == stop_fn[0]:
        windows.append(current)
        current = None
        continue
    if start_fn[0] <= pc < start_fn[1]:
        continue
    current["total"] += 1
    for g, rs in groups.items():
        if inside(pc, rs):
            current[g] += 1
    for g, rs in entries.items():
        if rs and pc == rs[0][0]:
            current[g + "_calls"] += 1

if len(windows) != len(names):
    sys.exit("%d measurements in the trace, %d names printed" % (len(windows), len(names)))
base = windows[0]["total"]
for name, w in zip(names, windows):
    if name == "calibration":
        print("ICOUNT %-44s %7d  (markers and input passing, subtracted below)" % (name, w["total"]))
        continue
    extra = []
    if w["sqrtf_calls"]:
        extra.append("sqrtf %dx %d" % (w["sqrtf_calls"], w["sqrtf"]))
    if w["atan2f_calls"]:
        extra.append("atan2f %dx %d" % (w["atan2f_calls"], w["atan2f"]))
    if w["softfloat"]:
        extra.append("soft-float helpers %d" % w["softfloat"])
    if w["micromath"]:
        extra.append("micromath %d" % w["micromath"])
    print("ICOUNT %-44s %7d  (%s)" % (name, w["total"] - base, ", ".join(extra) or "-"))
