"""The reference device (D3DDEVTYPE_REF): the fixed-function pipeline and the vertex and pixel
shader executor in float64 numpy, written to be read.

Microsoft shipped a reference rasterizer so that every Direct3D 9 driver could be checked
against one slow, obviously correct implementation. This package is d3d9emu's: the same
stages as the C device (csrc/), each written plainly from the formulas of docs/behaviour.md,
in float64, with no fast paths::

    fetch.py      decode vertex elements from the streams (every D3DDECLTYPE)
    state.py      the device state a draw reads, and what is derived from it once per draw
    vertex.py     transform to clip space, clip codes, projection, per-vertex varyings
    lighting.py   the lighting equation (per vertex, or per pixel for D3DSHADE_PHONG)
    clip.py       the clip planes, Sutherland-Hodgman polygon clipping, line clipping
    raster.py     snapping, the fill rule, coverage of triangles / lines / points, interpolation
    fragment.py   the pixel shader, depth test, alpha test, blending, colour write
    shader.py     the shader executor: a decoded program over N lanes (the rules of
                  d3d9emu/shader/rules.py)
    linkage.py    vertex shader inputs and outputs, what the pixel stage reads
    pipeline.py   one draw: assembly, culling, fill modes, primitives in order

(The scenes that compare the two devices, hard cases and random ones, are d3d9emu.compare's.)

The front end is shared: ``CreateDevice(..., D3DDEVTYPE_REF, ...)`` builds the same Python
device (validation, state, resources); only the backend differs. The device fills the same
``struct d3d9emu_draw`` for both and calls ``RefBackend.draw`` instead of the C
``d3d9emu_draw``.

The reference device keeps the C device's counters in ``dev.stats`` (draws, vertices,
triangles assembled / clipped / rasterized, fragments) with the same meaning, so those can be
compared too (``RefBackend.stats`` holds the same counters for this device alone).

Where the two devices must agree exactly. Coverage is decided by integer arithmetic on snapped
positions, and the positions themselves are computed by both devices in float64 with the same
operations in the same order (WVP products summed left to right, the same projection and
clip-plane formulas, cuts computed from the inside vertex). So the set of pixels a primitive
covers is identical on both devices — d3d9emu.compare checks exactly that. Colours, on the
other hand, are float64 here and float32 in C: they may differ in the last bit of 8, which
is what the comparison measures.
"""
from . import pipeline


class RefBackend:
    """The draw path of a D3DDEVTYPE_REF device: takes the struct d3d9emu_draw the device built
    and renders it with the reference pipeline into the device's render target and depth.
    It runs vertex and pixel shaders (shader.py, linkage.py)."""

    runs_shaders = True

    def __init__(self, device):
        self.device = device
        #: counters since creation: draws, vertices, triangles (assembled), triangles_clipped,
        #: triangles_rasterized, fragments (reaching the depth test)
        self.stats = pipeline.new_stats()

    def emulated_states(self):
        """Render states the render-state table marks as not emulated that the next draw on
        this device does honour: D3DRS_TEXTUREFACTOR when the fixed-function texture cascade
        runs (texstage.py reads it; no pixel shader and a stage reads its bound texture)."""
        from .._ffi import lib
        from ..samplers import sampling_reason
        dev = self.device
        if dev._shaders.ps is None and sampling_reason(dev) is not None:
            return (lib.D3DRS_TEXTUREFACTOR,)
        return ()

    def draw(self, desc):
        """Draw desc (cffi ``struct d3d9emu_draw *``). Returns an HRESULT; on an index outside
        the vertex buffers, fills the device's error record and draws nothing. The counters
        the C device would update are added to the device's ``stats`` too."""
        before = dict(self.stats)
        hr = pipeline.draw(self.device, desc, self.stats)
        shared = self.device._stats
        for name, value in self.stats.items():
            if hasattr(shared, name):
                setattr(shared, name, getattr(shared, name) + value - before[name])
        return hr

    def process_vertices(self, desc, count, out, clip=None):
        """Vertex stage results of ``count`` vertices into out ((count, 12) float32: screen
        x, y, z, rhw, diffuse rgba, specular rgba), as d3d9emu_process_vertices does."""
        return pipeline.process_vertices(self.device, desc, count, out, clip)
