"""Scenes as data, and their replay on a fresh device of either type.

A **scene** (``Scene``) is a frame size and formats, a clear, and a list of ``Draw`` records:
vertex bytes with their FVF or declaration, optional indices, the primitive type, and the
device calls (SetRenderState, SetTransform, SetLight, SetVertexShader with a ``ShaderCode`` ...)
to make before the draw. ``render`` replays one on a new device through the public API only.
"""
import time

import numpy as np

from .._ffi import lib
from ..testing import make_device
from ..types import D3DDECL_END, D3DVERTEXELEMENT9
from ..vertexdecl import elements_from_fvf

MAX_DIFFERING = 0.01


class ShaderCode:
    """A shader in a scene's calls: ``("SetVertexShader", ShaderCode("vs", tokens))`` creates
    the shader on the device that replays the scene (once per device) and passes it on."""

    def __init__(self, kind, tokens):
        if kind not in ("vs", "ps"):
            raise ValueError("ShaderCode kind is 'vs' or 'ps', not %r" % (kind,))
        self.kind, self.tokens = kind, tuple(int(t) for t in tokens)

    def create(self, dev):
        made = dev.__dict__.setdefault("_compare_shaders", {})
        shader = made.get(id(self))
        if shader is None:
            create = dev.CreateVertexShader if self.kind == "vs" else dev.CreatePixelShader
            shader = made[id(self)] = create(list(self.tokens))
        return shader


def uses_shaders(scene):
    """Whether a scene binds a vertex or pixel shader."""
    return any(isinstance(a, ShaderCode) for d in scene.draws for call in d.calls for a in call[1:])


class Draw:
    """One draw call and the device calls before it.

    vertices: a numpy array, one row (or record) per vertex, its bytes are the vertex data.
    fvf or elements: the vertex format (elements: D3DVERTEXELEMENT9 or 6-tuples, stream 0).
    indices: None or a uint16 / uint32 array. calls: (method name, arg, ...) tuples run on the
    device before the draw. buffers: draw from a vertex buffer (and index buffer) with
    DrawPrimitive / DrawIndexedPrimitive instead of the UP calls; base_vertex and start_index
    (indexed) or start_vertex (not indexed) then apply."""

    def __init__(self, primitive, count, vertices, fvf=0, elements=None, indices=None, calls=(),
                 buffers=False, base_vertex=0, start_index=0, start_vertex=0):
        self.primitive, self.count = primitive, count
        self.vertices = np.ascontiguousarray(vertices)
        self.stride = self.vertices.nbytes // len(self.vertices)
        self.fvf = fvf
        self.elements = None if elements is None else [
            e if isinstance(e, D3DVERTEXELEMENT9) else D3DVERTEXELEMENT9(*e) for e in elements]
        self.indices = None if indices is None else np.ascontiguousarray(indices)
        self.calls = list(calls)
        self.buffers = buffers
        self.base_vertex, self.start_index, self.start_vertex = base_vertex, start_index, start_vertex

    def element_list(self):
        return self.elements if self.elements is not None else elements_from_fvf(self.fvf)


class Text:
    """ID3DXFont::DrawText in a scene (a captured program's GfxStats, say): the font's
    description, the text, the rectangle, DT_ format and colour, and the device calls to make
    before it. Replayed through a font created on the replaying device; it draws the same
    pixels on either device type (the font blends in Python)."""

    primitive = None

    def __init__(self, desc, text, rect, fmt, color, calls=()):
        self.desc, self.text, self.rect, self.fmt, self.color = desc, text, rect, fmt, color
        self.calls = list(calls)

    def replay(self, dev):
        from ..d3dx.font import D3DXCreateFontIndirect
        from ..types import RECT
        font = D3DXCreateFontIndirect(dev, self.desc)
        font.DrawText(None, self.text, -1, RECT.from_buffer_copy(self.rect), self.fmt, self.color)
        font.Release()


