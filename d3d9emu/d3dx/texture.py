"""The D3DX texture functions: creating textures from image files, saving them, building and
filling mip chains.

Images are read by Pillow (BMP, PNG, JPEG, TGA, PPM and whatever else it reads) and DDS files
by d3d9emu.d3dx.dds, which keeps their format, mip levels and cube faces. The rules are D3DX's
as Wine implements them (dlls/d3dx9_36/texture.c and surface.c, whose tests run against
native D3DX; docs/behaviour.md §13.5):

* D3DX_DEFAULT sizes take the image's rounded up to a power of two, D3DX_DEFAULT_NONPOW2 and
  D3DX_FROM_FILE (and 0) the image's own; D3DX_DEFAULT levels are the whole chain, D3DX_FROM_FILE
  the file's; D3DFMT_UNKNOWN (or D3DX_DEFAULT, D3DFMT_FROM_FILE) the file's format, replaced by
  one the device supports (24-bit RGB becomes X8R8G8B8); DXT sizes are rounded up to whole
  4x4 blocks (D3DXCheckTextureRequirements);
* with a colour key (a non-zero ColorKey), every texel whose A8R8G8B8 value equals it becomes
  transparent black, and an alpha-less format gets its alpha twin (X8R8G8B8 -> A8R8G8B8, L8 ->
  A8L8, ...) unless the caller named the format;
* the image is scaled to the texture's size with ``Filter`` (default TRIANGLE), the file's mip
  levels are loaded and the rest built with ``MipFilter`` (default BOX) by D3DXFilterTexture;
* a file that is not an image, or one Pillow cannot decode, is D3DXERR_INVALIDDATA.

D3DX_FILTER_DITHER is accepted and does nothing: d3d9emu never dithers (frames stay
deterministic, docs/behaviour.md §2.7).
"""
import io
import os

import numpy as np

from .._args import null, structure, to_color, to_dword, to_uint
from .._ffi import lib
from ..hresult import D3DError, invalid_call
from ..texformats import FORMATS, box_down, decode, encode, full_chain
from ..texture import TEXTURE_TYPES, IDirect3DCubeTexture9, IDirect3DTexture9
from ..types import D3DXIMAGE_INFO
from . import dds
from .math import D3DXVECTOR2, D3DXVECTOR4

D3D_OK = lib.D3D_OK
DEFAULT = lib.D3DX_DEFAULT
_DEFAULT_SIZES = (0, lib.D3DX_DEFAULT, lib.D3DX_DEFAULT_NONPOW2, lib.D3DX_FROM_FILE)
_FILTER_KINDS = (lib.D3DX_FILTER_NONE, lib.D3DX_FILTER_POINT, lib.D3DX_FILTER_LINEAR, lib.D3DX_FILTER_TRIANGLE,
                 lib.D3DX_FILTER_BOX)
_FILTER_FLAGS = (lib.D3DX_FILTER_MIRROR | lib.D3DX_FILTER_DITHER | lib.D3DX_FILTER_DITHER_DIFFUSION |
                 lib.D3DX_FILTER_SRGB)
# the formats whose alpha-carrying twin a colour key needs (Wine get_alpha_replacement_format)
_ALPHA_TWIN = {lib.D3DFMT_X8R8G8B8: lib.D3DFMT_A8R8G8B8, lib.D3DFMT_X1R5G5B5: lib.D3DFMT_A1R5G5B5,
               lib.D3DFMT_X4R4G4B4: lib.D3DFMT_A4R4G4B4, lib.D3DFMT_X8B8G8R8: lib.D3DFMT_A8B8G8R8,
               lib.D3DFMT_L8: lib.D3DFMT_A8L8}
_IFF = {"BMP": lib.D3DXIFF_BMP, "JPEG": lib.D3DXIFF_JPG, "TGA": lib.D3DXIFF_TGA, "PNG": lib.D3DXIFF_PNG,
        "PPM": lib.D3DXIFF_PPM}


def _invalid_data(msg):
    return D3DError(lib.D3DXERR_INVALIDDATA, msg)


