"""D3DX math: vectors, matrices, colours, quaternions, planes and the D3DXMath functions.

The classes derive from the C layouts in ``d3d9emu.types`` without adding fields, so a
D3DXVECTOR3 *is* a D3DVECTOR (and a D3DXCOLOR a D3DCOLORVALUE, a D3DXMATRIX a D3DMATRIX) and
goes wherever the C structure is expected, as in C++ D3DX.

Functions keep the D3DX names and argument order. ``pOut`` is filled in place and returned;
passing ``None`` allocates a new result. Every function reads all of its inputs before it
writes, so ``pOut`` may be one of the inputs (``D3DXVec3Normalize(v, v)``). Inputs may be any
of the D3DX classes, the plain C structures (``light.Direction``), or short sequences.

Numerics (docs/behaviour.md: arithmetic is IEEE float32): components are read from their float32 fields
and combined in Python floats (IEEE double); every result is rounded to float32 where it is
stored (a c_float field) or returned as a FLOAT. Scalar arguments (angles, scale factors,
aspect, zn, zf, ...) are rounded to float32 on entry, as the C ``FLOAT`` parameter would be:
a sine of a double angle visibly differs (cos(pi/2) is 6e-17 in double but -4.37e-8 for the
float angle D3DX sees), and 4/3 is not the same aspect as 4/3.0f. A single operation
(a+b, a*b, a/b, sqrt) is therefore bit-identical to float32 arithmetic; longer expressions
(dot products, matrix products) can differ from native D3DX by about one ulp, in the direction
of more accuracy. Division follows C, not Python: x/0 gives inf or NaN, never ZeroDivisionError.
No numpy on the small paths: a few float operations on ctypes fields are cheaper than building
arrays.
"""
import ctypes
import math as _m
import numbers
import operator
import struct
import sys

import numpy as np

from ..constants import D3DCOLOR_XRGB
from ..types import (D3DCOLORVALUE, D3DMATRIX, D3DVECTOR, D3DXPLANE_BASE, D3DXQUATERNION_BASE,
                     D3DXVECTOR2_BASE, D3DXVECTOR4_BASE)

def _ieee(fn):
    """A math function with C's answers where Python raises: sin(inf) and sqrt(-1) are NaN."""
    def call(x):
        try:
            return fn(x)
        except ValueError:
            return _m.nan
        except OverflowError:
            return _m.inf
    call.__name__ = fn.__name__
    return call


_sqrt = _ieee(_m.sqrt)
_sin = _ieee(_m.sin)
_cos = _ieee(_m.cos)
_tan = _ieee(_m.tan)
_INF = _m.inf
_NAN = _m.nan
_copysign = _m.copysign

_F1 = struct.Struct("f")
_F2 = struct.Struct("2f")
_F3 = struct.Struct("3f")
_F4 = struct.Struct("4f")
_F16 = struct.Struct("16f")
_IDENTITY = (1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0)


# ---------------------------------------------------------------------------------------------
# float32 and C-division helpers

def _bad_arg(value, what):
    """The TypeError for an argument of the wrong type, naming the D3DX function and the
    parameter: the parameter is the caller's local bound to ``value`` (found only on this
    error path, so the success path costs nothing)."""
    frame = sys._getframe(1)
    for _ in range(4):
        if frame is None:
            break
        code = frame.f_code
        if code.co_name.startswith("D3DX") or code.co_name in ("_new", "_set", "__init__"):
            for name in code.co_varnames[:code.co_argcount]:
                if frame.f_locals.get(name, _bad_arg) is value:
                    return TypeError("%s: %s must be %s, not %s" % (code.co_name, name, what, type(value).__name__))
        frame = frame.f_back
    return TypeError("expected %s, not %s" % (what, type(value).__name__))


def _f32(x):
    """x rounded to float32 (what a FLOAT parameter or return value holds)."""
    try:
        return _F1.unpack(_F1.pack(x))[0]
    except OverflowError:  # beyond FLT_MAX: C rounds to infinity
        return _copysign(_INF, x)
    except struct.error:
        raise _bad_arg(x, "a number (FLOAT)") from None


def _div(a, b):
    """a / b with IEEE semantics (C gives inf or NaN where Python raises)."""
    try:
        return a / b
    except ZeroDivisionError:
        if a != a or a == 0.0:
            return _NAN
        return _copysign(_INF, a) * _copysign(1.0, b)


def _recip(f):
    """1.0f / f as a FLOAT: the SDK's inline operators divide by multiplying with it."""
    return _f32(_div(1.0, float(f)))


def _pack(S, obj, vals):
    """Store floats into the leading c_float fields of a ctypes object."""
    try:
        S.pack_into(obj, 0, *vals)
    except OverflowError:  # a value beyond FLT_MAX; ctypes rounds it to inf like C does
        arr = (ctypes.c_float * len(vals)).from_buffer(obj)
        for i, v in enumerate(vals):
            arr[i] = v
    except struct.error:
        bad = next((v for v in vals if not isinstance(v, numbers.Real)), None)
        raise _bad_arg(bad, "a number (FLOAT)") from None


def _null(p):
    """A NULL pointer argument: None (the module's NULL) or a literal 0, as C code writes
    ``D3DXMatrixInverse(&out, 0, &W)``."""
    return p is None or (type(p) is int and p == 0)


def _is_scalar(s):
    return isinstance(s, (float, int)) or isinstance(s, numbers.Real)


def _norm3(x, y, z):
    """Vec3Normalize on plain floats, the result rounded to float32 as D3DX stores it."""
    n = _sqrt(x * x + y * y + z * z)
    if n == 0.0:
        return 0.0, 0.0, 0.0
    return _F3.unpack(_F3.pack(x / n, y / n, z / n))


def _coord(x, y, z, m):
    """(x, y, z, 1) × m divided by w, IEEE division."""
    tx = x * m[0] + y * m[4] + z * m[8] + m[12]
    ty = x * m[1] + y * m[5] + z * m[9] + m[13]
    tz = x * m[2] + y * m[6] + z * m[10] + m[14]
    w = x * m[3] + y * m[7] + z * m[11] + m[15]
    try:
        return tx / w, ty / w, tz / w
    except ZeroDivisionError:
        return _div(tx, w), _div(ty, w), _div(tz, w)


# ---------------------------------------------------------------------------------------------
# reading inputs: any structure with the right field names, else a sequence (whose items
# become Python floats, so numpy float32 items do not drag float32 arithmetic along)

def _xy(v):
    try:
        return v.x, v.y
    except AttributeError:
        try:
            x, y = v
            return float(x), float(y)
        except (TypeError, ValueError):
            raise _bad_arg(v, "a D3DXVECTOR2 or 2 numbers") from None


def _xyz(v):
    try:
        return v.x, v.y, v.z
    except AttributeError:
        try:
            x, y, z = v
            return float(x), float(y), float(z)
        except (TypeError, ValueError):
            raise _bad_arg(v, "a D3DXVECTOR3 or 3 numbers") from None


def _xyzw(v):
    try:
        return v.x, v.y, v.z, v.w
    except AttributeError:
        try:
            x, y, z, w = v
            return float(x), float(y), float(z), float(w)
        except (TypeError, ValueError):
            raise _bad_arg(v, "a D3DXVECTOR4/D3DXQUATERNION or 4 numbers") from None


def _rgba(c):
    try:
        return c.r, c.g, c.b, c.a
    except AttributeError:
        try:
            r, g, b, a = c
            return float(r), float(g), float(b), float(a)
        except (TypeError, ValueError):
            raise _bad_arg(c, "a D3DXCOLOR or 4 numbers") from None


def _abcd(p):
    try:
        return p.a, p.b, p.c, p.d
    except AttributeError:
        try:
            a, b, c, d = p
            return float(a), float(b), float(c), float(d)
        except (TypeError, ValueError):
            raise _bad_arg(p, "a D3DXPLANE or 4 numbers") from None


def _m16(M):
    """The 16 floats of a matrix, row by row (a D3DMATRIX, or a (4,4)/(16,) array-like)."""
    if isinstance(M, D3DMATRIX):
        return _F16.unpack_from(M)
    try:
        a = np.asarray(M, dtype=np.float32)
    except (TypeError, ValueError):
        raise _bad_arg(M, "a D3DXMATRIX or 16 numbers") from None
    if a.size != 16:
        raise _bad_arg(M, "a D3DXMATRIX or 16 numbers")
    return tuple(a.reshape(16).tolist())


# ---------------------------------------------------------------------------------------------
# writing results

# The writers of vector, quaternion, colour and plane results: fill ``out`` field by field (or a
# new instance when it is None) and return it. They run once per D3DX call, so each is a plain
# function, generated from one template rather than typed out six times.
_WRITER_TEMPLATE = """
def writer(out, {args}):
    if out is None or (type(out) is int and out == 0):
        out = {cls}.__new__({cls})
    try:
{stores}
    except (AttributeError, TypeError):
        raise _bad_arg(out, "a {cls} or None") from None
    return out
"""


def _writer(cls_name, fields):
    """The writer function of a D3DX value class (named, so it is looked up when called: the
    classes are defined below) with the given field names."""
    src = _WRITER_TEMPLATE.format(cls=cls_name, args=", ".join(fields),
                                  stores="\n".join("        out.%s = %s" % (f, f) for f in fields))
    ns = {}
    exec(compile(src, "<d3dx writer %s>" % cls_name, "exec"), globals(), ns)
    return ns["writer"]


_out2 = _writer("D3DXVECTOR2", ("x", "y"))
_out3 = _writer("D3DXVECTOR3", ("x", "y", "z"))
_out4 = _writer("D3DXVECTOR4", ("x", "y", "z", "w"))
_outq = _writer("D3DXQUATERNION", ("x", "y", "z", "w"))
_outc = _writer("D3DXCOLOR", ("r", "g", "b", "a"))
_outp = _writer("D3DXPLANE", ("a", "b", "c", "d"))


