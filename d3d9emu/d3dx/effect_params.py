"""Effect parameters: the handle tree, the packed values, D3DX's Set*/Get* rules.

A parameter's value is packed as D3DX packs it: 4 bytes a component (float32 bits for float,
int32 for int, BOOL 0/1 for bool), matrices row by row, struct members and array elements one
after the other, no register padding (52 bytes for book 2's `Mtrl` struct). Objects (textures,
strings, shaders, samplers) hold Python objects. Every top-level parameter owns one `Storage`
(shared by the effects of a pool for `shared` parameters); members and elements are views into
it. A change marks the storage dirty in every effect that uses it, which is what CommitChanges
sends.

The Set*/Get* rules are those Wine's dlls/d3dx9_36/tests/effect.c checks on Windows
(test_effect_parameter_value and test_effect_setvalue_object): scalar setters only take
1x1 parameters; SetInt into a float3/float4 (or a float3x1/float4x1) unpacks a D3DCOLOR;
SetVector into an int scalar packs one; SetVectorArray and SetMatrixArray need an array with
enough elements; SetValue needs at least the parameter's size and copies exactly that; a
scalar setter that writes the value already there does not mark the parameter changed.
"""
import ctypes
import re

import numpy as np

from .._ffi import ffi
from .._ffi import lib as L
from .._args import float_vector, to_uint
from ..hresult import D3DError
from ..hlsl import types as T
from .math import D3DXMATRIX

POINTER_BYTES = ctypes.sizeof(ctypes.c_void_p)
FLOAT, INT, BOOL = L.D3DXPT_FLOAT, L.D3DXPT_INT, L.D3DXPT_BOOL
SCALAR, VECTOR, MROWS, OBJECT, STRUCT = (L.D3DXPC_SCALAR, L.D3DXPC_VECTOR, L.D3DXPC_MATRIX_ROWS, L.D3DXPC_OBJECT,
                                         L.D3DXPC_STRUCT)
_OBJECT_TYPES = {"texture": "TEXTURE", "texture1D": "TEXTURE1D", "texture2D": "TEXTURE2D", "texture3D": "TEXTURE3D",
                 "textureCUBE": "TEXTURECUBE", "sampler": "SAMPLER", "sampler1D": "SAMPLER1D",
                 "sampler2D": "SAMPLER2D", "sampler3D": "SAMPLER3D", "samplerCUBE": "SAMPLERCUBE",
                 "string": "STRING", "pixelshader": "PIXELSHADER", "vertexshader": "VERTEXSHADER"}
TEXTURE_TYPES = tuple(getattr(L, "D3DXPT_" + n) for n in ("TEXTURE", "TEXTURE1D", "TEXTURE2D", "TEXTURE3D",
                                                           "TEXTURECUBE"))
SAMPLER_TYPES = tuple(getattr(L, "D3DXPT_" + n) for n in ("SAMPLER", "SAMPLER1D", "SAMPLER2D", "SAMPLER3D",
                                                           "SAMPLERCUBE"))


def invalid(msg):
    return D3DError(L.D3DERR_INVALIDCALL, msg)


class D3DXPARAMETER_DESC:
    _fields = ("Name", "Semantic", "Class", "Type", "Rows", "Columns", "Elements", "Annotations", "StructMembers",
               "Flags", "Bytes")

    def __init__(self, **kw):
        for f in self._fields:
            setattr(self, f, kw.get(f))

    def __repr__(self):
        return "D3DXPARAMETER_DESC(%s)" % ", ".join("%s=%r" % (f, getattr(self, f)) for f in self._fields)


