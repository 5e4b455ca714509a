"""IDirect3DStateBlock9, built on a registry of state groups.

A state group is one kind of device state: render states, transforms, the viewport, lights,
the vertex declaration, streams, ... (later the shaders and their constants). Each group says

- which keys a D3DSBT_ALL, D3DSBT_PIXELSTATE or D3DSBT_VERTEXSTATE block holds
  (``keys(device, sbt)``: render state numbers, transform numbers, light indices, ...),
- which device setters write it and which keys a call writes (``setters`` and
  ``recorded_keys(method, args)``; used while BeginStateBlock records),
- how to read a key from the device (``capture``) and how to set it back (``apply``, always
  through the device's ordinary setter, so validation and side effects are shared with
  hand-written code).

A block is a dict {group: {key: value}}. CreateStateBlock fills it with every key of its type;
BeginStateBlock / EndStateBlock fill it with the keys the recorded calls wrote (their values as
recorded); Capture re-reads exactly the keys the block holds; Apply sets them. A new kind of
state plugs in by defining a group and calling ``register_group`` (as the shader groups at
the end of this module do).

Rules checked on Windows (Wine dlls/d3d9/tests/stateblock.c, device.c test_refcount and
test_begin_end_state_block): setters called while recording are recorded and not applied (the
device keeps its state; getters return it); Capture of a recorded block captures only the
recorded states; pixel blocks hold no transforms, lights, streams or indices, vertex blocks
hold lights but no transforms, streams or indices; BeginStateBlock while recording and
EndStateBlock without it are D3DERR_INVALIDCALL; a state block holds a reference on its device.
"""
import inspect

import numpy as np

from ._ffi import lib
from .hresult import invalid_call
from .resource import Unknown
from .types import D3DLIGHT9, D3DMATERIAL9, D3DVIEWPORT9, RECT

D3D_OK = lib.D3D_OK
SBT_TYPES = (lib.D3DSBT_ALL, lib.D3DSBT_PIXELSTATE, lib.D3DSBT_VERTEXSTATE)


def _setter(device, name):
    """The device's real setter (the class attribute: while recording, the instance attribute
    of the same name is the recording wrapper)."""
    return getattr(type(device), name).__get__(device)


# ---------------------------------------------------------------- the groups
class StateGroup:
    """Base of the groups; see the module docstring. ``name`` is stable (the effect runtime
    selects groups by it); ``setters`` are the device methods recorded for this group."""
    name = ""
    setters = ()

    def available(self, device):
        return all(hasattr(type(device), s) for s in self.setters)

    def keys(self, device, sbt):
        return ()

    def recorded_keys(self, method, args):
        """Keys a call of ``method`` writes; ``args`` are its arguments in the setter's order
        (defaults filled in). Invalid keys are left out (the real setter then raises or
        ignores the call)."""
        return ()

    def capture(self, device, key):
        raise NotImplementedError

    def capture_many(self, device, keys):
        """{key: value} for many keys (a group may read them in one call)."""
        return {k: self.capture(device, k) for k in keys}

    def apply_many(self, device, values):
        """Apply {key: value} (a group may set contiguous keys in one call)."""
        for k, v in values.items():
            self.apply(device, k, v)

    def recapture(self, device, key, old):
        """The value Capture stores for a key the block already holds."""
        return self.capture(device, key)

    def check(self, device, key, value):
        """Raise D3DError if Apply could not set value (checked for every key before Apply
        changes anything)."""

    def apply(self, device, key, value):
        raise NotImplementedError

    # the undo of a recorded call: by default a capture and an apply
    def save(self, device, key):
        return self.capture(device, key)

    def restore(self, device, key, saved):
        self.apply(device, key, saved)


def _rs(*names):
    return tuple(getattr(lib, "D3DRS_" + n) for n in names)