# ---------------------------------------------------------------- reading images
class _Image:
    """A decoded image file: D3DXIMAGE_INFO fields and, per face and level, either float RGBA
    (h, w, 4) (Pillow images) or raw bytes in ``format`` (DDS)."""

    def __init__(self, width, height, fmt, levels, rtype, iff, faces, raw):
        self.width, self.height, self.format, self.levels = width, height, fmt, levels
        self.rtype, self.iff, self.faces, self.raw = rtype, iff, faces, raw

    def info(self):
        return D3DXIMAGE_INFO(self.width, self.height, 1, self.levels, self.format, self.rtype, self.iff)

    def rgba(self, face, level):
        """Float RGBA of one level."""
        data = self.faces[face][level]
        if not self.raw:
            return data
        w, h = max(1, self.width >> level), max(1, self.height >> level)
        f = FORMATS[self.format]
        bw, bh = f.blocks(w, h)
        return decode(self.format, np.frombuffer(data, np.uint8).reshape(bh, bw * f.block_bytes), w, h)


def _read_bytes(pSrcData, SrcDataSize=None, what="pSrcData"):
    if SrcDataSize is not None:
        SrcDataSize = to_uint(SrcDataSize, "SrcDataSize")
    if null(pSrcData) is None:
        raise invalid_call("%s is NULL" % what)
    try:
        data = bytes(memoryview(pSrcData).cast("B"))
    except TypeError:
        raise TypeError("%s must be a buffer (bytes, bytearray, a numpy array), not %s"
                        % (what, type(pSrcData).__name__)) from None
    if SrcDataSize is not None:
        n = SrcDataSize
        if n <= 0 or n > len(data):
            raise invalid_call("SrcDataSize %d: the data holds %d bytes" % (n, len(data)))
        data = data[:n]
    if not data:
        raise invalid_call("%s is empty" % what)
    return data


def _path(pFile, name):
    """A file-name argument as a str or bytes path: 0/None are NULL (INVALIDCALL), other
    non-paths a TypeError naming the parameter."""
    if null(pFile) is None:
        raise invalid_call("%s is NULL" % name)
    try:
        return os.fspath(pFile)
    except TypeError:
        raise TypeError("%s must be a path (str), not %s" % (name, type(pFile).__name__)) from None


def _read_file(pSrcFile):
    path = _path(pSrcFile, "pSrcFile")
    try:
        with open(path, "rb") as f:
            return f.read()
    except ValueError as e:
        # a NUL in the name: no such file, as the effect and shader file loaders say
        raise _invalid_data("cannot read %r (%s)" % (path, e)) from None
    except OSError as e:
        # D3DX: a file it cannot open is D3DXERR_INVALIDDATA (Wine map_view_of_file)
        raise _invalid_data("cannot read %r: %s" % (path, e.strerror or e)) from None


def _parse(data, where):
    if data[:4] == dds.MAGIC:
        try:
            d = dds.read(data)
        except dds.DDSError as e:
            raise _invalid_data("%s: %s" % (where, e)) from None
        return _Image(d.width, d.height, d.format, d.levels,
                      lib.D3DRTYPE_CUBETEXTURE if d.cube else lib.D3DRTYPE_TEXTURE, lib.D3DXIFF_DDS, d.data, True)
    from PIL import Image, UnidentifiedImageError
    try:
        img = Image.open(io.BytesIO(data))
        img.load()
    except (UnidentifiedImageError, OSError, ValueError, SyntaxError) as e:
        raise _invalid_data("%s is not an image file D3DX (Pillow) can read: %s" % (where, e)) from None
    iff = _IFF.get(img.format, lib.D3DXIFF_BMP)
    mode = img.mode
    if mode == "P":
        img = img.convert("RGBA" if "transparency" in img.info else "RGB")
    elif mode in ("1", "I;16", "I;16B", "I;16L", "I", "F"):
        img = img.convert("L")
    elif mode == "PA":
        img = img.convert("RGBA")
    elif mode not in ("RGB", "RGBA", "L", "LA"):
        img = img.convert("RGBA")
    mode = img.mode
    arr = np.asarray(img, np.float64) / 255.0
    h, w = arr.shape[:2]
    rgba = np.ones((h, w, 4), np.float64)
    if mode == "L":
        rgba[..., :3] = arr[..., None]
        fmt = lib.D3DFMT_L8
    elif mode == "LA":
        rgba[..., :3] = arr[..., 0:1]
        rgba[..., 3] = arr[..., 1]
        fmt = lib.D3DFMT_A8L8
    elif mode == "RGB":
        rgba[..., :3] = arr
        # 24-bit images report R8G8B8 (Wine test_D3DXGetImageInfo), textures get X8R8G8B8
        fmt = lib.D3DFMT_X8R8G8B8 if iff == lib.D3DXIFF_JPG else lib.D3DFMT_R8G8B8
    else:
        rgba[...] = arr
        fmt = lib.D3DFMT_A8R8G8B8
    return _Image(w, h, fmt, 1, lib.D3DRTYPE_TEXTURE, iff, [[rgba]], False)


