"""Shaders in the reference pipeline: what the vertex stage hands the pixel stage when a vertex
or pixel shader is bound, and how each end reads it.

The vertex stage — a vertex shader, fixed-function vertex processing, or pre-transformed
vertices — *produces* a set of outputs named by semantic, {(usage, usage index): (n, 4)}. A
vertex shader's outputs are rounded to float32 first: the registers between D3D9's stages are
float32 (and the C device's VM computes in float32, so both devices snap the same positions
whenever their VS arithmetic agrees to the bit):

- **vs_1_1 .. vs_2_x**: oPos (POSITION0), oD0 / oD1 (COLOR0 / COLOR1, saturated, R11 and the
  stage boundary of docs/shader-arithmetic.md), oT0..oT7 (TEXCOORD0..7), oFog (FOG0), oPts
  (PSIZE0). Components the program never writes hold what Windows gives (Wine visual.c
  test_uninitialized_varyings): (1, 1, 1, 1) for oD0, (0, 0, 0, 0) for oD1, (0, 0, 0, 1) for
  the texture coordinates, 0 otherwise.
- **vs_3_0**: every output register declared with a semantic, component by component as the
  dcl masks say; an unwritten component reads 0.
- **fixed-function vertex processing**: COLOR0 / COLOR1 (the lit or vertex colours) and the
  declaration's TEXCOORDn elements as they are.
- **pre-transformed vertices** (POSITIONT, which bypasses any vertex shader, Wine wined3d
  use_vs): every element of the declaration but the position, by its usage and index, and the
  vertex colours (white / black when absent) (Wine visual.c pretransformed_varying_test: a
  ps_3_0 reads BLENDWEIGHT, NORMAL, FOG, DEPTH ... of such vertices).

The *consumer* picks what it reads, with its defaults for what is not produced:

- the fixed-function pixel stage: COLOR0 (default (1, 1, 1, 1)) and COLOR1 (default 0);
- ps_1_x / ps_2_x: v0, v1 = COLOR0, COLOR1 clamped to [0, 1]; tN = TEXCOORDn (default
  (0, 0, 0, 1), test_uninitialized_varyings);
- ps_3_0: each v# from the output with its dcl semantic, component by component (default 0,
  R25), vPos (the pixel's integer coordinates x, y; Wine test_fragment_coords) and vFace (+1 for
  a triangle clockwise on screen, -1 counter-clockwise; +1 for lines and points; Wine
  vface_register_test).

Those become the varyings, interpolated perspective-correct (``Layout``); COLOR varyings are
flat under D3DSHADE_FLAT, everything else is always interpolated.
"""
import numpy as np

from .._ffi import lib
from ..shader import rules
from .fetch import fetch_element
from .shader import execute

R = lib
COLOR, TEXCOORD, POSITION, PSIZE, FOG = (R.D3DDECLUSAGE_COLOR, R.D3DDECLUSAGE_TEXCOORD, R.D3DDECLUSAGE_POSITION,
                                         R.D3DDECLUSAGE_PSIZE, R.D3DDECLUSAGE_FOG)
ONES = np.ones(4)
ZEROS = np.zeros(4)
TEX_DEFAULT = np.array([0.0, 0.0, 0.0, 1.0])


