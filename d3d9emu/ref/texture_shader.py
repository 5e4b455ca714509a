"""Textures in shaders on the reference device: the samplers a program reads, and pixel
shaders run on whole 2x2 quads so that texld's level of detail and dsx / dsy have their
derivatives (docs/behaviour.md §13.7).

A pixel shader that samples with an implicit level (texld, texldp, texldb, ps_1_x tex) or
takes derivatives (dsx, dsy) runs on the four pixels of each fragment's quad
(raster.Fragments.quad: the triangle's varyings extended to the quad's helper pixels), in
lockstep; a derivative is the difference across the quad, d/dx = f(x0 + 1, y) - f(x0, y) in
the lane's row and d/dy = f(x, y0 + 1) - f(x, y0) in its column. Each fragment keeps its own
pixel's colour, depth and kill. texldl and texldd need no quad; neither does a vertex
shader's texldl (samplers D3DVERTEXTEXTURESAMPLER0..3, read as s0..s3).

A sampler with no texture bound reads (0, 0, 0, 1) (D3D9 leaves it undefined; d3d9emu's
choice, documented).
"""
import numpy as np

from .._ffi import lib
from . import sampler

R = lib
_IMPLICIT = {R.D3DSIO_TEX, R.D3DSIO_DSX, R.D3DSIO_DSY}


def needs_quads(program):
    """Whether a pixel shader needs its quads (an implicit-level sample or a derivative)."""
    return any(ins.opcode in _IMPLICIT for ins in program.code)


class ShaderTextures:
    """The textures and sampler states a shader's s# registers read."""

    def __init__(self, device, vertex=False):
        self.device = device
        self.offset = 17 if vertex else 0            # samplers.slot of D3DVERTEXTEXTURESAMPLER0

    def sample(self, index, uv, ddx, ddy, bias=None, lod=None):
        """uv, ddx, ddy: (n, 3) - a 2D texture reads the first two components, a cube map the
        direction."""
        slot = self.offset + int(index)
        b = self.device._samplers
        tex = b.textures[slot] if slot < len(b.textures) else None
        m = len(uv)
        if tex is None:
            out = np.zeros((m, 4))
            out[:, 3] = 1.0
            return out
        return sampler.sample_any(tex, b.states[slot], uv, ddx, ddy, bias, lod)


def quad_dx(val):
    """d/dx of (4q, 4) lane values grouped in quads (module docstring)."""
    v = val.reshape(-1, 4, val.shape[1])
    top, bottom = v[:, 1] - v[:, 0], v[:, 3] - v[:, 2]
    return np.stack([top, top, bottom, bottom], axis=1).reshape(val.shape)


def quad_dy(val):
    v = val.reshape(-1, 4, val.shape[1])
    left, right = v[:, 2] - v[:, 0], v[:, 3] - v[:, 1]
    return np.stack([left, right, left, right], axis=1).reshape(val.shape)


def run_quads(stage, x, y, vary, quad):
    """ProgrammableStage.run_pixel over whole quads; the fragments' own lanes are returned."""
    m = len(x)
    x0, y0 = x & ~1, y & ~1
    qx = np.stack([x0, x0 + 1, x0, x0 + 1], axis=1).ravel()
    qy = np.stack([y0, y0, y0 + 1, y0 + 1], axis=1).ravel()
    lanes = quad.reshape(4 * m, quad.shape[2])
    textures = ShaderTextures(stage.state.device)
    textures.quads = True
    color, depth, killed = stage._run_pixel(qx, qy, lanes, textures)
    own = 4 * np.arange(m) + (y & 1) * 2 + (x & 1)
    return color[own], (depth[own] if depth is not None else None), killed[own]
