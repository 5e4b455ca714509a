"""The C device's shader stages, as Python describes them to C.

``HalShader`` is made once per shader object on a D3DDEVTYPE_HAL device (at CreateVertexShader /
CreatePixelShader): the shader lowered to the VM (``lower``), with the ``struct d3d9emu_shader``
C reads per draw - the VM program, the def/defi/defb values that replace the device's
constants, and the registers the prologue leaves for the body. A program that may pass R27's
instruction budget depending on the int constants has a counted variant as well; ``variant``
picks the one a draw needs.

``build_link`` makes the ``struct d3d9emu_link`` of a draw: how the vertex stage (a vertex
shader, or fixed-function vertex processing or pre-transformed vertices) feeds the pixel stage
(a pixel shader, or the fixed-function one). It follows ``d3d9emu/ref/linkage.py`` - the
reference device's definition - rule by rule:

- vertex shader inputs are the declaration's elements matched by usage and index to the
  shader's dcl's (missing ones read 0);
- vs_1_x / vs_2_x outputs: oPos, oD0 / oD1 (COLOR0 / COLOR1, saturated), oT# (TEXCOORD#), oFog,
  oPts; components the program never writes hold (1, 1, 1, 1) for oD0, 0 for oD1, (0, 0, 0, 1)
  for oT#; vs_3_0 outputs by their dcl semantics, unwritten components 0;
- fixed-function vertex processing hands COLOR0 / COLOR1 and the TEXCOORD elements; pre-
  transformed vertices every element but the position;
- ps_1_x / ps_2_x read v0, v1 as COLOR0, COLOR1 clamped to [0, 1] and t# as TEXCOORD#; ps_3_0
  reads each v# by its dcl semantic, vPos and vFace; the fixed-function pixel stage reads
  COLOR0 (+ COLOR1 with D3DRS_SPECULARENABLE).

Only what the pixel stage reads becomes a varying, and a component the producer leaves at a
constant is handed to the pixel shader as that constant (the reference device interpolates
equal corner values exactly; the C spans would round). A pixel shader that only returns its
v0 (no instruction in its body, ``oC0`` the ``v0`` registers) does not run: the fixed-function
spans draw the same bits from the same varyings (``Link.runs_ps`` is False).
"""
import numpy as np

from .._ffi import ffi, lib as R
from . import OP_NAMES, OPS
from .lower import MAX_EXECUTED, executed_bound, lower

COLOR, TEXCOORD, POSITION, PSIZE, FOG = (R.D3DDECLUSAGE_COLOR, R.D3DDECLUSAGE_TEXCOORD, R.D3DDECLUSAGE_POSITION,
                                         R.D3DDECLUSAGE_PSIZE, R.D3DDECLUSAGE_FOG)
ONES = (1.0, 1.0, 1.0, 1.0)
ZEROS = (0.0, 0.0, 0.0, 0.0)
TEX_DEFAULT = (0.0, 0.0, 0.0, 1.0)
MAX_VARYINGS = R.D3D9EMU_MAX_VARYINGS


def prologue_registers(low):
    """The VM registers the prologue writes and the body or the stage reads (the outputs): a
    Lowered."""
    program = low.program
    words, body = program.words, program.body
    written, read = set(), set(low.outputs.values())
    pc = 0
    while pc < len(words):
        sig = OPS[OP_NAMES[int(words[pc]) & 0xFF]][1]
        for j, kind in enumerate(sig):
            v = int(words[pc + 1 + j])
            if pc < body and kind == "d":
                written.add(v)
            elif pc >= body and kind == "s":
                read.add(v)
        pc += 1 + len(sig)
    return sorted(written & read)


