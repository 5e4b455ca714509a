"""ID3DXEffect: creation, handles and names, techniques, pass states, Begin/End state saving,
CommitChanges, pools. Expectations are Windows behaviour as Wine's dlls/d3dx9_36/tests/effect.c
records it (the test each block follows is named); the device is a real d3d9emu device whose
shader calls effect_devices.py logs (and which stands in for the texture calls)."""
import ctypes
import glob
import os

import numpy as np
import pytest

from d3d9emu import (D3DError, D3DERR_INVALIDCALL, D3DFILL_SOLID, D3DFILL_WIREFRAME,
                     D3DLIGHT9, D3DLIGHT_DIRECTIONAL, D3DRS_ALPHAFUNC, D3DRS_BLENDOP, D3DRS_FILLMODE,
                     D3DRS_FOGDENSITY, D3DRS_ZENABLE, D3DSAMP_MIPFILTER, D3DTEXF_LINEAR, D3DTS_VIEW, D3DTSS_ALPHAOP,
                     D3DTS_WORLDMATRIX, D3DXCreateEffect, D3DXCreateEffectEx, D3DXCreateEffectFromFile,
                     D3DXCreateEffectPool, D3DXERR_INVALIDDATA, D3DXFX_DONOTSAVESHADERSTATE, D3DXFX_DONOTSAVESTATE,
                     D3DXFX_LARGEADDRESSAWARE, D3DXFX_NOT_CLONEABLE, D3DXMATRIX, D3DXSHADER_DEBUG, D3DXVECTOR4,
                     D3DXCOLOR, D3DXVECTOR3,
                     D3D_OK, E_FAIL, E_NOTIMPL)
from d3d9emu.hlsl import api as hlsl_api
from d3d9emu import D3DSAMP_MIPFILTER, D3DTEXF_LINEAR, D3DTEXF_NONE, D3DTOP_DISABLE, D3DTSS_ALPHAOP
from d3d9emu.testing import make_device
from effect_devices import bregs, effect_device, fregs, iregs, tokens

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
FX = sorted(glob.glob(os.path.join(ROOT, "samples", "fx", "*.fx")))


def create(dev, src, flags=0, pool=None):
    fx, errors = D3DXCreateEffect(dev, src, len(src), None, None, flags, pool)
    return fx


def hr_of(fn, *args):
    with pytest.raises(D3DError) as e:
        fn(*args)
    return e.value.hr


# ---- creation ------------------------------------------------------------------------------
def test_create_effect_arguments_and_errors(tmp_path):
    """test_create_effect_and_pool, test_create_effect_from_file, test_effect_compilation_errors."""
    dev = effect_device()
    src = "technique t { pass p { } }"
    assert hr_of(D3DXCreateEffect, None, src, len(src), None, None, 0, None) == D3DERR_INVALIDCALL
    assert hr_of(D3DXCreateEffect, dev, None, 0, None, None, 0, None) == D3DERR_INVALIDCALL
    assert hr_of(D3DXCreateEffect, dev, src, 0, None, None, 0, None) == E_FAIL
    fx, errors = D3DXCreateEffect(dev, src, len(src), None, None, 0, None)
    assert errors is None and fx.GetDesc().Techniques == 1
    assert hr_of(D3DXCreateEffectFromFile, dev, str(tmp_path / "missing.fx"), None, None, 0, None) == \
        D3DXERR_INVALIDDATA
    bad = "float4 VS(float4 p : POSITION) : POSITION { return post; }\ntechnique t { pass p { " \
          "VertexShader = compile vs_2_0 VS(); } }"
    with pytest.raises(D3DError) as e:
        D3DXCreateEffect(dev, bad, len(bad), None, None, 0, None)
    assert e.value.hr == E_FAIL and "memory(1,52-55): error X3004: undeclared identifier 'post'" in str(e.value)
    assert "X3004" in str(e.value.errors)
    # include handler, and the file's folder by default
    (tmp_path / "common.fxh").write_text("float4x4 gWVP;\n")
    (tmp_path / "a.fx").write_text('#include "common.fxh"\nfloat4 VS(float4 p : POSITION) : POSITION '
                                   '{ return mul(p, gWVP); }\ntechnique t { pass p { VertexShader = compile '
                                   'vs_2_0 VS(); } }\n')
    fx, _ = D3DXCreateEffectFromFile(dev, str(tmp_path / "a.fx"), None, None, 0, None)
    assert fx.GetParameterByName(None, "gWVP") is not None
    fx.Release()