def D3DXGetImageInfoFromFile(pSrcFile):
    """-> D3DXIMAGE_INFO of an image file."""
    return _parse(_read_file(pSrcFile), repr(os.fspath(pSrcFile))).info()


def D3DXGetImageInfoFromFileInMemory(pSrcData, SrcDataSize):
    return _parse(_read_bytes(pSrcData, SrcDataSize), "the data").info()


# ---------------------------------------------------------------- requirements
def _pow2(n):
    p = 1
    while p < n:
        p <<= 1
    return p


def _supported(fmt):
    """The texture format D3DX creates for a requested one (Wine check_texture_requirements'
    fallback, reduced to d3d9emu's formats: 24-bit RGB and unknown formats become X8R8G8B8 /
    A8R8G8B8)."""
    if fmt in (lib.D3DFMT_UNKNOWN, DEFAULT, lib.D3DFMT_FROM_FILE):
        return lib.D3DFMT_A8R8G8B8
    if fmt in FORMATS:
        return fmt
    if fmt == lib.D3DFMT_R8G8B8:
        return lib.D3DFMT_X8R8G8B8
    raise D3DError(lib.D3DERR_NOTAVAILABLE, "D3DX: no texture format d3d9emu supports can stand in for format %r"
                   % (fmt,))


def _device(device, what):
    from ..device import IDirect3DDevice9
    if null(device) is None:
        raise invalid_call("%s: pDevice is NULL" % what)
    if not isinstance(device, IDirect3DDevice9):
        raise TypeError("%s: pDevice must be an IDirect3DDevice9, not %s" % (what, type(device).__name__))
    device._check_alive()
    return device


def _requirements(device, width, height, levels, usage, fmt, pool, what, names=("Width", "Height", "MipLevels")):
    # every argument as its C type first (UINTs such as D3DX_DEFAULT wrap as (UINT)-1 does)
    device = _device(device, what)
    width, height = to_dword(width, names[0]), to_dword(height, names[1])
    levels = to_dword(levels, names[2])
    usage, fmt, pool = to_dword(usage, "Usage"), to_dword(fmt, "Format"), to_dword(pool, "Pool")
    if usage == DEFAULT:
        usage = 0
    if usage & (lib.D3DUSAGE_WRITEONLY | lib.D3DUSAGE_DONOTCLIP | lib.D3DUSAGE_POINTS | lib.D3DUSAGE_RTPATCHES |
                lib.D3DUSAGE_NPATCHES):
        raise invalid_call("%s: usage 0x%X is not a texture usage" % (what, usage))
    if pool not in (lib.D3DPOOL_DEFAULT, lib.D3DPOOL_MANAGED, lib.D3DPOOL_SYSTEMMEM, lib.D3DPOOL_SCRATCH):
        raise invalid_call("%s: pool %r is not a D3DPOOL" % (what, pool))
    fmt = _supported(fmt)
    w = width if width else 1
    h = height if height else 1
    if w == DEFAULT and h == DEFAULT:
        w = h = 256
    elif w == DEFAULT:
        w = h
    elif h == DEFAULT:
        h = w
    f = FORMATS[fmt]
    w = (w + f.block - 1) // f.block * f.block
    h = (h + f.block - 1) // f.block * f.block
    cap = lib.D3D9EMU_MAX_TARGET_SIZE
    w, h = min(w, cap), min(h, cap)
    if usage & lib.D3DUSAGE_AUTOGENMIPMAP:
        levels = 0 if levels > 1 else levels
    else:
        chain = full_chain(w, h)
        if levels == 0 or levels > chain:
            levels = chain
    return w, h, levels, usage, fmt


