"""D3DXSaveSurfaceToFile, through Pillow.

Pillow is a dependency because writing correct PNG/BMP/JPEG/TGA files is its whole job; a
hand-written encoder would be code to maintain for no gain. Output pixel formats follow Wine's
choices (docs/behaviour.md §9): X8R8G8B8 saves as 24-bit RGB, A8R8G8B8 as RGBA (PNG, BMP, TGA).
"""
from .._ffi import lib
from ..hresult import D3DError, invalid_call
from ..surface import IDirect3DSurface9

_PIL_FORMATS = {
    lib.D3DXIFF_BMP: "BMP",
    lib.D3DXIFF_DIB: "BMP",
    lib.D3DXIFF_PNG: "PNG",
    lib.D3DXIFF_JPG: "JPEG",
    lib.D3DXIFF_TGA: "TGA",
    lib.D3DXIFF_PPM: "PPM",
}


def D3DXSaveSurfaceToFile(pDestFile, DestFormat, pSrcSurface, pSrcPalette=None, pSrcRect=None):
    """Save a surface (or the RECT pSrcRect of it; None = all) to a PNG, BMP, JPG, TGA or PPM
    file. Returns D3D_OK."""
    from PIL import Image

    if not isinstance(pSrcSurface, IDirect3DSurface9):
        raise invalid_call("D3DXSaveSurfaceToFile needs an IDirect3DSurface9")
    from .._args import to_uint
    DestFormat = to_uint(DestFormat, "DestFormat")
    if DestFormat not in _PIL_FORMATS:
        raise D3DError(lib.D3DERR_INVALIDCALL, "D3DXSaveSurfaceToFile: file format %r is not supported "
                       "(PNG, BMP, DIB, JPG, TGA and PPM are)" % (DestFormat,))
    from .._args import null, structure
    from ..types import RECT
    pSrcRect = None if null(pSrcRect) is None else structure(pSrcRect, RECT, "pSrcRect")
    if not isinstance(pDestFile, (str, bytes)) and not hasattr(pDestFile, "__fspath__"):
        raise TypeError("pDestFile must be a path (str), not %s" % type(pDestFile).__name__)
    rgba = pSrcSurface.to_rgba()
    if pSrcRect is not None:
        l, t, r, b = pSrcRect.left, pSrcRect.top, pSrcRect.right, pSrcRect.bottom
        if not (0 <= l < r <= pSrcSurface.width and 0 <= t < b <= pSrcSurface.height):
            raise invalid_call("pSrcRect (%d, %d, %d, %d) is outside the surface" % (l, t, r, b))
        rgba = rgba[t:b, l:r]
    has_alpha = pSrcSurface.format in (lib.D3DFMT_A8R8G8B8, lib.D3DFMT_A8B8G8R8, lib.D3DFMT_A1R5G5B5)
    kind = _PIL_FORMATS[DestFormat]
    if has_alpha and kind in ("PNG", "BMP", "TGA"):
        img = Image.fromarray(rgba, "RGBA")
    else:
        img = Image.fromarray(rgba[:, :, :3].copy(), "RGB")
    img.save(str(pDestFile), kind)
    return lib.D3D_OK
