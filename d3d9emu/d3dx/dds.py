"""DirectDraw Surface (.dds) files: read and written here, not through Pillow, because D3DX
keeps a DDS's own format (DXT blocks stay compressed, 16-bit formats stay 16-bit) and its mip
levels and cube faces, where an image library would decode everything to RGBA.

The layout is Microsoft's "DDS" programming guide: the magic "DDS ", a 124-byte DDS_HEADER
(size, flags, height, width, pitch or linear size, depth, mip map count, 11 reserved DWORDs, a
32-byte DDS_PIXELFORMAT {size, flags, FourCC, RGB bit count, R, G, B, A masks}, caps, caps2,
caps3, caps4, reserved) and the data: for each face (+X, -X, +Y, -Y, +Z, -Z for a cube map,
DDSCAPS2_CUBEMAP) its levels from the largest, each level's rows (of 4x4 blocks for DXT)
packed without padding.
"""
import struct

from .._ffi import lib

MAGIC = b"DDS "
_DDSD_CAPS, _DDSD_HEIGHT, _DDSD_WIDTH, _DDSD_PITCH = 0x1, 0x2, 0x4, 0x8
_DDSD_PIXELFORMAT, _DDSD_MIPMAPCOUNT, _DDSD_LINEARSIZE = 0x1000, 0x20000, 0x80000
_DDPF_ALPHAPIXELS, _DDPF_ALPHA, _DDPF_FOURCC, _DDPF_RGB, _DDPF_LUMINANCE = 0x1, 0x2, 0x4, 0x40, 0x20000
_DDSCAPS_COMPLEX, _DDSCAPS_TEXTURE, _DDSCAPS_MIPMAP = 0x8, 0x1000, 0x400000
_DDSCAPS2_CUBEMAP, _DDSCAPS2_ALLFACES, _DDSCAPS2_VOLUME = 0x200, 0xFC00, 0x200000

# (D3DFORMAT, DDS_PIXELFORMAT flags, bit count, R, G, B, A masks) of the uncompressed formats
_MASKS = [
    (lib.D3DFMT_A8R8G8B8, _DDPF_RGB | _DDPF_ALPHAPIXELS, 32, 0xFF0000, 0xFF00, 0xFF, 0xFF000000),
    (lib.D3DFMT_X8R8G8B8, _DDPF_RGB, 32, 0xFF0000, 0xFF00, 0xFF, 0),
    (lib.D3DFMT_A8B8G8R8, _DDPF_RGB | _DDPF_ALPHAPIXELS, 32, 0xFF, 0xFF00, 0xFF0000, 0xFF000000),
    (lib.D3DFMT_X8B8G8R8, _DDPF_RGB, 32, 0xFF, 0xFF00, 0xFF0000, 0),
    (lib.D3DFMT_R5G6B5, _DDPF_RGB, 16, 0xF800, 0x7E0, 0x1F, 0),
    (lib.D3DFMT_A1R5G5B5, _DDPF_RGB | _DDPF_ALPHAPIXELS, 16, 0x7C00, 0x3E0, 0x1F, 0x8000),
    (lib.D3DFMT_X1R5G5B5, _DDPF_RGB, 16, 0x7C00, 0x3E0, 0x1F, 0),
    (lib.D3DFMT_A4R4G4B4, _DDPF_RGB | _DDPF_ALPHAPIXELS, 16, 0xF00, 0xF0, 0xF, 0xF000),
    (lib.D3DFMT_X4R4G4B4, _DDPF_RGB, 16, 0xF00, 0xF0, 0xF, 0),
    (lib.D3DFMT_L8, _DDPF_LUMINANCE, 8, 0xFF, 0, 0, 0),
    (lib.D3DFMT_A8L8, _DDPF_LUMINANCE | _DDPF_ALPHAPIXELS, 16, 0xFF, 0, 0, 0xFF00),
    (lib.D3DFMT_A8, _DDPF_ALPHA, 8, 0, 0, 0, 0xFF),
]
_FOURCC = (lib.D3DFMT_DXT1, lib.D3DFMT_DXT2, lib.D3DFMT_DXT3, lib.D3DFMT_DXT4, lib.D3DFMT_DXT5)


class DDSError(ValueError):
    pass


class DDSImage:
    """A parsed DDS: ``width``, ``height``, ``format``, ``levels`` (mip count), ``cube`` and
    ``data[face][level]`` (bytes of each level, packed rows)."""

    def __init__(self, width, height, fmt, levels, cube, data):
        self.width, self.height, self.format, self.levels, self.cube, self.data = \
            width, height, fmt, levels, cube, data


