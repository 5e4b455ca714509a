"""The fixed-function texture stages with textures, on the reference device
(docs/behaviour.md §13.6).

When a stage of the cascade (d3d9emu.texstages.used_stages) reads a bound texture, the draw's
fixed-function "shader" (vertex.Shader) is wrapped in a ``TexturedStage``: the varyings gain
four columns of texture coordinates per such stage, and each fragment's colour is the cascade:

1. **Coordinates** (per vertex): D3DTSS_TEXCOORDINDEX's low word names the declaration's
   TEXCOORDn element (a missing one reads (0, 0, 0, 1)); its D3DTSS_TCI_* mode may generate
   them instead from the camera-space normal, position or reflection vector
   r = u - 2 (n . u) n (u the unit vector from the eye to the vertex with
   D3DRS_LOCALVIEWER, else (0, 0, 1)). With D3DTSS_TEXTURETRANSFORMFLAGS COUNT2..4 the vector -
   its c components, then 1, then 0s (so a 2D coordinate's translation is the matrix's
   third row, as D3D9 defines it) - is multiplied by D3DTS_TEXTUREn; COUNT1 and
   pre-transformed vertices are not transformed. With PROJECTED, the coordinates are divided
   by component n per pixel, after interpolation.
2. **Sampling** (per pixel): d3d9emu.ref.sampler with the stage's sampler states; the level of
   detail from the 2x2 quad's differences of the coordinates (raster.Fragments.quad).
3. **The cascade**: CURRENT starts as the diffuse colour, TEMP as 0; each stage computes its
   COLOROP over rgb and ALPHAOP over alpha from its arguments (D3DTA_DIFFUSE, CURRENT,
   TEXTURE, TFACTOR, SPECULAR, TEMP, CONSTANT, with COMPLEMENT 1 - x and ALPHAREPLICATE),
   saturates the result and writes it to RESULTARG (CURRENT or TEMP). ALPHAOP DISABLE under an
   enabled COLOROP keeps the current alpha; DOTPRODUCT3 as COLOROP writes alpha too. Then with
   D3DRS_SPECULARENABLE the specular rgb is added.

PREMODULATE, BUMPENVMAP, BUMPENVMAPLUMINANCE and D3DTSS_TCI_SPHEREMAP raise E_NOTIMPL at the
draw: they are not implemented (none of the textbook samples uses them).
"""
import numpy as np

from .._ffi import lib
from ..hresult import D3DError
from ..texstages import used_stages
from . import sampler
from .fetch import fetch_element
from .state import color_from_dword, matrix

R = lib
_COMPONENTS = {R.D3DDECLTYPE_FLOAT1: 1, R.D3DDECLTYPE_FLOAT2: 2, R.D3DDECLTYPE_FLOAT3: 3}
_NOT_DONE = {R.D3DTOP_PREMODULATE: "D3DTOP_PREMODULATE", R.D3DTOP_BUMPENVMAP: "D3DTOP_BUMPENVMAP",
             R.D3DTOP_BUMPENVMAPLUMINANCE: "D3DTOP_BUMPENVMAPLUMINANCE"}


def _not_done(what):
    return D3DError(R.E_NOTIMPL, "the reference device does not implement %s yet" % what)


class _Stage:
    """One used stage: its state row, texture, sampler states and coordinate columns."""

    def __init__(self, k, row, tex, samp, col, count, projected):
        self.k, self.row, self.tex, self.samp = k, row, tex, samp
        self.col, self.count, self.projected = col, count, projected


def wrap(device, state, desc, first, n, verts, ff):
    """The draw's fixed-function shader, wrapped in a TexturedStage when a used stage reads a
    bound texture (verts.vary gains the coordinates); ff itself otherwise."""
    used = used_stages(device)
    if not any(reads for _, reads in used):
        return ff
    stage = TexturedStage(device, state, desc, first, n, verts, ff, used)
    verts.vary = stage.vary
    return stage


