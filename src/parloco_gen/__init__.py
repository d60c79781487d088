"""parloco_gen: symbolically derived, compiled kinematics of parallel locomotion mechanisms.

``parloco_gen.strider``: the STriDER tripod in triple stance (a 3-SRRR in-parallel manipulator).
``parloco_gen.impass``: the IMPASS spoke-wheel robot in "1-1" contact (two spokes and the tail).
``parloco_gen.Robot``: any robot whose legs have three revolute joints, from its URDF or TOML
description (``parloco_gen.description``): feet, foot Jacobians, statics and every
inverse-kinematics branch of each leg.
The numbers come from C in generated/ (derived by SymPy, emitted through jinja2, compiled by
cffi); this package only validates inputs, calls it and wraps the results. Units: metres and
radians.
"""
from __future__ import annotations

try:
    from . import _core  # noqa: F401  (the compiled C core)
except ImportError as exc:  # pragma: no cover - depends on the installation
    raise ImportError(
        "parloco_gen's compiled core (parloco_gen._core) is missing: install the package with "
        "`pip install .` or run `make build` in the source tree"
    ) from exc

from ._errors import SingularConfigurationWarning, Status, UnreachableError
from . import description, impass, strider
from .description import DescriptionError
from .robot import Robot

__all__ = ["Status", "UnreachableError", "SingularConfigurationWarning", "DescriptionError", "Robot",
           "description", "impass", "strider"]
__version__ = "0.1.0"
