"""Bad input to the compiler and the effect runtime: each mistake is a D3DError naming the rule
(fxc's error code and position for source errors, D3DERR_INVALIDCALL with the reason for API
misuse), never a crash or a bare Python exception, and the device draws correctly afterwards."""
import os

import numpy as np
import pytest

from d3d9emu import (D3D_OK, D3DCLEAR_TARGET, D3DCLEAR_ZBUFFER, D3DDECL_END, D3DDECLTYPE_D3DCOLOR, D3DDECLTYPE_FLOAT3,
                     D3DDECLMETHOD_DEFAULT, D3DDECLUSAGE_COLOR, D3DDECLUSAGE_POSITION, D3DERR_INVALIDCALL,
                     D3DPT_TRIANGLESTRIP, D3DVERTEXELEMENT9, D3DXERR_INVALIDDATA, D3DXFX_LARGEADDRESSAWARE,
                     D3DXMATRIX, D3DXSHADER_ENABLE_BACKWARDS_COMPATIBILITY, E_FAIL, D3DError, D3DXCompileShader,
                     D3DXCreateEffect, D3DXCreateEffectFromFile)
from d3d9emu.testing import frame

FX = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "samples", "fx")
VS = "float4 main(float4 p : POSITION) : POSITION { %s }"


def compile_error(src, profile="vs_2_0", entry="main", flags=0):
    with pytest.raises(D3DError) as info:
        D3DXCompileShader(src, len(src), None, None, entry, profile, flags)
    err = info.value
    assert err.hr == E_FAIL
    assert str(err.errors).strip() in str(err)          # the message is the compiler output
    return str(err)


# ---------------------------------------------------------------- the compiler
@pytest.mark.parametrize("src,expected", [
    (VS % "return p +;", "memory(1,57): error X3000: syntax error: unexpected token ';'"),
    (VS % "return posL;", "memory(1,54-57): error X3004: undeclared identifier 'posL'"),
    (VS % "return p.q;", "error X3018: invalid subscript 'q'"),
    (VS % "return dot(p);", "error X3013: 'dot': no matching 1 parameter intrinsic function"),
    (VS % "struct S { float a; } s = (S)0; return p + s;", "error X3020"),
    ("float4 main(float4 p : FOO) : POSITION { return p; }", "error X4502: invalid vs_2_0 input semantic 'FOO'"),
    ("float4 main(float4 p : POSITION) : BAR { return p; }", "error X4502: invalid vs_2_0 output semantic 'BAR'"),
    ("float4 main(float4 p) : POSITION { return p; }", "error X3502: 'main': input parameter 'p' missing semantics"),
    ("float f(float x) { return x > 0 ? f(x - 1) : 0; }\n" + VS % "return p * f(p.x);",
     "error X3500: 'f': recursive functions not allowed"),
    ("float4 u;\n" + VS % "u = p; return u;",
     "error X3025: global variables are implicitly constant, enable compatibility mode to allow modification"),
    ("float4 other(float4 p : POSITION) : POSITION { return p; }", "error X3501: 'main': entrypoint not found"),
])
def test_source_errors(src, expected):
    assert expected in compile_error(src)


def test_every_error_in_one_pass():
    text = compile_error(VS % "float4 a = posL; float4 b = nrmL; return a + b;")
    assert "undeclared identifier 'posL'" in text and "undeclared identifier 'nrmL'" in text


def test_over_budget_and_unknown_targets():
    body = " ".join("r = r * r + %d.5;" % i for i in range(70))
    src = "float4 main(float4 p : TEXCOORD0) : COLOR { float4 r = p; %s return r; }" % body
    assert "error X5608: Compiled shader code uses too many arithmetic instruction slots" in compile_error(
        src, "ps_2_0")
    assert "Max. allowed by the target (ps_2_0) is 64" in compile_error(src, "ps_2_0")
    loop = "float4 main(float4 p : TEXCOORD0) : COLOR { float4 r = 0; for (int i = 0; i < p.x; i++) r += 1; " \
           "return r; }"
    assert "error X3511: unable to unroll loop" in compile_error(loop, "ps_2_0")
    assert "invalid target 'vs_9_9'" in compile_error(VS % "return p;", "vs_9_9")
    # and the compatibility flag lets a uniform be written, as fxc's
    src = "float4 u;\n" + VS % "u = p; return u;"
    D3DXCompileShader(src, len(src), None, None, "main", "vs_2_0", D3DXSHADER_ENABLE_BACKWARDS_COMPATIBILITY)


