"""Where example-robot-data put its URDFs, and the oracle's imports for the tests.

The package (a test extra) installs the robots under
``<prefix>/cmeel.prefix/share/example-robot-data/robots/``; the folder is found from the
package's own file list (importlib.metadata), else on sys.path, so no site-packages layout is
assumed. With PARLOCO_REQUIRE_ORACLE=1 (set by .ci/run) a missing oracle fails the test
instead of skipping it, so that CI can never pass without Pinocchio having checked anything.
"""
from __future__ import annotations

import importlib
import importlib.metadata
import math
import os
from pathlib import Path

import pytest

from parloco_gen import example_robots

URDFS = example_robots.URDFS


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


def robots_folder() -> Path:
    """example-robot-data's robots folder (parloco_gen.example_robots), or skip/fail as
    :func:`missing`."""
    folder = example_robots.robots_folder()
    if folder is None:
        missing("example-robot-data is not installed (its robots folder was not found)")
    return folder


def urdf_path(robot: str) -> Path:
    try:
        return example_robots.urdf_path(robot)
    except FileNotFoundError as exc:
        missing(str(exc))
        raise


def pin_configuration(pin, model, legs, joints):
    """Pinocchio's q for joint angles (n_legs, 3) of ``legs`` (anything with .joint_names),
    placed by joint name, never by position; a continuous joint is (cos, sin) in Pinocchio."""
    q = pin.neutral(model)
    for leg, angles in zip(legs, joints):
        for name, angle in zip(leg.joint_names, angles):
            assert model.existJointName(name), f"Pinocchio has no joint {name!r}"
            joint = model.joints[model.getJointId(name)]
            if joint.nq == 2:
                q[joint.idx_q:joint.idx_q + 2] = math.cos(angle), math.sin(angle)
            else:
                assert joint.nq == 1, f"{name}: not a one-angle joint in Pinocchio"
                q[joint.idx_q] = angle
    return q
