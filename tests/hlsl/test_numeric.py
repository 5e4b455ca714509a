"""Compiled programs computing the right numbers: the point light VS against the lecture's
equations in numpy float64, expression snippets against numpy, run by the reference device's
shader executor (d3d9emu/ref/shader.py)."""
import math
import os

import numpy as np
import pytest

from d3d9emu import D3DError, D3DXCompileShader, D3DXCompileShaderFromFile
from d3d9emu._ffi import lib
from d3d9emu.ref.shader import execute
from d3d9emu.shader import load
from d3d9emu.shader.objects import ConstantSnapshot


def run(tokens, inputs, consts, int_consts=None, bool_consts=None):
    """One vertex or pixel through the executor. inputs: {(reg_type, index): 4 floats};
    consts: {index: 4 floats}; int_consts: {index: 4 ints}; bool_consts: {index: bool}. Returns
    the output registers {(reg_type, index): [4 floats]}, and "killed": True for a pixel that
    texkill discarded."""
    prog = load(tokens)
    f = np.zeros((256 if prog.version.is_vs else 224, 4), np.float32)
    for i, v in consts.items():
        f[i] = v
    ints = np.zeros((16, 4), np.int32)
    for i, v in (int_consts or {}).items():
        ints[i] = v
    bools = np.zeros(16, bool)
    for i, v in (bool_consts or {}).items():
        bools[i] = bool(v)
    snap = ConstantSnapshot(f, ints, bools)
    res = execute(prog, snap, {k: np.asarray(v, np.float32).reshape(1, 4) for k, v in inputs.items()}, 1)
    out = {k: [float(x) for x in v[0]] for k, v in res.outputs.items()}
    if res.killed[0]:
        out["killed"] = True
    return out


ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def regs_of(table, name, M=None, v=None):
    d = table.GetConstantDesc(name)[0]
    return d


def upload(table, values):
    """Constant registers from {name: value} through the table's own setters."""
    class Dev:
        def __init__(self):
            self.c = {}

        def SetVertexShaderConstantF(self, start, data, count):
            data = np.asarray(data, np.float64).reshape(count, 4)
            for i in range(count):
                self.c[start + i] = list(data[i])

        SetPixelShaderConstantF = SetVertexShaderConstantF
    dev = Dev()
    for name, val in values.items():
        if table.GetConstantByName(None, name) is None:
            continue
        val = np.asarray(val, np.float64)
        if val.shape == (4, 4):
            table.SetMatrix(dev, name, val.astype(np.float32).ravel())
        else:
            table.SetFloatArray(dev, name, val.ravel(), val.size)
    return dev.c


