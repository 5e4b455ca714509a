"""What the headless adapter reports: the device caps and the display mode.

Below both IDirect3D9 (direct3d9.py), which reports them for an adapter, and the device
(device.py), which reports them for itself.
"""
import numpy as np

from ._ffi import lib
from .types import D3DCAPS9, D3DDISPLAYMODE

# The headless "desktop": what GetAdapterDisplayMode and GetDisplayMode report.
DISPLAY_WIDTH, DISPLAY_HEIGHT, DISPLAY_REFRESH = 1920, 1080, 60
DISPLAY_FORMAT = lib.D3DFMT_X8R8G8B8
DEVICE_TYPES = (lib.D3DDEVTYPE_HAL, lib.D3DDEVTYPE_REF)
# Instructions one shader invocation may execute (D3DCAPS9.MaxVShaderInstructionsExecuted, the
# D3D9 minimum for vs_3_0 / ps_3_0).
MAX_INSTRUCTIONS_EXECUTED = 65535


def display_mode():
    """The desktop's D3DDISPLAYMODE."""
    return D3DDISPLAYMODE(DISPLAY_WIDTH, DISPLAY_HEIGHT, DISPLAY_REFRESH, DISPLAY_FORMAT)


def device_caps(devtype, software=False):
    """D3DCAPS9 with what d3d9emu really does; ``software``: a software-vertex-processing
    device (its vertex shaders have the larger constant files)."""
    c = D3DCAPS9()
    c.DeviceType = devtype
    c.AdapterOrdinal = 0
    c.Caps3 = lib.D3DCAPS3_COPY_TO_SYSTEMMEM | lib.D3DCAPS3_ALPHA_FULLSCREEN_FLIP_OR_DISCARD
    c.PresentationIntervals = lib.D3DPRESENT_INTERVAL_IMMEDIATE | lib.D3DPRESENT_INTERVAL_ONE
    c.DevCaps = (lib.D3DDEVCAPS_HWTRANSFORMANDLIGHT | lib.D3DDEVCAPS_HWRASTERIZATION |
                 lib.D3DDEVCAPS_PUREDEVICE | lib.D3DDEVCAPS_DRAWPRIMITIVES2 |
                 lib.D3DDEVCAPS_DRAWPRIMITIVES2EX | lib.D3DDEVCAPS_DRAWPRIMTLVERTEX |
                 lib.D3DDEVCAPS_EXECUTESYSTEMMEMORY | lib.D3DDEVCAPS_TLVERTEXSYSTEMMEMORY |
                 lib.D3DDEVCAPS_CANRENDERAFTERFLIP)
    c.PrimitiveMiscCaps = (lib.D3DPMISCCAPS_MASKZ | lib.D3DPMISCCAPS_CULLNONE | lib.D3DPMISCCAPS_CULLCW |
                           lib.D3DPMISCCAPS_CULLCCW | lib.D3DPMISCCAPS_COLORWRITEENABLE |
                           lib.D3DPMISCCAPS_CLIPTLVERTS | lib.D3DPMISCCAPS_BLENDOP |
                           lib.D3DPMISCCAPS_SEPARATEALPHABLEND)
    c.RasterCaps = lib.D3DPRASTERCAPS_ZTEST | lib.D3DPRASTERCAPS_SCISSORTEST
    cmp_all = 0xFF
    c.ZCmpCaps = cmp_all
    c.AlphaCmpCaps = cmp_all
    c.SrcBlendCaps = c.DestBlendCaps = 0x3FFF     # ZERO .. BLENDFACTOR
    c.StencilCaps = (lib.D3DSTENCILCAPS_KEEP | lib.D3DSTENCILCAPS_ZERO | lib.D3DSTENCILCAPS_REPLACE |
                     lib.D3DSTENCILCAPS_INCRSAT | lib.D3DSTENCILCAPS_DECRSAT | lib.D3DSTENCILCAPS_INVERT |
                     lib.D3DSTENCILCAPS_INCR | lib.D3DSTENCILCAPS_DECR | lib.D3DSTENCILCAPS_TWOSIDED)
    c.ShadeCaps = (lib.D3DPSHADECAPS_COLORGOURAUDRGB | lib.D3DPSHADECAPS_SPECULARGOURAUDRGB |
                   lib.D3DPSHADECAPS_ALPHAGOURAUDBLEND)
    c.LineCaps = lib.D3DLINECAPS_ZTEST | lib.D3DLINECAPS_BLEND | lib.D3DLINECAPS_ALPHACMP
    c.MaxTextureWidth = c.MaxTextureHeight = lib.D3D9EMU_MAX_TARGET_SIZE
    _texture_caps(c)
    gb = float(lib.D3D9EMU_GUARD_BAND)
    c.GuardBandLeft, c.GuardBandTop, c.GuardBandRight, c.GuardBandBottom = -gb, -gb, gb, gb
    c.MaxVertexW = 1e10
    c.FVFCaps = 8 | lib.D3DFVFCAPS_PSIZE
    c.MaxTextureBlendStages = 8
    c.MaxSimultaneousTextures = 8
    c.VertexProcessingCaps = (lib.D3DVTXPCAPS_MATERIALSOURCE7 | lib.D3DVTXPCAPS_DIRECTIONALLIGHTS |
                              lib.D3DVTXPCAPS_POSITIONALLIGHTS | lib.D3DVTXPCAPS_LOCALVIEWER)
    c.MaxActiveLights = lib.D3D9EMU_MAX_LIGHTS
    c.MaxPointSize = float(lib.D3D9EMU_MAX_POINT_SIZE)
    c.MaxPrimitiveCount = lib.D3D9EMU_MAX_PRIMITIVES
    c.MaxVertexIndex = lib.D3D9EMU_MAX_VERTEX_INDEX
    c.MaxStreams = lib.D3D9EMU_MAX_STREAMS
    c.MaxStreamStride = lib.D3D9EMU_MAX_STREAM_STRIDE
    _shader_caps(c, software)
    c.MasterAdapterOrdinal = 0
    c.AdapterOrdinalInGroup = 0
    c.NumberOfAdaptersInGroup = 1
    c.DeclTypes = 0x3FF
    c.NumSimultaneousRTs = 1
    return c


