"""Direct3DCreate9 and IDirect3D9: one headless adapter with a HAL and a REF device."""
from ._ffi import lib
from .hresult import D3DError, invalid_call
from .resource import Unknown
from .surface import DEPTH_FORMATS, RENDER_TARGET_FORMATS
from .types import D3DCAPS9, D3DDISPLAYMODE

# The headless "desktop": what GetAdapterDisplayMode reports.
DISPLAY_WIDTH, DISPLAY_HEIGHT, DISPLAY_REFRESH = 1920, 1080, 60
DEVICE_TYPES = (lib.D3DDEVTYPE_HAL, lib.D3DDEVTYPE_REF)


def _check_adapter(adapter, devtype=None):
    if adapter != lib.D3DADAPTER_DEFAULT:
        raise invalid_call("adapter %r: d3d9emu has one adapter, D3DADAPTER_DEFAULT (0)" % (adapter,))
    if devtype is not None and devtype not in DEVICE_TYPES:
        raise D3DError(lib.D3DERR_NOTAVAILABLE, "device type %r: d3d9emu offers D3DDEVTYPE_HAL and "
                       "D3DDEVTYPE_REF" % (devtype,))


def device_caps(devtype):
    """D3DCAPS9 with what d3d9emu really does."""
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
    c.ShadeCaps = (lib.D3DPSHADECAPS_COLORGOURAUDRGB | lib.D3DPSHADECAPS_SPECULARGOURAUDRGB |
                   lib.D3DPSHADECAPS_ALPHAGOURAUDBLEND)
    c.LineCaps = lib.D3DLINECAPS_ZTEST | lib.D3DLINECAPS_BLEND | lib.D3DLINECAPS_ALPHACMP
    c.MaxTextureWidth = c.MaxTextureHeight = lib.D3D9EMU_MAX_TARGET_SIZE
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
    # The textbooks' effect samples ask for 2.0 shaders; d3d9emu's effect framework runs the
    # vs_2_0 / ps_2_0 subset of HLSL they use.
    c.VertexShaderVersion = 0xFFFE0200
    c.PixelShaderVersion = 0xFFFF0200
    c.MaxVertexShaderConst = 256
    c.PixelShader1xMaxValue = 8.0
    c.MasterAdapterOrdinal = 0
    c.AdapterOrdinalInGroup = 0
    c.NumberOfAdaptersInGroup = 1
    c.DeclTypes = 0x3FF
    c.NumSimultaneousRTs = 1
    return c


class IDirect3D9(Unknown):
    _interface = "IDirect3D9"

    def GetAdapterCount(self):
        self._check_alive()
        return 1

    def GetAdapterModeCount(self, Adapter, Format):
        self._check_alive()
        _check_adapter(Adapter)
        return 1 if Format == lib.D3DFMT_X8R8G8B8 else 0

    def GetAdapterDisplayMode(self, Adapter):
        self._check_alive()
        _check_adapter(Adapter)
        return D3DDISPLAYMODE(DISPLAY_WIDTH, DISPLAY_HEIGHT, DISPLAY_REFRESH, lib.D3DFMT_X8R8G8B8)

    def EnumAdapterModes(self, Adapter, Format, Mode):
        self._check_alive()
        _check_adapter(Adapter)
        if Format != lib.D3DFMT_X8R8G8B8 or Mode != 0:
            raise invalid_call("adapter mode %r of format %r does not exist" % (Mode, Format))
        return self.GetAdapterDisplayMode(Adapter)

    def CheckDeviceType(self, Adapter, DevType, AdapterFormat, BackBufferFormat, bWindowed):
        self._check_alive()
        _check_adapter(Adapter, DevType)
        bb = BackBufferFormat
        if AdapterFormat != lib.D3DFMT_X8R8G8B8 or (bb not in RENDER_TARGET_FORMATS and
                                                    not (bWindowed and bb == lib.D3DFMT_UNKNOWN)):
            raise D3DError(lib.D3DERR_NOTAVAILABLE, "display format %r with back buffer format %r is "
                           "not available" % (AdapterFormat, bb))
        return lib.D3D_OK

    def CheckDeviceFormat(self, Adapter, DeviceType, AdapterFormat, Usage, RType, CheckFormat):
        self._check_alive()
        _check_adapter(Adapter, DeviceType)
        if Usage & lib.D3DUSAGE_DEPTHSTENCIL:
            ok = CheckFormat in DEPTH_FORMATS
        elif Usage & lib.D3DUSAGE_RENDERTARGET:
            ok = CheckFormat in RENDER_TARGET_FORMATS
        else:
            from .surface import FORMATS
            ok = CheckFormat in FORMATS
        if not ok:
            raise D3DError(lib.D3DERR_NOTAVAILABLE, "format %r is not available for that use" % (CheckFormat,))
        return lib.D3D_OK

    def CheckDepthStencilMatch(self, Adapter, DeviceType, AdapterFormat, RenderTargetFormat, DepthStencilFormat):
        self._check_alive()
        _check_adapter(Adapter, DeviceType)
        if DepthStencilFormat not in DEPTH_FORMATS:
            raise D3DError(lib.D3DERR_NOTAVAILABLE, "depth format %r is not available" % (DepthStencilFormat,))
        return lib.D3D_OK

    def CheckDeviceMultiSampleType(self, Adapter, DeviceType, SurfaceFormat, Windowed, MultiSampleType):
        self._check_alive()
        _check_adapter(Adapter, DeviceType)
        if MultiSampleType != lib.D3DMULTISAMPLE_NONE:
            raise D3DError(lib.D3DERR_NOTAVAILABLE, "d3d9emu does not multisample")
        return 0   # the quality-levels out-parameter

    def GetDeviceCaps(self, Adapter, DeviceType):
        self._check_alive()
        _check_adapter(Adapter, DeviceType)
        return device_caps(DeviceType)

    def GetAdapterMonitor(self, Adapter):
        self._check_alive()
        _check_adapter(Adapter)
        return None

    def CreateDevice(self, Adapter, DeviceType, hFocusWindow, BehaviorFlags, pPresentationParameters):
        """-> IDirect3DDevice9. Headless: hFocusWindow is ignored (None). Zero back-buffer
        sizes are replaced by the headless window's 640x480 and written back into the
        present parameters, as D3D9 writes back the window's client size."""
        self._check_alive()
        _check_adapter(Adapter, DeviceType)
        from .device import IDirect3DDevice9
        return IDirect3DDevice9(self, DeviceType, hFocusWindow, BehaviorFlags, pPresentationParameters)


def Direct3DCreate9(SDKVersion=lib.D3D_SDK_VERSION):
    """-> IDirect3D9, or None when SDKVersion is not D3D_SDK_VERSION (as the real call)."""
    if (int(SDKVersion) & 0x7FFFFFFF) != lib.D3D_SDK_VERSION:
        return None
    return IDirect3D9()