class Variant:
    """One lowered program of a shader and its ``struct d3d9emu_shader`` (``c``)."""

    def __init__(self, low, program, info):
        self.low = low
        self.dcls = program.dcls
        self.keep = []
        c = ffi.new("struct d3d9emu_shader *")
        c.vm = low.program._vm
        c.relative = int(low.relative_consts)
        c.max_int = info.max_int
        c.max_bool = info.max_bool
        regs = sorted(info.defs_f)
        c.ndef_f = len(regs)
        c.def_f_reg = self._ptr("uint32_t *", np.array(regs, np.uint32))
        c.def_f = self._ptr("uint32_t *", np.array([np.asarray(info.defs_f[k], np.float32).view(np.uint32)
                                                    for k in regs], np.uint32).reshape(-1))
        regs = sorted(info.defs_i)
        c.ndef_i = len(regs)
        c.def_i_reg = self._ptr("uint32_t *", np.array(regs, np.uint32))
        c.def_i = self._ptr("int32_t *", np.array([info.defs_i[k] for k in regs], np.int32).reshape(-1))
        regs = sorted(info.defs_b)
        c.ndef_b = len(regs)
        c.def_b_reg = self._ptr("uint32_t *", np.array(regs, np.uint32))
        c.def_b = self._ptr("uint32_t *", np.array([bool(info.defs_b[k]) for k in regs], np.uint32))
        pro = np.array(prologue_registers(low), np.uint32)
        c.npro = len(pro)
        c.pro_reg = self._ptr("uint32_t *", pro)
        self.c = c

    def _ptr(self, ctype, arr):
        arr = np.ascontiguousarray(arr)
        self.keep.append(arr)
        return ffi.cast(ctype, ffi.from_buffer(arr)) if arr.size else ffi.NULL


class HalShader:
    """A shader object's programs for the C device: ``plain`` and, when the int constants
    decide whether R27's budget can run out, ``counted``."""

    def __init__(self, program, info):
        low = lower(program)
        self.plain = Variant(low, program, info)
        self.counted = Variant(low.counted, program, info) if low.counted is not None else None
        self._tree = low.count_tree
        self._defis = low.defis

    def variant(self, ints):
        """The Variant a draw with the device's int constants ``ints`` runs (R27)."""
        if self.counted is None:
            return self.plain
        ia = np.array(ints, np.int32).reshape(-1, 4).copy()
        for k, v in self._defis.items():
            if k < len(ia):
                ia[k] = v
        return self.counted if executed_bound(self._tree, ia) > MAX_EXECUTED else self.plain


# ---------------------------------------------------------------- linkage
# A per-vertex source: ("const", value) | ("vs", register, sat) | ("ff", component) |
# ("fetch", element, component) | ("psize",)

def _vs_outputs(low, dcls):
    """What a vertex shader produces: ({(usage, index): [4 sources]}, position [4], psize)."""
    out = low.outputs
    v = low.version
    produced = {}

    def reg(rt, index, default, sat=False):
        return [("vs", out[(rt, index, c)], sat) if (rt, index, c) in out else ("const", default[c])
                for c in range(4)]
    if v.major < 3:
        pos = reg(R.D3DSPR_RASTOUT, R.D3DSRO_POSITION, ZEROS)
        produced[(COLOR, 0)] = reg(R.D3DSPR_ATTROUT, 0, ONES, True)
        produced[(COLOR, 1)] = reg(R.D3DSPR_ATTROUT, 1, ZEROS, True)
        for i in range(8):
            produced[(TEXCOORD, i)] = reg(R.D3DSPR_TEXCRDOUT, i, TEX_DEFAULT)
        produced[(FOG, 0)] = reg(R.D3DSPR_RASTOUT, R.D3DSRO_FOG, ZEROS)
        psize = ("psize",)
        key = (R.D3DSPR_RASTOUT, R.D3DSRO_POINT_SIZE, 0)
        if key in out:
            psize = ("vs", out[key], False)
            produced[(PSIZE, 0)] = reg(R.D3DSPR_RASTOUT, R.D3DSRO_POINT_SIZE, ZEROS)
        return produced, pos, psize
    for ins in dcls:
        d = ins.dcl
        if d.dst.reg_type != R.D3DSPR_OUTPUT:
            continue
        val = produced.setdefault((d.usage, d.usage_index), [("const", 0.0)] * 4)
        for c in d.dst.components:
            k = (R.D3DSPR_OUTPUT, d.dst.index, c)
            val[c] = ("vs", out[k], False) if k in out else ("const", 0.0)
    pos = produced.get((POSITION, 0), [("const", 0.0)] * 4)
    psize = produced[(PSIZE, 0)][0] if (PSIZE, 0) in produced else ("psize",)
    return produced, pos, psize


