"""Token stream -> :class:`~d3d9emu.shader.model.Program` (structure only; the version rules are
in :mod:`d3d9emu.shader.validate`).

``decode(tokens)`` accepts D3D9 bytecode as a sequence of ints, ``bytes``-like data (little
endian), a numpy integer array, a ctypes array of 32-bit integers or an ``ID3DXBuffer``. Malformed
streams (truncated, bad version, unknown opcodes, length fields that disagree with the operands,
parameter tokens without bit 31, reserved bits set, a missing end token, data after it) raise
``D3DError(D3DERR_INVALIDCALL)`` whose message names the token offset and the rule.

Token layout (SDK d3d9types.h): instruction token = opcode (bits 0-15), opcode-specific control
(16-23: comparison, texld project/bias), length in tokens (24-27, shader model 2+ only),
predicated (28), co-issue (30), bit 31 clear. Parameter tokens have bit 31 set; register type in
bits 28-30 and 11-12, number in 0-10, relative addressing in bit 13 (then an address token follows
in shader model 2+; vs_1_x means a0.x); source: swizzle 16-23, modifier 24-27; destination: write
mask 16-19, modifiers 20-23, shift 24-27.
"""
import ctypes
import struct

from .._ffi import lib
from ..hresult import D3DError
from . import opcodes
from .model import Comment, Dcl, Dst, Instruction, Program, RelAddr, Src, Version

R = lib

SUPPORTED = {
    "vs": ((1, 1), (2, 0), (2, 1), (3, 0)),
    "ps": ((1, 1), (1, 2), (1, 3), (1, 4), (2, 0), (2, 1), (3, 0)),
}

_CONST_BANKS = {R.D3DSPR_CONST: 0, R.D3DSPR_CONST2: 2048, R.D3DSPR_CONST3: 4096, R.D3DSPR_CONST4: 6144}


def bytecode_error(offset, rule, token=None):
    if token is None:
        return D3DError(R.D3DERR_INVALIDCALL, "shader bytecode, token %d: %s" % (offset, rule))
    return D3DError(R.D3DERR_INVALIDCALL, "shader bytecode, token %d (0x%08X): %s" % (offset, token, rule))


