"""The device's samplers: the texture bound to each, and its D3DSAMP_* states.

D3D9 numbers samplers 0..15 (pixel shaders and the fixed-function stages, whose stage n
samples with sampler n), D3DDMAPSAMPLER (256) and D3DVERTEXTEXTURESAMPLER0..3 (257..260,
vs_3_0's texldl). They are kept in 21 slots in that order (``slot``). Every state has its D3D9
default after device creation and Reset (Wine stateblock.c init_default_sampler_states,
checked on Windows by d3d9 device.c test_reset_fullscreen's state checks and DXVK's
ResetState): ADDRESSU/V/W WRAP, BORDERCOLOR 0, MAGFILTER and MINFILTER POINT, MIPFILTER NONE,
MIPMAPLODBIAS 0.0, MAXMIPLEVEL 0, MAXANISOTROPY 1, SRGBTEXTURE FALSE, ELEMENTINDEX 0,
DMAPOFFSET 0.

Values are checked where D3D9 has an enumeration (docs/behaviour.md §13.2): address modes
WRAP..MIRRORONCE, MIN/MAGFILTER NONE..ANISOTROPIC (NONE draws as POINT; ANISOTROPIC
magnification as LINEAR), MIPFILTER NONE..LINEAR; other filters (PYRAMIDALQUAD,
GAUSSIANQUAD, CONVOLUTIONMONO) are not in D3DCAPS9.TextureFilterCaps and are refused.
MIPMAPLODBIAS holds a float's bits (a Python float is accepted, as for the float render
states).
"""
import numpy as np

from ._args import float32_bits, null, to_dword
from ._ffi import lib
from .hresult import D3DError, invalid_call

D3D_OK = lib.D3D_OK
SLOTS = lib.D3D9EMU_SAMPLERS
STATES = 14                                   # D3DSAMP_* are 1..13
_NAMES = {getattr(lib, n): n for n in dir(lib) if n.startswith("D3DSAMP_")}
DEFAULTS = {
    lib.D3DSAMP_ADDRESSU: lib.D3DTADDRESS_WRAP, lib.D3DSAMP_ADDRESSV: lib.D3DTADDRESS_WRAP,
    lib.D3DSAMP_ADDRESSW: lib.D3DTADDRESS_WRAP, lib.D3DSAMP_BORDERCOLOR: 0,
    lib.D3DSAMP_MAGFILTER: lib.D3DTEXF_POINT, lib.D3DSAMP_MINFILTER: lib.D3DTEXF_POINT,
    lib.D3DSAMP_MIPFILTER: lib.D3DTEXF_NONE, lib.D3DSAMP_MIPMAPLODBIAS: 0, lib.D3DSAMP_MAXMIPLEVEL: 0,
    lib.D3DSAMP_MAXANISOTROPY: 1, lib.D3DSAMP_SRGBTEXTURE: 0, lib.D3DSAMP_ELEMENTINDEX: 0,
    lib.D3DSAMP_DMAPOFFSET: 0,
}
_ADDRESS = range(lib.D3DTADDRESS_WRAP, lib.D3DTADDRESS_MIRRORONCE + 1)
_ALLOWED = {
    lib.D3DSAMP_ADDRESSU: _ADDRESS, lib.D3DSAMP_ADDRESSV: _ADDRESS, lib.D3DSAMP_ADDRESSW: _ADDRESS,
    lib.D3DSAMP_MAGFILTER: range(lib.D3DTEXF_NONE, lib.D3DTEXF_ANISOTROPIC + 1),
    lib.D3DSAMP_MINFILTER: range(lib.D3DTEXF_NONE, lib.D3DTEXF_ANISOTROPIC + 1),
    lib.D3DSAMP_MIPFILTER: range(lib.D3DTEXF_NONE, lib.D3DTEXF_LINEAR + 1),
}


def slot(Sampler):
    """The slot of a D3D9 sampler number, or None when it names no sampler."""
    if isinstance(Sampler, bool) or not isinstance(Sampler, (int, np.integer)):
        return None
    s = int(Sampler)
    if 0 <= s < 16:
        return s
    if s == lib.D3DDMAPSAMPLER:
        return 16
    if lib.D3DVERTEXTEXTURESAMPLER0 <= s <= lib.D3DVERTEXTEXTURESAMPLER3:
        return 17 + s - lib.D3DVERTEXTEXTURESAMPLER0
    return None


def state_name(Type):
    return _NAMES.get(Type, str(Type))


def _as_dword(value, what):
    """A sampler state's DWORD, as SetRenderState converts its Value (d3d9emu/_args.py): a
    float's bits rounded to float32 as C rounds (1e39 is +inf), negative ints wrapped."""
    if isinstance(value, (float, np.floating)):
        return float32_bits(value, what)
    try:
        return to_dword(value, what)
    except TypeError:
        raise TypeError("%s must be a DWORD (an int, a D3DCOLOR or, for MIPMAPLODBIAS, a float), not %s"
                        % (what, "None" if value is None else type(value).__name__)) from None


