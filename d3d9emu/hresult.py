"""HRESULTs as Python: D3DError, HR, SUCCEEDED, FAILED.

A failing D3D9 call raises D3DError; ``err.hr`` is the HRESULT (as the unsigned 32-bit value
the SDK headers print, e.g. 0x8876086C) and the message names the rule that was broken.
"""
import operator

from ._ffi import lib

_NAMES = {}
for _prefixes in (("D3DERR_", "D3DXERR_", "E_"), ("DIERR_",)):   # DirectInput names where no other fits
    for _name in dir(lib):
        if _name.startswith(_prefixes):
            _NAMES.setdefault(getattr(lib, _name) & 0xFFFFFFFF, _name)


def hresult_name(hr):
    """The SDK name of an HRESULT value, or its hex spelling."""
    hr &= 0xFFFFFFFF
    if hr == 0:
        return "D3D_OK"
    return _NAMES.get(hr, "0x%08X" % hr)


class D3DError(Exception):
    """A D3D9 call failed. ``hr`` is the HRESULT; the message says which rule was broken."""

    def __init__(self, hr, message=""):
        self.hr = hr & 0xFFFFFFFF
        self.message = message
        super().__init__("%s: %s" % (hresult_name(self.hr), message) if message else hresult_name(self.hr))


def SUCCEEDED(hr):
    """True for a success HRESULT (the sign bit clear), signed or unsigned spelling."""
    try:
        return (operator.index(hr) & 0x80000000) == 0
    except TypeError:
        raise TypeError("hr must be an HRESULT (an int), not %s" % type(hr).__name__) from None


def FAILED(hr):
    """True for a failure HRESULT."""
    return not SUCCEEDED(hr)


def HR(x):
    """The textbooks' HR() macro: returns x. Failures already raised D3DError; an int HRESULT
    that is a failure raises it here too."""
    if isinstance(x, int) and not isinstance(x, bool) and FAILED(x):
        raise D3DError(x, "HR() was given a failure code")
    return x


def invalid_call(message):
    """The D3DError for a call the D3D9 debug runtime would reject."""
    return D3DError(lib.D3DERR_INVALIDCALL, message)
