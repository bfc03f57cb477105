"""Small arithmetic expressions of one factor value ``x`` (linked factors and costs).

``evaluate("0.6 / x", 12.0) -> 0.05``. Numbers, ``x``, ``+ - * / **``, unary minus and the
functions ``min max sqrt log log10 exp abs``; a bare word other than ``x`` (``multiply``)
is a constant string; anything else (names, attributes, calls of
other functions) is a ``ValueError`` naming what is allowed. Parsed with :mod:`ast`, never
``eval``: a trade file cannot run code.
"""

from __future__ import annotations

import ast
import math
import operator
from typing import Any

_BINARY = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul,
           ast.Div: operator.truediv, ast.Pow: operator.pow}
_FUNCTIONS = {"min": min, "max": max, "sqrt": math.sqrt, "log": math.log,
              "log10": math.log10, "exp": math.exp, "abs": abs}
ALLOWED = "numbers, x, + - * / **, min, max, sqrt, log, log10, exp, abs"


def _eval(node: ast.AST, x: Any) -> Any:
    if isinstance(node, ast.Expression):
        return _eval(node.body, x)
    if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)) and not \
            isinstance(node.value, bool):
        return node.value
    if isinstance(node, ast.Name) and node.id == "x":
        return x
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
        v = _eval(node.operand, x)
        return -v if isinstance(node.op, ast.USub) else v
    if isinstance(node, ast.BinOp) and type(node.op) in _BINARY:
        return _BINARY[type(node.op)](_eval(node.left, x), _eval(node.right, x))
    if (isinstance(node, ast.Call) and isinstance(node.func, ast.Name)
            and node.func.id in _FUNCTIONS and not node.keywords):
        return _FUNCTIONS[node.func.id](*(_eval(a, x) for a in node.args))
    raise ValueError(f"not allowed in an expression: {ast.unparse(node)!r} (allowed: "
                     f"{ALLOWED})")


def evaluate(expression: str | float | int | bool, x: Any) -> Any:
    """The value of ``expression`` at ``x`` (a non-string or a bare word is a constant;
    ``"x"`` is ``x`` itself, whatever its type). ``ValueError`` for a bad expression or a
    math error."""
    if not isinstance(expression, str):
        return expression
    text = expression.strip()
    if text == "x":
        return x
    try:
        tree = ast.parse(text, mode="eval")
    except SyntaxError:
        raise ValueError(f"cannot parse expression {expression!r} (allowed: {ALLOWED})"
                         ) from None
    if isinstance(tree.body, ast.Name):   # a bare word (e.g. multiply) is a constant
        return text
    try:
        value = _eval(tree, x)
    except (ArithmeticError, TypeError, ValueError) as exc:
        if str(exc).startswith("not allowed"):
            raise
        raise ValueError(f"expression {expression!r} at x = {x!r}: {exc}") from None
    if isinstance(value, float) and not math.isfinite(value):
        raise ValueError(f"expression {expression!r} at x = {x!r} is not finite ({value})")
    return value
