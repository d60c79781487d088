"""Code size, worst stack use per entry point and forbidden calls of a build of generated/.

    python tests/cross/report.py OBJ_DIR SIZE_TOOL NM_TOOL [--json OUT] [--host]

OBJ_DIR holds the objects of generated/*.c compiled with -fstack-usage -fcallgraph-info=su
(GCC >= 10): each .ci file is the translation unit's call graph with every function's own
frame size. The worst stack of an entry point is its frame plus the worst of its callees'
(no recursion is allowed: a cycle is an error); calls into the C library (libm) are listed,
their frames are not in these files. Exit status 1 when a goal is missed: a dynamic or
unbounded frame, recursion, a call to an allocator or to I/O, stack > 8 KB per call,
.text > 240 KB. The .text goal is the embedded targets' (32- and 64-bit ARM): with --host (the
x86-64 build, whose instructions are longer and whose loops the compiler vectorises) .text is
reported, not held to it; every other goal holds there too.
"""
from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

STACK_GOAL = 8 * 1024
# 200 KB until generated/ gained the fault-tolerant tracker (parloco_tracker.c, 21 KB on
# AArch64, 210 KB in all); a static link pulls in only the objects a program calls (the Go1
# folder, legs + stance + tracker, is 130 KB on AArch64).
TEXT_GOAL = 240 * 1024
FORBIDDEN = {"malloc", "calloc", "realloc", "free", "alloca", "printf", "fprintf", "puts", "fopen",
             "fwrite", "exit", "abort", "__assert_fail", "__stack_chk_fail"}
NODE = re.compile(r'node: \{ title: "([^"]+)" label: "([^"]*)"')
EDGE = re.compile(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"')
FRAME = re.compile(r"\\n(\d+) bytes \((static|dynamic|dynamic,bounded)\)")


def call_graph(obj_dir: Path):
    frames, kinds, edges = {}, {}, {}
    for path in sorted(obj_dir.glob("*.ci")):
        for title, label in NODE.findall(path.read_text()):
            match = FRAME.search(label)
            if match:
                frames[title] = int(match.group(1))
                kinds[title] = match.group(2)
            edges.setdefault(title, set())
        for source, target in EDGE.findall(path.read_text()):
            edges.setdefault(source, set()).add(target)
    return frames, kinds, edges


def worst_stack(name, frames, edges, stack=()):
    """(bytes, path, external callees) of the deepest call chain from ``name``."""
    if name in stack:
        raise ValueError(f"recursion: {' -> '.join(stack + (name,))}")
    if name not in frames:  # outside generated/ (libm, libc)
        return 0, [], {name.split(":")[-1]}
    best, best_path, external = 0, [], set()
    for callee in sorted(edges.get(name, ())):
        size, path, ext = worst_stack(callee, frames, edges, stack + (name,))
        external |= ext
        if size > best:
            best, best_path = size, path
    return frames[name] + best, [name.split(":")[-1]] + best_path, external


def sections(size_tool: str, objects):
    text = rodata = 0
    output = subprocess.run([size_tool, "-A", *map(str, objects)], check=True, capture_output=True,
                            text=True).stdout
    for line in output.splitlines():
        parts = line.split()
        if len(parts) >= 2 and parts[1].isdigit():
            if parts[0] == ".text" or parts[0].startswith(".text."):
                text += int(parts[1])
            elif parts[0].startswith(".rodata"):
                rodata += int(parts[1])
    return text, rodata


def undefined(nm_tool: str, objects):
    output = subprocess.run([nm_tool, "-u", *map(str, objects)], check=True, capture_output=True,
                            text=True).stdout
    return sorted({line.split()[-1] for line in output.splitlines() if line.strip().startswith("U ")})


def main(argv):
    obj_dir, size_tool, nm_tool = Path(argv[0]), argv[1], argv[2]
    out = Path(argv[argv.index("--json") + 1]) if "--json" in argv else None
    objects = sorted(obj_dir.glob("*.o"))
    frames, kinds, edges = call_graph(obj_dir)
    entry_points = sorted(t for t in frames if ":" not in t and t.startswith("parloco_"))
    problems = []
    rows = {}
    for name in entry_points:
        try:
            size, path, external = worst_stack(name, frames, edges)
        except ValueError as exc:
            problems.append(str(exc))
            continue
        rows[name] = {"stack": size, "path": path, "libc": sorted(external)}
    # "dynamic,bounded" is stack realignment (x86-64): bounded, and included in the size
    dynamic = sorted(t for t, k in kinds.items() if k == "dynamic")
    if dynamic:
        problems.append(f"unbounded dynamic stack frames (VLA/alloca): {dynamic}")
    text, rodata = sections(size_tool, objects)
    calls = undefined(nm_tool, objects)
    forbidden = sorted(set(calls) & FORBIDDEN)
    if forbidden:
        problems.append(f"calls {forbidden}")
    worst_name = max(rows, key=lambda n: rows[n]["stack"])
    if rows[worst_name]["stack"] > STACK_GOAL:
        problems.append(f"{worst_name} needs {rows[worst_name]['stack']} bytes of stack (> {STACK_GOAL})")
    if text > TEXT_GOAL and "--host" not in argv:
        problems.append(f".text is {text} bytes (> {TEXT_GOAL})")
    print(f"  .text {text} B ({text / 1024:.1f} KB), .rodata {rodata} B; external calls: "
          f"{', '.join(c for c in calls if not c.startswith('parloco_'))}")
    print("  worst stack per entry point [bytes] (own frames; libm frames not included):")
    for name in sorted(rows, key=lambda n: -rows[n]["stack"]):
        print(f"    {rows[name]['stack']:6d}  {name}")
    print(f"  deepest chain: {' -> '.join(rows[worst_name]['path'])}")
    for problem in problems:
        print(f"  GOAL MISSED: {problem}")
    if out is not None:
        out.write_text(json.dumps({"text": text, "rodata": rodata, "external_calls": calls,
                                   "stack": {n: r["stack"] for n, r in rows.items()},
                                   "deepest": rows[worst_name]["path"], "problems": problems},
                                  indent=2, sort_keys=True) + "\n")
    return 1 if problems else 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
