"""Unit normal draws of a numpy ``Generator`` in compiled loops: the same numbers, faster.

The random inputs of a run are mostly unit normals (~0.8 M per 310 s run: jitter and gyro
noise). numba's ``rng.standard_normal()`` calls the bit generator's ``next_uint64`` through
a function pointer for every number (~3.4 ns a normal on the reference machine; numpy's own
``Generator.standard_normal`` ~11 ns); with numpy's PCG64 step written out here, its state
in registers and the 128-bit product one LLVM ``i128`` multiply, the same ziggurat (numpy's
``random_standard_normal``: its tables, and ``exp`` / ``log1p`` as numba's translation of it
calls them) runs at ~2.7 ns. Same numbers, same bits (``tests/test_normals.py``), and the
generator is left where numpy's call would leave it.

A compiled consumer takes a :class:`NormalDraws` as its ``(state, buf)`` pair and draws with
:func:`take`. Only numpy's ``PCG64`` (what :func:`fgs_verify.seeds.random_streams` and
``np.random.default_rng`` make) is stepped here; for any other bit generator the numbers
are drawn up front by ``Generator.standard_normal`` into ``buf`` and taken from there.
"""

from __future__ import annotations

import numpy as np
from llvmlite import ir
from numba import njit, types, uint64
from numba.core.extending import intrinsic
from numba.np.random._constants import (  # numpy's ziggurat tables, as numba ships them
    fi_double,
    ki_double,
    wi_double,
    ziggurat_nor_inv_r,
    ziggurat_nor_r,
)

_MASK64 = (1 << 64) - 1
#: PCG64's 128-bit LCG multiplier (PCG_DEFAULT_MULTIPLIER_128), high and low words.
_MUL_HI = np.uint64(0x2360ED051FC65DA4)
_MUL_LO = np.uint64(0x4385DF649FCCF645)


@intrinsic
def _mul_hi64(typingctx, a, b):
    """High 64 bits of the 128-bit product of two uint64 (one ``mul`` instruction)."""
    sig = types.uint64(types.uint64, types.uint64)

    def codegen(context, builder, signature, args):
        i128 = ir.IntType(128)
        prod = builder.mul(builder.zext(args[0], i128), builder.zext(args[1], i128))
        return builder.trunc(builder.lshr(prod, ir.Constant(i128, 64)), ir.IntType(64))

    return sig, codegen


@njit(inline="always")
def _next_uint64(st, inc):  # pragma: no cover - compiled
    """numpy's ``pcg64_next64``: step the 128-bit LCG ``state = state * M + inc`` (``st``,
    ``inc``: (high, low) words), then the XSL-RR output of the new state. Returns
    ``(output, st)``."""
    s_hi, s_lo = st
    lo = s_lo * _MUL_LO
    hi = _mul_hi64(s_lo, _MUL_LO) + s_lo * _MUL_HI + s_hi * _MUL_LO
    s_lo = lo + inc[1]
    s_hi = hi + inc[0] + (uint64(1) if s_lo < lo else uint64(0))
    x = s_hi ^ s_lo
    rot = s_hi >> uint64(58)
    return (x >> rot) | (x << ((uint64(64) - rot) & uint64(63))), (s_hi, s_lo)


@njit(inline="always")
def _next_double(st, inc):  # pragma: no cover - compiled
    """numpy's ``next_double``: the top 53 bits of the next output, in [0, 1)."""
    r, st = _next_uint64(st, inc)
    return float(r >> uint64(11)) * (1.0 / 9007199254740992.0), st


@njit(cache=True)
def _normal_rejected(r, st, inc):  # pragma: no cover - compiled
    """The ziggurat after its first test failed for output ``r`` (0.7 % of the draws): the
    tail (layer 0) or the wedge test, then new outputs until one is accepted."""
    while True:
        idx = r & uint64(0xFF)
        rabs = (r >> uint64(9)) & uint64(0x000FFFFFFFFFFFFF)
        x = rabs * wi_double[idx]
        if (r >> uint64(8)) & uint64(1):
            x = -x
        if rabs < ki_double[idx]:
            return x, st
        if idx == 0:
            while True:
                u1, st = _next_double(st, inc)
                u2, st = _next_double(st, inc)
                xx = -ziggurat_nor_inv_r * np.log1p(-u1)
                yy = -np.log1p(-u2)
                if yy + yy > xx * xx:
                    if (rabs >> uint64(8)) & uint64(1):
                        return -(ziggurat_nor_r + xx), st
                    return ziggurat_nor_r + xx, st
        else:
            u, st = _next_double(st, inc)
            if (fi_double[idx - 1] - fi_double[idx]) * u + fi_double[idx] < np.exp(-0.5 * x * x):
                return x, st
        r, st = _next_uint64(st, inc)


