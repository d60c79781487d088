"""IMPASS's wheels as the Ch. 6-8 code sees them: wheel labels, spoke slots, the geometry stand-in.

Body frame (Eqs. 9.1-9.3): origin at the axle midpoint, x_b along the axle towards the RIGHT wheel
centre, y_b forward, z_b up.  Left hub at ``(-l/2, 0, 0)``, right hub at ``(+l/2, 0, 0)``.  Each
wheel has three spokes that pass through the hub, i.e. six spoke tips ("slots") 60 degrees apart
(Sec. 6: "three linearly actuated spokes that pass through the hub ... six effective spokes that
are set 60 degrees from each other").  Slot j of a wheel at phase theta points along
``(0, -sin(theta + j pi/3), -cos(theta + j pi/3))`` -- slot 0 at theta = 0 points straight down and
reproduces p1 = [+l/2, 0, -d1] of Eq. 9.1 with Eq. 9.3's printed matrix; slot 5 (= -1) is the
``theta - pi/3`` spoke of the corrected Eq. 9.2*.  Slots j and j+3 are the two ends of the same
rod, so their lengths add up to ``geometry.spoke_length``.

``Geometry`` below is a minimal stand-in for ``parloco_gen.impass.Geometry`` (same fields and
defaults, Table 9.1). The Ch. 6-8 code only reads ``.axle_length`` and ``.spoke_length``, so any
object with those two attributes (the library's ``impass.Geometry`` included) can be passed
instead.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


LEFT, RIGHT = "left", "right"
SLOT_ANGLE = math.pi / 3.0  # six spoke tips per wheel, 60 degrees apart


@dataclass(frozen=True)
class Geometry:
    """IMPASS dimensions (Table 9.1, inches; any consistent unit works).

    Stand-in for ``parloco_gen.impass.Geometry``.  Only ``axle_length`` (l_a, hub-to-hub) and
    ``spoke_length`` (total rod length; the two ends of a rod add up to it) are used here; the tail
    sphere is carried for completeness (the mobility analysis of Ch. 7 omits the tail).
    """

    axle_length: float = 16.0
    tail_center: tuple = (0.0, -35.0, 14.0)
    tail_radius: float = 21.0
    spoke_length: float = 23.5

    def __post_init__(self):
        for name in ("axle_length", "tail_radius", "spoke_length"):
            val = getattr(self, name)
            if not (isinstance(val, (int, float, np.floating)) and math.isfinite(val) and val > 0):
                raise ValueError(f"Geometry.{name} must be a finite positive number, got {val!r}")
        tc = np.asarray(self.tail_center, dtype=float)
        if tc.shape != (3,) or not np.all(np.isfinite(tc)):
            raise ValueError(f"Geometry.tail_center must be 3 finite numbers, got {self.tail_center!r}")


def _geometry_lengths(geometry) -> tuple[float, float]:
    try:
        la = float(geometry.axle_length)
        ls = float(geometry.spoke_length)
    except (AttributeError, TypeError, ValueError) as exc:
        raise ValueError("geometry must have numeric .axle_length and .spoke_length") from exc
    if not (math.isfinite(la) and la > 0 and math.isfinite(ls) and ls > 0):
        raise ValueError("geometry: axle_length and spoke_length must be finite and positive")
    return la, ls


def spoke_direction(slot: int, theta: float = 0.0) -> np.ndarray:
    """Unit direction hub -> tip of spoke slot ``slot`` (0..5) at wheel phase ``theta`` (rad).

    ``(0, -sin(phi), -cos(phi))`` with ``phi = theta + slot * pi/3`` (Eqs. 9.1-9.3 and the
    corrected 9.2*; slot 0 at theta = 0 points along -z_b)."""
    phi = float(theta) + int(slot) * SLOT_ANGLE
    return np.array([0.0, -math.sin(phi), -math.cos(phi)])
