"""The runtime never needs the derivation tools, and generated/ is what derive writes."""
import filecmp
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

BLOCKER = """
import sys
class Block:
    def find_spec(self, name, path=None, target=None):
        if name.split('.')[0] in ('sympy', 'jinja2', 'mpmath', 'derive'):
            raise ImportError('blocked: ' + name)
sys.meta_path.insert(0, Block())
import numpy as np
import parloco_gen
from parloco_gen import strider
pose = strider.body_pose(0.1, 0.2, 0.0, [0, 0, 1.6])
feet = [[0.716, 0, 0], [-0.358, 0.62, 0], [-0.358, -0.62, 0]]
assert np.all(np.isfinite(strider.inverse_displacement(pose, feet)))
bad = [m for m in sys.modules if m.split('.')[0] in ('sympy', 'jinja2')]
assert not bad, bad
print('ok')
"""


def test_runtime_imports_with_sympy_and_jinja2_blocked():
    result = subprocess.run([sys.executable, "-c", BLOCKER], capture_output=True, text=True,
                            cwd=ROOT / "tests")
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "ok"


# `make derive` runs from a bare checkout with the derive extras alone (make check-generated-clean):
# the installed runtime package and its compiled core must not be needed.
DERIVE_WITHOUT_RUNTIME = """
import runpy, sys
class Block:
    def find_spec(self, name, path=None, target=None):
        if name.split('.')[0] in ('parloco_gen', 'cffi', 'yourdfpy'):
            raise ImportError('blocked: ' + name)
sys.meta_path.insert(0, Block())
sys.argv = ['derive'] + sys.argv[1:]
runpy.run_module('derive', run_name='__main__')
"""


def test_derive_reproduces_generated_byte_for_byte_without_the_runtime_package(tmp_path):
    # derive re-executes itself unless the hash seed is its own (0), which would drop the blocker
    env = dict(os.environ, PYTHONHASHSEED="0")
    subprocess.run([sys.executable, "-c", DERIVE_WITHOUT_RUNTIME, "--quiet", "--out", str(tmp_path)],
                   cwd=ROOT, env=env, check=True)
    committed = sorted(p.name for p in (ROOT / "generated").iterdir() if p.is_file()
                       and not p.name.endswith((".o", ".a")))
    assert sorted(p.name for p in tmp_path.iterdir()) == committed
    match, mismatch, errors = filecmp.cmpfiles(ROOT / "generated", tmp_path, committed, shallow=False)
    assert not mismatch and not errors, f"generated/ differs from derive's output: {mismatch + errors}"


def test_generated_c_has_no_allocation_io_or_mutable_statics():
    for path in sorted((ROOT / "generated").glob("*.[ch]")):
        text = path.read_text()
        for forbidden in ("malloc(", "calloc(", "realloc(", "free(", "printf(", "fopen(", "exit("):
            assert forbidden not in text, f"{path.name} calls {forbidden}"
        for line in text.splitlines():
            stripped = line.strip()
            if stripped.startswith("static ") and "(" not in stripped:
                assert stripped.startswith("static const"), f"{path.name}: mutable static: {line}"


def test_shipped_robots_are_package_data_found_installed_and_in_the_source_tree(tmp_path):
    """robots/ ships as parloco_gen/robots/ (pyproject's package-dir and package-data, the
    sdist's MANIFEST.in); shipped_path finds a file there first (an installed package), else
    in the source tree's robots/ (this checkout, an editable install)."""
    import importlib.util
    import tomllib

    from parloco_gen import example_robots

    config = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    assert config["package-dir"]["parloco_gen.robots"] == "robots"
    assert "parloco_gen.robots" in config["packages"]
    patterns = config["package-data"]["parloco_gen.robots"]
    manifest = (ROOT / "MANIFEST.in").read_text()
    for name in example_robots.SHIPPED:
        assert example_robots.shipped_path(name) == ROOT / "robots" / name
        assert any(Path(name).match(p) for p in patterns) and f"robots/*{Path(name).suffix}" in manifest
    # an installed layout: parloco_gen/example_robots.py beside parloco_gen/robots/
    package = tmp_path / "parloco_gen"
    (package / "robots").mkdir(parents=True)
    (package / "robots" / "hexapod.urdf").write_text("<robot/>")
    (package / "example_robots.py").write_bytes((ROOT / "src" / "parloco_gen" / "example_robots.py").read_bytes())
    spec = importlib.util.spec_from_file_location("installed_example_robots", package / "example_robots.py")
    installed = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(installed)
    assert installed.shipped_path("hexapod.urdf") == package / "robots" / "hexapod.urdf"
    with pytest.raises(FileNotFoundError, match="strider.toml"):
        installed.shipped_path("strider.toml")
    with pytest.raises(ValueError, match="ships"):
        example_robots.shipped_path("anymal.urdf")
