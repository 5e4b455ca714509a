"""ID3DXBuffer: a block of bytes (compiled shaders, error messages), and D3DXCreateBuffer."""
from .._ffi import lib
from ..hresult import D3DError


class ID3DXBuffer:
    """``GetBufferPointer()`` returns the bytes (a writable ``bytearray`` view of the buffer's
    memory, like the C pointer), ``GetBufferSize()`` their count. A shader buffer is accepted
    wherever bytecode is (CreateVertexShader, D3DXDisassembleShader ...); ``str(buf)`` of a
    message buffer is its text."""

    def __init__(self, data=b""):
        self._data = bytearray(data)

    def GetBufferPointer(self):
        return self._data

    def GetBufferSize(self):
        return len(self._data)

    def AddRef(self):
        return 1

    def Release(self):
        return 0

    def __bytes__(self):
        return bytes(self._data)

    def __len__(self):
        return len(self._data)

    def __str__(self):
        data = bytes(self._data)
        if data.endswith(b"\0"):
            try:
                text = data[:-1].decode("utf-8")
            except UnicodeDecodeError:
                return repr(self)
            if all(c >= " " or c in "\t\n\r" for c in text):
                return text  # a message buffer
        return repr(self)

    def __repr__(self):
        return "<ID3DXBuffer %d bytes>" % len(self._data)


def D3DXCreateBuffer(NumBytes):
    """A zero-filled buffer of NumBytes bytes (out-parameter returned)."""
    if isinstance(NumBytes, bool) or not isinstance(NumBytes, int) or NumBytes < 0:
        raise D3DError(lib.D3DERR_INVALIDCALL, "D3DXCreateBuffer: NumBytes must be a non-negative int")
    # as a resource (docs/reliability.md, Limits): E_OUTOFMEMORY beyond the limit or the machine
    if NumBytes > lib.D3D9EMU_MAX_RESOURCE_BYTES:
        raise D3DError(lib.E_OUTOFMEMORY, "D3DXCreateBuffer: %d bytes; a buffer is at most %d bytes "
                       "(D3D9EMU_MAX_RESOURCE_BYTES)" % (NumBytes, lib.D3D9EMU_MAX_RESOURCE_BYTES))
    try:
        return ID3DXBuffer(bytes(NumBytes))
    except MemoryError:
        raise D3DError(lib.E_OUTOFMEMORY, "D3DXCreateBuffer: %d bytes: out of memory" % NumBytes) from None


def text_buffer(text):
    """A message buffer as D3DX returns it: the text and a terminating NUL."""
    return ID3DXBuffer(text.encode("utf-8") + b"\0")
