"""IDirect3DTexture9 and IDirect3DCubeTexture9: mip chains of surfaces in any texture format.

Each level (each face's level of a cube texture) is an IDirect3DSurface9 whose memory is the
level's texels in its format's layout (d3d9emu.texformats; DXT levels are rows of 4x4
blocks). ``LockRect`` hands that memory out as a zero-copy numpy view, as surfaces do, and
``UnlockRect`` publishes the change: the texture's ``serial`` grows, and the devices decode
the level again before they next sample it (DXT and the 16-bit and 8-bit formats are decoded
on upload; A8R8G8B8 is read where it lies). A draw into a render-target level counts as a
change too.

The rules follow D3D9 (docs/behaviour.md §13): Levels 0 means the whole chain down to 1x1;
D3DUSAGE_AUTOGENMIPMAP textures show one level and keep the rest of the chain themselves,
rebuilt with the box filter when level 0 has changed and the texture is next sampled (or at
GenerateMipSubLevels); D3DUSAGE_RENDERTARGET textures live in D3DPOOL_DEFAULT and have a
renderable format; D3DPOOL_DEFAULT textures lock only with D3DUSAGE_DYNAMIC; a level cannot be
locked twice; SetLOD works on D3DPOOL_MANAGED textures only. A level's surface shares its
texture's reference count (AddRef on it counts on the texture, as in D3D9).
"""
import numpy as np

from ._args import null, structure, to_dword, to_uint
from ._ffi import ffi, lib
from .hresult import D3DError, invalid_call
from .resource import Unknown
from .surface import IDirect3DSurface9, format_name
from .texformats import FORMATS, box_down, decode, encode, full_chain, level_size
from .types import D3DLOCKED_RECT, D3DSURFACE_DESC, RECT

D3D_OK = lib.D3D_OK
MAX_SIZE = lib.D3D9EMU_MAX_TARGET_SIZE
_POOLS = (lib.D3DPOOL_DEFAULT, lib.D3DPOOL_MANAGED, lib.D3DPOOL_SYSTEMMEM, lib.D3DPOOL_SCRATCH)
_USAGES = (lib.D3DUSAGE_RENDERTARGET | lib.D3DUSAGE_DYNAMIC | lib.D3DUSAGE_AUTOGENMIPMAP |
           lib.D3DUSAGE_WRITEONLY | lib.D3DUSAGE_SOFTWAREPROCESSING)
_FILTERS = (lib.D3DTEXF_NONE, lib.D3DTEXF_POINT, lib.D3DTEXF_LINEAR)