def _ff_outputs(decl):
    """What fixed-function vertex processing (or pre-transformed vertices) produces."""
    produced = {(COLOR, 0): [("ff", c) for c in range(4)], (COLOR, 1): [("ff", 4 + c) for c in range(4)]}
    for k, e in enumerate(decl._elements):
        sem = (e.Usage, e.UsageIndex)
        if e.Usage == R.D3DDECLUSAGE_POSITIONT or sem in ((COLOR, 0), (COLOR, 1)):
            continue
        if decl.pretransformed or e.Usage == TEXCOORD:
            produced.setdefault(sem, [("fetch", k, c) for c in range(4)])
    return produced


def _ps_inputs(low, dcls):
    """What a pixel shader reads: [(VM register, kind, semantic, component, default, sat)] with
    kind "vary" (sem, component), "posx", "posy", "face" or "const" (default)."""
    v = low.version
    reads = []
    for (rt, i, c), reg in sorted(low.inputs.items()):
        if v.major < 3:
            if rt == R.D3DSPR_INPUT:
                reads.append((reg, "vary", (COLOR, i), c, (ONES if i == 0 else ZEROS)[c], True))
            elif rt == R.D3DSPR_TEXTURE:
                reads.append((reg, "vary", (TEXCOORD, i), c, TEX_DEFAULT[c], False))
            else:
                reads.append((reg, "const", None, c, 0.0, False))
            continue
        if rt == R.D3DSPR_MISCTYPE:
            kind = ("posx" if c == 0 else "posy" if c == 1 else "const") if i == 0 else "face"
            reads.append((reg, kind, None, c, 0.0, False))
            continue
        sem = None
        for ins in dcls:
            d = ins.dcl
            if d.dst.reg_type == R.D3DSPR_INPUT and d.dst.index == i and c in d.dst.components:
                sem = (d.usage, d.usage_index)
        reads.append((reg, "vary", sem, c, 0.0, False) if sem is not None else (reg, "const", None, c, 0.0, False))
    return reads


def _sat(x):
    x = x if x > 0.0 else 0.0           # NaN -> 0 (R11)
    return x if x < 1.0 else 1.0


class Link:
    """A draw's ``struct d3d9emu_link`` (``c``) and whether the pixel shader runs (``runs_ps``)."""

    def __init__(self, c, runs_ps):
        self.c = c
        self.runs_ps = runs_ps


