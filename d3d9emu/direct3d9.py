"""Direct3DCreate9 and IDirect3D9: one headless adapter with a HAL and a REF device."""
from ._ffi import lib
from .caps import DEVICE_TYPES, DISPLAY_FORMAT, device_caps, display_mode
from .device import IDirect3DDevice9
from .hresult import D3DError, invalid_call
from .resource import Unknown
from .surface import DEPTH_FORMATS, FORMATS, RENDER_TARGET_FORMATS


def _check_adapter(adapter, devtype=None):
    if adapter != lib.D3DADAPTER_DEFAULT:
        raise invalid_call("adapter %r: d3d9emu has one adapter, D3DADAPTER_DEFAULT (0)" % (adapter,))
    if devtype is not None and devtype not in DEVICE_TYPES:
        raise D3DError(lib.D3DERR_NOTAVAILABLE, "device type %r: d3d9emu offers D3DDEVTYPE_HAL and "
                       "D3DDEVTYPE_REF" % (devtype,))


class IDirect3D9(Unknown):
    _interface = "IDirect3D9"

    def GetAdapterCount(self):
        self._check_alive()
        return 1

    def GetAdapterModeCount(self, Adapter, Format):
        self._check_alive()
        _check_adapter(Adapter)
        return 1 if Format == DISPLAY_FORMAT else 0

    def GetAdapterDisplayMode(self, Adapter):
        self._check_alive()
        _check_adapter(Adapter)
        return display_mode()

    def EnumAdapterModes(self, Adapter, Format, Mode):
        self._check_alive()
        _check_adapter(Adapter)
        if Format != DISPLAY_FORMAT or Mode != 0:
            raise invalid_call("adapter mode %r of format %r does not exist" % (Mode, Format))
        return self.GetAdapterDisplayMode(Adapter)

    def CheckDeviceType(self, Adapter, DevType, AdapterFormat, BackBufferFormat, bWindowed):
        self._check_alive()
        _check_adapter(Adapter, DevType)
        bb = BackBufferFormat
        if AdapterFormat != DISPLAY_FORMAT or (bb not in RENDER_TARGET_FORMATS and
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
        elif RType in (lib.D3DRTYPE_TEXTURE, lib.D3DRTYPE_CUBETEXTURE):
            from .texformats import FORMATS as TEXTURE_FORMATS
            ok = CheckFormat in TEXTURE_FORMATS
        else:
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
        return IDirect3DDevice9(self, DeviceType, hFocusWindow, BehaviorFlags, pPresentationParameters)


def Direct3DCreate9(SDKVersion=lib.D3D_SDK_VERSION):
    """-> IDirect3D9, or None when SDKVersion is not D3D_SDK_VERSION (as the real call)."""
    if (int(SDKVersion) & 0x7FFFFFFF) != lib.D3D_SDK_VERSION:
        return None
    return IDirect3D9()
