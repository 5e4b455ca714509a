"""The device state one draw reads, taken from the shared C struct and turned into plain numbers.

The front end (d3d9emu/device.py) validates every call and stores the result in
``struct d3d9emu_state``, which both backends read. At the start of a draw the reference device
copies what it needs out of that struct into a ``DrawState``: Python floats and float64 numpy
arrays, with every derived quantity (matrix products, the guard band in NDC, the raster
rectangle, which fragment operations are on) computed once, here, in one readable place.

Nothing in this module draws. Its numbers are shared by every stage, and two of them are part
of the contract with the C device so that both snap every vertex to the same sub-pixel:

* positions go through ``WVP = (World x View) x Projection`` built from the float32 matrices
  in float64, each element summed left to right (see ``mat_mul``);
* the guard band is +-16384 pixels (``D3D9EMU_GUARD_BAND``) expressed in NDC.
"""
import struct

import numpy as np

from .._ffi import lib

FLT_MAX = float(np.finfo(np.float32).max)
GUARD_BAND = float(lib.D3D9EMU_GUARD_BAND)
SUBPIXEL = 1 << lib.D3D9EMU_SUBPIXEL_BITS        # 256 snapped units per pixel
MAX_POINT_SIZE = float(lib.D3D9EMU_MAX_POINT_SIZE)

# Depth formats: (bits of the unorm value, or 0 for a float buffer).
DEPTH_BITS = {
    lib.D3DFMT_D16: 16, lib.D3DFMT_D16_LOCKABLE: 16,
    lib.D3DFMT_D24S8: 24, lib.D3DFMT_D24X8: 24,
    lib.D3DFMT_D32: 32,
    lib.D3DFMT_D32F_LOCKABLE: 0,
}


def dword_to_float(value):
    """The float32 whose bits a float render state (POINTSIZE, ...) holds, as a Python float."""
    return struct.unpack("<f", struct.pack("<I", value & 0xFFFFFFFF))[0]


def color_from_dword(c):
    """A D3DCOLOR 0xAARRGGBB as (r, g, b, a) floats in [0, 1]."""
    return np.array([(c >> 16) & 0xFF, (c >> 8) & 0xFF, c & 0xFF, (c >> 24) & 0xFF], np.float64) / 255.0


def color_value(cv):
    """A D3DCOLORVALUE (cffi) as a float64 array (r, g, b, a)."""
    return np.array([cv.r, cv.g, cv.b, cv.a], np.float64)


def matrix(m):
    """A D3DMATRIX (cffi, float32) as a 4x4 float64 array; m[i][j] is _{i+1}{j+1}."""
    return np.array([[m.m[i][j] for j in range(4)] for i in range(4)], np.float64)


def mat_mul(a, b):
    """a x b for row vectors (apply a, then b), in float64.

    Each element is summed strictly left to right, a0*b0 + a1*b1 + a2*b2 + a3*b3, with Python
    floats (IEEE double, no fused multiply-add): the C device builds its matrices in exactly
    this order, so both agree to the last bit."""
    out = np.empty((4, 4), np.float64)
    for i in range(4):
        for j in range(4):
            out[i, j] = (float(a[i, 0]) * float(b[0, j]) + float(a[i, 1]) * float(b[1, j])
                         + float(a[i, 2]) * float(b[2, j]) + float(a[i, 3]) * float(b[3, j]))
    return out


def normal_matrix(wv):
    """Inverse transpose of the upper 3x3 of World x View: normals to camera space (docs/behaviour.md §1.3).

    Written with cofactors, inverse-transpose = cofactor matrix / determinant. A singular
    matrix (determinant exactly 0, or not finite) gives the identity, as DXVK does. A
    non-affine World x View (last column not (0, 0, 0, 1)) takes the upper 3x3 of the full
    4x4 inverse transpose, which can send normals to zero (Wine visual.c lighting_test: "Lit
    quad with non-affine matrix" is black on Windows)."""
    if wv[0, 3] != 0.0 or wv[1, 3] != 0.0 or wv[2, 3] != 0.0 or wv[3, 3] != 1.0:
        det = np.linalg.det(wv)
        if det == 0.0 or not np.isfinite(det):
            return np.eye(3)
        return np.linalg.inv(wv).T[:3, :3].copy()
    m = wv[:3, :3]
    cof = np.empty((3, 3), np.float64)
    for i in range(3):
        for j in range(3):
            r0, r1 = [r for r in range(3) if r != i]
            c0, c1 = [c for c in range(3) if c != j]
            minor = m[r0, c0] * m[r1, c1] - m[r0, c1] * m[r1, c0]
            cof[i, j] = minor if (i + j) % 2 == 0 else -minor
    det = m[0, 0] * cof[0, 0] + m[0, 1] * cof[0, 1] + m[0, 2] * cof[0, 2]
    if det == 0.0 or not np.isfinite(det):
        return np.eye(3)
    return cof / det


