"""Compile an HLSL entry point and run it over many lanes on the reference device's shader
executor (d3d9emu/ref/shader.py, what D3DDEVTYPE_REF runs for every vertex and pixel) or on the
C shader VM (d3d9emu/vm: the C device's shader engine, float32), with inputs and outputs named
by semantic and uniforms set through the constant table.

    prog = Program(src, "vs_2_0")
    out = prog.run({"TEXCOORD0": a, "TEXCOORD1": b}, {"gScale": 2.0}, n=64)
    out["TEXCOORD2"]                  # (64, 4) float64
    out = prog.run(..., vm=True)      # the same on the C VM

Semantics are "TEXCOORD0", "COLOR1", "POSITION0" (the vertex output position) ...; a pixel
shader's outputs are "COLOR0".."COLOR3". On vs_1_1-vs_2_x and ps_2_x the registers follow the
semantics by the D3D9 rules (oT#, oD#, oPos; t#, v#); vs_3_0 and ps_3_0 by their dcls.
"""
import re

import numpy as np

from d3d9emu import D3DXCompileShader
from d3d9emu._ffi import lib
from d3d9emu.ref.shader import execute
from d3d9emu.shader import load
from d3d9emu.shader.objects import ConstantSnapshot

_USAGE = {"POSITION": lib.D3DDECLUSAGE_POSITION, "NORMAL": lib.D3DDECLUSAGE_NORMAL,
          "COLOR": lib.D3DDECLUSAGE_COLOR, "TEXCOORD": lib.D3DDECLUSAGE_TEXCOORD,
          "BLENDINDICES": lib.D3DDECLUSAGE_BLENDINDICES, "BLENDWEIGHT": lib.D3DDECLUSAGE_BLENDWEIGHT,
          "TANGENT": lib.D3DDECLUSAGE_TANGENT, "BINORMAL": lib.D3DDECLUSAGE_BINORMAL,
          "PSIZE": lib.D3DDECLUSAGE_PSIZE, "FOG": lib.D3DDECLUSAGE_FOG}


def split_semantic(sem):
    m = re.match(r"([A-Z_]+?)(\d*)$", sem.upper())
    return m.group(1), int(m.group(2) or 0)


class _Registers:
    """A stand-in device for the constant table's setters: the registers they write."""

    def __init__(self, nf):
        self.f = np.zeros((nf, 4), np.float32)
        self.i = np.zeros((16, 4), np.int32)
        self.b = np.zeros(16, bool)

    def _f(self, start, data, count):
        self.f[start:start + count] = np.asarray(data, np.float32).reshape(count, 4)

    def _i(self, start, data, count):
        self.i[start:start + count] = np.asarray(data, np.int32).reshape(count, 4)

    def _b(self, start, data, count):
        self.b[start:start + count] = np.asarray(data).reshape(count).astype(bool)

    SetVertexShaderConstantF = SetPixelShaderConstantF = _f
    SetVertexShaderConstantI = SetPixelShaderConstantI = _i
    SetVertexShaderConstantB = SetPixelShaderConstantB = _b


