"""The reference device (D3DDEVTYPE_REF): the pipeline in float64 numpy, written for reading."""


class RefBackend:
    """Placeholder until the reference pipeline lands: every draw is refused."""

    def __init__(self, device):
        self.device = device

    def draw(self, desc):
        from .._ffi import lib
        return lib.E_NOTIMPL

    def process_vertices(self, desc, count, out):
        from .._ffi import lib
        return lib.E_NOTIMPL
