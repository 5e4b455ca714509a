"""The state-block groups of the texture state (d3d9emu/stateblock.py's register_group):
textures (D3DSBT_ALL only), texture-stage states and sampler states, with Wine's lists of
which belong to the pixel and vertex blocks (stateblock.py, from Wine stateblock.c's
pixel_states_texture / vertex_states_texture / pixel_states_sampler / vertex_states_sampler,
checked on Windows by d3d9 stateblock.c)."""
from ._ffi import lib
from .samplers import SLOTS, slot
from .stateblock import (PIXEL_SAMPLER_STATES, PIXEL_TEXTURE_STAGE_STATES, VERTEX_SAMPLER_STATES,
                         VERTEX_TEXTURE_STAGE_STATES, StateGroup, _check_resource, _setter, register_group)
from .texstages import STAGES, _NAMES as _TSS_NAMES

_SAMPLERS = tuple(range(16)) + (lib.D3DDMAPSAMPLER,) + tuple(
    range(lib.D3DVERTEXTEXTURESAMPLER0, lib.D3DVERTEXTEXTURESAMPLER3 + 1))
assert len(_SAMPLERS) == SLOTS
_SAMP_ALL = tuple(range(lib.D3DSAMP_ADDRESSU, lib.D3DSAMP_DMAPOFFSET + 1))
_TSS_ALL = tuple(sorted(_TSS_NAMES))


def _by_name(prefix, names):
    return tuple(getattr(lib, prefix + n) for n in names)


class TextureGroup(StateGroup):
    name = "texture"
    setters = ("SetTexture",)

    def keys(self, device, sbt):
        return _SAMPLERS if sbt == lib.D3DSBT_ALL else ()

    def recorded_keys(self, method, args):
        return (args[0],) if slot(args[0]) is not None else ()

    def capture(self, device, key):
        tex = device.GetTexture(key)
        if tex is not None:
            tex._refs -= 1                  # GetTexture added a reference for the caller
        return tex

    def check(self, device, key, value):
        _check_resource(value, "the texture of sampler %d" % key)

    def apply(self, device, key, value):
        _setter(device, "SetTexture")(key, value)


class _PairGroup(StateGroup):
    """(stage or sampler, state type) keys."""

    def keys(self, device, sbt):
        if sbt == lib.D3DSBT_ALL:
            types = self._all
        elif sbt == lib.D3DSBT_PIXELSTATE:
            types = self._pixel
        else:
            types = self._vertex
        return tuple((u, t) for u in self._units for t in types)

    def recorded_keys(self, method, args):
        u, t = args[0], args[1]
        return ((u, t),) if u in self._units and t in self._all else ()

    def capture(self, device, key):
        return getattr(device, self._getter)(*key)

    def apply(self, device, key, value):
        _setter(device, self.setters[0])(key[0], key[1], value)


class TextureStageGroup(_PairGroup):
    name = "texture_stage_state"
    setters = ("SetTextureStageState",)
    _getter = "GetTextureStageState"
    _units = tuple(range(STAGES))
    _all = _TSS_ALL
    _pixel = _by_name("D3DTSS_", PIXEL_TEXTURE_STAGE_STATES)
    _vertex = _by_name("D3DTSS_", VERTEX_TEXTURE_STAGE_STATES)


class SamplerStateGroup(_PairGroup):
    name = "sampler_state"
    setters = ("SetSamplerState",)
    _getter = "GetSamplerState"
    _units = _SAMPLERS
    _all = _SAMP_ALL
    _pixel = _by_name("D3DSAMP_", PIXEL_SAMPLER_STATES)
    _vertex = _by_name("D3DSAMP_", VERTEX_SAMPLER_STATES)


# Wine applies textures, then texture-stage and sampler states, after the render states
for _g in (TextureGroup(), TextureStageGroup(), SamplerStateGroup()):
    register_group(_g, before="transform")