@njit(cache=True)
def next_normal(st, inc):  # pragma: no cover - compiled
    """One unit normal from the PCG64 state ``st`` (numpy's ``random_standard_normal``).
    Returns ``(x, st)``."""
    r, st = _next_uint64(st, inc)
    idx = r & uint64(0xFF)
    rabs = (r >> uint64(9)) & uint64(0x000FFFFFFFFFFFFF)
    if rabs < ki_double[idx]:
        x = rabs * wi_double[idx]
        return (-x if (r >> uint64(8)) & uint64(1) else x), st
    return _normal_rejected(r, st, inc)


@njit(cache=True)
def take(buf, p, st, inc):  # pragma: no cover - compiled
    """The next unit normal of a :class:`NormalDraws`: ``buf[p]`` when numbers were drawn
    up front (``buf`` not empty), else from the PCG64 state ``st``. Returns ``(x, p, st)``;
    a consumer starts with ``st, inc, p = load(state)`` and ends with ``store(state, st,
    p)``."""
    if buf.shape[0] > 0:
        return buf[p], p + 1, st
    x, st = next_normal(st, inc)
    return x, p, st


@njit(inline="always")
def load(state):  # pragma: no cover - compiled
    """``(st, inc, p)`` of the state array of a :class:`NormalDraws` (see :func:`take`)."""
    return (state[0], state[1]), (state[2], state[3]), np.int64(state[4])


@njit(inline="always")
def store(state, st, p):  # pragma: no cover - compiled
    """Write the PCG64 state ``st`` and the buffer index ``p`` back into ``state``."""
    state[0], state[1] = st
    state[4] = p


@njit(cache=True)
def fill_normals(state, buf, out):  # pragma: no cover - compiled
    """``out`` (m,) = the next m unit normals of the draws ``(state, buf)``."""
    st, inc, p = load(state)
    for k in range(out.shape[0]):
        out[k], p, st = take(buf, p, st, inc)
    store(state, st, p)


class NormalDraws:
    """The next ``count`` unit normals of ``rng`` for compiled consumers.

    ``state`` (5,) uint64: the PCG64 state and increment (high, low word each) and the index
    of the next number in ``buf``; ``buf``: empty when ``rng`` is stepped here (numpy's
    PCG64), else the ``count`` numbers drawn now by ``rng.standard_normal``. Call
    :meth:`finish` after the consumers: it puts the stepped state back into ``rng``, which is
    then where ``rng.standard_normal(count)`` would have left it.
    """

    __slots__ = ("_stepped", "buf", "rng", "state")

    def __init__(self, rng: np.random.Generator, count: int) -> None:
        self.rng = rng
        self.state = np.zeros(5, dtype=np.uint64)
        bg = rng.bit_generator
        self._stepped = type(bg) is np.random.PCG64
        if self._stepped:
            st = bg.state["state"]
            s, inc = st["state"], st["inc"]
            self.state[:4] = (s >> 64, s & _MASK64, inc >> 64, inc & _MASK64)
            self.buf = np.zeros(0)
        else:
            self.buf = rng.standard_normal(int(count))

    def finish(self) -> None:
        """Put the PCG64 state back into the generator (a no-op for drawn-up-front numbers);
        the consumers must have taken exactly ``count`` numbers."""
        if self._stepped:
            bg = self.rng.bit_generator
            full = bg.state
            full["state"]["state"] = (int(self.state[0]) << 64) | int(self.state[1])
            bg.state = full
        elif int(self.state[4]) != self.buf.shape[0]:
            raise RuntimeError(f"{int(self.state[4])} of {self.buf.shape[0]} normals used")


def standard_normals(rng: np.random.Generator, out: np.ndarray) -> np.ndarray:
    """Fill ``out`` (C-contiguous float64, any shape) with the numbers of
    ``rng.standard_normal(out.shape)``, leaving ``rng`` where that call would; returns ``out``."""
    draws = NormalDraws(rng, out.size)
    fill_normals(draws.state, draws.buf, out.reshape(-1))
    draws.finish()
    return out