def _outm(out, vals):
    if out is None or (type(out) is int and out == 0):
        out = D3DXMATRIX.__new__(D3DXMATRIX)
    elif not isinstance(out, D3DMATRIX):
        raise _bad_arg(out, "a D3DXMATRIX or None")
    _pack(_F16, out, vals)
    return out


# ---------------------------------------------------------------------------------------------
# the value classes

class _FloatTuple:
    """What the D3DX value types share: == and != over all components, sequence access,
    repr. The arithmetic comes from _arithmetic() below.

    Subclasses set _S (a struct.Struct of their floats), _N, _NAMES and _FAMILY (the C layout
    whose instances count as the same kind of value)."""

    __hash__ = None  # mutable and compared by value
    # numpy scalars defer to our operators (2 * v with a numpy 2 would otherwise try to
    # broadcast over the structure's buffer)
    __array_ufunc__ = None

    def _init(self, args):
        """The general constructor: no arguments (zeros), all components, or one structure
        or sequence to copy."""
        n = len(args)
        if n == self._N:
            _pack(self._S, self, args)
        elif n == 1:
            a = args[0]
            if isinstance(a, ctypes.Structure):
                try:
                    vals = tuple(getattr(a, f) for f in self._NAMES)
                except AttributeError:
                    raise TypeError("cannot make a %s from a %s"
                                    % (type(self).__name__, type(a).__name__)) from None
            else:
                vals = tuple(a)
                if len(vals) != self._N:
                    raise TypeError("%s needs %d components, got %d"
                                    % (type(self).__name__, self._N, len(vals)))
            _pack(self._S, self, vals)
        elif n:
            raise TypeError("%s takes 0, 1 or %d arguments (%d given)"
                            % (type(self).__name__, self._N, n))

    def __eq__(self, o):
        if isinstance(o, self._FAMILY):
            return self._S.unpack_from(self) == self._S.unpack_from(o)
        if isinstance(o, (tuple, list)) and len(o) == self._N:
            return all(a == b for a, b in zip(self._S.unpack_from(self), o))
        return NotImplemented

    def __ne__(self, o):
        eq = self.__eq__(o)
        return eq if eq is NotImplemented else not eq

    def __iter__(self):
        return iter(self._S.unpack_from(self))

    def __len__(self):
        return self._N

    def __getitem__(self, i):
        return self._S.unpack_from(self)[i]

    def __setitem__(self, i, v):
        i = operator.index(i)
        if i < 0:
            i += self._N
        if not 0 <= i < self._N:
            raise IndexError("%s index out of range" % type(self).__name__)
        setattr(self, self._NAMES[i], v)

    def __repr__(self):
        return "%s(%s)" % (type(self).__name__,
                           ", ".join("%.9g" % v for v in self._S.unpack_from(self)))

    def __reduce__(self):
        return type(self), tuple(self)


# The arithmetic of d3dx9math.inl - component-wise + and -, * and / by a scalar (/ multiplies by
# 1.0f/f like the SDK), unary - and +, the in-place forms - written out per component count so
# each operator is a couple of struct calls and a few float operations (these run in sample
# loops). The source is generated from one template rather than typed three times.
_ARITH_TEMPLATE = """
def __init__(self, *args):
    if len(args) == {n}:
        try:
            S.pack_into(self, 0, *args)
            return
        except (OverflowError, struct.error):
            pass  # _init stores overflow as inf and reports bad types
    self._init(args)

def _new(self, {A}):
    cls = type(self)
    r = cls.__new__(cls)
    try:
        S.pack_into(r, 0, {A})
    except OverflowError:
        _pack(S, r, ({A},))
    return r

def _set(self, {A}):
    try:
        S.pack_into(self, 0, {A})
    except OverflowError:
        _pack(S, self, ({A},))
    return self

def __add__(self, o):
    if not isinstance(o, self._FAMILY):
        return NotImplemented
    {A} = S.unpack_from(self)
    {B} = S.unpack_from(o)
    return self._new({ADD})

__radd__ = __add__

def __sub__(self, o):
    if not isinstance(o, self._FAMILY):
        return NotImplemented
    {A} = S.unpack_from(self)
    {B} = S.unpack_from(o)
    return self._new({SUB})

def __rsub__(self, o):
    if not isinstance(o, self._FAMILY):
        return NotImplemented
    {A} = S.unpack_from(o)
    {B} = S.unpack_from(self)
    return self._new({SUB})

def __mul__(self, s):
    if not (type(s) is float or _is_scalar(s)):
        return NotImplemented
    s = _f32(s)
    {A} = S.unpack_from(self)
    return self._new({MUL})

__rmul__ = __mul__

def __truediv__(self, s):
    if not (type(s) is float or _is_scalar(s)):
        return NotImplemented
    s = _recip(s)
    {A} = S.unpack_from(self)
    return self._new({MUL})

def __iadd__(self, o):
    if not isinstance(o, self._FAMILY):
        return NotImplemented
    {A} = S.unpack_from(self)
    {B} = S.unpack_from(o)
    return self._set({ADD})

def __isub__(self, o):
    if not isinstance(o, self._FAMILY):
        return NotImplemented
    {A} = S.unpack_from(self)
    {B} = S.unpack_from(o)
    return self._set({SUB})

def __imul__(self, s):
    if not (type(s) is float or _is_scalar(s)):
        return NotImplemented
    s = _f32(s)
    {A} = S.unpack_from(self)
    return self._set({MUL})

def __itruediv__(self, s):
    if not (type(s) is float or _is_scalar(s)):
        return NotImplemented
    s = _recip(s)
    {A} = S.unpack_from(self)
    return self._set({MUL})

def __neg__(self):
    {A} = S.unpack_from(self)
    return self._new({NEG})

def __pos__(self):
    return self._new(*S.unpack_from(self))
"""


def _arithmetic(n):
    """A _FloatTuple subclass with the arithmetic for n float components."""
    a = ["a%d" % i for i in range(n)]
    b = ["b%d" % i for i in range(n)]
    src = _ARITH_TEMPLATE.format(
        n=n, A=", ".join(a), B=", ".join(b),
        ADD=", ".join("%s + %s" % t for t in zip(a, b)),
        SUB=", ".join("%s - %s" % t for t in zip(a, b)),
        MUL=", ".join("%s * s" % x for x in a),
        NEG=", ".join("-%s" % x for x in a))
    ns = {"S": struct.Struct("%df" % n), "struct": struct, "_pack": _pack, "_f32": _f32,
          "_recip": _recip, "_is_scalar": _is_scalar}
    exec(compile(src, "<d3dx arithmetic %d>" % n, "exec"), ns)
    body = {k: ns[k] for k in ("__init__", "_new", "_set", "__add__", "__radd__", "__sub__",
                               "__rsub__", "__mul__", "__rmul__", "__truediv__", "__iadd__",
                               "__isub__", "__imul__", "__itruediv__", "__neg__", "__pos__")}
    return type("_Arithmetic%d" % n, (_FloatTuple,), body)


_Arithmetic2 = _arithmetic(2)
_Arithmetic3 = _arithmetic(3)
_Arithmetic4 = _arithmetic(4)


class D3DXVECTOR2(_Arithmetic2, D3DXVECTOR2_BASE):
    """D3DXVECTOR2(), D3DXVECTOR2(x, y), D3DXVECTOR2(v or sequence)."""
    _S, _N, _NAMES, _FAMILY = _F2, 2, ("x", "y"), D3DXVECTOR2_BASE
    # all fields are floats: skip types.Structure's (slow) conversion hook
    __setattr__ = ctypes.Structure.__setattr__


class D3DXVECTOR3(_Arithmetic3, D3DVECTOR):
    """D3DXVECTOR3(), D3DXVECTOR3(x, y, z), D3DXVECTOR3(D3DVECTOR or sequence)."""
    _S, _N, _NAMES, _FAMILY = _F3, 3, ("x", "y", "z"), D3DVECTOR
    __setattr__ = ctypes.Structure.__setattr__


class D3DXVECTOR4(_Arithmetic4, D3DXVECTOR4_BASE):
    """D3DXVECTOR4(), D3DXVECTOR4(x, y, z, w), D3DXVECTOR4(v or sequence),
    D3DXVECTOR4(D3DVECTOR xyz, w)."""
    _S, _N, _NAMES, _FAMILY = _F4, 4, ("x", "y", "z", "w"), D3DXVECTOR4_BASE
    __setattr__ = ctypes.Structure.__setattr__

    def __init__(self, *args):
        if len(args) == 2:  # C++ D3DXVECTOR4(CONST D3DVECTOR& xyz, FLOAT w)
            x, y, z = _xyz(args[0])
            _pack(_F4, self, (x, y, z, args[1]))
        else:
            _Arithmetic4.__init__(self, *args)


class D3DXQUATERNION(_Arithmetic4, D3DXQUATERNION_BASE):
    """D3DXQUATERNION(), D3DXQUATERNION(x, y, z, w), D3DXQUATERNION(q or sequence).
    ``q1 * q2`` is D3DXQuaternionMultiply(q1, q2): rotation q1 followed by q2."""
    _S, _N, _NAMES, _FAMILY = _F4, 4, ("x", "y", "z", "w"), D3DXQUATERNION_BASE
    __setattr__ = ctypes.Structure.__setattr__

    def __mul__(self, o):
        if isinstance(o, D3DXQUATERNION_BASE):
            return D3DXQuaternionMultiply(type(self).__new__(type(self)), self, o)
        return _Arithmetic4.__mul__(self, o)

    def __rmul__(self, o):
        if isinstance(o, D3DXQUATERNION_BASE):  # a plain D3DXQUATERNION_BASE on the left
            return D3DXQuaternionMultiply(None, o, self)
        return _Arithmetic4.__mul__(self, o)

    def __imul__(self, o):
        if isinstance(o, D3DXQUATERNION_BASE):
            return D3DXQuaternionMultiply(self, self, o)
        return _Arithmetic4.__imul__(self, o)


