"""HAL against REF: render one scene on both devices and measure how far apart they are.

    python -m d3d9emu.compare                     # every hard case, a table on stdout
    python -m d3d9emu.compare fan_1000 slivers    # some of them
    python -m d3d9emu.compare --random 20 --seed 1 --out /tmp/cmp   # random scenes, with images
    python -m d3d9emu.compare --samples           # the programs in samples/, captured
    python -m d3d9emu.compare --list

A **scene** (``Scene``) is data: a frame size and formats, a clear, and a list of ``Draw``
records — vertex bytes with their FVF or declaration, optional indices, the primitive type,
and the device calls (SetRenderState, SetTransform, SetLight, ...) to make before the draw.
``render`` replays it on a fresh device of either type, through the public API only.
``capture`` turns any program (the samples) into such a scene by recording its draws.

What is compared
----------------
**Colour.** The scene as written, on both devices: per channel the maximum and mean absolute
error (in 1/255 steps), the share of pixels where any channel differs, the PSNR over all
channels, and the worst pixel (largest error) with both values.

**Coverage.** A colour comparison cannot tell "HAL drew this pixel with a slightly different
colour" from "HAL drew a different triangle here", so every scene is also rendered in a
*coverage-revealing* form, ``coverage_scene``:

* every draw is expanded into a plain list (TRIANGLELIST, LINELIST or POINTLIST) of its
  assembled primitives, in order, each corner in the assembled order (odd strip triangles
  reversed, fans as (k+1, k+2, 0)). Positions are copied bit for bit as float4 (XYZRHW stays
  pre-transformed, PSIZE is kept), so both devices transform, clip, cull and snap exactly what
  they did in the original scene;
* every primitive gets its own colour: its number (1, 2, ...) in the red, green and blue bytes
  of a flat-shaded D3DCOLOR, and alpha 1/255;
* the render states that decide *which pixels* (cull mode, fill mode, viewport, scissor,
  transforms, clipping, point sizes, LASTPIXEL) are left alone, while everything that decides
  *which fragments survive or what colour they get* is forced: no lighting, flat shading, no
  specular, no depth test (ZENABLE FALSE), no alpha test, all channels written, and blending
  with separate alpha: colour ONE/ZERO (the ID replaces what is there) and alpha ONE/ONE
  (1/255 is *added* per write) into an A8R8G8B8 target cleared to 0.

So each pixel of the coverage frame holds the number of the last primitive that covered it
(RGB) and how many primitives covered it (A). Both are exact integers on both devices, and a
coverage mismatch is any pixel where either differs: a pixel covered by one device and not
the other, by another primitive, or a different number of times (a crack or a double hit at a
shared edge). The hard cases expect 0.

(The count saturates at 255 writes; a Clear between draws, in captured programs, clears the
coverage too.)

**Counters.** Both devices count draws, vertices, triangles assembled / clipped / rasterized
and fragments the same way (``dev.stats``); any difference is reported.

Depth is compared too (``depth_max_lsb``: the largest difference of the stored depth values,
in units of the format's last bit).
"""
import argparse
import ctypes
import json
import math
import os
import sys
import time

import numpy as np

from ._ffi import lib
from .types import D3DPRESENT_PARAMETERS, D3DVERTEXELEMENT9, D3DDECL_END
from .vertexdecl import elements_from_fvf

_TRIANGLES = (lib.D3DPT_TRIANGLELIST, lib.D3DPT_TRIANGLESTRIP, lib.D3DPT_TRIANGLEFAN)
_LINES = (lib.D3DPT_LINELIST, lib.D3DPT_LINESTRIP)


# ------------------------------------------------------------------------------------ scenes
MAX_DIFFERING = 0.01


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


def create_device(devtype, width, height, fmt=lib.D3DFMT_X8R8G8B8, depth=lib.D3DFMT_D24S8):
    from .direct3d9 import Direct3DCreate9
    d3d = Direct3DCreate9(lib.D3D_SDK_VERSION)
    pp = D3DPRESENT_PARAMETERS()
    pp.BackBufferWidth, pp.BackBufferHeight, pp.BackBufferFormat = width, height, fmt
    pp.BackBufferCount = 1
    pp.SwapEffect = lib.D3DSWAPEFFECT_DISCARD
    pp.Windowed = True
    pp.EnableAutoDepthStencil = depth is not None
    pp.AutoDepthStencilFormat = depth if depth is not None else 0
    return d3d.CreateDevice(lib.D3DADAPTER_DEFAULT, devtype, None, lib.D3DCREATE_SOFTWARE_VERTEXPROCESSING, pp)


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
            getattr(dev, name)(*args)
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