class DrawState:
    """Everything one draw reads, as plain Python / float64 values.

    Attributes are named after the render states and the symbols of docs/behaviour.md; see the comments."""

    def __init__(self, device, decl):
        s = device._state
        self.device = device             # for the samplers and texture stages (ref/sampler.py)
        rs = [int(v) for v in s.rs]
        self.rs = rs
        self.pretransformed = bool(decl.pretransformed)

        # --- transforms (docs/behaviour.md §1.3): WVP for positions, WV and its normal matrix for lighting
        self.world, self.view, self.projection = matrix(s.world), matrix(s.view), matrix(s.projection)
        self.wv = mat_mul(self.world, self.view)
        self.wvp = mat_mul(self.wv, self.projection)
        self.normal_matrix = normal_matrix(self.wv)

        # --- viewport (docs/behaviour.md §1.5) and guard band in NDC (the +-16384 pixel square)
        vp = s.viewport
        self.vx, self.vy = float(vp.X), float(vp.Y)
        self.vw, self.vh = float(vp.Width), float(vp.Height)
        self.minz, self.maxz = float(vp.MinZ), float(vp.MaxZ)     # float32 values
        if not self.maxz > self.minz:
            # MaxZ <= MinZ draws as MaxZ = MinZ + 0.001, in float32 (DXVK SetViewport; §1.5)
            self.maxz = float(np.float32(vp.MinZ) + np.float32(0.001))
        # pre-transformed z outside [0, 1] is clipped only with a depth test (Wine visual.c
        # zenable_test: ZENABLE FALSE, or no depth surface, draws it; docs/behaviour.md §6.5)
        self.pt_zclip = rs[lib.D3DRS_ZENABLE] != lib.D3DZB_FALSE and device._depth is not None
        gb = GUARD_BAND
        self.gb_xlo = (-gb - self.vx) * 2.0 / self.vw - 1.0
        self.gb_xhi = (gb - self.vx) * 2.0 / self.vw - 1.0
        self.gb_ylo = 1.0 - (gb - self.vy) * 2.0 / self.vh
        self.gb_yhi = 1.0 - (-gb - self.vy) * 2.0 / self.vh

        # --- raster rectangle [x0, x1) x [y0, y1): viewport, target, a bound depth surface
        # (never drawn past when it is smaller than the target, as in C) and the scissor
        rt = device._render_target
        x0, y0 = int(vp.X), int(vp.Y)
        x1, y1 = min(int(vp.X + vp.Width), rt.width), min(int(vp.Y + vp.Height), rt.height)
        if device._depth is not None:
            x1, y1 = min(x1, device._depth.width), min(y1, device._depth.height)
        if rs[lib.D3DRS_SCISSORTESTENABLE]:
            sc = s.scissor
            x0, y0 = max(x0, sc.left), max(y0, sc.top)
            x1, y1 = min(x1, sc.right), min(y1, sc.bottom)
        self.rect = (x0, y0, x1, y1)

        # --- primitive state
        self.cull = rs[lib.D3DRS_CULLMODE]
        self.fill = rs[lib.D3DRS_FILLMODE]
        self.shade = rs[lib.D3DRS_SHADEMODE]
        self.flat = self.shade == lib.D3DSHADE_FLAT
        self.flat_columns = None        # the varyings flat shading applies to (ref/linkage.py); None: all
        self.needs_quads = False        # fragments carry their 2x2 quad's varyings (textures; ref/raster.py)
        self.last_pixel = rs[lib.D3DRS_LASTPIXEL] != 0
        self.point_size = dword_to_float(rs[lib.D3DRS_POINTSIZE])
        self.point_min = dword_to_float(rs[lib.D3DRS_POINTSIZE_MIN])
        self.point_max = dword_to_float(rs[lib.D3DRS_POINTSIZE_MAX])

        # --- lighting (docs/behaviour.md §3): on for transformed vertices with D3DRS_LIGHTING
        self.lit = rs[lib.D3DRS_LIGHTING] != 0 and not self.pretransformed
        self.specular = rs[lib.D3DRS_SPECULARENABLE] != 0
        # Per-pixel lighting (D3DSHADE_PHONG) only means something when there is lighting.
        self.phong = self.lit and self.shade == lib.D3DSHADE_PHONG
        self.material = s.material
        self.lights = [s.lights[i] for i in range(min(int(s.num_lights), lib.D3D9EMU_MAX_LIGHTS))]

        # --- fragment operations (docs/behaviour.md §2.4-2.7)
        depth = device._depth
        self.depth_format = depth.format if depth is not None else None
        self.depth_bits = DEPTH_BITS.get(self.depth_format) if depth is not None else None
        # D3DZB_USEW is treated as D3DZB_TRUE: d3d9emu has no w-buffer.
        self.ztest = rs[lib.D3DRS_ZENABLE] != lib.D3DZB_FALSE and depth is not None
        self.zwrite = self.ztest and rs[lib.D3DRS_ZWRITEENABLE] != 0
        self.zfunc = rs[lib.D3DRS_ZFUNC]
        # stencil (docs/behaviour.md §2.10): D24S8 is the format with a stencil
        self.stencil = rs[lib.D3DRS_STENCILENABLE] != 0 and depth is not None and depth.format == lib.D3DFMT_D24S8
        self.two_sided = rs[lib.D3DRS_TWOSIDEDSTENCILMODE] != 0
        self.stencil_ref = rs[lib.D3DRS_STENCILREF] & 0xFF
        self.stencil_mask = rs[lib.D3DRS_STENCILMASK] & 0xFF
        self.stencil_wmask = rs[lib.D3DRS_STENCILWRITEMASK] & 0xFF
        # (func, fail, zfail, pass) for clockwise triangles, then counter-clockwise ones
        self.stencil_faces = ((rs[lib.D3DRS_STENCILFUNC], rs[lib.D3DRS_STENCILFAIL],
                               rs[lib.D3DRS_STENCILZFAIL], rs[lib.D3DRS_STENCILPASS]),
                              (rs[lib.D3DRS_CCW_STENCILFUNC], rs[lib.D3DRS_CCW_STENCILFAIL],
                               rs[lib.D3DRS_CCW_STENCILZFAIL], rs[lib.D3DRS_CCW_STENCILPASS]))
        self.alphatest = rs[lib.D3DRS_ALPHATESTENABLE] != 0
        self.alphafunc = rs[lib.D3DRS_ALPHAFUNC]
        self.alpharef = rs[lib.D3DRS_ALPHAREF] & 0xFF
        self.blend = rs[lib.D3DRS_ALPHABLENDENABLE] != 0
        src, dst, op = rs[lib.D3DRS_SRCBLEND], rs[lib.D3DRS_DESTBLEND], rs[lib.D3DRS_BLENDOP]
        # The legacy BOTH* factors set both factors and override DESTBLEND (docs/behaviour.md §2.6).
        if src == lib.D3DBLEND_BOTHSRCALPHA:
            src, dst = lib.D3DBLEND_SRCALPHA, lib.D3DBLEND_INVSRCALPHA
        elif src == lib.D3DBLEND_BOTHINVSRCALPHA:
            src, dst = lib.D3DBLEND_INVSRCALPHA, lib.D3DBLEND_SRCALPHA
        self.blend_rgb = (src, dst, op)
        if rs[lib.D3DRS_SEPARATEALPHABLENDENABLE]:
            self.blend_alpha = (rs[lib.D3DRS_SRCBLENDALPHA], rs[lib.D3DRS_DESTBLENDALPHA],
                                rs[lib.D3DRS_BLENDOPALPHA])
        else:
            self.blend_alpha = self.blend_rgb
        self.blend_factor = color_from_dword(rs[lib.D3DRS_BLENDFACTOR])
        self.write_mask = rs[lib.D3DRS_COLORWRITEENABLE] & 0xF
        self.target_has_alpha = rt.format == lib.D3DFMT_A8R8G8B8
