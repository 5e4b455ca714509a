"""The HLSL compiler end to end: the textbook effects compile, the lecture's typos give fxc's
diagnostics at the right places, constant tables and their setters, folding, limits."""
import glob
import os

import numpy as np
import pytest

from d3d9emu import (D3DError, D3DXCompileShader, D3DXCompileShaderFromFile, D3DXGetShaderConstantTable,
                     D3DXMACRO, D3DXMATRIX, D3DXPC_MATRIX_COLUMNS, D3DXPC_MATRIX_ROWS, D3DXPC_SCALAR,
                     D3DXPC_STRUCT, D3DXPC_VECTOR, D3DXPT_FLOAT, D3DXRS_FLOAT4, D3DXSHADER_SKIPOPTIMIZATION,
                     D3DSIO_DEF, D3DSPR_CONST, D3DSPR_RASTOUT, E_FAIL)
from d3d9emu.hlsl import ast as A
from d3d9emu.hlsl import api
from d3d9emu.hlsl.api import parse_source
from d3d9emu.shader import decode

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
FX = sorted(glob.glob(os.path.join(ROOT, "samples", "fx", "*.fx")))


def compile_fx(path):
    """Every `compile` of every pass of an effect file: [(entry, profile, CompiledShader)]."""
    with open(path, "rb") as f:
        front = parse_source(f.read(), os.path.basename(path))
    assert not front.diags.has_errors(), front.diags.text()
    out = []
    for t in front.module.techniques:
        for p in t.passes:
            for s in p.states:
                if isinstance(s.value, A.Compile):
                    sh = api.compile_entry(front, s.value.entry, s.value.profile)
                    assert sh is not None, front.diags.text()
                    out.append((s.value.entry, s.value.profile, sh))
    return front, out


def test_there_are_nine_textbook_effects():
    names = {os.path.basename(p) for p in FX}
    assert names == {"pointlight.fx", "phong.fx", "spotlight.fx", "color.fx", "heightcolor.fx",
                     "transform.fx", "diffuse.fx", "ambientdiffuse.fx", "ambientdiffusespec.fx"}


@pytest.mark.parametrize("path", FX, ids=[os.path.basename(p) for p in FX])
def test_textbook_effect_compiles_to_decodable_bytecode(path):
    front, shaders = compile_fx(path)
    assert len(shaders) == 2
    for entry, profile, sh in shaders:
        prog = decode(sh.tokens)                       # the bytecode helper's structural decoder
        assert prog.version.name == profile
        assert prog.ctab is not None and prog.ctab[:4] == b"CTAB"
        if profile.startswith("vs"):
            assert any(i.dst is not None and i.dst.reg_type == D3DSPR_RASTOUT and i.dst.index == 0
                       for i in prog.code), "no write to oPos"
        table = D3DXGetShaderConstantTable(sh.bytes)
        assert [table.GetConstant(None, i).name for i in range(table.GetDesc().Constants)] == \
            [c.name for c in sh.constants]
    warnings = front.diags.warnings
    if os.path.basename(path) == "ambientdiffuse.fx":
        assert [w.code for w in warnings] == ["X3206"]
    else:
        assert warnings == []


