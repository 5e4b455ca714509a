"""C types and D3D9 structures as ctypes classes, with the SDK's names and fields.

Layouts are not restated here: each D3D9 structure is built from the layout cffi read from
csrc/d3d9types.h (and checked field by field at import). User vertex structures derive from
``Structure`` exactly as the porting contract shows::

    class VertexCol(Structure):
        _fields_ = [("_x", FLOAT), ("_y", FLOAT), ("_z", FLOAT), ("_color", D3DCOLOR)]

``Structure`` is ctypes.Structure plus the conversions C++ does implicitly: a D3DXCOLOR (or
anything with ``__index__``) goes into an integer field such as a D3DCOLOR, and a tuple or a
derived type (D3DXVECTOR3 for D3DVECTOR, D3DXCOLOR for D3DCOLORVALUE) goes into a struct field.
"""
import ctypes
import operator

import numpy as np

from ._ffi import ffi, lib

FLOAT = ctypes.c_float
DWORD = ctypes.c_uint32
WORD = ctypes.c_uint16
BYTE = ctypes.c_uint8
UINT = ctypes.c_uint32
INT = ctypes.c_int32
LONG = ctypes.c_int32
BOOL = ctypes.c_int32
SHORT = ctypes.c_int16
USHORT = ctypes.c_uint16
D3DCOLOR = ctypes.c_uint32

_INT_TYPES = (ctypes.c_uint8, ctypes.c_int8, ctypes.c_uint16, ctypes.c_int16, ctypes.c_uint32,
              ctypes.c_int32, ctypes.c_uint64, ctypes.c_int64)


def _field_converters(cls):
    """name -> function converting an assigned value, for the fields that need one."""
    conv = cls.__dict__.get("_d3d9emu_conv")
    if conv is not None:
        return conv
    conv = {}
    for klass in reversed(cls.__mro__):
        for name, ctype, *_ in klass.__dict__.get("_fields_", ()):
            if ctype in _INT_TYPES:
                conv[name] = _to_int
            elif isinstance(ctype, type) and issubclass(ctype, ctypes.Structure):
                conv[name] = _struct_converter(ctype)
    cls._d3d9emu_conv = conv
    return conv


def _to_int(value):
    if isinstance(value, int):
        return value
    return operator.index(value)


def _struct_converter(ctype):
    def convert(value):
        if isinstance(value, ctype) or isinstance(value, (tuple, list)):
            return value
        if isinstance(value, ctypes.Structure) and ctypes.sizeof(value) == ctypes.sizeof(ctype):
            # a sibling layout (a D3DXVECTOR3 where a D3DVECTOR is expected)
            return ctype.from_buffer_copy(value)
        return value
    return convert


class Structure(ctypes.Structure):
    """ctypes.Structure with the implicit conversions of the C++ D3DX types (see the module)."""

    def __init__(self, *args, **kwargs):
        if args or kwargs:
            conv = _field_converters(type(self))
            if conv:
                names = [f[0] for klass in reversed(type(self).__mro__)
                         for f in klass.__dict__.get("_fields_", ())]
                args = tuple(conv[n](a) if n in conv else a for n, a in zip(names, args))
                kwargs = {k: (conv[k](v) if k in conv else v) for k, v in kwargs.items()}
        super().__init__(*args, **kwargs)

    def __setattr__(self, name, value):
        conv = _field_converters(type(self)).get(name)
        try:
            if conv is not None:
                value = conv(value)
            super().__setattr__(name, value)
        except (TypeError, ValueError) as e:
            raise TypeError("%s.%s: %s" % (type(self).__name__, name, e)) from None

    def __repr__(self):
        fields = [f[0] for klass in reversed(type(self).__mro__) for f in klass.__dict__.get("_fields_", ())]
        return "%s(%s)" % (type(self).__name__, ", ".join("%s=%r" % (f, getattr(self, f)) for f in fields))


_PRIMITIVES = {
    "float": ctypes.c_float, "double": ctypes.c_double, "char": ctypes.c_char,
    "uint8_t": ctypes.c_uint8, "int8_t": ctypes.c_int8, "uint16_t": ctypes.c_uint16,
    "int16_t": ctypes.c_int16, "uint32_t": ctypes.c_uint32, "int32_t": ctypes.c_int32,
    "uint64_t": ctypes.c_uint64, "int64_t": ctypes.c_int64,
}
_BUILT = {}


def _ctype(t):
    if t.kind == "primitive":
        return _PRIMITIVES[t.cname]
    if t.kind == "pointer":
        return ctypes.c_void_p
    if t.kind == "array":
        return _ctype(t.item) * t.length
    if t.kind == "struct":
        return _BUILT[t.cname]
    raise TypeError("no ctypes equivalent for %s" % t.cname)


def _struct(name, extra=None):
    """A Structure subclass with the layout cffi knows for the C type ``name``."""
    t = ffi.typeof(name)
    fields = [(fname, _ctype(f.type)) for fname, f in t.fields]
    cls = type(name, (Structure,), dict(extra or {}, _fields_=fields, __doc__="D3D9 %s" % name))
    if ctypes.sizeof(cls) != ffi.sizeof(t):
        raise AssertionError("ctypes layout of %s differs from the C header" % name)
    for fname, f in t.fields:
        if getattr(cls, fname).offset != f.offset:
            raise AssertionError("offset of %s.%s differs from the C header" % (name, fname))
    _BUILT[t.cname] = cls
    return cls