class D3DXPLANE(_Arithmetic4, D3DXPLANE_BASE):
    """D3DXPLANE(), D3DXPLANE(a, b, c, d), D3DXPLANE(p or sequence): a·x + b·y + c·z + d = 0."""
    _S, _N, _NAMES, _FAMILY = _F4, 4, ("a", "b", "c", "d"), D3DXPLANE_BASE
    __setattr__ = ctypes.Structure.__setattr__

    # D3DXPLANE has unary +/-, * and / by a scalar and ==, but no plane + plane
    def _no_sum(self, o):
        return NotImplemented

    __add__ = __radd__ = __sub__ = __rsub__ = __iadd__ = __isub__ = _no_sum


_INV255 = _f32(1.0 / 255.0)


def _unorm8x4(r, g, b, a):
    """docs/behaviour.md §5.2 operator DWORD: per channel x >= 1 -> 0xFF, x <= 0 -> 0, else
    (DWORD)(x*255 + 0.5), the multiply and the add each rounded to float32. Clamping to
    [0, 1] first gives the same bytes (1 -> 255.5 -> 255, 0 -> 0.5 -> 0) and keeps NaN at 0."""
    r = 0.0 if not r > 0.0 else (1.0 if r > 1.0 else r)
    g = 0.0 if not g > 0.0 else (1.0 if g > 1.0 else g)
    b = 0.0 if not b > 0.0 else (1.0 if b > 1.0 else b)
    a = 0.0 if not a > 0.0 else (1.0 if a > 1.0 else a)
    r, g, b, a = _F4.unpack(_F4.pack(r * 255.0, g * 255.0, b * 255.0, a * 255.0))
    r, g, b, a = _F4.unpack(_F4.pack(r + 0.5, g + 0.5, b + 0.5, a + 0.5))
    return (int(a) << 24) | (int(r) << 16) | (int(g) << 8) | int(b)


class D3DXCOLOR(_Arithmetic4, D3DCOLORVALUE):
    """D3DXCOLOR(), D3DXCOLOR(dword ARGB), D3DXCOLOR(r, g, b, a), D3DXCOLOR(D3DCOLORVALUE),
    D3DXCOLOR(sequence of 4 floats).

    ``int(c)`` (and ``operator.index``) is C++'s ``operator DWORD``, so a D3DXCOLOR goes
    wherever a D3DCOLOR is expected: vertex fields, Clear, D3DRS_AMBIENT (docs/behaviour.md §5.2)."""
    _S, _N, _NAMES, _FAMILY = _F4, 4, ("r", "g", "b", "a"), D3DCOLORVALUE
    __setattr__ = ctypes.Structure.__setattr__

    def __init__(self, *args):
        if len(args) == 1 and not isinstance(args[0], ctypes.Structure) \
                and hasattr(type(args[0]), "__index__"):
            # docs/behaviour.md §5.2: each byte times the float constant 1/255
            c = operator.index(args[0]) & 0xFFFFFFFF
            _pack(_F4, self, (((c >> 16) & 0xFF) * _INV255, ((c >> 8) & 0xFF) * _INV255,
                              (c & 0xFF) * _INV255, ((c >> 24) & 0xFF) * _INV255))
        elif len(args) == 1 and isinstance(args[0], float):
            raise TypeError("D3DXCOLOR(float) is ambiguous: give a DWORD or four floats")
        else:
            _Arithmetic4.__init__(self, *args)

    def __index__(self):
        return _unorm8x4(*_F4.unpack_from(self))

    __int__ = __index__