def _texture_caps(c):
    """What the samplers do (d3d9emu/samplers.py, docs/behaviour.md §13): any size (no POW2
    or NONPOW2CONDITIONAL restriction), mip chains, cube maps, projected coordinates; point,
    linear and anisotropic filtering, point and linear mip filtering; every address mode."""
    c.TextureCaps = (lib.D3DPTEXTURECAPS_PERSPECTIVE | lib.D3DPTEXTURECAPS_ALPHA | lib.D3DPTEXTURECAPS_PROJECTED |
                     lib.D3DPTEXTURECAPS_CUBEMAP | lib.D3DPTEXTURECAPS_MIPMAP | lib.D3DPTEXTURECAPS_MIPCUBEMAP)
    filters = (lib.D3DPTFILTERCAPS_MINFPOINT | lib.D3DPTFILTERCAPS_MINFLINEAR | lib.D3DPTFILTERCAPS_MINFANISOTROPIC |
               lib.D3DPTFILTERCAPS_MIPFPOINT | lib.D3DPTFILTERCAPS_MIPFLINEAR | lib.D3DPTFILTERCAPS_MAGFPOINT |
               lib.D3DPTFILTERCAPS_MAGFLINEAR | lib.D3DPTFILTERCAPS_MAGFANISOTROPIC)
    c.TextureFilterCaps = c.CubeTextureFilterCaps = filters
    c.VertexTextureFilterCaps = filters
    c.TextureAddressCaps = (lib.D3DPTADDRESSCAPS_WRAP | lib.D3DPTADDRESSCAPS_MIRROR | lib.D3DPTADDRESSCAPS_CLAMP |
                            lib.D3DPTADDRESSCAPS_BORDER | lib.D3DPTADDRESSCAPS_INDEPENDENTUV |
                            lib.D3DPTADDRESSCAPS_MIRRORONCE)
    c.RasterCaps |= lib.D3DPRASTERCAPS_MIPMAPLODBIAS | lib.D3DPRASTERCAPS_ANISOTROPY
    c.MaxAnisotropy = lib.D3D9EMU_MAX_ANISOTROPY
    c.MaxTextureRepeat = 0          # no limit on coordinates (float64 / float32 wrap, §13.3)
    c.MaxTextureAspectRatio = lib.D3D9EMU_MAX_TARGET_SIZE
    c.DevCaps |= lib.D3DDEVCAPS_TEXTURESYSTEMMEMORY | lib.D3DDEVCAPS_TEXTUREVIDEOMEMORY
    c.Caps2 |= lib.D3DCAPS2_DYNAMICTEXTURES


def _shader_caps(c, software):
    """The shader models and limits d3d9emu.shader's validator enforces (d3d9emu/shader/
    validate.py) and the executors implement: vs_1_1..vs_3_0 and ps_1_1..ps_3_0 without texture
    sampling. vs_2_x / ps_2_x are validated against the largest 2_x caps, reported here."""
    c.VertexShaderVersion = 0xFFFE0300
    c.PixelShaderVersion = 0xFFFF0300
    # Wine device.c test_vertex_shader_constant (on Windows): 8192 on a software-vertex-
    # processing device; a mixed device reports the hardware count
    c.MaxVertexShaderConst = 8192 if software else 256
    # ps_1_x values are never clamped between instructions (only constants are, rule R26 of
    # docs/shader-arithmetic.md), so every float passes through unmodified
    c.PixelShader1xMaxValue = float(np.finfo(np.float32).max)
    vs = c.VS20Caps
    vs.Caps = lib.D3DVS20CAPS_PREDICATION
    vs.DynamicFlowControlDepth = lib.D3DVS20_MAX_DYNAMICFLOWCONTROLDEPTH
    vs.NumTemps = lib.D3DVS20_MAX_NUMTEMPS
    vs.StaticFlowControlDepth = lib.D3DVS20_MAX_STATICFLOWCONTROLDEPTH
    ps = c.PS20Caps
    # no GRADIENTINSTRUCTIONS (dsx/dsy) and no texture-read caps until textures exist
    ps.Caps = lib.D3DPS20CAPS_ARBITRARYSWIZZLE | lib.D3DPS20CAPS_PREDICATION
    ps.DynamicFlowControlDepth = lib.D3DPS20_MAX_DYNAMICFLOWCONTROLDEPTH
    ps.NumTemps = lib.D3DPS20_MAX_NUMTEMPS
    ps.StaticFlowControlDepth = lib.D3DPS20_MAX_STATICFLOWCONTROLDEPTH
    ps.NumInstructionSlots = lib.D3DPS20_MAX_NUMINSTRUCTIONSLOTS
    # executed-instruction budgets (D3D9's minimum for 3_0; an invocation stops there,
    # docs/shaders.md) and the 3_0 slot limits
    c.MaxVShaderInstructionsExecuted = MAX_INSTRUCTIONS_EXECUTED
    c.MaxPShaderInstructionsExecuted = MAX_INSTRUCTIONS_EXECUTED
    c.MaxVertexShader30InstructionSlots = lib.D3DMAX30SHADERINSTRUCTIONS
    c.MaxPixelShader30InstructionSlots = lib.D3DMAX30SHADERINSTRUCTIONS