def D3DXCheckTextureRequirements(pDevice, pWidth, pHeight, pNumMipLevels, Usage, pFormat, Pool):
    """-> (width, height, levels, format) D3DXCreateTexture would use for the requested
    values (D3DX's in/out parameters, returned; None or 0 for one of them is a NULL pointer,
    asked as 0 / D3DFMT_UNKNOWN)."""
    vals = [0 if null(v) is None else v for v in (pWidth, pHeight, pNumMipLevels, pFormat)]
    w, h, levels, _, fmt = _requirements(pDevice, vals[0], vals[1], vals[2], Usage, vals[3], Pool,
                                         "D3DXCheckTextureRequirements", ("pWidth", "pHeight", "pNumMipLevels"))
    return w, h, levels, fmt


def D3DXCreateTexture(pDevice, Width, Height, MipLevels, Usage, Format, Pool):
    """-> IDirect3DTexture9 after D3DXCheckTextureRequirements' adjustments."""
    w, h, levels, usage, fmt = _requirements(pDevice, Width, Height, MipLevels, Usage, Format, Pool,
                                             "D3DXCreateTexture")
    return pDevice.CreateTexture(w, h, levels, usage, fmt, to_dword(Pool, "Pool"), None)


def D3DXCreateCubeTexture(pDevice, Size, MipLevels, Usage, Format, Pool):
    Size = to_dword(Size, "Size")
    s, _, levels, usage, fmt = _requirements(pDevice, Size or 256, Size or 256, MipLevels, Usage, Format, Pool,
                                             "D3DXCreateCubeTexture", ("Size", "Size", "MipLevels"))
    return pDevice.CreateCubeTexture(s, levels, usage, fmt, to_dword(Pool, "Pool"), None)


# ---------------------------------------------------------------- filters
def _filter_kind(Filter, what, default, name="Filter"):
    Filter = to_dword(Filter, name)
    if Filter == DEFAULT:
        return default
    kind = Filter & 0x7
    if kind not in _FILTER_KINDS or Filter & ~(0x7 | _FILTER_FLAGS | (lib.D3DX_SKIP_DDS_MIP_LEVELS_MASK <<
                                                                        lib.D3DX_SKIP_DDS_MIP_LEVELS_SHIFT)):
        raise invalid_call("%s: filter 0x%X is not a D3DX_FILTER value" % (what, Filter))
    return kind


def _resize(rgba, width, height, kind):
    """Scale float RGBA to width x height with a D3DX_FILTER kind."""
    h, w = rgba.shape[:2]
    if (w, h) == (width, height):
        return rgba
    if kind == lib.D3DX_FILTER_NONE:
        # no scaling: the image at the top left, transparent black beyond it (D3DX docs)
        out = np.zeros((height, width, 4), np.float64)
        out[:min(h, height), :min(w, width)] = rgba[:height, :width]
        return out
    if kind == lib.D3DX_FILTER_POINT:
        ys = np.minimum(((np.arange(height) + 0.5) * h / height).astype(np.int64), h - 1)
        xs = np.minimum(((np.arange(width) + 0.5) * w / width).astype(np.int64), w - 1)
        return rgba[ys][:, xs]
    if kind == lib.D3DX_FILTER_BOX and w == 2 * width and h == 2 * height:
        return box_down(rgba, width, height)
    from PIL import Image
    resample = Image.BOX if kind == lib.D3DX_FILTER_BOX else Image.BILINEAR
    out = np.empty((height, width, 4), np.float64)
    for c in range(4):
        ch = Image.fromarray(np.ascontiguousarray(rgba[..., c], np.float32), "F")
        out[..., c] = np.asarray(ch.resize((width, height), resample), np.float64)
    return np.clip(out, 0.0, 1.0)