def test_effect_source_errors(device):
    for src, expected in (
            (b"technique T { pass P { VertexShader = compile vs_2_0 Missing(); } }",
             "error X3501: 'Missing': entrypoint not found"),
            (b"float4 VS(float4 p : POSITION) : POSITION { return p; }\n"
             b"technique T { pass P { VertexShader = compile vs_2_0 VS(); FrobMode = 3; } }",
             "error X3000: unrecognized state 'FrobMode'"),
            (b"float4 VS(float4 p : POSITION) : POSITION { return p }\ntechnique T { pass P { } }",
             "error X3000: syntax error")):
        with pytest.raises(D3DError) as info:
            D3DXCreateEffect(device, src, len(src), None, None, 0, None)
        assert info.value.hr == E_FAIL and expected in str(info.value) and expected in str(info.value.errors)
    with pytest.raises(D3DError) as info:
        D3DXCreateEffectFromFile(device, os.path.join(FX, "no_such_file.fx"), None, None, 0, None)
    assert info.value.hr == D3DXERR_INVALIDDATA
    assert draws_correctly(device)


# ---------------------------------------------------------------- the effect API, then a draw
COLOR_QUAD = np.zeros(4, [("p", "<f4", 3), ("c", "<u4")])
COLOR_QUAD["p"] = [[-1, -1, 0.5], [-1, 1, 0.5], [1, -1, 0.5], [1, 1, 0.5]]
COLOR_QUAD["c"] = 0xFF336699


def draws_correctly(dev):
    """color.fx on a screen-filling quad of vertex colour 0x336699: every pixel that colour."""
    fx, _ = D3DXCreateEffectFromFile(dev, os.path.join(FX, "color.fx"), None, None, 0, None)
    fx.SetMatrix("gWVP", D3DXMATRIX(*np.eye(4, dtype=np.float32).ravel()))
    decl = dev.CreateVertexDeclaration([
        D3DVERTEXELEMENT9(0, 0, D3DDECLTYPE_FLOAT3, D3DDECLMETHOD_DEFAULT, D3DDECLUSAGE_POSITION, 0),
        D3DVERTEXELEMENT9(0, 12, D3DDECLTYPE_D3DCOLOR, D3DDECLMETHOD_DEFAULT, D3DDECLUSAGE_COLOR, 0), D3DDECL_END()])
    dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0xFF000000, 1.0, 0)
    dev.SetVertexDeclaration(decl)
    for i in range(fx.Begin(0)):
        fx.BeginPass(i)
        dev.DrawPrimitiveUP(D3DPT_TRIANGLESTRIP, 2, COLOR_QUAD, 16)
        fx.EndPass()
    fx.End()
    img = frame(dev)
    fx.Release()
    decl.Release()
    return (img[..., :3] == [0x33, 0x66, 0x99]).all()


def invalid(call, *args):
    with pytest.raises(D3DError) as info:
        call(*args)
    assert info.value.hr == D3DERR_INVALIDCALL
    return str(info.value)


def test_effect_misuse_is_refused_and_the_device_still_draws(device):
    fx, _ = D3DXCreateEffectFromFile(device, os.path.join(FX, "pointlight.fx"), None, None, 0, None)
    other, _ = D3DXCreateEffectFromFile(device, os.path.join(FX, "pointlight.fx"), None, None, 0, None)
    tech = fx.GetTechniqueByName("PointLightTech")
    v3 = np.zeros(3, np.float32)
    # handles
    assert fx.GetParameterByName(None, "gNope") is None
    assert "unknown parameter 'gNope'" in invalid(fx.SetFloat, "gNope", 1.0)
    assert "handle is NULL" in invalid(fx.SetFloat, None, 1.0)
    assert "is not a parameter handle" in invalid(fx.SetFloat, tech, 1.0)
    assert "handle of another effect" in invalid(fx.SetFloat, other.GetParameterByName(None, "gSpecPower"), 1.0)
    assert "handle of another effect" in invalid(fx.SetValue, other.GetParameterByName(None, "gEyePosW"), v3, 12)
    assert "unknown technique" in invalid(fx.SetTechnique, fx.GetParameterByName(None, "gWVP"))
    assert "unknown technique 'Nope'" in invalid(fx.SetTechnique, "Nope")
    # values
    assert "8 bytes for 'gEyePosW', which has 12" in invalid(fx.SetValue, "gEyePosW", v3[:2], 8)
    assert "'gEyePosW' is not a matrix" in invalid(fx.SetMatrix, "gEyePosW", D3DXMATRIX())
    assert "'gWVP' is not a scalar or vector" in invalid(fx.SetVector, "gWVP", [1, 2, 3, 4])
    # passes
    assert "BeginPass(0) outside Begin/End" in invalid(fx.BeginPass, 0)
    assert "EndPass without BeginPass" in invalid(fx.EndPass)
    assert fx.Begin(0) == 1
    assert "has 1 passes, not 5" in invalid(fx.BeginPass, 5)
    fx.BeginPass(0)
    assert "while pass 'P0' is active" in invalid(fx.BeginPass, 0)
    assert fx.EndPass() == D3D_OK and fx.End() == D3D_OK
    # names are not handles when the effect says so
    big, _ = D3DXCreateEffectFromFile(device, os.path.join(FX, "pointlight.fx"), None, None,
                                      D3DXFX_LARGEADDRESSAWARE, None)
    invalid(big.SetFloat, "gSpecPower", 1.0)
    for e in (fx, other, big):
        e.Release()
    assert draws_correctly(device)