def render(scene, devtype, generic=False):
    """Render a scene on a new device of devtype (D3DDEVTYPE_HAL or D3DDEVTYPE_REF). generic:
    force the C device's generic span functions (D3D9EMU_OPT_FORCE_GENERIC)."""
    dev = create_device(devtype, scene.width, scene.height, scene.format, scene.depth)
    if generic:
        dev._state.options |= lib.D3D9EMU_OPT_FORCE_GENERIC
    t0 = time.perf_counter()
    replay(dev, scene)
    seconds = time.perf_counter() - t0
    bb = dev.GetBackBuffer(0, 0, lib.D3DBACKBUFFER_TYPE_MONO)
    rgba = bb.to_rgba()
    depth = None
    if scene.depth is not None:
        depth = dev.GetDepthStencilSurface().pixels().copy()
    return Frame(rgba, depth, seconds, dev.stats)


# ------------------------------------------------------------------------------------ coverage
COVERAGE_STATES = [
    (lib.D3DRS_LIGHTING, 0), (lib.D3DRS_SHADEMODE, lib.D3DSHADE_FLAT), (lib.D3DRS_SPECULARENABLE, 0),
    (lib.D3DRS_ZENABLE, lib.D3DZB_FALSE), (lib.D3DRS_ALPHATESTENABLE, 0), (lib.D3DRS_COLORWRITEENABLE, 0xF),
    (lib.D3DRS_ALPHABLENDENABLE, 1), (lib.D3DRS_SRCBLEND, lib.D3DBLEND_ONE),
    (lib.D3DRS_DESTBLEND, lib.D3DBLEND_ZERO), (lib.D3DRS_BLENDOP, lib.D3DBLENDOP_ADD),
    (lib.D3DRS_SEPARATEALPHABLENDENABLE, 1), (lib.D3DRS_SRCBLENDALPHA, lib.D3DBLEND_ONE),
    (lib.D3DRS_DESTBLENDALPHA, lib.D3DBLEND_ONE), (lib.D3DRS_BLENDOPALPHA, lib.D3DBLENDOP_ADD),
]


def _decode_usage(draw, usage):
    """The float4 values of the element of a usage (index 0) for every vertex, or None."""
    from .ref.fetch import decode, type_size
    raw = draw.vertices.view(np.uint8).reshape(len(draw.vertices), draw.stride)
    for e in draw.element_list():
        if e.Usage == usage and e.UsageIndex == 0:
            return decode(e.Type, raw[:, e.Offset:e.Offset + type_size(e.Type)]), e
    return None, None


def assembled(draw):
    """Vertex rows (into draw.vertices) of each primitive the draw assembles: (count, corners)."""
    from .ref.pipeline import assemble, vertex_count
    n = vertex_count(draw.primitive, draw.count)
    if draw.indices is None:
        rows = draw.start_vertex + np.arange(n) if draw.buffers else np.arange(n)
    else:
        start = draw.start_index if draw.buffers else 0
        base = draw.base_vertex if draw.buffers else 0
        rows = base + draw.indices[start:start + n].astype(np.int64)
    return rows[assemble(draw.primitive, draw.count)]


