"""IDirect3DVertexDeclaration9, FVF codes, and the conversion between the two.

A declaration is validated and classified once, at creation (as DXVK's D3D9VertexDecl does):
the C side gets a struct d3d9emu_vdecl naming the element that feeds each fixed-function
input, and the Python side keeps, per stream, the end of the furthest element so a draw can
bound every vertex read with a few integer operations.
"""
from ._ffi import ffi, lib
from .hresult import invalid_call
from .resource import Unknown
from .types import D3DDECL_END, D3DVERTEXELEMENT9

MAX_ELEMENTS = lib.MAXD3DDECLLENGTH
_END_STREAM = 0xFF


def decltype_size(t):
    return lib.d3d9emu_decltype_size(t)


def fvf_texcoord_count(fvf, i):
    """Floats in texture-coordinate set i of an FVF (docs/behaviour.md §6.4)."""
    return (((fvf >> (16 + 2 * i)) + 1) & 3) + 1


def elements_from_fvf(fvf):
    """The declaration D3DXDeclaratorFromFVF gives for an FVF code, or raise for a bad FVF."""
    from ._args import to_dword
    fvf = to_dword(fvf, "FVF")
    known = (lib.D3DFVF_POSITION_MASK | lib.D3DFVF_NORMAL | lib.D3DFVF_PSIZE | lib.D3DFVF_DIFFUSE |
             lib.D3DFVF_SPECULAR | lib.D3DFVF_TEXCOUNT_MASK | lib.D3DFVF_LASTBETA_UBYTE4 |
             lib.D3DFVF_LASTBETA_D3DCOLOR | 0xFFFF0000)
    if fvf & ~known:
        raise invalid_call("FVF 0x%X has bits that are not D3DFVF_* codes" % fvf)
    ntex = (fvf & lib.D3DFVF_TEXCOUNT_MASK) >> lib.D3DFVF_TEXCOUNT_SHIFT
    if ntex > 8:
        raise invalid_call("FVF 0x%X asks for %d texture coordinate sets; at most 8" % (fvf, ntex))
    out = []
    off = 0

    def add(t, usage, index=0):
        nonlocal off
        out.append(D3DVERTEXELEMENT9(0, off, t, lib.D3DDECLMETHOD_DEFAULT, usage, index))
        off += decltype_size(t)

    pos = fvf & lib.D3DFVF_POSITION_MASK
    if pos == lib.D3DFVF_XYZ:
        add(lib.D3DDECLTYPE_FLOAT3, lib.D3DDECLUSAGE_POSITION)
    elif pos == lib.D3DFVF_XYZRHW:
        add(lib.D3DDECLTYPE_FLOAT4, lib.D3DDECLUSAGE_POSITIONT)
    elif pos == lib.D3DFVF_XYZW:
        add(lib.D3DDECLTYPE_FLOAT4, lib.D3DDECLUSAGE_POSITION)
    elif lib.D3DFVF_XYZB1 <= pos <= lib.D3DFVF_XYZB5 and not pos & 1:
        add(lib.D3DDECLTYPE_FLOAT3, lib.D3DDECLUSAGE_POSITION)
        nb = (pos - lib.D3DFVF_XYZRHW) // 2     # XYZB1 = 6 -> 1 ... XYZB5 = 0xE -> 5
        last_beta = fvf & (lib.D3DFVF_LASTBETA_UBYTE4 | lib.D3DFVF_LASTBETA_D3DCOLOR)
        weights = nb - 1 if last_beta else nb
        if weights:
            add(weights - 1, lib.D3DDECLUSAGE_BLENDWEIGHT)   # FLOATn has value n-1
        if last_beta:
            t = lib.D3DDECLTYPE_UBYTE4 if fvf & lib.D3DFVF_LASTBETA_UBYTE4 else lib.D3DDECLTYPE_D3DCOLOR
            add(t, lib.D3DDECLUSAGE_BLENDINDICES)
    elif pos != 0:
        raise invalid_call("FVF 0x%X has an invalid position type 0x%X" % (fvf, pos))
    if fvf & lib.D3DFVF_NORMAL:
        add(lib.D3DDECLTYPE_FLOAT3, lib.D3DDECLUSAGE_NORMAL)
    if fvf & lib.D3DFVF_PSIZE:
        add(lib.D3DDECLTYPE_FLOAT1, lib.D3DDECLUSAGE_PSIZE)
    if fvf & lib.D3DFVF_DIFFUSE:
        add(lib.D3DDECLTYPE_D3DCOLOR, lib.D3DDECLUSAGE_COLOR, 0)
    if fvf & lib.D3DFVF_SPECULAR:
        add(lib.D3DDECLTYPE_D3DCOLOR, lib.D3DDECLUSAGE_COLOR, 1)
    for i in range(ntex):
        add(fvf_texcoord_count(fvf, i) - 1, lib.D3DDECLUSAGE_TEXCOORD, i)
    return out


