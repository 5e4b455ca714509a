"""The vertex stage: transform to clip space, clip codes, projection, and per-vertex colours.

For each vertex of the draw this computes, in float64:

* its clip-space position. A transformed vertex goes through WVP (state.py)::

      clip_j = x m[0][j] + y m[1][j] + z m[2][j] + w m[3][j]      (summed left to right)

  A pre-transformed (XYZRHW) vertex already holds screen x, y, depth z and rhw = 1/w (rhw 0 is
  read as 1, as Wine and DXVK do, docs/behaviour.md §6.5); its clip position is rebuilt from the viewport,
  ``(((x - vx) (2/vw) - 1) cw, (1 - (y - vy) (2/vh)) cw, z cw, cw)`` with cw = 1/rhw, only so it
  can be clipped like any other vertex. It keeps its own x, y exactly, is never lit, and
  sz = float32(MinZ + z (MaxZ - MinZ));
* its clip code (clip.py; for a pre-transformed vertex tested on the screen values,
  ``pretransformed_codes``);
* for a vertex inside the clip volume, its screen position (``project``);
* its *varyings*, the numbers the rasterizer interpolates: the diffuse and specular colours
  (Gouraud and flat shading), or, for per-pixel lighting (D3DSHADE_PHONG), what the lighting
  equation needs — camera-space position V, normal N and its length |N|, and the four material
  colours. ``Shader.colors`` turns interpolated varyings into the fragment's diffuse and
  specular.

D3DSHADE_PHONG (a d3d9emu extension: D3D9 drivers draw it as Gouraud) is defined so that a
pixel at a vertex gets exactly that vertex's Gouraud colour: the interpolated normal is
renormalised, then — without D3DRS_NORMALIZENORMALS — scaled back to the interpolated length,
so non-unit normals scale the dot products as they do per vertex; with NORMALIZENORMALS it
stays unit length. With lighting off (or pre-transformed vertices) PHONG is Gouraud.
"""
import numpy as np

from .. import _ffi
from . import lighting
from .clip import INVALID, clip_codes
from .state import GUARD_BAND

lib = _ffi.lib


def project(state, clip):
    """Clip coordinates (..., 4) -> screen sx, sy (float64), sz, rhw (float64 holding float32).

    sx = vx + (1 + x/w) vw/2, sy = vy + (1 - y/w) vh/2 (screen y grows downward),
    sz = MinZ + (z/w) (MaxZ - MinZ) rounded to float32, rhw = 1/w rounded to float32."""
    x, y, z, w = clip[..., 0], clip[..., 1], clip[..., 2], clip[..., 3]
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        sx = state.vx + (1.0 + x / w) * (state.vw * 0.5)
        sy = state.vy + (1.0 - y / w) * (state.vh * 0.5)
        sz = np.float32(state.minz + (z / w) * (state.maxz - state.minz)).astype(np.float64)
        rhw = np.float32(1.0 / w).astype(np.float64)
    return sx, sy, sz, rhw


def pretransformed_codes(q, rhw, cw, zclip=True):
    """Clip codes of pre-transformed vertices, tested on their own screen values (exact, no
    division): outside w > 0 when rhw <= 0, near when z < 0, far when z > 1, and the guard
    band when x or y is beyond +-16384 pixels (near and far only when ``zclip``, DrawState.pt_zclip).
    The bits are those of clip.clip_codes."""
    x, y, z = q[:, 0], q[:, 1], q[:, 2]
    gb = GUARD_BAND
    code = np.zeros(len(q), np.int64)
    for bit, outside in enumerate([~(rhw > 0.0), (z < 0.0) & zclip, (z > 1.0) & zclip, x < -gb, x > gb, y > gb, y < -gb]):
        code |= np.where(outside, 1 << bit, 0)
    finite = np.isfinite(q).all(axis=1) & np.isfinite(cw)
    return np.where(finite, code, INVALID)


class Vertices:
    """The transformed vertices of a draw (arrays over the vertex run).

    clip (n, 4) clip coordinates; code (n,) clip codes; sx, sy, sz, rhw (n,) the screen
    position — meaningful where code == 0, and always for pre-transformed vertices; psize (n,)
    point sizes (float32 values); vary (n, k) varyings."""

    def __init__(self, clip, code, screen, psize, vary):
        self.clip, self.code = clip, code
        self.sx, self.sy, self.sz, self.rhw = screen
        self.psize, self.vary = psize, vary


