"""`python -m derive [--out DIR] [--docs-out DIR]`: run every derivation and write generated/
and the C API reference docs/c_api.md (rendered from the generated headers).

Byte-stable: canonical CSE order, sorted iteration, no dates or versions in the output, and
a fixed PYTHONHASHSEED (the process re-executes itself with PYTHONHASHSEED=0 if needed, so
SymPy's internal set iteration cannot change the emitted text).
"""
from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
GENERATED = ROOT / "generated"
# Runtime C that no derivation produces (the root finder), copied verbatim into every folder.
RUNTIME = ROOT / "runtime"
RUNTIME_FILES = ("parloco_roots.h", "parloco_roots.c")
DOCS = ROOT / "docs"


def _ensure_fixed_hash_seed() -> None:
    if os.environ.get("PYTHONHASHSEED") != "0":
        env = dict(os.environ, PYTHONHASHSEED="0")
        os.execve(sys.executable, [sys.executable, "-m", "derive", *sys.argv[1:]], env)


def robot_modules():
    """Every robot module, in a fixed order."""
    from derive.legs import general_3r
    from derive.legs import module as leg
    from derive.legs import stance_jacobian
    from derive.robots import impass, impass_topology, strider, strider_fk, strider_jacobian
    from derive.stance import elimination
    from derive.stance import fit as stance_fit
    from derive.stance import fk as stance_fk
    from derive.stance import tracker

    return [elimination.module(), strider.module(), strider_fk.module(), strider_jacobian.module(),
            impass_topology.module(), impass.module(), leg.module(), general_3r.module(),
            stance_fk.module(), stance_jacobian.module(), stance_fit.module(), tracker.module()]


def lower_module(module, log):
    from derive.codegen.cse import lower

    lowered = []
    for spec in module.functions:
        start = time.perf_counter()
        fn = lower(spec)
        log(f"  {spec.name:48s} {fn.total_ops:7d} ops  {time.perf_counter() - start:6.2f} s")
        lowered.append(fn)
    return {
        "module": module,
        "public_functions": [f for f in lowered if not f.spec.static],
        "static_functions": [f for f in lowered if f.spec.static],
    }


def sp_float(value: float):
    import sympy

    return sympy.Float(value, 17)


def render_common(env) -> dict[str, str]:
    """The shared runtime every folder carries: parloco_common.{h,c} (rendered) and the plain C
    files of runtime/ (parloco_roots.{h,c}, copied)."""
    from derive.codegen.status import STATUSES

    from derive.codegen.cse import lower
    from derive.codegen.numeric import (atan_coefficients, cos_coefficients, estrin_statements, half_pi_split,
                                        sin_coefficients, tan_pi_8)
    from derive.codegen.printer import ccode
    from derive.kinematics.frames import spec_rigidity_residuals

    common = {"statuses": STATUSES, "cdef": False}
    common_source = dict(
        common,
        common_functions=[lower(spec_rigidity_residuals())],
        atan_polynomial=estrin_statements([ccode(sp_float(c)) for c in atan_coefficients()], "s", "poly"),
        tan_pi_8=ccode(sp_float(tan_pi_8())),
        sin_polynomial=estrin_statements([ccode(sp_float(c)) for c in sin_coefficients()], "s", "sin_poly"),
        cos_polynomial=estrin_statements([ccode(sp_float(c)) for c in cos_coefficients()], "s", "cos_poly"),
        half_pi=[ccode(sp_float(c)) for c in half_pi_split()],
    )
    return {
        "parloco_common.h": env.get_template("parloco_common.h.jinja").render(common_source),
        "parloco_common.c": env.get_template("parloco_common.c.jinja").render(common_source),
        **{name: (RUNTIME / name).read_text(encoding="utf-8") for name in RUNTIME_FILES},
    }


def render_all(log=print) -> dict[str, str]:
    """Every generated file's name and text."""
    from derive.codegen.render import environment
    from derive.codegen.status import STATUSES

    env = environment()
    common = {"statuses": STATUSES, "cdef": False}
    files: dict[str, str] = render_common(env)
    entries = []
    for module in robot_modules():
        log(f"derive {module.name}:")
        entry = lower_module(module, log)
        entries.append(entry)
        context = dict(common, **entry)
        files[f"parloco_{module.name}.h"] = env.get_template("module.h.jinja").render(context)
        files[f"parloco_{module.name}.c"] = env.get_template("module.c.jinja").render(context)
    files["parloco_cdef.h"] = env.get_template("parloco_cdef.h.jinja").render(
        dict(common, modules=entries)
    )
    sources = sorted(name for name in files if name.endswith(".c"))
    headers = sorted(name for name in files if name.endswith(".h") and name != "parloco_cdef.h")
    build = {"sources": sources, "headers": headers}
    files["Makefile"] = env.get_template("generated.Makefile.jinja").render(build)
    files["CMakeLists.txt"] = env.get_template("generated.CMakeLists.txt.jinja").render(build)
    files["README.md"] = env.get_template("generated.README.md.jinja").render(build)
    return files


def render_docs(files: dict[str, str]) -> dict[str, str]:
    """The documentation rendered from the generated files: docs/c_api.md."""
    from derive.codegen.c_api_doc import c_api_markdown

    return {"c_api.md": c_api_markdown(files)}


def write_docs(docs: dict[str, str], out: Path) -> None:
    """Write (only) the rendered docs into out, leaving its other files alone."""
    out.mkdir(parents=True, exist_ok=True)
    for name in sorted(docs):
        path = out / name
        data = docs[name].encode("utf-8")
        if not path.exists() or path.read_bytes() != data:
            path.write_bytes(data)


def write(files: dict[str, str], out: Path) -> None:
    out.mkdir(parents=True, exist_ok=True)
    for stale in sorted(out.iterdir()):
        if stale.is_file() and stale.name not in files:
            stale.unlink()
    for name in sorted(files):
        path = out / name
        data = files[name].encode("utf-8")
        if not path.exists() or path.read_bytes() != data:
            path.write_bytes(data)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m derive", description=__doc__)
    parser.add_argument("--out", type=Path, default=GENERATED, help="output folder (default generated/)")
    parser.add_argument("--docs-out", type=Path, default=None,
                        help="folder for c_api.md (default docs/ when --out is not given; "
                             "with --out and no --docs-out the docs are not written)")
    parser.add_argument("--quiet", action="store_true")
    args = parser.parse_args(argv)
    _ensure_fixed_hash_seed()
    sys.path.insert(0, str(ROOT))
    start = time.perf_counter()
    log = (lambda *_: None) if args.quiet else print
    files = render_all(log)
    write(files, args.out)
    docs_out = args.docs_out
    if docs_out is None and args.out == GENERATED:
        docs_out = DOCS
    if docs_out is not None:
        write_docs(render_docs(files), docs_out)
        log(f"wrote c_api.md to {docs_out}")
    log(f"wrote {len(files)} files to {args.out} in {time.perf_counter() - start:.1f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
