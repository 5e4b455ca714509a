"""Any program as a scene: record a run's Clears and draws (the samples, for instance)."""
import numpy as np

from .._ffi import ffi, lib
from ..hresult import D3DError
from .. import device as device_module
from ..ref.fetch import Inputs, fetch_element
from ..ref.pipeline import vertex_count
from .scene import Draw, Scene, ShaderCode, Text


class _Recorder:
    """The device hook (device.set_recorder) of one capture: the last device's Clears and draws
    into its first back buffer, as scene items."""

    def __init__(self):
        self.device = None
        self.items = []
        self.last = None           # the last state seen (the program may release the device)

    def _state(self, dev):
        """The device's state, or None when it draws elsewhere than its first back buffer.
        A new device starts the recording afresh."""
        if self.device is not dev:
            self.device, self.items = dev, []
        snap = self.last = dev._snapshot()
        return snap if snap.on_back_buffer else None

    def clear(self, dev, Count, pRects, Flags, Color, Z, Stencil):
        snap = self._state(dev)
        if snap is not None:
            # Clear is limited to the viewport and (SCISSORTESTENABLE) the scissor rectangle
            self.items += [("SetViewport", snap.viewport), ("SetScissorRect", snap.scissor),
                           ("SetRenderState", lib.D3DRS_SCISSORTESTENABLE,
                            snap.render_states[lib.D3DRS_SCISSORTESTENABLE]),
                           ("Clear", Count, pRects, Flags, int(Color) & 0xFFFFFFFF, Z, Stencil)]

    def draw(self, dev, desc):
        from ..samplers import sampling_reason
        why = sampling_reason(dev)
        if why is not None:
            # a scene keeps no textures: replayed, the draw would come out untextured
            raise D3DError(lib.E_NOTIMPL, "d3d9emu.compare cannot capture textured draws yet: %s" % why)
        snap = self._state(dev)
        if snap is not None:
            self.items.append(_recorded_draw(snap, desc))

    def text(self, dev, desc, text, rect, fmt, color):
        """ID3DXFont::DrawText (d3d9emu/d3dx/font.py reports it): limited, like Clear, to the
        viewport and the scissor rectangle."""
        snap = self._state(dev)
        if snap is not None:
            self.items += [("SetViewport", snap.viewport), ("SetScissorRect", snap.scissor),
                           ("SetRenderState", lib.D3DRS_SCISSORTESTENABLE,
                            snap.render_states[lib.D3DRS_SCISSORTESTENABLE]),
                           Text(desc, text, rect, fmt, color)]


def _matrix(m):
    return np.array([[m.m[i][j] for j in range(4)] for i in range(4)], np.float32)


def _recorded_draw(snap, desc):
    """The draw desc (cffi struct d3d9emu_draw) with the state snap, as a Draw whose vertices
    are the fetched float32 inputs in one stream."""
    n = vertex_count(desc.primitive_type, desc.primitive_count)
    if desc.index_size:
        raw = np.frombuffer(ffi.buffer(desc.indices, n * desc.index_size), "<u2" if desc.index_size == 2 else "<u4")
        numbers = int(desc.base_vertex) + raw.astype(np.int64)
    else:
        numbers = int(desc.first_vertex) + np.arange(n, dtype=np.int64)
    first = int(numbers.min())
    if snap.vertex_shader is not None or snap.pixel_shader is not None:
        verts, elements = _all_elements(desc, first, int(numbers.max()) - first + 1)
        calls = _state_calls(snap) + _shader_calls(snap)
        indices = (numbers - first).astype(np.uint32) if desc.index_size else None
        return Draw(desc.primitive_type, desc.primitive_count, verts, elements=elements, indices=indices, calls=calls)
    inputs = Inputs(desc, first, int(numbers.max()) - first + 1)
    usage = lib.D3DDECLUSAGE_POSITIONT if desc.decl.pretransformed else lib.D3DDECLUSAGE_POSITION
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
    calls = _state_calls(snap) + [("SetVertexShader", None), ("SetPixelShader", None)]
    indices = (numbers - first).astype(np.uint32) if desc.index_size else None
    return Draw(desc.primitive_type, desc.primitive_count, verts, elements=elements, indices=indices, calls=calls)


