"""The README's Python example runs and prints what it says."""
import re
from pathlib import Path

README = Path(__file__).resolve().parents[1] / "README.md"


def test_readme_python_example_runs():
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)
    assert blocks, "README has no Python example"
    namespace: dict = {}
    for block in blocks:  # the blocks continue one another, as a reader runs them
        exec(compile(block, str(README), "exec"), namespace)
    assert namespace["result"].total == 16 and len(namespace["result"].solutions) == 6
    assert namespace["faults"].status == "ok"
    assert namespace["report"].rank == 6


def test_readme_robot_example_computes_what_it_prints():
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)
    namespace: dict = {}
    for block in blocks:
        exec(compile(block, str(README), "exec"), namespace)
    import numpy as np
    assert np.allclose(namespace["go1_joints"], namespace["stand"], atol=1e-9)
    assert namespace["go1_jacobian"].shape == (3, 3)


def test_readme_stance_example_computes_what_it_prints():
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)
    namespace: dict = {}
    for block in blocks:
        exec(compile(block, str(README), "exec"), namespace)
    import numpy as np
    odometry, base = namespace["odometry"], namespace["base"]
    assert odometry.case == "2-2-2" and len(odometry.poses) == 6
    assert min(np.max(np.abs(p - base)) for p in odometry.poses) <= 1e-12
    assert np.max(np.abs(namespace["fit"].pose - base)) <= 1e-12
    stuck = namespace["go1"].detect_sensor_faults(namespace["stuck"], (0, 1, 2, 3), namespace["touchdown"])
    assert (stuck.status, stuck.joint_name) == ("sensor", "RL_thigh_joint")


def test_readme_tracker_example_computes_what_it_prints():
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)
    namespace: dict = {}
    for block in blocks:
        exec(compile(block, str(README), "exec"), namespace)
    import numpy as np
    tracker, run = namespace["tracker"], namespace["run"]
    assert namespace["first"].case == "3-3-3-3"
    assert (tracker.fault.status, tracker.fault.joint_name) == ("sensor", "FL_calf_joint")
    assert run.excluded[-1, 0, 2] and run.excluded[-1].sum() == 1
    assert not run.branch_changed.any() and np.all(run.status == 0)
    stride = namespace["stride_run"]
    truth = namespace["stride"].poses
    assert np.max(np.abs(stride.pose - truth)) < 1e-9