def build_link(vs, ps, decl, specular, colors=False):
    """The linkage of a draw. vs / ps: the Variant that runs, or None (fixed function); decl:
    the IDirect3DVertexDeclaration9; specular: D3DRS_SPECULARENABLE (the fixed-function pixel
    stage adds COLOR1); colors: ProcessVertices' linkage (COLOR0 and COLOR1 apart, no pixel
    stage)."""
    L = ffi.new("struct d3d9emu_link *")
    fetch = {}                      # element (or None) -> array

    def array_of(elem):
        if elem not in fetch:
            if len(fetch) >= len(L.fetch):
                raise ValueError("too many fetched elements")
            fetch[elem] = len(fetch)
        return fetch[elem]

    by_semantic = {}
    for k, e in enumerate(decl._elements):
        by_semantic.setdefault((e.Usage, e.UsageIndex), k)
    if vs is not None:
        low = vs.low
        dcls = vs.dcls
        sem_of = {ins.dcl.dst.index: (ins.dcl.usage, ins.dcl.usage_index) for ins in dcls
                  if ins.dcl.dst.reg_type == R.D3DSPR_INPUT}
        vin = []
        for (rt, i, c), reg in sorted(low.inputs.items()):
            if rt == R.D3DSPR_INPUT:
                vin.append((reg, 4 * array_of(by_semantic.get(sem_of.get(i))) + c))
        L.nvin = len(vin)
        for k, (reg, src) in enumerate(vin):
            L.vin_reg[k] = reg
            L.vin_src[k] = src
        L.vin_psize = low.inputs.get((R.D3DSPR_RASTOUT, R.D3DSRO_POINT_SIZE, 0), -1)
        produced, pos, psize = _vs_outputs(low, dcls)
        for c in range(4):
            _set_vsrc(L.pos[c], pos[c], array_of)
        _set_vsrc(L.psize, psize, array_of)
    else:
        produced = _ff_outputs(decl)

    def source(sem, c, default):
        val = produced.get(sem)
        return val[c] if val is not None else ("const", default)

    vary, flat = [], 0
    runs_ps = False
    npin = 0
    L.color = [-1, -1, -1, -1]
    L.depth = -1
    if colors or ps is None:
        # ProcessVertices' colours, or the fixed-function pixel stage's: diffuse (+ specular)
        for c in range(4):
            vary.append(source((COLOR, 0), c, ONES[c]))
        if colors:
            for c in range(4):
                vary.append(source((COLOR, 1), c, 0.0))
        elif specular:
            for c in range(3):
                extra = source((COLOR, 1), c, 0.0)
                if extra[0] == "vs":
                    vary[c] = ("sum", vary[c], extra)
                elif extra != ("const", 0.0):
                    raise AssertionError("COLOR1 from a vertex shader is a register or 0")
        flat = (1 << len(vary)) - 1
    else:
        low = ps.low
        dcls = ps.dcls
        reads = _ps_inputs(low, dcls)
        out = low.outputs
        passthrough = (low.body_instructions == 0 and not low.kills and (R.D3DSPR_DEPTHOUT, 0, 0) not in out
                       and all(out.get((R.D3DSPR_COLOROUT, 0, c)) == low.inputs.get((R.D3DSPR_INPUT, 0, c))
                               is not None for c in range(4)))
        v0 = {c: sem for reg, kind, sem, c, _, _ in reads if kind == "vary" and
              low.inputs.get((R.D3DSPR_INPUT, 0, c)) == reg}
        if passthrough and len(v0) == 4 and len(set(v0.values())) == 1 and v0[0][0] == COLOR:
            sem = v0[0]
            for c in range(4):
                vary.append(source(sem, c, (ONES if sem == (COLOR, 0) else ZEROS)[c]))
            flat = 0xF
        else:
            runs_ps = True
            slots = {}
            for reg, kind, sem, c, default, sat in reads:
                p = L.pin[npin]
                npin += 1
                p.reg = reg
                p.sat = int(sat)
                if kind == "vary":
                    src = source(sem, c, default)
                    if src[0] == "const":
                        p.kind = R.D3D9EMU_PIN_CONST
                        p.value = _sat(src[1]) if sat else src[1]
                        continue
                    if (sem, c) not in slots:
                        slots[(sem, c)] = len(vary)
                        if sem[0] == COLOR:
                            flat |= 1 << len(vary)
                        vary.append(src)
                    p.kind = R.D3D9EMU_PIN_VARYING
                    p.index = slots[(sem, c)]
                elif kind == "posx":
                    p.kind = R.D3D9EMU_PIN_POS_X
                elif kind == "posy":
                    p.kind = R.D3D9EMU_PIN_POS_Y
                elif kind == "face":
                    p.kind = R.D3D9EMU_PIN_FACE
                else:
                    p.kind = R.D3D9EMU_PIN_CONST
                    p.value = default
            for c in range(4):
                L.color[c] = out.get((R.D3DSPR_COLOROUT, 0, c), -1)
            L.depth = out.get((R.D3DSPR_DEPTHOUT, 0, 0), -1)
    if len(vary) > MAX_VARYINGS:
        raise ValueError("%d varyings" % len(vary))
    L.nv = len(vary)
    for j, src in enumerate(vary):
        _set_vsrc(L.vary[j], src, array_of)
    L.flat_mask = flat
    L.npin = npin
    L.nfetch = len(fetch)
    for elem, j in fetch.items():
        L.fetch[j] = -1 if elem is None else elem
    return Link(L, runs_ps)


def _set_vsrc(v, src, array_of):
    v.add = -1
    v.sat = 0
    if src[0] == "sum":
        _set_vsrc(v, src[1], array_of)
        v.add = src[2][1]
        v.sat = int(src[2][2])          # both colours are clamped alike (vs_1_x / vs_2_x) or neither
        return
    kind = src[0]
    if kind == "const":
        v.kind = R.D3D9EMU_SRC_CONST
        v.value = src[1]
    elif kind == "vs":
        v.kind = R.D3D9EMU_SRC_VS
        v.index = src[1]
        v.sat = int(src[2])
    elif kind == "ff":
        v.kind = R.D3D9EMU_SRC_FF
        v.index = src[1]
    elif kind == "fetch":
        v.kind = R.D3D9EMU_SRC_FETCH
        v.index = 4 * array_of(src[1]) + src[2]
    else:
        v.kind = R.D3D9EMU_SRC_POINT_SIZE
