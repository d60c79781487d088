"""Elimination tools: half-angle substitution, resultants, and polynomial-valued programs.

A *polynomial program* evaluates an expression whose symbols stand for polynomials in one
variable t (of known degrees) using fixed-size polynomial arithmetic: products are
convolutions and sums are coefficient-wise. It is how the generated C builds the 17
coefficients of STriDER's 16th-order polynomial from the determinant of a 6x6 Sylvester
matrix without ever expanding that determinant into the ~1.9 million scalar terms of its
coefficients (measured; see derive/robots/strider_fk.py).
"""
from __future__ import annotations

from dataclasses import dataclass
import sympy as sp


def half_angle_polynomial(expr: sp.Expr, cos_s: sp.Symbol, sin_s: sp.Symbol, t: sp.Symbol,
                          degree: int) -> list[sp.Expr]:
    """Coefficients (ascending in t) of (1 + t^2)^degree * expr(c, s) with c = (1 - t^2)/(1 + t^2),
    s = 2 t/(1 + t^2), t = tan(phi/2); expr must be a polynomial of total degree <= ``degree``
    in (c, s). Each monomial c^i s^j is mapped exactly, so no rational simplification is needed.
    """
    poly = sp.Poly(sp.expand(expr), cos_s, sin_s)
    if poly.total_degree() > degree:
        raise ValueError(f"trigonometric degree {poly.total_degree()} exceeds {degree}")
    out = sp.S(0)
    for (i, j), coefficient in poly.terms():
        out += coefficient * (1 - t**2) ** i * (2 * t) ** j * (1 + t**2) ** (degree - i - j)
    return sp.Poly(sp.expand(out), t).all_coeffs()[::-1] if out != 0 else [sp.S(0)]


def quadratic_resultant(alpha: tuple, beta: tuple) -> sp.Expr:
    """Res_x(alpha2 x^2 + alpha1 x + alpha0, beta2 x^2 + beta1 x + beta0) from 2x2 minors:
    (a2 b0 - a0 b2)^2 - (a2 b1 - a1 b2)(a1 b0 - a0 b1)."""
    a0, a1, a2 = alpha
    b0, b1, b2 = beta
    return (a2 * b0 - a0 * b2) ** 2 - (a2 * b1 - a1 * b2) * (a1 * b0 - a0 * b1)


def sylvester_matrix(p: tuple, r: tuple) -> sp.Matrix:
    """Sylvester matrix of p (ascending coefficients, degree m) and r (degree n), (m+n)x(m+n)."""
    m, n = len(p) - 1, len(r) - 1
    rows = []
    for shift in range(n):
        rows.append([0] * shift + list(reversed(p)) + [0] * (n - 1 - shift))
    for shift in range(m):
        rows.append([0] * shift + list(reversed(r)) + [0] * (m - 1 - shift))
    return sp.Matrix(rows)


@dataclass(frozen=True)
class PolyOp:
    """One step of a polynomial program: ``out = sum(coef * a * b)`` over ``terms``.

    ``terms`` is a tuple of (coefficient, a, b) with b None for a scaled copy; every name is a
    polynomial variable of the program with the degree recorded in PolyProgram.degrees.
    """

    out: str
    terms: tuple


@dataclass
class PolyProgram:
    inputs: tuple[tuple[str, int], ...]
    ops: list[PolyOp]
    degrees: dict[str, int]
    output: str

    def unrolled(self) -> list:
        """Straight-line form: (out, k, terms) assigning out[k] = sum of coefficient * a[i] *
        b[j] (b None for a scaled copy), for every coefficient of every step, in order."""
        lines = []
        for op in self.ops:
            for k in range(self.degrees[op.out] + 1):
                terms: list[tuple] = []
                for coefficient, a, b in op.terms:
                    if b is None:
                        if k <= self.degrees[a]:
                            terms.append((coefficient, a, k, None, None))
                        continue
                    for i in range(max(0, k - self.degrees[b]), min(k, self.degrees[a]) + 1):
                        terms.append((coefficient, a, i, b, k - i))
                lines.append((op.out, k, terms))
        return lines

    def flops(self) -> int:
        total = 0
        for op in self.ops:
            for _coefficient, a, b in op.terms:
                if b is None:
                    total += self.degrees[a] + 1
                else:
                    total += 2 * (self.degrees[a] + 1) * (self.degrees[b] + 1)
        return total