def _down(rgba, width, height, kind):
    """The next mip level with a D3DX_FILTER kind (2:1 in each direction, clamped at edges)."""
    h, w = rgba.shape[:2]
    if kind in (lib.D3DX_FILTER_BOX, lib.D3DX_FILTER_LINEAR):
        # for 2:1 a bilinear sample at the small texel's centre is the 2x2 box average
        return box_down(rgba, width, height)
    if kind in (lib.D3DX_FILTER_POINT, lib.D3DX_FILTER_NONE):
        return rgba[np.minimum(2 * np.arange(height), h - 1)][:, np.minimum(2 * np.arange(width), w - 1)]
    # TRIANGLE: the tent [1, 3, 3, 1] / 8 around each 2x2 pair, edges repeated
    def tent(a, n, size, axis):
        idx = np.clip(2 * np.arange(n)[:, None] + np.arange(-1, 3)[None, :], 0, size - 1)
        wts = np.array([1.0, 3.0, 3.0, 1.0]) / 8.0
        taken = np.take(a, idx.ravel(), axis=axis)
        shape = list(a.shape)
        shape[axis:axis + 1] = [n, 4]
        taken = taken.reshape(shape)
        return np.tensordot(taken, wts, axes=([axis + 1], [0]))
    return tent(tent(rgba, height, h, 0), width, w, 1)


def _apply_key(rgba, ColorKey):
    if not ColorKey:          # a D3DCOLOR already (_create_from)
        return rgba
    q = np.floor(np.clip(rgba, 0.0, 1.0) * 255.0 + 0.5).astype(np.uint32)
    argb = (q[..., 3] << 24) | (q[..., 0] << 16) | (q[..., 1] << 8) | q[..., 2]
    hit = argb == ColorKey
    out = rgba.copy()
    out[hit] = 0.0
    return out


def _store(level, rgba):
    """Write float RGBA into a texture level (locking it as D3DX does)."""
    level._data[:, :level._fmt.row_bytes(level.width)] = encode(level.format, rgba)
    level._texture._changed(level._level)


def _fill_levels(tex, image, Filter, MipFilter, ColorKey, what):
    """Load an image's levels into a texture, then filter the rest of the chain."""
    kind = _filter_kind(Filter, what, lib.D3DX_FILTER_TRIANGLE)
    MipFilter = to_dword(MipFilter, "MipFilter")
    mip_kind = _filter_kind(MipFilter & ~(lib.D3DX_SKIP_DDS_MIP_LEVELS_MASK << lib.D3DX_SKIP_DDS_MIP_LEVELS_SHIFT)
                            if MipFilter != DEFAULT else DEFAULT, what, lib.D3DX_FILTER_BOX, "MipFilter")
    loaded = max(1, min(image.levels, tex._visible))
    for face in range(tex.faces):
        for lv in range(loaded):
            dst = tex._levels[face][lv]
            same = (image.raw and image.format == tex._format and not ColorKey and
                    (max(1, image.width >> lv), max(1, image.height >> lv)) == (dst.width, dst.height))
            if same:
                src = np.frombuffer(image.faces[face][lv], np.uint8)
                rb = dst._fmt.row_bytes(dst.width)
                dst._data[:, :rb] = src.reshape(dst.rows, rb)
                tex._changed(lv)
            else:
                rgba = _resize(_apply_key(image.rgba(face, lv), ColorKey), dst.width, dst.height, kind)
                _store(dst, rgba)
    _filter_chain(tex, loaded - 1, mip_kind)


def _filter_chain(tex, src_level, kind):
    for face in range(tex.faces):
        levels = tex._levels[face][:tex._visible]
        for above, lv in zip(levels[src_level:], levels[src_level + 1:]):
            _store(lv, _down(above.to_float(), lv.width, lv.height, kind))


def _creation_args(device, Width, Height, MipLevels, Usage, Format, Pool, Filter, MipFilter, ColorKey, pSrcInfo,
                   cube, what):
    """Every argument of a D3DXCreate*TextureFromFile*Ex call as its C type, checked before the
    file is read (d3d9emu/_args.py)."""
    device = _device(device, what)
    names = ("Size", "Size") if cube else ("Width", "Height")
    Width, Height = to_dword(Width, names[0]), to_dword(Height, names[1])
    MipLevels, Usage = to_dword(MipLevels, "MipLevels"), to_dword(Usage, "Usage")
    Format, Pool = to_dword(Format, "Format"), to_dword(Pool, "Pool")
    Filter, MipFilter = to_dword(Filter, "Filter"), to_dword(MipFilter, "MipFilter")
    ColorKey = to_color(ColorKey, "ColorKey")
    pSrcInfo = structure(pSrcInfo, D3DXIMAGE_INFO, "pSrcInfo", allow_null=True)
    # check the filters before anything is created
    _filter_kind(Filter, what, 0)
    _filter_kind(MipFilter & ~(lib.D3DX_SKIP_DDS_MIP_LEVELS_MASK << lib.D3DX_SKIP_DDS_MIP_LEVELS_SHIFT)
                 if MipFilter != DEFAULT else DEFAULT, what, 0, "MipFilter")
    return device, Width, Height, MipLevels, Usage, Format, Pool, Filter, MipFilter, ColorKey, pSrcInfo


