"""Where example-robot-data put its URDFs, and the oracle's imports for the tests.

The package (a test extra) installs the robots under
``<prefix>/cmeel.prefix/share/example-robot-data/robots/``; the folder is found from the
package's own file list (importlib.metadata), else on sys.path, so no site-packages layout is
assumed. With PARLOCO_REQUIRE_ORACLE=1 (set by .ci/run) a missing oracle fails the test
instead of skipping it, so that CI can never pass without Pinocchio having checked anything.
"""
from __future__ import annotations

import functools
import importlib
import importlib.metadata
import os
import sys
from pathlib import Path

import pytest

ROBOTS_SUBDIR = Path("share") / "example-robot-data" / "robots"

# The quadrupeds of issue 12 and their URDFs inside the robots folder.
URDFS = {
    "a1": "a1_description/urdf/a1.urdf",
    "go1": "go1_description/urdf/go1.urdf",
    "go2": "go2_description/urdf/go2.urdf",
    "b1": "b1_description/urdf/b1.urdf",
    "laikago": "laikago_description/urdf/laikago.urdf",
    "solo12": "solo_description/robots/solo12.urdf",
    "anymal_b": "anymal_b_simple_description/robots/anymal.urdf",
    "anymal_c": "anymal_c_simple_description/urdf/anymal.urdf",
    "hyq": "hyq_description/robots/hyq_no_sensors.urdf",
}


def oracle_required() -> bool:
    return os.environ.get("PARLOCO_REQUIRE_ORACLE", "") == "1"


def missing(reason: str):
    """Skip, or fail when PARLOCO_REQUIRE_ORACLE=1."""
    if oracle_required():
        pytest.fail(f"{reason} (PARLOCO_REQUIRE_ORACLE=1: the oracle may not be skipped; "
                    "install the test extra: pip install -e '.[test]')", pytrace=False)
    pytest.skip(reason)


def import_oracle(module: str):
    """``module`` (e.g. "pinocchio"), skipping or failing as :func:`missing` when absent."""
    try:
        return importlib.import_module(module)
    except ImportError as exc:
        missing(f"{module} is not installed ({exc})")


@functools.lru_cache(maxsize=None)
def robots_folder() -> Path:
    """example-robot-data's robots folder, or skip/fail as :func:`missing`."""
    try:
        files = importlib.metadata.distribution("example-robot-data").files or []
    except importlib.metadata.PackageNotFoundError:
        files = []
    marker = ROBOTS_SUBDIR.as_posix() + "/"
    for entry in files:
        if marker in Path(str(entry)).as_posix():
            located = Path(str(entry.locate())).resolve().as_posix()
            folder = Path(located[:located.rindex(marker) + len(marker)])
            if folder.is_dir():
                return folder
    for entry in sys.path:
        folder = Path(entry) / "cmeel.prefix" / ROBOTS_SUBDIR
        if folder.is_dir():
            return folder
    missing("example-robot-data is not installed (its robots folder was not found)")
    raise AssertionError("unreachable")


def urdf_path(robot: str) -> Path:
    path = robots_folder() / URDFS[robot]
    if not path.is_file():
        missing(f"example-robot-data has no {URDFS[robot]} (a different package version?)")
    return path
