"""The code shapes fxc emits, which the C shader VM runs in fewer instructions: normalize as nrm
where its squared length has no other reader, reflect with one scalar negation (and the dot of
reflect(-v, n) shared with a diffuse term's dot(v, n)), dp operands in either order shared, and
of two products added the varying one fused into mad. Each rewrite is exact: the optimised
program must give the bits of the same source compiled with D3DXSHADER_SKIPOPTIMIZATION on
the VM (float32), special values included; and the lecture's shaders reach the instruction
counts of their fxc-style listings (bench/vm_shaders.py)."""
import os
import sys

import numpy as np
import pytest

from d3d9emu import D3DXCompileShaderFromFile, D3DXSHADER_SKIPOPTIMIZATION
from d3d9emu.shader import decode, load
from d3d9emu.vm.lower import lower

sys.path.insert(0, os.path.dirname(__file__))
from runner import Program  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

SRC = """
float3 gL;
float4 gA, gB;
float4 main(float3 a : TEXCOORD0, float3 b : TEXCOORD1, float3 c : TEXCOORD2%s) : %s
{
    float3 n = normalize(a);                       // nrm
    float3 v = normalize(b - c);                   // kept: distance(b, c) reads its length
    float dist = distance(b, c);
    float3 r1 = reflect(-v, n);                    // dot(v, n), shared below
    float s = dot(n, v);
    float3 r2 = reflect(c, n);
    float3 r3 = reflect(-gL, n);
    float3 col = (gA * gB).rgb + s * b + r1 * dist; // the varying product fused
    return float4(col + r2 * 0.5f + r3, s + dot(gL, n));
}
"""


def sources(profile):
    if profile.startswith("vs"):
        src = SRC % (", float4 p : POSITION, out float4 o : TEXCOORD0", "POSITION")
        return src.replace("return float4(", "o = float4(").replace("dot(gL, n));\n}", "dot(gL, n)); return p;\n}")
    return SRC % ("", "COLOR")


def special_inputs(rng, n=64):
    a = rng.normal(size=(n, 3)) * rng.choice([1e-3, 1.0, 1e3], size=(n, 1))
    b = rng.normal(size=(n, 3))
    c = rng.normal(size=(n, 3))
    a[0] = 0.0                     # normalize(0) = 0 (FLT_MAX * 0 by the legacy multiply)
    c[1] = b[1]                    # distance 0, normalize(0)
    a[2] = [0.0, -0.0, 0.0]
    b[3] = -c[3]
    a[4] = [1e20, 1e20, 1e20]      # dp3 overflows: nrm gives 0
    a[5] = [3.0, 0.0, 4.0]
    return {"TEXCOORD0": a, "TEXCOORD1": b, "TEXCOORD2": c}


@pytest.mark.parametrize("profile", ["vs_2_0", "vs_3_0", "ps_2_0", "ps_3_0"])
def test_optimised_code_gives_the_bits_of_the_plain_code(profile):
    src = sources(profile)
    fast = Program(src, profile)
    plain = Program(src, profile, flags=D3DXSHADER_SKIPOPTIMIZATION)
    names = [i.name for i in fast.program.code]
    assert names.count("nrm") == 1, names
    assert len(fast.program.code) < len(plain.program.code)
    rng = np.random.default_rng(11)
    uniforms = {"gL": [0.3, -0.8, 0.5], "gA": [0.5, 0.25, 1.0, 1.0], "gB": [0.4, 0.4, 0.4, 1.0]}
    ins = special_inputs(rng)
    out_sem = "TEXCOORD0" if profile.startswith("vs") else "COLOR0"
    got = fast.run(ins, uniforms, vm=True)[out_sem]
    want = plain.run(ins, uniforms, vm=True)[out_sem]
    assert np.array_equal(got.view(np.uint64), want.view(np.uint64)), np.nonzero(got != want)
    # and REF agrees (float64: the same rewrites are exact there too)
    assert np.array_equal(fast.run(ins, uniforms)[out_sem], plain.run(ins, uniforms)[out_sem])


def body_instructions(buf):
    low = lower(load(buf))
    words, pc, n = low.program.words, low.program.body, 0
    from d3d9emu.vm import OPS, OP_NAMES
    while pc < len(words):
        name = OP_NAMES[int(words[pc]) & 0xFF]
        n += name != "end"
        pc += 1 + len(OPS[name][1])
    return n


@pytest.mark.parametrize("fx,entry,profile,nrms,vm_body", [
    ("phong.fx", "PhongPS", "ps_2_0", 2, 20),          # bench/vm_shaders.py PHONG_PS_2_0: 20
    ("phong.fx", "PhongVS", "vs_2_0", 1, 11),
    ("pointlight.fx", "PointLightVS", "vs_2_0", 2, 46),  # POINT_LIGHT_VS_2_0: 46
    ("spotlight.fx", "SpotlightVS", "vs_2_0", 2, 55),
])
def test_the_lecture_shaders_compile_to_fxc_shapes(fx, entry, profile, nrms, vm_body):
    buf, _, _ = D3DXCompileShaderFromFile(os.path.join(ROOT, "samples", "fx", fx), None, None, entry, profile, 0)
    names = [i.name for i in decode(buf.GetBufferPointer()).code]
    assert names.count("nrm") == nrms, names
    assert body_instructions(buf) <= vm_body
