"""ID3DXConstantTable: the constants of a compiled shader and D3DX's rules for setting them.

The setters follow what D3DX does on Windows (Wine dlls/d3dx9_36/tests/shader.c, values
checked on Windows: test_setting_basic_table, test_setting_matrices_table,
test_setting_arrays_table, test_SetDefaults, test_SetValue): the input is a stream of values
of one type, read in a shape given by the setter (scalars, 4-vectors, 4x4 matrices by rows or
by columns); each constant takes what its class needs from the stream and writes whole
registers, missing components 0 (int registers default to (0, 0, 1, 0), so a loop counter
set with SetInt counts from 0 in steps of 1). Some consequences that surprise: SetFloat on a
vector or a matrix, and SetVector on a matrix, do nothing and succeed; SetValue with fewer
bytes than the constant writes nothing; SetFloatArray never writes past the constant;
values set into an int constant are truncated toward zero; bools become 0 or 1.
"""
import numpy as np

from .._args import c_int, float_vector, number_array, to_bool, to_float, to_int, to_int32, to_uint

from .._ffi import lib
from ..hresult import D3DError
from . import ctab as CT

SCALAR, VECTOR = lib.D3DXPC_SCALAR, lib.D3DXPC_VECTOR
MROWS, MCOLS = lib.D3DXPC_MATRIX_ROWS, lib.D3DXPC_MATRIX_COLUMNS
STRUCT, OBJECT = lib.D3DXPC_STRUCT, lib.D3DXPC_OBJECT
T_FLOAT, T_INT, T_BOOL = lib.D3DXPT_FLOAT, lib.D3DXPT_INT, lib.D3DXPT_BOOL
RS_BOOL, RS_INT4, RS_FLOAT4, RS_SAMPLER = lib.D3DXRS_BOOL, lib.D3DXRS_INT4, lib.D3DXRS_FLOAT4, lib.D3DXRS_SAMPLER


class D3DXCONSTANTTABLE_DESC:
    def __init__(self, Creator, Version, Constants):
        self.Creator = Creator
        self.Version = Version
        self.Constants = Constants


class D3DXCONSTANT_DESC:
    _fields = ("Name", "RegisterSet", "RegisterIndex", "RegisterCount", "Class", "Type", "Rows",
               "Columns", "Elements", "StructMembers", "Bytes", "DefaultValue")

    def __init__(self, **kw):
        for f in self._fields:
            setattr(self, f, kw.get(f))

    def __repr__(self):
        return "D3DXCONSTANT_DESC(%s)" % ", ".join("%s=%r" % (f, getattr(self, f)) for f in self._fields
                                                   if f != "DefaultValue")


def natural_registers(td, regset):
    """Registers one element of a type takes when nothing is cut off."""
    if td.cls == STRUCT:
        return sum(natural_registers(m, regset) * m.elements for _, m in td.members)
    if regset == RS_BOOL:
        return td.rows * td.cols
    if td.cls == MCOLS:
        return td.cols
    if td.cls == MROWS:
        return td.rows
    return 1


def type_bytes(td):
    if td.cls == STRUCT:
        return sum(type_bytes(m) for _, m in td.members) * td.elements
    if td.cls == OBJECT:
        return 4 * td.elements
    return 4 * td.rows * td.cols * td.elements