def test_pointlight_vs_matches_the_lecture_equations():
    rng = np.random.default_rng(7)
    path = os.path.join(ROOT, "samples", "fx", "pointlight.fx")
    buf, _, table = D3DXCompileShaderFromFile(path, None, None, "PointLightVS", "vs_2_0", 0)
    W = np.eye(4)
    W[3, :3] = [1.0, -2.0, 3.0]
    W[:3, :3] = [[0.8, 0.0, -0.6], [0.0, 1.0, 0.0], [0.6, 0.0, 0.8]]
    WIT = np.linalg.inv(W).T
    VP = rng.normal(size=(4, 4))
    WVP = W @ VP
    vals = {"gWorld": W, "gWorldInvTrans": WIT, "gWVP": WVP, "gEyePosW": [0.0, 5.0, -10.0],
            "gAmbientMtrl": [0.0, 0.0, 1.0, 1.0], "gDiffuseMtrl": [0.0, 0.0, 1.0, 0.5],
            "gSpecMtrl": [1.0, 1.0, 1.0, 1.0], "gSpecPower": [8.0], "gAmbientLight": [0.4, 0.4, 0.4, 1.0],
            "gDiffuseLight": [1.0, 1.0, 1.0, 1.0], "gSpecLight": [1.0, 1.0, 1.0, 1.0],
            "gLightPosW": [0.0, 3.0, 0.0], "gAttenuation012": [1.0, 0.1, 0.01]}
    consts = upload(table, vals)
    for _ in range(20):
        p = rng.normal(size=3) * 3
        n = rng.normal(size=3)
        n /= np.linalg.norm(n)
        out = run(buf.GetBufferPointer(), {(lib.D3DSPR_INPUT, 0): list(p) + [1.0],
                                           (lib.D3DSPR_INPUT, 1): list(n) + [0.0]}, consts)
        # the lecture's equations, float64
        nW = (np.append(n, 0) @ WIT)[:3]
        nW /= np.linalg.norm(nW)
        pW = (np.append(p, 1) @ W)[:3]
        L = np.array(vals["gLightPosW"]) - pW
        d = np.linalg.norm(L)
        L /= d
        amb = np.array(vals["gAmbientMtrl"][:3]) * 0.4
        s = max(nW @ L, 0.0)
        diff = s * np.array(vals["gDiffuseMtrl"][:3])
        toEye = np.array(vals["gEyePosW"]) - pW
        toEye /= np.linalg.norm(toEye)
        r = -L - 2 * ((-L) @ nW) * nW
        t = max(r @ toEye, 0.0) ** 8
        spec = t * np.ones(3)
        A = 1.0 + 0.1 * d + 0.01 * d * d
        color = amb + (diff + spec) / A
        pos = np.append(p, 1) @ WVP
        assert np.allclose(out[(lib.D3DSPR_RASTOUT, 0)], pos, rtol=1e-5, atol=1e-5)
        assert np.allclose(out[(lib.D3DSPR_ATTROUT, 0)], list(color) + [0.5], rtol=1e-5, atol=1e-5)


@pytest.mark.parametrize("profile", ["vs_2_0", "ps_2_0"])
@pytest.mark.parametrize("expr,fn", [
    ("abs(x)", np.abs), ("saturate(x)", lambda x: np.clip(x, 0, 1)), ("frac(x)", lambda x: x - np.floor(x)),
    ("floor(x)", np.floor), ("ceil(x)", np.ceil), ("sign(x)", np.sign), ("step(0.25, x)", lambda x: (x >= 0.25) * 1.0),
    ("lerp(x, y, 0.25)", lambda x, y: x + 0.25 * (y - x)), ("max(x, y)", np.maximum), ("min(x, y)", np.minimum),
    ("clamp(x, -0.5, 0.5)", lambda x: np.clip(x, -0.5, 0.5)), ("x < y", lambda x, y: (x < y) * 1.0),
    ("x >= y ? x : y * 2", lambda x, y: np.where(x >= y, x, y * 2)), ("x == y", lambda x, y: (x == y) * 1.0),
    ("sqrt(abs(x))", lambda x: np.sqrt(np.abs(x))), ("sin(x * 3)", lambda x: np.sin(3 * x)),
    ("cos(x * 3)", lambda x: np.cos(3 * x)), ("exp2(x)", np.exp2), ("trunc(x * 2)", lambda x: np.trunc(2 * x)),
    ("fmod(x * 3, 0.7)", lambda x: np.fmod(3 * x, 0.7)), ("atan2(x, y)", np.arctan2),
])
def test_expressions(profile, expr, fn):
    rng = np.random.default_rng(3)
    x = rng.uniform(-2, 2, 4).round(3)
    y = rng.uniform(-2, 2, 4).round(3)
    y[1] = x[1]
    if profile == "vs_2_0":
        src = "float4 x, y;\nfloat4 main(float4 p : POSITION, out float4 r : TEXCOORD0) : POSITION " \
              "{ r = %s; return p; }" % expr
        out_key = (lib.D3DSPR_TEXCRDOUT, 0)
    else:
        src = "float4 x, y;\nfloat4 main() : COLOR { return %s; }" % expr
        out_key = (lib.D3DSPR_COLOROUT, 0)
    buf, _, table = D3DXCompileShader(src, len(src), None, None, "main", profile, 0)
    consts = upload(table, {"x": x, "y": y})
    out = run(buf.GetBufferPointer(), {}, consts)
    want = fn(x, y) if "y" in expr else fn(x)
    tol = 1e-4 if any(k in expr for k in ("sin", "cos", "atan2")) else 1e-6
    assert np.allclose(out[out_key], want, atol=tol), (expr, out[out_key], want)