# Wine dlls/wined3d/stateblock.c pixel_states_render / vertex_states_render, the lists
# dlls/d3d9/tests/stateblock.c (render_state_test_init) checks on Windows. Wine's pixel list
# has no CCW_STENCILFUNC; the D3D9 documentation lists it with the other CCW stencil states
# and Wine's test cannot tell (its test value is the default), so it is included here.
PIXEL_RENDER_STATES = _rs(
    "ALPHABLENDENABLE", "ALPHAFUNC", "ALPHAREF", "ALPHATESTENABLE", "ANTIALIASEDLINEENABLE",
    "BLENDFACTOR", "BLENDOP", "BLENDOPALPHA", "CCW_STENCILFAIL", "CCW_STENCILPASS", "CCW_STENCILZFAIL",
    "CCW_STENCILFUNC", "COLORWRITEENABLE", "COLORWRITEENABLE1", "COLORWRITEENABLE2", "COLORWRITEENABLE3",
    "DEPTHBIAS", "DESTBLEND", "DESTBLENDALPHA", "DITHERENABLE", "FILLMODE", "FOGDENSITY", "FOGEND",
    "FOGSTART", "LASTPIXEL", "SCISSORTESTENABLE", "SEPARATEALPHABLENDENABLE", "SHADEMODE",
    "SLOPESCALEDEPTHBIAS", "SRCBLEND", "SRCBLENDALPHA", "SRGBWRITEENABLE", "STENCILENABLE", "STENCILFAIL",
    "STENCILFUNC", "STENCILMASK", "STENCILPASS", "STENCILREF", "STENCILWRITEMASK", "STENCILZFAIL",
    "TEXTUREFACTOR", "TWOSIDEDSTENCILMODE", "WRAP0", "WRAP1", "WRAP2", "WRAP3", "WRAP4", "WRAP5",
    "WRAP6", "WRAP7", "WRAP8", "WRAP9", "WRAP10", "WRAP11", "WRAP12", "WRAP13", "WRAP14", "WRAP15",
    "ZENABLE", "ZFUNC", "ZWRITEENABLE")
VERTEX_RENDER_STATES = _rs(
    "ADAPTIVETESS_W", "ADAPTIVETESS_X", "ADAPTIVETESS_Y", "ADAPTIVETESS_Z", "AMBIENT",
    "AMBIENTMATERIALSOURCE", "CLIPPING", "CLIPPLANEENABLE", "COLORVERTEX", "CULLMODE",
    "DIFFUSEMATERIALSOURCE", "EMISSIVEMATERIALSOURCE", "ENABLEADAPTIVETESSELLATION", "FOGCOLOR",
    "FOGDENSITY", "FOGENABLE", "FOGEND", "FOGSTART", "FOGTABLEMODE", "FOGVERTEXMODE",
    "INDEXEDVERTEXBLENDENABLE", "LIGHTING", "LOCALVIEWER", "MAXTESSELLATIONLEVEL", "MINTESSELLATIONLEVEL",
    "MULTISAMPLEANTIALIAS", "MULTISAMPLEMASK", "NORMALDEGREE", "NORMALIZENORMALS", "PATCHEDGESTYLE",
    "POINTSCALE_A", "POINTSCALE_B", "POINTSCALE_C", "POINTSCALEENABLE", "POINTSIZE", "POINTSIZE_MAX",
    "POINTSIZE_MIN", "POINTSPRITEENABLE", "POSITIONDEGREE", "RANGEFOGENABLE", "SHADEMODE",
    "SPECULARENABLE", "SPECULARMATERIALSOURCE", "TWEENFACTOR", "VERTEXBLEND")
# Every D3DRENDERSTATETYPE but DEBUGMONITORTOKEN, which Wine's Windows-run test notes is not
# recorded in state blocks.
ALL_RENDER_STATES = tuple(sorted(
    getattr(lib, n) for n in dir(lib) if n.startswith("D3DRS_") and n != "D3DRS_DEBUGMONITORTOKEN"))