def _create_from(device, image, Width, Height, MipLevels, Usage, Format, Pool, Filter, MipFilter, ColorKey,
                 pSrcInfo, cube, what):
    (device, Width, Height, MipLevels, Usage, Format, Pool, Filter, MipFilter, ColorKey,
     pSrcInfo) = _creation_args(device, Width, Height, MipLevels, Usage, Format, Pool, Filter, MipFilter, ColorKey,
                                pSrcInfo, cube, what)
    if cube and image.rtype != lib.D3DRTYPE_CUBETEXTURE:
        raise D3DError(lib.E_FAIL, "%s: the file holds no cube map (only DDS cube maps can be loaded)" % what)
    if not cube and image.rtype == lib.D3DRTYPE_CUBETEXTURE:
        image.faces = image.faces[:1]        # a 2D texture from a cube map DDS takes its first face
    skip = 0 if MipFilter == DEFAULT else (MipFilter >> lib.D3DX_SKIP_DDS_MIP_LEVELS_SHIFT) & \
        lib.D3DX_SKIP_DDS_MIP_LEVELS_MASK
    if skip and image.raw:
        # D3DX_SKIP_DDS_MIP_LEVELS: load from the file's level `skip` on
        skip = min(skip, image.levels - 1)
        image.faces = [chain[skip:] for chain in image.faces]
        image.width, image.height = max(1, image.width >> skip), max(1, image.height >> skip)
        image.levels -= skip
    if cube:
        size = Width
        side = max(image.width, image.height)
        if size in (0, lib.D3DX_DEFAULT_NONPOW2, lib.D3DX_FROM_FILE):
            size = side
        elif size == DEFAULT:
            size = _pow2(side)
        w = h = size
    else:
        w = _pow2(image.width) if Width == DEFAULT else (image.width if Width in _DEFAULT_SIZES else Width)
        h = _pow2(image.height) if Height == DEFAULT else (image.height if Height in _DEFAULT_SIZES else Height)
    named = Format not in (lib.D3DFMT_UNKNOWN, DEFAULT)
    fmt = image.format if Format in (lib.D3DFMT_FROM_FILE, lib.D3DFMT_UNKNOWN, DEFAULT) else Format
    levels = image.levels if MipLevels == lib.D3DX_FROM_FILE else (0 if MipLevels == DEFAULT else MipLevels)
    w, h, levels, usage, fmt = _requirements(device, w, h, levels, Usage, fmt, Pool, what)
    if ColorKey and not named:
        fmt = _ALPHA_TWIN.get(fmt, fmt)
    if cube:
        tex = IDirect3DCubeTexture9(device, w, levels, usage, fmt, Pool)
    else:
        tex = IDirect3DTexture9(device, w, h, levels, usage, fmt, Pool)
    _fill_levels(tex, image, Filter, MipFilter, ColorKey, what)
    if pSrcInfo is not None:
        info = image.info()
        for name, _ in D3DXIMAGE_INFO._fields_:
            setattr(pSrcInfo, name, getattr(info, name))
    return tex


# ---------------------------------------------------------------- the creation calls
def D3DXCreateTextureFromFile(pDevice, pSrcFile):
    """-> IDirect3DTexture9 from an image file (BMP, PNG, JPEG, TGA, DDS, ...): the image's
    size rounded up to powers of two, the whole mip chain, D3DPOOL_MANAGED."""
    return D3DXCreateTextureFromFileEx(pDevice, pSrcFile, DEFAULT, DEFAULT, DEFAULT, 0, lib.D3DFMT_UNKNOWN,
                                       lib.D3DPOOL_MANAGED, DEFAULT, DEFAULT, 0, None, None)