class SamplerBindings:
    """Textures and sampler states of a device: ``textures`` (21 slots, a texture or None),
    ``states`` (21, 14) uint32, indexed [slot][D3DSAMP_*]."""

    def __init__(self):
        self.textures = [None] * SLOTS
        self.states = np.zeros((SLOTS, STATES), np.uint32)
        self.reset()

    def reset(self):
        self.textures = [None] * SLOTS
        for t, v in DEFAULTS.items():
            self.states[:, t] = v
        self.serial = getattr(self, "serial", 0) + 1

    def _slot(self, Sampler, call):
        k = slot(to_dword(Sampler, "Sampler"))
        if k is None:
            raise invalid_call("%s: sampler %r is not 0..15, D3DDMAPSAMPLER or D3DVERTEXTEXTURESAMPLER0..3"
                               % (call, Sampler))
        return k

    def set_texture(self, Stage, texture):
        from .texture import IDirect3DBaseTexture9
        k = self._slot(Stage, "SetTexture")
        texture = null(texture)             # 0 is NULL, as in C: it unbinds
        if texture is not None:
            if not isinstance(texture, IDirect3DBaseTexture9):
                raise invalid_call("SetTexture needs a texture (IDirect3DTexture9, IDirect3DCubeTexture9) or None, "
                                   "not %s" % type(texture).__name__)
            texture._check_alive()
            if texture._pool == lib.D3DPOOL_SCRATCH:
                # Wine wined3d_device_set_texture: scratch textures are rejected
                raise invalid_call("SetTexture of a D3DPOOL_SCRATCH texture (scratch resources cannot be bound)")
        self.textures[k] = texture
        self.serial += 1

    def get_texture(self, Stage):
        tex = self.textures[self._slot(Stage, "GetTexture")]
        if tex is not None:
            tex._refs += 1          # D3D9's Get* adds a reference (a bound texture may be at 0)
        return tex

    def set_state(self, Sampler, Type, Value):
        k = self._slot(Sampler, "SetSamplerState")
        Type = to_dword(Type, "Type")
        if Type not in DEFAULTS:
            raise invalid_call("SetSamplerState: type %r is not a D3DSAMPLERSTATETYPE (1..13)" % (Type,))
        if isinstance(Value, (float, np.floating)) and Type != lib.D3DSAMP_MIPMAPLODBIAS:
            raise TypeError("%s holds a DWORD, not a float (floats are for D3DSAMP_MIPMAPLODBIAS)"
                            % state_name(Type))
        v = _as_dword(Value, state_name(Type))
        allowed = _ALLOWED.get(Type)
        if allowed is not None and v not in allowed:
            raise D3DError(lib.D3DERR_INVALIDCALL, "SetSamplerState(%d, %s, %d): not a value D3DCAPS9 reports "
                           "for that state" % (Sampler, state_name(Type), v))
        self.states[k, Type] = v
        self.serial += 1

    def get_state(self, Sampler, Type):
        k = self._slot(Sampler, "GetSamplerState")
        Type = to_dword(Type, "Type")
        if Type not in DEFAULTS:
            raise invalid_call("GetSamplerState: type %r is not a D3DSAMPLERSTATETYPE (1..13)" % (Type,))
        return int(self.states[k, Type])


_TEXTURE_OPS = None


def program_samples_textures(program):
    """Whether a shader program has a texture-sampling instruction."""
    global _TEXTURE_OPS
    if _TEXTURE_OPS is None:
        _TEXTURE_OPS = {getattr(lib, n) for n in dir(lib)
                        if n.startswith("D3DSIO_TEX") and n not in ("D3DSIO_TEXCOORD", "D3DSIO_TEXKILL",
                                                                    "D3DSIO_TEXDEPTH", "D3DSIO_TEXM3x2PAD",
                                                                    "D3DSIO_TEXM3x3PAD", "D3DSIO_TEXDP3",
                                                                    "D3DSIO_TEXM3x3", "D3DSIO_TEXM3x2DEPTH")}
    return any(ins.opcode in _TEXTURE_OPS for ins in program.code)


def sampling_reason(device):
    """Why the next draw samples a texture (a phrase), or None: a shader with a sampling
    instruction, or a fixed-function stage that reads its bound texture."""
    from .texstages import used_stages
    sh = device._shaders
    for program in (sh.vs.program if sh.vs is not None else None, sh.ps.program if sh.ps is not None else None):
        if program is not None and program_samples_textures(program):
            return "this draw's shader samples a texture"
    if sh.ps is None:
        for stage, reads in used_stages(device):
            if reads:
                return "texture stage %d reads the texture bound to it" % stage
    return None


def check_hal_draw(device):
    """The C device does not sample textures yet: a draw that would sample one raises instead
    of drawing untextured."""
    why = sampling_reason(device)
    if why is not None:
        raise D3DError(lib.E_NOTIMPL, "the C device (D3DDEVTYPE_HAL) does not sample textures yet: %s; draw it on "
                       "D3DDEVTYPE_REF" % why)