class Storage:
    """The value of one top-level parameter: `raw` (uint32 DWORDs) and `kinds` (one of FLOAT,
    INT, BOOL per DWORD) for numbers, `objects` (a list) for objects; `dirty` the dirty sets of
    the effects that use it."""
    __slots__ = ("raw", "f32", "i32", "kinds", "all_float", "addr", "objects", "dirty", "users", "key")

    def __init__(self, n_dwords, kinds, n_objects):
        self.raw = np.zeros(max(n_dwords, 1), np.uint32)
        self.f32 = self.raw.view(np.float32)
        self.i32 = self.raw.view(np.int32)
        self.kinds = np.asarray(kinds, np.uint8) if kinds else np.zeros(0, np.uint8)
        self.all_float = bool(kinds) and all(k == FLOAT for k in kinds)
        self.addr = self.raw.ctypes.data
        self.objects = [None] * n_objects
        self.dirty = []
        self.users = 0
        self.key = None

    def touch(self):
        for d in self.dirty:
            d.add(self)

    def floats(self):
        """The values as float32 (ints and bools converted by value)."""
        if self.all_float:
            return self.f32
        out = self.i32.astype(np.float32)
        fl = self.kinds == FLOAT
        out[:len(fl)][fl] = self.f32[:len(fl)][fl]
        return out

    def ints(self):
        out = self.i32.copy()
        fl = self.kinds == FLOAT
        if fl.any():
            out[:len(fl)][fl] = np.trunc(self.f32[:len(fl)][fl]).astype(np.int32)
        return out


class EffectParam:
    """A D3DXHANDLE of a parameter, a struct member, an array element or an annotation."""
    fast_n = 0           # bytes of a numeric parameter (the ID3DXEffect setters' fast path)
    fast_dst = None      # a cffi char * to its value
    fast_mat = False     # a float4x4

    def __init__(self, name, semantic, cls, ptype, rows, cols, elements, flags, store, offset, obj_offset,
                 parent=None, full_name=None):
        self.name = name
        self.full_name = full_name or name
        self.semantic = semantic
        self.cls, self.type, self.rows, self.cols = cls, ptype, rows, cols
        self.elements = elements          # 0: not an array
        self.flags = flags
        self.store = store
        self.offset = offset              # DWORD offset into store.raw
        self.obj_offset = obj_offset      # index into store.objects
        self.parent = parent
        self.members = []                 # struct members (of a non-array struct or an element)
        self.items = []                   # array elements
        self.annotations = []
        self.dwords = 0                   # packed DWORDs of the whole parameter
        self.init = None                  # the declaration's initialiser (for defaults / samplers)
        self.decl = None
        self.sampler_states = None        # sampler_state blocks: list of ast.StateAssign

    def __repr__(self):
        return "<D3DXHANDLE parameter %s>" % self.full_name

    # ---- shape -----------------------------------------------------------------------------
    @property
    def is_numeric(self):
        return self.cls in (SCALAR, VECTOR, MROWS)

    @property
    def bytes(self):
        if self.cls == OBJECT:
            return POINTER_BYTES * max(1, self.elements)
        return 4 * self.dwords

    @property
    def addr(self):
        return self.store.addr + 4 * self.offset

    def desc(self):
        return D3DXPARAMETER_DESC(Name=self.name, Semantic=self.semantic, Class=self.cls, Type=self.type,
                                  Rows=self.rows, Columns=self.cols, Elements=self.elements,
                                  Annotations=len(self.annotations), StructMembers=len(self.members_of_type()),
                                  Flags=self.flags, Bytes=self.bytes)

    def members_of_type(self):
        if self.cls != STRUCT:
            return []
        return self.members if self.members else (self.items[0].members if self.items else [])

    def view(self):
        """The parameter's DWORDs (a uint32 view into its storage)."""
        return self.store.raw[self.offset:self.offset + self.dwords]

    def kinds(self):
        return self.store.kinds[self.offset:self.offset + self.dwords]

    def children(self):
        return self.items if self.elements else self.members


# ---- building the tree from a declaration --------------------------------------------------
def type_info(t):
    """(class, D3DXPT type, rows, cols, elements, element type) of an HLSL type."""
    elements = 0
    et = t
    if isinstance(t, T.Array):
        elements, et = t.n, t.elem
    if isinstance(et, T.Numeric):
        ptype = {"float": FLOAT, "half": FLOAT, "double": FLOAT, "int": INT, "uint": INT, "bool": BOOL}[et.base]
        cls = {"scalar": SCALAR, "vector": VECTOR, "matrix": MROWS}[et.kind]
        return cls, ptype, et.rows, et.cols, elements, et
    if isinstance(et, T.Struct):
        return STRUCT, L.D3DXPT_VOID, 1, et.components(), elements, et
    name = getattr(et, "name", "")
    return OBJECT, getattr(L, "D3DXPT_" + _OBJECT_TYPES.get(name, "UNSUPPORTED")), 0, 0, elements, et


