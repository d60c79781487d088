"""Typed descriptions of the C functions that derive emits.

A :class:`FunctionSpec` is what a derivation returns: the C name, the documentation that
becomes the C doc comment (including the thesis equation it implements), the inputs (symbols
bound to C parameters) and the outputs (SymPy expressions written into caller-allocated
arrays).  Everything robot-specific lives in ``derive/robots``; this module is robot-agnostic.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Sequence

import sympy as sp


@dataclass(frozen=True)
class Arg:
    """One C parameter.

    ``symbols`` is a single Symbol for a scalar ``double`` parameter, or a flat sequence of
    Symbols for a ``const double name[N]`` array (row-major when the doc says it is a matrix).
    """

    name: str
    doc: str
    symbols: tuple[sp.Symbol, ...]
    scalar: bool = False

    @property
    def size(self) -> int:
        return len(self.symbols)

    @staticmethod
    def scalar_arg(symbol: sp.Symbol, doc: str) -> "Arg":
        return Arg(name=str(symbol), doc=doc, symbols=(symbol,), scalar=True)

    @staticmethod
    def array_arg(name: str, symbols: Sequence[sp.Symbol], doc: str) -> "Arg":
        return Arg(name=name, doc=doc, symbols=tuple(symbols), scalar=False)


@dataclass(frozen=True)
class Output:
    """One caller-allocated output array ``double name[N]`` and the expressions filling it."""

    name: str
    doc: str
    exprs: tuple[sp.Expr, ...]
    scalar = False  # outputs are always caller-allocated arrays

    @property
    def size(self) -> int:
        return len(self.exprs)


@dataclass(frozen=True)
class FunctionSpec:
    """A derived closed form, emitted as one C function returning void.

    ``static`` functions are private helpers of the runtime C in the same translation unit;
    the others are part of the public C API (header and cffi cdef).

    ``lane_args`` names the array parameters laid out lane-major for batch kernels: element k
    of lane l at ``name[k * PARLOCO_LANES + l]``. A function with lane arguments evaluates
    its closed form for PARLOCO_LANES items in one loop with no branches, which compilers
    turn into SIMD code; the other parameters (e.g. the robot model) are shared by the lanes.
    """

    name: str
    brief: str
    equation: str
    inputs: tuple[Arg, ...]
    outputs: tuple[Output, ...]
    details: str = ""
    static: bool = False
    tags: tuple[str, ...] = field(default_factory=tuple)
    lane_args: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        names = [a.name for a in self.inputs] + [o.name for o in self.outputs]
        if len(set(names)) != len(names):
            raise ValueError(f"{self.name}: duplicate parameter names {names}")
        arrays = {a.name for a in self.inputs if not a.scalar} | {o.name for o in self.outputs}
        if not set(self.lane_args) <= arrays:
            raise ValueError(f"{self.name}: lane_args {self.lane_args} must name array parameters")
        if self.lane_args and not self.static:
            raise ValueError(f"{self.name}: lane kernels are private helpers (static)")
        if self.lane_args and not {o.name for o in self.outputs} <= set(self.lane_args):
            raise ValueError(f"{self.name}: every output of a lane kernel is per lane (lane_args)")
        input_symbols: set[sp.Symbol] = set()
        for arg in self.inputs:
            input_symbols.update(arg.symbols)
        for out in self.outputs:
            for expr in out.exprs:
                unknown = sp.sympify(expr).free_symbols - input_symbols
                if unknown:
                    raise ValueError(
                        f"{self.name}: output {out.name} uses symbols that are not inputs: "
                        f"{sorted(map(str, unknown))}"
                    )

    def in_lanes(self, lane_args: Sequence[str]) -> "FunctionSpec":
        """The same closed form as a lane kernel named ``<name>_lanes`` (see ``lane_args``).

        A scalar input named in ``lane_args`` becomes an array of one element per lane named
        ``<name>s`` (x -> xs); the expressions stay the same, so each lane computes what the
        scalar function computes, operation for operation."""
        plural = {a.name: f"{a.name}s" for a in self.inputs if a.scalar and a.name in lane_args}
        inputs = tuple(Arg.array_arg(plural[a.name], a.symbols, a.doc) if a.name in plural else a
                       for a in self.inputs)
        return replace(self, name=f"{self.name}_lanes", static=True, inputs=inputs,
                       lane_args=tuple(plural.get(n, n) for n in lane_args),
                       brief=f"{self.brief} PARLOCO_LANES items at once (lane-major arrays).")


@dataclass(frozen=True)
class Macro:
    """A named constant in the public header (and the cffi cdef when it is an integer)."""

    name: str
    value: str
    doc: str
    integer: bool = True


@dataclass(frozen=True)
class CModule:
    """One generated translation unit: ``parloco_<name>.h`` and ``parloco_<name>.c``.

    ``api_template`` holds the hand-written (non-derived) runtime prototypes, shared by the
    header and the cffi cdef; ``source_template`` holds the runtime C that calls the derived
    functions (validation, branch selection, batch loops).
    """

    name: str
    brief: str
    functions: tuple[FunctionSpec, ...]
    macros: tuple[Macro, ...] = ()
    api_template: str = ""
    source_template: str = ""
    extra: dict = field(default_factory=dict, hash=False, compare=False)  # more template context

    def value(self, macro_name: str) -> str:
        """The value of one of this module's macros (for sizes in prototypes)."""
        for macro in self.macros:
            if macro.name == macro_name:
                return macro.value
        raise KeyError(f"module {self.name} has no macro {macro_name}")
