#!/usr/bin/env python3
"""Worst-case stack of each public function, from the call graph.

Usage: stack.py STACK_SIZES DISASSEMBLY [LLVM_BIN ELF]

STACK_SIZES is `llvm-readobj --stack-sizes` of the `vectors` binary built
with nightly `-Z emit-stack-sizes`, DISASSEMBLY its `llvm-objdump -d`. Each
public function is called from its own never-inlined wrapper
(`cases::call::*`); the bound of a wrapper is its frame plus the largest
bound among the functions it calls or tail-calls. Functions without a
stack-size record (compiler-builtins, assembly) get the size their prologue
pushes and subtracts, marked `~`. Recursion or an indirect call leaves the
bound open (`?`, with the reason): the figure then counts one level only.
"""
import re
import subprocess
import sys

sizes_txt, dis_txt = sys.argv[1:3]
# Optional: the llvm-tools folder and the ELF, to print demangled names.
demangled = {}
if len(sys.argv) > 4:
    nm, elf = sys.argv[3] + "/llvm-nm", sys.argv[4]
    try:
        raw = subprocess.run([nm, "-n", elf], capture_output=True, text=True).stdout.splitlines()
        dem = subprocess.run([nm, "-n", "-C", elf], capture_output=True, text=True).stdout.splitlines()
        for a, b in zip(raw, dem):
            a, b = a.split(" ", 2), b.split(" ", 2)
            if len(a) == 3 and len(b) == 3 and a[0] == b[0]:
                demangled[a[2]] = b[2]
    except OSError:
        pass


def pretty(names):
    """Demangled, without hashes and generic arguments, shortened."""
    short = []
    for n in names:
        n = demangled.get(n, n)
        n = re.sub(r"::h[0-9a-f]{16}$", "", n)
        while True:
            m = re.sub(r"<[^<>]*>", "", n)
            if m == n:
                break
            n = m
        n = re.sub(r"(::)+", "::", n).replace("::{", "{").rstrip(":")
        short.append(n.replace("formfactor_cortex_m::cases::call::", "call::").replace("formfactor::", ""))
    return short


sizes = {}
names = []
for line in open(sizes_txt):
    m = re.search(r"Functions: \[(.*)\]", line)
    if m:
        names = [n.strip() for n in m.group(1).split(",")]
        continue
    m = re.search(r"Size: 0x([0-9A-Fa-f]+)", line)
    if m:
        for n in names:
            sizes[n] = int(m.group(1), 16)
        names = []

head = re.compile(r"^([0-9a-f]+) <(.+)>:$")
insn = re.compile(r"^\s+([0-9a-f]+):\s+(\S+)\s*(.*)$")
target = re.compile(r"^(?:0x)?([0-9a-f]+) <([^>+]+)(\+0x[0-9a-f]+)?>")
funcs = {}
order = []
at = {}  # address -> the name objdump heads that function with
cur = None
for line in open(dis_txt):
    line = line.rstrip("\n")
    m = head.match(line)
    if m:
        cur = m.group(2)
        at[int(m.group(1), 16)] = cur
        funcs[cur] = {"calls": set(), "indirect": False, "prologue": 0, "open": True}
        order.append(cur)
        continue
    m = insn.match(line)
    if not m or cur is None:
        continue
    op, args = m.group(2), m.group(3)
    f = funcs[cur]
    if f["open"]:
        # Prologue: pushes and stack subtractions before the first branch.
        if op in ("push", "push.w", "stmdb", "stmdb.w") and "sp" in args.split(",")[0] or op.startswith("push"):
            regs = re.search(r"\{(.*)\}", args)
            if regs:
                f["prologue"] += 4 * len(regs.group(1).split(","))
        elif op == "vpush":
            regs = re.search(r"\{(.*)\}", args)
            if regs:
                per = 8 if "d" in regs.group(1) else 4
                f["prologue"] += per * len(regs.group(1).split(","))
        elif op.startswith("sub") and args.startswith("sp"):
            imm = re.search(r"#(0x[0-9a-f]+|\d+)", args)
            if imm:
                f["prologue"] += int(imm.group(1), 0)
        elif op.startswith("b") or op.startswith("cb"):
            f["open"] = False
    if op in ("bl", "blx") and "<" in args:
        t = target.search(args)
        # Thumb-1 code also uses `bl` as a long jump inside a function.
        if t and not (t.group(2) == cur and t.group(3)):
            f["calls"].add(int(t.group(1), 16))
    elif op in ("blx",) or (op == "bx" and "lr" not in args):
        f["indirect"] = True
    elif op.startswith("b") and "<" in args:
        # A tail call jumps to the start of another function (a branch to
        # an offset inside one is padding decoded as code, or a label).
        t = target.search(args)
        if t and t.group(2) != cur and not t.group(3):
            f["calls"].add(int(t.group(1), 16))

memo = {}
recursive = set()


def worst(fn, stack=()):
    """(bytes, estimated, unknown, path)"""
    if fn in memo:
        return memo[fn]
    if fn in stack:
        recursive.add(fn)
        return (0, False, True, [])
    f = funcs.get(fn)
    own = sizes.get(fn)
    est = own is None
    if own is None:
        own = f["prologue"] if f else 0
    best = (0, False, False, [])
    unknown = f is None or f["indirect"]
    for a in sorted(f["calls"]) if f else []:
        c = at.get(a)
        if c is None:
            unknown = True
            continue
        r = worst(c, stack + (fn,))
        unknown = unknown or r[2]
        est = est or r[1]
        if r[0] > best[0]:
            best = r
    res = (own + best[0], est or best[1], unknown, [fn] + best[3])
    memo[fn] = res
    return res


WRAPPERS = [
    ("kernel", "point_to_point"),
    ("disk", "point_to_disk"),
    ("disk_visible", "point_to_disk_visible"),
    ("disk_exact", "point_to_disk_exact"),
    ("polygon", "point_to_polygon"),
    ("polygon_disks", "point_to_polygon_disks"),
    ("clip", "clip_polygon"),
    ("behind", "is_wholly_behind"),
    ("culled", "pair_is_culled"),
    ("visibility", "with_visibility"),
    ("solid_angle", "projected_solid_angle"),
    ("polygon_pair", "polygon_to_polygon"),
]
for w, public in WRAPPERS:
    key = "5cases4call%d%s" % (len(w), w)
    found = [n for n in order if n.endswith(key)]
    if not found:
        print("STATIC %-24s ?  (wrapper not found)" % public)
        continue
    recursive.clear()
    memo.clear()
    b, est, unknown, path = worst(found[0])
    mark = "?" if unknown else ("~" if est else "")
    note = ""
    if recursive:
        note = "; open: recursion in %s, counted once" % ", ".join(pretty(sorted(recursive)))
    elif unknown:
        note = "; open: an indirect or unresolved call"
    print("STATIC %-24s %5d%s  (deepest: %s%s)" % (public, b, mark, " > ".join(pretty(path)), note))