def D3DXCreateTextureFromFileEx(pDevice, pSrcFile, Width, Height, MipLevels, Usage, Format, Pool, Filter,
                                MipFilter, ColorKey, pSrcInfo=None, pPalette=None):
    """-> IDirect3DTexture9. pSrcInfo, a D3DXIMAGE_INFO (None or 0: NULL), is filled with the
    file's description (D3DX's out-parameter); pPalette is ignored (no palettised formats)."""
    _creation_args(pDevice, Width, Height, MipLevels, Usage, Format, Pool, Filter, MipFilter, ColorKey, pSrcInfo,
                   False, "D3DXCreateTextureFromFileEx")
    data = _read_file(pSrcFile)
    return _create_from(pDevice, _parse(data, repr(os.fspath(pSrcFile))), Width, Height, MipLevels, Usage, Format,
                        Pool, Filter, MipFilter, ColorKey, pSrcInfo, False, "D3DXCreateTextureFromFileEx")


def D3DXCreateTextureFromFileInMemory(pDevice, pSrcData, SrcDataSize):
    return D3DXCreateTextureFromFileInMemoryEx(pDevice, pSrcData, SrcDataSize, DEFAULT, DEFAULT, DEFAULT, 0,
                                               lib.D3DFMT_UNKNOWN, lib.D3DPOOL_MANAGED, DEFAULT, DEFAULT, 0)


def D3DXCreateTextureFromFileInMemoryEx(pDevice, pSrcData, SrcDataSize, Width, Height, MipLevels, Usage, Format,
                                        Pool, Filter, MipFilter, ColorKey, pSrcInfo=None, pPalette=None):
    _creation_args(pDevice, Width, Height, MipLevels, Usage, Format, Pool, Filter, MipFilter, ColorKey, pSrcInfo,
                   False, "D3DXCreateTextureFromFileInMemoryEx")
    data = _read_bytes(pSrcData, SrcDataSize)
    return _create_from(pDevice, _parse(data, "the data"), Width, Height, MipLevels, Usage, Format, Pool, Filter,
                        MipFilter, ColorKey, pSrcInfo, False, "D3DXCreateTextureFromFileInMemoryEx")


def D3DXCreateCubeTextureFromFile(pDevice, pSrcFile):
    """-> IDirect3DCubeTexture9 from a DDS cube map."""
    return D3DXCreateCubeTextureFromFileEx(pDevice, pSrcFile, DEFAULT, DEFAULT, 0, lib.D3DFMT_UNKNOWN,
                                           lib.D3DPOOL_MANAGED, DEFAULT, DEFAULT, 0)


def D3DXCreateCubeTextureFromFileEx(pDevice, pSrcFile, Size, MipLevels, Usage, Format, Pool, Filter, MipFilter,
                                    ColorKey, pSrcInfo=None, pPalette=None):
    _creation_args(pDevice, Size, Size, MipLevels, Usage, Format, Pool, Filter, MipFilter, ColorKey, pSrcInfo,
                   True, "D3DXCreateCubeTextureFromFileEx")
    data = _read_file(pSrcFile)
    return _create_from(pDevice, _parse(data, repr(os.fspath(pSrcFile))), Size, Size, MipLevels, Usage, Format,
                        Pool, Filter, MipFilter, ColorKey, pSrcInfo, True, "D3DXCreateCubeTextureFromFileEx")


def D3DXCreateCubeTextureFromFileInMemory(pDevice, pSrcData, SrcDataSize):
    data = _read_bytes(pSrcData, SrcDataSize)
    return _create_from(pDevice, _parse(data, "the data"), DEFAULT, DEFAULT, DEFAULT, 0, lib.D3DFMT_UNKNOWN,
                        lib.D3DPOOL_MANAGED, DEFAULT, DEFAULT, 0, None, True, "D3DXCreateCubeTextureFromFileInMemory")


# ---------------------------------------------------------------- filtering, filling, saving
def D3DXFilterTexture(pBaseTexture, pPalette, SrcLevel, Filter):
    """Rebuild every level below SrcLevel (D3DX_DEFAULT: 0) from the one above it with Filter
    (D3DX_DEFAULT: BOX)."""
    if not isinstance(pBaseTexture, TEXTURE_TYPES):
        raise invalid_call("D3DXFilterTexture needs a texture")
    pBaseTexture._check_alive()
    SrcLevel = to_dword(SrcLevel, "SrcLevel")
    kind = _filter_kind(Filter, "D3DXFilterTexture", lib.D3DX_FILTER_BOX)
    src = 0 if SrcLevel == DEFAULT else SrcLevel
    if not 0 <= src < pBaseTexture._visible:
        raise invalid_call("D3DXFilterTexture: SrcLevel %d of a texture with %d levels" % (src, pBaseTexture._visible))
    _filter_chain(pBaseTexture, src, kind)
    return D3D_OK