def _layout(t):
    """(DWORD kinds, object count) of an HLSL type's packed value."""
    if isinstance(t, T.Array):
        k, o = _layout(t.elem)
        return k * t.n, o * t.n
    if isinstance(t, T.Numeric):
        kind = {"float": FLOAT, "half": FLOAT, "double": FLOAT, "int": INT, "uint": INT, "bool": BOOL}[t.base]
        return [kind] * t.components(), 0
    if isinstance(t, T.Struct):
        kinds, objs = [], 0
        for _, ft, _ in t.fields:
            k, o = _layout(ft)
            kinds += k
            objs += o
        return kinds, objs
    return [], 1


def make_storage(t):
    kinds, objs = _layout(t)
    return Storage(len(kinds), kinds, objs)


def build_param(name, t, semantic, flags, store, offset=0, obj_offset=0, parent=None, full_name=None):
    cls, ptype, rows, cols, elements, et = type_info(t)
    p = EffectParam(name, semantic, cls, ptype, rows, cols, elements, flags, store, offset, obj_offset, parent,
                    full_name)
    kinds, _ = _layout(t)
    p.dwords = len(kinds)
    if cls != OBJECT and p.dwords:
        p.fast_n = 4 * p.dwords                     # SetValue / SetMatrix of raw memory: one copy
        p.fast_dst = ffi.cast("char *", p.addr)
        p.fast_mat = ptype == FLOAT and cls == MROWS and rows == 4 and cols == 4 and not elements
    if elements:
        ek, eo = _layout(et)
        for i in range(elements):
            e = build_param(name, et, semantic, flags, store, offset + i * len(ek), obj_offset + i * eo, p,
                            "%s[%d]" % (p.full_name, i))
            p.items.append(e)
    elif isinstance(et, T.Struct):
        off, ooff = offset, obj_offset
        for fname, ft, fsem in et.fields:
            m = build_param(fname, ft, fsem, flags, store, off, ooff, p, "%s.%s" % (p.full_name, fname))
            p.members.append(m)
            k, o = _layout(ft)
            off += len(k)
            ooff += o
    return p


def fill(p, values):
    """Store initial values (a flat list in HLSL order) into a numeric parameter."""
    view = p.view()
    kinds = p.kinds()
    for i, v in enumerate(values[:len(view)]):
        view[i] = _bits(v, kinds[i])


def _bits(v, kind):
    if kind == FLOAT:
        return int(np.float32(v).view(np.uint32))
    if kind == BOOL:
        return 1 if v else 0
    return int(np.int32(int(v))) & 0xFFFFFFFF


# ---- name lookup ---------------------------------------------------------------------------
_TOKEN = re.compile(r"[A-Za-z_][A-Za-z0-9_]*|\[[0-9]+\]|\.|@")


def _tokens(name):
    out, pos = [], 0
    while pos < len(name):
        m = _TOKEN.match(name, pos)
        if not m:
            return None
        out.append(m.group(0))
        pos = m.end()
    return out


def find(items, name):
    """Resolve 'a', 'a[1]', 's.m', 'c@annot', 'g@h[0].j' among `items` (D3DX's rules: '[i]' only
    on arrays, an empty or dangling part finds nothing)."""
    if name is not None and not isinstance(name, str):
        raise TypeError("pName must be a str, not %s" % type(name).__name__)
    toks = _tokens(name) if name else None
    if not toks or not toks[0][0].isalpha() and toks[0][0] != "_":
        return None
    cur = next((p for p in items if p.name == toks[0]), None)
    i = 1
    while cur is not None and i < len(toks):
        t = toks[i]
        if t.startswith("["):
            k = int(t[1:-1])
            cur = cur.items[k] if cur.elements and k < cur.elements else None
            i += 1
        elif t in (".", "@"):
            if i + 1 >= len(toks) or not (toks[i + 1][0].isalpha() or toks[i + 1][0] == "_"):
                return None
            pool = cur.annotations if t == "@" else (cur.members if not cur.elements else [])
            cur = next((p for p in pool if p.name == toks[i + 1]), None)
            i += 2
        else:
            return None
    return cur


