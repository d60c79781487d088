"""cffi out-of-line API build of the generated C core (used by setup.py's cffi_modules).

The declarations come from generated/parloco_cdef.h, written by `make derive` from the same
templates as the headers, so the Python binding cannot drift from the C. The Python layer's
single-call entry points (_python_calls.c: the same kernels with their outputs packed into two
buffers, so a call converts fewer cffi arguments) are declared by _python_calls.h, which is
both the cdef and the header the extension includes.
"""
import platform
import sys
from pathlib import Path

from cffi import FFI

ROOT = Path(__file__).resolve().parents[2]
GENERATED = ROOT / "generated"
PYTHON_CALLS = Path(__file__).resolve().parent / "_python_calls.h"  # and _python_calls.c beside it

# -O3 vectorises the lane-major batch kernels (PARLOCO_LANES poses per loop); no errno and
# no FP-exception semantics let it turn their selects into SIMD blends. Neither changes a
# result: no code here reads errno or the FP exception flags (tests compare the batch and
# single-call paths bit for bit). Measured with make bench: 135 -> 83 ns per batched IK.
# (bench/bench_python_overhead.py builds its C timing loop with the same flags.)
# -Wno-psabi: GCC notes once per file that "the ABI for passing parameters with 32-byte
# alignment has changed in GCC 4.6" when a target clone uses 4-double vectors; they pass only
# between inlined functions (parloco_common.h, PARLOCO_VECTOR4), so the note is noise in a
# user's build log. The flag turns off GCC's whole psabi group (notes of calling-convention
# changes); no code here passes a vector or a struct by value across a library boundary.
EXTRA_COMPILE_ARGS = ["-std=c99", "-O3", "-fno-math-errno", "-fno-trapping-math", "-Wno-psabi"]
# GCC's target_clones builds the batch loops for AVX2 too, chosen at load time, so the
# extension stays portable across x86-64 machines (parloco_common.h).
DEFINE_MACROS = [("PARLOCO_TARGET_CLONES", "1")] if (
    sys.platform.startswith("linux") and platform.machine() in ("x86_64", "AMD64")
    and platform.libc_ver()[0] == "glibc") else []

ffibuilder = FFI()
ffibuilder.cdef((GENERATED / "parloco_cdef.h").read_text(encoding="utf-8"))
ffibuilder.cdef(PYTHON_CALLS.read_text(encoding="utf-8"))
_headers = sorted(p.name for p in GENERATED.glob("parloco_*.h") if p.name != "parloco_cdef.h")
ffibuilder.set_source(
    "parloco_gen._core",
    "".join(f'#include "{name}"\n' for name in [*_headers, PYTHON_CALLS.name]),
    # Paths relative to the project root, as setuptools requires.
    sources=[f"generated/{p.name}" for p in sorted(GENERATED.glob("*.c"))] + ["src/parloco_gen/_python_calls.c"],
    include_dirs=["generated", "src/parloco_gen"],
    extra_compile_args=EXTRA_COMPILE_ARGS,
    define_macros=DEFINE_MACROS,
    libraries=["m"],
)

if __name__ == "__main__":
    ffibuilder.compile(verbose=True)
