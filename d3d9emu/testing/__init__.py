"""Helpers for programs that test or measure d3d9emu: the project's tests, d3d9emu.compare
and bench/ all make their devices and read their frames through here.

    from d3d9emu.testing import assert_frame_matches, frame, make_device
    dev = make_device(64, 64)                                   # HAL, A8R8G8B8, D24S8
    hal_runs_shaders()                                          # the C device draws with shaders?
    hal_samples_textures()                                      # ... and samples textures?
    dev = make_device(800, 600, D3DFMT_X8R8G8B8, devtype=D3DDEVTYPE_REF, threads=1)
    rgba = frame(dev)                                           # (H, W, 4) uint8 copy
    assert_frame_matches(dev, "goldens/scene.png", tol=2)       # against a stored PNG

The pytest side is ``d3d9emu.testing.plugin``, loaded by pytest wherever d3d9emu is installed
(a pytest11 entry point; a conftest may also name it in ``pytest_plugins``): a ``device``
fixture and a ``make_device`` fixture on the test's device type, parametrised over HAL and
REF, the ``hal_only`` / ``ref_only`` markers, and the ``assert_frame`` fixture with the
``--d3d9emu-update-goldens`` and ``--d3d9emu-diff-dir`` options.

Layout: ``devices`` (creating devices, reading frames), ``golden`` (golden-image comparison),
``plugin`` (pytest).
"""
from .devices import frame, hal_runs_shaders, hal_samples_textures, locked_surfaces, make_device  # noqa: F401
from .golden import FrameMismatch, assert_frame_matches  # noqa: F401

__all__ = ["FrameMismatch", "assert_frame_matches", "frame", "hal_runs_shaders", "hal_samples_textures",
           "locked_surfaces", "make_device"]