LECTURE_DECLS = """uniform extern float4x4 gWorld;
uniform extern float4x4 gWorldInvTrans;
uniform extern float4x4 gWVP;
uniform extern float3 gEyePosW;
uniform extern float4 gAmbientMtrl, gDiffuseMtrl, gSpecMtrl;
uniform extern float gSpecPower;
uniform extern float4 gAmbientLight, gDiffuseLight, gSpecLight;
uniform extern float3 gLightPosW;
uniform extern float3 gAttenuation012;
"""
# The lecture's PointLightVS as printed on its slides (the parameter is 'post', the body uses 'posL').
LECTURE_POINTLIGHT_VS = """struct OutputVS {
    float4 posH : POSITION0;
    float4 color : COLOR0;
};
OutputVS PointLightVS(float3 post : POSITION0, float3 normalL : NORMAL0)
{
    OutputVS outVS = (OutputVS)0;
    float3 normalW = mul(float4(normalL, 0.0f), gWorldInvTrans).xyz;
    normalW = normalize(normalW);
    float3 posW = mul(float4(post, 1.0f), gWorld).xyz;
    float3 lightVecW = normalize(gLightPosW - posW);
    float3 ambient = (gAmbientMtrl*gAmbientLight).rgb;
    float s = max(dot(normalW, lightVecW), 0.0f);
    float3 diffuse = s*(gDiffuseMtrl*gDiffuseLight).rgb;
    float3 toEyeW = normalize(gEyePosW - posW);
    float3 reflectW = reflect(-lightVecW, normalW);
    float t = pow(max(dot(reflectW, toEyeW), 0.0f), gSpecPower);
    float3 spec = t*(gSpecMtrl*gSpecLight).rgb;
    float d = distance(gLightPosW, posW);
    float A = gAttenuation012.x + gAttenuation012.y*d + gAttenuation012.z*d*d;
    float3 color = ambient + ((diffuse + spec) / A);
    outVS.color = float4(color, gDiffuseMtrl.a);
    outVS.posH = mul(float4(posL, 1.0f), gWVP);
    return outVS;
}
"""
# The lecture's PhongPS as printed (lightVecW where only gLightVecW exists).
LECTURE_PHONG_PS = """uniform extern float3 gEyePosW;
uniform extern float4 gAmbientMtrl, gDiffuseMtrl, gSpecularMtrl;
uniform extern float gSpecularPower;
uniform extern float4 gAmbientLight, gDiffuseLight, gSpecularLight;
uniform extern float3 gLightVecW;
float4 PhongPS(float3 normalW : TEXCOORD0, float3 posW : TEXCOORD1) : COLOR
{
    normalW = normalize(normalW);
    float3 toEye = normalize(gEyePosW - posW);
    float3 r = reflect(-lightVecW, normalW);
    float t = pow(max(dot(r, toEye), 0.0f), gSpecularPower);
    float s = max(dot(gLightVecW, normalW), 0.0f);
    float3 spec = t*(gSpecularMtrl*gSpecularLight).rgb;
    float3 diffuse = s*(gDiffuseMtrl*gDiffuseLight).rgb;
    float3 ambient = gAmbientMtrl*gAmbientLight;
    return float4(ambient + diffuse + spec, gDiffuseMtrl.a);
}
"""


def compile_error(src, entry="main", profile="vs_2_0", flags=0):
    with pytest.raises(D3DError) as ei:
        D3DXCompileShader(src, len(src), None, None, entry, profile, flags)
    err = ei.value
    assert err.hr == E_FAIL & 0xFFFFFFFF
    text = str(err.errors)
    assert err.message == text.rstrip("\n")
    return text


def test_lecture_pointlight_vs_as_printed_reports_posL():
    src = LECTURE_DECLS + LECTURE_POINTLIGHT_VS
    text = compile_error(src, "PointLightVS")
    line = src.splitlines().index("    outVS.posH = mul(float4(posL, 1.0f), gWVP);") + 1
    col = src.splitlines()[line - 1].index("posL") + 1
    assert text == "memory(%d,%d-%d): error X3004: undeclared identifier 'posL'\n" % (line, col, col + 3)
    fixed = src.replace("float3 post :", "float3 posL :").replace("float4(post,", "float4(posL,")
    buf, errors, table = D3DXCompileShader(fixed, len(fixed), None, None, "PointLightVS", "vs_2_0", 0)
    assert errors is None and buf.GetBufferSize() > 0


def test_lecture_phong_ps_as_printed_reports_lightVecW():
    src = LECTURE_PHONG_PS
    text = compile_error(src, "PhongPS", "ps_2_0")
    lines = src.splitlines()
    line = lines.index("    float3 r = reflect(-lightVecW, normalW);") + 1
    col = lines[line - 1].index("lightVecW") + 1
    first, second = text.splitlines()
    assert first == "memory(%d,%d-%d): error X3004: undeclared identifier 'lightVecW'" % (line, col, col + 8)
    assert "warning X3206" in second         # the ambient line, reported in the same pass
    fixed = src.replace("reflect(-lightVecW", "reflect(-gLightVecW")
    buf, errors, table = D3DXCompileShader(fixed, len(fixed), None, None, "PhongPS", "ps_2_0", 0)
    # the ambient line still truncates float4 to float3: a warning, returned with the bytecode
    assert errors is not None and "warning X3206: implicit truncation of vector type" in str(errors)
    assert table.GetConstantByName(None, "gLightVecW") is not None


def test_errors_from_files_name_the_file(tmp_path):
    p = tmp_path / "slides.fx"
    p.write_text(LECTURE_DECLS + LECTURE_POINTLIGHT_VS)
    with pytest.raises(D3DError) as ei:
        D3DXCompileShaderFromFile(str(p), None, None, "PointLightVS", "vs_2_0", 0)
    assert str(ei.value.errors).startswith(str(p) + "(")
    with pytest.raises(D3DError):
        D3DXCompileShaderFromFile(str(tmp_path / "missing.fx"), None, None, "main", "vs_2_0", 0)