def _format_of(pf):
    size, flags, fourcc, bits, r, g, b, a = pf
    if flags & _DDPF_FOURCC:
        if fourcc in _FOURCC:
            return fourcc
        raise DDSError("the DDS pixel format FourCC 0x%08X is not one d3d9emu reads (DXT1-DXT5 are)" % fourcc)
    for fmt, fl, nbits, mr, mg, mb, ma in _MASKS:
        if bits != nbits or (r, g, b) != (mr, mg, mb):
            continue
        has_alpha = bool(flags & (_DDPF_ALPHAPIXELS | _DDPF_ALPHA))
        if has_alpha == bool(ma) and (not ma or a == ma):
            if (flags & (_DDPF_RGB | _DDPF_LUMINANCE | _DDPF_ALPHA)) == (fl & (_DDPF_RGB | _DDPF_LUMINANCE | _DDPF_ALPHA)):
                return fmt
    raise DDSError("the DDS pixel format (flags 0x%X, %d bits, masks %08X %08X %08X %08X) is not one d3d9emu reads"
                   % (flags, bits, r, g, b, a))


def read(data):
    """Parse the bytes of a DDS file. Raises DDSError for anything malformed or unsupported."""
    from ..texformats import FORMATS, level_size
    if len(data) < 128 or data[:4] != MAGIC:
        raise DDSError("not a DDS file")
    head = struct.unpack_from("<7I44x8I5I", data, 4)
    size, flags, height, width, _pitch, depth, mips = head[:7]
    pf = head[7:15]
    caps, caps2 = head[15], head[16]
    if size != 124 or pf[0] != 32:
        raise DDSError("the DDS header is malformed (size %d, pixel format size %d)" % (size, pf[0]))
    if caps2 & _DDSCAPS2_VOLUME:
        raise DDSError("volume DDS files are not supported (d3d9emu has no volume textures)")
    if not (1 <= width <= 65536 and 1 <= height <= 65536):
        raise DDSError("the DDS image is %dx%d" % (width, height))
    fmt = _format_of(pf)
    levels = max(1, mips) if flags & _DDSD_MIPMAPCOUNT or mips else 1
    cube = bool(caps2 & _DDSCAPS2_CUBEMAP)
    if cube and (caps2 & _DDSCAPS2_ALLFACES) != _DDSCAPS2_ALLFACES:
        raise DDSError("partial cube maps are not supported (all six faces are needed)")
    if cube and width != height:
        raise DDSError("a cube map DDS must be square (it is %dx%d)" % (width, height))
    f = FORMATS[fmt]
    pos = 128
    faces = []
    for _ in range(6 if cube else 1):
        chain = []
        for lv in range(levels):
            w, h = level_size(width, height, lv)
            bw, bh = f.blocks(w, h)
            n = bw * bh * f.block_bytes
            if pos + n > len(data):
                raise DDSError("the DDS file ends inside level %d (it has %d bytes, %d needed)"
                               % (lv, len(data), pos + n))
            chain.append(bytes(data[pos:pos + n]))
            pos += n
        faces.append(chain)
    return DDSImage(width, height, fmt, levels, cube, faces)


def write(width, height, fmt, faces):
    """The bytes of a DDS file holding ``faces`` (1 or 6 lists of level bytes, packed rows)."""
    from ..texformats import FORMATS
    f = FORMATS[fmt]
    levels = len(faces[0])
    flags = _DDSD_CAPS | _DDSD_HEIGHT | _DDSD_WIDTH | _DDSD_PIXELFORMAT
    caps = _DDSCAPS_TEXTURE
    if levels > 1:
        flags |= _DDSD_MIPMAPCOUNT
        caps |= _DDSCAPS_COMPLEX | _DDSCAPS_MIPMAP
    caps2 = 0
    if len(faces) == 6:
        caps |= _DDSCAPS_COMPLEX
        caps2 = _DDSCAPS2_CUBEMAP | _DDSCAPS2_ALLFACES
    if f.compressed:
        flags |= _DDSD_LINEARSIZE
        pitch = len(faces[0][0])
        pf = (32, _DDPF_FOURCC, fmt, 0, 0, 0, 0, 0)
    else:
        flags |= _DDSD_PITCH
        pitch = f.row_bytes(width)
        row = next(m for m in _MASKS if m[0] == fmt)
        pf = (32, row[1], 0) + tuple(row[2:])
    head = struct.pack("<7I44x8I5I", 124, flags, height, width, pitch, 0, levels, *pf, caps, caps2, 0, 0, 0)
    return MAGIC + head + b"".join(b for chain in faces for b in chain)
