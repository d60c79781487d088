"""Common-subexpression elimination and operation counts for a FunctionSpec.

``lower(spec)`` turns the symbolic outputs into the lines of a C body: the inputs actually
used (unpacked into named locals), the ``_tmpN`` intermediate terms, and the output
assignments, plus the total operation count printed in the ``/* Total ops: N */`` comment.
SymPy's ``cse(order="canonical")`` with numbered symbols makes the result byte-stable.
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from .printer import ccode
from .spec import FunctionSpec


@dataclass(frozen=True)
class Unpack:
    local: str
    param: str
    index: int | None  # None for scalar parameters


@dataclass(frozen=True)
class Lowered:
    spec: FunctionSpec
    unpacks: tuple[Unpack, ...]
    unused_params: tuple[str, ...]
    temporaries: tuple[tuple[str, str], ...]
    assignments: tuple[tuple[str, int, str], ...]
    total_ops: int


def count_ops(expr: sp.Expr) -> int:
    """Arithmetic and function-call count of one expression, as SymPy counts them."""
    return int(sp.count_ops(expr, visual=False))


def lower(spec: FunctionSpec) -> Lowered:
    flat = [sp.sympify(e) for out in spec.outputs for e in out.exprs]
    replacements, reduced = sp.cse(
        flat, symbols=sp.numbered_symbols("_tmp"), order="canonical"
    )
    used = set()
    for _, value in replacements:
        used |= value.free_symbols
    for expr in reduced:
        used |= expr.free_symbols

    unpacks = []
    unused_params = []
    for arg in spec.inputs:
        if arg.scalar:
            if arg.symbols[0] not in used:
                unused_params.append(arg.name)
            continue
        hits = [(k, s) for k, s in enumerate(arg.symbols) if s in used]
        if not hits:
            unused_params.append(arg.name)
        for k, symbol in hits:
            unpacks.append(Unpack(local=str(symbol), param=arg.name, index=k))

    temporaries = tuple((str(name), ccode(value)) for name, value in replacements)
    assignments = []
    position = 0
    for out in spec.outputs:
        for k in range(out.size):
            assignments.append((out.name, k, ccode(reduced[position])))
            position += 1
    total = sum(count_ops(v) for _, v in replacements) + sum(count_ops(e) for e in reduced)
    return Lowered(
        spec=spec,
        unpacks=tuple(unpacks),
        unused_params=tuple(unused_params),
        temporaries=temporaries,
        assignments=tuple(assignments),
        total_ops=total,
    )
