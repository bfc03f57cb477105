"""Small arithmetic expressions of one factor value ``x`` (linked factors and costs).

``evaluate("0.6 / x", 12.0) -> 0.05``. Numbers, ``x``, ``+ - * / **``, unary minus and the
functions ``min max sqrt log log10 exp abs``; a bare word other than ``x`` (``multiply``)
is a constant string; anything else (names, attributes, calls of
other functions) is a ``ValueError`` naming what is allowed. Parsed with :mod:`ast`, never
``eval``: a trade file cannot run code. Bounded in time and memory: at most
``MAX_EXPRESSION_CHARS`` characters and ``MAX_DEPTH`` levels of nesting, and ``**`` is taken
in floating point (``9 ** 9 ** 9`` is an overflow error at once, never a multi-gigabyte
integer); a result that is not a finite real number is an error.
"""

from __future__ import annotations

import ast
import math
import operator
from typing import Any

def _float_pow(a: Any, b: Any) -> float:
    """``a ** b`` in floats: an integer power tower would otherwise grow without bound."""
    out = float(a) ** float(b)
    if isinstance(out, complex):
        raise ValueError(f"({a!r}) ** ({b!r}) is not a real number")
    return out


_BINARY = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul,
           ast.Div: operator.truediv, ast.Pow: _float_pow}
#: Longest expression text, characters.
MAX_EXPRESSION_CHARS = 500
#: Deepest nesting of operations (parentheses, calls, operators).
MAX_DEPTH = 32
_FUNCTIONS = {"min": min, "max": max, "sqrt": math.sqrt, "log": math.log,
              "log10": math.log10, "exp": math.exp, "abs": abs}
ALLOWED = "numbers, x, + - * / **, min, max, sqrt, log, log10, exp, abs"


def _depth(node: ast.AST, limit: int) -> int:
    """Nesting depth of ``node`` (stops counting past ``limit``)."""
    best, stack = 0, [(node, 1)]
    while stack:
        n, d = stack.pop()
        best = max(best, d)
        if best > limit:
            return best
        stack.extend((c, d + 1) for c in ast.iter_child_nodes(n))
    return best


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
    if len(text) > MAX_EXPRESSION_CHARS:
        raise ValueError(f"expression of {len(text)} characters: at most "
                         f"{MAX_EXPRESSION_CHARS} are allowed")
    try:
        tree = ast.parse(text, mode="eval")
    except (SyntaxError, RecursionError, MemoryError):
        raise ValueError(f"cannot parse expression {expression!r} (allowed: {ALLOWED})"
                         ) from None
    if _depth(tree, MAX_DEPTH) > MAX_DEPTH:
        raise ValueError(f"expression nested deeper than {MAX_DEPTH} levels: {text[:40]!r}...")
    if isinstance(tree.body, ast.Name) and tree.body.id != "x" and text.isidentifier():
        return text                       # a bare word (e.g. multiply) is a constant
    try:
        value = _eval(tree, x)
    except OverflowError:
        raise ValueError(f"expression {expression!r} at x = {x!r} overflows (exceeds the "
                         f"largest float, ~1.8e308)") from None
    except (ArithmeticError, TypeError, ValueError) as exc:
        if str(exc).startswith("not allowed"):
            raise
        raise ValueError(f"expression {expression!r} at x = {x!r}: {exc}") from None
    if isinstance(value, float) and not math.isfinite(value):
        raise ValueError(f"expression {expression!r} at x = {x!r} is not finite ({value})")
    return value


def evaluate_number(expression: str | float | int, x: Any) -> float:
    """:func:`evaluate` that must give a finite real number (a cost, a numeric setting):
    ``ValueError`` for a word, a boolean or a non-finite value."""
    value = evaluate(expression, x)
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ValueError(f"{expression!r} at x = {x!r} gives {value!r}, not a number")
    if not math.isfinite(float(value)):
        raise ValueError(f"{expression!r} at x = {x!r} is not finite ({value})")
    return float(value)