class TexturedStage:
    textured = True
    ps = None

    def __init__(self, device, state, desc, first, n, verts, ff, used):
        self.state, self.ff = state, ff
        self.per_pixel = ff.per_pixel
        self.inputs = ff.inputs
        rs = state.rs
        self.tfactor = color_from_dword(rs[R.D3DRS_TEXTUREFACTOR])
        states = device._stages.states
        base = np.asarray(verts.vary, np.float64)
        self.k0 = base.shape[1]
        columns = [base]
        self.stages = []
        for k, reads in used:
            row = [int(v) for v in states[k]]
            for op in (row[R.D3DTSS_COLOROP], row[R.D3DTSS_ALPHAOP]):
                if op in _NOT_DONE:
                    raise _not_done("%s (texture stage %d)" % (_NOT_DONE[op], k))
            tex = col = None
            count, projected = 0, False
            if reads:
                tex = device._samplers.textures[k]
                coords, count, projected = self._coordinates(device, desc, first, n, k, row)
                col = sum(c.shape[1] for c in columns)
                columns.append(coords)
            self.stages.append(_Stage(k, row, tex, device._samplers.states[k].copy(), col, count, projected))
        self.vary = np.concatenate(columns, axis=1)
        # colours stay flat under D3DSHADE_FLAT, coordinates are always interpolated
        flat = np.zeros(self.vary.shape[1], bool)
        flat[:self.k0] = True
        state.flat_columns = flat
        state.needs_quads = True

    # ---------------------------------------------------------------- per vertex
    def _coordinates(self, device, desc, first, n, k, row):
        index = row[R.D3DTSS_TEXCOORDINDEX]
        tset, mode = index & 0xFFFF, index & 0xFFFF0000
        if mode == R.D3DTSS_TCI_PASSTHRU:
            decl = desc.decl
            elem = None
            for e in range(decl.num_elements):
                el = decl.elements[e]
                if el.Usage == R.D3DDECLUSAGE_TEXCOORD and el.UsageIndex == tset:
                    elem = e
                    break
            if elem is None:
                tc = np.tile([0.0, 0.0, 0.0, 1.0], (n, 1))
                comps = 4
            else:
                tc = fetch_element(desc, elem, first, n).astype(np.float64)
                comps = _COMPONENTS.get(decl.elements[elem].Type, 4)
        elif mode == R.D3DTSS_TCI_SPHEREMAP:
            raise _not_done("D3DTSS_TCI_SPHEREMAP (texture stage %d)" % k)
        else:
            if self.state.pretransformed:
                raise D3DError(R.D3DERR_INVALIDCALL, "texture stage %d generates coordinates in camera space, "
                               "but the vertices are pre-transformed (D3DFVF_XYZRHW)" % k)
            V, N = _camera_space(self.state, self.inputs)
            if mode == R.D3DTSS_TCI_CAMERASPACENORMAL:
                g = N
            elif mode == R.D3DTSS_TCI_CAMERASPACEPOSITION:
                g = V
            else:
                if self.state.rs[R.D3DRS_LOCALVIEWER]:
                    with np.errstate(invalid="ignore", divide="ignore"):
                        u = V / np.linalg.norm(V, axis=1, keepdims=True)
                else:
                    u = np.tile([0.0, 0.0, 1.0], (n, 1))
                g = u - 2.0 * np.sum(N * u, axis=1, keepdims=True) * N
            tc = np.concatenate([g, np.ones((n, 1))], axis=1)
            comps = 3
        flags = row[R.D3DTSS_TEXTURETRANSFORMFLAGS]
        count = flags & ~R.D3DTTFF_PROJECTED
        projected = bool(flags & R.D3DTTFF_PROJECTED) and count > 1
        # COUNT1 and pre-transformed vertices leave the coordinates alone (Wine visual.c
        # texture_transform_flags_test, on Windows: a zero matrix with COUNT1 still samples the
        # vertex's (u, v), and so do XYZRHW vertices with COUNT2)
        if count > 1 and not self.state.pretransformed:
            vec = np.zeros((n, 4))
            vec[:, :comps] = tc[:, :comps]
            if comps < 4:
                vec[:, comps] = 1.0
            m = matrix(device.GetTransform(R.D3DTS_TEXTURE0 + k))
            tc = vec @ m
            if count < 4:
                tc[:, count:] = 0.0
        return tc, count, projected

    # ---------------------------------------------------------------- per pixel
    def colors(self, vary):
        return self.ff.colors(vary[:, :self.k0])

    def vertex_colors(self):
        return self.ff.vertex_colors()

    def _uv(self, st, vary):
        """The coordinates sampled: (u, v) for a 2D texture, the direction (x, y, z) for a
        cube map; PROJECTED divides them by component n."""
        tc = vary[..., st.col:st.col + 3]
        if st.projected:
            q = vary[..., st.col + st.count - 1:st.col + st.count]
            with np.errstate(divide="ignore", invalid="ignore"):
                return tc / q
        return tc

    def _sample(self, st, x, y, vary, quad):
        uv = self._uv(st, vary)
        quv = self._uv(st, quad)                                  # (m, 4, 3)
        r, c = (y & 1), (x & 1)
        idx = np.arange(len(x))
        ddx = quv[idx, 2 * r + 1] - quv[idx, 2 * r]
        ddy = quv[idx, 2 + c] - quv[idx, c]
        return sampler.sample_any(st.tex, st.samp, uv, ddx, ddy)

    def run_pixel(self, x, y, vary, quad):
        diffuse, specular = self.ff.colors(vary[:, :self.k0])
        diffuse = np.clip(np.asarray(diffuse, np.float64), 0.0, 1.0)
        specular = np.clip(np.asarray(specular, np.float64), 0.0, 1.0)
        m = len(x)
        current = diffuse.copy()
        temp = np.zeros((m, 4))
        for st in self.stages:
            row = st.row
            texel = self._sample(st, x, y, vary, quad) if st.tex is not None else np.zeros((m, 4))
            regs = {R.D3DTA_DIFFUSE: diffuse, R.D3DTA_CURRENT: current, R.D3DTA_TEXTURE: texel,
                    R.D3DTA_TFACTOR: np.broadcast_to(self.tfactor, (m, 4)), R.D3DTA_SPECULAR: specular,
                    R.D3DTA_TEMP: temp, R.D3DTA_CONSTANT: np.broadcast_to(color_from_dword(row[R.D3DTSS_CONSTANT]),
                                                                        (m, 4))}

            def arg(t):
                v = regs.get(t & 0xF, current)
                if t & R.D3DTA_ALPHAREPLICATE:
                    v = np.repeat(v[:, 3:4], 4, axis=1)
                if t & R.D3DTA_COMPLEMENT:
                    v = 1.0 - v
                return v

            cop, aop = row[R.D3DTSS_COLOROP], row[R.D3DTSS_ALPHAOP]
            ca = [arg(row[t]) for t in (R.D3DTSS_COLORARG0, R.D3DTSS_COLORARG1, R.D3DTSS_COLORARG2)]
            aa = [arg(row[t]) for t in (R.D3DTSS_ALPHAARG0, R.D3DTSS_ALPHAARG1, R.D3DTSS_ALPHAARG2)]
            ctx = (diffuse, texel, current)
            out = np.empty((m, 4))
            out[:, :3] = _op(cop, ca, ctx, self.tfactor)[:, :3]
            if aop == R.D3DTOP_DISABLE:
                out[:, 3] = current[:, 3]
            else:
                out[:, 3] = _op(aop, aa, ctx, self.tfactor)[:, 3]
            if cop == R.D3DTOP_DOTPRODUCT3:
                out[:, 3] = _op(cop, ca, ctx, self.tfactor)[:, 3]
            out = np.clip(out, 0.0, 1.0)
            if row[R.D3DTSS_RESULTARG] == R.D3DTA_TEMP:
                temp = out
            else:
                current = out
        if self.state.specular:
            current = current.copy()
            current[:, :3] += specular[:, :3]
        return current, None, np.zeros(m, bool)


