"""Exact data of a module and its FK polynomial in w = (Z/L)**2 as an integer polynomial.

Every float is an exact dyadic rational.  Scaled to a common power of two, the inputs are the
integers ``A`` (L), ``a`` (l) and ``b_j`` (r_j), so that l/L = a/A, R2 = b2**2/A**2,
S = sum b_j**2/A**2 and d = (b3**2 - b1**2)**2/A**4 exactly.  The generated coefficients
(:func:`.._generated.resultant_coeffs.resultant_coefficients_w`, from derivation/resultant.py)
are polynomials in (l, R2, S, d) with integer constants; run once on the generators of a
flint polynomial ring, then homogenised with the weights (1, 2, 2, 4) and ``A``, they give
A**16 c_k exactly as integers (one evaluation of one integer polynomial per module).  The
statements are the generated file's own, read from its source: one source of truth, and the
float path is untouched (tests/test_golden.py).
"""
import ast
import functools
import inspect
from dataclasses import dataclass

from .._generated import resultant_coeffs as _resultant_coeffs
from ._flint import flint_module

#: the largest weighted degree of a coefficient (weights l: 1, R2: 2, S: 2, d: 4): A**16 clears every denominator
_WEIGHTED_DEGREE = 16


@dataclass(frozen=True)
class ExactModule:
    """One module's data as exact rationals in units of L (flint fmpq): ``l`` = l/L, ``R`` =
    (R1, R2, R3) = r_j**2/L**2, ``S`` = R1 + R2 + R3, ``d`` = (R3 - R1)**2; and the integers
    (A, a, b1, b2, b3) of the common dyadic scaling."""

    l: object
    R: tuple
    S: object
    d: object
    ints: tuple


def exact_module(L, l, legs):
    """ExactModule of floats L, l (m) and legs (3,) (m)."""
    fl = flint_module()
    fr = [float(x).as_integer_ratio() for x in (L, l, *legs)]
    den = max(f[1] for f in fr)
    A, a, b1, b2, b3 = (f[0] * (den // f[1]) for f in fr)
    q = fl.fmpq
    R = tuple(q(b * b, A * A) for b in (b1, b2, b3))
    return ExactModule(l=q(a, A), R=R, S=R[0] + R[1] + R[2], d=(R[2] - R[0]) ** 2, ints=(A, a, b1, b2, b3))


def _arithmetic_source():
    """The generated coefficient statements as ``def _coeffs(l, R2, S, d)`` returning the 13
    ascending coefficients (arithmetic only; the array plumbing of the generated file left out)."""
    fn = ast.parse(inspect.getsource(_resultant_coeffs.resultant_coefficients_w)).body[0]
    body, rows = [], {}
    for st in fn.body:
        if not isinstance(st, ast.Assign) or len(st.targets) != 1:
            continue
        tgt = st.targets[0]
        if isinstance(tgt, ast.Name) and tgt.id.startswith("x"):
            body.append(f"    {tgt.id} = {ast.unparse(st.value)}")
        elif isinstance(tgt, ast.Subscript):
            k = int(ast.literal_eval(tgt.slice.elts[-1]))
            rows[k] = ast.unparse(st.value)
    if sorted(rows) != list(range(13)):
        raise RuntimeError("unexpected layout of _generated/resultant_coeffs.py")
    body.append("    return (" + ", ".join(f"({rows[k]})" for k in range(13)) + ",)")
    return "def _coeffs(l, R2, S, d):\n" + "\n".join(body) + "\n"


@functools.lru_cache(maxsize=1)
def homogeneous_polynomial():
    """The FK polynomial as one integer polynomial in (w, a, A, B, T, E) (flint fmpz_mpoly),
    with B = b2**2, T = b1**2 + b2**2 + b3**2, E = (b3**2 - b1**2)**2: A**16 times the
    generated polynomial in w at l = a/A, R2 = B/A**2, S = T/A**2, d = E/A**4 (built once)."""
    fl = flint_module()
    ns = {}
    exec(compile(_arithmetic_source(), "<resultant_coeffs arithmetic>", "exec"), ns)
    ctx4 = fl.fmpz_mpoly_ctx.get(("l", "R2", "S", "d"), "lex")
    coeffs = ns["_coeffs"](*ctx4.gens())
    terms = {}
    for k, ck in enumerate(coeffs):
        ck = ck if isinstance(ck, fl.fmpz_mpoly) else ctx4.constant(ck)
        for (i, j, m, n), co in zip(ck.monoms(), ck.coeffs()):
            wdeg = i + 2 * j + 2 * m + 4 * n
            terms[(k, i, _WEIGHTED_DEGREE - wdeg, j, m, n)] = co
    ctx6 = fl.fmpz_mpoly_ctx.get(("w", "a", "A", "B", "T", "E"), "lex")
    return ctx6.from_dict(terms)


def w_polynomial(em):
    """The FK polynomial in w of ExactModule ``em`` as a primitive flint fmpz_poly of degree 12
    (a positive multiple of the generated polynomial; its leading coefficient is nonzero)."""
    fl = flint_module()
    A, a, b1, b2, b3 = em.ints
    vals = {"a": a, "A": A, "B": b2 * b2, "T": b1 * b1 + b2 * b2 + b3 * b3, "E": (b3 * b3 - b1 * b1) ** 2}
    u = homogeneous_polynomial().subs(vals)
    c = [0] * 13
    for (k, *_), co in zip(u.monoms(), u.coeffs()):
        c[k] = co
    p = fl.fmpz_poly(c)
    if p.degree() != 12:  # the leading coefficient is 20736 A**16 > 0
        raise RuntimeError("FK polynomial lost its degree")
    return p // p.content()
