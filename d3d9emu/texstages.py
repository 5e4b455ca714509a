"""The eight texture stages' D3DTSS_* states (SetTextureStageState / GetTextureStageState).

Defaults after creation and Reset (the docs' D3DTEXTURESTAGESTATETYPE page; Wine stateblock.c
init_default_texture_state, checked on Windows by d3d9 device.c's state tests): stage 0
COLOROP MODULATE and ALPHAOP SELECTARG1, stages 1-7 DISABLE; COLORARG1 / ALPHAARG1 TEXTURE,
COLORARG2 / ALPHAARG2 CURRENT, COLORARG0 / ALPHAARG0 / RESULTARG CURRENT; TEXCOORDINDEX the
stage's number; TEXTURETRANSFORMFLAGS DISABLE; the bump-mapping values and CONSTANT 0.

The reference device draws with all of them but the bump-mapping ones (BUMPENVMAP and
BUMPENVMAPLUMINANCE raise at the draw, d3d9emu/ref/texstage.py); docs/behaviour.md §13.6.
Values are checked where D3D9 has an enumeration: the D3DTOPs, D3DTA_* arguments (a source
and the COMPLEMENT / ALPHAREPLICATE modifiers; RESULTARG takes CURRENT or TEMP),
TEXCOORDINDEX (set 0-7 with a D3DTSS_TCI_* generation mode), TEXTURETRANSFORMFLAGS
(DISABLE, COUNT1-4, optionally PROJECTED).
"""
import numpy as np

from ._args import float32_bits, to_dword
from ._ffi import lib
from .hresult import D3DError, invalid_call

R = lib
STAGES = 8
_NAMES = {getattr(lib, n): n for n in dir(lib) if n.startswith("D3DTSS_") and not n.startswith("D3DTSS_TCI")}
_TYPES = sorted(_NAMES)
_OPS = {R.D3DTSS_COLOROP, R.D3DTSS_ALPHAOP}
_ARGS = {R.D3DTSS_COLORARG0, R.D3DTSS_COLORARG1, R.D3DTSS_COLORARG2, R.D3DTSS_ALPHAARG0, R.D3DTSS_ALPHAARG1,
         R.D3DTSS_ALPHAARG2}
_FLOATS = {R.D3DTSS_BUMPENVMAT00, R.D3DTSS_BUMPENVMAT01, R.D3DTSS_BUMPENVMAT10, R.D3DTSS_BUMPENVMAT11,
           R.D3DTSS_BUMPENVLSCALE, R.D3DTSS_BUMPENVLOFFSET}
_TCI_MODES = (R.D3DTSS_TCI_PASSTHRU, R.D3DTSS_TCI_CAMERASPACENORMAL, R.D3DTSS_TCI_CAMERASPACEPOSITION,
              R.D3DTSS_TCI_CAMERASPACEREFLECTIONVECTOR, R.D3DTSS_TCI_SPHEREMAP)


def name(Type):
    return _NAMES.get(Type, str(Type))


def defaults(stage):
    d = {t: 0 for t in _TYPES}
    d[R.D3DTSS_COLOROP] = R.D3DTOP_MODULATE if stage == 0 else R.D3DTOP_DISABLE
    d[R.D3DTSS_ALPHAOP] = R.D3DTOP_SELECTARG1 if stage == 0 else R.D3DTOP_DISABLE
    d[R.D3DTSS_COLORARG1] = d[R.D3DTSS_ALPHAARG1] = R.D3DTA_TEXTURE
    for t in (R.D3DTSS_COLORARG2, R.D3DTSS_ALPHAARG2, R.D3DTSS_COLORARG0, R.D3DTSS_ALPHAARG0, R.D3DTSS_RESULTARG):
        d[t] = R.D3DTA_CURRENT
    d[R.D3DTSS_TEXCOORDINDEX] = stage
    return d


def _check_value(Type, v):
    if Type in _OPS:
        return R.D3DTOP_DISABLE <= v <= R.D3DTOP_LERP
    if Type in _ARGS:
        return (v & 0xF) <= R.D3DTA_CONSTANT and not v & ~(0xF | R.D3DTA_COMPLEMENT | R.D3DTA_ALPHAREPLICATE)
    if Type == R.D3DTSS_RESULTARG:
        return v in (R.D3DTA_CURRENT, R.D3DTA_TEMP)
    if Type == R.D3DTSS_TEXCOORDINDEX:
        return (v & 0xFFFF) < 8 and (v & 0xFFFF0000) in _TCI_MODES
    if Type == R.D3DTSS_TEXTURETRANSFORMFLAGS:
        return (v & ~R.D3DTTFF_PROJECTED) <= R.D3DTTFF_COUNT4
    return True