VS_HEAD = "float4x4 gWVP;\n"


@pytest.mark.parametrize("body,code,needle", [
    ("float4 main(float4 p : POSITION) : POSITION { return p.xyzq; }", "X3018", "invalid subscript 'xyzq'"),
    ("float4 main(float4 p : POSITION) : POSITION { float4 r = p; r.xx = 1; return r; }", "X3025",
     "l-value specifies const object"),
    ("float4 main(float4 p : POSITION) : POSITION { return mul(p); }", "X3013",
     "'mul': no matching 1 parameter intrinsic function"),
    ("float f(float a, float b) { return a; }\nfloat4 main(float4 p : POSITION) : POSITION { return f(1); }",
     "X3013", "'f': no matching 1 parameter function"),
    ("float4 main(float4 p) : POSITION { return p; }", "X3502", "'main': input parameter 'p' missing semantics"),
    ("float4 main(float4 p : POSITION) { return p; }", "X3503", "'main': function return value missing semantics"),
    ("float4 main(float4 p : POSITION) : COLOR0 { return p; }", "X4541", "must minimally write"),
    ("float4 main(float4 p : POSITION) : POSITION { return float3(p.x, p.y); }", "X3014",
     "incorrect number of arguments to numeric-type constructor"),
    ("float4 main(float4 p : POSITION) : POSITION { float3 v = p.xyz; float4 w = v; return w; }", "X3017",
     "cannot implicitly convert from 'float3' to 'float4'"),
    ("float f(float x) { return f(x); }\nfloat4 main(float4 p : POSITION) : POSITION { return f(p.x); }",
     "X3500", "'f': recursive functions not allowed"),
    ("float4 main(float4 p : POSITION) : POSITION { return p + ; }", "X3000", "syntax error: unexpected token ';'"),
    ("float4 main(float4 p : POSITION, float4 q : BOGUS) : POSITION { return p; }", "X4502",
     "invalid vs_2_0 input semantic 'BOGUS'"),
    ("float4 other(float4 p : POSITION) : POSITION { return p; }", "X3501", "'main': entrypoint not found"),
])
def test_diagnostics(body, code, needle):
    text = compile_error(VS_HEAD + body)
    assert "error %s: " % code in text and needle in text, text


def test_every_error_in_one_pass():
    src = "float4 main(float4 p : POSITION) : POSITION {\n  float a = b;\n  float c = d;\n  return p.xyzq;\n}\n"
    text = compile_error(src)
    assert text.count("error") == 3
    assert "memory(2,13)" in text and "memory(3,13)" in text and "'xyzq'" in text


def test_compile_of_a_missing_function_in_a_pass_is_x3501():
    src = "technique T { pass P { VertexShader = compile vs_2_0 NoSuchVS(); } }"
    front = parse_source(src)
    assert "error X3501: 'NoSuchVS': entrypoint not found" in front.diags.text()


def test_truncation_warns_and_compiles():
    src = "float4 c;\nfloat4 main(float4 p : POSITION, out float3 col : COLOR0) : POSITION { col = c; return p; }"
    buf, errors, table = D3DXCompileShader(src, len(src), None, None, "main", "vs_2_0", 0)
    assert "warning X3206: implicit truncation of vector type" in str(errors)
    assert decode(buf.GetBufferPointer()).version.name == "vs_2_0"


def defs_of(buf):
    return [i.values for i in decode(buf.GetBufferPointer()).instructions if i.opcode == D3DSIO_DEF]


def test_constant_folding_and_skipoptimization():
    src = "float4 main() : COLOR { float a = 2.0f; return float4(a * 3.0f, a + 1.0f, 1.0f / a, sqrt(16.0f)); }"
    buf, _, _ = D3DXCompileShader(src, len(src), None, None, "main", "ps_2_0", 0)
    prog = decode(buf.GetBufferPointer())
    assert [i.name for i in prog.code] == ["mov"]              # one mov of a folded constant to oC0
    vals = [v for d in defs_of(buf) for v in d]
    assert {6.0, 3.0, 0.5, 4.0} <= set(vals)
    buf2, _, _ = D3DXCompileShader(src, len(src), None, None, "main", "ps_2_0", D3DXSHADER_SKIPOPTIMIZATION)
    assert len(decode(buf2.GetBufferPointer()).code) > 1         # computed at run time instead


def test_pdefines_reach_the_compiler():
    src = "float4 main(float4 p : POSITION) : POSITION { return p * SCALE; }"
    buf, _, _ = D3DXCompileShader(src, len(src), [D3DXMACRO("SCALE", "2.5"), D3DXMACRO(None, None)], None,
                                  "main", "vs_2_0", 0)
    assert any(2.5 in d for d in defs_of(buf))


