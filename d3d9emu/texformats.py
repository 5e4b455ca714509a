"""Texture formats: memory layout, decoding to RGBA and encoding from it.

A texture level lives in memory in its D3DFORMAT's own layout, as LockRect hands it out. The
devices read it through ``decode``: every format becomes float64 (h, w, 4) RGBA in [0, 1],
exactly (a 5-bit channel c reads c / 31), with the channels a format lacks as D3D9 defines
them (docs/behaviour.md §13.1): L8 is (L, L, L, 1), A8 (0, 0, 0, A), A8L8 (L, L, L, A), the
X formats and R5G6B5 have alpha 1. DXT1-DXT5 (4x4 blocks of 8 or 16 bytes) are decoded by
the S3TC rules: DXT1's two 5:6:5 end points give two more colours at thirds when c0 > c1, else
their midpoint and transparent black; DXT2/3 carry 4-bit explicit alpha, DXT4/5 two 8-bit end
points with six (a0 > a1) or four interpolated values plus 0 and 1. DXT2 and DXT4 hold
premultiplied colour, which is sampled as stored.

``encode`` is the inverse (rounding to nearest), used by D3DX to load images into a format,
by D3DXFillTexture and by the box filter that builds mip chains. DXT encoding is a plain
end-point fit (the block's colour bounding box), enough for images made to be compressed.
"""
import numpy as np

from ._ffi import lib


