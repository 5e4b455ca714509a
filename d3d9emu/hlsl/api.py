"""D3DXCompileShader, D3DXCompileShaderFromFile, D3DXGetShaderConstantTable, ID3DXConstantTable.

    buf, errors, table = D3DXCompileShader(src, len(src), pDefines, pInclude, "main", "vs_2_0", flags)

`errors` is None or an ID3DXBuffer holding the warnings; a failed compilation raises D3DError
(hr E_FAIL, as D3DX) whose message is the compiler output and whose `.errors` holds it.

The front end (`parse_source`) and one entry point's code generation (`compile_entry`) are
separate so the effect runtime compiles each `compile vs_2_0 F()` of its passes from one parse.
Results are cached by (source, defines, flags, entry, profile) when no include handler is given.
"""
import os
import struct

import numpy as np

from .._ffi import lib
from ..hresult import D3DError
from . import ast as A
from . import ctab as CT
from . import types as T
from .codegen import CodegenError, Generator, build_program, tokens_of
from .diag import Diagnostics
from .lexer import lex
from .lower import LowerError, Lowerer, register_count
from .parser import parse
from .preprocess import FolderInclude, _define_list, preprocess
from .sema import PROFILES, analyze, check_entry
from .consttable import D3DXCONSTANT_DESC, D3DXCONSTANTTABLE_DESC, ID3DXConstantTable
from ..d3dx.buffer import ID3DXBuffer, text_buffer

__all__ = ["D3DXCompileShader", "D3DXCompileShaderFromFile", "D3DXGetShaderConstantTable",
           "ID3DXConstantTable", "ID3DXBuffer", "D3DXCONSTANT_DESC", "D3DXCONSTANTTABLE_DESC",
           "parse_source", "compile_entry", "FrontEnd", "CompiledShader"]


def _text_buffer(text):
    return text_buffer(text)


class FrontEnd:
    """A parsed and analysed source: `module` (sema.Module), `program` (the AST), `diags`."""

    def __init__(self, module, diags, pragmas, flags):
        self.module = module
        self.program = module.program
        self.diags = diags
        self.pragmas = pragmas
        self.flags = flags


class CompiledShader:
    """One entry point's output: `tokens` (tuple of DWORDs), `bytes`, `constants` (CTAB
    ConstantInfo list), `warnings` (Diagnostics items), `program` (d3d9emu.shader Program)."""

    def __init__(self, tokens, constants, diags, program, profile):
        self.tokens = tokens
        self.bytes = struct.pack("<%dI" % len(tokens), *tokens)
        self.constants = constants
        self.diags = diags
        self.program = program
        self.profile = profile


def parse_source(source, filename="memory", pDefines=None, pInclude=None, flags=0):
    """Preprocess, parse and analyse; returns a FrontEnd (check `.diags.has_errors()`)."""
    diags = Diagnostics()
    pp = preprocess(source, filename, pDefines, pInclude, diags)
    toks = lex(pp.tokens, diags)
    program = parse(toks, diags)
    module = analyze(program, diags, flags)
    return FrontEnd(module, diags, pp.pragmas, flags)


def _row_major(front, flags):
    if flags & lib.D3DXSHADER_PACKMATRIX_ROWMAJOR:
        return True
    if flags & lib.D3DXSHADER_PACKMATRIX_COLUMNMAJOR:
        return False
    return front.pragmas.get("pack_matrix") == "row_major"


