"""The `parloco` command line against the Python API: same numbers, JSON, errors, help."""
import json
import subprocess
import sys

import numpy as np
import pytest

from parloco_gen import cli, strider
from parloco_gen._cli_strider import EXAMPLES
from parloco_gen.thesis_examples import TABLE_3_1, TABLE_3_2


def run(capsys, *argv):
    code = cli.main(list(argv))
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def test_demo_reproduces_every_example(capsys):
    code, out, _ = run(capsys, "demo")
    assert code == 0, out
    assert "Table 3.3" in out and "Table 3.4" in out


def test_ik_json_matches_the_api(capsys):
    pose = [10, 5, 0, *TABLE_3_1["position"]]
    feet = np.ravel(TABLE_3_2).tolist()
    code, out, _ = run(capsys, "strider", "ik", "--degrees", "--json", "--pose", *map(str, pose),
                       "--feet", *map(str, feet))
    assert code == 0
    payload = json.loads(out)
    expected = strider.inverse_displacement(
        strider.body_pose(TABLE_3_1["roll"], TABLE_3_1["pitch"], TABLE_3_1["yaw"], TABLE_3_1["position"]),
        TABLE_3_2)
    np.testing.assert_allclose(np.radians(payload["joints"]), expected, atol=1e-12)


def test_input_file_and_flags(tmp_path, capsys):
    case = tmp_path / "case.json"
    case.write_text(json.dumps({"degrees": True, "pose": [10, 5, 0, 0, 0, 1.6], "feet": TABLE_3_2,
                                "knee": "up"}))
    code, out, _ = run(capsys, "strider", "ik", "--input", str(case), "--json")
    up = json.loads(out)["joints"]
    code2, out2, _ = run(capsys, "strider", "ik", "--input", str(case), "--json", "--knee", "down")
    assert code == code2 == 0
    assert up[0][2] > 0 > json.loads(out2)["joints"][0][2], "flags override the file"


def test_fk_json_round_trip(capsys):
    joints = strider.inverse_displacement(
        strider.body_pose(TABLE_3_1["roll"], TABLE_3_1["pitch"], TABLE_3_1["yaw"], TABLE_3_1["position"]),
        TABLE_3_2)
    feet = np.asarray(TABLE_3_2)
    sides = [float(np.linalg.norm(feet[i] - feet[(i + 1) % 3])) for i in range(3)]
    code, out, _ = run(capsys, "strider", "fk", "--json", "--joints", *map(repr, joints.ravel().tolist()),
                       "--unsensed", "21", "32", "43", "--base-sides", *map(repr, sides))
    assert code == 0
    payload = json.loads(out)
    mask = np.ones((3, 3), bool)
    mask[[0, 1, 2], [0, 1, 2]] = False
    api = strider.forward_displacement(joints, mask, base_sides=sides)
    assert payload["total"] == api.total == 16 and len(payload["solutions"]) == len(api.solutions) == 6
    for mine, theirs in zip(payload["solutions"], api.solutions):
        np.testing.assert_allclose(mine["joints"], theirs.joints, atol=1e-15)
        assert mine["stable"] == theirs.stable


@pytest.mark.parametrize("command", sorted(EXAMPLES))
def test_every_example_in_the_help_runs(command, capsys):
    argv = EXAMPLES[command].split()[1:]
    code, out, err = run(capsys, *argv)
    assert code == 0, err
    assert out.strip()


@pytest.mark.parametrize("argv,field", [
    (["strider", "ik", "--pose", "0", "0", "0", "0", "0", "1.6"], "feet"),
    (["strider", "fk", "--joints", *["0.5"] * 9, "--unsensed", "21", "32", "43"], "base_sides"),
    (["strider", "fk", "--joints", *["0.5"] * 9, "--unsensed", "51"], "unsensed"),
    (["strider", "ik", "--pose", *["0"] * 6, "--feet", *["0"] * 9, "--geometry", "L9=1"], "geometry"),
    (["strider", "singularity", "--joints", *["0.5"] * 9], "active"),
    (["strider", "ik", "--input", "/nonexistent.json"], "input"),
])
def test_bad_input_gives_one_line_naming_the_field(argv, field, capsys):
    code, out, err = run(capsys, *argv)
    assert code != 0
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1 and field in lines[0], err


def test_unreachable_foot_exits_nonzero(capsys):
    code, _, err = run(capsys, "strider", "ik", "--pose", *["0"] * 5, "1.6", "--feet", "5", "0", "0",
                       "-0.358", "0.62", "0", "-0.358", "-0.62", "0")
    assert code == 1 and "leg 1" in err


def test_help_has_an_example_for_every_command():
    for command in EXAMPLES:
        result = subprocess.run([sys.executable, "-m", "parloco_gen.cli", "strider", command, "--help"],
                                capture_output=True, text=True)
        assert result.returncode == 0 and "example:" in result.stdout


# ---- IMPASS and derive ----

from parloco_gen import impass  # noqa: E402
from parloco_gen._cli_impass import EXAMPLES as IMPASS_EXAMPLES  # noqa: E402
import shlex  # noqa: E402


@pytest.mark.parametrize("command", sorted(IMPASS_EXAMPLES))
def test_every_impass_example_runs(command, capsys):
    code, out, err = run(capsys, *shlex.split(IMPASS_EXAMPLES[command])[1:])
    assert code == 0, err
    assert out.strip()


def test_impass_fk_and_ik_json_match_the_api(capsys):
    code, out, _ = run(capsys, "impass", "fk", "--json", "--degrees", "--joints", "30", "5", "8")
    assert code == 0
    api = impass.forward_kinematics(np.radians(30), 5.0, 8.0)
    np.testing.assert_allclose(json.loads(out)["pose"], api.pose, atol=1e-12)
    targets = {"h24": float(api.pose[1, 3]), "h34": float(api.pose[2, 3])}
    code, out, _ = run(capsys, "impass", "ik", "--json", "--target", f"h24={targets['h24']!r}",
                       "--target", f"h34={targets['h34']!r}", "--spoke-difference", "-3")
    assert code == 0
    found = [s for s in json.loads(out)["solutions"] if s["feasible"]]
    assert any(abs(s["theta"] - np.radians(30)) < 1e-9 and abs(s["d1"] - 5) < 1e-9 for s in found)


def test_impass_mobility_json(capsys):
    code, out, _ = run(capsys, "impass", "mobility", "--json", "--case", "1-1: parallel & equal")
    payload = json.loads(out)
    assert code == 0 and payload["mobility"] == 3 and payload["continuous"] == 2


@pytest.mark.parametrize("argv,field", [
    (["impass", "ik", "--target", "h99=1", "--target", "h34=2"], "target"),
    (["impass", "ik", "--target", "h24=1"], "target"),
    (["impass", "mobility"], "case"),
    (["impass", "fk", "--joints", "0", "5", "5", "--geometry", "wheels=3"], "geometry"),
    (["impass", "turning"], "heading"),
])
def test_impass_bad_input_one_line(argv, field, capsys):
    code, out, err = run(capsys, *argv)
    lines = [line for line in err.splitlines() if line.strip()]
    assert code != 0 and len(lines) == 1 and field in lines[0], err


def test_derive_command_has_help():
    result = subprocess.run([sys.executable, "-m", "parloco_gen.cli", "derive", "--help"],
                            capture_output=True, text=True)
    assert result.returncode == 0 and "example:" in result.stdout
