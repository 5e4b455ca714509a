"""The C sampler (csrc/sampler.c) from Python: validated descriptors and a sample call.

``SamplerDesc(texture, states)`` builds the ``struct d3d9emu_sampler_desc`` the C sampler
reads: the texture's levels decoded to float32 RGBA (cached on the texture per change and per
SRGBTEXTURE), their sizes, and the sampler states checked against the enumerations the
sampler knows. ``sample(desc, uv, derivatives=None, lod=None, bias=None)`` runs it over numpy
arrays. This is the interface the C pipeline's textured stages will call per fragment batch
(docs/behaviour.md §13.8); today the HAL's draws do not sample yet, and the tests hold the C
sampler to the reference device's (d3d9emu/ref/sampler.py) within 1/255.
"""
import struct

import numpy as np

from ._ffi import ffi, lib
from .hresult import D3DError

R = lib
_ADDRESS = range(R.D3DTADDRESS_WRAP, R.D3DTADDRESS_MIRRORONCE + 1)
_FILTERS = range(R.D3DTEXF_NONE, R.D3DTEXF_ANISOTROPIC + 1)


def _float_levels(tex, srgb):
    key = (tex.serial, srgb)
    cached = getattr(tex, "_hal_levels", None)
    if cached is None or cached[0] != key or tex._stale_mips:
        levels = []
        for s in tex.sampling_levels():
            img = s.to_float()
            if srgb:
                c = img[..., :3]
                img = img.copy()
                img[..., :3] = np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)
            levels.append(np.ascontiguousarray(img, np.float32))
        cached = ((tex.serial, srgb), levels)
        tex._hal_levels = cached
    return cached[1]


class SamplerDesc:
    """A validated struct d3d9emu_sampler_desc for one texture and its sampler states (a
    D3DSAMP_*-indexed sequence); keeps the level arrays alive while it lives."""

    def __init__(self, tex, states):
        from .texture import IDirect3DTexture9
        if not isinstance(tex, IDirect3DTexture9):
            raise D3DError(R.E_NOTIMPL, "the C sampler samples 2D textures (IDirect3DTexture9), not %s"
                           % type(tex).__name__)
        st = [int(v) for v in states]
        for t in (R.D3DSAMP_ADDRESSU, R.D3DSAMP_ADDRESSV):
            if st[t] not in _ADDRESS:
                raise D3DError(R.D3DERR_INVALIDCALL, "sampler address mode %d is not a D3DTEXTUREADDRESS" % st[t])
        for t in (R.D3DSAMP_MAGFILTER, R.D3DSAMP_MINFILTER, R.D3DSAMP_MIPFILTER):
            if st[t] not in _FILTERS:
                raise D3DError(R.D3DERR_INVALIDCALL, "sampler filter %d is not a D3DTEXTUREFILTERTYPE" % st[t])
        levels = _float_levels(tex, bool(st[R.D3DSAMP_SRGBTEXTURE]))
        if not 1 <= len(levels) <= lib.D3D9EMU_SAMPLER_MAX_LEVELS:
            raise D3DError(R.E_NOTIMPL, "the C sampler takes up to %d levels, the texture has %d"
                           % (lib.D3D9EMU_SAMPLER_MAX_LEVELS, len(levels)))
        self.levels = levels
        d = ffi.new("struct d3d9emu_sampler_desc *")
        self._keep = []
        for k, img in enumerate(levels):
            h, w = img.shape[:2]
            assert img.shape == (h, w, 4) and img.dtype == np.float32 and img.flags.c_contiguous
            buf = ffi.from_buffer("float[]", img)
            self._keep.append(buf)
            d.levels[k] = buf
            d.width[k], d.height[k] = w, h
        d.level_count = len(levels)
        mip = st[R.D3DSAMP_MIPFILTER]
        top = tex._lod if mip == R.D3DTEXF_NONE else max(st[R.D3DSAMP_MAXMIPLEVEL], tex._lod)
        d.base_level = min(top, len(levels) - 1)
        d.address_u, d.address_v = st[R.D3DSAMP_ADDRESSU], st[R.D3DSAMP_ADDRESSV]
        d.mag_filter, d.min_filter, d.mip_filter = st[R.D3DSAMP_MAGFILTER], st[R.D3DSAMP_MINFILTER], mip
        d.max_anisotropy = min(max(st[R.D3DSAMP_MAXANISOTROPY], 1), lib.D3D9EMU_MAX_ANISOTROPY)
        d.lod_bias = struct.unpack("<f", struct.pack("<I", st[R.D3DSAMP_MIPMAPLODBIAS] & 0xFFFFFFFF))[0]
        c = st[R.D3DSAMP_BORDERCOLOR]
        d.border = [((c >> 16) & 255) / 255.0, ((c >> 8) & 255) / 255.0, (c & 255) / 255.0, ((c >> 24) & 255) / 255.0]
        self.c = d


def _array(x, n, width, what):
    a = np.ascontiguousarray(x, np.float32)
    if a.size != n * width:
        raise ValueError("%s must hold %d x %d values" % (what, n, width))
    return a


def sample(desc, uv, derivatives=None, lod=None, bias=None):
    """(n, 4) float32 RGBA of n samples (uv (n, 2); derivatives (n, 4) du/dx dv/dx du/dy
    dv/dy, or lod (n,) levels of detail; bias (n,) or None)."""
    uv = np.asarray(uv)
    n = len(uv)
    uv = _array(uv, n, 2, "uv")
    if derivatives is None and lod is None:
        raise ValueError("sample needs derivatives or lod")
    d = _array(derivatives, n, 4, "derivatives") if derivatives is not None else None
    lv = _array(lod, n, 1, "lod") if lod is not None else None
    b = _array(bias, n, 1, "bias") if bias is not None else None
    out = np.empty((n, 4), np.float32)

    def ptr(a):
        return ffi.NULL if a is None else ffi.from_buffer("float[]", a)
    hr = lib.d3d9emu_sample(desc.c, n, ptr(uv), ptr(d), ptr(lv), ptr(b), ffi.from_buffer("float[]", out))
    if hr != 0:
        raise D3DError(R.D3DERR_INVALIDCALL, "the C sampler refused the descriptor")
    return out