class Program:
    def __init__(self, src, profile, entry="main", flags=0):
        self.src, self.profile = src, profile
        buf, self.warnings, self.table = D3DXCompileShader(src, len(src), None, None, entry, profile, flags)
        self.tokens = np.frombuffer(bytes(buf.GetBufferPointer()), "<u4")
        self.program = load(self.tokens)
        self.is_vs = profile.startswith("vs")
        self.major = int(profile[3])
        self._dcl = {}
        for ins in self.program.dcls:
            d = ins.dcl
            if d.dst.reg_type in (lib.D3DSPR_INPUT, lib.D3DSPR_OUTPUT, lib.D3DSPR_TEXTURE):
                self._dcl[(d.dst.reg_type == lib.D3DSPR_OUTPUT and (self.is_vs and self.major == 3), d.usage,
                           d.usage_index)] = (d.dst.reg_type, d.dst.index)

    def input_register(self, sem):
        name, idx = split_semantic(sem)
        if not self.is_vs and self.major == 2:
            return (lib.D3DSPR_TEXTURE, idx) if name == "TEXCOORD" else (lib.D3DSPR_INPUT, idx)
        return self._dcl.get((False, _USAGE[name], idx))

    def output_register(self, sem):
        name, idx = split_semantic(sem)
        if not self.is_vs:
            return (lib.D3DSPR_COLOROUT, idx) if name == "COLOR" else (lib.D3DSPR_DEPTHOUT, 0)
        if self.major == 3:
            return self._dcl.get((True, _USAGE[name], idx))
        return {"POSITION": (lib.D3DSPR_RASTOUT, 0), "TEXCOORD": (lib.D3DSPR_TEXCRDOUT, idx),
                "COLOR": (lib.D3DSPR_ATTROUT, idx)}[name]

    def constants(self, uniforms):
        regs = _Registers(256 if self.is_vs else 224)
        for name, value in (uniforms or {}).items():
            h = self.table.GetConstantByName(None, name)
            if h is None:
                continue                         # not used by the program: the compiler dropped it
            desc = self.table.GetConstantDesc(h)[0]
            v = np.asarray(value)
            if desc.RegisterSet == lib.D3DXRS_BOOL:
                self.table.SetBoolArray(regs, h, [bool(x) for x in v.ravel()], v.size)
            elif desc.RegisterSet == lib.D3DXRS_INT4:
                self.table.SetIntArray(regs, h, [int(x) for x in v.ravel()], v.size)
            elif desc.Class in (lib.D3DXPC_MATRIX_ROWS, lib.D3DXPC_MATRIX_COLUMNS):
                mats = v.reshape(-1, desc.Rows, desc.Columns)
                full = np.zeros((len(mats), 4, 4), np.float32)
                full[:, :desc.Rows, :desc.Columns] = mats
                self.table.SetMatrixArray(regs, h, [m.ravel() for m in full], len(full))
            else:
                self.table.SetFloatArray(regs, h, v.astype(np.float32).ravel(), v.size)
        return ConstantSnapshot(regs.f, regs.i, regs.b)

    def run(self, inputs, uniforms=None, n=None, vm=False):
        """inputs {semantic: (n, 4) or (4,)}; uniforms {name: value (flat in the constant's
        order; matrices as HLSL writes them, row by row)}. Returns {semantic: (n, 4)} for every
        output semantic the program writes, and "killed" (n,) bool. vm=True: on the C shader
        VM (the program lowered by d3d9emu.vm.lower) instead of REF's executor."""
        arrays = {k: np.atleast_2d(np.asarray(v, np.float64)) for k, v in inputs.items()}
        if n is None:
            n = max([len(a) for a in arrays.values()] + [1])
        regs = {}
        for sem, a in arrays.items():
            r = self.input_register(sem)
            if r is not None:
                full = np.zeros((n, 4))
                full[:, :a.shape[1]] = a
                regs[r] = full.astype(np.float32).astype(np.float64)
        snap = self.constants(uniforms)
        if vm:
            out, killed = self._run_vm(regs, snap, n)
        else:
            res = execute(self.program, snap, regs, n)
            out, killed = dict(res.outputs), res.killed
        named = {"killed": killed}
        for sem in ("POSITION0", "COLOR0", "COLOR1", "COLOR2", "COLOR3", "DEPTH0") + tuple(
                "TEXCOORD%d" % i for i in range(8)):
            try:
                r = self.output_register(sem)
            except KeyError:
                continue
            if r in out:
                named[sem] = out[r]
        return named

    def _run_vm(self, regs, snap, n):
        from d3d9emu.vm.lower import lower
        if getattr(self, "_lowered", None) is None:
            self._lowered = lower(self.program)
        flat = {}
        for (rt, idx), arr in regs.items():
            for c in range(4):
                flat[(rt, idx, c)] = np.ascontiguousarray(arr[:, c], np.float32)
        res, kill = self._lowered.run(flat, f=snap.f, i=snap.i, b=snap.b, n=n)
        out = {}
        for (rt, idx, c), v in res.items():
            out.setdefault((rt, idx), np.zeros((n, 4)))[:, c] = v
        return out, np.asarray(kill, bool)