def coverage_scene(scene):
    """The coverage-revealing form of a scene (see the module docstring)."""
    draws = []
    next_id = 1
    for d in scene.draws:
        pos, pos_elem = _decode_usage(d, lib.D3DDECLUSAGE_POSITIONT)
        if pos is None:
            pos, pos_elem = _decode_usage(d, lib.D3DDECLUSAGE_POSITION)
        psize, _ = _decode_usage(d, lib.D3DDECLUSAGE_PSIZE)
        prims = assembled(d)
        m, corners = prims.shape
        fields = [("pos", "<f4", 4)] + ([("psize", "<f4")] if psize is not None else []) + [("color", "<u4")]
        out = np.zeros(m * corners, np.dtype(fields))
        rows = prims.ravel()
        out["pos"] = pos[rows]
        if psize is not None:
            out["psize"] = psize[rows, 0]
        ids = next_id + np.arange(m, dtype=np.uint32)
        out["color"] = np.repeat(0x01000000 | (ids & 0xFFFFFF), corners)
        next_id += m
        usage = pos_elem.Usage
        elements = [(0, 0, lib.D3DDECLTYPE_FLOAT4, 0, usage, 0)]
        offset = 16
        if psize is not None:
            elements.append((0, offset, lib.D3DDECLTYPE_FLOAT1, 0, lib.D3DDECLUSAGE_PSIZE, 0))
            offset += 4
        elements.append((0, offset, lib.D3DDECLTYPE_D3DCOLOR, 0, lib.D3DDECLUSAGE_COLOR, 0))
        kind = (lib.D3DPT_TRIANGLELIST if d.primitive in _TRIANGLES else
                lib.D3DPT_LINELIST if d.primitive in _LINES else lib.D3DPT_POINTLIST)
        # A Clear between draws (captured programs) clears the coverage too, to 0.
        calls = [c if c[0] != "Clear" else c[:4] + (0,) + c[5:] for c in d.calls]
        calls += [("SetRenderState", s, v) for s, v in COVERAGE_STATES]
        draws.append(Draw(kind, m, out, elements=elements, calls=calls))
    return Scene(scene.name + "/coverage", draws, scene.width, scene.height, lib.D3DFMT_A8R8G8B8,
                 scene.depth, clear_color=0, clear_z=1.0)


