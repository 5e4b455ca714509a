"""The compiled C core: ffi and lib of d3d9emu._native."""
try:
    from ._native import ffi, lib  # noqa: F401
except ImportError as _e:          # the source folder, without its build
    import os as _os
    _here = _os.path.dirname(_os.path.abspath(__file__))
    raise ImportError(
        "d3d9emu's C rasterizer (d3d9emu._native) is not built in %s. This is the source folder: "
        "build it in place with `python -m pip install -e .` (or `python setup.py build_ext --inplace`) "
        "here, or run from another folder to use an installed d3d9emu. (%s)" % (_here, _e)) from _e