@pytest.mark.parametrize("path", FX, ids=[os.path.basename(p) for p in FX])
def test_textbook_effects_create_and_run_their_passes(path):
    """Every effect of the samples loads; the first technique is current without SetTechnique
    (the lecture's point and spot light demos never call it); each pass binds both shaders and
    uploads the parameters' values to the registers the constant tables name."""
    dev = effect_device()
    fx, errors = D3DXCreateEffectFromFile(dev, path, None, None, D3DXSHADER_DEBUG, None)
    if os.path.basename(path) == "ambientdiffuse.fx":
        assert "warning X3206: implicit truncation of vector type" in str(errors)    # warnings on success
    else:
        assert errors is None
    tech = fx.GetCurrentTechnique()
    assert tech is fx.GetTechnique(0)
    rng = np.random.default_rng(1)
    for k in range(fx.GetDesc().Parameters):
        p = fx.GetParameter(None, k)
        d = fx.GetParameterDesc(p)
        if d.Class == 2 and d.Rows == 4 and d.Columns == 4:
            fx.SetMatrix(p, D3DXMATRIX(*rng.normal(size=16)))
        elif d.Class in (0, 1):
            fx.SetFloatArray(p, rng.normal(size=d.Columns), d.Columns)
    n = fx.Begin(0)
    for i in range(n):
        fx.BeginPass(i)
        desc = fx.GetPassDesc(fx.GetPass(tech, i))
        vs, ps = dev.GetVertexShader(), dev.GetPixelShader()
        assert vs is not None and ps is not None
        assert tokens(vs) == tuple(np.frombuffer(desc.pVertexShaderFunction, np.uint32))
        for shader, regs in ((vs, fregs(dev)), (ps, fregs(dev, "ps"))):
            table = hlsl_api.D3DXGetShaderConstantTable(bytes(np.asarray(tokens(shader), np.uint32)))
            for c in range(table.GetDesc().Constants):
                cd = table.GetConstantDesc(table.GetConstant(None, c))[0]
                value = fx.GetFloatArray(cd.Name, cd.Bytes // 4)
                got = regs[cd.RegisterIndex:cd.RegisterIndex + cd.RegisterCount]
                if cd.Class == 3:             # column-major matrix: register j holds column j
                    want = value.reshape(cd.Rows, cd.Columns).T
                    assert np.array_equal(got[:, :cd.Rows], want), cd.Name
                else:
                    assert np.array_equal(got[0, :cd.Columns], value[:cd.Columns]), cd.Name
        fx.EndPass()
    fx.End()


# ---- names ---------------------------------------------------------------------------------
NAMES_SRC = """float a = 2.1;
float b[1];
float c <float d = 3;>;
struct {float e;} f;
float g <float h[1] = {3};>;
struct s {float j;};
float i <s k[1] = {4};>;
technique t <s l[1] = {5};> { pass p <s m[1] = {6};> { } }
"""


def test_parameter_and_annotation_names():
    """test_effect_variable_names."""
    fx = create(effect_device(), NAMES_SRC)
    G = fx.GetParameterByName
    assert G(None, None) is None and G(None, "invalid1") is None and G("invalid1", None) is None
    a = G(None, "a")
    assert a is not None and G("a", None) is a
    for bad in ("a.", "a.invalid", "a[]", "a[0]", "a@", "a@invalid"):
        assert G(None, bad) is None and G(bad, None) is None, bad
    for parent, name in (("a", "."), ("a", ".invalid"), ("a.", "invalid"), ("a", "invalid"), ("a", "[0]"),
                         ("a", "@invalid"), ("a@", "invalid")):
        assert G(parent, name) is None, (parent, name)
    assert fx.GetParameterElement("a", 0) is None
    assert fx.GetAnnotationByName("a", None) is None and fx.GetAnnotation("a", 0) is None
    b0 = G(None, "b[0]")
    assert b0 is not None and G("b[0]", None) is b0 and fx.GetParameterElement("b", 0) is b0
    assert G("b", "[0]") is None and G(None, "b[1]") is None and fx.GetParameterElement("b", 1) is None
    cd = G(None, "c@d")
    assert cd is not None and G("c@d", None) is cd and fx.GetAnnotationByName("c", "d") is cd
    assert fx.GetAnnotation("c", 0) is cd and fx.GetAnnotation("c", 1) is None
    assert G("c", "@d") is None and G("c@", "d") is None and fx.GetAnnotationByName("c", "invalid") is None
    fe = G(None, "f.e")
    assert fe is not None and G("f.e", None) is fe and G("f", "e") is fe
    assert G("f", ".e") is None and G("f.", "e") is None and G(None, "f.invalid") is None
    gh = G(None, "g@h[0]")
    assert gh is not None and fx.GetAnnotationByName("g", "h[0]") is gh
    assert fx.GetParameterElement("g@h", 0) is gh and fx.GetParameterElement(fx.GetAnnotation("g", 0), 0) is gh
    ikj = G(None, "i@k[0].j")
    assert ikj is not None and fx.GetAnnotationByName("i", "k[0].j") is ikj
    assert G(fx.GetParameterElement("i@k", 0), "j") is ikj
    assert fx.GetFloat(ikj) == 4.0
    assert fx.GetFloat(fx.GetAnnotationByName("t", "l[0].j")) == 5.0
    assert fx.GetFloat(fx.GetAnnotationByName(fx.GetPassByName("t", "p"), "m[0].j")) == 6.0
    assert fx.GetFloat("c@d") == 3.0 and abs(fx.GetFloat("a") - 2.1) < 1e-6


def test_semantics_members_and_large_address_aware():
    src = ("struct Mtrl { float4 ambient : AMB; float4 diffuse; float4 spec; float specPower; };\n"
           "uniform extern Mtrl gMtrl : MATERIAL; float4x4 gWVP : WORLDVIEWPROJECTION;\n"
           "technique T { pass P { } }")
    dev = effect_device()
    fx = create(dev, src)
    assert fx.GetParameterBySemantic(None, "worldviewprojection") is fx.GetParameterByName(None, "gWVP")
    m = fx.GetParameterBySemantic(None, "MATERIAL")
    d = fx.GetParameterDesc(m)
    assert (d.Class, d.StructMembers, d.Bytes) == (5, 4, 52)          # 52 bytes: no register padding
    assert fx.GetParameterBySemantic(m, "AMB") is fx.GetParameter(m, 0)
    assert fx.GetParameterDesc(fx.GetParameter(m, 3)).Name == "specPower"
    # SetValue of the C++ struct, 52 bytes: members packed
    vals = np.arange(13, dtype=np.float32)
    fx.SetValue("gMtrl", vals, 52)
    assert list(fx.GetVector("gMtrl.spec")) == [8, 9, 10, 11] and fx.GetFloat("gMtrl.specPower") == 12
    assert hr_of(fx.SetValue, "gMtrl", vals, 48) == D3DERR_INVALIDCALL
    # D3DXFX_LARGEADDRESSAWARE: names are not handles (test_effect_large_address_aware_flag)
    fx2 = create(dev, src, D3DXFX_LARGEADDRESSAWARE)
    h = fx2.GetParameterByName(None, "gWVP")
    fx2.SetMatrix(h, D3DXMATRIX())
    assert hr_of(fx2.SetMatrix, "gWVP", D3DXMATRIX()) == D3DERR_INVALIDCALL


# ---- techniques --------------------------------------------------------------------------------
def test_techniques():
    """test_effect_find_next_valid_technique (a device that runs everything), SetTechnique."""
    src = ("float4 VS(float4 p : POSITION) : POSITION { return p; }\n"
           "technique tech0 { pass p0 { LightEnable[0] = FALSE; FogEnable = FALSE; } }\n"
           "technique tech1 { pass p0 { VertexShader = compile vs_2_0 VS(); } pass p1 { } }\n"
           "technique tech2 { pass p0 { VertexShader = compile vs_3_0 VS(); } }")
    dev = effect_device()
    fx = create(dev, src)
    vs3 = dev.GetDeviceCaps().VertexShaderVersion & 0xFFFF >= 0x300
    t0, t1 = fx.GetTechnique(0), fx.GetTechnique(1)
    assert fx.GetTechnique(3) is None and fx.GetTechniqueByName("tech1") is t1
    assert fx.GetCurrentTechnique() is t0
    assert fx.GetTechniqueDesc("tech1").Passes == 2 and fx.GetTechniqueDesc(t0).Name == "tech0"
    assert fx.FindNextValidTechnique(None) is t0 and fx.FindNextValidTechnique(t0) is t1
    # tech2 is valid where the caps report vs_3_0
    assert fx.FindNextValidTechnique(t1) is (fx.GetTechnique(2) if vs3 else None)
    assert hr_of(fx.FindNextValidTechnique, "nope") == D3DERR_INVALIDCALL
    assert fx.ValidateTechnique("tech1") == D3D_OK
    if not vs3:
        assert hr_of(fx.ValidateTechnique, "tech2") == E_FAIL
    assert hr_of(fx.ValidateTechnique, "missing_technique") == D3DERR_INVALIDCALL
    assert hr_of(fx.SetTechnique, "nope") == D3DERR_INVALIDCALL
    fx.SetTechnique("tech1")
    assert fx.GetCurrentTechnique() is t1 and fx.Begin(0) == 2
    fx.End()
    assert fx.GetPass(t1, 1) is fx.GetPassByName("tech1", "p1") and fx.GetPass(t1, 2) is None
    assert fx.GetPassDesc(fx.GetPass(t0, 0)).pVertexShaderFunction is None
    assert fx.GetFunctionByName("VS") is fx.GetFunction(0) and fx.GetFunctionDesc("VS").Name == "VS"


# ---- pass states and Begin/End -----------------------------------------------------------------
STATES_SRC = """
float4x4 camera : VIEW = {4.0,0.0,0.0,0.0, 0.0,0.0,0.0,0.0, 0.0,0.0,0.0,0.0, 0.0,0.0,0.0,6.0};
sampler sampler1 = sampler_state { MipFilter = LINEAR; };
float4 VS(float4 p : POSITION) : POSITION { return p; }
technique tech0
{
   pass p0
   {
       vertexshader = compile vs_2_0 VS();
       VertexShaderConstant1[3] = {2,2,2,2};
       BlendOp = 2;
       AlphaOp[3] = 4;
       ZEnable = true;
       WorldTransform[1]={2.0,0.0,0.0,0.0, 0.0,0.0,0.0,0.0, 0.0,0.0,0.0,0.0, 0.0,0.0,0.0,4.0};
       ViewTransform=(camera);
       LightEnable[2] = TRUE;
       LightType[2] = POINT;
       LightPosition[2] = {4.0f, 5.0f, 6.0f};
       Sampler[1] = sampler1;
   }
}
"""


def matrix_of(*diag16):
    return np.array(D3DXMATRIX(*diag16).m)


def test_pass_states_and_what_end_restores():
    """test_effect_states: a pass's states reach the device at BeginPass and stay until End,
    which restores what Begin saved - only the states the passes set."""
    dev = effect_device(textures=True)
    fx = create(dev, STATES_SRC)
    light = D3DLIGHT9()
    light.Type = D3DLIGHT_DIRECTIONAL
    dev.SetLight(2, light)
    dev.LightEnable(2, False)
    dev.SetRenderState(D3DRS_BLENDOP, 1)
    dev.SetRenderState(D3DRS_ALPHAFUNC, 1)
    assert fx.Begin(0) == 1
    dev.SetRenderState(D3DRS_BLENDOP, 3)
    dev.SetRenderState(D3DRS_ALPHAFUNC, 2)
    fx.End()
    assert dev.GetRenderState(D3DRS_BLENDOP) == 1          # saved even though no pass ran
    assert dev.GetRenderState(D3DRS_ALPHAFUNC) == 2        # not a state of the pass
    dev.SetSamplerState(1, D3DSAMP_MIPFILTER, 0)
    dev.SetRenderState(D3DRS_ZENABLE, 0)
    test_mat = D3DXMATRIX(-1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0)
    dev.SetTransform(D3DTS_WORLDMATRIX(1), test_mat)
    fx.Begin(0)
    assert np.array_equal(np.array(dev.GetTransform(D3DTS_WORLDMATRIX(1)).m), np.array(test_mat.m))
    fx.BeginPass(0)
    assert np.array_equal(np.array(dev.GetTransform(D3DTS_WORLDMATRIX(1)).m),
                          matrix_of(2, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 4))
    assert np.array_equal(np.array(dev.GetTransform(D3DTS_VIEW).m),
                          matrix_of(4, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 6))
    assert dev.GetRenderState(D3DRS_BLENDOP) == 2
    assert tokens(dev.GetVertexShader()) == tuple(np.frombuffer(
        fx.GetPassDesc(fx.GetPass(0, 0) if False else fx.GetPass("tech0", 0)).pVertexShaderFunction, np.uint32))
    assert dev.GetLightEnable(2)
    pos = dev.GetLight(2).Position
    assert (pos.x, pos.y, pos.z) == (4, 5, 6)
    assert list(dev.GetVertexShaderConstantF(3, 1)) == [2, 2, 2, 2]
    fx.EndPass()
    assert dev.GetRenderState(D3DRS_BLENDOP) == 2 and dev.GetRenderState(D3DRS_ZENABLE)   # EndPass keeps
    assert dev.GetSamplerState(1, D3DSAMP_MIPFILTER) == D3DTEXF_LINEAR
    assert dev.GetTextureStageState(3, D3DTSS_ALPHAOP) == 4
    fx.End()
    assert np.array_equal(np.array(dev.GetTransform(D3DTS_WORLDMATRIX(1)).m), np.array(test_mat.m))
    assert not dev.GetLightEnable(2)
    assert dev.GetVertexShader() is None and dev.GetSamplerState(1, D3DSAMP_MIPFILTER) == 0
    # released without End: nothing is restored
    dev.SetRenderState(D3DRS_BLENDOP, 1)
    fx.Begin(0)
    dev.SetRenderState(D3DRS_BLENDOP, 3)
    fx.Release()
    assert dev.GetRenderState(D3DRS_BLENDOP) == 3


def test_texture_states_reach_the_real_device():
    """The device's own SetSamplerState / SetTextureStageState (d3d9emu/samplers.py,
    texstages.py) take the pass's texture states at BeginPass, and End restores them."""
    dev = make_device()
    fx = create(dev, STATES_SRC)
    fx.Begin(0)
    fx.BeginPass(0)
    assert dev.GetTextureStageState(3, D3DTSS_ALPHAOP) == 4
    assert dev.GetSamplerState(1, D3DSAMP_MIPFILTER) == D3DTEXF_LINEAR
    fx.EndPass()
    fx.End()
    assert dev.GetTextureStageState(3, D3DTSS_ALPHAOP) == D3DTOP_DISABLE
    assert dev.GetSamplerState(1, D3DSAMP_MIPFILTER) == D3DTEXF_NONE


def test_heightcolor_wireframe_is_undone_by_end():
    """heightcolor.fx's pass sets FillMode = WireFrame; End restores solid (and the shaders);
    D3DXFX_DONOTSAVESTATE leaves the pass's states; D3DXFX_DONOTSAVESHADERSTATE restores the
    render states but not the shaders."""
    dev = effect_device()
    fx, _ = D3DXCreateEffectFromFile(dev, os.path.join(ROOT, "samples", "fx", "heightcolor.fx"), None, None, 0,
                                     None)
    for flags, fill_after, shader_after in ((0, D3DFILL_SOLID, False), (D3DXFX_DONOTSAVESTATE, D3DFILL_WIREFRAME, True),
                                            (D3DXFX_DONOTSAVESHADERSTATE, D3DFILL_SOLID, True)):
        dev.SetRenderState(D3DRS_FILLMODE, D3DFILL_SOLID)
        dev.SetVertexShader(None)
        fx.Begin(flags)
        fx.BeginPass(0)
        assert dev.GetRenderState(D3DRS_FILLMODE) == D3DFILL_WIREFRAME
        fx.EndPass()
        fx.End()
        assert dev.GetRenderState(D3DRS_FILLMODE) == fill_after, flags
        assert (dev.GetVertexShader() is not None) == shader_after, flags


def test_pass_call_order_errors():
    dev = effect_device()
    fx = create(dev, STATES_SRC.replace("Sampler[1] = sampler1;", "").replace("AlphaOp[3] = 4;", ""))
    assert hr_of(fx.BeginPass, 0) == D3DERR_INVALIDCALL          # outside Begin
    assert hr_of(fx.EndPass) == D3DERR_INVALIDCALL
    assert fx.End() == D3D_OK                                    # End without Begin: D3D_OK
    assert fx.CommitChanges() == D3D_OK                          # outside a pass: nothing
    fx.Begin(0)
    assert hr_of(fx.BeginPass, 1) == D3DERR_INVALIDCALL
    fx.BeginPass(0)
    assert hr_of(fx.BeginPass, 0) == D3DERR_INVALIDCALL          # a pass is active
    fx.EndPass()
    assert hr_of(fx.EndPass) == D3DERR_INVALIDCALL
    fx.End()
    assert fx.OnLostDevice() == D3D_OK and fx.OnResetDevice() == D3D_OK
    d2 = fx.GetDevice()
    assert d2 is dev
    d2.Release()


def test_unknown_states_and_values_are_compile_errors():
    dev = effect_device()
    for body, needle in (("FillMod = WireFrame;", "unrecognized state 'FillMod'"),
                         ("FillMode = Wirefram;", "'Wirefram' is not a value of this state"),
                         ("LightType[gX] = POINT;", "must be a non-negative integer constant")):
        src = "float gX;\ntechnique t { pass p { %s } }" % body
        with pytest.raises(D3DError) as e:
            create(dev, src)
        assert needle in str(e.value), body


# ---- CommitChanges -------------------------------------------------------------------------------
COMMIT_SRC = """
uniform extern float4x4 gWVP;
uniform extern float4 gA;
uniform extern float4 gB;
uniform extern float4 gC;
uniform extern float gDensity = 0.25;
float4 VS(float4 p : POSITION, out float4 c : COLOR0) : POSITION { c = gA + gB + gC; return mul(p, gWVP); }
technique t { pass p { VertexShader = compile vs_2_0 VS(); FogDensity = gDensity; ZFunc = LESS; } }
"""


def test_commitchanges_sends_only_what_changed():
    """test_effect_commitchanges: a setter changes the effect's value only; CommitChanges sends the
    constants of changed parameters (and the states that read them) and nothing else, so a draw
    without it uses the old registers."""
    dev = effect_device()
    fx = create(dev, COMMIT_SRC)
    fx.Begin(0)
    fx.BeginPass(0)
    assert dev.GetRenderState(D3DRS_FOGDENSITY) == int(np.float32(0.25).view(np.uint32))
    M = D3DXMATRIX(*range(1, 17))
    before = fregs(dev)
    fx.SetMatrix("gWVP", M)
    assert np.array_equal(fregs(dev), before)                  # not sent yet: a draw would see the old one
    dev.calls.clear()
    dev.SetRenderState(D3DRS_FOGDENSITY, 0)
    dev.SetRenderState(D3DRS_ZENABLE, 0)
    fx.CommitChanges()
    assert dev.calls == [("SetVertexShaderConstantF", 0, 4)]   # the matrix, nothing else
    assert np.array_equal(fregs(dev)[0:4], np.array(M.m).T)
    assert dev.GetRenderState(D3DRS_FOGDENSITY) == 0           # its parameter did not change
    dev.calls.clear()
    for h, v in (("gA", (1, 2, 3, 4)), ("gB", (5, 6, 7, 8)), ("gC", (9, 10, 11, 12))):
        fx.SetVector(h, D3DXVECTOR4(*v))
    fx.SetFloat("gDensity", 0.5)
    fx.CommitChanges()
    consts = [c for c in dev.calls if c[0] == "SetVertexShaderConstantF"]
    assert consts == [("SetVertexShaderConstantF", 4, 3)]      # three adjacent registers in one call
    assert dev.GetRenderState(D3DRS_FOGDENSITY) == int(np.float32(0.5).view(np.uint32))
    dev.calls.clear()
    fx.CommitChanges()                                         # nothing changed since
    assert dev.calls == []
    fx.EndPass()
    fx.End()


def test_shader_state_is_not_resent_by_commitchanges():
    """test_effect_commitchanges / test_refcount: CommitChanges re-sends only what changed, so a
    shader the program unbound by hand stays unbound; BeginPass binds it again."""
    dev = effect_device()
    fx = create(dev, COMMIT_SRC)
    fx.Begin(0)
    fx.BeginPass(0)
    dev.SetVertexShader(None)
    fx.SetVector("gA", D3DXVECTOR4(1, 1, 1, 1))
    fx.CommitChanges()
    assert dev.GetVertexShader() is None
    fx.EndPass()
    fx.BeginPass(0)
    assert dev.GetVertexShader() is not None
    fx.EndPass()
    fx.End()


def test_int_and_bool_parameters_reach_int_and_bool_registers():
    src = ("uniform int gCount; uniform bool gOn; uniform float4 gK;\n"
           "float4 VS(float4 p : POSITION, out float4 c : COLOR0) : POSITION {\n"
           "  c = 0; for (int i = 0; i < gCount; ++i) c += gK; if (gOn) c *= 2; return p; }\n"
           "technique t { pass p { VertexShader = compile vs_2_0 VS(); } }")
    dev = effect_device()
    fx = create(dev, src)
    fx.SetInt("gCount", 3)
    fx.SetBool("gOn", True)
    fx.Begin(0)
    fx.BeginPass(0)
    assert list(iregs(dev)[0]) == [3, 0, 1, 0] and bregs(dev)[0] == 1
    fx.SetInt("gCount", 5)
    fx.SetBool("gOn", False)
    dev.calls.clear()
    fx.CommitChanges()
    assert ("SetVertexShaderConstantI", 0, 1) in dev.calls and ("SetVertexShaderConstantB", 0, 1) in dev.calls
    assert list(iregs(dev)[0]) == [5, 0, 1, 0] and bregs(dev)[0] == 0
    fx.EndPass()
    fx.End()


DIRECT_SRC = """
uniform extern float4x4 gWVP;
uniform extern row_major float4x4 gRow;
uniform extern float4x3 gSkin[3];
uniform extern float3 gEye = {7, 8, 9};
uniform extern float gS = 0.5;
uniform extern float2 gArr[3];
uniform extern int gCount = 2;
uniform extern int gAsFloat = 3;
uniform extern bool gOn = true;
uniform extern bool gOnF = true;
struct L { float3 dir; float4 col; };
uniform extern L gL;
float4 VS(float4 p : POSITION, int4 ix : BLENDINDICES, out float4 c : COLOR0,
          out float4 t : TEXCOORD0) : POSITION {
  c = gL.col * gS + float4(gEye, gAsFloat) + float4(gArr[0], gArr[2]) + float4(gL.dir, 0);
  for (int i = 0; i < gCount; ++i) c += 1;
  if (gOn) c *= 2;
  t = float4(mul(p, gSkin[ix.x]), gOnF ? 1 : 0);
  return mul(mul(p, gWVP), gRow);
}
float4 PS(float4 c : COLOR0) : COLOR { return c * gS + gEye.x; }
technique t { pass p { VertexShader = compile vs_2_0 VS(); PixelShader = compile ps_2_0 PS(); } }
"""


def _all_registers(dev):
    return [fregs(dev, "vs"), iregs(dev, "vs"), bregs(dev, "vs"), fregs(dev, "ps"), iregs(dev, "ps"),
            bregs(dev, "ps")]


def _direct_run(dev, fx):
    """BeginPass, a change of every parameter and CommitChanges: the register files after each."""
    for stage in ("Vertex", "Pixel"):                  # the registers the effect leaves show
        getattr(dev, "Set%sShaderConstantF" % stage)(0, np.full(4 * 32, 77, np.float32), 32)
        getattr(dev, "Set%sShaderConstantI" % stage)(0, np.full(4 * 16, 77, np.int32), 16)
        getattr(dev, "Set%sShaderConstantB" % stage)(0, np.full(16, 77, np.int32), 16)
    out = []
    fx.Begin(0)
    fx.BeginPass(0)
    out.append(_all_registers(dev))
    fx.SetMatrix("gWVP", D3DXMATRIX(*range(1, 17)))
    fx.SetMatrixTranspose("gRow", D3DXMATRIX(*range(20, 36)))
    fx.SetMatrixArray("gSkin", [D3DXMATRIX(*range(k, k + 16)) for k in (40, 60, 80)], 3)
    fx.SetVector("gEye", D3DXVECTOR4(-1, -2, -3, -4))
    fx.SetFloat("gS", 2.0)
    fx.SetFloatArray("gArr", [1, 2, 3, 4, 5, 6], 6)
    fx.SetInt("gCount", 4)
    fx.SetInt("gAsFloat", -6)
    fx.SetBool("gOn", False)
    fx.SetBool("gOnF", False)
    fx.SetValue("gL", np.arange(1, 8, dtype=np.float32), 28)
    fx.CommitChanges()
    out.append(_all_registers(dev))
    fx.SetFloat("gS", 3.0)
    fx.CommitChanges()
    out.append(_all_registers(dev))
    # through handles: the setters' fast path (dirty bits), floats, an int and a bool, a
    # struct member, and a parameter set twice before one CommitChanges
    h = {n: fx.GetParameterByName(None, n) for n in ("gWVP", "gRow", "gEye", "gS", "gCount", "gOnF", "gL")}
    fx.SetMatrix(h["gWVP"], D3DXMATRIX(*range(101, 117)))
    fx.SetMatrix(h["gWVP"], D3DXMATRIX(*range(201, 217)))
    fx.SetValue(h["gRow"], D3DXMATRIX(*range(301, 317)), 64)
    fx.SetValue(h["gEye"], D3DXVECTOR3(5, 6, 7), 12)
    fx.SetValue(h["gS"], ctypes.c_float(-4.5), 4)
    fx.SetValue(h["gCount"], ctypes.c_int(3), 4)
    fx.SetValue(h["gOnF"], ctypes.c_int(1), 4)
    fx.SetValue(fx.GetParameterByName(h["gL"], "col"), D3DXCOLOR(0.5, 0.25, 0.125, 1), 16)
    fx.CommitChanges()
    out.append(_all_registers(dev))
    fx.CommitChanges()                  # nothing changed: nothing written
    out.append(_all_registers(dev))
    fx.EndPass()
    fx.End()
    return out


def test_constants_written_into_the_device_match_the_setters():
    """On a device of the ordinary class the effect writes its constants into the device's
    register files itself (the speed path); the registers must be what the Set*ShaderConstant*
    calls of the logged device store: whole registers, the components a parameter leaves 0
    (int registers 0, 0, 1, 0), bools as 0 / 1."""
    logged = effect_device()
    plain = make_device()
    fx_logged, fx_plain = create(logged, DIRECT_SRC), create(plain, DIRECT_SRC)
    assert fx_plain._direct is not None and fx_logged._direct is None
    for a, b in zip(_direct_run(logged, fx_logged), _direct_run(plain, fx_plain)):
        for x, y in zip(a, b):
            assert np.array_equal(x, y)
    # the float constants went through csrc/effect_upload.c's table, the int and bool ones not
    ep = fx_plain.techniques[0].passes[0]
    assert ep.c_n >= 8 and len(ep.direct) >= 4 and ep.slow_bits
    # the last phase changed registers (the fast path is not a no-op), the one after it nothing
    runs = _direct_run(plain, fx_plain)
    assert any(not np.array_equal(x, y) for x, y in zip(runs[2], runs[3]))
    assert all(np.array_equal(x, y) for x, y in zip(runs[3], runs[4]))
    shaders = plain._shaders
    serial = shaders.vs_consts.serial, shaders.ps_consts.serial
    fx_plain.Begin(0)
    fx_plain.BeginPass(0)
    assert (shaders.vs_consts.serial, shaders.ps_consts.serial) > serial     # a backend sees the change
    fx_plain.EndPass()
    fx_plain.End()


def test_constants_recorded_in_a_state_block_inside_a_pass():
    """While the program records a state block, CommitChanges goes through the device's setters
    (so the block records the constants and the device keeps its registers)."""
    dev = make_device()
    fx = create(dev, COMMIT_SRC)
    fx.Begin(0)
    fx.BeginPass(0)
    before = fregs(dev)[0:4].copy()
    dev.BeginStateBlock()
    fx.SetMatrix("gWVP", D3DXMATRIX(*range(1, 17)))
    fx.CommitChanges()
    block = dev.EndStateBlock()
    assert np.array_equal(fregs(dev)[0:4], before)          # recorded, not applied
    block.Apply()
    assert np.array_equal(fregs(dev)[0:4], np.array(D3DXMATRIX(*range(1, 17)).m).T)
    fx.EndPass()
    fx.End()


# ---- pools, skipped constants, IsParameterUsed, clones -------------------------------------------
POOL_SRC = """shared float arr2[2] = {92, 93};
float4 g_Pos1;
float4 VS(float4 p : POSITION) : POSITION { return p * arr2[0] + g_Pos1; }
technique tech0 { pass p0 { VertexShader = compile vs_2_0 VS(); } }
"""
POOL_SRC_OTHER = """shared float arr2[1];
float4 VS(float4 p : POSITION) : POSITION { return p * arr2[0]; }
technique tech0 { pass p0 { VertexShader = compile vs_2_0 VS(); } }
"""


def test_shared_parameters_in_a_pool():
    """test_effect_shared_parameters."""
    dev = effect_device()
    pool = D3DXCreateEffectPool()
    e2 = create(dev, POOL_SRC, pool=pool)
    e2.SetFloat("arr2[0]", 28.0)
    e2.Release()
    e2 = create(dev, POOL_SRC, pool=pool)
    assert e2.GetFloat("arr2[0]") == 92.0            # the last user went away: initial value again
    e2.SetFloat("arr2[0]", 28.0)
    e1 = create(dev, POOL_SRC, pool=pool)
    assert e1.GetFloat("arr2[0]") == 28.0            # shared, the initialiser is not applied again
    e3 = create(dev, POOL_SRC_OTHER, pool=pool)
    e4 = create(dev, POOL_SRC_OTHER, pool=pool)
    e2.SetFloat("arr2[0]", 3.0)
    assert e3.GetFloat("arr2[0]") == 0.0             # another type: another parameter
    e4.SetFloat("arr2[0]", 28.0)
    assert e3.GetFloat("arr2[0]") == 28.0 and e1.GetFloat("arr2[0]") == 3.0
    assert e1.GetPool() is pool
    assert fxflags(e1) & 1                           # D3DX_PARAMETER_SHARED
    # a change through one effect reaches the other's CommitChanges
    e1.Begin(0)
    e1.BeginPass(0)
    base = e1._active.vs.constants[0].index if e1._active.vs.constants[0].name == "arr2" else \
        e1._active.vs.constants[1].index
    e2.SetFloatArray("arr2", [33.0, -1.0], 2)
    assert fregs(dev)[base, 0] == 3.0
    e1.CommitChanges()
    assert fregs(dev)[base, 0] == 33.0 and fregs(dev)[base + 1, 0] == -1.0
    e1.EndPass()
    e1.End()
    # not shared: a private parameter of each effect
    e5 = create(dev, POOL_SRC, pool=pool)
    e5.SetVector("g_Pos1", D3DXVECTOR4(1, 2, 3, 4))
    assert list(e1.GetVector("g_Pos1")) == [0, 0, 0, 0]


def fxflags(fx):
    return fx.GetParameterDesc("arr2").Flags


def test_skip_constants_and_is_parameter_used():
    """test_effect_skip_constants: skipped parameters are not uploaded and are not used; a
    parameter without a register binding, or read by a state, cannot be skipped."""
    src = """float v1 : register(c2); float v2 : register(c3); float v3; float v4 : register(c4); float v5;
float v6[2] : register(c5) = {11, 22};
float4 VS(float4 p : POSITION) : POSITION { return v1 * v2 * p + v2 + v3 + v4 + v6[0] + v6[1]; }
technique tech0 { pass p0 { PointScale_A = v4; VertexShader = compile vs_3_0 VS(); } }
"""
    dev = effect_device()
    for skip in ("v3", "v4", "v1;v5;v4"):
        with pytest.raises(D3DError) as e:
            D3DXCreateEffectEx(dev, src, len(src), None, None, skip, 0, None)
        assert e.value.hr == D3DERR_INVALIDCALL, skip
    fx, _ = D3DXCreateEffectEx(dev, src, len(src), None, None, " v1#,.+-= &\t\nv2*/!\"'v5 v6[1]", 0, None)
    used = {n: fx.IsParameterUsed(n, "tech0") for n in ("v1", "v2", "v3", "v4", "v5", "v6")}
    assert used == {"v1": False, "v2": False, "v3": True, "v4": True, "v5": False, "v6": False}
    for n, v in (("v1", 28), ("v2", 29), ("v3", 30), ("v4", 31), ("v5", 32)):
        fx.SetFloat(n, v)
    fx.Begin(0)
    dev.calls.clear()
    fx.BeginPass(0)
    sent = {}
    table = hlsl_api.D3DXGetShaderConstantTable(bytes(np.asarray(tokens(dev.GetVertexShader()), np.uint32)))
    for n in ("v3", "v4"):
        sent[n] = fregs(dev)[table.GetConstantDesc(n)[0].RegisterIndex, 0]
    assert sent == {"v3": 30, "v4": 31}
    for n in ("v1", "v2"):
        r = table.GetConstantDesc(n)[0].RegisterIndex
        assert fregs(dev)[r, 0] == 0          # skipped: the program sets it
    fx.EndPass()
    fx.End()


def test_clone_effect():
    """test_effect_clone: D3DXFX_NOT_CLONEABLE gives E_FAIL; a clone is a new effect with the
    same values, on the device given."""
    dev = effect_device()
    fx = create(dev, COMMIT_SRC, D3DXFX_NOT_CLONEABLE)
    assert hr_of(fx.CloneEffect, dev) == E_FAIL
    fx = create(dev, COMMIT_SRC)
    assert hr_of(fx.CloneEffect, None) == D3DERR_INVALIDCALL
    fx.SetVector("gA", D3DXVECTOR4(1, 2, 3, 4))
    dev2 = effect_device()
    c = fx.CloneEffect(dev2)
    assert c is not fx and c.GetDevice() is dev2 and list(c.GetVector("gA")) == [1, 2, 3, 4]
    c.SetVector("gA", D3DXVECTOR4(0, 0, 0, 0))
    assert list(fx.GetVector("gA")) == [1, 2, 3, 4]
