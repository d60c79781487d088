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