class TexFormat:
    """One texture format: ``block`` texels per side of a block (1, or 4 for DXT),
    ``block_bytes`` bytes per block (= bytes per pixel for the plain formats), ``alpha``
    whether it stores alpha, ``renderable`` whether it can be a render target."""

    def __init__(self, fmt, name, block, block_bytes, alpha, renderable=False):
        self.fmt, self.name, self.block, self.block_bytes = fmt, name, block, block_bytes
        self.alpha, self.renderable = alpha, renderable

    @property
    def compressed(self):
        return self.block > 1

    def blocks(self, width, height):
        """(blocks across, block rows) of a level of width x height texels."""
        b = self.block
        return max(1, (width + b - 1) // b), max(1, (height + b - 1) // b)

    def row_bytes(self, width):
        return self.blocks(width, 1)[0] * self.block_bytes


_F = lib
FORMATS = {f.fmt: f for f in (
    TexFormat(_F.D3DFMT_A8R8G8B8, "A8R8G8B8", 1, 4, True, True),
    TexFormat(_F.D3DFMT_X8R8G8B8, "X8R8G8B8", 1, 4, False, True),
    TexFormat(_F.D3DFMT_A8B8G8R8, "A8B8G8R8", 1, 4, True),
    TexFormat(_F.D3DFMT_X8B8G8R8, "X8B8G8R8", 1, 4, False),
    TexFormat(_F.D3DFMT_R5G6B5, "R5G6B5", 1, 2, False),
    TexFormat(_F.D3DFMT_X1R5G5B5, "X1R5G5B5", 1, 2, False),
    TexFormat(_F.D3DFMT_A1R5G5B5, "A1R5G5B5", 1, 2, True),
    TexFormat(_F.D3DFMT_A4R4G4B4, "A4R4G4B4", 1, 2, True),
    TexFormat(_F.D3DFMT_X4R4G4B4, "X4R4G4B4", 1, 2, False),
    TexFormat(_F.D3DFMT_L8, "L8", 1, 1, False),
    TexFormat(_F.D3DFMT_A8, "A8", 1, 1, True),
    TexFormat(_F.D3DFMT_A8L8, "A8L8", 1, 2, True),
    TexFormat(_F.D3DFMT_DXT1, "DXT1", 4, 8, True),
    TexFormat(_F.D3DFMT_DXT2, "DXT2", 4, 16, True),
    TexFormat(_F.D3DFMT_DXT3, "DXT3", 4, 16, True),
    TexFormat(_F.D3DFMT_DXT4, "DXT4", 4, 16, True),
    TexFormat(_F.D3DFMT_DXT5, "DXT5", 4, 16, True),
)}
DXT = (_F.D3DFMT_DXT1, _F.D3DFMT_DXT2, _F.D3DFMT_DXT3, _F.D3DFMT_DXT4, _F.D3DFMT_DXT5)


def level_size(width, height, level):
    """Texels of mip level ``level`` (each level halves, down to 1)."""
    return max(1, width >> level), max(1, height >> level)


def full_chain(width, height):
    """Levels of a full mip chain down to 1x1."""
    n, m = 1, max(width, height)
    while m > 1:
        m >>= 1
        n += 1
    return n


# ---------------------------------------------------------------- decoding
def _bits(p, shift, nbits):
    return ((p >> shift) & ((1 << nbits) - 1)).astype(np.float64) / float((1 << nbits) - 1)


def decode(fmt, raw, width, height):
    """The texels of a level as float64 (height, width, 4) RGBA. ``raw``: (rows, row bytes)
    uint8 in the format's layout (rows of blocks for DXT); extra bytes per row are ignored."""
    f = FORMATS[fmt]
    if f.compressed:
        return _decode_dxt(fmt, raw, width, height)
    px = np.ascontiguousarray(raw[:height, :width * f.block_bytes])
    out = np.empty((height, width, 4), np.float64)
    if f.block_bytes == 4:
        b = px.reshape(height, width, 4).astype(np.float64) / 255.0
        if fmt in (_F.D3DFMT_A8R8G8B8, _F.D3DFMT_X8R8G8B8):
            out[..., 0], out[..., 1], out[..., 2], out[..., 3] = b[..., 2], b[..., 1], b[..., 0], b[..., 3]
        else:
            out[...] = b
        if not f.alpha:
            out[..., 3] = 1.0
        return out
    if f.block_bytes == 2:
        p = px.view("<u2").reshape(height, width).astype(np.uint32)
        if fmt == _F.D3DFMT_R5G6B5:
            out[..., 0], out[..., 1], out[..., 2] = _bits(p, 11, 5), _bits(p, 5, 6), _bits(p, 0, 5)
            out[..., 3] = 1.0
        elif fmt in (_F.D3DFMT_X1R5G5B5, _F.D3DFMT_A1R5G5B5):
            out[..., 0], out[..., 1], out[..., 2] = _bits(p, 10, 5), _bits(p, 5, 5), _bits(p, 0, 5)
            out[..., 3] = _bits(p, 15, 1) if f.alpha else 1.0
        elif fmt in (_F.D3DFMT_A4R4G4B4, _F.D3DFMT_X4R4G4B4):
            out[..., 0], out[..., 1], out[..., 2] = _bits(p, 8, 4), _bits(p, 4, 4), _bits(p, 0, 4)
            out[..., 3] = _bits(p, 12, 4) if f.alpha else 1.0
        else:                                           # A8L8: L in the low byte, A in the high
            lum = _bits(p, 0, 8)
            out[..., 0] = out[..., 1] = out[..., 2] = lum
            out[..., 3] = _bits(p, 8, 8)
        return out
    v = px.reshape(height, width).astype(np.float64) / 255.0
    if fmt == _F.D3DFMT_L8:
        out[..., 0] = out[..., 1] = out[..., 2] = v
        out[..., 3] = 1.0
    else:                                               # A8
        out[..., :3] = 0.0
        out[..., 3] = v
    return out


def _rgb565(c):
    c = c.astype(np.uint32)
    return np.stack([_bits(c, 11, 5), _bits(c, 5, 6), _bits(c, 0, 5)], axis=-1)


def _decode_dxt(fmt, raw, width, height):
    f = FORMATS[fmt]
    bw, bh = f.blocks(width, height)
    blocks = np.ascontiguousarray(raw[:bh, :bw * f.block_bytes]).reshape(bh, bw, f.block_bytes)
    colour = blocks[..., -8:]                           # the colour half is the last 8 bytes
    c0 = colour[..., 0:2].copy().view("<u2")[..., 0]
    c1 = colour[..., 2:4].copy().view("<u2")[..., 0]
    idx = colour[..., 4:8].copy().view("<u4")[..., 0]
    e0, e1 = _rgb565(c0), _rgb565(c1)
    palette = np.empty((bh, bw, 4, 4), np.float64)      # 4 colours, rgba
    palette[..., 0, :3], palette[..., 1, :3] = e0, e1
    palette[..., :, 3] = 1.0
    four = (c0 > c1) | (fmt != _F.D3DFMT_DXT1)          # DXT2-5 always use the 4-colour mode
    third = (2.0 * e0 + e1) / 3.0, (e0 + 2.0 * e1) / 3.0
    half = (e0 + e1) / 2.0
    palette[..., 2, :3] = np.where(four[..., None], third[0], half)
    palette[..., 3, :3] = np.where(four[..., None], third[1], 0.0)
    palette[..., 3, 3] = np.where(four, 1.0, 0.0)
    k = np.arange(16, dtype=np.uint32)
    sel = (idx[..., None] >> (2 * k)) & 3                       # (bh, bw, 16), texel k = row k // 4
    texels = np.take_along_axis(palette, sel[..., None].astype(np.int64).repeat(4, axis=-1), axis=2)
    if fmt in (_F.D3DFMT_DXT2, _F.D3DFMT_DXT3):
        a = blocks[..., 0:8].copy().view("<u8")[..., 0]
        texels[..., 3] = ((a[..., None] >> (4 * k.astype(np.uint64))) & 15).astype(np.float64) / 15.0
    elif fmt in (_F.D3DFMT_DXT4, _F.D3DFMT_DXT5):
        a0 = blocks[..., 0].astype(np.float64)
        a1 = blocks[..., 1].astype(np.float64)
        bits = np.zeros(blocks.shape[:2], np.uint64)
        for i in range(6):
            bits |= blocks[..., 2 + i].astype(np.uint64) << np.uint64(8 * i)
        code = ((bits[..., None] >> (3 * k.astype(np.uint64))) & 7).astype(np.int64)
        eight = (a0 > a1)[..., None]
        table = np.empty(blocks.shape[:2] + (8,), np.float64)
        table[..., 0], table[..., 1] = a0, a1
        for i in range(1, 7):
            table[..., 1 + i] = np.where(eight[..., 0], ((7 - i) * a0 + i * a1) / 7.0,
                                         ((5 - i) * a0 + i * a1) / 5.0 if i <= 4 else 0.0)
        table[..., 6] = np.where(eight[..., 0], table[..., 6], 0.0)
        table[..., 7] = np.where(eight[..., 0], table[..., 7], 255.0)
        texels[..., 3] = np.take_along_axis(table, code, axis=2) / 255.0
    img = texels.reshape(bh, bw, 4, 4, 4).transpose(0, 2, 1, 3, 4).reshape(4 * bh, 4 * bw, 4)
    return np.ascontiguousarray(img[:height, :width])


def to_unorm8(rgba):
    """float RGBA -> uint8 by floor(sat(x) 255 + 1/2) (NaN gives 0)."""
    x = np.nan_to_num(np.asarray(rgba, np.float64), nan=0.0)
    return np.floor(np.clip(x, 0.0, 1.0) * 255.0 + 0.5).astype(np.uint8)


def decode_bgra8(fmt, raw, width, height):
    """The texels as (height, width) uint32 0xAARRGGBB (what the C sampler reads)."""
    q = to_unorm8(decode(fmt, raw, width, height)).astype(np.uint32)
    return (q[..., 3] << 24) | (q[..., 0] << 16) | (q[..., 1] << 8) | q[..., 2]


# ---------------------------------------------------------------- encoding
def _q(x, nbits):
    return np.floor(np.clip(np.nan_to_num(x, nan=0.0), 0.0, 1.0) * ((1 << nbits) - 1) + 0.5).astype(np.uint32)


def encode(fmt, rgba):
    """float (h, w, 4) RGBA -> the level's bytes, (rows, row bytes) uint8, rounding to nearest."""
    f = FORMATS[fmt]
    rgba = np.asarray(rgba, np.float64)
    h, w = rgba.shape[:2]
    if f.compressed:
        return _encode_dxt(fmt, rgba)
    r, g, b, a = rgba[..., 0], rgba[..., 1], rgba[..., 2], rgba[..., 3]
    if f.block_bytes == 4:
        q = [_q(c, 8) for c in (r, g, b, a)]
        if not f.alpha:
            q[3] = np.full_like(q[3], 255)
        order = (2, 1, 0, 3) if fmt in (_F.D3DFMT_A8R8G8B8, _F.D3DFMT_X8R8G8B8) else (0, 1, 2, 3)
        return np.stack([q[i] for i in order], axis=-1).astype(np.uint8).reshape(h, w * 4)
    if f.block_bytes == 2:
        if fmt == _F.D3DFMT_R5G6B5:
            p = (_q(r, 5) << 11) | (_q(g, 6) << 5) | _q(b, 5)
        elif fmt in (_F.D3DFMT_X1R5G5B5, _F.D3DFMT_A1R5G5B5):
            top = _q(a, 1) if f.alpha else np.ones_like(_q(a, 1))
            p = (top << 15) | (_q(r, 5) << 10) | (_q(g, 5) << 5) | _q(b, 5)
        elif fmt in (_F.D3DFMT_A4R4G4B4, _F.D3DFMT_X4R4G4B4):
            top = _q(a, 4) if f.alpha else np.full_like(_q(a, 4), 15)
            p = (top << 12) | (_q(r, 4) << 8) | (_q(g, 4) << 4) | _q(b, 4)
        else:                                            # A8L8: luminance from the red channel
            p = (_q(a, 8) << 8) | _q(_luminance(rgba), 8)
        return p.astype("<u2").view(np.uint8).reshape(h, w * 2)
    if fmt == _F.D3DFMT_L8:
        return _q(_luminance(rgba), 8).astype(np.uint8).reshape(h, w)
    return _q(a, 8).astype(np.uint8).reshape(h, w)


def _luminance(rgba):
    """D3DX's luminance of an RGB colour (Rec. 601 weights, as D3DX converts to L8)."""
    return 0.299 * rgba[..., 0] + 0.587 * rgba[..., 1] + 0.114 * rgba[..., 2]


def _encode_dxt(fmt, rgba):
    f = FORMATS[fmt]
    h, w = rgba.shape[:2]
    bw, bh = f.blocks(w, h)
    pad = np.zeros((4 * bh, 4 * bw, 4), np.float64)
    pad[:h, :w] = rgba
    # texels outside the level repeat the edge so they do not pull the end points
    if w < 4 * bw:
        pad[:, w:] = pad[:, w - 1:w]
    if h < 4 * bh:
        pad[h:, :] = pad[h - 1:h, :]
    blk = pad.reshape(bh, 4, bw, 4, 4).transpose(0, 2, 1, 3, 4).reshape(bh, bw, 16, 4)
    rgb = np.clip(blk[..., :3], 0.0, 1.0)
    alpha = np.clip(blk[..., 3], 0.0, 1.0)
    hi, lo = rgb.max(axis=2), rgb.min(axis=2)

    def pack(c):
        return (_q(c[..., 0], 5) << 11) | (_q(c[..., 1], 6) << 5) | _q(c[..., 2], 5)

    c0, c1 = pack(hi), pack(lo)
    punch = (fmt == _F.D3DFMT_DXT1) & (alpha < 0.5).any(axis=2)
    # 4-colour mode needs c0 > c1; the 3-colour mode (transparent texels) c0 <= c1
    swap4 = ~punch & (c0 < c1)
    c0, c1 = np.where(swap4, c1, c0), np.where(swap4, c0, c1)
    swap3 = punch & (c0 > c1)
    c0, c1 = np.where(swap3, c1, c0), np.where(swap3, c0, c1)
    equal = ~punch & (c0 == c1)
    # a flat block in 4-colour mode: make c1 differ so every index means c0's colour
    c1 = np.where(equal & (c0 > 0), c0 - 1, c1)
    c0 = np.where(equal & (c0 == 0), 1, c0)
    e0, e1 = _rgb565(c0), _rgb565(c1)
    four = c0 > c1
    pal = np.stack([e0, e1,
                    np.where(four[..., None], (2 * e0 + e1) / 3, (e0 + e1) / 2),
                    np.where(four[..., None], (e0 + 2 * e1) / 3, 0.0)], axis=2)       # (bh, bw, 4, 3)
    dist = ((rgb[..., :, None, :] - pal[..., None, :, :]) ** 2).sum(axis=-1)           # (bh, bw, 16, 4)
    if fmt == _F.D3DFMT_DXT1:
        dist[..., 3] = np.where(four[..., None], dist[..., 3], np.inf)
    sel = dist.argmin(axis=-1).astype(np.uint32)
    if fmt == _F.D3DFMT_DXT1:
        sel = np.where(punch[..., None] & (alpha < 0.5), 3, sel)
    idx = np.zeros((bh, bw), np.uint32)
    for k in range(16):
        idx |= sel[..., k] << np.uint32(2 * k)
    colour = np.concatenate([c0.astype("<u2")[..., None].view(np.uint8), c1.astype("<u2")[..., None].view(np.uint8),
                             idx.astype("<u4")[..., None].view(np.uint8)], axis=-1)
    if f.block_bytes == 8:
        return colour.reshape(bh, bw * 8)
    if fmt in (_F.D3DFMT_DXT2, _F.D3DFMT_DXT3):
        q = _q(alpha, 4).astype(np.uint64)
        bits = np.zeros((bh, bw), np.uint64)
        for k in range(16):
            bits |= q[..., k] << np.uint64(4 * k)
        head = bits.astype("<u8")[..., None].view(np.uint8)
    else:
        a0 = _q(alpha.max(axis=2), 8)
        a1 = _q(alpha.min(axis=2), 8)
        same = a0 == a1
        a0 = np.where(same & (a0 < 255), a0 + 1, a0)
        a1 = np.where(same & (a0 == a1), a1 - 1, a1)
        table = np.stack([a0, a1] + [((7 - i) * a0 + i * a1) / 7.0 for i in range(1, 7)], axis=-1) / 255.0
        code = np.abs(alpha[..., :, None] - table[..., None, :]).argmin(axis=-1).astype(np.uint64)
        bits = np.zeros((bh, bw), np.uint64)
        for k in range(16):
            bits |= code[..., k] << np.uint64(3 * k)
        head = np.concatenate([a0.astype(np.uint8)[..., None], a1.astype(np.uint8)[..., None],
                               bits.astype("<u8")[..., None].view(np.uint8)[..., :6]], axis=-1)
    return np.concatenate([head, colour], axis=-1).reshape(bh, bw * 16)


# ---------------------------------------------------------------- mip chains
def box_down(rgba, width, height):
    """The next mip level of float RGBA (h, w, 4) by the 2x2 box filter: each texel of the
    (width, height) level averages texels (2x .. 2x+1, 2y .. 2y+1) of the level above, an
    index past a 1-texel edge repeating it (docs/behaviour.md §13.4)."""
    h, w = rgba.shape[:2]
    xs = np.minimum(2 * np.arange(width)[:, None] + np.arange(2)[None, :], w - 1)      # (width, 2)
    ys = np.minimum(2 * np.arange(height)[:, None] + np.arange(2)[None, :], h - 1)
    s = rgba[ys[:, 0]][:, xs[:, 0]] + rgba[ys[:, 0]][:, xs[:, 1]] + rgba[ys[:, 1]][:, xs[:, 0]] + \
        rgba[ys[:, 1]][:, xs[:, 1]]
    return s / 4.0
