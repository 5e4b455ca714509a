"""Argument conversion for the D3D9 surface.

Every argument becomes a plain Python value of its C parameter's type *before* any arithmetic
or any state change, so a failing call leaves Python and C state as they were, and numpy
scalars never wrap inside the validation (np.uint16(65535) * 3 is 65533 in numpy, 196605
here). A value that no C caller could pass raises:

- ``TypeError`` naming the parameter and what it takes (a float or a string where an integer
  goes, None where a number goes);
- ``D3DError(D3DERR_INVALIDCALL)`` for an integer outside the C type's range (a DWORD of 2**32).

C's implicit conversions are kept where ports rely on them: a negative int where a DWORD goes
wraps (``(DWORD)-1``), a bool is 0 or 1, an int where a FLOAT goes is converted.
"""
import math
import operator

import numpy as np

from .hresult import invalid_call

_U32 = 0xFFFFFFFF


def _type_name(value):
    return "None" if value is None else type(value).__name__


def to_int(value, name):
    """An integer argument as a Python int, of any size: ints, bools, numpy integers and
    anything with ``__index__`` (not floats, strings or None)."""
    if type(value) is int:
        return value
    if isinstance(value, np.bool_):
        return int(value)
    try:
        return operator.index(value)
    except TypeError:
        raise TypeError("%s must be an integer, not %s" % (name, _type_name(value))) from None


def to_uint(value, name, bits=32):
    """A UINT/DWORD count, index or offset: 0 .. 2**bits - 1. Negative values are refused
    (C would wrap them to a huge count, which the D3D9 runtime then refuses)."""
    v = to_int(value, name)
    if not 0 <= v <= (1 << bits) - 1:
        raise invalid_call("%s %d is outside 0..%d (a %d-bit unsigned integer)" % (name, v, (1 << bits) - 1, bits))
    return v


def to_int32(value, name):
    """An INT argument (BaseVertexIndex): -2**31 .. 2**31 - 1."""
    v = to_int(value, name)
    if not -0x80000000 <= v <= 0x7FFFFFFF:
        raise invalid_call("%s %d does not fit an INT (-2**31..2**31-1)" % (name, v))
    return v


def to_dword(value, name):
    """A DWORD holding bits (flags, render-state values, colours): negative ints wrap as C's
    conversion does; -2**31 .. 2**32 - 1 are accepted."""
    v = to_int(value, name)
    if not -0x80000000 <= v <= _U32:
        raise invalid_call("%s %d does not fit a DWORD" % (name, v))
    return v & _U32


def to_float(value, name):
    """A FLOAT/double argument as a Python float: ints, floats, bools, numpy numbers and
    anything with ``__float__`` (not strings or None)."""
    if type(value) is float:
        return value
    if isinstance(value, (str, bytes)) or value is None:
        raise TypeError("%s must be a number, not %s" % (name, _type_name(value)))
    try:
        return float(value)
    except (TypeError, ValueError):
        raise TypeError("%s must be a number, not %s" % (name, _type_name(value))) from None
    except OverflowError:
        # an int beyond the double range: C's conversion gives an infinity
        return math.inf if value > 0 else -math.inf


def float32_bits(value, name):
    """The DWORD bits of a FLOAT argument, rounded to float32 as C's conversion rounds: a
    value beyond FLT_MAX becomes an infinity (C11 Annex F.3: conversions are IEC 60559's)."""
    f = to_float(value, name)
    with np.errstate(over="ignore"):
        return int(np.float32(f).view(np.uint32))


def to_float32(value, name):
    """A FLOAT argument rounded to float32 (as a Python float)."""
    with np.errstate(over="ignore"):
        return float(np.float32(to_float(value, name)))


def to_color(value, name):
    """A D3DCOLOR: an int (D3DCOLOR_XRGB(...)), a numpy integer or a D3DXCOLOR. A float or a
    string is refused: C would take a float's integer part, which is never meant."""
    if isinstance(value, (float, np.floating)) or isinstance(value, (str, bytes)) or value is None:
        raise TypeError("%s must be a D3DCOLOR (an int such as D3DCOLOR_XRGB(255, 0, 0)) or a D3DXCOLOR, not %s"
                        % (name, _type_name(value)))
    try:
        return to_dword(value, name)
    except TypeError:
        raise TypeError("%s must be a D3DCOLOR (an int such as D3DCOLOR_XRGB(255, 0, 0)) or a D3DXCOLOR, not %s"
                        % (name, _type_name(value))) from None


def to_bool(value, name):
    """A BOOL argument: anything with a truth value that is a number or a bool."""
    return to_int(value, name) != 0 if not isinstance(value, (float, np.floating)) else value != 0


def null(value):
    """A pointer argument: 0 (and False) mean NULL, as in C (Luna writes Clear(0, 0, ...))."""
    if value is None:
        return None
    if type(value) is int and value == 0:
        return None
    return value