def _camera_space(state, inputs):
    """Camera-space positions and normals (normalised with D3DRS_NORMALIZENORMALS; 0 without
    a normal) of the draw's vertices."""
    p = inputs.position.astype(np.float64)
    V = p @ state.wv[:, :3]
    if inputs.normal is None:
        return V, np.zeros_like(V)
    N = inputs.normal[:, :3].astype(np.float64) @ state.normal_matrix
    if state.rs[R.D3DRS_NORMALIZENORMALS]:
        with np.errstate(invalid="ignore", divide="ignore"):
            ln = np.linalg.norm(N, axis=1, keepdims=True)
            N = np.where(ln > 0, N / ln, 0.0)
    return V, N


def _op(op, args, ctx, tfactor):
    """A D3DTOP over all four channels of its arguments (arg0, arg1, arg2)."""
    a0, a1, a2 = args
    diffuse, texel, current = ctx
    if op == R.D3DTOP_SELECTARG1:
        return a1
    if op == R.D3DTOP_SELECTARG2:
        return a2
    if op == R.D3DTOP_MODULATE:
        return a1 * a2
    if op == R.D3DTOP_MODULATE2X:
        return 2.0 * a1 * a2
    if op == R.D3DTOP_MODULATE4X:
        return 4.0 * a1 * a2
    if op == R.D3DTOP_ADD:
        return a1 + a2
    if op == R.D3DTOP_ADDSIGNED:
        return a1 + a2 - 0.5
    if op == R.D3DTOP_ADDSIGNED2X:
        return 2.0 * (a1 + a2 - 0.5)
    if op == R.D3DTOP_SUBTRACT:
        return a1 - a2
    if op == R.D3DTOP_ADDSMOOTH:
        return a1 + a2 - a1 * a2
    if op in (R.D3DTOP_BLENDDIFFUSEALPHA, R.D3DTOP_BLENDTEXTUREALPHA, R.D3DTOP_BLENDFACTORALPHA,
              R.D3DTOP_BLENDCURRENTALPHA):
        src = {R.D3DTOP_BLENDDIFFUSEALPHA: diffuse, R.D3DTOP_BLENDTEXTUREALPHA: texel,
               R.D3DTOP_BLENDCURRENTALPHA: current}.get(op)
        alpha = src[:, 3:4] if src is not None else np.full((len(a1), 1), tfactor[3])
        return a1 * alpha + a2 * (1.0 - alpha)
    if op == R.D3DTOP_BLENDTEXTUREALPHAPM:
        return a1 + a2 * (1.0 - texel[:, 3:4])
    if op == R.D3DTOP_MODULATEALPHA_ADDCOLOR:
        return a1 + a1[:, 3:4] * a2
    if op == R.D3DTOP_MODULATECOLOR_ADDALPHA:
        return a1 * a2 + a1[:, 3:4]
    if op == R.D3DTOP_MODULATEINVALPHA_ADDCOLOR:
        return (1.0 - a1[:, 3:4]) * a2 + a1
    if op == R.D3DTOP_MODULATEINVCOLOR_ADDALPHA:
        return (1.0 - a1) * a2 + a1[:, 3:4]
    if op == R.D3DTOP_DOTPRODUCT3:
        d = 4.0 * np.sum((a1[:, :3] - 0.5) * (a2[:, :3] - 0.5), axis=1, keepdims=True)
        return np.repeat(d, 4, axis=1)
    if op == R.D3DTOP_MULTIPLYADD:
        return a0 + a1 * a2
    if op == R.D3DTOP_LERP:
        return a0 * a1 + (1.0 - a0) * a2
    return current                                           # DISABLE (not reached)
