"""Example robots: the descriptions shipped with parloco_gen, and the URDFs of example-robot-data
(Unitree, ANYmal, Solo, HyQ) when that package is installed.

:func:`shipped_path` finds the descriptions of the repository's robots/ folder (the hexapod,
STriDER's TOML and URDF): an installed package carries them as parloco_gen/robots/ (package
data, pyproject.toml), a source tree or editable install reads robots/ itself.

example-robot-data (``pip install example-robot-data``; part of the ``test`` extra, never a
runtime dependency) installs its robots under ``<prefix>/cmeel.prefix/share/example-robot-data/
robots/``; :func:`urdf_path` finds them from the package's own file list, else on sys.path.
"""
from __future__ import annotations

import functools
import importlib.metadata
import sys
from pathlib import Path

ROBOTS_SUBDIR = Path("share") / "example-robot-data" / "robots"

# The quadrupeds and their URDFs inside the robots folder.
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


#: The descriptions shipped with parloco_gen (robots/ in the source tree).
SHIPPED = ("hexapod.urdf", "strider.toml", "strider.urdf")
_PACKAGE = Path(__file__).resolve().parent


def shipped_path(filename: str) -> Path:
    """The path of a shipped description, e.g. ``shipped_path("hexapod.urdf")`` (one of
    :data:`SHIPPED`); FileNotFoundError if the installation lacks it."""
    if filename not in SHIPPED:
        raise ValueError(f"parloco_gen ships {list(SHIPPED)}, not {filename!r}")
    for folder in (_PACKAGE / "robots", _PACKAGE.parents[1] / "robots"):  # installed, source tree
        if (folder / filename).is_file():
            return folder / filename
    raise FileNotFoundError(f"{filename} is missing from this installation of parloco_gen "
                            "(expected in parloco_gen/robots/)")


@functools.lru_cache(maxsize=None)
def robots_folder() -> Path | None:
    """example-robot-data's robots folder, or None when the package is not installed."""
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
    return None


def urdf_path(robot: str) -> Path:
    """The URDF of one of :data:`URDFS` (e.g. "go1"); FileNotFoundError says what to install."""
    if robot not in URDFS:
        raise ValueError(f"unknown robot {robot!r}; example-robot-data robots here: {sorted(URDFS)}")
    folder = robots_folder()
    if folder is None:
        raise FileNotFoundError("example-robot-data is not installed: pip install example-robot-data "
                                "(or the test extra: pip install -e '.[test]')")
    path = folder / URDFS[robot]
    if not path.is_file():
        raise FileNotFoundError(f"example-robot-data has no {URDFS[robot]} (a different package version?)")
    return path
