"""Devices for the effect tests: a real d3d9emu device (its shader API, render states,
transforms, lights, state blocks) whose shader calls are also logged in `dev.calls`, so a test
can see what BeginPass and CommitChanges send; and, with textures=True, stand-ins for the
texture calls the device does not have yet (SetSamplerState, SetTexture, SetTextureStageState
and their getters). `fregs`, `iregs`, `bregs` read the constant registers."""
import functools

import numpy as np

from d3d9emu.testing import make_device

LOGGED = ["SetVertexShader", "SetPixelShader"] + ["Set%sShaderConstant%s" % (s, t) for s in ("Vertex", "Pixel")
                                                  for t in "FIB"]


def _logger(base, name):
    @functools.wraps(getattr(base, name))          # the real signature (state-block recording binds it)
    def call(self, *args):
        if name.startswith(("SetVertexShaderConstant", "SetPixelShaderConstant")):
            self.calls.append((name, args[0], args[2]))
        else:
            self.calls.append((name, args[0]))
        return getattr(super(type(self), self), name)(*args)
    return call


class _TextureAPI:
    def SetSamplerState(self, Sampler, Type, Value):
        self.calls.append(("SetSamplerState", Sampler, Type, Value))
        self._samp[(Sampler, Type)] = Value

    def GetSamplerState(self, Sampler, Type):
        return self._samp.get((Sampler, Type), 0)

    def SetTextureStageState(self, Stage, Type, Value):
        self.calls.append(("SetTextureStageState", Stage, Type, Value))
        self._tss[(Stage, Type)] = Value

    def GetTextureStageState(self, Stage, Type):
        return self._tss.get((Stage, Type), 0)

    def SetTexture(self, Stage, pTexture):
        self.calls.append(("SetTexture", Stage, pTexture))
        self._tex[Stage] = pTexture

    def GetTexture(self, Stage):
        return self._tex.get(Stage)


_CLASSES = {}


def effect_device(textures=False, **kw):
    dev = make_device(**kw)
    base = type(dev)
    cls = _CLASSES.get((base, textures))
    if cls is None:
        methods = {n: _logger(base, n) for n in LOGGED}
        bases = (_TextureAPI, base) if textures else (base,)
        cls = _CLASSES[(base, textures)] = type("Logged" + base.__name__, bases, methods)
    dev.__class__ = cls
    dev.calls = []
    dev._samp, dev._tss, dev._tex = {}, {}, {}
    return dev


def fregs(dev, stage="vs", n=None):
    get = dev.GetVertexShaderConstantF if stage == "vs" else dev.GetPixelShaderConstantF
    n = n or (256 if stage == "vs" else 224)
    return get(0, n).reshape(n, 4)


def iregs(dev, stage="vs"):
    get = dev.GetVertexShaderConstantI if stage == "vs" else dev.GetPixelShaderConstantI
    return get(0, 16).reshape(16, 4)


def bregs(dev, stage="vs"):
    get = dev.GetVertexShaderConstantB if stage == "vs" else dev.GetPixelShaderConstantB
    return np.asarray(get(0, 16))


def tokens(shader):
    return tuple(np.frombuffer(bytes(shader.GetFunction()), np.uint32))
