"""docs/ cannot drift from the code, and the examples run."""
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
# The runnable walk-throughs (examples/make_pictures.py, which writes docs/img/ and needs the
# plot extra, is exercised by the plotting tests instead).
EXAMPLES = [ROOT / "examples" / name for name in
            ("thesis_walkthrough.py", "sensing_fault.py", "impass_turning.py")]


def test_api_md_is_build_api_output():
    result = subprocess.run([sys.executable, str(ROOT / "docs" / "build_api.py"), "--check"],
                            capture_output=True, text=True, cwd=ROOT)
    assert result.returncode == 0, result.stderr + " (run .venv/bin/python docs/build_api.py)"


def test_c_api_md_is_the_rendering_of_the_committed_headers():
    # generated/*.h is what derive writes (test_packaging); c_api.md is rendered from them.
    sys.path.insert(0, str(ROOT))
    from derive.codegen.c_api_doc import HEADER_ORDER, c_api_markdown

    headers = {name: (ROOT / "generated" / name).read_text() for name in HEADER_ORDER}
    committed = (ROOT / "docs" / "c_api.md").read_text()
    assert committed == c_api_markdown(headers), "docs/c_api.md is stale: run make derive"


def test_c_api_md_documents_every_public_c_function():
    text = (ROOT / "docs" / "c_api.md").read_text()
    for name in sorted((ROOT / "generated").glob("*.h")):
        if name.name == "parloco_cdef.h":
            continue
        import re

        for fn in re.findall(r"^(?:static inline )?(?:const )?\w+ \**(parloco_\w+)\(",
                             name.read_text(), flags=re.M):
            assert f"#### `{fn}`" in text, f"{fn} ({name.name}) missing from docs/c_api.md"


def test_c_api_md_gives_every_macro_one_row_with_its_meaning():
    # a macro chosen by #if/#else is one row with each branch's value, documented by the comment
    # above its #if (a row per branch with an empty meaning was what the parser gave before)
    sys.path.insert(0, str(ROOT))
    from derive.codegen.c_api_doc import HEADER_ORDER, parse_header

    for name in HEADER_ORDER:
        macros = parse_header(name, (ROOT / "generated" / name).read_text()).macros
        names = [macro.name for macro in macros]
        assert len(names) == len(set(names)), f"{name}: a macro listed twice"
        undocumented = [macro.name for macro in macros if not macro.doc]
        assert not undocumented, f"{name}: macros without a comment: {undocumented}"
    common = parse_header("parloco_common.h", (ROOT / "generated" / "parloco_common.h").read_text())
    by_name = {macro.name: macro for macro in common.macros}
    assert by_name["PARLOCO_VECTOR4"].values == ["1", "0"]
    assert by_name["PARLOCO_NOINLINE"].values == ["__attribute__((noinline))", ""]
    assert "4-double vectors" in by_name["PARLOCO_VECTOR4"].doc


def test_every_example_exists():
    assert all(p.is_file() for p in EXAMPLES)


@pytest.mark.parametrize("script", EXAMPLES, ids=[p.name for p in EXAMPLES])
def test_example_runs(script):
    result = subprocess.run([sys.executable, str(script)], capture_output=True, text=True,
                            cwd=ROOT, timeout=60)
    assert result.returncode == 0, result.stdout[-2000:] + result.stderr[-2000:]
    assert "MISMATCH" not in result.stdout and "FAILED" not in result.stdout


def test_errata_page_cites_tests_that_exist():
    import re

    text = (ROOT / "docs" / "errata.md").read_text()
    cited = re.findall(r"`(tests/[\w/]+\.py)::(\w+)`", text)
    assert len(cited) >= 15
    last = None
    for path, name in cited:
        assert f"def {name}(" in (ROOT / path).read_text(), f"{path}::{name} does not exist"
        last = path
    for name in re.findall(r"`::(\w+)`", text):  # continuation of the previous file
        assert f"def {name}(" in (ROOT / last).read_text() or any(
            f"def {name}(" in (ROOT / p).read_text() for p, _ in cited), name