class Shader:
    """What the rasterizer interpolates, and how a fragment gets its colours from it."""

    def __init__(self, state, inputs):
        self.state = state
        self.inputs = inputs
        self.params = lighting.LightingParams(state) if state.lit else None
        self.per_pixel = state.phong

    # --- per vertex
    def camera_space(self, normalize=True):
        """Camera-space position V = (x, y, z, w) x World x View and normal N = n x
        invT(World x View) (normalised when D3DRS_NORMALIZENORMALS and ``normalize``; None
        without a normal)."""
        st, inp = self.state, self.inputs
        p = inp.position.astype(np.float64)
        wv = st.wv
        V = np.stack([p[:, 0] * wv[0, j] + p[:, 1] * wv[1, j] + p[:, 2] * wv[2, j] + p[:, 3] * wv[3, j]
                      for j in range(3)], axis=1)
        N = None
        if inp.normal is not None:
            n = inp.normal.astype(np.float64)
            m = st.normal_matrix
            with np.errstate(invalid="ignore", over="ignore"):
                N = np.stack([n[:, 0] * m[0, j] + n[:, 1] * m[1, j] + n[:, 2] * m[2, j] for j in range(3)], axis=1)
                if normalize and self.params.normalize:
                    N = lighting.normalize(N)
        return V, N

    def vertex_varyings(self):
        """(n, k) float64 varyings of the draw's vertices."""
        st, inp = self.state, self.inputs
        n = inp.n
        if not st.lit:
            # Lighting off or pre-transformed: the vertex colours, else white and black (§3.6).
            diffuse = inp.color0 if inp.color0 is not None else np.ones((n, 4), np.float32)
            specular = inp.color1 if inp.color1 is not None else np.zeros((n, 4), np.float32)
            return np.concatenate([diffuse, specular], axis=1).astype(np.float64)
        Cd, Ca, Cs, Ce = lighting.material_sources(st, inp)
        if self.per_pixel:
            V, N = self.camera_space(normalize=False)
            N = N if N is not None else np.zeros((n, 3))
            length = np.sqrt(lighting.dot(N, N))[:, None]
            return np.concatenate([V, N, length, Cd, Ca, Cs, Ce], axis=1)
        V, N = self.camera_space()
        diffuse, specular = lighting.light(self.params, V, N, Cd, Ca, Cs, Ce)
        return np.concatenate([diffuse, specular], axis=1)

    def vertex_colors(self):
        """(diffuse, specular) per vertex, (n, 4) each — what ProcessVertices reports. Under
        per-pixel lighting this is the same equation evaluated at the vertices."""
        if self.per_pixel:
            vary = self.vertex_varyings()
            return self.colors(vary)
        vary = self.vertex_varyings()
        return vary[:, 0:4], vary[:, 4:8]

    # --- per fragment
    def colors(self, vary):
        """Interpolated varyings (m, k) -> (diffuse (m, 4), specular (m, 4)) of the fragments."""
        if not self.per_pixel:
            return vary[:, 0:4], vary[:, 4:8]
        V, N, length = vary[:, 0:3], vary[:, 3:6], vary[:, 6:7]
        if self.inputs.normal is None:
            N = None
        elif self.params.normalize:
            N = lighting.normalize(N)
        else:
            N = lighting.normalize(N) * length
        Cd, Ca, Cs, Ce = vary[:, 7:11], vary[:, 11:15], vary[:, 15:19], vary[:, 19:23]
        return lighting.light(self.params, V, N, Cd, Ca, Cs, Ce)


def process(state, inputs):
    """Run the vertex stage over the fetched inputs. Returns (Vertices, Shader)."""
    q = inputs.position.astype(np.float64)          # the float32 inputs, exactly
    x, y, z, w = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        if state.pretransformed:
            rhw = np.where(w == 0.0, 1.0, w)
            cw = 1.0 / rhw
            clip = np.stack([((x - state.vx) * (2.0 / state.vw) - 1.0) * cw,
                             (1.0 - (y - state.vy) * (2.0 / state.vh)) * cw,
                             z * cw,
                             cw], axis=1)
            code = pretransformed_codes(q, rhw, cw, state.pt_zclip)
            sz = np.float32(state.minz + z * (state.maxz - state.minz)).astype(np.float64)
            screen = (x, y, sz, np.float32(rhw).astype(np.float64))
        else:
            m = state.wvp
            clip = np.stack([x * m[0, j] + y * m[1, j] + z * m[2, j] + w * m[3, j] for j in range(4)], axis=1)
            code = clip_codes(state, clip)
            screen = project(state, clip)
    if inputs.psize is not None:
        psize = inputs.psize.astype(np.float64)
    else:
        psize = np.full(inputs.n, state.point_size)
    shader = Shader(state, inputs)
    return Vertices(clip, code, screen, psize, shader.vertex_varyings()), shader


def process_programmable(state, desc, first, n, bindings, uses_vs):
    """The vertex stage of a draw with a vertex or pixel shader bound (ref/linkage.py): the
    vertex shader's outputs, or fixed-function processing of the draw's vertices, and the
    varyings the pixel stage reads. Returns (Vertices, linkage.ProgrammableStage)."""
    from . import linkage
    from .fetch import Inputs
    if uses_vs:
        stage, clip, psize = linkage.build(state, desc, first, n, bindings, True)
        code = clip_codes(state, clip)
        screen = project(state, clip)
        if psize is None:
            psize = np.full(n, state.point_size)
        verts = Vertices(clip, code, screen, psize, stage.vary)
    else:
        verts, ff = process(state, Inputs(desc, first, n))
        stage, _, _ = linkage.build(state, desc, first, n, bindings, False, ff)
        verts.vary = stage.vary
    state.flat_columns = stage.layout.flat_columns
    return verts, stage
