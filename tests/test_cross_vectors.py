"""The embedded-target test vectors (issue 8): written by the test suite, checked on x86-64.

tests/cross/vectors.py computes the inputs and the outputs of every public C entry point with
the compiled core (which the other tests check against SymPy) and writes them as exact hex
literals into build/cross/parloco_vectors.h; tests/cross/test_vectors.c recomputes them. Here
the program runs natively (the header and the program agree, bit for bit on the same machine);
`make cross` runs it on 32-bit ARM and aarch64 under qemu-user.
"""
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "cross"))

import vectors  # noqa: E402


@pytest.mark.skipif(shutil.which("cc") is None, reason="no C compiler")
def test_vectors_header_is_written_and_reproduced_natively(tmp_path):
    header = vectors.write_header(ROOT / "build" / "cross" / "parloco_vectors.h")
    program = tmp_path / "test_vectors"
    subprocess.run(["cc", "-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-O2",
                    f"-I{ROOT / 'generated'}", f"-I{header.parent}",
                    str(ROOT / "tests" / "cross" / "test_vectors.c"),
                    *map(str, sorted((ROOT / "generated").glob("*.c"))), "-lm", "-o", str(program)],
                   check=True)
    result = subprocess.run([str(program)], capture_output=True, text=True)
    assert result.returncode == 0, result.stdout
    assert "worst deviation 0.00e+00" in result.stdout, result.stdout
    compared = int(result.stdout.split("test_vectors: ")[1].split()[0])
    assert compared > 5000
