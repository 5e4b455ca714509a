"""D3DX shader functions: D3DXAssembleShader(FromFile), D3DXDisassembleShader,
D3DXGetShaderVersion, D3DXGetShaderSize."""
import os
import struct

from .._ffi import lib
from ..hresult import D3DError
from ..shader import asm, disasm
from ..shader.decode import as_tokens, decode, shader_size
from .buffer import ID3DXBuffer, text_buffer


def _failure(messages):
    text = "\n".join(messages) + "\n"
    err = D3DError(lib.D3DXERR_INVALIDDATA, text.rstrip("\n"))
    err.errors = text_buffer(text)
    return err


def D3DXAssembleShader(pSrcData, SrcDataLen, pDefines, pInclude, Flags, _filename=None):
    """Assemble shader text: ``buf, errors = D3DXAssembleShader(src, len(src), None, None, flags)``.
    ``buf`` is an ID3DXBuffer of the tokens, ``errors`` None or a buffer of warnings. Failures
    raise D3DError(D3DXERR_INVALIDDATA) whose message is the assembler output and whose
    ``.errors`` is that output as an ID3DXBuffer."""
    if pSrcData is None:
        raise _failure(["memory(1): error X5000: no shader source (pSrcData is NULL)"])
    if isinstance(pSrcData, str):
        data = pSrcData.encode("latin-1", "replace")
    elif isinstance(pSrcData, (bytes, bytearray, memoryview)):
        data = bytes(pSrcData)
    else:
        raise TypeError("pSrcData must be str or bytes, not %s" % type(pSrcData).__name__)
    if isinstance(SrcDataLen, bool) or not isinstance(SrcDataLen, int) or SrcDataLen < 0:
        raise D3DError(lib.D3DERR_INVALIDCALL, "D3DXAssembleShader: SrcDataLen must be a non-negative int")
    data = data[:SrcDataLen]
    from .._args import to_dword
    Flags = to_dword(Flags if Flags is not None else 0, "Flags")
    try:
        tokens, warnings = asm.assemble(data, Flags, _filename, pDefines, pInclude)
    except asm.AssemblyError as e:
        raise _failure(e.messages)
    buf = ID3DXBuffer(struct.pack("<%dI" % len(tokens), *tokens))
    return buf, (text_buffer("\n".join(warnings) + "\n") if warnings else None)


def D3DXAssembleShaderFromFile(pSrcFile, pDefines, pInclude, Flags):
    """Assemble a file: ``buf, errors = D3DXAssembleShaderFromFile("a.vsh", None, None, 0)``;
    diagnostics name the file."""
    path = os.fspath(pSrcFile)
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as e:
        err = D3DError(lib.D3DXERR_INVALIDDATA, "D3DXAssembleShaderFromFile: cannot read %s (%s)" % (path, e.strerror))
        err.errors = None
        raise err
    if pInclude is None:  # #include "x" is read beside the file, as D3DX's default handler does
        from ..hlsl.preprocess import FolderInclude
        pInclude = FolderInclude(os.path.dirname(os.path.abspath(path)))
    return D3DXAssembleShader(data, len(data), pDefines, pInclude, Flags, _filename=path)


def D3DXDisassembleShader(pShader, EnableColorCode, pComments):
    """Tokens -> assembler text, as an ID3DXBuffer (NUL-terminated text). EnableColorCode (HTML
    output) is not supported and must be False."""
    if EnableColorCode:
        raise D3DError(lib.D3DERR_INVALIDCALL, "D3DXDisassembleShader: HTML colour-coded output is not supported")
    if pComments is not None and not isinstance(pComments, str):
        raise TypeError("pComments must be a str or None, not %s" % type(pComments).__name__)
    text = disasm.disassemble(decode(pShader), pComments)
    return text_buffer(text)


def D3DXGetShaderVersion(pFunction):
    """The version token (0xFFFE0200 for vs_2_0 ...), or 0 for None."""
    if pFunction is None:
        return 0
    tokens = as_tokens(pFunction)
    return tokens[0] if tokens else 0


def D3DXGetShaderSize(pFunction):
    """The shader's size in bytes, version token to end token; 0 for None."""
    if pFunction is None:
        return 0
    tokens = as_tokens(pFunction)
    if not tokens:
        return 0
    return 4 * shader_size(tokens)


