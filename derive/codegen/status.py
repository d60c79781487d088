"""The one shared status enum of the C runtime (Python reads it back from the compiled lib)."""
from __future__ import annotations

# (name, value, meaning) — values are part of the ABI: append, never renumber.
STATUSES = (
    ("PARLOCO_OK", 0, "success"),
    ("PARLOCO_UNREACHABLE", 1, "the target is outside the workspace (e.g. a foot out of reach)"),
    ("PARLOCO_SINGULAR", 2, "a singular configuration: the result is not unique or is ill-conditioned"),
    ("PARLOCO_BAD_INPUT", 3, "an input is NaN/inf, a NULL pointer, an invalid branch or a degenerate geometry"),
    ("PARLOCO_NO_CONVERGENCE", 4, "an iterative stage hit its iteration cap"),
    ("PARLOCO_NO_SOLUTION", 5, "the inputs are consistent with no configuration"),
)
