"""What the fuzzer (tools/fuzz.py) found in the effect, constant-table and shader-text entry
points once it called them with the samples' effects and their handles: every bad argument was a
bare Python exception (int() of None, '<=' between int and str, 'D3DXMATRIX' object is not
iterable, a ValueError 'not in list' for another effect's technique, MemoryError). Each is now a
D3DError or a TypeError naming the parameter; each test failed before the fix."""
import numpy as np
import pytest

from d3d9emu import (D3DError, D3DERR_INVALIDCALL, D3DXAssembleShader, D3DXCompileShader, D3DXCreateBuffer,
                     D3DXCreateEffect, D3DXCreateEffectEx, D3DXDisassembleShader, D3DXERR_INVALIDDATA, D3DXMATRIX,
                     D3DXVECTOR4, E_OUTOFMEMORY, ID3DXConstantTable)
from d3d9emu.testing import make_device

SRC = """
float4x4 gWVP;
float4x4 gBones[2];
float4 gColor;
float4 gLights[3];
float gScale;
int gCount;
bool gFlags[2];
float gWeights[4];
struct VOut { float4 pos : POSITION0; float4 col : COLOR0; };
VOut VS(float3 p : POSITION0)
{
    VOut o;
    o.pos = mul(float4(p * gScale, 1.0f), mul(gBones[0], gWVP)) + gLights[gCount] * gWeights[1];
    o.col = gColor * (gFlags[1] ? 0.5f : 1.0f);
    return o;
}
float4 PS(float4 c : COLOR0) : COLOR { return c; }
technique T0 { pass P0 { vertexShader = compile vs_2_0 VS(); pixelShader = compile ps_2_0 PS(); } }
technique T1 { pass P0 { vertexShader = compile vs_2_0 VS(); } }
"""


@pytest.fixture
def dev():
    return make_device(16, 16)


@pytest.fixture
def fx(dev):
    return D3DXCreateEffect(dev, SRC, len(SRC), None, None, 0, None)[0]


@pytest.fixture
def ctab():
    return D3DXCompileShader(SRC, len(SRC), None, None, "VS", "vs_2_0", 0)[2]


def type_error_naming(name, fn, *args):
    with pytest.raises(TypeError) as e:
        fn(*args)
    assert name in str(e.value), str(e.value)


def test_effect_array_setters_name_their_data(fx):
    # was: int() argument must be ... not 'NoneType' / could not convert string to float
    type_error_naming("pb", fx.SetBoolArray, "gFlags", None, 2)
    type_error_naming("pn", fx.SetIntArray, "gCount", ["1"], 1)
    type_error_naming("pf", fx.SetFloatArray, "gWeights", [D3DXMATRIX(), "x"], 4)
    type_error_naming("pn", fx.SetIntArray, "gCount", [float("inf")], 1)
    type_error_naming("Count", fx.SetFloatArray, "gWeights", [1.0] * 4, None)
    fx.SetFloatArray("gWeights", D3DXVECTOR4(1, 2, 3, 4), 4)          # C: (float*)&v
    assert list(fx.GetFloatArray("gWeights", 4)) == [1, 2, 3, 4]
    fx.SetBoolArray("gFlags", np.array([0, 1]), 2)
    assert list(fx.GetBoolArray("gFlags", 2)) == [0, 1]


def test_effect_scalars_refuse_what_c_cannot_pass(fx):
    type_error_naming("n", fx.SetInt, "gCount", float("inf"))        # was OverflowError
    type_error_naming("f", fx.SetFloat, "gScale", "1.5")
    with pytest.raises(D3DError) as e:
        fx.SetInt("gCount", 2 ** 40)
    assert e.value.hr == D3DERR_INVALIDCALL


def test_effect_vectors_and_matrices_name_the_pointer(fx):
    type_error_naming("pVector", fx.SetVector, "gColor", [1.0, 2.0, 3.0])          # expected at least 4 floats
    type_error_naming("pVector", fx.SetVector, "gColor", make_device(4, 4).GetBackBuffer(0, 0, 0))
    type_error_naming("pMatrix", fx.SetMatrixTranspose, "gWVP", b"\0" * 64)
    type_error_naming("Count", fx.SetMatrixArray, "gBones", [D3DXMATRIX()], "2")
    type_error_naming("pVector", fx.SetVectorArray, "gLights", [D3DXVECTOR4()], 2)
    type_error_naming("ppMatrix", fx.SetMatrixPointerArray, "gBones", [None, None], 2)
    m = D3DXMATRIX()
    m.m[0][0] = 2.0
    fx.SetMatrixArray("gBones", m, 1)               # one matrix: a pointer to the first (was: not iterable)
    assert fx.GetMatrixArray("gBones", 1)[0].m[0][0] == 2.0
    fx.SetVectorArray("gLights", np.arange(12, dtype=np.float32).reshape(3, 4), 3)
    assert fx.GetVectorArray("gLights", 3)[2].w == 11.0