# ---- value conversion ----------------------------------------------------------------------
def _to(outtype, value, intype):
    """One number converted as D3DX's set_number does: float from a raw int/bool keeps its value,
    bool from anything is 0/1, int from float truncates."""
    if outtype == BOOL:
        return 1 if value else 0
    if outtype == INT:
        if intype == FLOAT:
            f = float(value)
            return 0 if f != f else int(max(-2147483648.0, min(2147483647.0, f)))
        return int(value)
    return float(value)


def _get(p, i):
    """Component i of a numeric parameter as a Python number of its own type."""
    k = p.store.kinds[p.offset + i]
    if k == FLOAT:
        return float(p.store.f32[p.offset + i])
    return int(p.store.i32[p.offset + i])


def _set_raw(p, i, value, intype):
    k = int(p.store.kinds[p.offset + i])
    p.store.raw[p.offset + i] = _bits(_to(k, value, intype), k)


def _floats_of(v, n, name="pVector"):
    """n floats from a vector/matrix argument (a D3DX structure, a numpy array, a sequence);
    anything else is a TypeError naming the parameter."""
    return np.asarray(float_vector(v, n, name), np.float32)


def _color_pack(vals):
    """A D3DCOLOR from 3 or 4 floats in [0, 1] (r, g, b, a): D3DX's SetVector into an int and
    GetInt of a float vector."""
    def ch(x):
        return int(min(max(float(x), 0.0), 1.0) * 255.0)
    out = ch(vals[2]) | ch(vals[1]) << 8 | ch(vals[0]) << 16
    if len(vals) > 3:
        out |= ch(vals[3]) << 24
    return out - (1 << 32) if out >= 1 << 31 else out


def _color_unpack(v):
    v &= 0xFFFFFFFF
    return [((v >> 16) & 0xFF) / 255.0, ((v >> 8) & 0xFF) / 255.0, (v & 0xFF) / 255.0, ((v >> 24) & 0xFF) / 255.0]


def _is_1x1(p):
    return not p.elements and p.rows == 1 and p.cols == 1 and p.is_numeric


def _color_target(p):
    """Float parameters SetInt/GetInt treat as a colour: float3/float4, float3x1/float4x1."""
    return not p.elements and p.type == FLOAT and (
        (p.cls == VECTOR and p.cols != 2 and p.cols > 1) or (p.cls == MROWS and p.rows not in (1, 2) and p.cols == 1))


# ---- setters -------------------------------------------------------------------------------
def set_scalar(p, value, intype, what):
    if _is_1x1(p):
        old = int(p.store.raw[p.offset])
        _set_raw(p, 0, value, intype)
        if int(p.store.raw[p.offset]) != old:         # the same value is not a change (D3DX)
            p.store.touch()
        return
    if what == "SetInt" and _color_target(p):
        comps = _color_unpack(int(value))
        for i in range(min(p.dwords, 4)):
            _set_raw(p, i, comps[i], FLOAT)
        p.store.touch()
        return
    raise invalid("%s: '%s' is not a 1x1 parameter (%s)" % (what, p.full_name, shape_name(p)))


def set_array(p, values, count, intype, what):
    if not p.is_numeric:
        raise invalid("%s: '%s' is not numeric (%s)" % (what, p.full_name, shape_name(p)))
    vals = list(values)[:to_uint(count, "Count")]
    for i, v in enumerate(vals[:p.dwords]):
        _set_raw(p, i, v, intype)
    p.store.touch()


def set_vector(p, v):
    if p.elements or p.cls not in (SCALAR, VECTOR):
        raise invalid("SetVector: '%s' is not a scalar or vector (%s)" % (p.full_name, shape_name(p)))
    vals = _floats_of(v, 4)
    if p.type == INT and p.dwords == 1:
        p.store.raw[p.offset] = _bits(_color_pack(vals), INT)
    else:
        for i in range(min(p.cols, 4)):
            _set_raw(p, i, vals[i], FLOAT)
    p.store.touch()