def test_ps_2_0_budget():
    body = "x = x * x + 0.5f;\n" * 70
    src = "float4 k;\nfloat4 main(float4 c : COLOR0) : COLOR { float4 x = c * k;\n%s return x; }" % body
    text = compile_error(src, "main", "ps_2_0")
    assert "error X5608: Compiled shader code uses too many arithmetic instruction slots" in text
    assert "Max. allowed by the target (ps_2_0) is 64." in text
    D3DXCompileShader(src, len(src), None, None, "main", "ps_3_0", 0)   # ps_3_0 has 512


def test_loops_unroll_and_dynamic_loops_are_refused():
    src = ("static float a[3] = {1.0f, 2.0f, 3.0f};\nfloat t;\n"
           "float4 main(float4 p : POSITION) : POSITION { float s = 0;\n"
           "  for (int i = 0; i < 3; ++i) { if (i == 1) continue; s += a[i] * t; }\n"
           "  return p * s; }")
    D3DXCompileShader(src, len(src), None, None, "main", "vs_2_0", 0)
    src2 = "float t;\nfloat4 main(float4 p : POSITION) : POSITION { while (p.x < t) p.x += 1; return p; }"
    assert "error X3511: unable to unroll loop" in compile_error(src2)


class RecordingDevice:
    def __init__(self):
        self.vs = {}
        self.ps = {}

    def SetVertexShaderConstantF(self, start, data, count):
        data = np.asarray(data, np.float32).reshape(count, 4)
        for i in range(count):
            self.vs[start + i] = tuple(data[i])
        return 0

    def SetPixelShaderConstantF(self, start, data, count):
        data = np.asarray(data, np.float32).reshape(count, 4)
        for i in range(count):
            self.ps[start + i] = tuple(data[i])
        return 0


TABLE_SRC = """struct Mtrl { float4 ambient; float4 diffuse; float4 spec; float specPower; };
uniform extern Mtrl gMtrl;
uniform extern float4x4 gWVP;
row_major float4x4 gRow;
float gArr[3];
float3 gDef = {0.25f, 0.5f, 0.75f};
float4 unused;
float4 main(float4 p : POSITION, out float4 c : COLOR0) : POSITION {
    c = gMtrl.diffuse * gMtrl.specPower + gArr[1] + gArr[2] + float4(gDef, 1) + mul(p, gRow);
    return mul(p, gWVP);
}
"""


def test_constant_table_description():
    buf, errors, table = D3DXCompileShader(TABLE_SRC, len(TABLE_SRC), None, None, "main", "vs_2_0", 0)
    desc = table.GetDesc()
    assert desc.Constants == 5                         # 'unused' is not in the table
    names = [table.GetConstant(None, i).name for i in range(desc.Constants)]
    assert names == ["gMtrl", "gWVP", "gRow", "gArr", "gDef"]
    (m,) = table.GetConstantDesc("gWVP")
    assert (m.RegisterSet, m.Class, m.Type, m.Rows, m.Columns, m.RegisterCount, m.Bytes) == \
        (D3DXRS_FLOAT4, D3DXPC_MATRIX_COLUMNS, D3DXPT_FLOAT, 4, 4, 4, 64)
    (r,) = table.GetConstantDesc("gRow")
    assert r.Class == D3DXPC_MATRIX_ROWS
    (s,) = table.GetConstantDesc("gMtrl")
    assert (s.Class, s.StructMembers, s.RegisterCount) == (D3DXPC_STRUCT, 4, 4)
    (d,) = table.GetConstantDesc("gMtrl.diffuse")
    assert (d.Class, d.RegisterIndex, d.Columns) == (D3DXPC_VECTOR, s.RegisterIndex + 1, 4)
    (sp,) = table.GetConstantDesc(table.GetConstantByName("gMtrl", "specPower"))
    assert (sp.Class, sp.RegisterIndex) == (D3DXPC_SCALAR, s.RegisterIndex + 3)
    (a,) = table.GetConstantDesc("gArr")
    assert (a.Elements, a.RegisterCount) == (3, 3)
    (a1,) = table.GetConstantDesc("gArr[1]")
    assert (a1.Elements, a1.RegisterIndex) == (1, a.RegisterIndex + 1)
    assert table.GetConstantByName(None, "nothing") is None
    assert table.GetConstantByName(None, "gArr[3]") is None
    # the table read back from the bytecode is the same
    t2 = D3DXGetShaderConstantTable(buf)
    assert [vars(x) == vars(y) for x, y in zip(t2.GetConstantDesc("gMtrl.diffuse"),
                                                 table.GetConstantDesc("gMtrl.diffuse"))] == [True]