def fvf_vertex_size(fvf):
    """D3DXGetFVFVertexSize."""
    return sum(decltype_size(e.Type) for e in elements_from_fvf(fvf))


def _same(a, b):
    return (a.Stream, a.Offset, a.Type, a.Method, a.Usage, a.UsageIndex) == \
           (b.Stream, b.Offset, b.Type, b.Method, b.Usage, b.UsageIndex)


def fvf_from_elements(elements):
    """The FVF code equivalent to a declaration, or 0 when none is (as GetFVF reports)."""
    fvf = 0
    for e in elements:
        u, t, i = e.Usage, e.Type, e.UsageIndex
        if e.Stream != 0:
            return 0
        if u == lib.D3DDECLUSAGE_POSITION and i == 0:
            fvf |= lib.D3DFVF_XYZW if t == lib.D3DDECLTYPE_FLOAT4 else lib.D3DFVF_XYZ
        elif u == lib.D3DDECLUSAGE_POSITIONT and i == 0:
            fvf |= lib.D3DFVF_XYZRHW
        elif u == lib.D3DDECLUSAGE_NORMAL and i == 0:
            fvf |= lib.D3DFVF_NORMAL
        elif u == lib.D3DDECLUSAGE_PSIZE and i == 0:
            fvf |= lib.D3DFVF_PSIZE
        elif u == lib.D3DDECLUSAGE_COLOR and i in (0, 1):
            fvf |= lib.D3DFVF_DIFFUSE if i == 0 else lib.D3DFVF_SPECULAR
        elif u == lib.D3DDECLUSAGE_TEXCOORD and t <= lib.D3DDECLTYPE_FLOAT4:
            size_bits = {0: 3, 1: 0, 2: 1, 3: 2}[t]
            fvf = (fvf & ~lib.D3DFVF_TEXCOUNT_MASK) | (max((fvf >> 8) & 0xF, i + 1) << 8)
            fvf |= size_bits << (16 + 2 * i)
        else:
            return 0
    if not fvf & lib.D3DFVF_POSITION_MASK and fvf & (lib.D3DFVF_NORMAL | lib.D3DFVF_PSIZE | lib.D3DFVF_DIFFUSE
                                                      | lib.D3DFVF_SPECULAR):
        # a normal, point size or colour without a position has no FVF (Wine device.c's
        # declaration-to-FVF table, values from Windows)
        return 0
    try:
        canonical = elements_from_fvf(fvf)
    except Exception:
        return 0
    if len(canonical) == len(elements) and all(_same(a, b) for a, b in zip(canonical, elements)):
        return fvf
    return 0


def _check_elements(elements):
    """The element list up to D3DDECL_END, validated; raises D3DError naming the rule."""
    out = []
    seen = set()
    ended = False
    try:
        elements = list(elements)
    except TypeError:
        raise TypeError("pVertexElements must be a list of D3DVERTEXELEMENT9 ending with D3DDECL_END(), not %s"
                        % type(elements).__name__) from None
    for k, e in enumerate(elements):
        if not isinstance(e, D3DVERTEXELEMENT9):
            raise invalid_call("element %d is a %s, not a D3DVERTEXELEMENT9" % (k, type(e).__name__))
        if e.Stream == _END_STREAM:
            if e.Type != lib.D3DDECLTYPE_UNUSED:
                raise invalid_call("element %d has Stream 0xFF but is not D3DDECL_END()" % k)
            ended = True
            break
        if len(out) >= MAX_ELEMENTS - 1:
            raise invalid_call("a declaration holds at most %d elements" % (MAX_ELEMENTS - 1))
        if e.Stream >= lib.D3D9EMU_MAX_STREAMS:
            raise invalid_call("element %d uses stream %d; streams are 0..15" % (k, e.Stream))
        if e.Type >= lib.D3DDECLTYPE_UNUSED:
            raise invalid_call("element %d has invalid type %d" % (k, e.Type))
        if e.Offset % 4:
            raise invalid_call("element %d has offset %d; offsets must be multiples of 4" % (k, e.Offset))
        if e.Method != lib.D3DDECLMETHOD_DEFAULT:
            raise invalid_call("element %d: only D3DDECLMETHOD_DEFAULT is supported (tessellation "
                               "methods need N-patches)" % k)
        if e.Usage > lib.D3DDECLUSAGE_SAMPLE:
            raise invalid_call("element %d has invalid usage %d" % (k, e.Usage))
        if e.UsageIndex > 15:
            raise invalid_call("element %d has usage index %d; at most 15" % (k, e.UsageIndex))
        key = (e.Usage, e.UsageIndex)
        if key in seen:
            raise invalid_call("element %d repeats usage %d index %d" % (k, e.Usage, e.UsageIndex))
        seen.add(key)
        out.append(D3DVERTEXELEMENT9(e.Stream, e.Offset, e.Type, e.Method, e.Usage, e.UsageIndex))
    if not ended:
        raise invalid_call("the element list does not end with D3DDECL_END()")
    positions = {lib.D3DDECLUSAGE_POSITION, lib.D3DDECLUSAGE_POSITIONT} & {u for u, i in seen if i == 0}
    if len(positions) > 1:
        raise invalid_call("a declaration cannot have both POSITION0 and POSITIONT0")
    return out