def set_vector_array(p, vecs, count):
    count = to_uint(count, "Count")
    if not (p.elements and p.cls == VECTOR and count <= p.elements):
        raise invalid("SetVectorArray: '%s' is not an array of at least %d vectors (%s)"
                      % (p.full_name, count, shape_name(p)))
    flat = float_vector(vecs, 4 * count, "pVector")     # C reads Count vectors from the pointer
    for k in range(count):
        vals = flat[4 * k:4 * k + 4]
        e = p.items[k]
        for i in range(min(e.cols, 4)):
            _set_raw(e, i, vals[i], FLOAT)
    p.store.touch()


def _put_matrix(p, m, transpose):
    vals = _floats_of(m, 16, "pMatrix").reshape(4, 4)
    if transpose:
        vals = vals.T
    for r in range(p.rows):
        for c in range(p.cols):
            _set_raw(p, r * p.cols + c, vals[r, c], FLOAT)


def set_matrix(p, m, transpose=False, what="SetMatrix"):
    if p.elements or p.cls != MROWS:
        raise invalid("%s: '%s' is not a matrix (%s)" % (what, p.full_name, shape_name(p)))
    if p.type == FLOAT and p.rows == 4 and p.cols == 4 and not transpose and type(m) is D3DXMATRIX:
        ctypes.memmove(p.addr, ctypes.addressof(m), 64)       # the common case, D3DXMATRIX is row-major too
    else:
        _put_matrix(p, m, transpose)
    p.store.touch()


def set_matrix_array(p, mats, count, transpose=False, what="SetMatrixArray"):
    count = to_uint(count, "Count")
    if p.cls != MROWS or count > p.elements:
        raise invalid("%s: '%s' is not an array of at least %d matrices (%s)" % (what, p.full_name, count,
                                                                                  shape_name(p)))
    flat = float_vector(mats, 16 * count, "ppMatrix" if "Pointer" in what else "pMatrix")
    for k in range(count):
        _put_matrix(p.items[k], flat[16 * k:16 * k + 16], transpose)
    p.store.touch()


def set_value(p, data, nbytes):
    nbytes = to_uint(nbytes, "Bytes")
    if p.cls == OBJECT:
        return set_object_value(p, data, nbytes)
    if nbytes < p.bytes:
        raise invalid("SetValue: %d bytes for '%s', which has %d" % (nbytes, p.full_name, p.bytes))
    if isinstance(data, ctypes.Structure) or isinstance(data, ctypes.Array):
        if ctypes.sizeof(data) < p.bytes:
            raise invalid("SetValue: the data has %d bytes, '%s' needs %d" % (ctypes.sizeof(data), p.full_name,
                                                                               p.bytes))
        ctypes.memmove(p.addr, ctypes.addressof(data), p.bytes)
    else:
        try:
            raw = data if isinstance(data, (bytes, bytearray)) else memoryview(data).cast("B")
        except TypeError:
            raise TypeError("SetValue: pData must be a buffer (bytes, a numpy array, a ctypes structure), not %s"
                            % type(data).__name__) from None
        if len(raw) < p.bytes:
            raise invalid("SetValue: the data has %d bytes, '%s' needs %d" % (len(raw), p.full_name, p.bytes))
        p.view()[:] = np.frombuffer(bytes(raw[:p.bytes]), np.uint32)
    p.store.touch()


def set_object_value(p, data, nbytes):
    """SetValue of a texture, string or shader parameter: the object (or a sequence of them for an
    array); samplers cannot be set (E_FAIL, as D3DX)."""
    if p.type in SAMPLER_TYPES:
        raise D3DError(L.E_FAIL, "SetValue: '%s' is a sampler; samplers are set by their sampler_state" % p.full_name)
    n = max(1, p.elements)
    if nbytes < POINTER_BYTES * n:
        raise invalid("SetValue: %d bytes for '%s', which holds %d object(s) of %d bytes" % (
            nbytes, p.full_name, n, POINTER_BYTES))
    objs = list(data) if p.elements and isinstance(data, (list, tuple)) else [data]
    if len(objs) < n:
        raise invalid("SetValue: '%s' needs %d objects" % (p.full_name, n))
    for i in range(n):
        put_object(p, i, objs[i])
    p.store.touch()


