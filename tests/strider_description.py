"""STriDER descriptions written for the tests: robots/strider.toml's layout (radians) with any
per-leg geometry, read back by Robot.from_description, so that a test compares the strider
module with a Robot built independently of the strider module's own builder
(src/parloco_gen/_strider_robot.py). tests/test_strider_one_path.py checks that the default
geometry's file describes robots/strider.toml's robot."""
from __future__ import annotations

import math
from pathlib import Path

from parloco_gen.robot import Robot


def strider_toml(geometry_rows) -> str:
    """The TOML text for per-leg rows (L0, L1, L2, L3, L4, theta1, psi), e.g. Geometry.per_leg()."""
    quarter = math.pi / 2
    lines = ['[robot]', 'name = "strider"', 'base = "body"', 'angle_unit = "radians"', '']
    for leg, row in enumerate(geometry_rows):
        l0, l1, l2, l3, l4, theta1, psi = (float(v) for v in row)
        lines += ['[[legs]]', f'name = "foot{leg + 1}"',
                  f'placement = [{{ rz = {psi!r} }}, {{ tx = {l0!r} }}]', 'dh = [',
                  f'    {{ theta = {theta1 + quarter!r}, d = 0.0, a = {l1!r}, alpha = {quarter!r} }},',
                  f'    {{ joint = "theta2{leg + 1}", offset = {-quarter!r}, d = {l2!r}, a = 0.0, '
                  f'alpha = {quarter!r} }},',
                  f'    {{ joint = "theta3{leg + 1}", offset = 0.0, d = 0.0, a = {l3!r}, alpha = 0.0 }},',
                  f'    {{ joint = "theta4{leg + 1}", offset = 0.0, d = 0.0, a = {l4!r}, alpha = 0.0 }},',
                  ']', '']
    return "\n".join(lines)


def strider_robot_from_toml(geometry_rows, path: Path) -> Robot:
    """The Robot that Robot.from_description reads from strider_toml(geometry_rows) at path."""
    path.write_text(strider_toml(geometry_rows), encoding="utf-8")
    return Robot.from_description(path)
