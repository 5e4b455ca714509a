"""The device side of shaders: IDirect3DVertexShader9 / IDirect3DPixelShader9, the constant
register files a device owns, and what a draw reads from them.

Backends (the reference device today, the C VM at its integration) read shaders through three
objects, all built here and owned by the device (``device._shaders``, a :class:`ShaderBindings`):

- ``bindings.vs`` / ``bindings.ps``: the bound shader objects or None (fixed function). Each
  has ``.program`` (the decoded, validated :class:`~d3d9emu.shader.model.Program`) and ``.info``
  (a :class:`ProgramInfo`: the constants the program reads and defines, computed once at
  creation).
- ``bindings.vs_consts`` / ``bindings.ps_consts``: :class:`ConstantFile` objects, numpy arrays
  ``f`` (N, 4) float32, ``i`` (M, 4) int32, ``b`` (K,) int32, written in place by the
  Set*ShaderConstant* calls; ``serial`` grows on every write, so a backend can cache what it
  derived from them.
- ``bindings.software``: whether the device processes vertices in software now (a
  software-vertex-processing device, or a mixed one after SetSoftwareVertexProcessing(TRUE)).

``bindings.vs_constants()`` / ``ps_constants()`` give the constants one draw reads as a
:class:`ConstantSnapshot` (copies, with the program's def/defi/defb values in place, the float
file cut to the registers the current vertex-processing mode has): what an executor indexes.
``info.float_reads`` (sorted register numbers, or None when relative addressing can reach any)
says which float registers the program can read, for a backend that copies only those.
"""
import ctypes
import struct

import numpy as np

from .._ffi import lib
from ..hresult import D3DError, invalid_call
from ..resource import Unknown
from .decode import as_tokens
from .validate import (MATRIX_OPS, PS_BOOL, PS_FLOAT, PS_INT, VS_HW_BOOL, VS_HW_FLOAT, VS_HW_INT, VS_SW_BOOL,
                       VS_SW_FLOAT, VS_SW_INT, Limits, load)

R = lib



class ConstantFile:
    """One shader type's constant registers: ``f`` (nf, 4) float32, ``i`` (ni, 4) int32,
    ``b`` (nb,) int32 (the BOOLs as set), all zero at creation, and ``serial``, increased by
    every write."""

    def __init__(self, nf, ni, nb):
        self.f = np.zeros((nf, 4), np.float32)
        self.i = np.zeros((ni, 4), np.int32)
        self.b = np.zeros(nb, np.int32)
        self.serial = 0

    def reset(self):
        self.f[...] = 0
        self.i[...] = 0
        self.b[...] = 0
        self.serial += 1


class ConstantSnapshot:
    """The constants one invocation of a program reads: ``f`` (n, 4) float32 (n = the float
    registers of the current vertex-processing mode: relative reads beyond it read 0, rule
    R20 of docs/shader-arithmetic.md), ``i`` (m, 4) int32, ``b`` (k,) bool, with the program's
    def/defi/defb values written over the device's."""

    def __init__(self, f, i, b):
        self.f, self.i, self.b = f, i, b


class ProgramInfo:
    """What a program reads and defines, found once at creation.

    ``float_reads``: sorted float register numbers read without relative addressing (matrix
    rows included), or None if some read is relative (any register may be read);
    ``int_reads`` / ``bool_reads``: the i# / b# registers flow control reads; ``defs_f``
    {register: (4,) float32 from the def's bits}, ``defs_i`` {register: (4,) int32},
    ``defs_b`` {register: bool}; ``max_float`` / ``max_int`` / ``max_bool``: the highest
    register number named at all (read or defined), -1 for none."""

    def __init__(self, program):
        reads_f, reads_i, reads_b = set(), set(), set()
        relative = False
        self.defs_f, self.defs_i, self.defs_b = {}, {}, {}
        for ins in program.instructions:
            op = ins.opcode
            if op == R.D3DSIO_DEF:
                self.defs_f[ins.dst.index] = np.frombuffer(struct.pack("<4I", *ins.raw_values), np.float32).copy()
                continue
            if op == R.D3DSIO_DEFI:
                self.defs_i[ins.dst.index] = np.array(ins.values, np.int32)
                continue
            if op == R.D3DSIO_DEFB:
                self.defs_b[ins.dst.index] = bool(ins.values[0])
                continue
            for k, s in enumerate(ins.srcs):
                if s.reg_type == R.D3DSPR_CONST:
                    if s.rel is not None:
                        relative = True
                        continue
                    rows = MATRIX_OPS[op][0] if (op in MATRIX_OPS and k == 1) else 1
                    reads_f.update(range(s.index, s.index + rows))
                elif s.reg_type == R.D3DSPR_CONSTINT:
                    reads_i.add(s.index)
                elif s.reg_type == R.D3DSPR_CONSTBOOL:
                    reads_b.add(s.index)
        self.float_reads = None if relative else tuple(sorted(reads_f))
        self.int_reads = tuple(sorted(reads_i))
        self.bool_reads = tuple(sorted(reads_b))
        self.max_float = max(reads_f | set(self.defs_f), default=-1)
        self.max_int = max(reads_i | set(self.defs_i), default=-1)
        self.max_bool = max(reads_b | set(self.defs_b), default=-1)

    def needs_software(self):
        """Whether the program names vertex constants beyond the hardware files (a shader for
        software vertex processing)."""
        return self.max_float >= VS_HW_FLOAT or self.max_int >= VS_HW_INT or self.max_bool >= VS_HW_BOOL


