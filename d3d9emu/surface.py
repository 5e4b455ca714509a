"""IDirect3DSurface9: render targets, depth-stencil surfaces and offscreen plain surfaces.

Pixels live in a numpy uint8 array of Height rows of Pitch bytes, in the D3DFORMAT's memory
layout (A8R8G8B8: bytes B, G, R, A). LockRect hands that memory out without copying;
``to_rgba()`` converts to an (H, W, 4) RGBA copy; a surface shows itself in Jupyter as PNG.
"""
import io

import numpy as np

from ._ffi import ffi, lib
from .hresult import D3DError, invalid_call
from .fidelity import lenient
from .resource import Unknown
from .types import D3DLOCKED_RECT, D3DSURFACE_DESC

# Bytes per pixel and numpy element type of the formats surfaces can have.
FORMATS = {
    lib.D3DFMT_A8R8G8B8: (4, np.uint32),
    lib.D3DFMT_X8R8G8B8: (4, np.uint32),
    lib.D3DFMT_A8B8G8R8: (4, np.uint32),
    lib.D3DFMT_X8B8G8R8: (4, np.uint32),
    lib.D3DFMT_R5G6B5: (2, np.uint16),
    lib.D3DFMT_X1R5G5B5: (2, np.uint16),
    lib.D3DFMT_A1R5G5B5: (2, np.uint16),
    lib.D3DFMT_D16: (2, np.uint16),
    lib.D3DFMT_D16_LOCKABLE: (2, np.uint16),
    lib.D3DFMT_D24S8: (4, np.uint32),
    lib.D3DFMT_D24X8: (4, np.uint32),
    lib.D3DFMT_D32: (4, np.uint32),
    lib.D3DFMT_D32F_LOCKABLE: (4, np.float32),
}
RENDER_TARGET_FORMATS = (lib.D3DFMT_A8R8G8B8, lib.D3DFMT_X8R8G8B8)
DEPTH_FORMATS = (lib.D3DFMT_D16, lib.D3DFMT_D16_LOCKABLE, lib.D3DFMT_D24S8, lib.D3DFMT_D24X8,
                 lib.D3DFMT_D32, lib.D3DFMT_D32F_LOCKABLE)


def format_name(fmt):
    for name in dir(lib):
        if name.startswith("D3DFMT_") and getattr(lib, name) == fmt:
            return name
    return str(fmt)