D3DVECTOR = _struct("D3DVECTOR")
D3DCOLORVALUE = _struct("D3DCOLORVALUE")


def _matrix_property(i, j):
    def get(self):
        return self.m[i][j]

    def set(self, v):
        self.m[i][j] = v
    return property(get, set)


D3DMATRIX = _struct("D3DMATRIX", {"_%d%d" % (i + 1, j + 1): _matrix_property(i, j)
                                  for i in range(4) for j in range(4)})
# Layout bases of the D3DX value types; d3dx/math.py derives the public classes with operators.
D3DXVECTOR2_BASE = _struct("D3DXVECTOR2")
D3DXVECTOR4_BASE = _struct("D3DXVECTOR4")
D3DXQUATERNION_BASE = _struct("D3DXQUATERNION")
D3DXPLANE_BASE = _struct("D3DXPLANE")
D3DRECT = _struct("D3DRECT")
RECT = _struct("RECT")
D3DVIEWPORT9 = _struct("D3DVIEWPORT9")
D3DMATERIAL9 = _struct("D3DMATERIAL9")
D3DLIGHT9 = _struct("D3DLIGHT9")
D3DVERTEXELEMENT9 = _struct("D3DVERTEXELEMENT9")
D3DDISPLAYMODE = _struct("D3DDISPLAYMODE")
D3DPRESENT_PARAMETERS = _struct("D3DPRESENT_PARAMETERS")
D3DSURFACE_DESC = _struct("D3DSURFACE_DESC")
D3DVERTEXBUFFER_DESC = _struct("D3DVERTEXBUFFER_DESC")
D3DINDEXBUFFER_DESC = _struct("D3DINDEXBUFFER_DESC")
D3DVSHADERCAPS2_0 = _struct("D3DVSHADERCAPS2_0")
D3DPSHADERCAPS2_0 = _struct("D3DPSHADERCAPS2_0")
D3DCAPS9 = _struct("D3DCAPS9")
D3DXSEMANTIC = _struct("D3DXSEMANTIC")


def D3DDECL_END():
    """The terminator of a vertex-element list: {0xFF, 0, D3DDECLTYPE_UNUSED, 0, 0, 0}."""
    return D3DVERTEXELEMENT9(0xFF, 0, lib.D3DDECLTYPE_UNUSED, 0, 0, 0)


class D3DLOCKED_RECT:
    """What LockRect returns: ``Pitch`` in bytes and ``pBits``, a writable numpy uint8 view
    (rows of Pitch bytes) of the surface memory - zero copy."""

    __slots__ = ("Pitch", "pBits")

    def __init__(self, pitch, bits):
        self.Pitch = pitch
        self.pBits = bits

    def __repr__(self):
        return "D3DLOCKED_RECT(Pitch=%d, pBits=<%s %s>)" % (self.Pitch, self.pBits.dtype, self.pBits.shape)


def sizeof(obj):
    """sizeof() of a ctypes type or instance, a numpy dtype or array."""
    if isinstance(obj, np.dtype):
        return obj.itemsize
    if isinstance(obj, np.ndarray):
        return obj.nbytes
    try:
        return ctypes.sizeof(obj)
    except TypeError:
        raise TypeError("sizeof needs a ctypes type or instance, a numpy dtype or array, not %s"
                        % type(obj).__name__) from None


def ZeroMemory(obj, size=None):
    """Fill the first ``size`` bytes of a structure, ctypes array, numpy array or bytearray
    with zeros (all of it when size is omitted)."""
    try:
        view = memoryview(obj).cast("B")
    except TypeError:
        raise TypeError("ZeroMemory needs a structure, ctypes array, numpy array or bytearray, not %s"
                        % type(obj).__name__) from None
    if view.readonly:
        raise TypeError("ZeroMemory: obj must be writable memory, not a read-only %s" % type(obj).__name__)
    from ._args import to_int
    n = view.nbytes if size is None else to_int(size, "size")
    if n < 0 or n > view.nbytes:
        raise ValueError("ZeroMemory of %d bytes on an object of %d bytes" % (n, view.nbytes))
    view[:n] = bytes(n)


__all__ = [
    "FLOAT", "DWORD", "WORD", "BYTE", "UINT", "INT", "LONG", "BOOL", "SHORT", "USHORT", "D3DCOLOR",
    "Structure", "D3DVECTOR", "D3DCOLORVALUE", "D3DMATRIX", "D3DRECT", "RECT", "D3DVIEWPORT9",
    "D3DMATERIAL9", "D3DLIGHT9", "D3DVERTEXELEMENT9", "D3DDISPLAYMODE", "D3DPRESENT_PARAMETERS",
    "D3DSURFACE_DESC", "D3DVERTEXBUFFER_DESC", "D3DINDEXBUFFER_DESC", "D3DVSHADERCAPS2_0",
    "D3DPSHADERCAPS2_0", "D3DCAPS9", "D3DXSEMANTIC", "D3DDECL_END", "D3DLOCKED_RECT", "sizeof", "ZeroMemory",
]
