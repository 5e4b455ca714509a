"""d3d9emu: the Direct3D 9 device in Python, drawing into a C software rasterizer.

Everything a port of textbook D3D9 code needs comes from one import::

    from d3d9emu import *
"""
from ._version import __version__  # noqa: F401
from .constants import *  # noqa: F401,F403
from .constants import __all__ as _constants_all
from .hresult import D3DError, FAILED, HR, SUCCEEDED
from .fidelity import D3D9EmuWarning
from .types import *  # noqa: F401,F403
from .types import __all__ as _types_all
from .direct3d9 import Direct3DCreate9, IDirect3D9
from .device import IDirect3DDevice9
from .buffers import IDirect3DIndexBuffer9, IDirect3DVertexBuffer9
from .surface import IDirect3DSurface9
from .vertexdecl import IDirect3DVertexDeclaration9
from .stateblock import IDirect3DStateBlock9
from .shader.objects import IDirect3DPixelShader9, IDirect3DVertexShader9
from .d3dx import *  # noqa: F401,F403
from .d3dx import __all__ as _d3dx_all
from .dinput import *  # noqa: F401,F403
from .dinput import __all__ as _dinput_all

__all__ = (list(_constants_all) + list(_types_all) + list(_d3dx_all) + list(_dinput_all) + [
    "D3DError", "FAILED", "HR", "SUCCEEDED", "Direct3DCreate9", "IDirect3D9", "IDirect3DDevice9",
    "IDirect3DIndexBuffer9", "IDirect3DVertexBuffer9", "IDirect3DSurface9", "IDirect3DVertexDeclaration9",
    "IDirect3DStateBlock9",
])
__all__ += ["IDirect3DVertexShader9", "IDirect3DPixelShader9", "D3D9EmuWarning"]
from .texture import IDirect3DBaseTexture9, IDirect3DCubeTexture9, IDirect3DTexture9
__all__ += ["IDirect3DBaseTexture9", "IDirect3DTexture9", "IDirect3DCubeTexture9"]


def _attach_help():
    """help() of every public method and function starts with its D3D9 prototype and its Python
    form (d3d9emu/_help.py)."""
    from . import _help
    from .device import _MultithreadedDevice
    objects = []
    for name in __all__:
        obj = globals()[name]
        if isinstance(obj, type) and not issubclass(obj, BaseException):
            for klass in obj.__mro__:
                if klass is object:
                    continue
                for m, f in vars(klass).items():
                    if not m.startswith("_") and (callable(f) or isinstance(f, classmethod)) and \
                            not isinstance(f, type):
                        objects.append((name, m, getattr(f, "__func__", f)))
        elif callable(obj) and not isinstance(obj, type):
            objects.append(("", name, obj))
    _help.attach(objects, [n for n in __all__ if isinstance(globals()[n], type)])
    for m, f in vars(_MultithreadedDevice).items():
        if hasattr(f, "__wrapped__"):
            f.__doc__ = f.__wrapped__.__doc__


_attach_help()