def D3DXFillTexture(pTexture, pFunction, pData=None):
    """Fill every level of a texture from a Python function called once per texel as
    ``pFunction(pOut, pTexCoord, pTexelSize, pData)``: pTexCoord (a D3DXVECTOR2) is the texel's
    centre ((x + 0.5) / width, (y + 0.5) / height) and pTexelSize (1 / width, 1 / height); the
    function writes the colour (r, g, b, a) into pOut (a D3DXVECTOR4), as the C callback does."""
    if not isinstance(pTexture, IDirect3DTexture9):
        raise invalid_call("D3DXFillTexture needs an IDirect3DTexture9")
    pTexture._check_alive()
    if not callable(pFunction):
        raise invalid_call("D3DXFillTexture: pFunction is not callable")
    if FORMATS[pTexture._format].compressed:
        # Wine D3DXFillTexture refuses compressed formats
        raise invalid_call("D3DXFillTexture of a %s texture: compressed formats cannot be filled"
                           % FORMATS[pTexture._format].name)
    out, coord, size = D3DXVECTOR4(), D3DXVECTOR2(), D3DXVECTOR2()
    for lv in pTexture._levels[0][:pTexture._visible]:
        w, h = lv.width, lv.height
        rgba = np.empty((h, w, 4), np.float64)
        size.x, size.y = np.float32(1.0) / np.float32(w), np.float32(1.0) / np.float32(h)
        for y in range(h):
            cy = (np.float32(y) + np.float32(0.5)) / np.float32(h)
            for x in range(w):
                coord.x = (np.float32(x) + np.float32(0.5)) / np.float32(w)
                coord.y = cy
                out.x = out.y = out.z = out.w = 0.0
                pFunction(out, coord, size, pData)
                rgba[y, x] = (out.x, out.y, out.z, out.w)
        _store(lv, rgba)
    return D3D_OK


def D3DXSaveTextureToFile(pDestFile, DestFormat, pSrcTexture, pSrcPalette=None):
    """Save a texture: DDS keeps every level (and face) in the texture's format; the other
    formats (PNG, BMP, JPG, TGA, PPM) save level 0 (a cube map's first face) as
    D3DXSaveSurfaceToFile does."""
    from .image import D3DXSaveSurfaceToFile
    path = _path(pDestFile, "pDestFile")
    DestFormat = to_uint(DestFormat, "DestFormat")
    if not isinstance(pSrcTexture, TEXTURE_TYPES):
        raise invalid_call("D3DXSaveTextureToFile needs a texture")
    pSrcTexture._check_alive()
    if "\0" in (path if isinstance(path, str) else path.decode("latin-1")):
        # a NUL in the name names no file D3DX could create
        raise invalid_call("D3DXSaveTextureToFile: pDestFile %r holds a NUL character" % (path,))
    if DestFormat == lib.D3DXIFF_DDS:
        faces = [[bytes(np.ascontiguousarray(lv.raw())) for lv in chain[:pSrcTexture._visible]]
                 for chain in pSrcTexture._levels]
        data = dds.write(pSrcTexture._width, pSrcTexture._height, pSrcTexture._format, faces)
        with open(path, "wb") as f:
            f.write(data)
        return D3D_OK
    return D3DXSaveSurfaceToFile(path, DestFormat, pSrcTexture._levels[0][0], None, None)


__all__ = ["D3DXCreateTextureFromFile", "D3DXCreateTextureFromFileEx", "D3DXCreateTextureFromFileInMemory",
           "D3DXCreateTextureFromFileInMemoryEx", "D3DXCreateCubeTextureFromFile", "D3DXCreateCubeTextureFromFileEx",
           "D3DXCreateCubeTextureFromFileInMemory", "D3DXCreateTexture", "D3DXCreateCubeTexture",
           "D3DXCheckTextureRequirements", "D3DXFilterTexture", "D3DXFillTexture", "D3DXSaveTextureToFile",
           "D3DXGetImageInfoFromFile", "D3DXGetImageInfoFromFileInMemory"]