SKIN_VS = """
uniform extern float4x4 gWVP;
uniform extern float4x4 gFinalXForms[20];
struct OutputVS { float4 posH : POSITION0; float4 color : COLOR0; };
OutputVS SkinVS(float3 posL : POSITION0, float weight0 : BLENDWEIGHT0, int4 boneIndex : BLENDINDICES0)
{
    OutputVS o = (OutputVS)0;
    float weight1 = 1.0f - weight0;
    float4 p = weight0 * mul(float4(posL, 1.0f), gFinalXForms[boneIndex[0]]);
    p       += weight1 * mul(float4(posL, 1.0f), gFinalXForms[boneIndex[1]]);
    p.w = 1.0f;
    o.posH = mul(p, gWVP);
    o.color = float4(weight0, weight1, 0, 1);
    return o;
}
"""


@pytest.mark.parametrize("profile", ["vs_1_1", "vs_2_0", "vs_3_0"])
def test_skinning_reads_the_bone_matrices_through_a0(profile):
    """Book 2's vertex blending: `gFinalXForms[boneIndex[i]]` with the index from the vertex
    stream compiles to relative addressing (mova a0 / c[a0.x + n]) and blends the right bones."""
    from d3d9emu.shader import decode
    rng = np.random.default_rng(11)
    buf, _, table = D3DXCompileShader(SKIN_VS, len(SKIN_VS), None, None, "SkinVS", profile, 0)
    prog = decode(buf.GetBufferPointer())
    assert any(s.rel is not None for i in prog.code for s in i.srcs), "no relative addressing"
    assert any(i.name == ("mov" if profile == "vs_1_1" else "mova") and i.dst.reg_type == lib.D3DSPR_ADDR
               for i in prog.code)
    bones = rng.normal(size=(20, 4, 4))
    WVP = rng.normal(size=(4, 4))

    class Dev:
        c = {}

        def SetVertexShaderConstantF(self, start, data, count):
            data = np.asarray(data, np.float64).reshape(count, 4)
            for i in range(count):
                self.c[start + i] = list(data[i])
    dev = Dev()
    table.SetMatrixArray(dev, "gFinalXForms", [b.astype(np.float32).ravel() for b in bones], 20)
    table.SetMatrix(dev, "gWVP", WVP.astype(np.float32).ravel())
    bones32, WVP32 = bones.astype(np.float32).astype(np.float64), WVP.astype(np.float32).astype(np.float64)
    if profile == "vs_3_0":
        pos_key, col_key = (lib.D3DSPR_OUTPUT, 0), (lib.D3DSPR_OUTPUT, 1)
    else:
        pos_key, col_key = (lib.D3DSPR_RASTOUT, 0), (lib.D3DSPR_ATTROUT, 0)
    for _ in range(12):
        p = rng.normal(size=3)
        w0 = rng.uniform()
        i0, i1 = rng.integers(0, 20, 2)
        out = run(buf.GetBufferPointer(), {(lib.D3DSPR_INPUT, 0): list(p) + [1.0],
                                           (lib.D3DSPR_INPUT, 1): [w0, 0, 0, 1],
                                           (lib.D3DSPR_INPUT, 2): [float(i0), float(i1), 0, 0]}, dev.c)
        blended = w0 * (np.append(p, 1) @ bones32[i0]) + (1 - w0) * (np.append(p, 1) @ bones32[i1])
        blended[3] = 1.0
        assert np.allclose(out[pos_key], blended @ WVP32, rtol=1e-5, atol=1e-5)
        assert np.allclose(out[col_key], [w0, 1 - w0, 0, 1], atol=1e-6)