# ------------------------------------------------------------------------------------ capture
def capture(run, name):
    """Run ``run()`` — any program that creates one device and draws with it, such as a
    sample's main — and return its draws as a Scene that replays them on either device type.

    While ``run`` executes, IDirect3DDevice9's draw submission and Clear are hooked (the class
    is restored afterwards). Each draw is recorded with the complete device state it used (all
    render states, the three transforms, viewport, scissor, material, the active lights) and
    its vertices normalised to one stream: every input the fixed-function pipeline reads is
    stored as the float32 values the vertex fetch produced (FLOAT4, FLOAT1 for PSIZE), so both
    devices read exactly what they read in the original program; each Clear is replayed with
    the viewport and scissor it ran with. Only the last device's draws into its first back
    buffer are kept."""
    from .device import IDirect3DDevice9
    from .ref.fetch import Inputs
    from .ref.pipeline import vertex_count
    from .types import D3DLIGHT9, D3DMATERIAL9, D3DVIEWPORT9, RECT
    from ._ffi import ffi
    record = {"device": None, "items": []}
    original_submit, original_clear = IDirect3DDevice9._submit, IDirect3DDevice9.Clear

    def begin(dev):
        if record["device"] is not dev:
            record["device"], record["items"] = dev, []
        return dev._render_target is dev._back_buffers[0]

    def clear(dev, Count, pRects, Flags, Color, Z, Stencil):
        if begin(dev):
            # Clear is limited to the viewport and (SCISSORTESTENABLE) the scissor rectangle
            vp, sc = viewport_and_scissor(dev._state)
            record["items"] += [("SetViewport", vp), ("SetScissorRect", sc),
                                ("SetRenderState", lib.D3DRS_SCISSORTESTENABLE,
                                 int(dev._state.rs[lib.D3DRS_SCISSORTESTENABLE])),
                                ("Clear", Count, pRects, Flags, int(Color) & 0xFFFFFFFF, Z, Stencil)]
        return original_clear(dev, Count, pRects, Flags, Color, Z, Stencil)

    def viewport_and_scissor(st):
        vp = D3DVIEWPORT9()
        ffi.memmove(vp, ffi.addressof(st, "viewport"), ctypes.sizeof(vp))
        sc = RECT()
        ffi.memmove(sc, ffi.addressof(st, "scissor"), ctypes.sizeof(sc))
        return vp, sc

    def submit(dev):
        if begin(dev):
            record["items"].append(_recorded_draw(dev, dev._desc))
        return original_submit(dev)

    def _recorded_draw(dev, desc):
        st = dev._state
        n = vertex_count(desc.primitive_type, desc.primitive_count)
        if desc.index_size:
            raw = np.frombuffer(ffi.buffer(desc.indices, n * desc.index_size), "<u2" if desc.index_size == 2 else "<u4")
            numbers = int(desc.base_vertex) + raw.astype(np.int64)
        else:
            numbers = int(desc.first_vertex) + np.arange(n, dtype=np.int64)
        first = int(numbers.min())
        inputs = Inputs(desc, first, int(numbers.max()) - first + 1)
        decl = desc.decl
        usage = lib.D3DDECLUSAGE_POSITIONT if decl.pretransformed else lib.D3DDECLUSAGE_POSITION
        columns = [("position", 4, usage, 0), ("normal", 4, lib.D3DDECLUSAGE_NORMAL, 0),
                   ("psize", 1, lib.D3DDECLUSAGE_PSIZE, 0), ("color0", 4, lib.D3DDECLUSAGE_COLOR, 0),
                   ("color1", 4, lib.D3DDECLUSAGE_COLOR, 1)]
        fields, elements, offset = [], [], 0
        for attr, width, use, index in columns:
            if getattr(inputs, attr) is not None:
                fields.append((attr, "<f4", width) if width > 1 else (attr, "<f4"))
                elements.append((0, offset, lib.D3DDECLTYPE_FLOAT4 if width == 4 else lib.D3DDECLTYPE_FLOAT1, 0, use, index))
                offset += 4 * width
        verts = np.zeros(inputs.n, fields)
        for attr, *_ in columns:
            if getattr(inputs, attr) is not None:
                verts[attr] = getattr(inputs, attr)
        calls = [("SetRenderState", i, int(st.rs[i])) for i in range(256) if lib.d3d9emu_render_state_known(i)]
        for which, field in ((lib.D3DTS_WORLD, "world"), (lib.D3DTS_VIEW, "view"), (lib.D3DTS_PROJECTION, "projection")):
            m = np.array([[getattr(st, field).m[i][j] for j in range(4)] for i in range(4)], np.float32)
            calls.append(("SetTransform", which, m))
        vp, sc = viewport_and_scissor(st)
        mat = D3DMATERIAL9()
        ffi.memmove(mat, ffi.addressof(st, "material"), ctypes.sizeof(mat))
        calls += [("SetViewport", vp), ("SetScissorRect", sc), ("SetMaterial", mat)]
        for k in range(lib.D3D9EMU_MAX_LIGHTS):
            if k < st.num_lights:
                light = D3DLIGHT9()
                ffi.memmove(light, ffi.addressof(st.lights, k), ctypes.sizeof(light))
                calls += [("SetLight", k, light), ("LightEnable", k, True)]
            else:
                calls.append(("LightEnable", k, False))
        indices = (numbers - first).astype(np.uint32) if desc.index_size else None
        return Draw(desc.primitive_type, desc.primitive_count, verts, elements=elements, indices=indices,
                    calls=calls)

    IDirect3DDevice9._submit, IDirect3DDevice9.Clear = submit, clear
    try:
        run()
    finally:
        IDirect3DDevice9._submit, IDirect3DDevice9.Clear = original_submit, original_clear
    dev = record["device"]
    if dev is None:
        raise ValueError("%s drew nothing" % name)
    draws, pending = [], []
    for item in record["items"]:
        if isinstance(item, Draw):
            item.calls = pending + item.calls
            draws.append(item)
            pending = []
        else:
            pending.append(item)
    # (a Clear after the last draw is not replayed: the frame it leaves has no draws)
    bb = dev._back_buffers[0]
    depth = dev._auto_depth.format if dev._auto_depth is not None else None
    return Scene(name, draws, bb.width, bb.height, bb.format, depth, clear_color=None)