def _semantics(pFunction, output):
    """The D3DXSEMANTIC list D3DX reports for a shader's inputs or outputs (the order Windows
    gives, Wine d3dx9_36/tests/shader.c test_shader_semantics): declared registers in dcl
    order where the version declares them (every vertex shader input, vs_3_0 outputs, ps_2_0
    and later inputs); otherwise the registers the code names, texture coordinates first, then
    colours, position, fog, point size and depth, each by ascending index."""
    from ..types import D3DXSEMANTIC
    tokens = as_tokens(pFunction)
    if not tokens or tokens[0] >> 16 not in (0xFFFE, 0xFFFF):
        raise D3DError(lib.D3DXERR_INVALIDDATA, "not a shader: the first DWORD is not a vs/ps version token")
    from ..shader.decode import SUPPORTED, version_of
    v = version_of(tokens[0])
    if (v.major, v.minor) not in SUPPORTED[v.kind]:
        return []           # a version token D3DX does not know (Windows: D3D_OK, nothing listed)
    try:
        prog = decode(tokens)
    except D3DError as e:
        raise D3DError(lib.D3DXERR_INVALIDDATA, e.message) from None
    v = prog.version
    R = lib
    declared = (v.is_vs and (not output or v.major == 3)) or (v.is_ps and not output and v.major >= 2)
    if declared:
        out = []
        for ins in prog.dcls:
            d = ins.dcl
            t = d.dst.reg_type
            if v.is_ps and v.major == 2:
                usage = {R.D3DSPR_INPUT: R.D3DDECLUSAGE_COLOR, R.D3DSPR_TEXTURE: R.D3DDECLUSAGE_TEXCOORD}.get(t)
                if usage is not None:
                    out.append(D3DXSEMANTIC(usage, d.dst.index))
            elif t == (R.D3DSPR_OUTPUT if output else R.D3DSPR_INPUT):
                out.append(D3DXSEMANTIC(d.usage, d.usage_index))
        return out
    # registers named by the code
    named = set()
    for ins in prog.code:
        ops = ([ins.dst] if ins.dst is not None else []) + ([] if output else list(ins.srcs))
        for o in ops:
            named.add((o.reg_type, o.index))
    texcoords, colors, rast, depth = set(), set(), set(), False
    for t, i in named:
        if v.is_vs:             # outputs of vs_1_1 .. vs_2_x
            if t == R.D3DSPR_TEXCRDOUT:
                texcoords.add(i)
            elif t == R.D3DSPR_ATTROUT:
                colors.add(i)
            elif t == R.D3DSPR_RASTOUT:
                rast.add(i)
        elif not output:        # ps_1_x inputs
            if t == R.D3DSPR_TEXTURE:
                texcoords.add(i)
            elif t == R.D3DSPR_INPUT:
                colors.add(i)
        else:                   # pixel shader outputs
            if v.major == 1 and t == R.D3DSPR_TEMP and i == 0:
                colors.add(0)
            elif v.major >= 2 and t == R.D3DSPR_COLOROUT:
                colors.add(i)
            elif t == R.D3DSPR_DEPTHOUT:
                depth = True
    out = [D3DXSEMANTIC(R.D3DDECLUSAGE_TEXCOORD, i) for i in sorted(texcoords)]
    out += [D3DXSEMANTIC(R.D3DDECLUSAGE_COLOR, i) for i in sorted(colors)]
    rast_usage = {R.D3DSRO_POSITION: R.D3DDECLUSAGE_POSITION, R.D3DSRO_FOG: R.D3DDECLUSAGE_FOG,
                  R.D3DSRO_POINT_SIZE: R.D3DDECLUSAGE_PSIZE}
    out += [D3DXSEMANTIC(rast_usage[i], 0) for i in sorted(rast) if i in rast_usage]
    if depth:
        out.append(D3DXSEMANTIC(R.D3DDECLUSAGE_DEPTH, 0))
    return out


def D3DXGetShaderInputSemantics(pFunction):
    """-> list of D3DXSEMANTIC (Usage, UsageIndex) of the shader's inputs (C: the pSemantics
    array and *pCount)."""
    return _semantics(pFunction, False)


def D3DXGetShaderOutputSemantics(pFunction):
    """-> list of D3DXSEMANTIC of the shader's outputs."""
    return _semantics(pFunction, True)