def snapshot(info, consts, nf):
    """The ConstantSnapshot of a program (ProgramInfo) over a ConstantFile, with nf float
    registers."""
    f = consts.f[:nf].copy()
    for k, v in info.defs_f.items():
        if k < nf:
            f[k] = v
    i = consts.i.copy()
    for k, v in info.defs_i.items():
        i[k] = v
    b = consts.b != 0
    for k, v in info.defs_b.items():
        b[k] = v
    return ConstantSnapshot(f, i, b)


class _Shader(Unknown):
    """Common part of the two shader interfaces. A shader holds a reference on its device
    (Wine device.c test_refcount: CreateVertexShader / CreatePixelShader add one, the shader's
    last Release takes it back)."""
    _kind = ""

    def __init__(self, device, program, tokens):
        super().__init__()
        self._device = device
        self.program = program
        self.info = ProgramInfo(program)
        self._bytes = struct.pack("<%dI" % program.size_tokens, *tokens[:program.size_tokens])
        device.AddRef()

    def _destroy(self):
        if not self._device.released:
            # a queued or deferred draw of the C device may still run this shader's program
            self._device._finish_draws()
            self._device.Release()

    def _revive(self):
        """GetVertexShader / GetPixelShader of a bound shader whose count reached 0: the device
        still holds it (its private reference), and the new public reference brings the device
        reference back, as Wine's d3d9 shader AddRef does."""
        if self._refs <= 0:
            self._refs = 0
            self._device.AddRef()
        self._refs += 1

    def GetFunction(self):
        """The shader's token stream as bytes, version token to end token (C:
        GetFunction(pData, pSizeOfData); the size is ``len()`` of the result)."""
        self._check_alive()
        return self._bytes

    def GetDevice(self):
        self._check_alive()
        self._device.AddRef()
        return self._device

    @property
    def version(self):
        return self.program.version


class IDirect3DVertexShader9(_Shader):
    _interface = "IDirect3DVertexShader9"
    _kind = "vs"


class IDirect3DPixelShader9(_Shader):
    _interface = "IDirect3DPixelShader9"
    _kind = "ps"


def create_shader(device, kind, pFunction, limits):
    """CreateVertexShader / CreatePixelShader: decode and validate (D3DError for bad bytecode,
    TypeError for what is not bytecode) and wrap."""
    name = "CreateVertexShader" if kind == "vs" else "CreatePixelShader"
    if pFunction is None:
        raise invalid_call("%s: pFunction is NULL" % name)
    tokens = as_tokens(pFunction)
    program = load(tokens, limits)
    if program.version.kind != kind:
        raise invalid_call("%s needs a %s_* token stream, not %s" % (name, kind, program.version))
    cls = IDirect3DVertexShader9 if kind == "vs" else IDirect3DPixelShader9
    return cls(device, program, tokens)


# ---------------------------------------------------------------- constant data
def _raw(data):
    """The bytes of a buffer-like argument that is raw memory (bytes, bytearray, memoryview,
    a ctypes object, a list of ctypes structures), or None for anything else."""
    if isinstance(data, (bytes, bytearray, memoryview)):
        return memoryview(data).cast("B")
    if isinstance(data, (ctypes.Structure, ctypes.Array, ctypes.Union)):
        return memoryview(data).cast("B")
    if isinstance(data, (list, tuple)) and data and all(isinstance(x, ctypes.Structure) for x in data):
        return memoryview(b"".join(bytes(memoryview(x).cast("B")) for x in data))
    return None


def constant_values(data, n, dtype, what):
    """The first n values of constant data as a numpy array of dtype (float32 or int32).
    Raw memory is read as the C call would read it (little-endian 32-bit values); numpy arrays
    and Python sequences are converted by value. Too few values: D3DERR_INVALIDCALL."""
    if data is None:
        if n == 0:
            return np.zeros(0, dtype)
        raise invalid_call("%s: pConstantData is NULL" % what)
    raw = _raw(data)
    if raw is not None:
        if len(raw) < 4 * n:
            raise invalid_call("%s: the data holds %d bytes; %d values need %d" % (what, len(raw), n, 4 * n))
        return np.frombuffer(raw[:4 * n], dtype).copy()
    try:
        arr = np.asarray(data)
    except (TypeError, ValueError):
        raise TypeError("%s: the constant data must be numbers or a buffer, not %s" % (what, type(data).__name__)) \
            from None
    if arr.dtype == object or arr.dtype.kind not in "biuf":
        raise TypeError("%s: the constant data must be numbers or a buffer (got %s)" % (what, arr.dtype))
    flat = arr.reshape(-1)
    if len(flat) < n:
        raise invalid_call("%s: the data holds %d values; the call needs %d" % (what, len(flat), n))
    flat = flat[:n]
    if dtype == np.float32:
        with np.errstate(over="ignore"):
            return flat.astype(np.float32)
    if flat.dtype.kind == "f":
        if not np.all(np.isfinite(flat)) or np.any(flat != np.floor(flat)):
            raise TypeError("%s: integer constants need whole numbers" % what)
    wide = flat.astype(np.int64)
    if np.any(wide < -2 ** 31) or np.any(wide >= 2 ** 32):
        raise invalid_call("%s: a value does not fit 32 bits" % what)
    return wide.astype(np.uint32).view(np.int32) if np.any(wide >= 2 ** 31) else wide.astype(np.int32)


