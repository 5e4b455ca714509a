"""IDirect3DVertexBuffer9 and IDirect3DIndexBuffer9.

A buffer's memory is a numpy uint8 array owned by the buffer; the C rasterizer reads it
through a pointer taken once at creation. Lock returns zero-copy views of it (the porting rules in README.md):
``vb.Lock(0, 0, 0)`` a uint8 array, ``vb.Lock(0, 0, 0, VertexCol)`` a ctypes array of the
structure, ``vb.Lock(0, 0, 0, dtype)`` a numpy structured array; index buffers lock as uint16 or
uint32 by their format.
"""
import ctypes

import numpy as np

from ._args import to_dword, to_int, to_uint
from ._ffi import ffi, lib
from .hresult import D3DError, invalid_call
from .resource import Unknown
from .types import D3DINDEXBUFFER_DESC, D3DVERTEXBUFFER_DESC

_VALID_POOLS = (lib.D3DPOOL_DEFAULT, lib.D3DPOOL_MANAGED, lib.D3DPOOL_SYSTEMMEM, lib.D3DPOOL_SCRATCH)


def _aligned_bytes(n):
    """n zeroed bytes starting on a 64-byte boundary (whole cache lines, SIMD-friendly)."""
    raw = np.zeros(n + 64, np.uint8)
    start = (-raw.ctypes.data) % 64
    return raw[start:start + n]


def allocate(length, pool, what):
    """length zeroed, aligned bytes for a resource, or the D3DError a driver out of memory
    gives: D3DERR_OUTOFVIDEOMEMORY in D3DPOOL_DEFAULT, E_OUTOFMEMORY elsewhere. A resource is at
    most D3D9EMU_MAX_RESOURCE_BYTES (docs/behaviour.md §7.3)."""
    hr = lib.D3DERR_OUTOFVIDEOMEMORY if pool == lib.D3DPOOL_DEFAULT else lib.E_OUTOFMEMORY
    if length > lib.D3D9EMU_MAX_RESOURCE_BYTES:
        raise D3DError(hr, "%s of %d bytes: a resource is at most %d bytes (D3D9EMU_MAX_RESOURCE_BYTES)"
                       % (what, length, lib.D3D9EMU_MAX_RESOURCE_BYTES))
    try:
        return _aligned_bytes(length)
    except MemoryError:
        raise D3DError(hr, "%s of %d bytes: out of memory" % (what, length)) from None


class _Buffer(Unknown):
    def __init__(self, device, length, usage, pool):
        super().__init__()
        length = to_uint(length, "Length")
        usage, pool = to_dword(usage, "Usage"), to_dword(pool, "Pool")
        if length <= 0:
            raise invalid_call("%s of %d bytes: Length must be positive" % (self._interface, length))
        if pool not in _VALID_POOLS:
            raise invalid_call("invalid D3DPOOL %r" % (pool,))
        self._device = device
        self._length = length
        self._usage = usage
        self._pool = pool
        self._data = allocate(self._length, pool, self._interface)
        self._keep = ffi.from_buffer(self._data)
        self._cptr = ffi.cast("uint8_t *", self._keep)
        self._locks = 0

    def _lock_range(self, offset, size):
        offset, size = to_uint(offset, "OffsetToLock"), to_uint(size, "SizeToLock")
        if offset == 0 and size == 0:          # 0, 0 locks the whole buffer (docs/behaviour.md §7.3)
            return 0, self._length
        if size == 0:
            size = self._length - offset
        if offset < 0 or size < 0 or offset + size > self._length:
            raise invalid_call("Lock of bytes [%d, %d) outside the %d-byte %s"
                               % (offset, offset + size, self._length, self._interface))
        return offset, size

    def _view(self, offset, size, kind):
        data = self._data[offset:offset + size]
        if kind is None:
            return data
        if isinstance(kind, np.dtype) or (isinstance(kind, type) and issubclass(kind, np.generic)):
            dt = np.dtype(kind)
            if dt.itemsize == 0 or dt.hasobject:
                raise TypeError("Lock type %r has no fixed size in memory" % (kind,))
            return data[:size - size % dt.itemsize].view(dt)
        if isinstance(kind, type) and issubclass(kind, (ctypes.Structure, ctypes._SimpleCData, ctypes.Array)):
            if ctypes.sizeof(kind) == 0:
                raise TypeError("Lock type %r has no size" % (kind,))
            n = size // ctypes.sizeof(kind)
            return (kind * n).from_buffer(self._data, offset)
        raise TypeError("Lock type must be a ctypes type or a numpy dtype, not %r" % (kind,))

    def Lock(self, OffsetToLock, SizeToLock, Flags=0, type=None):
        """Lock(offset, size, flags[, type]) -> a writable view; offset = size = 0 is the whole
        buffer. Buffers may be locked several times; every Lock needs an Unlock."""
        self._check_alive()
        offset, size = self._lock_range(OffsetToLock, SizeToLock)
        view = self._view(offset, size, type if type is not None else self._default_view())
        self._locks += 1
        return view

    def Unlock(self):
        self._check_alive()
        if self._locks == 0:
            raise invalid_call("Unlock of a %s that is not locked" % self._interface)
        self._locks -= 1
        return lib.D3D_OK

    def _default_view(self):
        return None

    def _destroy(self):
        self._device._resource_released(self)

    def GetDevice(self):
        self._check_alive()
        self._device.AddRef()
        return self._device

    def GetType(self):
        return self._rtype

    def GetPriority(self):
        return 0

    def SetPriority(self, priority):
        return 0

    def PreLoad(self):
        pass

    @property
    def size(self):
        return self._length


class IDirect3DVertexBuffer9(_Buffer):
    _interface = "IDirect3DVertexBuffer9"
    _rtype = lib.D3DRTYPE_VERTEXBUFFER

    def __init__(self, device, length, usage, fvf, pool):
        fvf = to_dword(fvf, "FVF")
        super().__init__(device, length, usage, pool)
        self._fvf = fvf

    def GetDesc(self):
        self._check_alive()
        return D3DVERTEXBUFFER_DESC(lib.D3DFMT_VERTEXDATA, lib.D3DRTYPE_VERTEXBUFFER, self._usage,
                                    self._pool, self._length, self._fvf)


class IDirect3DIndexBuffer9(_Buffer):
    _interface = "IDirect3DIndexBuffer9"
    _rtype = lib.D3DRTYPE_INDEXBUFFER

    def __init__(self, device, length, usage, fmt, pool):
        fmt = to_int(fmt, "Format")
        if fmt not in (lib.D3DFMT_INDEX16, lib.D3DFMT_INDEX32):
            raise invalid_call("index buffer format must be D3DFMT_INDEX16 or D3DFMT_INDEX32, not %r" % (fmt,))
        super().__init__(device, length, usage, pool)
        self._format = int(fmt)
        self.index_size = 2 if fmt == lib.D3DFMT_INDEX16 else 4

    def _default_view(self):
        return np.dtype(np.uint16 if self.index_size == 2 else np.uint32)

    @property
    def index_count(self):
        return self._length // self.index_size

    def GetDesc(self):
        self._check_alive()
        return D3DINDEXBUFFER_DESC(self._format, lib.D3DRTYPE_INDEXBUFFER, self._usage, self._pool,
                                   self._length)