@pytest.mark.parametrize("profile", ["vs_2_0", "ps_2_0"])
def test_runtime_index_into_local_arrays_and_vectors(profile):
    """An index known only at run time into a local array, a vector or a matrix row, and a store
    at a run-time index: selected by comparisons (any profile)."""
    body = ("static float4 table[3] = {float4(1, 2, 3, 4), float4(5, 6, 7, 8), float4(9, 10, 11, 12)};\n"
            "float4 k;\nfloat4x4 m;\n"
            "float4 f(float t) { int i = (int)t; float4 a = table[i]; float4 v = k; v[i] = 100;\n"
            "  return a + v + m[i] * 0.5 + k[i]; }\n")
    if profile == "vs_2_0":
        src = body + "float4 main(float4 p : POSITION, out float4 r : TEXCOORD0) : POSITION { r = f(p.x); return p; }"
        key = (lib.D3DSPR_TEXCRDOUT, 0)
    else:
        src = body + "float4 main(float4 t : TEXCOORD0) : COLOR { return f(t.x); }"
        key = (lib.D3DSPR_COLOROUT, 0)
    buf, _, table = D3DXCompileShader(src, len(src), None, None, "main", profile, 0)
    rng = np.random.default_rng(5)
    k = rng.normal(size=4).round(3)
    m = rng.normal(size=(4, 4)).round(3)
    consts = upload(table, {"k": k, "m": m})
    tab = np.arange(1, 13, dtype=np.float64).reshape(3, 4)
    for t in (0.0, 1.7, 2.2):
        i = int(t)
        reg = (lib.D3DSPR_INPUT, 0) if profile == "vs_2_0" else (lib.D3DSPR_TEXTURE, 0)
        out = run(buf.GetBufferPointer(), {reg: [t, 0, 0, 1]}, consts)
        v = k.copy()
        v[i] = 100
        want = tab[i] + v + m[i] * 0.5 + k[i]
        assert np.allclose(out[key], want, atol=1e-5), (t, out[key], want)


def test_pixel_shaders_select_uniform_array_elements():
    """Pixel shaders have no address register: a run-time index into a uniform array is a chain
    of compares there too."""
    src = "float4 c[4];\nfloat4 main(float4 t : TEXCOORD0) : COLOR { return c[(int)t.x]; }"
    buf, _, table = D3DXCompileShader(src, len(src), None, None, "main", "ps_2_0", 0)
    vals = np.arange(16, dtype=np.float64).reshape(4, 4)

    class Dev:
        c = {}

        def SetPixelShaderConstantF(self, start, data, count):
            data = np.asarray(data, np.float64).reshape(count, 4)
            for i in range(count):
                self.c[start + i] = list(data[i])
    dev = Dev()
    table.SetVectorArray(dev, "c", [v.astype(np.float32) for v in vals], 4)
    for t in (0.5, 1.0, 2.9, 3.0):
        out = run(buf.GetBufferPointer(), {(lib.D3DSPR_TEXTURE, 0): [t, 0, 0, 0]}, dev.c)
        assert out[(lib.D3DSPR_COLOROUT, 0)] == list(vals[int(t)])


def test_discard_kills_only_on_its_branch():
    src = ("float4 k;\nfloat4 main(float4 t : TEXCOORD0) : COLOR {\n"
           "  if (t.x > 0.5) { if (t.y < 0) discard; } else if (t.z > 0) discard;\n  return t * k; }")
    buf, _, table = D3DXCompileShader(src, len(src), None, None, "main", "ps_2_0", 0)
    consts = upload(table, {"k": [1, 2, 3, 4]})
    for t, killed in (([0.7, -1, 0, 0], True), ([0.7, 1, 0, 0], False), ([0.2, -1, 1, 0], True),
                      ([0.2, -1, -1, 0], False)):
        out = run(buf.GetBufferPointer(), {(lib.D3DSPR_TEXTURE, 0): t}, consts)
        assert out.get("killed", False) == killed, t
        if not killed:
            assert out[(lib.D3DSPR_COLOROUT, 0)] == pytest.approx(list(np.asarray(t) * [1, 2, 3, 4]), rel=1e-6)


