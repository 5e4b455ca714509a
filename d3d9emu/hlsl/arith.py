"""Constant folding in float32 by the D3D9 arithmetic rules (docs/shader-arithmetic.md).

The rules themselves live once in `d3d9emu.shader.rules` (shared with the reference
executor); this module evaluates one IR op on constant components with them, in float32,
the precision the executors compute in. A fold whose result is not finite is reported by the
caller, not folded (vkd3d: infinities and NaNs are not allowed by the shader model).
"""
import math

import numpy as np

from ..shader import rules as R

FLT_MAX = R.FLT_MAX


def f32(x):
    """A Python float rounded to float32 and flushed by R1."""
    with np.errstate(all="ignore"):
        return float(R.fix(np.float32(x)))


def finite(v):
    return math.isfinite(v)


_BINARY = {"add": R.add, "mul": R.mul, "pow": R.pow_, "min": R.vmin, "max": R.vmax, "slt": R.slt, "sge": R.sge}
_UNARY = {"rcp": R.rcp, "rsq": R.rsq, "exp": R.exp2, "log": R.log2, "frc": R.frc, "sat": R.sat}


def evaluate(op, consts, n):
    """The n components of `op` applied to constant operands (lists of floats), as floats."""
    a = [np.asarray(c, np.float32) for c in consts]
    if op in ("dp2", "dp3", "dp4"):
        k = int(op[2])
        return [float(R.dp(a[0][:k], a[1][:k], k))]
    if op == "mov":
        r = a[0]
    elif op in _BINARY:
        r = _BINARY[op](a[0], a[1])
    elif op in _UNARY:
        r = _UNARY[op](a[0])
    elif op == "mad":
        r = R.mad(a[0], a[1], a[2])
    elif op == "cmp":
        r = R.cmp(a[0], a[1], a[2])
    elif op == "lrp":
        r = R.lrp(a[0], a[1], a[2])
    elif op == "nrm":
        r = R.nrm(a[0])
    elif op == "abs":
        r = np.abs(a[0])
    elif op == "sin":
        r = R.sincos(a[0])[1]
    elif op == "cos":
        r = R.sincos(a[0])[0]
    else:
        raise KeyError(op)
    return [float(v) for v in np.asarray(r, np.float32).reshape(-1)[:n]]
