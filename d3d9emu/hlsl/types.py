"""HLSL types: numeric (scalar/vector/matrix of float, half, int, uint, bool, double), structs,
arrays, objects (texture, sampler, string, shaders), void; conversion rules; swizzles."""
import re

BASE_RANK = {"bool": 0, "int": 1, "uint": 2, "half": 3, "float": 4, "double": 5}
_ALIASES = {"dword": "uint", "min16float": "half", "min10float": "half", "min16int": "int",
            "min12int": "int", "min16uint": "uint"}


class Type:
    kind = "?"

    def components(self):
        return 0

    def is_numeric(self):
        return False


class Numeric(Type):
    """kind 'scalar' (1x1), 'vector' (1 x cols) or 'matrix' (rows x cols)."""

    def __init__(self, base, kind, rows=1, cols=1, row_major=None):
        self.base = base
        self.kind = kind
        self.rows = rows
        self.cols = cols
        self.row_major = row_major     # matrices: packing order as declared (None = default)

    def components(self):
        return self.rows * self.cols

    def is_numeric(self):
        return True

    def with_base(self, base):
        return Numeric(base, self.kind, self.rows, self.cols, self.row_major)

    def __eq__(self, other):
        return (isinstance(other, Numeric) and other.base == self.base and other.kind == self.kind
                and other.rows == self.rows and other.cols == self.cols)

    def __hash__(self):
        return hash((self.base, self.kind, self.rows, self.cols))

    def __str__(self):
        if self.kind == "scalar":
            return self.base
        if self.kind == "vector":
            return "%s%d" % (self.base, self.cols)
        return "%s%dx%d" % (self.base, self.rows, self.cols)

    @property
    def width(self):
        return self.cols if self.kind != "matrix" else self.rows * self.cols


def scalar(base="float"):
    return Numeric(base, "scalar")


def vector(n, base="float"):
    return Numeric(base, "vector", 1, n)


def matrix(r, c, base="float"):
    return Numeric(base, "matrix", r, c)


FLOAT = scalar("float")
INT = scalar("int")
BOOL = scalar("bool")


class Struct(Type):
    kind = "struct"

    def __init__(self, name, fields):
        self.name = name
        self.fields = fields        # [(name, type, semantic)]

    def field(self, name):
        for f in self.fields:
            if f[0] == name:
                return f
        return None

    def components(self):
        return sum(t.components() for _, t, _ in self.fields)

    def __eq__(self, other):
        return other is self

    def __hash__(self):
        return id(self)

    def __str__(self):
        return self.name


class Array(Type):
    kind = "array"

    def __init__(self, elem, n):
        self.elem = elem
        self.n = n

    def components(self):
        return self.n * self.elem.components()

    def __eq__(self, other):
        return isinstance(other, Array) and other.n == self.n and other.elem == self.elem

    def __hash__(self):
        return hash(("array", self.n))

    def __str__(self):
        return "%s[%d]" % (self.elem, self.n)


class Object(Type):
    """texture*, sampler*, string, pixelshader, vertexshader."""
    kind = "object"

    def __init__(self, name):
        self.name = name

    def __eq__(self, other):
        return isinstance(other, Object) and other.name == self.name

    def __hash__(self):
        return hash(self.name)

    def __str__(self):
        return self.name


class Void(Type):
    kind = "void"

    def __str__(self):
        return "void"


class Error(Type):
    """The type of an expression that already produced an error (no further reports)."""
    kind = "error"

    def __str__(self):
        return "<error>"


VOID = Void()
ERROR = Error()

_NUM_RE = re.compile(r"^([a-z0-9_]+?)([1-4])?(?:x([1-4]))?$")
_OBJECTS = {"texture": "texture", "texture1d": "texture1D", "texture2d": "texture2D",
            "texture3d": "texture3D", "texturecube": "textureCUBE", "sampler": "sampler",
            "sampler1d": "sampler1D", "sampler2d": "sampler2D", "sampler3d": "sampler3D",
            "samplercube": "samplerCUBE", "samplerstate": "sampler", "string": "string",
            "pixelshader": "pixelshader", "vertexshader": "vertexshader"}


def builtin_type(name, args=()):
    """The Type of a builtin type name, or None."""
    if name == "void":
        return VOID
    low = name.lower()
    if low in _OBJECTS and (low != "string" or name == low):
        return Object(_OBJECTS[low])
    if name == "vector":
        if not args:
            return vector(4)
        base = _ALIASES.get(args[0], args[0])
        return vector(int(args[1]) if len(args) > 1 else 4, base)
    if name == "matrix":
        if not args:
            return matrix(4, 4)
        base = _ALIASES.get(args[0], args[0])
        return matrix(int(args[1]), int(args[2])) if len(args) > 2 and base == "float" else \
            Numeric(base, "matrix", int(args[1]), int(args[2]))
    m = _NUM_RE.match(name)
    if not m:
        return None
    base = _ALIASES.get(m.group(1), m.group(1))
    if base not in BASE_RANK:
        return None
    if m.group(3):
        return Numeric(base, "matrix", int(m.group(2)), int(m.group(3)))
    if m.group(2):
        return Numeric(base, "vector", 1, int(m.group(2)))
    return Numeric(base, "scalar")


def common_base(a, b):
    return a if BASE_RANK[a] >= BASE_RANK[b] else b


def arith_base(base):
    """Arithmetic on bools happens on ints (HLSL)."""
    return "int" if base == "bool" else base


SWIZZLE_SETS = ("xyzw", "rgba")


def parse_swizzle(name, t):
    """Component indices of a swizzle on vector/scalar type t, or None when invalid."""
    if t.kind == "matrix":
        return parse_matrix_swizzle(name, t)
    n = t.cols if t.kind == "vector" else 1
    if not 1 <= len(name) <= 4:
        return None
    for s in SWIZZLE_SETS:
        if all(c in s for c in name):
            idx = tuple(s.index(c) for c in name)
            if max(idx) >= n:
                return None
            return idx
    return None


_MSWZ = re.compile(r"_m([0-3])([0-3])|_([1-4])([1-4])")


def parse_matrix_swizzle(name, t):
    """`_m00_m11` (zero-based) or `_11_22` (one-based): indices row * cols + col."""
    pos = 0
    out = []
    kinds = set()
    while pos < len(name):
        m = _MSWZ.match(name, pos)
        if not m:
            return None
        if m.group(1) is not None:
            r, c = int(m.group(1)), int(m.group(2))
            kinds.add(0)
        else:
            r, c = int(m.group(3)) - 1, int(m.group(4)) - 1
            kinds.add(1)
        if r >= t.rows or c >= t.cols:
            return None
        out.append(r * t.cols + c)
        pos = m.end()
    if len(kinds) != 1 or not 1 <= len(out) <= 4:
        return None
    return tuple(out)


def packed_bytes(t):
    """D3DX's packed parameter size (effects' SetValue): floats/ints/bools 4 bytes, no padding."""
    if isinstance(t, Numeric):
        return 4 * t.components()
    if isinstance(t, Struct):
        return sum(packed_bytes(ft) for _, ft, _ in t.fields)
    if isinstance(t, Array):
        return t.n * packed_bytes(t.elem)
    if isinstance(t, Object):
        return 4
    return 0