def sample_scene(name):
    """A sample of samples/ (e.g. "color_cube") captured as a Scene (see ``capture``)."""
    import importlib.util
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    spec = importlib.util.spec_from_file_location("sample_" + name, os.path.join(root, "samples", name + ".py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return capture(lambda: module.main(["--out", ""]), "sample_" + name)


def sample_names():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    folder = os.path.join(root, "samples")
    return sorted(f[:-3] for f in os.listdir(folder) if f.endswith(".py") and not f.startswith("_")) \
        if os.path.isdir(folder) else []


def coverage_maps(rgba):
    """(ids, counts) of a coverage frame: the last primitive's number and the write count."""
    p = rgba.astype(np.int64)
    return (p[..., 0] << 16) | (p[..., 1] << 8) | p[..., 2], p[..., 3]


# ------------------------------------------------------------------------------------ metrics
COUNTERS = ("draws", "vertices", "triangles", "triangles_clipped", "triangles_rasterized", "fragments")

class Comparison:
    """HAL against REF for one scene. Colour errors are in 1/255 steps (8-bit values)."""

    def __init__(self, name):
        self.name = name

    def as_dict(self):
        keys = ["name", "coverage_mismatches", "covered_pixels", "max_error", "mean_error",
                "differing_share", "psnr", "worst", "depth_max_lsb", "tolerance", "note",
                "hal_seconds", "ref_seconds", "counter_mismatches"]
        return {k: getattr(self, k, None) for k in keys}

    @property
    def max_channel_error(self):
        return int(max(self.max_error))

    @property
    def ok(self):
        """Coverage and counters identical, and colours within the scene's tolerance."""
        colours = self.max_channel_error <= self.tolerance
        if self.tolerance <= 1:
            colours = colours and self.differing_share <= MAX_DIFFERING
        return self.coverage_mismatches == 0 and not self.counter_mismatches and colours


def color_metrics(a, b, channels=4):
    """Metrics of rgba frame a against b (uint8, (H, W, 4)), over the first ``channels``
    channels: dict of max_error and mean_error (per channel), differing_share, psnr (dB,
    inf when identical) and worst = (x, y, a value, b value) of the largest error."""
    a = a[..., :channels].astype(np.int64)
    b = b[..., :channels].astype(np.int64)
    diff = np.abs(a - b)
    mse = float((diff.astype(np.float64) ** 2).mean())
    psnr = math.inf if mse == 0.0 else 10.0 * math.log10(255.0 ** 2 / mse)
    per_pixel = diff.max(axis=-1)
    y, x = np.unravel_index(int(np.argmax(per_pixel)), per_pixel.shape)
    return {
        "max_error": [int(v) for v in diff.reshape(-1, channels).max(axis=0)],
        "mean_error": [float(v) for v in diff.reshape(-1, channels).mean(axis=0)],
        "differing_share": float((per_pixel > 0).mean()),
        "psnr": psnr,
        "worst": (int(x), int(y), [int(v) for v in a[y, x]], [int(v) for v in b[y, x]]),
    }


def depth_lsb_difference(a, b, fmt):
    """Largest difference of two raw depth buffers, in units of the format's last bit."""
    if a is None or b is None:
        return None
    if fmt in (lib.D3DFMT_D24S8, lib.D3DFMT_D24X8):
        a, b = a >> 8, b >> 8
    if fmt == lib.D3DFMT_D32F_LOCKABLE:
        ia = a.view(np.int32).astype(np.int64)
        ib = b.view(np.int32).astype(np.int64)
        return int(np.abs(ia - ib).max())
    return int(np.abs(a.astype(np.int64) - b.astype(np.int64)).max())


def compare_scene(scene, generic=False, images=False):
    """Render scene (and its coverage form) on HAL and REF; returns a Comparison. With
    images=True, the frames and difference images are attached (hal, ref, diff, coverage_diff)."""
    c = Comparison(scene.name)
    c.tolerance, c.note = scene.tolerance, scene.note
    hal = render(scene, lib.D3DDEVTYPE_HAL, generic)
    ref = render(scene, lib.D3DDEVTYPE_REF)
    c.hal_seconds, c.ref_seconds = hal.seconds, ref.seconds
    channels = 4 if scene.format == lib.D3DFMT_A8R8G8B8 else 3
    m = color_metrics(hal.rgba, ref.rgba, channels)
    if scene.coverage_only:
        m["max_error"] = [0] * channels
    for k, v in m.items():
        setattr(c, k, v)
    c.depth_max_lsb = depth_lsb_difference(hal.depth, ref.depth, scene.depth)
    cov = coverage_scene(scene)
    hal_cov = render(cov, lib.D3DDEVTYPE_HAL, generic)
    ref_cov = render(cov, lib.D3DDEVTYPE_REF)
    hal_ids, hal_counts = coverage_maps(hal_cov.rgba)
    ref_ids, ref_counts = coverage_maps(ref_cov.rgba)
    mismatch = (hal_ids != ref_ids) | (hal_counts != ref_counts)
    c.coverage_mismatches = int(mismatch.sum())
    # Both devices count the same things: primitives assembled, clipped, rasterized, fragments.
    c.counter_mismatches = {k: (hal.stats[k], ref.stats[k]) for k in COUNTERS if hal.stats[k] != ref.stats[k]}
    c.covered_pixels = int((ref_counts > 0).sum())
    c.ref_counts, c.hal_counts = ref_counts, hal_counts
    if images:
        c.hal, c.ref = hal.rgba, ref.rgba
        c.diff = difference_image(hal.rgba, ref.rgba, channels)
        c.coverage_diff = mismatch
    return c


def difference_image(a, b, channels=4, gain=32):
    """|a - b| per channel times gain, as an opaque RGB image (alpha error shown as grey)."""
    d = np.abs(a.astype(np.int64) - b.astype(np.int64))
    out = np.zeros(a.shape[:2] + (4,), np.uint8)
    out[..., :3] = np.clip(d[..., :3] * gain, 0, 255)
    if channels == 4:
        out[..., :3] = np.maximum(out[..., :3], np.clip(d[..., 3:4] * gain, 0, 255))
    out[..., 3] = 255
    return out


def save_images(c, folder):
    """Write <name>.png: HAL | REF | colour difference x32 | coverage mismatches (magenta)."""
    from PIL import Image
    os.makedirs(folder, exist_ok=True)
    h, w = c.hal.shape[:2]
    cov = np.zeros((h, w, 4), np.uint8)
    cov[..., 3] = 255
    cov[c.coverage_diff] = (255, 0, 255, 255)
    strip = np.concatenate([c.hal, c.ref, c.diff, cov], axis=1).copy()
    strip[..., 3] = 255
    path = os.path.join(folder, c.name.replace("/", "_") + ".png")
    Image.fromarray(strip, "RGBA").convert("RGB").save(path)
    return path


# ------------------------------------------------------------------------------------ command
def format_row(c):
    psnr = "inf" if c.psnr == math.inf else "%.1f" % c.psnr
    x, y, hv, rv = c.worst
    return ("%-28s %6d %7d %5s %s %8.4f%% %7s  (%d,%d) %s/%s" % (
        c.name, c.coverage_mismatches, c.covered_pixels, c.max_channel_error,
        " ".join("%.3f" % v for v in c.mean_error), 100.0 * c.differing_share, psnr, x, y,
        "".join("%02x" % v for v in hv), "".join("%02x" % v for v in rv)))


HEADER = "%-28s %6s %7s %5s %s %9s %7s  %s" % ("scene", "covmis", "covered", "max", "mean err r g b (a)",
                                              "differ", "PSNR", "worst pixel hal/ref")


def main(argv=None):
    from .ref import scenes as scene_lib
    p = argparse.ArgumentParser(prog="python -m d3d9emu.compare", description=__doc__.split("\n\n")[0])
    p.add_argument("names", nargs="*", help="hard cases to run (default: all)")
    p.add_argument("--list", action="store_true", help="list the hard cases and exit")
    p.add_argument("--random", type=int, default=0, metavar="N", help="also N random scenes")
    p.add_argument("--samples", action="store_true", help="also the programs in samples/ (captured)")
    p.add_argument("--seed", type=int, default=0, help="first seed of the random scenes")
    p.add_argument("--generic", action="store_true", help="force the HAL's generic span functions")
    p.add_argument("--out", metavar="DIR", help="write HAL | REF | diff | coverage images here")
    p.add_argument("--json", action="store_true", help="one JSON line per scene instead of the table")
    a = p.parse_args(argv)
    if a.list:
        for name, (fn, doc) in scene_lib.HARD_CASES.items():
            print("%-28s %s" % (name, doc))
        return 0
    names = a.names or (list(scene_lib.HARD_CASES) if not (a.random or a.samples) else [])
    todo = [sample_scene(n[7:]) if n.startswith("sample_") else scene_lib.hard_case(n) for n in names]
    todo += [scene_lib.random_scene(s) for s in range(a.seed, a.seed + a.random)]
    if a.samples:
        todo += [sample_scene(n) for n in sample_names()]
    if not a.json:
        print(HEADER)
    bad = 0
    for scene in todo:
        c = compare_scene(scene, generic=a.generic, images=bool(a.out))
        bad += not c.ok
        if a.out:
            save_images(c, a.out)
        if a.json:
            print(json.dumps(c.as_dict()))
        else:
            print(format_row(c) + ("" if c.ok else "   <-- over tolerance %d" % c.tolerance))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
