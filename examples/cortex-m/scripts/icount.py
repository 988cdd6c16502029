#!/usr/bin/env python3
"""Instruction counts from a QEMU execution trace.

Usage: icount.py ELF TRACE STDOUT NM [PROFILE LLVM_NM]

TRACE is QEMU's `-singlestep -d exec,nochain` log of the `icount` binary
(one line per executed instruction), STDOUT what the binary printed (the
`ICOUNT <name>` lines, one per measurement, in order), NM the output of
`nm -S` on ELF. Prints one line per measurement: the instructions executed
between `icount_start` and `icount_stop` less the `calibration`
measurement; how many calls of libm's sqrtf and atan2f it made and the
instructions spent in them, callees included (soft-float helpers, atanf);
and the instructions spent in the soft-float helpers and in micromath.
"""
import bisect
import re
import subprocess
import sys

elf, trace, stdout, nm = sys.argv[1:5]
# Optional: a file for the per-function profile of each measurement
# (instructions executed in each function, callees excluded).
profile_out = sys.argv[5] if len(sys.argv) > 5 else None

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
starts = [a for a, _, _ in ranges]


def soft_float(name):
    """Whether a symbol is a soft-float helper of compiler-builtins."""
    if "compiler_builtins" in name and "float" in name:
        return True
    return re.match(r"__aeabi_(f|d|[iu]l?2[fd])|__(add|sub|mul|div)[sd]f3|__(eq|ne|lt|le|gt|ge|unord)[sd]f2"
                    r"|__fix|__float|__extend|__trunc", name) is not None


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
    "softfloat": [(a, b) for a, b, n in ranges if soft_float(n)],
    "micromath": sym("micromath"),
}
entries = {"sqrtf": sym("4sqrt5sqrtf")[:1], "atan2f": sym("6atan2f6atan2f")[:1]}


def inside(pc, rs):
    return any(a <= pc < b for a, b in rs)


pc_re = re.compile(r"\[[0-9a-f]+/([0-9a-f]+)/")
windows = []
current = None
# Inclusive attribution: from a tracked function's entry until control is
# back at the instruction after the call (2 or 4 bytes after the caller's
# last instruction: blx or bl).
inclusive = None  # (group, return addresses)
prev = 0
for line in open(trace):
    m = pc_re.search(line)
    if not m:
        continue
    pc = int(m.group(1), 16)
    last, prev = prev, pc
    if current is None:
        if pc == start_fn[0]:
            current = {"total": 0, "sqrtf": 0, "atan2f": 0, "softfloat": 0, "micromath": 0, "by": {},
                       "sqrtf_calls": 0, "atan2f_calls": 0}
        continue
    if pc == stop_fn[0]:
        windows.append(current)
        current = None
        continue
    if start_fn[0] <= pc < start_fn[1]:
        continue
    current["total"] += 1
    i = bisect.bisect_right(starts, pc) - 1
    fn = ranges[i][2] if i >= 0 and pc < ranges[i][1] else "?"
    current["by"][fn] = current["by"].get(fn, 0) + 1
    for g, rs in groups.items():
        if inside(pc, rs):
            current[g] += 1
    if inclusive is not None and pc in inclusive[1]:
        inclusive = None
    if inclusive is None:
        for g, rs in entries.items():
            if rs and pc == rs[0][0]:
                current[g + "_calls"] += 1
                inclusive = (g, (last + 2, last + 4))
    if inclusive is not None:
        current[inclusive[0]] += 1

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

if profile_out:
    # Demangled names from the same nm (next to it: -C).
    names_dem = {}
    try:
        raw = subprocess.run([sys.argv[6], "-n", elf], capture_output=True, text=True).stdout.splitlines()
        dem = subprocess.run([sys.argv[6], "-n", "-C", elf], capture_output=True, text=True).stdout.splitlines()
        for a, b in zip(raw, dem):
            a, b = a.split(" ", 2), b.split(" ", 2)
            if len(a) == 3 and len(b) == 3:
                names_dem[a[2]] = b[2]
    except (OSError, IndexError):
        pass

    def short(n):
        n = re.sub(r"::h[0-9a-f]{16}$", "", names_dem.get(n, n))
        while True:
            m = re.sub(r"<[^<>]*>", "", n)
            if m == n:
                break
            n = m
        n = n.replace("$u7b$", "{").replace("$u7d$", "}").replace("::_{", "::{")
        return re.sub(r"(::)+", "::", n).replace("formfactor::", "").rstrip(":")

    with open(profile_out, "w") as out:
        for name, w in zip(names, windows):
            top = sorted(w["by"].items(), key=lambda kv: -kv[1])[:8]
            out.write("PROFILE %s: %s\n" % (name, "; ".join("%s %d" % (short(k), v) for k, v in top)))
