"""d3d9emu: the Direct3D 9 device in Python, drawing into a C software rasterizer.

Everything a port of textbook D3D9 code needs comes from one import::

    from d3d9emu import *
"""
from .constants import *  # noqa: F401,F403
from .constants import __all__ as _constants_all
from .hresult import D3DError, FAILED, HR, SUCCEEDED
from .types import *  # noqa: F401,F403
from .types import __all__ as _types_all

__all__ = list(_constants_all) + list(_types_all) + ["D3DError", "FAILED", "HR", "SUCCEEDED"]