def structure(value, cls, name, allow_null=False):
    """A pointer-to-structure argument: an instance of cls (0/None as NULL when allowed)."""
    value = null(value)
    if value is None:
        if allow_null:
            return None
        raise invalid_call("%s is NULL; it must point to a %s" % (name, cls.__name__))
    if not isinstance(value, cls):
        raise TypeError("%s must be a %s, not %s" % (name, cls.__name__, _type_name(value)))
    return value


def c_float_array(value, count, name):
    """count floats from a sequence or buffer (for D3DXMATRIX-like arguments), as float32."""
    try:
        arr = np.asarray(value, dtype=np.float32)
    except (TypeError, ValueError):
        raise TypeError("%s must hold %d numbers, not %s" % (name, count, _type_name(value))) from None
    if arr.size != count:
        raise TypeError("%s must hold %d numbers, it has %d" % (name, count, arr.size))
    return np.ascontiguousarray(arr.reshape(-1))



def c_int(value, name):
    """An integer argument of a C macro or helper: ints, numpy integers, and floats truncated as
    C's conversion truncates them (D3DCOLOR_XRGB(127.9, 0, 0)); strings, None and non-finite
    floats are TypeErrors naming the parameter."""
    if type(value) is int:
        return value
    if isinstance(value, (float, np.floating)):
        if not math.isfinite(value):
            raise TypeError("%s must be a finite number, not %r" % (name, value))
        return int(value)
    return to_int(value, name)


def number_array(value, name, integral=False):
    """The values of a FLOAT* / INT* / BOOL* array argument (the effect and constant-table
    setters) as a flat list of Python numbers: a sequence or numpy array of numbers, a ctypes
    structure or array (C passes ``(float*)&vector``: its bytes are read as float32, or int32
    when ``integral``), or one number. Strings, bytes, None and objects are TypeErrors naming
    the parameter; a non-finite float where an integer goes is a TypeError; an integer beyond
    32 bits is D3DERR_INVALIDCALL. Integers wrap to INT as C's conversion does."""
    import ctypes
    if value is None or isinstance(value, (str, bytes, bytearray)):
        raise TypeError("%s must be a sequence or array of numbers, not %s" % (name, _type_name(value)))
    if (isinstance(value, (list, tuple)) and value
            and all(isinstance(v, (ctypes.Structure, ctypes.Array)) for v in value)):
        # an array of structures ((float*)matrices in C): their values one after the other
        return [x for v in value for x in number_array(v, name, integral)]
    if isinstance(value, (ctypes.Structure, ctypes.Array)):
        raw = memoryview(value).cast("B")
        arr = np.frombuffer(raw[:len(raw) // 4 * 4], np.int32 if integral else np.float32)
    else:
        try:
            arr = np.asarray(value)
        except (TypeError, ValueError):
            raise TypeError("%s must be a sequence or array of numbers, not %s" % (name, _type_name(value))) from None
        if arr.dtype.kind not in "biuf":
            raise TypeError("%s must be a sequence or array of numbers, not %s" % (name, _type_name(value)))
    arr = arr.ravel()
    if not integral:
        with np.errstate(all="ignore"):
            return [float(x) for x in arr.astype(np.float64)]
    if arr.dtype.kind == "f":
        if not np.isfinite(arr).all():
            raise TypeError("%s must hold integers, not a non-finite float" % name)
        arr = np.trunc(arr)
    out = [int(x) for x in arr]
    if out and not (-0x80000000 <= min(out) and max(out) <= _U32):
        raise invalid_call("%s holds a value that does not fit a 32-bit integer" % name)
    return [v - (1 << 32) if v > 0x7FFFFFFF else v for v in out]


def float_vector(value, count, name):
    """At least ``count`` floats of a vector or matrix argument (a D3DXVECTOR4, D3DXMATRIX,
    numpy array or sequence); the first ``count`` are returned."""
    vals = number_array(value, name)
    if len(vals) < count:
        raise TypeError("%s must hold at least %d floats (a %s), it holds %d"
                        % (name, count, "D3DXMATRIX" if count == 16 else "D3DXVECTOR4", len(vals)))
    return vals[:count]


def items(value, count, name):
    """The first ``count`` items of an array-of-structures argument (SetMatrixArray's pMatrix,
    SetVectorArray's pVector): a sequence, a numpy array of rows, or one structure (C passes a
    pointer to the first item)."""
    import ctypes
    if isinstance(value, ctypes.Structure):
        value = [value]
    if value is None or isinstance(value, (str, bytes, bytearray)) or not hasattr(value, "__len__"):
        raise TypeError("%s must be a sequence of structures, not %s" % (name, _type_name(value)))
    if len(value) < count:
        raise invalid_call("%s holds %d items; Count is %d" % (name, len(value), count))
    return [value[i] for i in range(count)]