@pytest.mark.parametrize("profile", ["ps_2_0", "ps_2_x", "vs_2_0"])
def test_dot_products_read_every_component_into_one_lane(profile):
    """dp3/dp4 into a single component read xyz/xyzw of their sources: ps_2_0's swizzle rule
    (replicate or one of four swizzles) must not shrink a dot product's source swizzle to
    the destination mask (phong.fx's normalize(normalW) in PhongPS is dp3 r.x, t0, t0)."""
    if profile.startswith("ps"):
        src = ("float4 k;\nfloat4 main(float3 n : TEXCOORD0, float4 p : TEXCOORD1) : COLOR {\n"
               "  return float4(normalize(n), dot(p, k)); }")
        regs = [(lib.D3DSPR_TEXTURE, 0), (lib.D3DSPR_TEXTURE, 1)]
        out_reg = (lib.D3DSPR_COLOROUT, 0)
    else:
        src = ("float4 k;\nvoid main(float3 n : NORMAL, float4 p : TEXCOORD1, out float4 o : POSITION,"
               " out float4 c : TEXCOORD0) {\n  o = p; c = float4(normalize(n), dot(p, k)); }")
        regs = [(lib.D3DSPR_INPUT, 0), (lib.D3DSPR_INPUT, 1)]
        out_reg = (lib.D3DSPR_TEXCRDOUT, 0)
    buf, _, table = D3DXCompileShader(src, len(src), None, None, "main", profile, 0)
    k = [0.5, -2.0, 3.0, 0.25]
    consts = upload(table, {"k": k})
    n, p = np.array([0.3, -0.4, 1.2]), np.array([1.0, 2.0, -0.5, 4.0])
    ins = dict(zip(regs, [list(n) + [0.0], list(p)]))
    out = run(buf.GetBufferPointer(), ins, consts)
    want = list(n / np.linalg.norm(n)) + [float(np.dot(p, k))]
    assert out[out_reg] == pytest.approx(want, rel=2e-6, abs=1e-6)


FLOW_SRC = """
uniform extern bool gUseColor = true;
uniform extern int gNumLights;
uniform extern float4 gLight[4];
uniform extern float4 gTint;
float4 shade(float3 n)
{
    float3 acc = 0;
    float k = 1;
    for (int i = 0; i < gNumLights; ++i)
    {
        acc += max(dot(n, gLight[i].xyz), 0) * k + i;
        k *= 0.5;
    }
    float4 c;
    if (gUseColor)
        c = float4(acc, 1) * gTint;
    else
        c = float4(1, 0, 1, 1);
    return c;
}
float4 VS(float4 p : POSITION, float3 n : NORMAL, out float4 c : COLOR0) : POSITION { c = shade(n); return p; }
float4 PS(float3 n : TEXCOORD0) : COLOR { return shade(n); }
"""


class FlowDev:
    """Float, int and bool constant registers as the table's setters write them."""

    def __init__(self):
        self.c, self.i, self.b = {}, {}, {}

    def _f(self, start, data, count):
        data = np.asarray(data, np.float64).reshape(count, 4)
        for k in range(count):
            self.c[start + k] = list(data[k])

    def _i(self, start, data, count):
        data = np.asarray(data, np.int64).reshape(count, 4)
        for k in range(count):
            self.i[start + k] = [int(x) for x in data[k]]

    def _b(self, start, data, count):
        for k in range(count):
            self.b[start + k] = bool(np.asarray(data).ravel()[k])

    SetVertexShaderConstantF = SetPixelShaderConstantF = _f
    SetVertexShaderConstantI = SetPixelShaderConstantI = _i
    SetVertexShaderConstantB = SetPixelShaderConstantB = _b


@pytest.mark.parametrize("entry,profile", [("VS", "vs_2_0"), ("VS", "vs_3_0"), ("PS", "ps_3_0"), ("PS", "ps_2_x"),
                                           ("PS", "ps_2_0"), ("VS", "vs_1_1")])