class TextureStages:
    """``states`` (8, 33) uint32 indexed [stage][D3DTSS_*]."""

    def __init__(self):
        self.states = np.zeros((STAGES, max(_TYPES) + 1), np.uint32)
        self.reset()

    def reset(self):
        for s in range(STAGES):
            for t, v in defaults(s).items():
                self.states[s, t] = v
        self.serial = getattr(self, "serial", 0) + 1

    def _where(self, Stage, Type, call):
        # both as their C types (DWORD) first, d3d9emu/_args.py
        Stage, Type = to_dword(Stage, "Stage"), to_dword(Type, "Type")
        if not 0 <= Stage < STAGES:
            raise invalid_call("%s: stage %r is not 0..7 (D3DCAPS9.MaxTextureBlendStages is 8)" % (call, Stage))
        if Type not in _NAMES:
            raise invalid_call("%s: type %r is not a D3DTEXTURESTAGESTATETYPE" % (call, Type))
        return Stage, Type

    def set_state(self, Stage, Type, Value):
        s, t = self._where(Stage, Type, "SetTextureStageState")
        if isinstance(Value, (float, np.floating)):
            if t not in _FLOATS:
                raise TypeError("%s holds a DWORD, not a float" % name(t))
            v = float32_bits(Value, name(t))     # rounded as C rounds: 1e39 is +inf
        else:
            try:
                v = to_dword(Value, name(t))
            except TypeError:
                raise TypeError("%s must be a DWORD, not %s" % (name(t), "None" if Value is None
                                                                else type(Value).__name__)) from None
        if not _check_value(t, v):
            raise D3DError(R.D3DERR_INVALIDCALL, "SetTextureStageState(%d, %s, 0x%X): not a value of that state"
                           % (s, name(t), v))
        self.states[s, t] = v
        self.serial += 1

    def get_state(self, Stage, Type):
        s, t = self._where(Stage, Type, "GetTextureStageState")
        return int(self.states[s, t])


def op_args(op):
    """The argument numbers (0, 1, 2) a D3DTOP reads."""
    if op == R.D3DTOP_SELECTARG1:
        return (1,)
    if op == R.D3DTOP_SELECTARG2:
        return (2,)
    if op in (R.D3DTOP_MULTIPLYADD, R.D3DTOP_LERP):
        return (0, 1, 2)
    return (1, 2)


_ARG_TYPES = {
    "color": (R.D3DTSS_COLORARG0, R.D3DTSS_COLORARG1, R.D3DTSS_COLORARG2),
    "alpha": (R.D3DTSS_ALPHAARG0, R.D3DTSS_ALPHAARG1, R.D3DTSS_ALPHAARG2),
}


def reads_texture(row):
    """Whether a stage (its state row) reads its texture: an argument D3DTA_TEXTURE of an op
    that uses it, or an op that takes the texture's alpha itself."""
    for kind, op_type in (("color", R.D3DTSS_COLOROP), ("alpha", R.D3DTSS_ALPHAOP)):
        op = int(row[op_type])
        if op == R.D3DTOP_DISABLE:
            continue
        if op in (R.D3DTOP_BLENDTEXTUREALPHA, R.D3DTOP_BLENDTEXTUREALPHAPM):
            return True
        for k in op_args(op):
            if int(row[_ARG_TYPES[kind][k]]) & 0xF == R.D3DTA_TEXTURE:
                return True
    return False


def used_stages(device):
    """The stages the fixed-function pixel cascade runs: stage k while its COLOROP is not
    DISABLE, ending before the first stage that reads a texture with none bound (such a stage
    and the ones after it are disabled, docs/behaviour.md §2.8). Returns [(stage, reads
    its texture)]."""
    st = device._stages.states
    out = []
    for k in range(STAGES):
        row = st[k]
        if int(row[R.D3DTSS_COLOROP]) == R.D3DTOP_DISABLE:
            break
        reads = reads_texture(row)
        if reads and device._samplers.textures[k] is None:
            break
        out.append((k, reads))
    return out
