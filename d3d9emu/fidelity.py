"""Nothing silent: what d3d9emu does with a call whose effect it does not model, and strict mode.

d3d9emu either implements a state or says so. When a draw relies on a state d3d9emu stores but
does not emulate (the table in csrc/render_states.h: IGNORED), or when a call takes one of
d3d9emu's documented leniencies, the device *reports* it:

* default mode: a ``D3D9EmuWarning`` (Python ``warnings``), once per device and kind of report;
* strict mode (``D3D9EMU_STRICT=1`` in the environment, or ``dev.set_options(strict=True)``):
  a ``D3DError`` - D3DERR_INVALIDCALL where Windows itself fails the call, D3DERR_NOTAVAILABLE
  where Windows would draw something d3d9emu cannot.

docs/behaviour.md §14 lists every report and leniency.
"""
import os
import warnings

from ._ffi import lib
from .hresult import D3DError


class D3D9EmuWarning(UserWarning):
    """d3d9emu accepted a call, and the frame may differ from what Windows draws (or Windows
    would have refused the call): the message says which state or rule, and what d3d9emu did."""


def strict_from_environment():
    """Whether D3D9EMU_STRICT asks new devices for strict mode ("1", "true", "yes")."""
    return os.environ.get("D3D9EMU_STRICT", "").strip().lower() in ("1", "true", "yes", "on")


def report(device, key, message, hr=lib.D3DERR_INVALIDCALL):
    """Report ``message`` for ``device``: raise D3DError(hr) in strict mode, else warn once per
    device for ``key``."""
    if device._strict:
        raise D3DError(hr, message + " (strict mode)")
    if key in device._reported:
        return
    device._reported.add(key)
    warnings.warn(message, D3D9EmuWarning, stacklevel=4)


def lenient(device, key, message):
    """A call Windows refuses and d3d9emu's default mode allows on purpose (the docs list each):
    INVALIDCALL in strict mode, nothing in the default mode."""
    if device._strict:
        raise D3DError(lib.D3DERR_INVALIDCALL, message + " (strict mode; the default mode allows it)")


def notice(device, key, message):
    """A call Windows accepts and whose frame d3d9emu may draw differently (nothing, where
    Windows reads undefined data): a D3D9EmuWarning once per device and key, in both modes."""
    if key in device._reported:
        return
    device._reported.add(key)
    warnings.warn(message, D3D9EmuWarning, stacklevel=4)