class TextureLevel(IDirect3DSurface9):
    """One level (of one face) of a texture: a surface whose count is its texture's."""

    _interface = "IDirect3DSurface9"

    def __init__(self, texture, level, face, width, height):
        Unknown.__init__(self)
        f = FORMATS[texture._format]
        self._texture, self._level, self._face = texture, level, face
        self._device = texture._device
        self.width, self.height, self.format = width, height, texture._format
        self._usage, self._pool = texture._usage, texture._pool
        self._fmt = f
        bw, bh = f.blocks(width, height)
        self.rows = bh                           # rows of memory: texel rows, or block rows for DXT
        self.bpp = f.block_bytes if not f.compressed else 0
        self.dtype = np.dtype({1: np.uint8, 2: np.uint16, 4: np.uint32}.get(f.block_bytes, np.uint8))
        self.pitch = (bw * f.block_bytes + 63) & ~63
        raw = np.zeros(bh * self.pitch + 64, np.uint8)
        start = (-raw.ctypes.data) % 64
        self._mem = raw[start:start + bh * self.pitch].reshape(bh, self.pitch)
        self._keep = ffi.from_buffer(self._mem)
        self._cptr = ffi.cast("uint8_t *", self._keep)
        self._locked = False
        self._lock_flags = 0

    # the count is the texture's (D3D9: a sublevel's AddRef / Release act on its container)
    def AddRef(self):
        return self._texture.AddRef()

    def Release(self):
        return self._texture.Release()

    @property
    def released(self):
        return self._texture.released

    def _check_alive(self):
        self._texture._check_alive()

    @property
    def _data(self):
        if self._device is not None:
            self._device._finish_draws()
        return self._mem

    def raw(self):
        """The level's bytes, (rows, row bytes) uint8 without the pitch padding."""
        return self._data[:, :self._fmt.row_bytes(self.width)]

    def pixels(self):
        if self._fmt.compressed:
            raise invalid_call("pixels() of a %s level: it holds compressed blocks" % self._fmt.name)
        return super().pixels()

    def GetContainer(self, riid=None):
        self._check_alive()
        self._texture.AddRef()
        return self._texture

    def LockRect(self, pRect=None, Flags=0):
        self._check_alive()
        pRect = structure(pRect, RECT, "pRect", allow_null=True)
        Flags = to_dword(Flags, "Flags")
        self._texture._check_lockable()
        if self._locked:
            raise invalid_call("LockRect of level %d of a texture that is already locked" % self._level)
        f = self._fmt
        if pRect is None:
            bits = self._data
        else:
            l, t, r, b = pRect.left, pRect.top, pRect.right, pRect.bottom
            if not (0 <= l < r <= self.width and 0 <= t < b <= self.height):
                raise invalid_call("LockRect rectangle (%d, %d, %d, %d) is outside the %dx%d level %d"
                                   % (l, t, r, b, self.width, self.height, self._level))
            if f.compressed:
                # DXT rectangles are whole 4x4 blocks (or end at the level's edge), Wine
                # device.c test_surface_blocks (on Windows)
                if l % 4 or t % 4 or (r % 4 and r != self.width) or (b % 4 and b != self.height):
                    raise invalid_call("LockRect of a %s level: the rectangle (%d, %d, %d, %d) must be aligned "
                                       "to 4x4 blocks" % (f.name, l, t, r, b))
                bits = self._data[t // 4:(b + 3) // 4, (l // 4) * f.block_bytes:((r + 3) // 4) * f.block_bytes]
            else:
                bits = self._data[t:b, l * f.block_bytes:r * f.block_bytes]
        self._locked = True
        self._lock_flags = Flags
        return D3DLOCKED_RECT(self.pitch, bits)

    def UnlockRect(self):
        self._check_alive()
        if not self._locked:
            raise invalid_call("UnlockRect of level %d of a texture that is not locked" % self._level)
        self._locked = False
        if not self._lock_flags & lib.D3DLOCK_READONLY:
            self._texture._changed(self._level)
        return D3D_OK

    def to_rgba(self):
        self._check_alive()
        q = np.floor(np.clip(self.to_float(), 0.0, 1.0) * 255.0 + 0.5)
        return q.astype(np.uint8)

    def to_float(self):
        """The texels as float64 (height, width, 4) RGBA in [0, 1]."""
        return decode(self.format, self._data, self.width, self.height)

    def __reduce__(self):
        raise TypeError("a texture level does not pickle on its own; copy its to_rgba()")


class IDirect3DBaseTexture9(Unknown):
    """What every texture type shares: levels, LOD, the autogen filter, priority."""

    _interface = "IDirect3DBaseTexture9"
    _rtype = lib.D3DRTYPE_TEXTURE
    faces = 1

    def _init(self, device, width, height, levels, usage, fmt, pool, what, size_names=("Width", "Height")):
        # every argument as its C type first (d3d9emu/_args.py): a failing call creates nothing
        width, height = to_uint(width, size_names[0]), to_uint(height, size_names[1])
        levels = to_uint(levels, "Levels")
        usage, fmt, pool = to_dword(usage, "Usage"), to_dword(fmt, "Format"), to_dword(pool, "Pool")
        Unknown.__init__(self)
        if fmt not in FORMATS:
            raise D3DError(lib.D3DERR_NOTAVAILABLE, "%s: format %s is not a texture format d3d9emu supports "
                           "(A8R8G8B8, X8R8G8B8, A8B8G8R8, X8B8G8R8, R5G6B5, X1R5G5B5, A1R5G5B5, A4R4G4B4, "
                           "X4R4G4B4, L8, A8, A8L8, DXT1-DXT5)" % (what, format_name(fmt)))
        if not (1 <= width <= MAX_SIZE and 1 <= height <= MAX_SIZE):
            raise invalid_call("%s of %dx%d: D3DCAPS9.MaxTextureWidth and MaxTextureHeight are %d"
                               % (what, width, height, MAX_SIZE))
        if pool not in _POOLS:
            raise invalid_call("%s: pool %r is not a D3DPOOL" % (what, pool))
        if usage & ~_USAGES:
            raise invalid_call("%s: usage 0x%X has bits a texture cannot have (RENDERTARGET, DYNAMIC, "
                               "AUTOGENMIPMAP are the texture usages)" % (what, usage))
        if usage & lib.D3DUSAGE_RENDERTARGET:
            if pool != lib.D3DPOOL_DEFAULT:
                raise invalid_call("%s: D3DUSAGE_RENDERTARGET textures must be in D3DPOOL_DEFAULT" % what)
            if not FORMATS[fmt].renderable:
                raise D3DError(lib.D3DERR_NOTAVAILABLE, "%s: a render-target texture cannot have format %s "
                               "(A8R8G8B8 and X8R8G8B8 can)" % (what, format_name(fmt)))
        if usage & lib.D3DUSAGE_DYNAMIC and pool == lib.D3DPOOL_MANAGED:
            raise invalid_call("%s: D3DUSAGE_DYNAMIC textures cannot be in D3DPOOL_MANAGED" % what)
        if usage & lib.D3DUSAGE_AUTOGENMIPMAP:
            # Wine device.c test_mipmap_gen (on Windows): SYSTEMMEM and more than one level fail
            if pool in (lib.D3DPOOL_SYSTEMMEM, lib.D3DPOOL_SCRATCH):
                raise invalid_call("%s: D3DUSAGE_AUTOGENMIPMAP textures cannot be in SYSTEMMEM or SCRATCH" % what)
            if levels > 1:
                raise invalid_call("%s: D3DUSAGE_AUTOGENMIPMAP textures take Levels 0 or 1, not %d" % (what, levels))
        chain = full_chain(width, height)
        if levels < 0 or levels > chain:
            raise invalid_call("%s: %d levels, but a %dx%d texture has at most %d" % (what, levels, width, height,
                                                                                       chain))
        self._device = device
        self._width, self._height = int(width), int(height)
        self._format, self._usage, self._pool = fmt, usage, pool
        self._autogen = bool(usage & lib.D3DUSAGE_AUTOGENMIPMAP)
        # an autogen texture keeps its whole chain but shows one level
        self._count = chain if (levels == 0 or self._autogen) else levels
        self._visible = 1 if self._autogen else self._count
        self._lod = 0
        self._filter = lib.D3DTEXF_LINEAR
        self._priority = 0
        self.serial = 0                          # grows with every change of any level
        self._stale_mips = False                 # autogen: level 0 changed since the chain was built
        self._levels = [[TextureLevel(self, i, face, *level_size(width, height, i)) for i in range(self._count)]
                        for face in range(self.faces)]

    # ---- the changes the devices must see
    def _changed(self, level):
        self.serial += 1
        if self._autogen and level == 0:
            self._stale_mips = True

    def _check_lockable(self):
        if self._pool == lib.D3DPOOL_DEFAULT and not self._usage & lib.D3DUSAGE_DYNAMIC:
            raise invalid_call("LockRect of a D3DPOOL_DEFAULT texture created without D3DUSAGE_DYNAMIC (D3D9 "
                               "locks only dynamic default-pool textures)")

    def _level_of(self, Level, face=0):
        self._check_alive()
        Level = to_uint(Level, "Level")
        if not 0 <= Level < self._visible:
            raise invalid_call("level %r of a texture with %d level%s" % (Level, self._visible,
                                                                         "" if self._visible == 1 else "s"))
        return self._levels[face][Level]

    def sampling_levels(self, face=0):
        """The level surfaces the devices sample, the whole chain (an autogen texture's hidden
        levels rebuilt first if level 0 changed)."""
        if self._stale_mips:
            self._generate()
        return self._levels[face]

    def _generate(self):
        for face in range(self.faces):
            levels = self._levels[face]
            # each level is the box filter of the level above as stored (docs/behaviour.md §13.4)
            for above, lv in zip(levels, levels[1:]):
                img = box_down(above.to_float(), lv.width, lv.height)
                lv._data[:, :lv._fmt.row_bytes(lv.width)] = encode(self._format, img)
        self._stale_mips = False
        self.serial += 1

    # ---- IDirect3DResource9 / IDirect3DBaseTexture9
    def GetDevice(self):
        self._check_alive()
        self._device.AddRef()
        return self._device

    def GetType(self):
        self._check_alive()
        return self._rtype

    def SetPriority(self, PriorityNew):
        self._check_alive()
        old, self._priority = self._priority, to_dword(PriorityNew, "PriorityNew")
        return old

    def GetPriority(self):
        self._check_alive()
        return self._priority

    def PreLoad(self):
        self._check_alive()

    def GetLevelCount(self):
        self._check_alive()
        return self._visible

    def SetLOD(self, LODNew):
        """The most detailed level sampled (clamped to the chain); returns the old LOD. Only
        D3DPOOL_MANAGED textures have one: for others it is 0 and nothing changes (D3D9)."""
        self._check_alive()
        LODNew = to_dword(LODNew, "LODNew")
        if self._pool != lib.D3DPOOL_MANAGED:
            return 0
        old = self._lod
        self._lod = min(LODNew, self._visible - 1)
        return old

    def GetLOD(self):
        self._check_alive()
        return self._lod

    def SetAutoGenFilterType(self, FilterType):
        self._check_alive()
        FilterType = to_dword(FilterType, "FilterType")
        if FilterType not in _FILTERS:
            raise invalid_call("SetAutoGenFilterType: %r is not D3DTEXF_NONE, POINT or LINEAR" % (FilterType,))
        if FilterType == lib.D3DTEXF_NONE:
            raise invalid_call("SetAutoGenFilterType(D3DTEXF_NONE) is invalid")
        self._filter = FilterType
        return D3D_OK

    def GetAutoGenFilterType(self):
        self._check_alive()
        return self._filter

    def GenerateMipSubLevels(self):
        """Rebuild an autogen texture's hidden levels from level 0 now (box filter)."""
        self._check_alive()
        if self._autogen:
            self._generate()

    @property
    def format(self):
        return self._format

    def __repr__(self):
        return "<%s %dx%d %s, %d level%s>" % (self._interface, self._width, self._height, format_name(self._format),
                                             self._visible, "" if self._visible == 1 else "s")


class IDirect3DTexture9(IDirect3DBaseTexture9):
    _interface = "IDirect3DTexture9"
    _rtype = lib.D3DRTYPE_TEXTURE

    def __init__(self, device, Width, Height, Levels, Usage, Format, Pool):
        self._init(device, Width, Height, Levels, Usage, Format, Pool, "CreateTexture")

    def GetLevelDesc(self, Level):
        s = self._level_of(Level)
        return D3DSURFACE_DESC(s.format, lib.D3DRTYPE_SURFACE, self._usage, self._pool, lib.D3DMULTISAMPLE_NONE, 0,
                               s.width, s.height)

    def GetSurfaceLevel(self, Level):
        s = self._level_of(Level)
        self.AddRef()
        return s

    def LockRect(self, Level, pRect=None, Flags=0):
        """-> D3DLOCKED_RECT of level Level: Pitch and pBits, a writable numpy uint8 view
        (rows of Pitch bytes; rows of 4x4 blocks for DXT) - zero copy."""
        return self._level_of(Level).LockRect(pRect, Flags)

    def UnlockRect(self, Level):
        return self._level_of(Level).UnlockRect()

    def AddDirtyRect(self, pDirtyRect=None):
        self._check_alive()
        structure(pDirtyRect, RECT, "pDirtyRect", allow_null=True)
        self.serial += 1
        return D3D_OK


class IDirect3DCubeTexture9(IDirect3DBaseTexture9):
    """Six square faces (D3DCUBEMAP_FACE_POSITIVE_X .. NEGATIVE_Z), each a mip chain."""
    _interface = "IDirect3DCubeTexture9"
    _rtype = lib.D3DRTYPE_CUBETEXTURE
    faces = 6

    def __init__(self, device, EdgeLength, Levels, Usage, Format, Pool):
        self._init(device, EdgeLength, EdgeLength, Levels, Usage, Format, Pool, "CreateCubeTexture",
                   ("EdgeLength", "EdgeLength"))

    def _face(self, FaceType):
        FaceType = to_uint(FaceType, "FaceType")
        if not FaceType < 6:
            raise invalid_call("cube face %r is not a D3DCUBEMAP_FACES value (0..5)" % (FaceType,))
        return FaceType

    def GetLevelDesc(self, Level):
        s = self._level_of(Level)
        return D3DSURFACE_DESC(s.format, lib.D3DRTYPE_SURFACE, self._usage, self._pool, lib.D3DMULTISAMPLE_NONE, 0,
                               s.width, s.height)

    def GetCubeMapSurface(self, FaceType, Level):
        s = self._level_of(Level, self._face(FaceType))
        self.AddRef()
        return s

    def LockRect(self, FaceType, Level, pRect=None, Flags=0):
        return self._level_of(Level, self._face(FaceType)).LockRect(pRect, Flags)

    def UnlockRect(self, FaceType, Level):
        return self._level_of(Level, self._face(FaceType)).UnlockRect()

    def AddDirtyRect(self, FaceType, pDirtyRect=None):
        self._check_alive()
        self._face(FaceType)
        structure(pDirtyRect, RECT, "pDirtyRect", allow_null=True)
        self.serial += 1
        return D3D_OK


TEXTURE_TYPES = (IDirect3DTexture9, IDirect3DCubeTexture9)


def update_texture(src, dst):
    """IDirect3DDevice9::UpdateTexture: copy a SYSTEMMEM texture's levels into a DEFAULT one
    of the same type and format (its first levels, matched from the top of each chain)."""
    src, dst = null(src), null(dst)
    for t, what in ((src, "pSourceTexture"), (dst, "pDestinationTexture")):
        if t is None:
            raise invalid_call("UpdateTexture: %s is NULL" % what)
        if not isinstance(t, TEXTURE_TYPES):
            raise invalid_call("UpdateTexture: %s must be a texture, not %s" % (what, type(t).__name__))
        t._check_alive()
    if type(src) is not type(dst):
        raise invalid_call("UpdateTexture: the two textures are of different types")
    if src._pool != lib.D3DPOOL_SYSTEMMEM or dst._pool != lib.D3DPOOL_DEFAULT:
        raise invalid_call("UpdateTexture copies a D3DPOOL_SYSTEMMEM texture into a D3DPOOL_DEFAULT one")
    if src._format != dst._format:
        raise invalid_call("UpdateTexture: formats differ (%s, %s)" % (format_name(src._format),
                                                                       format_name(dst._format)))
    # the destination's top level must be one of the source's (Wine device.c test_update_texture)
    skip = next((i for i in range(src._count) if level_size(src._width, src._height, i) == (dst._width,
                                                                                             dst._height)), None)
    if skip is None or src._count - skip < dst._visible:
        raise invalid_call("UpdateTexture: the source's levels do not cover the destination's")
    for face in range(src.faces):
        for i in range(dst._visible):
            a, b = src._levels[face][skip + i], dst._levels[face][i]
            b._data[...] = a._data
    dst._changed(0)
    return D3D_OK
