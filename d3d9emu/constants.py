"""Every D3D9 constant, read from the compiled header (csrc/d3d9types.h) - never restated.

Also the SDK's constant macros that take arguments (D3DCOLOR_ARGB, D3DTS_WORLDMATRIX, ...).
"""
import numpy as np

from ._args import c_int, float32_bits, to_float
from ._ffi import lib

_PREFIXES = ("D3D", "MAX_FVF_DECL_SIZE", "MAXD3DDECLLENGTH", "S_OK", "S_FALSE", "E_")

CONSTANTS = {}
for _name in dir(lib):
    if _name.startswith(_PREFIXES) and not _name.startswith("D3D9EMU"):
        _value = getattr(lib, _name)
        if isinstance(_value, int):
            CONSTANTS[_name] = _value
globals().update(CONSTANTS)

TRUE = 1
FALSE = 0
NULL = None


def D3DCOLOR_ARGB(a, r, g, b):
    """Pack 8-bit channels into a D3DCOLOR 0xAARRGGBB (each masked to 8 bits, as the macro)."""
    return (((c_int(a, "a") & 0xFF) << 24) | ((c_int(r, "r") & 0xFF) << 16) | ((c_int(g, "g") & 0xFF) << 8) |
            (c_int(b, "b") & 0xFF))


def D3DCOLOR_RGBA(r, g, b, a):
    return D3DCOLOR_ARGB(a, r, g, b)


def D3DCOLOR_XRGB(r, g, b):
    return D3DCOLOR_ARGB(0xFF, r, g, b)


def D3DCOLOR_XYUV(y, u, v):
    return D3DCOLOR_ARGB(0xFF, y, u, v)


def D3DCOLOR_AYUV(a, y, u, v):
    return D3DCOLOR_ARGB(a, y, u, v)


def D3DCOLOR_COLORVALUE(r, g, b, a):
    """Floats to a D3DCOLOR the way the macro does: (DWORD)(x*255.f), truncated, not clamped,
    then masked to 8 bits (docs/behaviour.md §5.1): 0.5 -> 0x7F."""
    def ch(x, name):
        x = to_float(x, name)
        with np.errstate(over="ignore", invalid="ignore"):
            v = np.float32(np.float32(x) * np.float32(255.0))
        return int(v) & 0xFF if np.isfinite(v) else 0

    return D3DCOLOR_RGBA(ch(r, "r"), ch(g, "g"), ch(b, "b"), ch(a, "a"))


def D3DTS_WORLDMATRIX(index):
    return 256 + c_int(index, "index")


def _set_index(i):
    i = c_int(i, "CoordIndex")
    if not 0 <= i < 8:
        raise ValueError("CoordIndex %d: texture coordinate sets are 0..7" % i)
    return i


def D3DFVF_TEXCOORDSIZE1(i):
    return 3 << (16 + 2 * _set_index(i))


def D3DFVF_TEXCOORDSIZE2(i):
    _set_index(i)
    return 0


def D3DFVF_TEXCOORDSIZE3(i):
    return 1 << (16 + 2 * _set_index(i))


def D3DFVF_TEXCOORDSIZE4(i):
    return 2 << (16 + 2 * _set_index(i))


def D3DVS_VERSION(major, minor):
    return 0xFFFE0000 | ((c_int(major, "major") & 0xFF) << 8) | (c_int(minor, "minor") & 0xFF)


def D3DPS_VERSION(major, minor):
    return 0xFFFF0000 | ((c_int(major, "major") & 0xFF) << 8) | (c_int(minor, "minor") & 0xFF)


def D3DSHADER_VERSION_MAJOR(version):
    return (c_int(version, "version") >> 8) & 0xFF


def D3DSHADER_VERSION_MINOR(version):
    return c_int(version, "version") & 0xFF


def D3DPS_END():
    """The end token of a shader's bytecode."""
    return lib.D3DSIO_END


def D3DVS_END():
    return lib.D3DSIO_END


def D3DSHADER_COMMENT(size):
    """The comment token announcing `size` DWORDs of comment data."""
    return ((c_int(size, "size") << lib.D3DSI_COMMENTSIZE_SHIFT) & lib.D3DSI_COMMENTSIZE_MASK) | lib.D3DSIO_COMMENT


def MAKE_D3DHRESULT(code):
    return 0x88760000 | (c_int(code, "code") & 0xFFFF)


def FtoDW(f):
    """A float as the DWORD holding its bits (the textbooks' FtoDw), for float render states."""
    return float32_bits(f, "f")


FtoDw = FtoDW

__all__ = sorted(CONSTANTS) + [
    "TRUE", "FALSE", "NULL", "D3DCOLOR_ARGB", "D3DCOLOR_RGBA", "D3DCOLOR_XRGB", "D3DCOLOR_XYUV",
    "D3DCOLOR_AYUV", "D3DCOLOR_COLORVALUE", "D3DTS_WORLDMATRIX", "D3DFVF_TEXCOORDSIZE1",
    "D3DFVF_TEXCOORDSIZE2", "D3DFVF_TEXCOORDSIZE3", "D3DFVF_TEXCOORDSIZE4", "D3DVS_VERSION",
    "D3DPS_VERSION", "D3DSHADER_VERSION_MAJOR", "D3DSHADER_VERSION_MINOR", "MAKE_D3DHRESULT",
    "D3DPS_END", "D3DVS_END", "D3DSHADER_COMMENT",
    "FtoDW", "FtoDw",
]
