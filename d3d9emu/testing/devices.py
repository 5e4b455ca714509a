"""Headless devices made in one call, and their frames read back."""
from .._ffi import lib
from ..direct3d9 import Direct3DCreate9
from ..types import D3DPRESENT_PARAMETERS


def make_device(width=64, height=64, fmt=lib.D3DFMT_A8R8G8B8, depth=lib.D3DFMT_D24S8,
                devtype=lib.D3DDEVTYPE_HAL, threads=None,
                flags=lib.D3DCREATE_HARDWARE_VERTEXPROCESSING):
    """A windowed device of width x height with one back buffer of format ``fmt`` (DISCARD
    swap effect) and an automatic depth-stencil surface of format ``depth`` (None: none, and
    ZENABLE starts FALSE). ``devtype``: D3DDEVTYPE_HAL (the C rasterizer) or D3DDEVTYPE_REF
    (the float64 reference device). ``threads``: the rasterizer thread count (dev.set_threads;
    None keeps the default, D3D9EMU_THREADS or automatic)."""
    d3d = Direct3DCreate9(lib.D3D_SDK_VERSION)
    pp = D3DPRESENT_PARAMETERS()
    pp.BackBufferWidth, pp.BackBufferHeight, pp.BackBufferFormat = width, height, fmt
    pp.BackBufferCount = 1
    pp.SwapEffect = lib.D3DSWAPEFFECT_DISCARD
    pp.Windowed = True
    pp.EnableAutoDepthStencil = depth is not None
    pp.AutoDepthStencilFormat = depth if depth is not None else lib.D3DFMT_UNKNOWN
    dev = d3d.CreateDevice(lib.D3DADAPTER_DEFAULT, devtype, None, flags, pp)
    if threads is not None:
        dev.set_threads(threads)
    return dev


def frame(dev):
    """The device's back buffer as an (H, W, 4) uint8 RGBA copy."""
    return dev.GetBackBuffer(0, 0, lib.D3DBACKBUFFER_TYPE_MONO).to_rgba()


def locked_surfaces(dev):
    """The device's own surfaces (back buffers, automatic depth-stencil) that are locked."""
    own = list(dev._back_buffers) + ([dev._auto_depth] if dev._auto_depth is not None else [])
    return [s for s in own if s._locked]


_HAL_RUNS_SHADERS = []


def hal_runs_shaders():
    """Whether the C device (D3DDEVTYPE_HAL) draws with shaders bound (its shader VM is
    integrated): a 4x4 device tries one triangle with a ps_2_0 shader, once per process."""
    if not _HAL_RUNS_SHADERS:
        import numpy as np
        from ..hresult import D3DError
        dev = make_device(4, 4)
        dev.SetFVF(lib.D3DFVF_XYZ)
        ps = dev.CreatePixelShader([0xFFFF0200, 0x0000FFFF])
        dev.SetPixelShader(ps)
        try:
            dev.DrawPrimitiveUP(lib.D3DPT_TRIANGLELIST, 1, np.zeros(9, np.float32), 12)
            _HAL_RUNS_SHADERS.append(True)
        except D3DError:
            _HAL_RUNS_SHADERS.append(False)
        dev.SetPixelShader(None)
        ps.Release()
        dev.Release()
    return _HAL_RUNS_SHADERS[0]


_HAL_SAMPLES_TEXTURES = []


def hal_samples_textures():
    """Whether the C device (D3DDEVTYPE_HAL) draws with textures (docs/behaviour.md §13): a 4x4
    device tries one triangle through texture stage 0's default MODULATE, once per process."""
    if not _HAL_SAMPLES_TEXTURES:
        import numpy as np
        from ..hresult import D3DError
        dev = make_device(4, 4)
        tex = dev.CreateTexture(1, 1, 1, 0, lib.D3DFMT_A8R8G8B8, lib.D3DPOOL_MANAGED, None)
        dev.SetTexture(0, tex)
        dev.SetFVF(lib.D3DFVF_XYZ | lib.D3DFVF_TEX1)
        try:
            dev.DrawPrimitiveUP(lib.D3DPT_TRIANGLELIST, 1, np.zeros(15, np.float32), 20)
            _HAL_SAMPLES_TEXTURES.append(True)
        except D3DError:
            _HAL_SAMPLES_TEXTURES.append(False)
        dev.SetTexture(0, None)
        tex.Release()
        dev.Release()
    return _HAL_SAMPLES_TEXTURES[0]
