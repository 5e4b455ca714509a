"""The shader VM seen from Python: its instruction set, an assembler, and a runner for tests.

The instruction set lives in C (csrc/shader_vm.h: opcode numbers; the names and operand
signatures come from d3d9emu_vm_opinfo), so nothing here restates a number. A program is a
list of 32-bit words; ``Program`` hands them to C, which validates them (d3d9emu_vm_new) before
anything runs, and ``Program.run`` executes them over arrays of lanes (d3d9emu_vm_run).

Text form, used by tests and benchmarks::

        ldc r0, c3.y          ; operands by kind: registers r<n>, constants c<n>.<xyzw>
        movi r1, 0.5          ; float literals, integers, labels for targets
        mul r2, r0, r1
    .body                     ; the per-block part starts here; before it, the prologue
        setlt r3, r2, r0
        if r3, skip
        add.m r2, r2, r1      ; ".m": masked (writes only the executing lanes)
    skip:
        endif
        end

The prologue must end with ``end`` too (``assemble`` adds the two ``end``\\ s when missing).
"""
import re
import struct

import numpy as np

from .._ffi import ffi, lib
from ..hresult import D3DError

LANES = lib.D3D9EMU_VM_LANES
MASKED = lib.D3D9EMU_VM_MASKED


def _optable():
    ops = {}
    for number in range(lib.D3D9EMU_VM_OP_COUNT):
        info = lib.d3d9emu_vm_opinfo(number)
        ops[ffi.string(info.name).decode()] = (number, ffi.string(info.operands).decode())
    return ops


OPS = _optable()                      # name -> (opcode number, operand signature)
OP_NAMES = {number: name for name, (number, _sig) in OPS.items()}


def f32_bits(x):
    """The bits of float32(x) as an unsigned word."""
    return struct.unpack("<I", struct.pack("<f", x))[0]


class VMError(D3DError):
    """A program the VM's validator refused (a bug of whoever built it)."""


def _invalid(message):
    return VMError(lib.D3DERR_INVALIDCALL, message)


class Assembler:
    """Builds the words of a program: ``op(name, *operands)``, labels for targets, ``body()``
    where the per-block part begins."""

    def __init__(self):
        self.words = []
        self.body_at = None
        self._labels = {}
        self._fixups = []              # (word index, label)
        self.max_reg = -1

    def label(self, name):
        if name in self._labels:
            raise ValueError("label %r defined twice" % name)
        self._labels[name] = len(self.words)

    def body(self):
        """End the prologue (with ``end`` when it does not end with one) and start the body."""
        if self.body_at is not None:
            raise ValueError("the body has already started")
        if self.words and not self._ends_with_end():
            self.op("end")
        self.body_at = len(self.words)

    def _ends_with_end(self):
        return self._last_op == OPS["end"][0]

    _last_op = None

    def op(self, name, *operands, masked=False):
        if name not in OPS:
            raise ValueError("unknown VM instruction %r" % name)
        number, sig = OPS[name]
        if len(operands) != len(sig):
            raise ValueError("%s takes %d operands (%s), not %d" % (name, len(sig), sig, len(operands)))
        self._last_op = number
        self.words.append(number | (MASKED if masked else 0))
        for kind, value in zip(sig, operands):
            self.words.append(self._operand(name, kind, value))
        return self

    def _operand(self, name, kind, value):
        if kind == "t":
            if isinstance(value, str):
                self._fixups.append((len(self.words), value))
                return 0
            return int(value)
        if kind == "f":
            return f32_bits(float(value))
        if kind in "ds":
            value = int(value)
            self.max_reg = max(self.max_reg, value)
        elif kind == "o":
            value = int(value) & 0xFFFFFFFF
        value = int(value)
        if not 0 <= value <= 0xFFFFFFFF:
            raise ValueError("%s: operand %r does not fit a word" % (name, value))
        return value

    def finish(self):
        """The program's words and where its body starts."""
        if self.body_at is None:
            self.body_at = 0
        if not self.words or not self._ends_with_end() or len(self.words) == self.body_at:
            self.op("end")
        for index, label in self._fixups:
            if label not in self._labels:
                raise ValueError("undefined label %r" % label)
            self.words[index] = self._labels[label]
        return np.array(self.words, dtype=np.uint32), self.body_at


_REG = re.compile(r"^r(\d+)$")
_CONST = re.compile(r"^c(\d+)\.([xyzw])$")


def _parse_operand(kind, text):
    if kind in "ds":
        m = _REG.match(text)
        return int(m.group(1)) if m else int(text)
    if kind == "k":
        m = _CONST.match(text)
        return 4 * int(m.group(1)) + "xyzw".index(m.group(2)) if m else int(text, 0)
    if kind == "f":
        return float(text)
    if kind == "t":
        return text if re.match(r"^[A-Za-z_]\w*$", text) else int(text, 0)
    if kind in "ib" and text[:1] in "ib" and text[1:].isdigit():
        return int(text[1:])
    return int(text, 0)


