"""A module type's polynomial equations as text, turned into a solver's expressions.

The text (:meth:`shrm.modules.base.ModuleType.polynomial_system`) is an expression of
variables, integers, decimal numbers (the double each denotes, as an exact rational), ``+``,
``-``, ``*``, ``**`` or ``^`` (a non-negative integer power, Bertini's notation), ``q(p, r)``
(the exact rational p/r) and ``sqrt(x)``, with the usual precedence.  It is read with :mod:`ast` (never
``eval``) and built node by node in the order written, so the same text always gives the same
expression.
"""
import ast
import operator
from fractions import Fraction

from ..errors import ShrmError

_BINARY = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul}


def _integer(node, text):
    value = ast.literal_eval(node)
    if type(value) is not int:
        raise ShrmError(f"polynomial text: {ast.unparse(node)!r} is not an integer in {text!r}")
    return value


def expression(text, variables, coefficient, sqrt):
    """The expression of ``text`` with ``variables`` {name: solver variable}, integers and
    rationals made by ``coefficient`` (an int or a Fraction) and ``sqrt`` of a node.  A text
    outside the grammar above is a ShrmError naming the part it cannot read."""
    def build(node):
        if isinstance(node, ast.BinOp) and type(node.op) in _BINARY:
            return _BINARY[type(node.op)](build(node.left), build(node.right))
        if isinstance(node, ast.BinOp) and isinstance(node.op, ast.Pow):
            k = _integer(node.right, text)
            if k < 0:
                raise ShrmError(f"polynomial text: a negative power in {text!r}")
            return build(node.left) ** k
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
            return -build(node.operand)
        if isinstance(node, ast.Name) and node.id in variables:
            return variables[node.id]
        if isinstance(node, ast.Constant) and type(node.value) is int:
            return coefficient(node.value)
        if isinstance(node, ast.Constant) and type(node.value) is float:
            return coefficient(Fraction(node.value))
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and not node.keywords:
            if node.func.id == "q" and len(node.args) == 2:
                return coefficient(Fraction(_integer(node.args[0], text), _integer(node.args[1], text)))
            if node.func.id == "sqrt" and len(node.args) == 1:
                return sqrt(build(node.args[0]))
        raise ShrmError(f"polynomial text: cannot read {ast.unparse(node)!r} in {text!r}")

    try:
        tree = ast.parse(text.replace("^", "**"), mode="eval")
    except SyntaxError as e:
        raise ShrmError(f"polynomial text: not an expression ({e.msg}): {text!r}") from None
    return build(tree.body)
