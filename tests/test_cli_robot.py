"""`parloco robot info | fk | ik` and `parloco derive --description` from the command line."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np

from parloco_gen import Robot

ROOT = Path(__file__).resolve().parents[1]
STRIDER = str(ROOT / "robots" / "strider.toml")


def _parloco(*args, check=True):
    return subprocess.run([sys.executable, "-m", "parloco_gen.cli", *args], capture_output=True, text=True,
                          check=check, cwd=ROOT)


def test_info_lists_legs_structure_and_joint_order():
    out = json.loads(_parloco("robot", "info", STRIDER, "--json").stdout)
    assert [leg["name"] for leg in out["legs"]] == ["foot1", "foot2", "foot3"]
    assert out["legs"][0]["joint_names"] == ["theta21", "theta31", "theta41"]
    assert {leg["structure"] for leg in out["legs"]} == {"R⊥R∥R"}
    assert "joint 1 theta21" in _parloco("robot", "info", STRIDER).stdout


def test_fk_then_ik_round_trip_through_the_cli():
    joints = [0.2, 0.6, -1.1]
    fk = json.loads(_parloco("robot", "fk", STRIDER, "--leg", "foot2", "--joints", *map(str, joints),
                             "--json").stdout)
    robot = Robot.from_description(STRIDER)
    every = np.zeros((3, 3))
    every[1] = joints
    assert np.allclose(fk["foot"], robot.feet_from_joints(every)[1], atol=1e-12)
    ik = json.loads(_parloco("robot", "ik", STRIDER, "--leg", "1", "--foot", *map(repr, fk["foot"]),
                             "--json").stdout)
    assert len(ik["branches"]) == 4
    assert min(np.max(np.abs(np.array(b["joints"]) - joints)) for b in ik["branches"]) <= 1e-9


def test_bad_robot_files_and_legs_give_one_line_errors(tmp_path):
    missing = _parloco("robot", "info", str(tmp_path / "nope.urdf"), check=False)
    assert missing.returncode != 0 and "nope.urdf" in missing.stderr and "Traceback" not in missing.stderr
    bad_leg = _parloco("robot", "ik", STRIDER, "--leg", "foot9", "--foot", "1", "0", "0", check=False)
    assert bad_leg.returncode != 0 and "foot9" in bad_leg.stderr and "Traceback" not in bad_leg.stderr


def test_derive_description_writes_a_folder_and_refuses_a_bad_name(tmp_path):
    out = tmp_path / "strider_c"
    done = _parloco("derive", "--description", STRIDER, "--name", "strider3", "--out", str(out))
    assert "wrote" in done.stdout
    assert (out / "parloco_strider3.h").is_file() and (out / "README.md").is_file()
    refused = _parloco("derive", "--description", STRIDER, "--name", "Bad-Name", "--out",
                       str(tmp_path / "x"), check=False)
    assert refused.returncode != 0 and "C identifier" in refused.stderr
    assert not (tmp_path / "x").exists()