# For the texture-stage and sampler groups when the device grows SetTextureStageState and
# SetSamplerState (Wine pixel_states_texture / vertex_states_texture / pixel_states_sampler /
# vertex_states_sampler), by D3DTSS_* / D3DSAMP_* name; textures themselves are in ALL only.
PIXEL_TEXTURE_STAGE_STATES = (
    "ALPHAARG0", "ALPHAARG1", "ALPHAARG2", "ALPHAOP", "BUMPENVLOFFSET", "BUMPENVLSCALE", "BUMPENVMAT00",
    "BUMPENVMAT01", "BUMPENVMAT10", "BUMPENVMAT11", "COLORARG0", "COLORARG1", "COLORARG2", "COLOROP",
    "RESULTARG", "TEXCOORDINDEX", "TEXTURETRANSFORMFLAGS")
VERTEX_TEXTURE_STAGE_STATES = ("TEXCOORDINDEX", "TEXTURETRANSFORMFLAGS")
PIXEL_SAMPLER_STATES = (
    "ADDRESSU", "ADDRESSV", "ADDRESSW", "BORDERCOLOR", "MAGFILTER", "MINFILTER", "MIPFILTER",
    "MIPMAPLODBIAS", "MAXMIPLEVEL", "MAXANISOTROPY", "SRGBTEXTURE", "ELEMENTINDEX")
VERTEX_SAMPLER_STATES = ("DMAPOFFSET",)


class RenderStateGroup(StateGroup):
    name = "render_state"
    setters = ("SetRenderState",)
    _recordable = frozenset(ALL_RENDER_STATES)

    def keys(self, device, sbt):
        if sbt == lib.D3DSBT_ALL:
            return ALL_RENDER_STATES
        return PIXEL_RENDER_STATES if sbt == lib.D3DSBT_PIXELSTATE else VERTEX_RENDER_STATES

    def recorded_keys(self, method, args):
        s = args[0]
        return (s,) if isinstance(s, int) and s in self._recordable else ()

    def capture(self, device, key):
        return device.GetRenderState(key)

    def apply(self, device, key, value):
        _setter(device, "SetRenderState")(key, value)


_TRANSFORMS = ((lib.D3DTS_VIEW, lib.D3DTS_PROJECTION) + tuple(range(lib.D3DTS_TEXTURE0, lib.D3DTS_TEXTURE7 + 1))
               + tuple(range(lib.D3DTS_WORLD, lib.D3DTS_WORLD + 256)))


class TransformGroup(StateGroup):
    """View, projection, the 8 texture and the 256 world matrices (D3DSBT_ALL only)."""
    name = "transform"
    setters = ("SetTransform", "MultiplyTransform")
    _valid = frozenset(_TRANSFORMS)

    def keys(self, device, sbt):
        return _TRANSFORMS if sbt == lib.D3DSBT_ALL else ()

    def recorded_keys(self, method, args):
        s = args[0]
        return (s,) if isinstance(s, int) and s in self._valid else ()

    def capture(self, device, key):
        return device.GetTransform(key)          # a new D3DXMATRIX

    def apply(self, device, key, value):
        _setter(device, "SetTransform")(key, value)


class _SingleGroup(StateGroup):
    """A state with one value (key None), in D3DSBT_ALL only."""

    def keys(self, device, sbt):
        return (None,) if sbt == lib.D3DSBT_ALL else ()

    def recorded_keys(self, method, args):
        return (None,)


class ViewportGroup(_SingleGroup):
    name = "viewport"
    setters = ("SetViewport",)

    def capture(self, device, key):
        return device.GetViewport()

    def check(self, device, key, vp):
        pass    # any viewport SetViewport took applies, larger than the target too (§1.5)

    def apply(self, device, key, value):
        _setter(device, "SetViewport")(D3DVIEWPORT9.from_buffer_copy(value))


class ScissorGroup(_SingleGroup):
    name = "scissor_rect"
    setters = ("SetScissorRect",)

    def capture(self, device, key):
        return device.GetScissorRect()

    def apply(self, device, key, value):
        _setter(device, "SetScissorRect")(RECT.from_buffer_copy(value))