def _matrix_field(i):
    """_11.._44 read straight from the buffer (faster than m[i][j], which builds rows)."""
    off = 4 * i

    def fget(self):
        return _F1.unpack_from(self, off)[0]

    def fset(self, v):
        try:
            _F1.pack_into(self, off, v)
        except OverflowError:
            self.m[i // 4][i % 4] = v
    return property(fget, fset)


class D3DXMATRIX(D3DMATRIX):
    """D3DXMATRIX() (zeros), D3DXMATRIX(_11, _12, ..., _44), D3DXMATRIX(D3DMATRIX),
    D3DXMATRIX(sequence of 16 floats or a (4, 4) array).

    ``A * B`` is D3DXMatrixMultiply (row vectors: A applies first); ``M(i, j)`` is C++'s
    operator()(row, col); ``M.numpy()`` is a writable zero-copy (4, 4) float32 view."""
    __setattr__ = ctypes.Structure.__setattr__
    __hash__ = None
    __array_ufunc__ = None  # numpy scalars defer to our operators

    def __init__(self, *args):
        n = len(args)
        if n == 16:
            _pack(_F16, self, args)
        elif n == 1:
            _pack(_F16, self, _m16(args[0]))
        elif n:
            raise TypeError("D3DXMATRIX takes 0, 1 or 16 arguments (%d given)" % n)
        # C++ leaves a default-constructed matrix uninitialised; ctypes memory starts zeroed

    def _make(self, vals):
        r = D3DXMATRIX.__new__(D3DXMATRIX)
        _pack(_F16, r, vals)
        return r

    def __call__(self, row, col):
        if not (0 <= row < 4 and 0 <= col < 4):
            raise IndexError("D3DXMATRIX(%r, %r): row and column are 0..3" % (row, col))
        return _F1.unpack_from(self, 16 * row + 4 * col)[0]

    def numpy(self):
        """A (4, 4) float32 numpy view of this matrix's memory (writes go to the matrix)."""
        return np.frombuffer(self, dtype=np.float32).reshape(4, 4)

    def __mul__(self, o):
        if isinstance(o, D3DMATRIX):
            return D3DXMatrixMultiply(None, self, o)
        if not _is_scalar(o):
            return NotImplemented
        s = _f32(o)
        return self._make(tuple(v * s for v in _F16.unpack_from(self)))

    def __rmul__(self, o):
        if isinstance(o, D3DMATRIX):  # a plain D3DMATRIX on the left
            return D3DXMatrixMultiply(None, o, self)
        if not _is_scalar(o):
            return NotImplemented
        s = _f32(o)
        return self._make(tuple(v * s for v in _F16.unpack_from(self)))

    def __imul__(self, o):
        if isinstance(o, D3DMATRIX):
            return D3DXMatrixMultiply(self, self, o)
        if not _is_scalar(o):
            return NotImplemented
        s = _f32(o)
        _pack(_F16, self, tuple(v * s for v in _F16.unpack_from(self)))
        return self

    def __truediv__(self, o):
        if not _is_scalar(o):
            return NotImplemented
        inv = _recip(o)
        return self._make(tuple(v * inv for v in _F16.unpack_from(self)))

    def __itruediv__(self, o):
        if not _is_scalar(o):
            return NotImplemented
        inv = _recip(o)
        _pack(_F16, self, tuple(v * inv for v in _F16.unpack_from(self)))
        return self

    def __add__(self, o):
        if not isinstance(o, D3DMATRIX):
            return NotImplemented
        return self._make(tuple(map(operator.add, _F16.unpack_from(self), _F16.unpack_from(o))))

    __radd__ = __add__

    def __sub__(self, o):
        if not isinstance(o, D3DMATRIX):
            return NotImplemented
        return self._make(tuple(map(operator.sub, _F16.unpack_from(self), _F16.unpack_from(o))))

    def __rsub__(self, o):
        if not isinstance(o, D3DMATRIX):
            return NotImplemented
        return self._make(tuple(map(operator.sub, _F16.unpack_from(o), _F16.unpack_from(self))))

    def __iadd__(self, o):
        if not isinstance(o, D3DMATRIX):
            return NotImplemented
        _pack(_F16, self, tuple(map(operator.add, _F16.unpack_from(self), _F16.unpack_from(o))))
        return self

    def __isub__(self, o):
        if not isinstance(o, D3DMATRIX):
            return NotImplemented
        _pack(_F16, self, tuple(map(operator.sub, _F16.unpack_from(self), _F16.unpack_from(o))))
        return self

    def __neg__(self):
        return self._make(tuple(-v for v in _F16.unpack_from(self)))

    def __pos__(self):
        return self._make(_F16.unpack_from(self))

    def __eq__(self, o):
        if isinstance(o, D3DMATRIX):
            return _F16.unpack_from(self) == _F16.unpack_from(o)
        return NotImplemented

    def __ne__(self, o):
        eq = self.__eq__(o)
        return eq if eq is NotImplemented else not eq

    def __repr__(self):
        v = _F16.unpack_from(self)
        rows = (", ".join("%.9g" % x for x in v[r:r + 4]) for r in range(0, 16, 4))
        return "D3DXMATRIX(%s)" % ",\n           ".join(rows)

    def __reduce__(self):
        return D3DXMATRIX, _F16.unpack_from(self)


for _i in range(16):
    setattr(D3DXMATRIX, "_%d%d" % (_i // 4 + 1, _i % 4 + 1), _matrix_field(_i))
del _i


# ---------------------------------------------------------------------------------------------
# constants (docs/behaviour.md §1.1)

D3DX_PI = _f32(3.141592654)
D3DX_1BYPI = _f32(0.318309886)
_DEG2RAD = _f32(D3DX_PI / _f32(180.0))   # the macro's D3DX_PI / 180.0f, a float constant
_RAD2DEG = _f32(_f32(180.0) / D3DX_PI)


# The colour-and-lighting lecture spells D3DCOLOR_XRGB this way in
# "const D3DXCOLOR WHITE(D3DXCOLOR_XRGB(255, 255, 255));" - not an SDK name, kept so that
# line ports verbatim.
D3DXCOLOR_XRGB = D3DCOLOR_XRGB


def D3DXToRadian(degree):
    return _f32(_f32(degree) * _DEG2RAD)


def D3DXToDegree(radian):
    return _f32(_f32(radian) * _RAD2DEG)


# ---------------------------------------------------------------------------------------------
# 2D vectors

def D3DXVec2Add(pOut, pV1, pV2):
    ax, ay = _xy(pV1)
    bx, by = _xy(pV2)
    return _out2(pOut, ax + bx, ay + by)


def D3DXVec2Subtract(pOut, pV1, pV2):
    ax, ay = _xy(pV1)
    bx, by = _xy(pV2)
    return _out2(pOut, ax - bx, ay - by)


def D3DXVec2Scale(pOut, pV, s):
    s = _f32(s)
    x, y = _xy(pV)
    return _out2(pOut, x * s, y * s)


def D3DXVec2Dot(pV1, pV2):
    ax, ay = _xy(pV1)
    bx, by = _xy(pV2)
    return _f32(ax * bx + ay * by)


def D3DXVec2CCW(pV1, pV2):
    """z of the 3D cross product: positive when pV2 is counter-clockwise of pV1."""
    ax, ay = _xy(pV1)
    bx, by = _xy(pV2)
    return _f32(ax * by - ay * bx)


def D3DXVec2LengthSq(pV):
    x, y = _xy(pV)
    return _f32(x * x + y * y)


def D3DXVec2Length(pV):
    x, y = _xy(pV)
    return _f32(_sqrt(x * x + y * y))


def D3DXVec2Normalize(pOut, pV):
    x, y = _xy(pV)
    n = _sqrt(x * x + y * y)
    if n == 0.0:  # docs/behaviour.md §1.1: zero length gives zeros, not NaN
        return _out2(pOut, 0.0, 0.0)
    return _out2(pOut, x / n, y / n)


def D3DXVec2Lerp(pOut, pV1, pV2, s):
    s = _f32(s)
    ax, ay = _xy(pV1)
    bx, by = _xy(pV2)
    return _out2(pOut, ax + s * (bx - ax), ay + s * (by - ay))


def D3DXVec2Minimize(pOut, pV1, pV2):
    ax, ay = _xy(pV1)
    bx, by = _xy(pV2)
    return _out2(pOut, ax if ax < bx else bx, ay if ay < by else by)


def D3DXVec2Maximize(pOut, pV1, pV2):
    ax, ay = _xy(pV1)
    bx, by = _xy(pV2)
    return _out2(pOut, ax if ax > bx else bx, ay if ay > by else by)


def D3DXVec2Transform(pOut, pV, pM):
    """(x, y, 0, 1) × M as a D3DXVECTOR4."""
    x, y = _xy(pV)
    m = _m16(pM)
    return _out4(pOut, x * m[0] + y * m[4] + m[12], x * m[1] + y * m[5] + m[13],
                 x * m[2] + y * m[6] + m[14], x * m[3] + y * m[7] + m[15])


def D3DXVec2TransformCoord(pOut, pV, pM):
    """(x, y, 0, 1) × M, divided by its w."""
    x, y = _xy(pV)
    m = _m16(pM)
    w = x * m[3] + y * m[7] + m[15]
    return _out2(pOut, _div(x * m[0] + y * m[4] + m[12], w), _div(x * m[1] + y * m[5] + m[13], w))


def D3DXVec2TransformNormal(pOut, pV, pM):
    """(x, y, 0, 0) × M: no translation."""
    x, y = _xy(pV)
    m = _m16(pM)
    return _out2(pOut, x * m[0] + y * m[4], x * m[1] + y * m[5])


# ---------------------------------------------------------------------------------------------
# 3D vectors (docs/behaviour.md §1.1)

def D3DXVec3Add(pOut, pV1, pV2):
    ax, ay, az = _xyz(pV1)
    bx, by, bz = _xyz(pV2)
    return _out3(pOut, ax + bx, ay + by, az + bz)


def D3DXVec3Subtract(pOut, pV1, pV2):
    ax, ay, az = _xyz(pV1)
    bx, by, bz = _xyz(pV2)
    return _out3(pOut, ax - bx, ay - by, az - bz)


def D3DXVec3Scale(pOut, pV, s):
    s = _f32(s)
    x, y, z = _xyz(pV)
    return _out3(pOut, x * s, y * s, z * s)


def D3DXVec3Dot(pV1, pV2):
    ax, ay, az = _xyz(pV1)
    bx, by, bz = _xyz(pV2)
    return _f32(ax * bx + ay * by + az * bz)


def D3DXVec3Cross(pOut, pV1, pV2):
    ax, ay, az = _xyz(pV1)
    bx, by, bz = _xyz(pV2)
    return _out3(pOut, ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx)


def D3DXVec3LengthSq(pV):
    x, y, z = _xyz(pV)
    return _f32(x * x + y * y + z * z)


def D3DXVec3Length(pV):
    x, y, z = _xyz(pV)
    return _f32(_sqrt(x * x + y * y + z * z))


def D3DXVec3Normalize(pOut, pV):
    x, y, z = _xyz(pV)
    n = _sqrt(x * x + y * y + z * z)
    if n == 0.0:  # docs/behaviour.md §1.1: zero length gives (0, 0, 0), not NaN
        return _out3(pOut, 0.0, 0.0, 0.0)
    return _out3(pOut, x / n, y / n, z / n)


def D3DXVec3Lerp(pOut, pV1, pV2, s):
    s = _f32(s)
    ax, ay, az = _xyz(pV1)
    bx, by, bz = _xyz(pV2)
    return _out3(pOut, ax + s * (bx - ax), ay + s * (by - ay), az + s * (bz - az))


def D3DXVec3Minimize(pOut, pV1, pV2):
    ax, ay, az = _xyz(pV1)
    bx, by, bz = _xyz(pV2)
    return _out3(pOut, ax if ax < bx else bx, ay if ay < by else by, az if az < bz else bz)


def D3DXVec3Maximize(pOut, pV1, pV2):
    ax, ay, az = _xyz(pV1)
    bx, by, bz = _xyz(pV2)
    return _out3(pOut, ax if ax > bx else bx, ay if ay > by else by, az if az > bz else bz)


def D3DXVec3Transform(pOut, pV, pM):
    """docs/behaviour.md §1.1: (x, y, z, 1) × M as a D3DXVECTOR4."""
    x, y, z = _xyz(pV)
    m = _m16(pM)
    return _out4(pOut, x * m[0] + y * m[4] + z * m[8] + m[12],
                 x * m[1] + y * m[5] + z * m[9] + m[13],
                 x * m[2] + y * m[6] + z * m[10] + m[14],
                 x * m[3] + y * m[7] + z * m[11] + m[15])


def D3DXVec3TransformCoord(pOut, pV, pM):
    """docs/behaviour.md §1.1: (x, y, z, 1) × M divided by its w. w == 0 gives inf/NaN like current Wine."""
    x, y, z = _xyz(pV)
    return _out3(pOut, *_coord(x, y, z, _m16(pM)))


def D3DXVec3TransformNormal(pOut, pV, pM):
    """docs/behaviour.md §1.1: (x, y, z, 0) × M - the upper 3×3 only, no inverse-transpose."""
    x, y, z = _xyz(pV)
    m = _m16(pM)
    return _out3(pOut, x * m[0] + y * m[4] + z * m[8], x * m[1] + y * m[5] + z * m[9],
                 x * m[2] + y * m[6] + z * m[10])


def _wvp(pProjection, pView, pWorld):
    """World × View × Projection with NULL standing for the identity."""
    m = _IDENTITY
    for M in (pWorld, pView, pProjection):
        if not _null(M):
            m = _mul16(m, _m16(M))
    return m


def D3DXVec3Project(pOut, pV, pViewport, pProjection, pView, pWorld):
    """docs/behaviour.md §1.1: object space to screen space through W×V×P and the viewport (NULL matrices
    are the identity; with a NULL viewport the result is the normalized device coordinate)."""
    x, y, z = _xyz(pV)
    x, y, z = _coord(x, y, z, _wvp(pProjection, pView, pWorld))
    if not _null(pViewport):
        vp = pViewport
        x = vp.X + (1.0 + x) * vp.Width / 2.0
        y = vp.Y + (1.0 - y) * vp.Height / 2.0
        z = vp.MinZ + z * (vp.MaxZ - vp.MinZ)
    return _out3(pOut, x, y, z)


def D3DXVec3Unproject(pOut, pV, pViewport, pProjection, pView, pWorld):
    """The inverse of D3DXVec3Project. Returns None (pOut untouched) when W×V×P is singular."""
    inv = _inverse16(_wvp(pProjection, pView, pWorld))
    if inv is None:
        return None
    x, y, z = _xyz(pV)
    if not _null(pViewport):
        vp = pViewport
        x = _div(2.0 * (x - vp.X), vp.Width) - 1.0
        y = 1.0 - _div(2.0 * (y - vp.Y), vp.Height)
        z = _div(z - vp.MinZ, vp.MaxZ - vp.MinZ)
    return _out3(pOut, *_coord(x, y, z, inv[0]))


# ---------------------------------------------------------------------------------------------
# 4D vectors

def D3DXVec4Add(pOut, pV1, pV2):
    ax, ay, az, aw = _xyzw(pV1)
    bx, by, bz, bw = _xyzw(pV2)
    return _out4(pOut, ax + bx, ay + by, az + bz, aw + bw)


def D3DXVec4Subtract(pOut, pV1, pV2):
    ax, ay, az, aw = _xyzw(pV1)
    bx, by, bz, bw = _xyzw(pV2)
    return _out4(pOut, ax - bx, ay - by, az - bz, aw - bw)


def D3DXVec4Scale(pOut, pV, s):
    s = _f32(s)
    x, y, z, w = _xyzw(pV)
    return _out4(pOut, x * s, y * s, z * s, w * s)


def D3DXVec4Dot(pV1, pV2):
    ax, ay, az, aw = _xyzw(pV1)
    bx, by, bz, bw = _xyzw(pV2)
    return _f32(ax * bx + ay * by + az * bz + aw * bw)


def D3DXVec4LengthSq(pV):
    x, y, z, w = _xyzw(pV)
    return _f32(x * x + y * y + z * z + w * w)


def D3DXVec4Length(pV):
    x, y, z, w = _xyzw(pV)
    return _f32(_sqrt(x * x + y * y + z * z + w * w))


def D3DXVec4Normalize(pOut, pV):
    x, y, z, w = _xyzw(pV)
    n = _sqrt(x * x + y * y + z * z + w * w)
    if n == 0.0:  # as Vec3Normalize (docs/behaviour.md §1.1): zeros, not NaN
        return _out4(pOut, 0.0, 0.0, 0.0, 0.0)
    return _out4(pOut, x / n, y / n, z / n, w / n)


def D3DXVec4Lerp(pOut, pV1, pV2, s):
    s = _f32(s)
    ax, ay, az, aw = _xyzw(pV1)
    bx, by, bz, bw = _xyzw(pV2)
    return _out4(pOut, ax + s * (bx - ax), ay + s * (by - ay), az + s * (bz - az),
                 aw + s * (bw - aw))


def D3DXVec4Minimize(pOut, pV1, pV2):
    ax, ay, az, aw = _xyzw(pV1)
    bx, by, bz, bw = _xyzw(pV2)
    return _out4(pOut, ax if ax < bx else bx, ay if ay < by else by, az if az < bz else bz,
                 aw if aw < bw else bw)


def D3DXVec4Maximize(pOut, pV1, pV2):
    ax, ay, az, aw = _xyzw(pV1)
    bx, by, bz, bw = _xyzw(pV2)
    return _out4(pOut, ax if ax > bx else bx, ay if ay > by else by, az if az > bz else bz,
                 aw if aw > bw else bw)


def D3DXVec4Transform(pOut, pV, pM):
    """(x, y, z, w) × M."""
    x, y, z, w = _xyzw(pV)
    m = _m16(pM)
    return _out4(pOut, x * m[0] + y * m[4] + z * m[8] + w * m[12],
                 x * m[1] + y * m[5] + z * m[9] + w * m[13],
                 x * m[2] + y * m[6] + z * m[10] + w * m[14],
                 x * m[3] + y * m[7] + z * m[11] + w * m[15])


# Hermite, Catmull-Rom and barycentric blends, for every vector size. The weights are the
# documented ones (D3DXVec3Hermite, D3DXVec3CatmullRom, D3DXVec3BaryCentric pages).

def _hermite(read, write, pOut, pV1, pT1, pV2, pT2, s):
    s2 = s * s
    s3 = s2 * s
    h1 = 2.0 * s3 - 3.0 * s2 + 1.0
    h2 = s3 - 2.0 * s2 + s
    h3 = -2.0 * s3 + 3.0 * s2
    h4 = s3 - s2
    return write(pOut, *(h1 * a + h2 * b + h3 * c + h4 * d
                         for a, b, c, d in zip(read(pV1), read(pT1), read(pV2), read(pT2))))


def _catmull_rom(read, write, pOut, pV0, pV1, pV2, pV3, s):
    s2 = s * s
    s3 = s2 * s
    return write(pOut, *(0.5 * (2.0 * b + (c - a) * s + (2.0 * a - 5.0 * b + 4.0 * c - d) * s2
                                + (3.0 * b - a - 3.0 * c + d) * s3)
                         for a, b, c, d in zip(read(pV0), read(pV1), read(pV2), read(pV3))))


def _barycentric(read, write, pOut, pV1, pV2, pV3, f, g):
    return write(pOut, *(a + f * (b - a) + g * (c - a)
                         for a, b, c in zip(read(pV1), read(pV2), read(pV3))))


def D3DXVec2Hermite(pOut, pV1, pT1, pV2, pT2, s):
    s = _f32(s)
    return _hermite(_xy, _out2, pOut, pV1, pT1, pV2, pT2, s)


def D3DXVec3Hermite(pOut, pV1, pT1, pV2, pT2, s):
    s = _f32(s)
    return _hermite(_xyz, _out3, pOut, pV1, pT1, pV2, pT2, s)


def D3DXVec4Hermite(pOut, pV1, pT1, pV2, pT2, s):
    s = _f32(s)
    return _hermite(_xyzw, _out4, pOut, pV1, pT1, pV2, pT2, s)


def D3DXVec2CatmullRom(pOut, pV0, pV1, pV2, pV3, s):
    s = _f32(s)
    return _catmull_rom(_xy, _out2, pOut, pV0, pV1, pV2, pV3, s)


def D3DXVec3CatmullRom(pOut, pV0, pV1, pV2, pV3, s):
    s = _f32(s)
    return _catmull_rom(_xyz, _out3, pOut, pV0, pV1, pV2, pV3, s)


def D3DXVec4CatmullRom(pOut, pV0, pV1, pV2, pV3, s):
    s = _f32(s)
    return _catmull_rom(_xyzw, _out4, pOut, pV0, pV1, pV2, pV3, s)


def D3DXVec2BaryCentric(pOut, pV1, pV2, pV3, f, g):
    f, g = _f32(f), _f32(g)
    return _barycentric(_xy, _out2, pOut, pV1, pV2, pV3, f, g)


def D3DXVec3BaryCentric(pOut, pV1, pV2, pV3, f, g):
    f, g = _f32(f), _f32(g)
    return _barycentric(_xyz, _out3, pOut, pV1, pV2, pV3, f, g)


def D3DXVec4BaryCentric(pOut, pV1, pV2, pV3, f, g):
    f, g = _f32(f), _f32(g)
    return _barycentric(_xyzw, _out4, pOut, pV1, pV2, pV3, f, g)


# ---------------------------------------------------------------------------------------------
# matrices (docs/behaviour.md §1.2)

def _mul16(a, b):
    """Row-major 4×4 product a × b of two 16-tuples."""
    (a00, a01, a02, a03, a10, a11, a12, a13,
     a20, a21, a22, a23, a30, a31, a32, a33) = a
    (b00, b01, b02, b03, b10, b11, b12, b13,
     b20, b21, b22, b23, b30, b31, b32, b33) = b
    return (a00 * b00 + a01 * b10 + a02 * b20 + a03 * b30,
            a00 * b01 + a01 * b11 + a02 * b21 + a03 * b31,
            a00 * b02 + a01 * b12 + a02 * b22 + a03 * b32,
            a00 * b03 + a01 * b13 + a02 * b23 + a03 * b33,
            a10 * b00 + a11 * b10 + a12 * b20 + a13 * b30,
            a10 * b01 + a11 * b11 + a12 * b21 + a13 * b31,
            a10 * b02 + a11 * b12 + a12 * b22 + a13 * b32,
            a10 * b03 + a11 * b13 + a12 * b23 + a13 * b33,
            a20 * b00 + a21 * b10 + a22 * b20 + a23 * b30,
            a20 * b01 + a21 * b11 + a22 * b21 + a23 * b31,
            a20 * b02 + a21 * b12 + a22 * b22 + a23 * b32,
            a20 * b03 + a21 * b13 + a22 * b23 + a23 * b33,
            a30 * b00 + a31 * b10 + a32 * b20 + a33 * b30,
            a30 * b01 + a31 * b11 + a32 * b21 + a33 * b31,
            a30 * b02 + a31 * b12 + a32 * b22 + a33 * b32,
            a30 * b03 + a31 * b13 + a32 * b23 + a33 * b33)


def _transpose16(m):
    return (m[0], m[4], m[8], m[12], m[1], m[5], m[9], m[13],
            m[2], m[6], m[10], m[14], m[3], m[7], m[11], m[15])


def _minors(m):
    """The 2×2 determinants of rows 0-1 (s) and rows 2-3 (c) used by det and inverse."""
    (a00, a01, a02, a03, a10, a11, a12, a13,
     a20, a21, a22, a23, a30, a31, a32, a33) = m
    s = (a00 * a11 - a10 * a01, a00 * a12 - a10 * a02, a00 * a13 - a10 * a03,
         a01 * a12 - a11 * a02, a01 * a13 - a11 * a03, a02 * a13 - a12 * a03)
    c = (a20 * a31 - a30 * a21, a20 * a32 - a30 * a22, a20 * a33 - a30 * a23,
         a21 * a32 - a31 * a22, a21 * a33 - a31 * a23, a22 * a33 - a32 * a23)
    return s, c


def _det16(m):
    s, c = _minors(m)
    # Laplace expansion by complementary 2×2 minors of rows (0, 1) and (2, 3)
    return s[0] * c[5] - s[1] * c[4] + s[2] * c[3] + s[3] * c[2] - s[4] * c[1] + s[5] * c[0]


def _inverse16(m):
    """(inverse 16-tuple, float32 determinant), or None when the float32 det is exactly 0."""
    (a00, a01, a02, a03, a10, a11, a12, a13,
     a20, a21, a22, a23, a30, a31, a32, a33) = m
    (s0, s1, s2, s3, s4, s5), (c0, c1, c2, c3, c4, c5) = _minors(m)
    det = s0 * c5 - s1 * c4 + s2 * c3 + s3 * c2 - s4 * c1 + s5 * c0
    det32 = _f32(det)
    if det32 == 0.0:  # docs/behaviour.md §1.2: exact zero -> NULL, nothing written
        return None
    k = 1.0 / det
    return ((a11 * c5 - a12 * c4 + a13 * c3) * k,
            (-a01 * c5 + a02 * c4 - a03 * c3) * k,
            (a31 * s5 - a32 * s4 + a33 * s3) * k,
            (-a21 * s5 + a22 * s4 - a23 * s3) * k,
            (-a10 * c5 + a12 * c2 - a13 * c1) * k,
            (a00 * c5 - a02 * c2 + a03 * c1) * k,
            (-a30 * s5 + a32 * s2 - a33 * s1) * k,
            (a20 * s5 - a22 * s2 + a23 * s1) * k,
            (a10 * c4 - a11 * c2 + a13 * c0) * k,
            (-a00 * c4 + a01 * c2 - a03 * c0) * k,
            (a30 * s4 - a31 * s2 + a33 * s0) * k,
            (-a20 * s4 + a21 * s2 - a23 * s0) * k,
            (-a10 * c3 + a11 * c1 - a12 * c0) * k,
            (a00 * c3 - a01 * c1 + a02 * c0) * k,
            (-a30 * s3 + a31 * s1 - a32 * s0) * k,
            (a20 * s3 - a21 * s1 + a22 * s0) * k), det32


def D3DXMatrixIdentity(pOut):
    return _outm(pOut, _IDENTITY)


def D3DXMatrixIsIdentity(pM):
    """Exact comparison with the identity, as the SDK's inline function."""
    return _m16(pM) == _IDENTITY


def D3DXMatrixMultiply(pOut, pM1, pM2):
    """docs/behaviour.md §1.2: out = M1 × M2 (apply M1, then M2). Safe when pOut is M1 or M2."""
    return _outm(pOut, _mul16(_m16(pM1), _m16(pM2)))


def D3DXMatrixMultiplyTranspose(pOut, pM1, pM2):
    """transpose(M1 × M2), the layout shader constants want."""
    return _outm(pOut, _transpose16(_mul16(_m16(pM1), _m16(pM2))))


def D3DXMatrixTranspose(pOut, pM):
    return _outm(pOut, _transpose16(_m16(pM)))


def D3DXMatrixDeterminant(pM):
    return _f32(_det16(_m16(pM)))


def D3DXMatrixInverse(pOut, pDeterminant, pM):
    """docs/behaviour.md §1.2: the full 4×4 inverse. pDeterminant is NULL (None or 0) or something the
    determinant is written into: a ctypes c_float (``.value``) or a one-element list/array.
    A singular matrix (float32 determinant exactly 0) returns None and writes nothing."""
    r = _inverse16(_m16(pM))
    if r is None:
        return None
    inv, det = r
    if not _null(pDeterminant):
        if isinstance(pDeterminant, ctypes._SimpleCData):
            pDeterminant.value = det
        else:
            try:
                pDeterminant[0] = det
            except (TypeError, IndexError, ValueError):
                raise TypeError("D3DXMatrixInverse: pDeterminant must be None, a c_float or a one-element "
                                "list/array, not %s" % type(pDeterminant).__name__) from None
    return _outm(pOut, inv)


def D3DXMatrixTranslation(pOut, x, y, z):
    return _outm(pOut, (1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0,
                        x, y, z, 1.0))


def D3DXMatrixScaling(pOut, sx, sy, sz):
    return _outm(pOut, (sx, 0.0, 0.0, 0.0, 0.0, sy, 0.0, 0.0, 0.0, 0.0, sz, 0.0,
                        0.0, 0.0, 0.0, 1.0))


def D3DXMatrixRotationX(pOut, Angle):
    a = _f32(Angle)
    c, s = _cos(a), _sin(a)
    return _outm(pOut, (1.0, 0.0, 0.0, 0.0, 0.0, c, s, 0.0, 0.0, -s, c, 0.0,
                        0.0, 0.0, 0.0, 1.0))


def D3DXMatrixRotationY(pOut, Angle):
    a = _f32(Angle)
    c, s = _cos(a), _sin(a)
    return _outm(pOut, (c, 0.0, -s, 0.0, 0.0, 1.0, 0.0, 0.0, s, 0.0, c, 0.0,
                        0.0, 0.0, 0.0, 1.0))


def D3DXMatrixRotationZ(pOut, Angle):
    a = _f32(Angle)
    c, s = _cos(a), _sin(a)
    return _outm(pOut, (c, s, 0.0, 0.0, -s, c, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0,
                        0.0, 0.0, 0.0, 1.0))


def D3DXMatrixRotationAxis(pOut, pV, Angle):
    """docs/behaviour.md §1.2: rotation about the normalized axis (a zero axis leaves cos·I)."""
    x, y, z = _norm3(*_xyz(pV))
    a = _f32(Angle)
    c, s = _cos(a), _sin(a)
    t = 1.0 - c
    return _outm(pOut, (t * x * x + c, t * x * y + s * z, t * x * z - s * y, 0.0,
                        t * x * y - s * z, t * y * y + c, t * y * z + s * x, 0.0,
                        t * x * z + s * y, t * y * z - s * x, t * z * z + c, 0.0,
                        0.0, 0.0, 0.0, 1.0))


def D3DXMatrixRotationYawPitchRoll(pOut, Yaw, Pitch, Roll):
    """docs/behaviour.md §1.2: RotZ(roll) × RotX(pitch) × RotY(yaw) - roll first, yaw last."""
    y, p, r = _f32(Yaw), _f32(Pitch), _f32(Roll)
    sy, cy = _sin(y), _cos(y)
    sp, cp = _sin(p), _cos(p)
    sr, cr = _sin(r), _cos(r)
    return _outm(pOut, (sr * sp * sy + cr * cy, sr * cp, sr * sp * cy - cr * sy, 0.0,
                        cr * sp * sy - sr * cy, cr * cp, cr * sp * cy + sr * sy, 0.0,
                        cp * sy, -sp, cp * cy, 0.0,
                        0.0, 0.0, 0.0, 1.0))


def D3DXMatrixRotationQuaternion(pOut, pQ):
    """The rotation of a unit quaternion, for row vectors (q is not normalized first)."""
    x, y, z, w = _xyzw(pQ)
    xx, yy, zz = x * x, y * y, z * z
    xy, xz, yz = x * y, x * z, y * z
    wx, wy, wz = w * x, w * y, w * z
    return _outm(pOut, (1.0 - 2.0 * (yy + zz), 2.0 * (xy + wz), 2.0 * (xz - wy), 0.0,
                        2.0 * (xy - wz), 1.0 - 2.0 * (xx + zz), 2.0 * (yz + wx), 0.0,
                        2.0 * (xz + wy), 2.0 * (yz - wx), 1.0 - 2.0 * (xx + yy), 0.0,
                        0.0, 0.0, 0.0, 1.0))


def _look_at(pOut, eye, zaxis, up):
    ex, ey, ez = _xyz(eye)
    zx, zy, zz = zaxis
    ux, uy, uz = _xyz(up)
    xx, xy, xz = _norm3(uy * zz - uz * zy, uz * zx - ux * zz, ux * zy - uy * zx)
    yx, yy, yz = zy * xz - zz * xy, zz * xx - zx * xz, zx * xy - zy * xx
    return _outm(pOut, (xx, yx, zx, 0.0, xy, yy, zy, 0.0, xz, yz, zz, 0.0,
                        -(xx * ex + xy * ey + xz * ez), -(yx * ex + yy * ey + yz * ez),
                        -(zx * ex + zy * ey + zz * ez), 1.0))


def D3DXMatrixLookAtLH(pOut, pEye, pAt, pUp):
    """docs/behaviour.md §1.2: z = norm(at - eye), x = norm(cross(up, z)), y = cross(z, x)."""
    ex, ey, ez = _xyz(pEye)
    ax, ay, az = _xyz(pAt)
    z = _norm3(ax - ex, ay - ey, az - ez)
    return _look_at(pOut, (ex, ey, ez), z, pUp)


def D3DXMatrixLookAtRH(pOut, pEye, pAt, pUp):
    """docs/behaviour.md §1.2: as LookAtLH with z = norm(eye - at)."""
    ex, ey, ez = _xyz(pEye)
    ax, ay, az = _xyz(pAt)
    z = _norm3(ex - ax, ey - ay, ez - az)
    return _look_at(pOut, (ex, ey, ez), z, pUp)


def _projection(pOut, m00, m11, m20, m21, m22, m23, m32, m33):
    return _outm(pOut, (m00, 0.0, 0.0, 0.0, 0.0, m11, 0.0, 0.0, m20, m21, m22, m23,
                        0.0, 0.0, m32, m33))


def D3DXMatrixPerspectiveFovLH(pOut, fovy, Aspect, zn, zf):
    """docs/behaviour.md §1.2: yS = 1/tanf(fovy/2), xS = yS/aspect."""
    fovy, Aspect, zn, zf = _f32(fovy), _f32(Aspect), _f32(zn), _f32(zf)
    ys = _f32(_div(1.0, _tan(_f32(fovy) / 2.0)))
    return _projection(pOut, _div(ys, Aspect), ys, 0.0, 0.0, _div(zf, zf - zn), 1.0,
                       _div(zn * zf, zn - zf), 0.0)


def D3DXMatrixPerspectiveFovRH(pOut, fovy, Aspect, zn, zf):
    fovy, Aspect, zn, zf = _f32(fovy), _f32(Aspect), _f32(zn), _f32(zf)
    ys = _f32(_div(1.0, _tan(_f32(fovy) / 2.0)))
    return _projection(pOut, _div(ys, Aspect), ys, 0.0, 0.0, _div(zf, zn - zf), -1.0,
                       _div(zn * zf, zn - zf), 0.0)


def D3DXMatrixPerspectiveLH(pOut, w, h, zn, zf):
    w, h, zn, zf = _f32(w), _f32(h), _f32(zn), _f32(zf)
    return _projection(pOut, _div(2.0 * zn, w), _div(2.0 * zn, h), 0.0, 0.0,
                       _div(zf, zf - zn), 1.0, _div(zn * zf, zn - zf), 0.0)


def D3DXMatrixPerspectiveRH(pOut, w, h, zn, zf):
    w, h, zn, zf = _f32(w), _f32(h), _f32(zn), _f32(zf)
    return _projection(pOut, _div(2.0 * zn, w), _div(2.0 * zn, h), 0.0, 0.0,
                       _div(zf, zn - zf), -1.0, _div(zn * zf, zn - zf), 0.0)


def D3DXMatrixPerspectiveOffCenterLH(pOut, l, r, b, t, zn, zf):
    l, r, b, t, zn, zf = _f32(l), _f32(r), _f32(b), _f32(t), _f32(zn), _f32(zf)
    return _projection(pOut, _div(2.0 * zn, r - l), _div(2.0 * zn, t - b),
                       _div(l + r, l - r), _div(t + b, b - t), _div(zf, zf - zn), 1.0,
                       _div(zn * zf, zn - zf), 0.0)


def D3DXMatrixPerspectiveOffCenterRH(pOut, l, r, b, t, zn, zf):
    l, r, b, t, zn, zf = _f32(l), _f32(r), _f32(b), _f32(t), _f32(zn), _f32(zf)
    return _projection(pOut, _div(2.0 * zn, r - l), _div(2.0 * zn, t - b),
                       _div(l + r, r - l), _div(t + b, t - b), _div(zf, zn - zf), -1.0,
                       _div(zn * zf, zn - zf), 0.0)


def D3DXMatrixOrthoLH(pOut, w, h, zn, zf):
    w, h, zn, zf = _f32(w), _f32(h), _f32(zn), _f32(zf)
    return _outm(pOut, (_div(2.0, w), 0.0, 0.0, 0.0, 0.0, _div(2.0, h), 0.0, 0.0,
                        0.0, 0.0, _div(1.0, zf - zn), 0.0, 0.0, 0.0, _div(zn, zn - zf), 1.0))


def D3DXMatrixOrthoRH(pOut, w, h, zn, zf):
    w, h, zn, zf = _f32(w), _f32(h), _f32(zn), _f32(zf)
    return _outm(pOut, (_div(2.0, w), 0.0, 0.0, 0.0, 0.0, _div(2.0, h), 0.0, 0.0,
                        0.0, 0.0, _div(1.0, zn - zf), 0.0, 0.0, 0.0, _div(zn, zn - zf), 1.0))


def D3DXMatrixOrthoOffCenterLH(pOut, l, r, b, t, zn, zf):
    l, r, b, t, zn, zf = _f32(l), _f32(r), _f32(b), _f32(t), _f32(zn), _f32(zf)
    return _outm(pOut, (_div(2.0, r - l), 0.0, 0.0, 0.0, 0.0, _div(2.0, t - b), 0.0, 0.0,
                        0.0, 0.0, _div(1.0, zf - zn), 0.0,
                        _div(l + r, l - r), _div(t + b, b - t), _div(zn, zn - zf), 1.0))


def D3DXMatrixOrthoOffCenterRH(pOut, l, r, b, t, zn, zf):
    l, r, b, t, zn, zf = _f32(l), _f32(r), _f32(b), _f32(t), _f32(zn), _f32(zf)
    return _outm(pOut, (_div(2.0, r - l), 0.0, 0.0, 0.0, 0.0, _div(2.0, t - b), 0.0, 0.0,
                        0.0, 0.0, _div(1.0, zn - zf), 0.0,
                        _div(l + r, l - r), _div(t + b, b - t), _div(zn, zn - zf), 1.0))


def _plane_normalized(pPlane):
    a, b, c, d = _abcd(pPlane)
    n = _sqrt(a * a + b * b + c * c)
    if n == 0.0:
        return 0.0, 0.0, 0.0, 0.0
    return _F4.unpack(_F4.pack(a / n, b / n, c / n, d / n))


def D3DXMatrixShadow(pOut, pLight, pPlane):
    """Flatten geometry onto the plane as seen from the light (w = 0: a direction, w = 1: a
    point): p' = (P·L) p - (P·p) L, i.e. M = (P·L)·I - Pᵀ L with P the normalized plane.
    The docs print this matrix negated (d = -dot(P, L)), the same map up to the sign of w; this
    sign keeps w > 0 - so the shadow survives clipping - for the textbook's setup, a ground
    plane (0, -1, 0, 0) with a light (0.707, -0.707, 0.707, 0), i.e. whenever P·L > 0."""
    a, b, c, d = _plane_normalized(pPlane)
    lx, ly, lz, lw = _xyzw(pLight)
    dot = a * lx + b * ly + c * lz + d * lw
    return _outm(pOut, (dot - a * lx, -a * ly, -a * lz, -a * lw,
                        -b * lx, dot - b * ly, -b * lz, -b * lw,
                        -c * lx, -c * ly, dot - c * lz, -c * lw,
                        -d * lx, -d * ly, -d * lz, dot - d * lw))


def D3DXMatrixReflect(pOut, pPlane):
    """Mirror about the (normalized) plane: p' = p - 2 (P·p) n."""
    a, b, c, d = _plane_normalized(pPlane)
    return _outm(pOut, (1.0 - 2.0 * a * a, -2.0 * a * b, -2.0 * a * c, 0.0,
                        -2.0 * a * b, 1.0 - 2.0 * b * b, -2.0 * b * c, 0.0,
                        -2.0 * a * c, -2.0 * b * c, 1.0 - 2.0 * c * c, 0.0,
                        -2.0 * a * d, -2.0 * b * d, -2.0 * c * d, 1.0))


# ---------------------------------------------------------------------------------------------
# quaternions: (x, y, z) = sin(a/2)·axis, w = cos(a/2)

def D3DXQuaternionIdentity(pOut):
    return _outq(pOut, 0.0, 0.0, 0.0, 1.0)


def D3DXQuaternionIsIdentity(pQ):
    return _xyzw(pQ) == (0.0, 0.0, 0.0, 1.0)


def D3DXQuaternionDot(pQ1, pQ2):
    return D3DXVec4Dot(pQ1, pQ2)


def D3DXQuaternionLengthSq(pQ):
    return D3DXVec4LengthSq(pQ)


def D3DXQuaternionLength(pQ):
    return D3DXVec4Length(pQ)


def D3DXQuaternionNormalize(pOut, pQ):
    x, y, z, w = _xyzw(pQ)
    n = _sqrt(x * x + y * y + z * z + w * w)
    if n == 0.0:
        return _outq(pOut, 0.0, 0.0, 0.0, 0.0)
    return _outq(pOut, x / n, y / n, z / n, w / n)


def D3DXQuaternionConjugate(pOut, pQ):
    x, y, z, w = _xyzw(pQ)
    return _outq(pOut, -x, -y, -z, w)


def D3DXQuaternionInverse(pOut, pQ):
    """conjugate / |q|²."""
    x, y, z, w = _xyzw(pQ)
    n = x * x + y * y + z * z + w * w
    return _outq(pOut, _div(-x, n), _div(-y, n), _div(-z, n), _div(w, n))


def D3DXQuaternionMultiply(pOut, pQ1, pQ2):
    """Rotation Q1 followed by Q2: the Hamilton product Q2·Q1 (D3DX's documented order)."""
    x1, y1, z1, w1 = _xyzw(pQ1)
    x2, y2, z2, w2 = _xyzw(pQ2)
    return _outq(pOut, w2 * x1 + x2 * w1 + y2 * z1 - z2 * y1,
                 w2 * y1 + y2 * w1 + z2 * x1 - x2 * z1,
                 w2 * z1 + z2 * w1 + x2 * y1 - y2 * x1,
                 w2 * w1 - x2 * x1 - y2 * y1 - z2 * z1)


def D3DXQuaternionRotationAxis(pOut, pV, Angle):
    x, y, z = _norm3(*_xyz(pV))
    h = _f32(Angle) / 2.0
    s = _sin(h)
    return _outq(pOut, x * s, y * s, z * s, _cos(h))


def D3DXQuaternionRotationYawPitchRoll(pOut, Yaw, Pitch, Roll):
    """Same rotation as D3DXMatrixRotationYawPitchRoll: roll (z), then pitch (x), then yaw (y)."""
    hy, hp, hr = _f32(Yaw) / 2.0, _f32(Pitch) / 2.0, _f32(Roll) / 2.0
    sy, cy = _sin(hy), _cos(hy)
    sp, cp = _sin(hp), _cos(hp)
    sr, cr = _sin(hr), _cos(hr)
    # qy · qx · qz in Hamilton order (qz applied first)
    return _outq(pOut, cy * sp * cr + sy * cp * sr,
                 sy * cp * cr - cy * sp * sr,
                 cy * cp * sr - sy * sp * cr,
                 cy * cp * cr + sy * sp * sr)


def D3DXQuaternionRotationMatrix(pOut, pM):
    """The unit quaternion of the rotation in the upper 3×3 of M."""
    m = _m16(pM)
    m00, m01, m02 = m[0], m[1], m[2]
    m10, m11, m12 = m[4], m[5], m[6]
    m20, m21, m22 = m[8], m[9], m[10]
    trace = m00 + m11 + m22
    if trace > 0.0:
        s = 2.0 * _sqrt(trace + 1.0)
        return _outq(pOut, (m12 - m21) / s, (m20 - m02) / s, (m01 - m10) / s, 0.25 * s)
    if m00 >= m11 and m00 >= m22:
        s = 2.0 * _sqrt(max(0.0, 1.0 + m00 - m11 - m22))
        return _outq(pOut, 0.25 * s, _div(m01 + m10, s), _div(m02 + m20, s), _div(m12 - m21, s))
    if m11 >= m22:
        s = 2.0 * _sqrt(max(0.0, 1.0 + m11 - m00 - m22))
        return _outq(pOut, _div(m01 + m10, s), 0.25 * s, _div(m12 + m21, s), _div(m20 - m02, s))
    s = 2.0 * _sqrt(max(0.0, 1.0 + m22 - m00 - m11))
    return _outq(pOut, _div(m02 + m20, s), _div(m12 + m21, s), 0.25 * s, _div(m01 - m10, s))


def D3DXQuaternionSlerp(pOut, pQ1, pQ2, t):
    """Spherical interpolation along the shorter arc (q2 is negated when q1·q2 < 0)."""
    t = _f32(t)
    x1, y1, z1, w1 = _xyzw(pQ1)
    x2, y2, z2, w2 = _xyzw(pQ2)
    dot = x1 * x2 + y1 * y2 + z1 * z2 + w1 * w2
    sign = 1.0
    if dot < 0.0:
        dot, sign = -dot, -1.0
    if dot < 1.0 - 1e-6:
        theta = _m.acos(dot)
        st = _sin(theta)
        k1 = _sin((1.0 - t) * theta) / st
        k2 = sign * _sin(t * theta) / st
    else:  # nearly the same rotation: linear blend avoids 0/0
        k1, k2 = 1.0 - t, sign * t
    return _outq(pOut, k1 * x1 + k2 * x2, k1 * y1 + k2 * y2, k1 * z1 + k2 * z2,
                 k1 * w1 + k2 * w2)


# ---------------------------------------------------------------------------------------------
# planes: a·x + b·y + c·z + d·w

def D3DXPlaneDot(pP, pV):
    a, b, c, d = _abcd(pP)
    x, y, z, w = _xyzw(pV)
    return _f32(a * x + b * y + c * z + d * w)


def D3DXPlaneDotCoord(pP, pV):
    """The plane equation at a point (w = 1): signed distance when the plane is normalized."""
    a, b, c, d = _abcd(pP)
    x, y, z = _xyz(pV)
    return _f32(a * x + b * y + c * z + d)


def D3DXPlaneDotNormal(pP, pV):
    a, b, c, _ = _abcd(pP)
    x, y, z = _xyz(pV)
    return _f32(a * x + b * y + c * z)


def D3DXPlaneScale(pOut, pP, s):
    s = _f32(s)
    a, b, c, d = _abcd(pP)
    return _outp(pOut, a * s, b * s, c * s, d * s)


def D3DXPlaneNormalize(pOut, pP):
    """Divide by |(a, b, c)|; a zero normal gives a zero plane."""
    a, b, c, d = _abcd(pP)
    n = _sqrt(a * a + b * b + c * c)
    if n == 0.0:
        return _outp(pOut, 0.0, 0.0, 0.0, 0.0)
    return _outp(pOut, a / n, b / n, c / n, d / n)


def D3DXPlaneFromPointNormal(pOut, pPoint, pNormal):
    x, y, z = _xyz(pPoint)
    a, b, c = _xyz(pNormal)
    return _outp(pOut, a, b, c, -(a * x + b * y + c * z))


def D3DXPlaneFromPoints(pOut, pV1, pV2, pV3):
    """The plane through three points, normal norm(cross(v2 - v1, v3 - v1))."""
    x1, y1, z1 = _xyz(pV1)
    x2, y2, z2 = _xyz(pV2)
    x3, y3, z3 = _xyz(pV3)
    ux, uy, uz = x2 - x1, y2 - y1, z2 - z1
    vx, vy, vz = x3 - x1, y3 - y1, z3 - z1
    a, b, c = _norm3(uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx)
    return _outp(pOut, a, b, c, -(a * x1 + b * y1 + c * z1))


def D3DXPlaneIntersectLine(pOut, pP, pV1, pV2):
    """Where the line through v1 and v2 meets the plane; None (pOut untouched) if parallel."""
    a, b, c, d = _abcd(pP)
    x1, y1, z1 = _xyz(pV1)
    x2, y2, z2 = _xyz(pV2)
    dx, dy, dz = x2 - x1, y2 - y1, z2 - z1
    den = a * dx + b * dy + c * dz
    if den == 0.0:
        return None
    t = -(a * x1 + b * y1 + c * z1 + d) / den
    return _out3(pOut, x1 + t * dx, y1 + t * dy, z1 + t * dz)


def D3DXPlaneTransform(pOut, pP, pM):
    """(a, b, c, d) × M; M must be the inverse transpose of the point transform."""
    a, b, c, d = _abcd(pP)
    m = _m16(pM)
    return _outp(pOut, a * m[0] + b * m[4] + c * m[8] + d * m[12],
                 a * m[1] + b * m[5] + c * m[9] + d * m[13],
                 a * m[2] + b * m[6] + c * m[10] + d * m[14],
                 a * m[3] + b * m[7] + c * m[11] + d * m[15])


# ---------------------------------------------------------------------------------------------
# colours (docs/behaviour.md §5.2): component-wise, no clamping

def D3DXColorAdd(pOut, pC1, pC2):
    r1, g1, b1, a1 = _rgba(pC1)
    r2, g2, b2, a2 = _rgba(pC2)
    return _outc(pOut, r1 + r2, g1 + g2, b1 + b2, a1 + a2)


def D3DXColorSubtract(pOut, pC1, pC2):
    r1, g1, b1, a1 = _rgba(pC1)
    r2, g2, b2, a2 = _rgba(pC2)
    return _outc(pOut, r1 - r2, g1 - g2, b1 - b2, a1 - a2)


def D3DXColorScale(pOut, pC, s):
    s = _f32(s)
    r, g, b, a = _rgba(pC)
    return _outc(pOut, r * s, g * s, b * s, a * s)


def D3DXColorModulate(pOut, pC1, pC2):
    r1, g1, b1, a1 = _rgba(pC1)
    r2, g2, b2, a2 = _rgba(pC2)
    return _outc(pOut, r1 * r2, g1 * g2, b1 * b2, a1 * a2)


def D3DXColorLerp(pOut, pC1, pC2, s):
    """c1 + s·(c2 - c1)."""
    s = _f32(s)
    r1, g1, b1, a1 = _rgba(pC1)
    r2, g2, b2, a2 = _rgba(pC2)
    return _outc(pOut, r1 + s * (r2 - r1), g1 + s * (g2 - g1), b1 + s * (b2 - b1),
                 a1 + s * (a2 - a1))


def D3DXColorNegative(pOut, pC):
    """(1 - r, 1 - g, 1 - b, a)."""
    r, g, b, a = _rgba(pC)
    return _outc(pOut, 1.0 - r, 1.0 - g, 1.0 - b, a)


def D3DXColorAdjustContrast(pOut, pC, c):
    """0.5 + c·(x - 0.5) per colour channel; alpha kept."""
    c = _f32(c)
    r, g, b, a = _rgba(pC)
    return _outc(pOut, 0.5 + c * (r - 0.5), 0.5 + c * (g - 0.5), 0.5 + c * (b - 0.5), a)


def D3DXColorAdjustSaturation(pOut, pC, s):
    """grey + s·(x - grey) with grey = 0.2125 r + 0.7154 g + 0.0721 b; alpha kept."""
    s = _f32(s)
    r, g, b, a = _rgba(pC)
    grey = r * 0.2125 + g * 0.7154 + b * 0.0721
    return _outc(pOut, grey + s * (r - grey), grey + s * (g - grey), grey + s * (b - grey), a)


__all__ = [
    "D3DXVECTOR2", "D3DXVECTOR3", "D3DXVECTOR4", "D3DXQUATERNION", "D3DXPLANE", "D3DXCOLOR",
    "D3DXMATRIX", "D3DX_PI", "D3DX_1BYPI", "D3DXToRadian", "D3DXToDegree", "D3DXCOLOR_XRGB",
    "D3DXVec2Add", "D3DXVec2Subtract", "D3DXVec2Scale", "D3DXVec2Dot", "D3DXVec2CCW",
    "D3DXVec2LengthSq", "D3DXVec2Length", "D3DXVec2Normalize", "D3DXVec2Lerp",
    "D3DXVec2Minimize", "D3DXVec2Maximize", "D3DXVec2Transform", "D3DXVec2TransformCoord",
    "D3DXVec2TransformNormal", "D3DXVec2Hermite", "D3DXVec2CatmullRom", "D3DXVec2BaryCentric",
    "D3DXVec3Add", "D3DXVec3Subtract", "D3DXVec3Scale", "D3DXVec3Dot", "D3DXVec3Cross",
    "D3DXVec3LengthSq", "D3DXVec3Length", "D3DXVec3Normalize", "D3DXVec3Lerp",
    "D3DXVec3Minimize", "D3DXVec3Maximize", "D3DXVec3Transform", "D3DXVec3TransformCoord",
    "D3DXVec3TransformNormal", "D3DXVec3Project", "D3DXVec3Unproject", "D3DXVec3Hermite",
    "D3DXVec3CatmullRom", "D3DXVec3BaryCentric",
    "D3DXVec4Add", "D3DXVec4Subtract", "D3DXVec4Scale", "D3DXVec4Dot", "D3DXVec4LengthSq",
    "D3DXVec4Length", "D3DXVec4Normalize", "D3DXVec4Lerp", "D3DXVec4Minimize",
    "D3DXVec4Maximize", "D3DXVec4Transform", "D3DXVec4Hermite", "D3DXVec4CatmullRom",
    "D3DXVec4BaryCentric",
    "D3DXMatrixIdentity", "D3DXMatrixIsIdentity", "D3DXMatrixMultiply",
    "D3DXMatrixMultiplyTranspose", "D3DXMatrixTranspose", "D3DXMatrixDeterminant",
    "D3DXMatrixInverse", "D3DXMatrixTranslation", "D3DXMatrixScaling", "D3DXMatrixRotationX",
    "D3DXMatrixRotationY", "D3DXMatrixRotationZ", "D3DXMatrixRotationAxis",
    "D3DXMatrixRotationYawPitchRoll", "D3DXMatrixRotationQuaternion", "D3DXMatrixLookAtLH",
    "D3DXMatrixLookAtRH", "D3DXMatrixPerspectiveFovLH", "D3DXMatrixPerspectiveFovRH",
    "D3DXMatrixPerspectiveLH", "D3DXMatrixPerspectiveRH", "D3DXMatrixPerspectiveOffCenterLH",
    "D3DXMatrixPerspectiveOffCenterRH", "D3DXMatrixOrthoLH", "D3DXMatrixOrthoRH",
    "D3DXMatrixOrthoOffCenterLH", "D3DXMatrixOrthoOffCenterRH", "D3DXMatrixShadow",
    "D3DXMatrixReflect",
    "D3DXQuaternionIdentity", "D3DXQuaternionIsIdentity", "D3DXQuaternionDot",
    "D3DXQuaternionLengthSq", "D3DXQuaternionLength", "D3DXQuaternionNormalize",
    "D3DXQuaternionConjugate", "D3DXQuaternionInverse", "D3DXQuaternionMultiply",
    "D3DXQuaternionRotationAxis", "D3DXQuaternionRotationYawPitchRoll",
    "D3DXQuaternionRotationMatrix", "D3DXQuaternionSlerp",
    "D3DXPlaneDot", "D3DXPlaneDotCoord", "D3DXPlaneDotNormal", "D3DXPlaneScale",
    "D3DXPlaneNormalize", "D3DXPlaneFromPointNormal", "D3DXPlaneFromPoints",
    "D3DXPlaneIntersectLine", "D3DXPlaneTransform",
    "D3DXColorAdd", "D3DXColorSubtract", "D3DXColorScale", "D3DXColorModulate",
    "D3DXColorLerp", "D3DXColorNegative", "D3DXColorAdjustContrast", "D3DXColorAdjustSaturation",
]