def compile_entry(front, entry, profile, flags=0, args=(), loc=None):
    """Code for one entry point; returns a CompiledShader, or None with errors in front.diags."""
    diags = front.diags
    profile = profile.lower() if isinstance(profile, str) else profile
    if isinstance(entry, bytes):
        entry = entry.decode()
    if isinstance(profile, bytes):
        profile = profile.decode().lower()
    if profile not in PROFILES:
        diags.error(loc, "X3000", "invalid target '%s' (d3d9emu compiles vs_1_1, vs_2_0, vs_2_x, vs_3_0, "
                    "ps_2_0, ps_2_x, ps_3_0)" % profile)
        return None
    func = check_entry(front.module, entry, profile, diags, loc)
    if func is None:
        return None
    optimize = not (flags & lib.D3DXSHADER_SKIPOPTIMIZATION)
    rm = _row_major(front, flags)
    lw = Lowerer(front.module, func, profile, diags, optimize=optimize, compile_args=args, row_major=rm)
    try:
        lw.run()
        gen = Generator(lw, profile, diags, func.name_loc)
        dcls, defs, code = gen.run()
    except (LowerError, CodegenError):
        return None
    constants = []
    for p, reg, n, regset in gen.uniform_list:
        default = None
        if getattr(p.decl, "init", None) is not None:
            default = _default_bytes(front, lw, p, n) if regset == lib.D3DXRS_FLOAT4 else \
                _flow_default(p, regset)
        constants.append(CT.ConstantInfo(p.name, regset, reg, n, CT.type_desc(p.type, rm), default))
    version = gen.version
    blob = CT.write(constants, version.token, profile, flags)
    program = build_program(version, dcls, defs, code, blob)
    tokens = tokens_of(program)
    shader = CompiledShader(tokens, constants, diags, program, profile)
    shader.ctab = blob
    return shader


def _flow_default(p, regset):
    """The default of a uniform bool (one BOOL) or int (an int register: value, 0, 1, 0)."""
    vals = _const_values(p.decl.init)
    if not vals:
        return None
    v = int(vals[0])
    if regset == lib.D3DXRS_BOOL:
        return struct.pack("<i", 1 if v else 0)
    return struct.pack("<4i", v, 0, 1, 0)


def _default_bytes(front, lw, p, n):
    """A uniform's initial value in register layout (16 bytes a register), from constant
    initialisers only."""
    vals = front.module.program and _const_values(p.decl.init)
    if vals is None:
        return None
    regs = np.zeros((n, 4), np.float32)
    _place(regs, p.type, list(vals), 0, lw.row_major_default)
    return regs.tobytes()


def _const_values(init):
    if isinstance(init, A.InitList):
        out = []
        for it in init.items:
            v = _const_values(it)
            if v is None:
                return None
            out.extend(v)
        return out
    if isinstance(init, A.Literal) and init.kind != "string":
        return [float(init.value)]
    if isinstance(init, A.Unary) and init.op == "-" and isinstance(init.operand, A.Literal):
        return [-float(init.operand.value)]
    if isinstance(init, A.Constructor):
        out = []
        for a in init.args:
            v = _const_values(a)
            if v is None:
                return None
            out.extend(v)
        return out
    return None


def _place(regs, t, vals, reg, rm):
    if isinstance(t, T.Numeric):
        n = t.components()
        v = (vals[:n] + [0.0] * n)[:n] if len(vals) != 1 else vals * n
        del vals[:min(n, len(vals))]
        if t.kind == "matrix":
            row_major = t.row_major if t.row_major is not None else rm
            for i in range(t.rows):
                for j in range(t.cols):
                    if row_major:
                        regs[reg + i, j] = v[i * t.cols + j]
                    else:
                        regs[reg + j, i] = v[i * t.cols + j]
        else:
            regs[reg, :n] = v
        return register_count(t, rm)
    if isinstance(t, T.Array):
        size = register_count(t.elem, rm)
        for i in range(t.n):
            _place(regs, t.elem, vals, reg + i * size, rm)
        return t.n * size
    if isinstance(t, T.Struct):
        r = reg
        for _, ft, _ in t.fields:
            r += _place(regs, ft, vals, r, rm)
        return r - reg
    return 1


# ---- D3DXCompileShader ------------------------------------------------------------------------
_CACHE = {}


def _flags(Flags):
    from .._args import to_dword
    return to_dword(Flags or 0, "Flags")