def assemble(text):
    """Words and body start of a program in the text form of the module docstring."""
    a = Assembler()
    for lineno, raw in enumerate(text.splitlines(), 1):
        line = raw.split(";", 1)[0].strip()
        if not line:
            continue
        try:
            while True:
                m = re.match(r"^([A-Za-z_]\w*):\s*(.*)$", line)
                if not m:
                    break
                a.label(m.group(1))
                line = m.group(2).strip()
            if not line:
                continue
            if line == ".body":
                a.body()
                continue
            name, _, rest = line.partition(" ")
            masked = name.endswith(".m")
            name = name[:-2] if masked else name
            if name not in OPS:
                raise ValueError("unknown VM instruction %r" % name)
            sig = OPS[name][1]
            args = [t.strip() for t in rest.split(",")] if rest.strip() else []
            if len(args) != len(sig):
                raise ValueError("%s takes %d operands (%s), not %d" % (name, len(sig), sig, len(args)))
            a.op(name, *[_parse_operand(k, t) for k, t in zip(sig, args)], masked=masked)
        except ValueError as e:
            raise ValueError("line %d: %s: %s" % (lineno, raw.strip(), e)) from None
    words, body = a.finish()
    return words, body, a.max_reg + 1


class Program:
    """A validated VM program (the C side's copy)."""

    def __init__(self, words, body=0, nregs=None):
        words = np.ascontiguousarray(words, dtype=np.uint32)
        if nregs is None:
            nregs = _max_register(words) + 1
        err = ffi.new("struct d3d9emu_vm_error *")
        vm = lib.d3d9emu_vm_new(ffi.from_buffer("uint32_t[]", words), len(words), nregs, body, err)
        if vm == ffi.NULL:
            raise _invalid("VM program, word %d: %s" % (err.offset, ffi.string(err.message).decode()))
        self._vm = ffi.gc(vm, lib.d3d9emu_vm_free)
        self.words = words
        self.body = body
        self.nregs = nregs

    @classmethod
    def from_text(cls, text, nregs=None):
        words, body, used = assemble(text)
        return cls(words, body, nregs if nregs is not None else max(used, 1))

    def run(self, inputs=(), outputs=(), n=None, f=None, i=None, b=None, portable=False):
        """Run over n lanes. inputs: {register: array of n floats} (or (register, array) pairs);
        outputs: registers to return. f, i, b: float (N x 4), int (N x 4) and bool constants.
        Returns (float32 array [len(outputs), n], kill flags [n] as bool)."""
        items = list(inputs.items()) if isinstance(inputs, dict) else list(inputs)
        if n is None:
            n = len(np.atleast_1d(items[0][1])) if items else LANES
        in_regs = np.array([r for r, _ in items], dtype=np.uint32)
        in_data = np.zeros((len(items), n), dtype=np.float32)
        for j, (_, values) in enumerate(items):
            in_data[j] = np.broadcast_to(np.asarray(values, dtype=np.float32), (n,))
        out_regs = np.array(list(outputs), dtype=np.uint32)
        out = np.zeros((len(out_regs), n), dtype=np.float32)
        kill = np.zeros(n, dtype=np.uint8)
        fc = np.ascontiguousarray(np.zeros((0, 4)) if f is None else f, dtype=np.float32).reshape(-1, 4)
        ic = np.ascontiguousarray(np.zeros((0, 4)) if i is None else i, dtype=np.int32).reshape(-1, 4)
        bc = np.ascontiguousarray(np.zeros(0) if b is None else b, dtype=np.uint32).reshape(-1)
        u = ffi.new("struct d3d9emu_vm_uniforms *")
        keep = [ffi.from_buffer("float[]", fc), ffi.from_buffer("int32_t[]", ic), ffi.from_buffer("uint32_t[]", bc)]
        u.f, u.nf = keep[0], len(fc)
        u.i, u.ni = keep[1], len(ic)
        u.b, u.nb = keep[2], len(bc)
        rc = lib.d3d9emu_vm_run(self._vm, u, _buf("float[]", in_data), len(in_regs), _buf("uint32_t[]", in_regs),
                                _buf("float[]", out), len(out_regs), _buf("uint32_t[]", out_regs), n,
                                _buf("uint8_t[]", kill), lib.D3D9EMU_VM_RUN_PORTABLE if portable else 0)
        if rc != 0:
            raise _invalid("VM run: a register index is outside the program's %d registers (or no memory)"
                           % self.nregs)
        return out, kill.astype(bool)


def _buf(ctype, array):
    return ffi.from_buffer(ctype, array) if array.size else ffi.NULL


def _max_register(words):
    """The largest register index the program names (for the default register file size)."""
    top, pc = 0, 0
    while pc < len(words):
        op = int(words[pc]) & 0xFF
        if op not in OP_NAMES:
            break                      # the validator reports it
        sig = OPS[OP_NAMES[op]][1]
        for j, kind in enumerate(sig):
            if kind in "ds" and pc + 1 + j < len(words):
                top = max(top, int(words[pc + 1 + j]))
        pc += 1 + len(sig)
    return top


def native_width():
    """Floats per vector of the native instantiation (16 with AVX-512, 8 with AVX, else 4)."""
    return lib.d3d9emu_vm_width(0)
