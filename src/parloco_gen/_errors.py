"""Exceptions and the shared status enum (read back from the compiled C, one source of truth)."""
from __future__ import annotations

import enum
from typing import TYPE_CHECKING

from ._core import ffi

if TYPE_CHECKING:  # the members, spelled out for type checkers only (tests/test_reliability.py
    # checks they match the compiled enum); at run time the C enum is the one source.
    class Status(enum.IntEnum):
        OK = 0
        UNREACHABLE = 1
        SINGULAR = 2
        BAD_INPUT = 3
        NO_CONVERGENCE = 4
        NO_SOLUTION = 5
else:
    Status = enum.IntEnum(
        "Status",
        {
            name.replace("PARLOCO_", ""): value
            for value, name in sorted(ffi.typeof("enum parloco_status").elements.items())
        },
        module=__name__,
    )
Status.__doc__ = """Status codes of the C runtime (enum parloco_status in parloco_common.h).

Batched functions return an int array of these per item: 0 (OK) is success."""


class UnreachableError(ValueError):
    """A target is outside the workspace; ``.leg`` (1-based) names the leg when there is one."""

    def __init__(self, message: str, leg: int | None = None):
        super().__init__(message)
        self.leg = leg


class SingularConfigurationWarning(UserWarning):
    """The configuration is singular: the returned solution is valid but not unique."""