class IDirect3DVertexDeclaration9(Unknown):
    """A validated vertex declaration (create with IDirect3DDevice9.CreateVertexDeclaration)."""

    _interface = "IDirect3DVertexDeclaration9"

    def __init__(self, device, elements):
        super().__init__()
        self._device = device
        self._elements = _check_elements(elements)
        self._fvf = fvf_from_elements(self._elements)
        c = ffi.new("struct d3d9emu_vdecl *")
        c.num_elements = len(self._elements)
        c.position = c.normal = c.psize = -1
        c.color[0] = c.color[1] = -1
        for i in range(8):
            c.texcoord[i] = -1
        ends = {}
        for k, e in enumerate(self._elements):
            c.elements[k] = (e.Stream, e.Offset, e.Type, e.Method, e.Usage, e.UsageIndex)
            ends[e.Stream] = max(ends.get(e.Stream, 0), e.Offset + decltype_size(e.Type))
            u, i = e.Usage, e.UsageIndex
            if u in (lib.D3DDECLUSAGE_POSITION, lib.D3DDECLUSAGE_POSITIONT) and i == 0:
                c.position = k
                c.pretransformed = int(u == lib.D3DDECLUSAGE_POSITIONT)
            elif u == lib.D3DDECLUSAGE_NORMAL and i == 0:
                c.normal = k
            elif u == lib.D3DDECLUSAGE_PSIZE and i == 0:
                c.psize = k
            elif u == lib.D3DDECLUSAGE_COLOR and i < 2:
                c.color[i] = k
            elif u == lib.D3DDECLUSAGE_TEXCOORD and i < 8:
                c.texcoord[i] = k
        self._c = c
        # (stream, end of its furthest element), the streams a draw reads
        self._stream_ends = tuple(sorted(ends.items()))
        self.has_position = c.position >= 0
        self.pretransformed = bool(c.pretransformed)
        self.has_normal = c.normal >= 0
        self.has_color = (c.color[0] >= 0, c.color[1] >= 0)

    def _destroy(self):
        self._device._resource_released(self)

    def GetDeclaration(self):
        """The elements, ending with D3DDECL_END() (C: GetDeclaration(pElements, pNumElements))."""
        self._check_alive()
        return [D3DVERTEXELEMENT9(e.Stream, e.Offset, e.Type, e.Method, e.Usage, e.UsageIndex)
                for e in self._elements] + [D3DDECL_END()]

    def GetDevice(self):
        self._check_alive()
        self._device.AddRef()
        return self._device


class FVFDeclaration(IDirect3DVertexDeclaration9):
    """The declaration SetFVF makes for an FVF code. The device keeps it (one per code, shared
    by every SetFVF of that code) through a private reference that its public count does not
    show: on Windows, three GetVertexDeclaration calls for the same FVF give a count of 3, and
    an FVF declaration that is no longer set keeps the count its callers gave it (Wine device.c
    test_fvf_decl_management). Its count may fall to 0 and it stays valid."""

    def __init__(self, device, elements):
        super().__init__(device, elements)
        self._refs = 0

    @property
    def released(self):
        return False

    def _check_alive(self):
        pass

    def Release(self):
        if self._refs == 0:
            raise invalid_call("Release of an IDirect3DVertexDeclaration9 that holds no references")
        self._refs -= 1
        return self._refs
