"""D3DX: the Direct3D 9 extensions (math, colour; meshes, images and effects as they land)."""
from .math import *  # noqa: F401,F403
from .math import __all__ as _math_all

__all__ = list(_math_all)