def _source_text(pSrcData, SrcDataLen):
    if isinstance(pSrcData, str):
        data = pSrcData.encode("utf-8")
    elif hasattr(pSrcData, "GetBufferPointer"):
        data = bytes(pSrcData.GetBufferPointer())
    elif isinstance(pSrcData, (bytes, bytearray, memoryview)):
        data = bytes(pSrcData)
    else:
        raise TypeError("pSrcData must be a str, bytes or an ID3DXBuffer, not %s" % type(pSrcData).__name__)
    if SrcDataLen is not None:
        from .._args import to_int
        n = to_int(SrcDataLen, "SrcDataLen")
        if 0 <= n < len(data):
            data = data[:n]
    return data


def _compile(data, filename, pDefines, pInclude, pFunctionName, pProfile, Flags):
    key = None
    if pInclude is None:
        key = (data, filename, tuple(_define_list(pDefines)), pFunctionName, pProfile, Flags)
        hit = _CACHE.get(key)
        if hit is not None:
            return hit
    front = parse_source(data, filename, pDefines, pInclude, Flags)
    shader = None
    if not front.diags.has_errors():
        shader = compile_entry(front, pFunctionName, pProfile, Flags)
    result = (shader, front.diags.text(), front.diags.has_errors() or shader is None)
    if key is not None:
        if len(_CACHE) > 256:
            _CACHE.clear()
        _CACHE[key] = result
    return result


def _finish(result):
    shader, text, failed = result
    if failed:
        err = D3DError(lib.E_FAIL, text.rstrip("\n") or "compilation failed")
        err.errors = _text_buffer(text)
        raise err
    errors = _text_buffer(text) if text else None
    table = ID3DXConstantTable(shader.constants, shader.program.version, shader.profile, blob=shader.ctab[4:])
    return ID3DXBuffer(shader.bytes), errors, table


def D3DXCompileShader(pSrcData, SrcDataLen, pDefines, pInclude, pFunctionName, pProfile, Flags):
    """Compile one HLSL function: (ID3DXBuffer bytecode, ID3DXBuffer warnings or None,
    ID3DXConstantTable)."""
    if pFunctionName is None or pProfile is None:
        raise D3DError(lib.D3DERR_INVALIDCALL, "D3DXCompileShader needs pFunctionName and pProfile")
    data = _source_text(pSrcData, SrcDataLen)
    return _finish(_compile(data, "memory", pDefines, pInclude, _s(pFunctionName), _s(pProfile), _flags(Flags)))


def D3DXCompileShaderFromFile(pSrcFile, pDefines, pInclude, pFunctionName, pProfile, Flags):
    """As D3DXCompileShader, reading a file; #include "x" is looked up beside it by default.
    A missing file raises D3DError(D3DXERR_INVALIDDATA)."""
    path = os.fspath(pSrcFile)
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as e:
        raise D3DError(lib.D3DXERR_INVALIDDATA, "D3DXCompileShaderFromFile: cannot read '%s' (%s)" %
                       (path, e.strerror))
    inc = pInclude if pInclude is not None else FolderInclude(os.path.dirname(os.path.abspath(path)))
    result = _compile(data, path, pDefines, inc, _s(pFunctionName), _s(pProfile), _flags(Flags))
    return _finish(result)


def _s(x):
    if isinstance(x, bytes):
        return x.decode("latin-1")
    if not isinstance(x, str):
        raise TypeError("pFunctionName and pProfile must be str, not %s" % type(x).__name__)
    return x


def D3DXGetShaderConstantTable(pFunction):
    """The ID3DXConstantTable stored in a shader's CTAB comment (D3DXERR_INVALIDDATA without one)."""
    from ..shader import decode
    data = pFunction.GetBufferPointer() if hasattr(pFunction, "GetBufferPointer") else pFunction
    prog = decode(data)
    if prog.ctab is None:
        raise D3DError(lib.D3DXERR_INVALIDDATA, "the shader has no constant table (no CTAB comment)")
    try:
        return ID3DXConstantTable.from_ctab(prog.ctab, prog.version)
    except ValueError as e:
        raise D3DError(lib.D3DXERR_INVALIDDATA, "bad constant table: %s" % e)