def as_tokens(data):
    """The DWORDs of a shader as a tuple of Python ints; TypeError for what is not bytecode."""
    if data is None or (type(data) is int and data == 0):
        raise D3DError(R.D3DERR_INVALIDCALL, "the shader bytecode pointer (pFunction) is NULL")
    if hasattr(data, "GetBufferPointer") and hasattr(data, "GetBufferSize"):
        data = data.GetBufferPointer()
    if isinstance(data, (bytes, bytearray, memoryview)):
        raw = bytes(data)
        if len(raw) % 4:
            raise D3DError(R.D3DERR_INVALIDCALL,
                           "shader bytecode is %d bytes, not a whole number of DWORDs" % len(raw))
        return struct.unpack("<%dI" % (len(raw) // 4), raw)
    if isinstance(data, ctypes.Array):
        if ctypes.sizeof(data._type_) != 4 or not issubclass(data._type_, (ctypes.c_uint32, ctypes.c_int32)):
            raise TypeError("shader bytecode as a ctypes array needs 32-bit integer elements (DWORD)")
        return tuple(int(v) & 0xFFFFFFFF for v in data)
    try:
        import numpy as np
    except ImportError:  # pragma: no cover - numpy is a dependency
        np = None
    if np is not None and isinstance(data, np.ndarray):
        if data.dtype.kind not in "ui" or data.dtype.itemsize != 4:
            raise TypeError("shader bytecode as a numpy array needs dtype uint32 (got %s)" % data.dtype)
        return tuple(int(v) for v in data.reshape(-1).view(np.uint32))
    if isinstance(data, (str,)) or not hasattr(data, "__iter__"):
        raise TypeError("shader bytecode must be DWORDs: a sequence of ints, bytes, a numpy uint32 "
                        "array, a ctypes DWORD array or an ID3DXBuffer (got %s)" % type(data).__name__)
    out = []
    for n, v in enumerate(data):
        if isinstance(v, bool) or not hasattr(v, "__index__"):
            raise TypeError("shader bytecode element %d is %s, not an int" % (n, type(v).__name__))
        v = v.__index__()
        if not 0 <= v <= 0xFFFFFFFF:
            raise D3DError(R.D3DERR_INVALIDCALL, "shader bytecode element %d (%d) is not a DWORD" % (n, v))
        out.append(v)
    return tuple(out)


def version_of(token):
    """The Version a version token names, or None."""
    kind = {0xFFFE: "vs", 0xFFFF: "ps"}.get(token >> 16)
    if kind is None:
        return None
    return Version(kind, (token >> 8) & 0xFF, token & 0xFF)


def shader_size(tokens):
    """Tokens up to and including the end token (D3DXGetShaderSize counts these), skipping comment
    bodies; raises D3DError when there is no end token."""
    n = 1
    while n < len(tokens):
        t = tokens[n]
        if t & 0xFFFF == R.D3DSIO_COMMENT and not t & 0x80000000:
            n += 1 + ((t >> 16) & 0x7FFF)
            continue
        if t == R.D3DSIO_END:
            return n + 1
        n += 1
    raise bytecode_error(len(tokens), "no end token (D3DSIO_END, 0x0000FFFF)")


def decode(data):
    """Decode a token stream into a Program (structure checked, version rules not)."""
    return _Decoder(as_tokens(data)).run()


class _Decoder:
    def __init__(self, tokens):
        self.t = tokens
        self.pos = 0

    def fail(self, rule, at=None):
        at = self.pos if at is None else at
        tok = self.t[at] if 0 <= at < len(self.t) else None
        return bytecode_error(at, rule, tok)

    def take(self, what):
        if self.pos >= len(self.t):
            raise bytecode_error(self.pos, "the stream ends inside an instruction (expected %s)" % what)
        v = self.t[self.pos]
        self.pos += 1
        return v

    # --- operands ---------------------------------------------------------------------------
    @staticmethod
    def reg_type_of(tok):
        return ((tok & R.D3DSP_REGTYPE_MASK) >> R.D3DSP_REGTYPE_SHIFT) | \
            ((tok & R.D3DSP_REGTYPE_MASK2) >> R.D3DSP_REGTYPE_SHIFT2)

    def reg_of(self, tok, at):
        t = self.reg_type_of(tok)
        if t > R.D3DSPR_PREDICATE:
            raise self.fail("unknown register type %d" % t, at)
        num = tok & R.D3DSP_REGNUM_MASK
        if t in _CONST_BANKS:
            return R.D3DSPR_CONST, num + _CONST_BANKS[t]
        return t, num

    def param(self, what):
        at = self.pos
        tok = self.take(what)
        if not tok & 0x80000000:
            raise self.fail("%s: a parameter token must have bit 31 set" % what, at)
        if tok & 0x0000C000:
            raise self.fail("%s: reserved bits 14-15 are set" % what, at)
        return at, tok

    def rel_addr(self, what, at_operand):
        if self.version.major < 2:
            if not self.version.is_vs:
                raise self.fail("%s: ps_1_x has no relative addressing" % what, at_operand)
            return RelAddr(R.D3DSPR_ADDR, 0, (0, 0, 0, 0))
        at, tok = self.param(what + " address register")
        rt, num = self.reg_of(tok, at)
        if rt not in (R.D3DSPR_ADDR, R.D3DSPR_LOOP):
            raise self.fail("%s: relative addressing must use a0 or aL" % what, at)
        if tok & (R.D3DSP_SRCMOD_MASK | R.D3DVS_ADDRESSMODE_MASK):
            raise self.fail("%s: the address register token has a modifier or is itself relative" % what, at)
        swz = (tok >> 16) & 0xFF
        return RelAddr(rt, num, tuple((swz >> (2 * i)) & 3 for i in range(4)))

    def dst(self, what="destination"):
        at, tok = self.param(what)
        rt, num = self.reg_of(tok, at)
        mods = tok & R.D3DSP_DSTMOD_MASK
        if mods & ~(R.D3DSPDM_SATURATE | R.D3DSPDM_PARTIALPRECISION | R.D3DSPDM_MSAMPCENTROID):
            raise self.fail("%s: unknown result modifier bits 0x%X" % (what, mods >> 20), at)
        shift = (tok >> 24) & 0xF
        if shift >= 8:
            shift -= 16
        rel = self.rel_addr(what, at) if tok & R.D3DVS_ADDRESSMODE_MASK else None
        return Dst(rt, num, (tok >> 16) & 0xF, bool(mods & R.D3DSPDM_SATURATE),
                   bool(mods & R.D3DSPDM_PARTIALPRECISION), bool(mods & R.D3DSPDM_MSAMPCENTROID),
                   shift, rel)

    def src(self, what="source"):
        at, tok = self.param(what)
        rt, num = self.reg_of(tok, at)
        mod = tok & R.D3DSP_SRCMOD_MASK
        if mod > R.D3DSPSM_NOT:
            raise self.fail("%s: unknown source modifier %d" % (what, mod >> 24), at)
        swz = (tok >> 16) & 0xFF
        rel = self.rel_addr(what, at) if tok & R.D3DVS_ADDRESSMODE_MASK else None
        return Src(rt, num, tuple((swz >> (2 * i)) & 3 for i in range(4)), mod, rel)

    # --- instructions -----------------------------------------------------------------------
    def run(self):
        t = self.t
        if not t:
            raise bytecode_error(0, "empty token stream (no version token)")
        self.version = version_of(t[0])
        if self.version is None:
            raise self.fail("not a version token (expected 0xFFFExxxx for vs or 0xFFFFxxxx for ps)", 0)
        v = self.version
        if (v.major, v.minor) not in SUPPORTED[v.kind]:
            raise self.fail("unsupported shader version %s_%d_%d (supported: %s)" % (
                v.kind, v.major, v.minor, ", ".join(Version(v.kind, *m).name for m in SUPPORTED[v.kind])), 0)
        self.pos = 1
        instructions, comments = [], []
        while True:
            if self.pos >= len(t):
                raise bytecode_error(self.pos, "the stream ends without an end token (D3DSIO_END, 0x0000FFFF)")
            at = self.pos
            tok = t[at]
            op = tok & R.D3DSI_OPCODE_MASK
            if op == R.D3DSIO_END:
                if tok != R.D3DSIO_END:
                    raise self.fail("malformed end token (only 0x0000FFFF ends a shader)")
                self.pos += 1
                break
            if op == R.D3DSIO_COMMENT:
                if tok & 0x80000000:
                    raise self.fail("comment token with bit 31 set")
                size = (tok & R.D3DSI_COMMENTSIZE_MASK) >> R.D3DSI_COMMENTSIZE_SHIFT
                if at + 1 + size > len(t):
                    raise self.fail("comment of %d DWORDs runs past the end of the stream (%d left)" % (
                        size, len(t) - at - 1))
                data = struct.pack("<%dI" % size, *t[at + 1:at + 1 + size])
                comments.append(Comment(data, len(instructions), at))
                self.pos = at + 1 + size
                continue
            instructions.append(self.instruction(at, tok, op))
        if self.pos != len(t):
            raise bytecode_error(self.pos, "%d token(s) after the end token" % (len(t) - self.pos))
        return Program(v, tuple(instructions), tuple(comments), self.pos)

    def instruction(self, at, tok, op):
        v = self.version
        if tok & 0x80000000:
            raise self.fail("expected an instruction token, found a parameter token (bit 31 set)")
        if tok & 0x20000000:
            raise self.fail("reserved bit 29 of the instruction token is set")
        length = (tok & R.D3DSI_INSTLENGTH_MASK) >> R.D3DSI_INSTLENGTH_SHIFT
        control = (tok & R.D3DSP_OPCODESPECIFICCONTROL_MASK) >> R.D3DSP_OPCODESPECIFICCONTROL_SHIFT
        predicated = bool(tok & R.D3DSHADER_INSTRUCTION_PREDICATED)
        coissue = bool(tok & R.D3DSI_COISSUE)
        if op == R.D3DSIO_PHASE:
            if tok != R.D3DSIO_PHASE or not (v.is_ps and (v.major, v.minor) == (1, 4)):
                raise self.fail("phase exists only in ps_1_4, as the bare token 0x0000FFFD")
            self.pos = at + 1
            return Instruction(op, "phase", offset=at, length=1)
        info = opcodes.lookup(op, v)
        if info is None:
            known = opcodes.any_info(op)
            if known is None:
                raise self.fail("unknown opcode %d" % op)
            raise self.fail("%s is not an instruction of %s (it exists in %s)" % (
                known.name, v.name, opcodes.versions_with(op, v.kind)))
        if predicated and v.major < 2:
            raise self.fail("%s: predication needs shader model 2_x or 3_0" % info.name)
        if coissue and (v.major >= 2 or v.is_vs):
            raise self.fail("%s: co-issue (+) exists only in ps_1_x" % info.name)
        if (predicated or coissue) and info.kind in ("decl", "def"):
            raise self.fail("%s cannot be predicated or co-issued" % info.name)
        comparison = texld_flags = 0
        if op in opcodes.COMPARISON_OPS:
            comparison = control & 7
            if control & ~7 or comparison in (R.D3DSPC_RESERVED0, R.D3DSPC_RESERVED1):
                raise self.fail("%s: invalid comparison %d in the control bits" % (info.name, control))
        elif op == R.D3DSIO_TEX and v.major >= 2:
            texld_flags = tok & (R.D3DSI_TEXLD_PROJECT | R.D3DSI_TEXLD_BIAS)
            if control & ~3 or control == 3:
                raise self.fail("texld: invalid control bits 0x%X (project and bias exclude each other)" % control)
        elif control:
            raise self.fail("%s: opcode-specific control bits 0x%X must be 0" % (info.name, control))
        self.pos = at + 1
        end_limit = None
        if v.major >= 2:
            end_limit = at + 1 + length
            if end_limit > len(self.t):
                raise self.fail("%s: its length field (%d tokens) runs past the end of the stream" % (
                    info.name, length))
        name = info.name
        dst = pred = dcl = None
        srcs = ()
        values = raw = ()
        if op == R.D3DSIO_DCL:
            uat, usage_tok = self.param("dcl usage")
            d = self.dst("dcl register")
            if d.reg_type == R.D3DSPR_SAMPLER:
                ttype = usage_tok & R.D3DSP_TEXTURETYPE_MASK
                if usage_tok & ~(R.D3DSP_TEXTURETYPE_MASK | 0x80000000):
                    raise self.fail("dcl of a sampler: stray bits in the sampler type token", uat)
                dcl = Dcl(d, 0, 0, ttype)
            else:
                if usage_tok & ~(R.D3DSP_DCL_USAGE_MASK | R.D3DSP_DCL_USAGEINDEX_MASK | 0x80000000):
                    raise self.fail("dcl: stray bits in the usage token", uat)
                usage = usage_tok & R.D3DSP_DCL_USAGE_MASK
                if usage > R.D3DDECLUSAGE_SAMPLE:
                    raise self.fail("dcl: unknown usage %d" % usage, uat)
                dcl = Dcl(d, usage, (usage_tok & R.D3DSP_DCL_USAGEINDEX_MASK) >> R.D3DSP_DCL_USAGEINDEX_SHIFT, 0)
            dst = d
        elif info.kind == "def":
            dst = self.dst("%s register" % name)
            count = 1 if op == R.D3DSIO_DEFB else 4
            raw = tuple(self.take("%s value" % name) for _ in range(count))
            if op == R.D3DSIO_DEF:
                values = struct.unpack("<4f", struct.pack("<4I", *raw))
            elif op == R.D3DSIO_DEFI:
                values = struct.unpack("<4i", struct.pack("<4I", *raw))
            else:
                values = (raw[0] != 0,)
        else:
            if info.ndst:
                dst = self.dst()
            if predicated:
                pred = self.src("predicate")
            srcs = []
            for k in range(info.nsrc):
                if end_limit is not None and self.pos >= end_limit:
                    raise self.fail("%s: its length field (%d) leaves room for %d of its %d sources" % (
                        name, length, k, info.nsrc), at)
                srcs.append(self.src("source %d" % k))
            srcs = tuple(srcs)
            if op == R.D3DSIO_TEX and v.major >= 2:
                name = {0: "texld", R.D3DSI_TEXLD_PROJECT: "texldp", R.D3DSI_TEXLD_BIAS: "texldb"}[texld_flags]
        used = self.pos - at - 1
        if end_limit is not None and used != length:
            raise self.fail("%s: the length field says %d tokens but the operands take %d" % (name, length, used), at)
        if end_limit is None and length:
            raise self.fail("%s: shader model 1 instruction tokens have no length field (bits 24-27 must be 0)"
                            % name, at)
        return Instruction(op, name, dst, srcs, pred, comparison, texld_flags, coissue, dcl, values, raw,
                           offset=at, length=used + 1)