class Scene:
    """A frame: size, formats, clear values and draws. ``tolerance`` is the largest per-channel
    colour error (in 1/255) the scene accepts between HAL and REF, and ``note`` says why when
    it is more than 1. A scene held to 1/255 also accepts at most ``MAX_DIFFERING`` of its
    pixels differing at all: rounding at 8-bit boundaries touches a few pixels, a systematic
    error (a factor off by 0.3 %) touches a fifth of them."""

    def __init__(self, name, draws, width=64, height=64, format=lib.D3DFMT_X8R8G8B8,
                 depth=lib.D3DFMT_D24S8, clear_color=0xFF202020, clear_z=1.0, tolerance=1, note="",
                 coverage_only=False):
        self.name, self.draws = name, list(draws)
        self.width, self.height, self.format, self.depth = width, height, format, depth
        self.clear_color, self.clear_z = clear_color, clear_z
        self.tolerance, self.note, self.coverage_only = tolerance, note, coverage_only


class Frame:
    """What a render gives back: rgba (H, W, 4) uint8, depth (H, W) raw stored values or None,
    the seconds the draws took, and the device's counters (``dev.stats``)."""

    def __init__(self, rgba, depth, seconds, stats=None):
        self.rgba, self.depth, self.seconds, self.stats = rgba, depth, seconds, stats


def replay(dev, scene):
    """Clear (unless scene.clear_color is None) and issue the scene's draws on dev."""
    flags = lib.D3DCLEAR_TARGET | (lib.D3DCLEAR_ZBUFFER if scene.depth is not None else 0)
    if scene.depth == lib.D3DFMT_D24S8:
        flags |= lib.D3DCLEAR_STENCIL
    if scene.clear_color is not None:
        dev.Clear(0, None, flags, scene.clear_color, scene.clear_z, 0)
    dev.BeginScene()
    for d in scene.draws:
        for name, *args in d.calls:
            getattr(dev, name)(*[a.create(dev) if isinstance(a, ShaderCode) else a for a in args])
        if isinstance(d, Text):
            d.replay(dev)
            continue
        if d.elements is not None:
            dev.SetVertexDeclaration(dev.CreateVertexDeclaration(list(d.elements) + [D3DDECL_END()]))
        else:
            dev.SetFVF(d.fvf)
        index_format = None
        if d.indices is not None:
            index_format = lib.D3DFMT_INDEX16 if d.indices.dtype.itemsize == 2 else lib.D3DFMT_INDEX32
        if not d.buffers:
            if d.indices is None:
                dev.DrawPrimitiveUP(d.primitive, d.count, d.vertices, d.stride)
            else:
                dev.DrawIndexedPrimitiveUP(d.primitive, 0, len(d.vertices), d.count, d.indices,
                                           index_format, d.vertices, d.stride)
            continue
        vb = dev.CreateVertexBuffer(d.vertices.nbytes, 0, 0, lib.D3DPOOL_MANAGED)
        vb.Lock(0, 0, 0)[:] = d.vertices.view(np.uint8).ravel()
        vb.Unlock()
        dev.SetStreamSource(0, vb, 0, d.stride)
        if d.indices is None:
            dev.DrawPrimitive(d.primitive, d.start_vertex, d.count)
        else:
            ib = dev.CreateIndexBuffer(d.indices.nbytes, 0, index_format, lib.D3DPOOL_MANAGED)
            ib.Lock(0, 0, 0)[:] = d.indices
            ib.Unlock()
            dev.SetIndices(ib)
            dev.DrawIndexedPrimitive(d.primitive, d.base_vertex, 0, len(d.vertices), d.start_index, d.count)
    dev.EndScene()


def render(scene, devtype, generic=False, threads=None, simd=None):
    """Render a scene on a new device of devtype (D3DDEVTYPE_HAL or D3DDEVTYPE_REF). generic:
    force the C device's generic span functions (D3D9EMU_OPT_FORCE_GENERIC); threads: its
    rasterizer thread count (None: the default); simd=False: its portable loops and shader VM
    (D3D9EMU_OPT_NO_SIMD)."""
    dev = make_device(scene.width, scene.height, scene.format, scene.depth, devtype=devtype, threads=threads)
    if generic or simd is not None:
        dev.set_options(force_generic=True if generic else None, simd=simd)
    t0 = time.perf_counter()
    replay(dev, scene)
    seconds = time.perf_counter() - t0
    bb = dev.GetBackBuffer(0, 0, lib.D3DBACKBUFFER_TYPE_MONO)
    rgba = bb.to_rgba()
    depth = None
    if scene.depth is not None:
        depth = dev.GetDepthStencilSurface().pixels().copy()
    return Frame(rgba, depth, seconds, dev.stats)