class MaterialGroup(_SingleGroup):
    name = "material"
    setters = ("SetMaterial",)

    def capture(self, device, key):
        return device.GetMaterial()

    def apply(self, device, key, value):
        _setter(device, "SetMaterial")(D3DMATERIAL9.from_buffer_copy(value))


class ClipPlaneGroup(StateGroup):
    name = "clip_plane"
    setters = ("SetClipPlane",)

    def keys(self, device, sbt):
        return tuple(range(lib.D3DMAXUSERCLIPPLANES)) if sbt == lib.D3DSBT_ALL else ()

    def recorded_keys(self, method, args):
        i = args[0]
        return (i,) if isinstance(i, int) and 0 <= i < lib.D3DMAXUSERCLIPPLANES else ()

    def capture(self, device, key):
        return tuple(device.GetClipPlane(key))

    def apply(self, device, key, value):
        _setter(device, "SetClipPlane")(key, value)


class _LightGroupBase(StateGroup):
    """Light indices the device has when the block is created (D3DSBT_ALL and VERTEXSTATE;
    Wine stateblock_init_lights). A light the device never had is not applied."""

    def keys(self, device, sbt):
        return tuple(sorted(device._lights)) if sbt != lib.D3DSBT_PIXELSTATE else ()

    def recorded_keys(self, method, args):
        i = args[0]
        return (int(i) & 0xFFFFFFFF,) if isinstance(i, int) else ()

    # the undo of a recorded SetLight / LightEnable covers the light and its enable (a
    # LightEnable of an unset index also creates the default light)
    def save(self, device, key):
        light = device._lights.get(key)
        return (None if light is None else D3DLIGHT9.from_buffer_copy(light), key in device._light_on)

    def restore(self, device, key, saved):
        light, on = saved
        if light is None:
            device._lights.pop(key, None)
        else:
            device._lights[key] = light
        if on:
            device._light_on.add(key)
        else:
            device._light_on.discard(key)
        device._update_active_lights()


class LightGroup(_LightGroupBase):
    name = "light"
    setters = ("SetLight",)

    def capture(self, device, key):
        light = device._lights.get(key)
        return None if light is None else D3DLIGHT9.from_buffer_copy(light)

    def apply(self, device, key, value):
        if value is not None:
            _setter(device, "SetLight")(key, value)


class LightEnableGroup(_LightGroupBase):
    name = "light_enable"
    setters = ("LightEnable",)

    def capture(self, device, key):
        # Wine wined3d_state_record_lights: a light the device does not have is captured as
        # disabled (and, having no parameters, is not applied)
        return (key in device._lights, key in device._light_on)

    def apply(self, device, key, value):
        exists, on = value
        if exists:
            _setter(device, "LightEnable")(key, on)


def _check_resource(obj, what):
    if obj is not None and obj.released:
        raise invalid_call("Apply: the state block holds a released %s (%s)" % (obj._interface, what))


class VertexDeclarationGroup(StateGroup):
    """The vertex declaration; SetFVF sets it too (D3DSBT_ALL and VERTEXSTATE)."""
    name = "vertex_declaration"
    setters = ("SetVertexDeclaration", "SetFVF")

    def keys(self, device, sbt):
        return (None,) if sbt != lib.D3DSBT_PIXELSTATE else ()

    def recorded_keys(self, method, args):
        return (None,)

    def capture(self, device, key):
        return device._decl

    def check(self, device, key, value):
        _check_resource(value, "the vertex declaration")

    def apply(self, device, key, value):
        _setter(device, "SetVertexDeclaration")(value)