def _check_range(what, start, count, size):
    for name, v in (("StartRegister", start), ("count", count)):
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)):
            raise TypeError("%s: %s must be an int, not %s" % (what, name, type(v).__name__))
    start, count = int(start), int(count)
    # Wine device.c test_vertex_shader_constant / test_pixel_shader_constant (on Windows): any
    # register past the file, and a negative start (a huge UINT), is D3DERR_INVALIDCALL
    if start < 0 or count < 0 or start + count > size:
        raise invalid_call("%s: registers %d..%d are outside the %d the device has" % (
            what, start, start + count - 1, size))
    return start, count


class ShaderBindings:
    """The shader state of a device: the bound shaders and both constant files (see the module
    docstring)."""

    def __init__(self, device_flags):
        self.device_software = bool(device_flags & (R.D3DCREATE_SOFTWARE_VERTEXPROCESSING |
                                                    R.D3DCREATE_MIXED_VERTEXPROCESSING))
        if self.device_software:
            self.vs_consts = ConstantFile(VS_SW_FLOAT, VS_SW_INT, VS_SW_BOOL)
            self.limits = Limits.software()
        else:
            self.vs_consts = ConstantFile(VS_HW_FLOAT, VS_HW_INT, VS_HW_BOOL)
            self.limits = Limits()
        self.ps_consts = ConstantFile(PS_FLOAT, PS_INT, PS_BOOL)
        self.vs = None
        self.ps = None
        self.software = bool(device_flags & R.D3DCREATE_SOFTWARE_VERTEXPROCESSING)

    def reset(self):
        self.vs = None
        self.ps = None
        self.vs_consts.reset()
        self.ps_consts.reset()

    # --- constants
    def file(self, kind):
        return self.vs_consts if kind == "vs" else self.ps_consts

    def set_f(self, kind, what, start, data, count):
        c = self.file(kind)
        start, count = _check_range(what, start, count, len(c.f))
        c.f[start:start + count] = constant_values(data, 4 * count, np.float32, what).reshape(count, 4)
        c.serial += 1

    def get_f(self, kind, what, start, count):
        c = self.file(kind)
        start, count = _check_range(what, start, count, len(c.f))
        return c.f[start:start + count].reshape(-1).copy()

    def set_i(self, kind, what, start, data, count):
        c = self.file(kind)
        start, count = _check_range(what, start, count, len(c.i))
        c.i[start:start + count] = constant_values(data, 4 * count, np.int32, what).reshape(count, 4)
        c.serial += 1

    def get_i(self, kind, what, start, count):
        c = self.file(kind)
        start, count = _check_range(what, start, count, len(c.i))
        return c.i[start:start + count].reshape(-1).copy()

    def set_b(self, kind, what, start, data, count):
        c = self.file(kind)
        start, count = _check_range(what, start, count, len(c.b))
        c.b[start:start + count] = constant_values(data, count, np.int32, what)
        c.serial += 1

    def get_b(self, kind, what, start, count):
        c = self.file(kind)
        start, count = _check_range(what, start, count, len(c.b))
        return c.b[start:start + count].copy()

    # --- what a draw reads
    def vs_float_count(self):
        """Float registers a vertex shader reads now: 8192 in software vertex processing, 256
        otherwise (a mixed device in hardware mode reads only the hardware file, Wine
        visual.c test_mvp_software_vertex_shaders)."""
        return VS_SW_FLOAT if (self.software and self.device_software) else VS_HW_FLOAT

    def vs_constants(self):
        return snapshot(self.vs.info, self.vs_consts, self.vs_float_count())

    def ps_constants(self):
        return snapshot(self.ps.info, self.ps_consts, PS_FLOAT)

    def check_draw(self):
        """Raise if the bound vertex shader cannot run in the current mode: a shader that names
        software-only constants, on a mixed device in hardware mode (Wine visual.c
        test_mvp_software_vertex_shaders: such a draw is D3DERR_INVALIDCALL on Windows)."""
        vs = self.vs
        if vs is not None and not (self.software and self.device_software) and vs.info.needs_software():
            raise D3DError(R.D3DERR_INVALIDCALL, "the vertex shader uses constants beyond the hardware "
                           "register files (c%d, i%d, b%d are the last ones); it runs only with "
                           "SetSoftwareVertexProcessing(TRUE)" % (VS_HW_FLOAT - 1, VS_HW_INT - 1, VS_HW_BOOL - 1))
