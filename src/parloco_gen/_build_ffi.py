"""cffi out-of-line API build of the generated C core (used by setup.py's cffi_modules).

The declarations come from generated/parloco_cdef.h, written by `make derive` from the same
templates as the headers, so the Python binding cannot drift from the C.
"""
from pathlib import Path

from cffi import FFI

ROOT = Path(__file__).resolve().parents[2]
GENERATED = ROOT / "generated"

ffibuilder = FFI()
ffibuilder.cdef((GENERATED / "parloco_cdef.h").read_text(encoding="utf-8"))
_headers = sorted(p.name for p in GENERATED.glob("parloco_*.h") if p.name != "parloco_cdef.h")
ffibuilder.set_source(
    "parloco_gen._core",
    "".join(f'#include "{name}"\n' for name in _headers),
    # Paths relative to the project root, as setuptools requires.
    sources=[f"generated/{p.name}" for p in sorted(GENERATED.glob("*.c"))],
    include_dirs=["generated"],
    extra_compile_args=["-std=c99", "-O2"],
    libraries=["m"],
)

if __name__ == "__main__":
    ffibuilder.compile(verbose=True)