def test_constant_table_setters_write_registers():
    buf, errors, table = D3DXCompileShader(TABLE_SRC, len(TABLE_SRC), None, None, "main", "vs_2_0", 0)
    dev = RecordingDevice()
    M = D3DXMATRIX(*range(1, 17))
    table.SetMatrix(dev, "gWVP", M)
    base = table.GetConstantDesc("gWVP")[0].RegisterIndex
    # column-major: register j holds column j of the row-major D3DXMATRIX
    assert [dev.vs[base + j] for j in range(4)] == [(1, 5, 9, 13), (2, 6, 10, 14), (3, 7, 11, 15), (4, 8, 12, 16)]
    table.SetMatrix(dev, "gRow", M)
    rb = table.GetConstantDesc("gRow")[0].RegisterIndex
    assert dev.vs[rb] == (1, 2, 3, 4)
    table.SetFloat(dev, "gMtrl.specPower", 8.0)
    assert dev.vs[table.GetConstantDesc("gMtrl")[0].RegisterIndex + 3][0] == 8.0
    mtrl = np.arange(13, dtype=np.float32)                 # the 52-byte C++ Mtrl struct
    table.SetValue(dev, "gMtrl", mtrl, 52)
    sb = table.GetConstantDesc("gMtrl")[0].RegisterIndex
    assert dev.vs[sb + 1] == (4, 5, 6, 7) and dev.vs[sb + 3][0] == 12
    table.SetFloatArray(dev, "gArr", [1.5, 2.5, 3.5], 3)
    ab = table.GetConstantDesc("gArr")[0].RegisterIndex
    assert [dev.vs[ab + i][0] for i in range(3)] == [1.5, 2.5, 3.5]
    table.SetVector(dev, "gDef", (9, 8, 7, 6))
    # a float3 takes three components of the vector; the register's w is 0 (D3DX writes whole
    # registers; Wine shader.c test_setting_basic_table: SetVector into a scalar gives (x, 0, 0, 0))
    assert dev.vs[table.GetConstantDesc("gDef")[0].RegisterIndex] == (9, 8, 7, 0)
    dev2 = RecordingDevice()
    table.SetDefaults(dev2)
    assert dev2.vs == {table.GetConstantDesc("gDef")[0].RegisterIndex: (0.25, 0.5, 0.75, 0.0)}
    table.SetMatrix(dev, "gDef", M)          # a vector takes the first row (test_setting_basic_table)
    assert dev.vs[table.GetConstantDesc("gDef")[0].RegisterIndex] == (1, 2, 3, 0)
    with pytest.raises(D3DError):
        table.SetFloat(dev, "nothing", 1.0)


def test_uniform_registers_match_the_table():
    buf, _, table = D3DXCompileShader(TABLE_SRC, len(TABLE_SRC), None, None, "main", "vs_2_0", 0)
    prog = decode(buf.GetBufferPointer())
    used = {s.index for i in prog.code for s in i.srcs if s.reg_type == D3DSPR_CONST}
    wvp = table.GetConstantDesc("gWVP")[0].RegisterIndex
    assert {wvp, wvp + 1, wvp + 2, wvp + 3} <= used
    defs = {i.dst.index for i in prog.instructions if i.opcode == D3DSIO_DEF}
    tops = [table.GetConstantDesc(table.GetConstant(None, k))[0] for k in range(table.GetDesc().Constants)]
    assert not defs & {r for t in tops for r in range(t.RegisterIndex, t.RegisterIndex + t.RegisterCount)}


def test_the_compiler_folds_with_the_arithmetic_rules():
    """Constant expressions fold by docs/shader-arithmetic.md through d3d9emu.shader.rules:
    log2(0) is -FLT_MAX (R7), rsq(0) FLT_MAX (R5), 0 * inf is 0 (R2), lerp is R3's lrp order."""
    from d3d9emu.hlsl import arith
    fmax = float(np.finfo(np.float32).max)
    assert arith.evaluate("log", [[0.0]], 1) == [-fmax]
    assert arith.evaluate("rsq", [[0.0]], 1) == [fmax]
    assert arith.evaluate("mul", [[0.0], [float("inf")]], 1) == [0.0]
    assert arith.evaluate("lrp", [[0.25], [8.0], [4.0]], 1) == [5.0]
    assert arith.evaluate("dp3", [[1, 2, 3], [4, 5, 6]], 1) == [32.0]