class StreamSourceGroup(StateGroup):
    """Vertex buffer, offset and stride of each stream (D3DSBT_ALL only)."""
    name = "stream_source"
    setters = ("SetStreamSource",)

    def keys(self, device, sbt):
        return tuple(range(lib.D3D9EMU_MAX_STREAMS)) if sbt == lib.D3DSBT_ALL else ()

    def recorded_keys(self, method, args):
        n = args[0]
        return (n,) if isinstance(n, int) and 0 <= n < lib.D3D9EMU_MAX_STREAMS else ()

    def capture(self, device, key):
        src = device._streams[key]
        return (None, 0, 0) if src is None else tuple(src)

    def recapture(self, device, key, old):
        # Windows keeps the block's stream offset on Capture (Wine stateblock.c
        # SB_QUIRK_STREAM_OFFSET_NOT_UPDATED: after Capture and Apply the offset is the old one)
        vb, _, stride = self.capture(device, key)
        return (vb, old[1], stride)

    def check(self, device, key, value):
        vb, offset, _ = value
        _check_resource(vb, "stream %d" % key)
        if vb is not None and offset > vb._length:
            raise invalid_call("Apply: stream %d's offset %d is beyond its %d-byte vertex buffer"
                               % (key, offset, vb._length))

    def apply(self, device, key, value):
        vb, offset, stride = value
        _setter(device, "SetStreamSource")(key, vb, offset if vb is not None else 0, stride)


class IndicesGroup(_SingleGroup):
    name = "indices"
    setters = ("SetIndices",)

    def capture(self, device, key):
        return device._indices

    def check(self, device, key, value):
        _check_resource(value, "the index buffer")

    def apply(self, device, key, value):
        _setter(device, "SetIndices")(value)


class ShaderGroup(StateGroup):
    """The vertex or pixel shader object (ALL, and the VERTEX or PIXEL block)."""

    def __init__(self, name, setter, getter, sbt):
        self.name, self.setters, self._getter, self._sbt = name, (setter,), getter, sbt

    def available(self, device):
        return hasattr(type(device), self.setters[0]) and hasattr(type(device), self._getter)

    def keys(self, device, sbt):
        return (None,) if sbt in (lib.D3DSBT_ALL, self._sbt) else ()

    def recorded_keys(self, method, args):
        return (None,)

    def capture(self, device, key):
        obj = getattr(device, self._getter)()
        if obj is not None:
            obj.Release()           # D3D9's Get* adds a reference for the caller
        return obj

    def check(self, device, key, value):
        _check_resource(value, "the %s" % self.name.replace("_", " "))

    def apply(self, device, key, value):
        _setter(device, self.setters[0])(value)


class ConstantGroup(StateGroup):
    """Shader constant registers: float4 (F), int4 (I) or BOOL (B), one key per register."""

    def __init__(self, name, setter, getter, kind, sbt, count):
        self.name, self.setters, self._getter, self._kind, self._sbt = name, (setter,), getter, kind, sbt
        self._count = count                     # count(device) -> registers
        self._width = 1 if kind == "B" else 4
        self._dtype = np.float32 if kind == "F" else np.int32

    def available(self, device):
        return hasattr(type(device), self.setters[0]) and hasattr(type(device), self._getter)

    def keys(self, device, sbt):
        return tuple(range(self._count(device))) if sbt in (lib.D3DSBT_ALL, self._sbt) else ()

    def recorded_keys(self, method, args):
        start, count = args[0], args[2]
        if not (isinstance(start, int) and isinstance(count, int)) or start < 0 or count < 0 or count > 1 << 16:
            return ()                  # the real setter refuses it
        return tuple(range(start, start + count))

    def capture(self, device, key):
        return self.capture_many(device, [key])[key]

    def capture_many(self, device, keys):
        keys = list(keys)
        if not keys:
            return {}
        lo, hi = min(keys), max(keys) + 1
        data = np.asarray(getattr(device, self._getter)(lo, hi - lo), self._dtype).reshape(hi - lo, self._width)
        return {k: data[k - lo].copy() for k in keys}

    def apply(self, device, key, value):
        _setter(device, self.setters[0])(key, value, 1)

    def apply_many(self, device, values):
        set_ = _setter(device, self.setters[0])
        run = []
        for k in sorted(values):                # one call per run of consecutive registers
            if run and k != run[-1] + 1:
                set_(run[0], np.concatenate([values[r] for r in run]), len(run))
                run = []
            run.append(k)
        if run:
            set_(run[0], np.concatenate([values[r] for r in run]), len(run))