class ConstHandle:
    """A D3DXHANDLE of a constant: a top-level constant, an array element or a struct member.
    Children are made once, so a handle found two ways is the same object."""
    __slots__ = ("name", "short", "regset", "index", "count", "td", "elements", "default", "is_element",
                 "_children")

    def __init__(self, name, short, regset, index, count, td, elements, default, is_element=False):
        self.name = name
        self.short = short
        self.regset, self.index, self.count, self.td = regset, index, count, td
        self.elements = elements          # 1 for an element of an array
        self.default = default            # bytes (16 a register) or None
        self.is_element = is_element
        self._children = None

    def __repr__(self):
        return "<D3DXHANDLE %s>" % self.name

    @property
    def cls(self):
        return self.td.cls

    def children(self):
        """Elements of an array, else members of a struct, else []."""
        if self._children is None:
            self._children = self._make_children()
        return self._children

    def _make_children(self):
        td = self.td
        out = []
        reg = self.index
        end = self.index + self.count

        def sub_default(r):
            if self.default is None:
                return None
            off = (r - self.index) * 16
            return self.default[off:] if off < len(self.default) else None
        if self.elements > 1:
            etd = CT.TypeDesc(td.cls, td.type, td.rows, td.cols, 1, td.members)
            per = natural_registers(etd, self.regset)
            for i in range(self.elements):
                n = max(0, min(per, end - reg))
                out.append(ConstHandle("%s[%d]" % (self.name, i), self.short, self.regset, reg, n, etd, 1,
                                       sub_default(reg), True))
                reg += n
        elif td.cls == STRUCT:
            for mname, mtd in td.members:
                per = natural_registers(mtd, self.regset) * mtd.elements
                n = max(0, min(per, end - reg))
                out.append(ConstHandle("%s.%s" % (self.name, mname), mname, self.regset, reg, n, mtd,
                                       mtd.elements, sub_default(reg)))
                reg += n
        return out

    def desc(self):
        td = self.td
        return D3DXCONSTANT_DESC(Name=self.short, RegisterSet=self.regset, RegisterIndex=self.index,
                                 RegisterCount=self.count, Class=td.cls, Type=td.type, Rows=td.rows,
                                 Columns=td.cols, Elements=self.elements, StructMembers=len(td.members),
                                 Bytes=type_bytes(CT.TypeDesc(td.cls, td.type, td.rows, td.cols, self.elements,
                                                              td.members)),
                                 DefaultValue=self.default)


# ---- value conversion (one value from one parameter type to another) ------------------------
def _convert(v, to_type, from_type):
    if to_type == T_BOOL:
        return 1 if v else 0
    if to_type == T_INT:
        if from_type == T_FLOAT:
            f = float(v)
            if f != f:
                return 0
            return int(max(-2147483648.0, min(2147483647.0, f)))     # C truncation toward zero
        return int(v)
    return float(v)          # to float: ints and raw bools keep their value (D3DX get_float)


def _from_stream(t, ctype, intype):
    """A stream value as the constant's own type; intype None: t is the raw 32 bits of a value
    of the constant's type (SetValue)."""
    if intype is None:
        t = int(t) & 0xFFFFFFFF
        if ctype == T_FLOAT:
            return float(np.uint32(t).view(np.float32))
        if ctype == T_BOOL:
            return 1 if t else 0
        return t - (1 << 32) if t >= 1 << 31 else t
    return _convert(t, ctype, intype)


class _Writer:
    """Register writes of one setter call, sent to the device in contiguous runs."""

    def __init__(self, table, device):
        self.table = table
        self.device = device
        self.regs = {RS_FLOAT4: {}, RS_INT4: {}, RS_BOOL: {}}

    def put(self, regset, index, values):
        self.regs[regset][index] = values

    def flush(self):
        vs = self.table._is_vs
        dev = self.device
        names = {RS_FLOAT4: ("F", np.float32), RS_INT4: ("I", np.int32), RS_BOOL: ("B", np.int32)}
        for regset, regs in self.regs.items():
            if not regs:
                continue
            suffix, dt = names[regset]
            setter = getattr(dev, ("SetVertexShaderConstant" if vs else "SetPixelShaderConstant") + suffix)
            keys = sorted(regs)
            start = prev = keys[0]
            run = [regs[start]]
            for k in keys[1:] + [None]:
                if k is not None and k == prev + 1:
                    run.append(regs[k])
                    prev = k
                    continue
                data = np.asarray(run, dt).ravel()
                setter(start, data, len(run))
                if k is not None:
                    start = prev = k
                    run = [regs[k]]


class _Input:
    """The value stream of a setter: `values` (a flat list, or None for zeros) of `intype`."""

    def __init__(self, values, intype):
        self.values = values
        self.intype = intype

    def get(self, i):
        if self.values is None or i >= len(self.values):
            return 0
        return self.values[i]