# ---------------------------------------------------------------- producers
def run_vertex_shader(state, desc, first, n, bindings):
    """Run the bound vertex shader over vertices first .. first + n - 1. Returns
    (produced {(usage, index): (n, 4)}, clip (n, 4), psize (n,) or None)."""
    vs = bindings.vs
    prog = vs.program
    v = prog.version
    decl = desc.decl
    by_semantic = {}
    for k in range(decl.num_elements):
        e = decl.elements[k]
        by_semantic.setdefault((e.Usage, e.UsageIndex), k)
    inputs = {}
    for ins in prog.dcls:
        d = ins.dcl
        if d.dst.reg_type != R.D3DSPR_INPUT:
            continue
        k = by_semantic.get((d.usage, d.usage_index))
        # an input the declaration lacks reads 0 (Wine visual.c test_vshader_input: newer
        # Windows drivers give 0 for a missing COLOR0 and for a missing TEXCOORD1)
        inputs[(R.D3DSPR_INPUT, d.dst.index)] = (fetch_element(desc, k, first, n) if k is not None
                                                 else np.zeros((n, 4), np.float32))
    res = execute(prog, bindings.vs_constants(), inputs, n)
    written = res.written
    # D3D9's registers between the stages are float32: every output is rounded to float32 at
    # the stage boundary (so the clip position, and with it the snapped screen position, is
    # the float32 one a driver hands the rasterizer; the C device's VM computes in float32)
    with np.errstate(over="ignore"):
        out = {k: np.asarray(val, np.float64).astype(np.float32).astype(np.float64) for k, val in res.outputs.items()}

    def reg(key, init):
        val = out.get(key)
        if val is None:
            return np.broadcast_to(init, (n, 4)).astype(np.float64)
        return np.where(written[key], val, init)

    produced = {}
    psize = None
    if v.major < 3:
        clip = reg((R.D3DSPR_RASTOUT, R.D3DSRO_POSITION), ZEROS)
        produced[(POSITION, 0)] = clip
        produced[(COLOR, 0)] = rules.sat(reg((R.D3DSPR_ATTROUT, 0), ONES))
        produced[(COLOR, 1)] = rules.sat(reg((R.D3DSPR_ATTROUT, 1), ZEROS))
        for i in range(8):
            produced[(TEXCOORD, i)] = reg((R.D3DSPR_TEXCRDOUT, i), TEX_DEFAULT)
        produced[(FOG, 0)] = reg((R.D3DSPR_RASTOUT, R.D3DSRO_FOG), ZEROS)
        key = (R.D3DSPR_RASTOUT, R.D3DSRO_POINT_SIZE)
        if key in out:
            psize = np.where(written[key][:, 0], out[key][:, 0], state.point_size)
            produced[(PSIZE, 0)] = reg(key, ZEROS)
    else:
        for ins in prog.dcls:
            d = ins.dcl
            if d.dst.reg_type != R.D3DSPR_OUTPUT:
                continue
            sem = (d.usage, d.usage_index)
            val = produced.setdefault(sem, np.zeros((n, 4)))
            src = reg((R.D3DSPR_OUTPUT, d.dst.index), ZEROS)
            for c in d.dst.components:
                val[:, c] = src[:, c]
        clip = produced.get((POSITION, 0), np.zeros((n, 4)))
        if (PSIZE, 0) in produced:
            psize = produced[(PSIZE, 0)][:, 0]
    return produced, clip, psize


def fixed_function_outputs(state, desc, first, n, ff_shader, pretransformed):
    """What fixed-function vertex processing (or pre-transformed vertices) hands a pixel
    shader: {(usage, index): (n, 4)}."""
    diffuse, specular = ff_shader.vertex_colors()
    produced = {(COLOR, 0): np.asarray(diffuse, np.float64), (COLOR, 1): np.asarray(specular, np.float64)}
    decl = desc.decl
    for k in range(decl.num_elements):
        e = decl.elements[k]
        sem = (e.Usage, e.UsageIndex)
        if e.Usage == R.D3DDECLUSAGE_POSITIONT or sem in ((COLOR, 0), (COLOR, 1)):
            continue
        if pretransformed or e.Usage == TEXCOORD:
            produced.setdefault(sem, fetch_element(desc, k, first, n).astype(np.float64))
    return produced


# ---------------------------------------------------------------- consumers
class Layout:
    """The varyings of a draw: 4 columns per (usage, index) the consumer reads, in order, then
    one for vFace when it is read. ``columns[(usage, index)]`` is the first column;
    ``flat_columns`` the COLOR ones (D3DSHADE_FLAT); ``face`` the vFace column or None."""

    def __init__(self, needs, face):
        self.semantics = list(needs)
        self.columns = {sem: 4 * k for k, sem in enumerate(self.semantics)}
        self.width = 4 * len(self.semantics) + (1 if face else 0)
        self.face = 4 * len(self.semantics) if face else None
        flat = np.zeros(self.width, bool)
        for sem, col in self.columns.items():
            if sem[0] == COLOR:
                flat[col:col + 4] = True
        self.flat_columns = flat

    def pack(self, produced, defaults, n):
        vary = np.zeros((n, self.width))
        for sem, col in self.columns.items():
            val = produced.get(sem)
            vary[:, col:col + 4] = val if val is not None else defaults[sem]
        if self.face is not None:
            vary[:, self.face] = 1.0
        return vary

    def get(self, vary, sem):
        col = self.columns[sem]
        return vary[:, col:col + 4]