def _register_count(kind, which):
    """The registers of one constant file of the device (software vertex processing devices
    have the larger vertex files: 8192 float, 2048 int and bool)."""
    def count(device):
        c = device._shaders.file(kind)
        return len({"F": c.f, "I": c.i, "B": c.b}[which])
    return count


GROUPS = []
_BY_NAME = {}


def register_group(group, before=None):
    """Add a state group (an instance); groups apply in registration order, or just before
    the group named ``before``."""
    if group.name in _BY_NAME:
        raise ValueError("state group %r is registered already" % group.name)
    if before is None:
        GROUPS.append(group)
    else:
        GROUPS.insert(GROUPS.index(_BY_NAME[before]), group)
    _BY_NAME[group.name] = group
    return group


def group(name):
    return _BY_NAME[name]


# Apply order as Wine's: the vertex shader and its constants, lights, the pixel shader and its
# constants, render states, transforms, indices, declaration, material, viewport, scissor,
# streams, clip planes. The shader groups are live once the device has the shader API
# (StateGroup.available); their D3D9 signatures are SetVertexShader(vs), GetVertexShader(),
# SetVertexShaderConstantF(start, data, count), GetVertexShaderConstantF(start, count), ...
_V, _P = lib.D3DSBT_VERTEXSTATE, lib.D3DSBT_PIXELSTATE
for _g in (ShaderGroup("vertex_shader", "SetVertexShader", "GetVertexShader", _V),
           ConstantGroup("vs_const_f", "SetVertexShaderConstantF", "GetVertexShaderConstantF", "F", _V,
                         _register_count("vs", "F")),
           ConstantGroup("vs_const_i", "SetVertexShaderConstantI", "GetVertexShaderConstantI", "I", _V, _register_count("vs", "I")),
           ConstantGroup("vs_const_b", "SetVertexShaderConstantB", "GetVertexShaderConstantB", "B", _V, _register_count("vs", "B")),
           LightGroup(), LightEnableGroup(),
           ShaderGroup("pixel_shader", "SetPixelShader", "GetPixelShader", _P),
           ConstantGroup("ps_const_f", "SetPixelShaderConstantF", "GetPixelShaderConstantF", "F", _P,
                         _register_count("ps", "F")),
           ConstantGroup("ps_const_i", "SetPixelShaderConstantI", "GetPixelShaderConstantI", "I", _P, _register_count("ps", "I")),
           ConstantGroup("ps_const_b", "SetPixelShaderConstantB", "GetPixelShaderConstantB", "B", _P, _register_count("ps", "B")),
           RenderStateGroup(), TransformGroup(), IndicesGroup(), VertexDeclarationGroup(), MaterialGroup(),
           ViewportGroup(), ScissorGroup(), StreamSourceGroup(), ClipPlaneGroup()):
    register_group(_g)


# ---------------------------------------------------------------- the interface
class IDirect3DStateBlock9(Unknown):
    _interface = "IDirect3DStateBlock9"

    def __init__(self, device, entries, sbt):
        super().__init__()
        self._device = device
        self._entries = entries          # {group: {key: value}}, groups in registry order
        self._type = sbt                 # a D3DSBT_* or 0 for a recorded block
        device.AddRef()                  # Wine test_refcount: a state block holds its device

    def _destroy(self):
        self._entries = {}
        if not self._device.released:
            self._device.Release()

    def GetDevice(self):
        self._check_alive()
        self._device.AddRef()
        return self._device

    def Capture(self):
        """Re-read from the device every state the block holds (a recorded block: only the
        recorded ones)."""
        self._check_alive()
        dev = self._device
        dev._check_alive()
        if getattr(dev, "_sb_recording", None) is not None:
            raise invalid_call("Capture while recording a state block (BeginStateBlock)")
        for g, values in self._entries.items():
            if type(g).recapture is StateGroup.recapture:
                values.update(g.capture_many(dev, list(values)))
            else:
                for k in values:
                    values[k] = g.recapture(dev, k, values[k])
        return D3D_OK

    def Apply(self):
        """Set the block's states on the device through its ordinary setters."""
        self._check_alive()
        dev = self._device
        dev._check_alive()
        if getattr(dev, "_sb_recording", None) is not None:
            raise invalid_call("Apply while recording a state block (BeginStateBlock)")
        for g, values in self._entries.items():
            for k, v in values.items():
                g.check(dev, k, v)
        for g, values in self._entries.items():
            g.apply_many(dev, values)
        return D3D_OK

    # d3d9emu: what the block holds, for the effect runtime and tests
    def state_keys(self):
        """{group name: keys} of the states the block holds."""
        return {g.name: list(v) for g, v in self._entries.items() if v}

    def discard_groups(self, *names):
        """Forget the states of the named groups (an effect's D3DXFX_DONOTSAVESHADERSTATE
        drops "vertex_shader", "vs_const_f", ... from its recorded block)."""
        self._check_alive()
        for g in list(self._entries):
            if g.name in names:
                del self._entries[g]