def test_effect_set_and_get_value_check_their_buffers(fx):
    type_error_naming("Bytes", fx.SetValue, "gColor", D3DXVECTOR4(), "16")          # was '<=' int and str
    type_error_naming("pData", fx.SetValue, "gScale", 5, 4)
    type_error_naming("pData", fx.GetValue, "gColor", b"\0" * 16, 16)               # read-only memory
    out = bytearray(16)
    fx.SetVector("gColor", D3DXVECTOR4(1, 2, 3, 4))
    fx.GetValue("gColor", out, 16)
    assert np.frombuffer(bytes(out), np.float32).tolist() == [1, 2, 3, 4]


def test_effect_get_array_fills_a_list_or_refuses(fx):
    fx.SetFloatArray("gWeights", [1, 2, 3, 4], 4)
    out = [0.0] * 4
    fx.GetFloatArray("gWeights", out, 4)           # was silently left as it was
    assert out == [1, 2, 3, 4]
    type_error_naming("GetFloatArray", fx.GetFloatArray, "gWeights", (0,) * 4, 4)


def test_another_effects_technique_is_unknown(dev, fx):
    other = D3DXCreateEffect(dev, SRC, len(SRC), None, None, 0, None)[0]
    t = other.GetTechnique(1)
    for call in (lambda: fx.FindNextValidTechnique(t), lambda: fx.SetTechnique(t)):   # was ValueError: not in list
        with pytest.raises(D3DError) as e:
            call()
        assert e.value.hr == D3DERR_INVALIDCALL
    fx.SetTechnique(fx.GetTechnique(1))
    assert fx.CloneEffect(dev).GetCurrentTechnique().name == "T1"


def test_effect_indices_names_and_devices(dev, fx):
    type_error_naming("Index", fx.GetTechnique, "1")               # was '<=' int and str
    type_error_naming("Index", fx.GetFunction, b"")
    type_error_naming("Index", fx.GetParameter, None, 0.5)
    type_error_naming("pName", fx.GetParameterByName, None, 3.0)   # was len() of float
    type_error_naming("pName", fx.GetAnnotationByName, "gWVP", 1.5)
    type_error_naming("pDevice", fx.CloneEffect, "device")         # was AttributeError
    type_error_naming("pDevice", D3DXCreateEffect, "device", SRC, len(SRC), None, None, 0, None)
    type_error_naming("pSkipConstants", D3DXCreateEffectEx, dev, SRC, len(SRC), None, None, 5, 0, None)
    assert fx.Begin(0) == 1
    fx.BeginPass(np.int32(0))                       # a numpy integer is a UINT (was refused)
    fx.EndPass()
    fx.End()


def test_constant_table_arguments(dev, ctab):
    type_error_naming("pDevice", ctab.SetFloat, 7, "gScale", 1.0)   # was AttributeError
    type_error_naming("pDevice", ctab.SetDefaults, "device")
    type_error_naming("pb", ctab.SetBoolArray, dev, "gFlags", None, 2)
    type_error_naming("pn", ctab.SetIntArray, dev, "gCount", ["red"], 1)
    type_error_naming("pVector", ctab.SetVector, dev, "gColor", [1.0, 2.0, 3.0])
    type_error_naming("Count", ctab.SetMatrixArray, dev, "gBones", [D3DXMATRIX()], None)
    type_error_naming("Bytes", ctab.SetValue, dev, "gColor", b"\0" * 16, "16")
    type_error_naming("pData", ctab.SetValue, dev, "gColor", 3, 16)
    type_error_naming("Index", ctab.GetConstant, None, "0")
    type_error_naming("pName", ctab.GetConstantByName, None, 1.5)
    m = D3DXMATRIX()
    m.m[1][1] = 3.0
    assert ctab.SetMatrixArray(dev, "gBones", m, 1) == 0    # one matrix for a pointer (was: not iterable)
    with pytest.raises(D3DError) as e:
        ID3DXConstantTable.from_ctab(b"nonsense", None)     # was ValueError
    assert e.value.hr == D3DXERR_INVALIDDATA
    type_error_naming("payload", ID3DXConstantTable.from_ctab, 1.5, None)


def test_shader_text_and_buffers():
    text = "vs_2_0\ndcl_position v0\nmov oPos, v0\n"
    buf, _ = D3DXAssembleShader(text, len(text), None, None, 0)
    type_error_naming("pComments", D3DXDisassembleShader, buf.GetBufferPointer(), False, 7)   # str + int
    type_error_naming("Flags", D3DXAssembleShader, text, len(text), None, None, D3DXMATRIX())
    with pytest.raises(D3DError) as e:
        D3DXCreateBuffer(2 ** 40)                   # was MemoryError
    assert e.value.hr == E_OUTOFMEMORY