def test_uniform_bools_and_ints_steer_static_flow_control(entry, profile):
    """`if (gUseColor)` on a uniform bool is `if b#` and `for (int i = 0; i < gNumLights; ++i)` on a
    uniform int is `rep i#` where the profile has static flow control; the constant table puts
    the two in the bool and int register sets (fxc's placement); the loop body runs once per
    count with its loop-carried values. Without static flow control (ps_2_0, vs_1_1) the loop
    cannot be compiled (X3511)."""
    from d3d9emu.shader import decode
    if profile in ("ps_2_0", "vs_1_1"):
        with pytest.raises(D3DError) as e:
            D3DXCompileShader(FLOW_SRC, len(FLOW_SRC), None, None, entry, profile, 0)
        assert "X3511" in str(e.value)
        return
    buf, _, table = D3DXCompileShader(FLOW_SRC, len(FLOW_SRC), None, None, entry, profile, 0)
    names = [i.name for i in decode(buf.GetBufferPointer()).code]
    assert {"rep", "endrep", "if", "else", "endif"} <= set(names)
    sets = {table.GetConstant(None, k).name: table.GetConstantDesc(table.GetConstant(None, k))[0].RegisterSet
            for k in range(table.GetDesc().Constants)}
    assert sets == {"gUseColor": lib.D3DXRS_BOOL, "gNumLights": lib.D3DXRS_INT4, "gLight": lib.D3DXRS_FLOAT4,
                    "gTint": lib.D3DXRS_FLOAT4}
    rng = np.random.default_rng(2)
    lights = rng.normal(size=(4, 4)).astype(np.float32)
    tint = np.float32([0.5, 2.0, 1.0, 3.0])
    n = rng.normal(size=3)
    for count in range(5):
        for use in (True, False):
            dev = FlowDev()
            table.SetVectorArray(dev, "gLight", lights, 4)
            table.SetVector(dev, "gTint", tint)
            table.SetInt(dev, "gNumLights", count)
            table.SetBool(dev, "gUseColor", use)
            if entry == "VS":
                ins, key = {(lib.D3DSPR_INPUT, 0): [0, 0, 0, 1], (lib.D3DSPR_INPUT, 1): list(n) + [0]}, \
                    (lib.D3DSPR_OUTPUT, 0) if profile == "vs_3_0" else (lib.D3DSPR_ATTROUT, 0)
            else:
                ins, key = {(lib.D3DSPR_INPUT if profile == "ps_3_0" else lib.D3DSPR_TEXTURE, 0): list(n) + [0]}, \
                    (lib.D3DSPR_COLOROUT, 0)
            out = run(buf.GetBufferPointer(), ins, dev.c, dev.i, dev.b)
            acc, k = np.zeros(3), 1.0
            for i in range(count):
                acc += max(n @ lights[i, :3].astype(np.float64), 0) * k + i
                k *= 0.5
            want = np.append(acc, 1) * tint if use else np.float64([1, 0, 1, 1])
            got = out[key]
            if entry == "VS" and profile != "vs_3_0":
                want = np.clip(want, 0, 1)        # the interpreter saturates nothing; compare unclamped
                got = np.clip(got, 0, 1)
            assert np.allclose(got, want, atol=1e-5), (count, use, got, want)


def test_a_uniform_read_as_a_value_stays_in_a_float_register():
    src = ("uniform bool gFlag; uniform int gN;\n"
           "float4 main(float4 p : POSITION, out float4 c : COLOR0) : POSITION {\n"
           "  c = gFlag ? 1 : 0; if (gFlag) c += 2; c += gN; return p; }")
    buf, _, table = D3DXCompileShader(src, len(src), None, None, "main", "vs_2_0", 0)
    for name in ("gFlag", "gN"):
        assert table.GetConstantDesc(name)[0].RegisterSet == lib.D3DXRS_FLOAT4
    from d3d9emu.shader import decode
    assert "if" not in [i.name for i in decode(buf.GetBufferPointer()).code]
