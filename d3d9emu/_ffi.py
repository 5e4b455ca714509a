"""The compiled C core: ffi and lib of d3d9emu._native."""
from ._native import ffi, lib  # noqa: F401