def create_state_block(device, sbt):
    """The state block CreateStateBlock(sbt) returns: every key of its type, captured now."""
    if sbt not in SBT_TYPES:
        raise invalid_call("CreateStateBlock type %r is not D3DSBT_ALL, D3DSBT_PIXELSTATE or "
                           "D3DSBT_VERTEXSTATE" % (sbt,))
    return block_for(device, {g.name: g.keys(device, sbt) for g in GROUPS if g.available(device)}, sbt)


def block_for(device, selection, sbt=0):
    """d3d9emu: a block holding the given keys ({group name: keys}), captured now. The
    effect runtime builds its save/restore blocks this way or by recording."""
    entries = {}
    for g in GROUPS:
        keys = selection.get(g.name)
        if keys:
            entries[g] = g.capture_many(device, keys)
    return IDirect3DStateBlock9(device, entries, sbt)


# ---------------------------------------------------------------- recording
class _Recording:
    """The block being recorded and the setter wrappers installed on the device instance."""

    def __init__(self, device):
        self.entries = {}
        self.names = []
        self.depth = 0          # a recorded setter that calls another (MultiplyTransform)
        for g in GROUPS:
            if not g.available(device):
                continue
            for name in g.setters:
                device.__dict__[name] = self._wrapper(device, g, name)
                self.names.append(name)

    def _wrapper(self, device, group, name):
        real = _setter(device, name)
        sig = inspect.signature(real)
        entries = self.entries
        rec = self

        def record(*args, **kwargs):
            if rec.depth:
                return real(*args, **kwargs)       # inside a recorded call: its undo covers it
            try:
                b = sig.bind(*args, **kwargs)
            except TypeError:
                return real(*args, **kwargs)       # the real setter reports the bad call
            b.apply_defaults()
            bound = tuple(b.arguments.values())
            keys = group.recorded_keys(name, bound)
            saved = [(k, group.save(device, k)) for k in keys]
            rec.depth += 1
            try:
                result = real(*args, **kwargs)    # validates and stores
                values = entries.setdefault(group, {})
                for k in keys:
                    values[k] = group.capture(device, k)
            finally:
                rec.depth -= 1
                for k, s in saved:                # the device keeps its state
                    group.restore(device, k, s)
            return result

        record.__name__ = name
        record.__doc__ = "recording %s (BeginStateBlock)" % name
        return record

    def finish(self, device):
        for name in self.names:
            device.__dict__.pop(name, None)
        return {g: self.entries[g] for g in GROUPS if g in self.entries}


def begin_recording(device):
    if getattr(device, "_sb_recording", None) is not None:
        raise invalid_call("BeginStateBlock while recording a state block")
    device._sb_recording = _Recording(device)
    return D3D_OK


def end_recording(device):
    rec = getattr(device, "_sb_recording", None)
    if rec is None:
        raise invalid_call("EndStateBlock without BeginStateBlock")
    device._sb_recording = None
    return IDirect3DStateBlock9(device, rec.finish(device), 0)
