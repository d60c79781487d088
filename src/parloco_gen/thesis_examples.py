"""The thesis's numeric examples: inputs and printed results, exactly as printed.

Used by ``parloco demo`` and by the tests, which compare the compiled solvers against these
values at the printed precision. Errata are recorded beside the value they concern (see
../shared/THESIS_NOTES.md).
"""
from __future__ import annotations

import math

# Table 3.1: body position and orientation relative to the global frame.
TABLE_3_1 = {
    "roll": math.radians(10.0),
    "pitch": math.radians(5.0),
    "yaw": math.radians(0.0),
    "position": (0.0, 0.0, 1.6),
}

# Table 3.2: global foot positions [m] (rounded as printed; the thesis computed with these).
TABLE_3_2 = (
    (0.716, 0.0, 0.0),
    (-0.358, 0.620, 0.0),
    (-0.358, -0.620, 0.0),
)

# Table 3.3: inverse displacement results, elbow (knee) down, degrees, printed to 0.001.
TABLE_3_3_DEG = (
    (-10.0, 59.628, -49.243),
    (0.802, 34.781, -38.275),
    (9.817, 61.252, -49.877),
)
TABLE_3_3_PRECISION_DEG = 0.0005  # half a unit in the last printed digit

# Table 3.4: 2-2-2 forward displacement with theta21, theta32, theta43 unsensed, degrees,
# printed to 0.001. Columns: theta21, theta32, theta43 (the printed third header "theta33" is
# a misprint). Errata (THESIS_NOTES.md): row 1's theta32 is -100.922 (the printed +100.922
# leaves loop residuals of 7.8 and 3.8 m^2); row 2's 190.845 is -169.155 wrapped.
TABLE_3_4_PRINTED_DEG = (
    (174.937, 100.922, 138.802),
    (170.639, 190.845, 172.999),
    (-11.224, 34.111, -132.854),
    (-6.965, 36.389, -51.980),
    (-10.0, 34.781, -49.877),
    (-10.416, -38.078, -49.597),
)
TABLE_3_4_DEG = (
    (174.937, -100.922, 138.802),  # erratum: sign of theta32
    (170.639, 190.845, 172.999),
    (-11.224, 34.111, -132.854),
    (-6.965, 36.389, -51.980),
    (-10.0, 34.781, -49.877),
    (-10.416, -38.078, -49.597),
)
TABLE_3_4_UNSENSED = ((0, 0), (1, 1), (2, 2))  # (leg, joint): theta21, theta32, theta43
TABLE_3_4_STABLE = (False, False, False, True, True, False)  # Sec. 3.2: solutions 4 and 5
TABLE_3_4_POSE_ROW = 4  # solution 5 matches the pre-specified joint angles
TABLE_3_4_TOTAL = 16
TABLE_3_4_PRECISION_DEG = 0.001  # the tolerance; THESIS_NOTES measured 0.0006