def determinant_program(p_symbols, p_degree: int, r_symbols, r_degree: int,
                        determinant: sp.Expr, prefix: str = "poly") -> PolyProgram:
    """A polynomial program for ``determinant`` (homogeneous in the p's and in the r's).

    Grouped as a sum over r-monomials of (r-monomial) * (its coefficient, a combination of
    p-monomials), nested by the r-monomials' last factor (Horner-like):
    sum_j r_j * (sum_{m'} m' * c_{m' r_j}) over the r-monomials m' r_j whose highest r is r_j,
    so that each combination is multiplied by an input r (degree r_degree) instead of by a
    built r-monomial (its full degree): for the degree-16 polynomial 3056 flops instead of
    4236. Every p-monomial (and r-monomial left) is built once by convolutions of pairs.
    """
    degrees = {str(s): p_degree for s in p_symbols}
    degrees.update({str(s): r_degree for s in r_symbols})
    ops: list[PolyOp] = []
    built: dict[tuple, str] = {}

    def monomial(symbols: tuple, exponents: tuple) -> str:
        """Variable holding the product of symbols**exponents, built from halves."""
        factors = tuple(s for s, e in zip(symbols, exponents) for _ in range(e))
        return product(factors)

    def product(factors: tuple) -> str:
        if len(factors) == 1:
            return str(factors[0])
        key = tuple(sorted(str(f) for f in factors))
        if key in built:
            return built[key]
        half = len(factors) // 2
        left, right = product(factors[:half]), product(factors[half:])
        name = f"{prefix}_m{len(built)}"
        degrees[name] = degrees[left] + degrees[right]
        ops.append(PolyOp(name, ((1, left, right),)))
        built[key] = name
        return name

    poly = sp.Poly(sp.expand(determinant), *p_symbols, *r_symbols)
    n_p = len(p_symbols)
    by_r: dict[tuple, list] = {}
    for exponents, coefficient in sorted(poly.terms()):
        by_r.setdefault(exponents[n_p:], []).append((exponents[:n_p], coefficient))
    by_top: dict[int, list] = {}
    for k, (r_exp, p_terms) in enumerate(sorted(by_r.items())):
        combo_terms = tuple((int(c), monomial(tuple(p_symbols), p_exp), None) for p_exp, c in p_terms)
        combo = f"{prefix}_c{k}"
        degrees[combo] = max(degrees[t[1]] for t in combo_terms)
        ops.append(PolyOp(combo, combo_terms))
        top = max(i for i, e in enumerate(r_exp) if e > 0)
        rest = tuple(e - (i == top) for i, e in enumerate(r_exp))
        by_top.setdefault(top, []).append(
            (1, monomial(tuple(r_symbols), rest), combo) if any(rest) else (1, combo, None))
    final_terms = []
    for top, terms in sorted(by_top.items()):
        nested = f"{prefix}_w{top}"
        degrees[nested] = max(degrees[a] + (degrees[b] if b is not None else 0) for _, a, b in terms)
        ops.append(PolyOp(nested, tuple(terms)))
        final_terms.append((1, str(r_symbols[top]), nested))
    degrees[f"{prefix}_det"] = max(degrees[a] + degrees[b] for _, a, b in final_terms)
    ops.append(PolyOp(f"{prefix}_det", tuple(final_terms)))
    inputs = tuple((str(s), p_degree) for s in p_symbols) + tuple((str(s), r_degree) for s in r_symbols)
    return PolyProgram(inputs=inputs, ops=ops, degrees=degrees, output=f"{prefix}_det")


