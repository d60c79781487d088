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