def _state_calls(snap):
    calls = [("SetRenderState", i, v) for i, v in enumerate(snap.render_states) if lib.d3d9emu_render_state_known(i)]
    for which, m in ((lib.D3DTS_WORLD, snap.world), (lib.D3DTS_VIEW, snap.view),
                     (lib.D3DTS_PROJECTION, snap.projection)):
        calls.append(("SetTransform", which, _matrix(m)))
    calls += [("SetViewport", snap.viewport), ("SetScissorRect", snap.scissor), ("SetMaterial", snap.material)]
    for k in range(lib.D3D9EMU_MAX_LIGHTS):
        if k < len(snap.lights):
            calls += [("SetLight", k, snap.lights[k]), ("LightEnable", k, True)]
        else:
            calls.append(("LightEnable", k, False))
    return calls


def _all_elements(desc, first, n):
    """Every element of the draw's declaration as float4 values (what shaders read by
    semantic), in one stream."""
    decl = desc.decl
    fields, elements = [], []
    for k in range(decl.num_elements):
        e = decl.elements[k]
        fields.append(("e%d" % k, "<f4", 4))
        elements.append((0, 16 * k, lib.D3DDECLTYPE_FLOAT4, 0, e.Usage, e.UsageIndex))
    verts = np.zeros(n, fields)
    for k in range(decl.num_elements):
        verts["e%d" % k] = fetch_element(desc, k, first, n)
    return verts, elements


def _shader_calls(snap):
    """The bound shaders (as ShaderCode, created on the replaying device) and their constants."""
    calls = []
    for name, code, kind in (("SetVertexShader", snap.vertex_shader, "vs"), ("SetPixelShader", snap.pixel_shader, "ps")):
        calls.append((name, None if code is None else ShaderCode(kind, np.frombuffer(code, "<u4"))))
    for stage, (f, i, b) in (("Vertex", snap.vs_constants), ("Pixel", snap.ps_constants)):
        calls += [("Set%sShaderConstantF" % stage, 0, f, len(f)), ("Set%sShaderConstantI" % stage, 0, i, len(i)),
                  ("Set%sShaderConstantB" % stage, 0, b, len(b))]
    return calls


def capture(run, name):
    """Run ``run()`` — any program that creates one device and draws with it, such as a
    sample's main — and return its draws as a Scene that replays them on either device type.

    While ``run`` executes, every device reports its Clears and draw submissions to a recorder
    (the device's recording hook, ``device.set_recorder``; removed afterwards). Each draw is
    recorded with the complete device state it used (all render states, the three transforms,
    viewport, scissor, material, the active lights) and its vertices normalised to one stream:
    every input the fixed-function pipeline reads is stored as the float32 values the vertex
    fetch produced (FLOAT4, FLOAT1 for PSIZE), so both devices read exactly what they read in
    the original program; with a shader bound, every element of the declaration is stored that
    way (shaders read them by semantic) and the shaders and their constants are recorded too;
    each Clear is replayed with the viewport and scissor it ran with, and so is each
    ID3DXFont::DrawText (a ``Text`` item).
    Only the last device's draws into its first back buffer are kept."""
    recorder = _Recorder()
    previous = device_module.set_recorder(recorder)
    try:
        run()
    finally:
        device_module.set_recorder(previous)
    if recorder.device is None:
        raise ValueError("%s drew nothing" % name)
    draws, pending = [], []
    for item in recorder.items:
        if isinstance(item, (Draw, Text)):
            item.calls = pending + item.calls
            draws.append(item)
            pending = []
        else:
            pending.append(item)
    # (a Clear after the last draw is not replayed: the frame it leaves has no draws)
    width, height, fmt = recorder.last.back_buffer
    return Scene(name, draws, width, height, fmt, recorder.last.auto_depth_format, clear_color=None)


def sample_scene(name):
    """A textbook sample (d3d9emu.samples, e.g. "color_cube") captured as a Scene (see
    ``capture``)."""
    from .. import samples
    module = samples.load(name)
    return capture(lambda: module.main(["--out", ""]), "sample_" + name)


def sample_names():
    from .. import samples
    return samples.names()