def pixel_needs(program):
    """{(usage, index): default} a pixel shader reads, and whether it reads vFace."""
    v = program.version
    needs = {}
    face = False
    if v.major < 3:
        named = set()
        for ins in program.instructions:
            for o in ([ins.dst] if ins.dst is not None else []) + list(ins.srcs):
                named.add((o.reg_type, o.index))
        for t, i in sorted(named):
            if t == R.D3DSPR_INPUT:
                needs[(COLOR, i)] = ONES if i == 0 else ZEROS
            elif t == R.D3DSPR_TEXTURE:
                needs[(TEXCOORD, i)] = TEX_DEFAULT
    else:
        for ins in program.dcls:
            d = ins.dcl
            if d.dst.reg_type == R.D3DSPR_INPUT:
                needs.setdefault((d.usage, d.usage_index), ZEROS)
            elif d.dst.reg_type == R.D3DSPR_MISCTYPE and d.dst.index == 1:
                face = True
    return needs, face


class ProgrammableStage:
    """The pipeline's "shader" object when a vertex or pixel shader is bound: the varyings'
    layout, the fixed-function pixel stage's colours (``colors``), ProcessVertices' colours
    (``vertex_colors``) and the pixel shader (``run_pixel``)."""

    per_pixel = False

    def __init__(self, state, produced, layout, defaults, n, ps=None, ps_constants=None):
        self.state = state
        self.layout = layout
        self.produced = produced
        self.defaults = defaults
        self.n = n
        self.ps = ps
        self.ps_constants = ps_constants
        self.vary = layout.pack(produced, defaults, n)

    def colors(self, vary):
        return self.layout.get(vary, (COLOR, 0)), self.layout.get(vary, (COLOR, 1))

    def vertex_colors(self):
        c0 = self.produced.get((COLOR, 0))
        c1 = self.produced.get((COLOR, 1))
        n = self.n
        return (c0 if c0 is not None else np.ones((n, 4)), c1 if c1 is not None else np.zeros((n, 4)))

    def run_pixel(self, x, y, vary):
        """Run the pixel shader on fragments at (x, y) with their interpolated varyings.
        Returns (colour (m, 4), depth (m,) or None, killed (m,) bool)."""
        prog = self.ps.program
        v = prog.version
        m = len(x)
        lay = self.layout
        inputs = {}
        misc = {}
        if v.major < 3:
            for (usage, i) in lay.semantics:
                val = lay.get(vary, (usage, i))
                if usage == COLOR:
                    inputs[(R.D3DSPR_INPUT, i)] = rules.sat(val)     # ps_1_x / ps_2_x colours are [0, 1]
                else:
                    inputs[(R.D3DSPR_TEXTURE, i)] = val
        else:
            for ins in prog.dcls:
                d = ins.dcl
                if d.dst.reg_type == R.D3DSPR_INPUT:
                    key = (R.D3DSPR_INPUT, d.dst.index)
                    reg = inputs.setdefault(key, np.zeros((m, 4)))
                    val = lay.get(vary, (d.usage, d.usage_index))
                    for c in d.dst.components:
                        reg[:, c] = val[:, c]
            misc[0] = np.stack([x, y, np.zeros(m), np.zeros(m)], axis=1).astype(np.float64)
            if lay.face is not None:
                misc[1] = np.repeat(vary[:, lay.face][:, None], 4, axis=1)
        res = execute(prog, self.ps_constants, inputs, m, misc)
        color = res.outputs.get((R.D3DSPR_COLOROUT, 0))
        if color is None:
            color = np.zeros((m, 4))
        depth = None
        dk = (R.D3DSPR_DEPTHOUT, 0)
        if dk in res.outputs:
            depth = res.outputs[dk][:, 0]
        return color, depth, res.killed


def build(state, desc, first, n, bindings, uses_vs, ff_shader=None):
    """The programmable stage of a draw. Returns (ProgrammableStage, clip or None, psize or
    None): clip and psize come from the vertex shader (None: the fixed-function vertex stage
    computed them)."""
    clip = psize = None
    if uses_vs:
        produced, clip, psize = run_vertex_shader(state, desc, first, n, bindings)
    else:
        produced = fixed_function_outputs(state, desc, first, n, ff_shader, state.pretransformed)
    ps = bindings.ps
    if ps is not None:
        needs, face = pixel_needs(ps.program)
        constants = bindings.ps_constants()
    else:
        needs, face = {(COLOR, 0): ONES, (COLOR, 1): ZEROS}, False
        constants = None
    layout = Layout(needs, face)
    stage = ProgrammableStage(state, produced, layout, needs, n, ps, constants)
    return stage, clip, psize
