"""IUnknown reference counting shared by every interface.

Counts are kept for fidelity (Release returns the new count, as COM does). Memory belongs to
Python; when the count reaches zero the object is marked released and any further use raises
D3DError, while views the program still holds stay valid (nothing is freed under them).
"""
from .hresult import invalid_call


class Unknown:
    _interface = "IUnknown"

    def __init__(self):
        self._refs = 1

    def AddRef(self):
        self._check_alive()
        self._refs += 1
        return self._refs

    def Release(self):
        self._check_alive()
        self._refs -= 1
        if self._refs == 0:
            self._destroy()
        return self._refs

    def QueryInterface(self, riid=None):
        self._check_alive()
        self._refs += 1
        return self

    @property
    def released(self):
        return self._refs <= 0

    def _check_alive(self):
        if self._refs <= 0:
            raise invalid_call("use of a released %s" % self._interface)

    def _destroy(self):
        """Called when the count reaches zero."""