def quadratic_resultant_program(p_symbols, p_degree: int, r_symbols, r_degree: int,
                                prefix: str = "poly") -> PolyProgram:
    """A polynomial program for Res_x(p, r), p = p0 + p1 x + p2 x^2 and r = sum r_j x^j (degree n),
    from the roots a, b of p instead of the Sylvester determinant's expansion:

        Res = p2^n r(a) r(b) = sum_j p2^(n - j) r_j (u_j + sum_{i < j} u_i s_{j - i}),
        u_i = r_i p0^i,  s_k = p2^k (a^k + b^k),

    since r(a) r(b) = sum_i r_i^2 (ab)^i + sum_{i < j} r_i r_j (ab)^i (a^(j-i) + b^(j-i)) and
    ab = p0 / p2. The s_k follow Newton's identities, s_0 = 2, s_1 = -p1,
    s_k = -p1 s_(k-1) - p0 p2 s_(k-2), and the sum over j is Horner's rule in p2. For the
    degree-16 polynomial (n = 4): 2033 flops, against 3056 for determinant_program's grouping of
    the 6x6 determinant (tests check the program against the expanded determinant exactly).
    """
    p0, p1, p2 = (str(s) for s in p_symbols)
    r = [str(s) for s in r_symbols]
    n = len(r) - 1
    degrees = {name: p_degree for name in (p0, p1, p2)}
    degrees.update({name: r_degree for name in r})
    ops: list[PolyOp] = []

    def op(name: str, terms: tuple) -> str:
        degrees[name] = max(degrees[a] + (degrees[b] if b is not None else 0) for _, a, b in terms)
        ops.append(PolyOp(name, terms))
        return name

    power = {1: p0}  # p0^i
    for i in range(2, n + 1):
        power[i] = op(f"{prefix}_p0_{i}", ((1, power[i // 2], power[i - i // 2]),))
    u = [r[0]] + [op(f"{prefix}_u{i}", ((1, r[i], power[i]),)) for i in range(1, n + 1)]
    s = {1: op(f"{prefix}_s1", ((-1, p1, None),))}
    if n >= 2:
        q = op(f"{prefix}_q", ((1, p0, p2),))
        s[2] = op(f"{prefix}_s2", ((-1, p1, s[1]), (-2, q, None)))
        for k in range(3, n + 1):
            s[k] = op(f"{prefix}_s{k}", ((-1, p1, s[k - 1]), (-1, q, s[k - 2])))
    total: str | None = None
    for j in range(n + 1):
        inner = op(f"{prefix}_in{j}", ((1, u[j], None), *((1, u[i], s[j - i]) for i in range(j))))
        term = op(f"{prefix}_v{j}", ((1, r[j], inner),))
        total = term if total is None else op(f"{prefix}_h{j}", ((1, p2, total), (1, term, None)))
    last = ops.pop()  # the final sum, renamed as the program's output
    ops.append(PolyOp(f"{prefix}_det", last.terms))
    degrees[f"{prefix}_det"] = degrees.pop(last.out)
    inputs = tuple((str(x), p_degree) for x in p_symbols) + tuple((str(x), r_degree) for x in r_symbols)
    return PolyProgram(inputs=inputs, ops=ops, degrees=degrees, output=f"{prefix}_det")


def evaluate_program(program: PolyProgram, values: dict) -> list:
    """Run a polynomial program on coefficient lists (for tests): returns the output's coefficients."""
    env = {name: list(values[name]) for name, _ in program.inputs}
    for op in program.ops:
        out = [0] * (program.degrees[op.out] + 1)
        for coefficient, a, b in op.terms:
            if b is None:
                for i, x in enumerate(env[a]):
                    out[i] += coefficient * x
            else:
                for i, x in enumerate(env[a]):
                    for j, y in enumerate(env[b]):
                        out[i + j] += coefficient * x * y
        env[op.out] = out
    return env[program.output]


__all__ = [
    "half_angle_polynomial",
    "quadratic_resultant",
    "sylvester_matrix",
    "PolyOp",
    "PolyProgram",
    "determinant_program",
    "quadratic_resultant_program",
    "evaluate_program",
]