class IDirect3DSurface9(Unknown):
    _interface = "IDirect3DSurface9"

    def __init__(self, device, width, height, fmt, usage, pool):
        super().__init__()
        if fmt not in FORMATS:
            raise D3DError(lib.D3DERR_NOTAVAILABLE, "surface format %s is not supported" % format_name(fmt))
        if not (1 <= width <= lib.D3D9EMU_MAX_TARGET_SIZE and 1 <= height <= lib.D3D9EMU_MAX_TARGET_SIZE):
            raise invalid_call("surface of %dx%d: sizes must be 1..%d"
                               % (width, height, lib.D3D9EMU_MAX_TARGET_SIZE))
        self._device = device
        self.width, self.height, self.format = int(width), int(height), int(fmt)
        self._usage, self._pool = int(usage), int(pool)
        self.bpp, dtype = FORMATS[fmt]
        # rows start on 64-byte lines, so full 16-pixel blocks are whole cache lines
        self.pitch = (self.width * self.bpp + 63) & ~63
        self.dtype = np.dtype(dtype)
        raw = np.zeros(self.height * self.pitch + 64, np.uint8)
        start = (-raw.ctypes.data) % 64
        self._mem = raw[start:start + self.height * self.pitch].reshape(self.height, self.pitch)
        self._keep = ffi.from_buffer(self._mem)
        self._cptr = ffi.cast("uint8_t *", self._keep)
        self._locked = False

    @property
    def _data(self):
        """The pixel memory, once the device's worker thread has finished drawing into it (a
        large draw returns before the worker has drawn its rows): every read and write of
        the pixels from Python goes through here."""
        if self._device is not None:
            self._device._finish_draws()
        return self._mem

    @property
    def is_depth(self):
        return self.format in DEPTH_FORMATS

    def pixels(self):
        """The pixels as an (H, W) array of the format's element type: a view, not a copy."""
        return self._data[:, :self.width * self.bpp].view(self.dtype)

    def GetDesc(self):
        self._check_alive()
        return D3DSURFACE_DESC(self.format, lib.D3DRTYPE_SURFACE, self._usage, self._pool,
                               lib.D3DMULTISAMPLE_NONE, 0, self.width, self.height)

    def LockRect(self, pRect=None, Flags=0):
        """-> D3DLOCKED_RECT with Pitch and pBits, a writable uint8 (rows, bytes) view starting
        at the rectangle's top-left pixel. A surface cannot be locked twice (Wine)."""
        self._check_alive()
        from ._args import null, structure
        from .types import RECT
        pRect = structure(pRect, RECT, "pRect", allow_null=True) if null(pRect) is not None else None
        if self._locked:
            raise invalid_call("LockRect of a surface that is already locked")
        dev = self._device
        if getattr(dev, "_strict", False) and any(s is self for s in dev._back_buffers) \
                and not dev._pp.Flags & lib.D3DPRESENTFLAG_LOCKABLE_BACKBUFFER:
            # Windows refuses; d3d9emu's default mode allows it for headless capture (§14)
            lenient(dev, None, "LockRect of a back buffer created without D3DPRESENTFLAG_LOCKABLE_BACKBUFFER")
        if pRect is None:
            bits = self._data
        else:
            l, t, r, b = pRect.left, pRect.top, pRect.right, pRect.bottom
            if not (0 <= l < r <= self.width and 0 <= t < b <= self.height):
                raise invalid_call("LockRect rectangle (%d, %d, %d, %d) is outside the %dx%d surface"
                                   % (l, t, r, b, self.width, self.height))
            bits = self._data[t:b, l * self.bpp:r * self.bpp]
        self._locked = True
        return D3DLOCKED_RECT(self.pitch, bits)

    def UnlockRect(self):
        self._check_alive()
        if not self._locked:
            raise invalid_call("UnlockRect of a surface that is not locked")
        self._locked = False
        return lib.D3D_OK

    def GetDevice(self):
        self._check_alive()
        self._check_device()
        self._device.AddRef()
        return self._device

    def GetContainer(self, riid=None):
        self._check_alive()
        self._check_device()
        self._device.AddRef()
        return self._device

    def _check_device(self):
        if self._device is None:
            raise invalid_call("this surface was unpickled from another process: it belongs to no device")

    def __reduce__(self):
        """Surfaces pickle (to return frames from worker processes, d3d9emu.parallel): the
        copy has the same size, format and pixels and belongs to no device."""
        self._check_alive()
        rows = np.ascontiguousarray(self._data[:, :self.width * self.bpp]).tobytes()
        return _unpickle_surface, (self.width, self.height, self.format, self._usage, self._pool, rows)

    def to_rgba(self):
        """An (H, W, 4) uint8 RGBA copy of a colour surface (X8 formats read alpha as 255)."""
        self._check_alive()
        f = self.format
        if f in (lib.D3DFMT_A8R8G8B8, lib.D3DFMT_X8R8G8B8, lib.D3DFMT_A8B8G8R8, lib.D3DFMT_X8B8G8R8):
            # in C, shared with the device's worker thread when it has one (a numpy byte
            # shuffle took 3.5 ms at 800x600, a whole point_light frame)
            out = np.empty((self.height, self.width, 4), np.uint8)
            ctx = getattr(self._device, "_ctx", ffi.NULL)
            lock = getattr(self._device, "_lock", None)
            if lock is None:
                lib.d3d9emu_read_rgba(ctx, self._cptr, self.pitch, self.width, self.height, f, ffi.from_buffer(out))
            else:
                with lock:         # the device's worker and scratch are one thread's at a time
                    lib.d3d9emu_read_rgba(ctx, self._cptr, self.pitch, self.width, self.height, f,
                                          ffi.from_buffer(out))
            return out
        px = self.pixels()
        if f == lib.D3DFMT_R5G6B5:
            p = px.astype(np.uint32)
            out = np.empty((self.height, self.width, 4), np.uint8)
            out[..., 0] = ((p >> 11) & 31) * 255 // 31
            out[..., 1] = ((p >> 5) & 63) * 255 // 63
            out[..., 2] = (p & 31) * 255 // 31
            out[..., 3] = 255
            return out
        if f in (lib.D3DFMT_X1R5G5B5, lib.D3DFMT_A1R5G5B5):
            p = px.astype(np.uint32)
            out = np.empty((self.height, self.width, 4), np.uint8)
            out[..., 0] = ((p >> 10) & 31) * 255 // 31
            out[..., 1] = ((p >> 5) & 31) * 255 // 31
            out[..., 2] = (p & 31) * 255 // 31
            out[..., 3] = np.where((p >> 15) & 1, 255, 0) if f == lib.D3DFMT_A1R5G5B5 else 255
            return out
        raise invalid_call("to_rgba of a %s surface: only colour surfaces convert to RGBA"
                           % format_name(f))

    def to_depth(self):
        """Depth values in [0, 1] as float64 (H, W) of a depth-stencil surface."""
        self._check_alive()
        px = self.pixels()
        f = self.format
        if f in (lib.D3DFMT_D16, lib.D3DFMT_D16_LOCKABLE):
            return px / 65535.0
        if f in (lib.D3DFMT_D24S8, lib.D3DFMT_D24X8):
            return (px >> 8) / 16777215.0
        if f == lib.D3DFMT_D32:
            return px / 4294967295.0
        if f == lib.D3DFMT_D32F_LOCKABLE:
            return px.astype(np.float64)
        raise invalid_call("to_depth of a %s surface: not a depth format" % format_name(f))

    def _repr_png_(self):
        """Jupyter's rich display: the surface as a display shows it - opaque, whatever its
        alpha (a frame cleared to 0x00000000 is black, not transparent). ``to_rgba()`` and
        D3DXSaveSurfaceToFile keep the alpha channel, as D3DX does."""
        from PIL import Image
        buf = io.BytesIO()
        Image.fromarray(np.ascontiguousarray(self.to_rgba()[:, :, :3]), "RGB").save(buf, "PNG")
        return buf.getvalue()


def _unpickle_surface(width, height, fmt, usage, pool, rows):
    surf = IDirect3DSurface9(None, width, height, fmt, usage, pool)
    surf._mem[:, :width * surf.bpp] = np.frombuffer(rows, np.uint8).reshape(height, width * surf.bpp)
    return surf