def _set(w, h, inp, size, incol, inclass, index, pointer):
    """Write constant h from the stream starting at `index`; `size` is a one-item list holding
    how many stream values are left. Returns how far the stream advanced."""
    td = h.td
    rows, cols = td.rows, td.cols
    if size[0] < rows * cols:
        size[0] = 0
        return 0
    if td.cls == STRUCT:
        return _set_struct(w, h, inp, size, incol, inclass, index, pointer)
    if h.elements > 1:
        last = 0
        for i, e in enumerate(h.children()):
            if size[0] <= 0:
                break
            last += _set(w, e, inp, size, incol, inclass, index + last, pointer)
            # a matrix read by rows into a vector array: each 4 vectors use one matrix
            if inclass == MROWS and td.cls == VECTOR and i % 4 == 3:
                last += 12
                size[0] = max(0, size[0] - 12)
        return last
    if td.cls in (SCALAR, VECTOR, MROWS):
        regcount, regsize = min(h.count, rows), cols
        rin, cin = (1, incol) if inclass == MROWS else (incol, 1)
    elif td.cls == MCOLS:
        regcount, regsize = min(h.count, cols), rows
        rin, cin = (incol, 1) if inclass == MROWS else (1, incol)
    else:
        return 0
    # how far the stream advances for each input shape
    if inclass == SCALAR:
        ret = rows * cols
        size[0] -= ret
    elif inclass == VECTOR:
        if td.cls == MROWS:
            if size[0] < regcount * 4:
                size[0] = 0
                return 0
            ret = 4 * regcount
            size[0] -= ret
        elif td.cls == MCOLS:
            ret = 4 * regsize
            size[0] -= 4 * regcount
        elif td.cls == SCALAR:
            ret = 1
            size[0] -= 1
        else:
            ret = 4
            size[0] -= 4
    else:                                  # matrices, by rows (transposed) or by columns
        if td.cls in (MROWS, MCOLS):
            if size[0] < 16:
                size[0] = 0
                return 0
            ret = 16
        elif td.cls == SCALAR:
            ret = 4 if inclass == MROWS else 1
        else:
            ret = 1 if inclass == MROWS else 4
        size[0] -= ret
    ctype, intype = td.type, inp.intype
    if h.regset == RS_BOOL:
        n = min(h.count, rows * cols)
        l = 0
        for i in range(n):
            t = inp.get(index + i // regsize * rin + l * cin)
            w.put(RS_BOOL, h.index + i, [_convert(_from_stream(t, ctype, intype), T_BOOL, ctype)])
            l = l + 1 if l + 1 < regsize else 0
        return ret
    if h.regset == RS_INT4:
        for i in range(regcount):
            vec = [0, 0, 1, 0]
            for l in range(regsize):
                t = inp.get(index + i * rin + l * cin)
                vec[l] = _convert(_from_stream(t, ctype, intype), T_INT, ctype)
            w.put(RS_INT4, h.index + i, vec)
        return ret
    if h.regset == RS_FLOAT4:
        for i in range(regcount):
            vec = [0.0, 0.0, 0.0, 0.0]
            for l in range(regsize):
                t = inp.get(index + i * rin + l * cin)
                vec[l] = _convert(_from_stream(t, ctype, intype), T_FLOAT, ctype)
            w.put(RS_FLOAT4, h.index + i, vec)
        return ret
    return 0


def _set_struct(w, h, inp, size, incol, inclass, index, pointer):
    members = h.children()
    by_matrix = pointer or inclass == MROWS
    if h.elements > 1:
        # an array of structs: the last complete input goes to the first element, the others
        # are not written (D3DX; Wine shader.c documents the same)
        per = h.td.rows * h.td.cols
        offset = min(h.elements - 1, size[0] // per - 1)
        last = offset * per
        first = members[0]
        if by_matrix and h.regset != RS_BOOL:
            _set(w, first, _Input(None, inp.intype), size, incol, inclass, 0, pointer)
        else:
            last += _set(w, first, inp, size, incol, inclass, index + last, pointer)
        return last
    last = 0
    if inclass == MROWS and h.regset == RS_BOOL:
        # bool structs read a transposed matrix as scalars
        m = np.asarray([inp.get(index + k) for k in range(16)], np.float64).reshape(4, 4).T.ravel()
        t_inp = _Input(list(m), inp.intype)
        for mem in members:
            last += _set(w, mem, t_inp, size, incol, SCALAR, last, pointer)
    elif by_matrix and h.regset != RS_BOOL:
        # by matrix or pointer: the first member takes the input, the others become 0
        last = _set(w, members[0], inp, size, incol, inclass, index, pointer)
        for mem in members[1:]:
            _set(w, mem, _Input(None, inp.intype), size, incol, inclass, 0, pointer)
    else:
        for mem in members:
            last += _set(w, mem, inp, size, incol, SCALAR, index + last, pointer)
    return last


class ID3DXConstantTable:
    """The constants of a compiled shader and the setters that write them to a device."""

    def __init__(self, constants, version, target="", creator=CT.CREATOR.decode(), blob=b""):
        self._version = version
        self._is_vs = version.is_vs
        self._target = target
        self._creator = creator
        self._blob = bytes(blob)
        self._top = [ConstHandle(c.name, c.name, c.regset, c.index, c.count, c.tdesc, c.tdesc.elements,
                                 c.default) for c in constants]

    @classmethod
    def from_ctab(cls, payload, version):
        if not isinstance(payload, (bytes, bytearray)):
            raise TypeError("from_ctab: payload must be the CTAB comment's bytes, not %s" % type(payload).__name__)
        try:
            creator, _, target, _, constants = CT.read(payload)
        except ValueError as e:
            raise D3DError(lib.D3DXERR_INVALIDDATA, "from_ctab: bad constant table: %s" % e) from None
        return cls(constants, version, target, creator, payload[4:])

    # ---- ID3DXBuffer ------------------------------------------------------------------------
    def GetBufferPointer(self):
        return self._blob

    def GetBufferSize(self):
        return len(self._blob)

    # ---- handles ---------------------------------------------------------------------------
    def _resolve(self, h):
        if h is None or (isinstance(h, int) and not isinstance(h, bool) and h == 0):
            return None
        if isinstance(h, ConstHandle):
            return h
        if isinstance(h, (str, bytes)):
            return self.GetConstantByName(None, h)
        raise D3DError(lib.D3DERR_INVALIDCALL, "not a constant handle: %r" % (h,))

    def GetDesc(self):
        return D3DXCONSTANTTABLE_DESC(self._creator, self._version.token, len(self._top))

    def GetConstant(self, hConstant, Index):
        """A top-level constant (hConstant None) or a member of a struct constant."""
        Index = to_int(Index, "Index")
        if hConstant is None or hConstant == 0:
            return self._top[Index] if 0 <= Index < len(self._top) else None
        h = self._resolve(hConstant)
        if h is None or not 0 <= Index < len(h.td.members):
            return None
        kids = h.children()
        return kids[Index] if Index < len(kids) else None

    def GetConstantElement(self, hConstant, Index):
        Index = to_int(Index, "Index")
        h = self._resolve(hConstant)
        if h is None or not 0 <= Index < h.elements:
            return None
        return h.children()[Index] if h.elements > 1 else h

    def GetConstantByName(self, hConstant, pName):
        if isinstance(pName, bytes):
            pName = pName.decode()
        if pName is None:
            return None
        if not isinstance(pName, str):
            raise TypeError("pName must be a str, not %s" % type(pName).__name__)
        base = self._resolve(hConstant) if hConstant is not None and hConstant != 0 else None
        return _find(self._top if base is None else base.children() if base.cls == STRUCT and base.elements == 1
                     else [], pName)

    def GetConstantDesc(self, hConstant, Count=1):
        h = self._resolve(hConstant)
        if h is None:
            raise D3DError(lib.D3DERR_INVALIDCALL, "GetConstantDesc: unknown constant %r" % (hConstant,))
        return [h.desc()]

    def GetSamplerIndex(self, hConstant):
        h = self._resolve(hConstant)
        if h is None or h.regset != RS_SAMPLER:
            return 0xFFFFFFFF
        return h.index

    # ---- setters ---------------------------------------------------------------------------
    def _need(self, hConstant, device):
        if device is None:
            raise D3DError(lib.D3DERR_INVALIDCALL, "ID3DXConstantTable: pDevice is None")
        if not hasattr(device, "SetVertexShaderConstantF" if self._is_vs else "SetPixelShaderConstantF"):
            raise TypeError("pDevice must be an IDirect3DDevice9, not %s" % type(device).__name__)
        h = self._resolve(hConstant)
        if h is None:
            raise D3DError(lib.D3DERR_INVALIDCALL, "ID3DXConstantTable: unknown constant %r" % (hConstant,))
        if h.cls == OBJECT:
            raise D3DError(lib.D3DERR_INVALIDCALL, "ID3DXConstantTable: '%s' is a sampler, not a value" % h.name)
        return h

    def _run(self, device, h, values, intype, count, incol, inclass, pointer=False):
        w = _Writer(self, device)
        _set(w, h, _Input(values, intype), [count], incol, inclass, 0, pointer)
        w.flush()
        return lib.D3D_OK

    def SetDefaults(self, pDevice):
        if pDevice is None:
            raise D3DError(lib.D3DERR_INVALIDCALL, "SetDefaults: pDevice is None")
        if not hasattr(pDevice, "SetVertexShaderConstantF" if self._is_vs else "SetPixelShaderConstantF"):
            raise TypeError("pDevice must be an IDirect3DDevice9, not %s" % type(pDevice).__name__)
        for h in self._top:
            if h.default is None or h.count == 0:
                continue
            raw = h.default[:16 * h.count]
            if h.regset == RS_FLOAT4:
                data, suffix = np.frombuffer(raw, np.float32), "F"
            elif h.regset == RS_INT4:
                data, suffix = np.frombuffer(raw, np.int32), "I"
            elif h.regset == RS_BOOL:
                data, suffix = np.frombuffer(raw[:4 * h.count], np.int32), "B"
            else:
                continue
            setter = getattr(pDevice, ("SetVertexShaderConstant" if self._is_vs else "SetPixelShaderConstant") +
                             suffix)
            setter(h.index, data, h.count)
        return lib.D3D_OK

    def SetValue(self, pDevice, hConstant, pData, Bytes):
        h = self._need(hConstant, pDevice)
        try:
            raw = pData if isinstance(pData, (bytes, bytearray)) else bytes(memoryview(pData).cast("B"))
        except TypeError:
            raise TypeError("SetValue: pData must be a buffer (bytes, a numpy array, a ctypes structure), not %s"
                            % type(pData).__name__) from None
        raw = bytes(raw[:to_uint(Bytes, "Bytes")])
        n = len(raw) // 4
        values = [int(x) for x in np.frombuffer(raw[:4 * n], np.uint32)]
        return self._run(pDevice, h, values, None, n, h.td.cols, SCALAR)

    def _scalar(self, pDevice, hConstant, value, intype):
        h = self._need(hConstant, pDevice)
        if h.cls != SCALAR:
            return lib.D3D_OK          # D3DX: a scalar setter leaves vectors, matrices, structs alone
        return self._run(pDevice, h, [value], intype, 1, h.td.cols, SCALAR)

    def _scalar_array(self, pDevice, hConstant, values, count, intype):
        h = self._need(hConstant, pDevice)
        count = to_uint(count, "Count")
        return self._run(pDevice, h, list(values)[:count], intype, count, h.td.cols, SCALAR)

    def SetFloat(self, pDevice, hConstant, f):
        return self._scalar(pDevice, hConstant, to_float(f, "f"), T_FLOAT)

    def SetFloatArray(self, pDevice, hConstant, pf, Count):
        return self._scalar_array(pDevice, hConstant, number_array(pf, "pf"), Count, T_FLOAT)

    def SetInt(self, pDevice, hConstant, n):
        return self._scalar(pDevice, hConstant, to_int32(c_int(n, "n"), "n"), T_INT)

    def SetIntArray(self, pDevice, hConstant, pn, Count):
        return self._scalar_array(pDevice, hConstant, number_array(pn, "pn", True), Count, T_INT)

    def SetBool(self, pDevice, hConstant, b):
        return self._scalar(pDevice, hConstant, int(to_bool(b, "b")), T_BOOL)

    def SetBoolArray(self, pDevice, hConstant, pb, Count):
        return self._scalar_array(pDevice, hConstant, number_array(pb, "pb", True), Count, T_BOOL)

    def SetVector(self, pDevice, hConstant, pVector):
        h = self._need(hConstant, pDevice)
        if h.cls in (MROWS, MCOLS):
            return lib.D3D_OK          # D3DX: SetVector leaves matrices alone
        return self._run(pDevice, h, float_vector(pVector, 4, "pVector"), T_FLOAT, 4, 4, VECTOR)

    def SetVectorArray(self, pDevice, hConstant, pVector, Count):
        h = self._need(hConstant, pDevice)
        count = to_uint(Count, "Count")
        vals = float_vector(pVector, 4 * count, "pVector")     # C reads Count vectors from the pointer
        return self._run(pDevice, h, vals, T_FLOAT, 4 * count, 4, VECTOR)

    def _matrices(self, pDevice, hConstant, mats, count, transpose, pointer=False):
        h = self._need(hConstant, pDevice)
        count = to_uint(count, "Count")
        vals = float_vector(mats, 16 * count, "ppMatrix" if pointer else "pMatrix")
        return self._run(pDevice, h, vals, T_FLOAT, 16 * count, 4, MROWS if transpose else MCOLS, pointer)

    def SetMatrix(self, pDevice, hConstant, pMatrix):
        return self._matrices(pDevice, hConstant, [pMatrix], 1, False)

    def SetMatrixArray(self, pDevice, hConstant, pMatrix, Count):
        return self._matrices(pDevice, hConstant, pMatrix, Count, False)

    def SetMatrixPointerArray(self, pDevice, hConstant, ppMatrix, Count):
        return self._matrices(pDevice, hConstant, ppMatrix, Count, False, True)

    def SetMatrixTranspose(self, pDevice, hConstant, pMatrix):
        return self._matrices(pDevice, hConstant, [pMatrix], 1, True)

    def SetMatrixTransposeArray(self, pDevice, hConstant, pMatrix, Count):
        return self._matrices(pDevice, hConstant, pMatrix, Count, True)

    def SetMatrixTransposePointerArray(self, pDevice, hConstant, ppMatrix, Count):
        return self._matrices(pDevice, hConstant, ppMatrix, Count, True, True)

    def AddRef(self):
        return 1

    def Release(self):
        return 0


def _find(items, name):
    """Resolve 'a', 'a[1]', 'a[1].b', 's.m' among `items` (D3DX's name rules: [0] of a
    non-array is the constant itself; an empty part or a trailing '.' finds nothing)."""
    cur = None
    rest = name
    first = True
    while True:
        j = 0
        while j < len(rest) and rest[j] not in ".[":
            j += 1
        part, rest = rest[:j], rest[j:]
        if not part:
            return None
        pool = items if first else (cur.children() if cur.cls == STRUCT and cur.elements == 1 else [])
        first = False
        cur = next((h for h in pool if h.short == part), None)
        if cur is None:
            return None
        while rest.startswith("["):
            k = rest.find("]")
            if k < 0:
                return None
            try:
                idx = int(rest[1:k])
            except ValueError:
                return None
            if cur.elements > 1:
                kids = cur.children()
                if not 0 <= idx < len(kids):
                    return None
                cur = kids[idx]
            elif idx != 0:
                return None
            rest = rest[k + 1:]
        if not rest:
            return cur
        if not rest.startswith("."):
            return None
        rest = rest[1:]