def put_object(p, i, obj):
    if p.type == L.D3DXPT_STRING and obj is not None and not isinstance(obj, str):
        if isinstance(obj, bytes):
            obj = obj.decode()
        else:
            raise invalid("'%s' is a string parameter; %r is not a string" % (p.full_name, obj))
    slot = p.obj_offset + i
    old = p.store.objects[slot]
    if obj is not None and hasattr(obj, "AddRef") and p.type != L.D3DXPT_STRING:
        obj.AddRef()
    p.store.objects[slot] = obj
    if old is not None and hasattr(old, "Release") and p.type != L.D3DXPT_STRING:
        old.Release()


# ---- getters -------------------------------------------------------------------------------
def get_scalar(p, what):
    if _is_1x1(p):
        return _get(p, 0)
    if what == "GetInt" and _color_target(p):
        return _color_pack([_get(p, i) for i in range(min(p.dwords, 4))])
    raise invalid("%s: '%s' is not a 1x1 parameter (%s)" % (what, p.full_name, shape_name(p)))


def get_array(p, count, outtype, what):
    if not p.is_numeric:
        raise invalid("%s: '%s' is not numeric (%s)" % (what, p.full_name, shape_name(p)))
    n = min(to_uint(count, "Count"), p.dwords)
    out = []
    for i in range(n):
        k = int(p.store.kinds[p.offset + i])
        out.append(_to(outtype, _get(p, i), k))
    return out


def get_vector(p, color=True):
    if p.elements or p.cls not in (SCALAR, VECTOR):
        raise invalid("GetVector: '%s' is not a scalar or vector (%s)" % (p.full_name, shape_name(p)))
    if color and p.type == INT and p.dwords == 1:
        return _color_unpack(_get(p, 0))
    vals = [float(_to(FLOAT, _get(p, i), int(p.store.kinds[p.offset + i]))) for i in range(p.cols)]
    return vals + [0.0] * (4 - len(vals))


def get_vector_array(p, count):
    count = to_uint(count, "Count")
    if count == 0:
        return []
    if not (p.elements and p.cls == VECTOR and count <= p.elements):
        raise invalid("GetVectorArray: '%s' is not an array of at least %d vectors (%s)"
                      % (p.full_name, count, shape_name(p)))
    return [get_vector(p.items[k], color=False) for k in range(count)]


def get_matrix(p, transpose=False, what="GetMatrix"):
    """16 floats, row-major (zeros outside the parameter's rows and columns)."""
    if p.elements or p.cls not in ((MROWS, VECTOR, SCALAR) if transpose else (MROWS,)):
        raise invalid("%s: '%s' is not a matrix (%s)" % (what, p.full_name, shape_name(p)))
    m = np.zeros((4, 4), np.float64)
    for r in range(p.rows):
        for c in range(p.cols):
            m[r, c] = _to(FLOAT, _get(p, r * p.cols + c), int(p.store.kinds[p.offset + r * p.cols + c]))
    if transpose and p.cls == MROWS:
        m = m.T          # GetMatrixTranspose of a vector returns it as the first row (D3DX)
    return m


def get_matrix_array(p, count, transpose=False, what="GetMatrixArray"):
    count = to_uint(count, "Count")
    if count == 0:
        return []
    if p.cls != MROWS or count > p.elements:
        raise invalid("%s: '%s' is not an array of at least %d matrices (%s)" % (what, p.full_name, count,
                                                                                  shape_name(p)))
    return [get_matrix(p.items[k], transpose, what) for k in range(count)]


def get_value(p, nbytes):
    nbytes = to_uint(nbytes, "Bytes")
    if nbytes < p.bytes:
        raise invalid("GetValue: %d bytes for '%s', which has %d" % (nbytes, p.full_name, p.bytes))
    if p.cls == OBJECT:
        objs = p.store.objects[p.obj_offset:p.obj_offset + max(1, p.elements)]
        return list(objs) if p.elements else objs[0]
    return p.view().tobytes()


def shape_name(p):
    cls = {SCALAR: "scalar", VECTOR: "vector", MROWS: "matrix", OBJECT: "object", STRUCT: "struct"}.get(p.cls, "?")
    dims = "" if p.cls in (OBJECT, STRUCT) else " %dx%d" % (p.rows, p.cols)
    arr = " array of %d" % p.elements if p.elements else ""
    return "%s%s%s" % (cls, dims, arr)
