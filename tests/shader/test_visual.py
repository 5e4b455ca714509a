"""Shaders drawn on the device, checked against the pixel colours Windows drivers give.

Each test rebuilds one of Wine's dlls/d3d9/tests/visual.c tests from its facts - the vertices,
the constants, the shader (written here in assembler; the same instructions) and the colours
recorded on Windows - on a 640x480 device, reading the same pixels, on both devices (the C
device's shader VM and the reference device). Where Windows drivers disagreed, Wine's test
accepts several answers and so does the check here.
"""
import numpy as np
import pytest

from d3d9emu import (D3DCLEAR_TARGET, D3DCLEAR_ZBUFFER, D3DCULL_NONE, D3DDECLTYPE_D3DCOLOR, D3DDECLTYPE_FLOAT2,
                     D3DDECLTYPE_FLOAT3, D3DDECLTYPE_FLOAT4, D3DDECLTYPE_UBYTE4, D3DDECLUSAGE_BINORMAL,
                     D3DDECLUSAGE_BLENDINDICES, D3DDECLUSAGE_BLENDWEIGHT, D3DDECLUSAGE_COLOR, D3DDECLUSAGE_DEPTH,
                     D3DDECLUSAGE_FOG, D3DDECLUSAGE_NORMAL, D3DDECLUSAGE_POSITION, D3DDECLUSAGE_POSITIONT,
                     D3DDECLUSAGE_TANGENT, D3DDECLUSAGE_TEXCOORD, D3DFVF_TEX1, D3DFVF_XYZ, D3DPT_TRIANGLELIST,
                     D3DPT_TRIANGLESTRIP, D3DRS_CULLMODE, D3DRS_LIGHTING, D3DRS_ZENABLE, D3DZB_FALSE)
from shader_helpers import asm, color_match, decl, pixel, probe, wine_device

D3DFVF_TEXCOORDSIZE1_0 = 3 << 16       # D3DFVF_TEXCOORDSIZE1(0)
D3DFVF_TEXCOORDSIZE4_0 = 2 << 16       # D3DFVF_TEXCOORDSIZE4(0)


def quads():
    """Wine's four quadrant quads (triangle strips of float3): lower left, lower right, upper
    right, upper left, and the pixel each is read at."""
    ll = [[-1, -1, 0.1], [-1, 0, 0.1], [0, -1, 0.1], [0, 0, 0.1]]
    lr = [[0, -1, 0.1], [0, 0, 0.1], [1, -1, 0.1], [1, 0, 0.1]]
    ur = [[0, 0, 0.1], [0, 1, 0.1], [1, 0, 0.1], [1, 1, 0.1]]
    ul = [[-1, 0, 0.1], [-1, 1, 0.1], [0, 0, 0.1], [0, 1, 0.1]]
    return [(np.array(q, np.float32), p) for q, p in
            ((ll, (160, 360)), (lr, (480, 360)), (ur, (480, 120)), (ul, (160, 120)))]


FULL = np.array([[-1, -1, 0.1], [-1, 1, 0.1], [1, -1, 0.1], [1, 1, 0.1]], np.float32)


def draw(dev, data, stride=None, n=2, ptype=D3DPT_TRIANGLESTRIP):
    data = np.ascontiguousarray(data, np.float32) if not isinstance(data, np.ndarray) or data.dtype.names is None \
        else data
    dev.DrawPrimitiveUP(ptype, n, data, stride if stride is not None else data.strides[0])


def vs3_passthrough(dev):
    return dev.CreateVertexShader(asm("vs_3_0\ndcl_position v0\ndcl_position o0\nmov o0, v0\n"))


# ---------------------------------------------------------------- constants and comparisons
def test_constant_clamp_vs(make_device):
    # visual.c test_constant_clamp_vs: vertex shader constants are not clamped, neither set
    # nor defined: (1.25, -0.5, -1.5) + (-0.5, 1.25, 2) = (0.75, 0.75, 0.5) in every version
    dev = wine_device(make_device)
    body = "mov r1, c1\nadd oD0, r1, c2\nmov oPos, v0\n"
    defs = "def c1, 1.25, -0.5, -1.5, 1\ndef c2, -0.5, 1.25, 2, 1\n"
    shaders = [dev.CreateVertexShader(asm("vs_1_1\ndcl_position v0\n" + body)),
               dev.CreateVertexShader(asm("vs_1_1\n" + defs + "dcl_position v0\n" + body)),
               dev.CreateVertexShader(asm("vs_2_0\ndcl_position v0\n" + body)),
               dev.CreateVertexShader(asm("vs_2_0\n" + defs + "dcl_position v0\n" + body))]
    dev.SetVertexShaderConstantF(1, [1.25, -0.5, -1.5, 1.0], 1)
    dev.SetVertexShaderConstantF(2, [-0.5, 1.25, 2.0, 1.0], 1)
    dev.SetVertexDeclaration(decl(dev, (0, D3DDECLTYPE_FLOAT3, D3DDECLUSAGE_POSITION, 0)))
    order = [0, 1, 3, 2]       # Wine draws quad3 (upper right) with vs_2_0, quad4 with the def one
    for (q, p), k in zip(quads(), order):
        def scene(q=q, k=k):
            dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0xFF00FFFF, 1.0, 0)
            dev.SetVertexShader(shaders[k])
            draw(dev, q)
        got = probe(dev, [p], scene)[p]
        assert color_match(got, 0xBFBF80), (k, hex(got))


def test_constant_clamp_ps(make_device):
    # visual.c constant_clamp_ps_test: ps_1_x clamps float constants (set or defined) to
    # [-1, 1] (R26); ps_2_0 does not
    dev = wine_device(make_device)
    body = "mov r1, c1\nadd r0, r1, c2\n"
    shaders = [(dev.CreatePixelShader(asm("ps_1_1\n" + body)), 0x808000),
               (dev.CreatePixelShader(asm("ps_1_2\n" + body)), 0x808000),
               (dev.CreatePixelShader(asm("ps_1_4\ndef c2, -0.5, 1.25, 2, 1\n" + body)), 0x808000),
               (dev.CreatePixelShader(asm("ps_2_0\n" + body + "mov oC0, r0\n")), 0xBFBF80)]
    dev.SetPixelShaderConstantF(1, [1.25, -0.5, -1.5, 1.0], 1)
    dev.SetPixelShaderConstantF(2, [-0.5, 1.25, 2.0, 1.0], 1)
    dev.SetFVF(D3DFVF_XYZ)
    for (q, p), (ps, want) in zip(quads(), [shaders[0], shaders[1], shaders[2], shaders[3]]):
        def scene(q=q, ps=ps):
            dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0xFF00FFFF, 1.0, 0)
            dev.SetPixelShader(ps)
            draw(dev, q)
        got = probe(dev, [p], scene)[p]
        assert color_match(got, want), (hex(got), hex(want))


def test_dp2add(make_device):
    # visual.c dp2add_ps_test: 0.5*0.5 + 0.5*0.5 + 0 = 0.5; with _sat: 2.5 -> 1, then + -0.5
    dev = wine_device(make_device)
    plain = dev.CreatePixelShader(asm("ps_2_0\ndef c0, 0.5, 0.5, 1.0, 0\nmov r0, c0\n"
                                      "dp2add r0.rgb, r0, r0, r0.a\nmov r0.a, c0.b\nmov oC0, r0\n"))
    sat = dev.CreatePixelShader(asm("ps_2_0\ndef c0, -0.5, -0.5, 1.0, 2.0\nmov r0, c0\n"
                                    "dp2add_sat r0.rgb, r0, r0, r0.a\nadd r0.rgb, r0, c0.r\nmov r0.a, c0.b\n"
                                    "mov oC0, r0\n"))
    dev.SetFVF(D3DFVF_XYZ)
    for ps in (plain, sat):
        def scene(ps=ps):
            dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0xFF000000, 1.0, 0)
            dev.SetPixelShader(ps)
            draw(dev, FULL)
        got = probe(dev, [(360, 240)], scene)[(360, 240)]
        assert color_match(got, 0x7F7F7F), hex(got)


def test_compare_instructions(make_device):
    # visual.c test_compare_instructions: sge / slt, per vector and per scalar component
    dev = wine_device(make_device)
    head = "vs_1_1\ndcl_position v0\nmov oPos, v0\nmov r0, c0\n"
    shaders = [head + "sge oD0, r0, c1\n", head + "slt oD0, r0, c1\n",
               head + "sge oD0.x, r0.x, c1.y\nsge oD0.y, r0.y, c1.z\nsge oD0.z, r0.z, c1.x\n",
               head + "slt oD0.x, r0.x, c1.z\nslt oD0.y, r0.y, c1.x\nslt oD0.z, r0.z, c1.y\n"]
    want = [0xFF00FF, 0x00FF00, 0xFFFFFF, 0x0000FF]
    dev.SetVertexShaderConstantF(0, [0.8, 0.2, 0.2, 0.2], 1)
    dev.SetVertexShaderConstantF(1, [0.2, 0.8, 0.2, 0.2], 1)
    dev.SetFVF(D3DFVF_XYZ)
    order = [0, 1, 3, 2]       # quad3 = upper left there, quad4 = upper right (read at y 160)
    qs = quads()
    for k in range(4):
        q, p = qs[order[k]]
        if order[k] == 2:
            p = (480, 160)
        vs = dev.CreateVertexShader(asm(shaders[k]))

        def scene(q=q, vs=vs):
            dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0xFFFFFFFF, 1.0, 0)
            dev.SetVertexShader(vs)
            draw(dev, q)
        assert probe(dev, [p], scene)[p] == want[k], k


def test_sgn(make_device):
    # visual.c sgn_test: sgn (-0.5, 0, 0.5, 12) = (-1, 0, 1, 1); + (1.5, 0, 0, 0) -> (0.5, 0, 1)
    dev = wine_device(make_device)
    vs = dev.CreateVertexShader(asm("vs_2_0\ndcl_position v0\ndef c0, -0.5, 0.0, 0.5, 12.0\n"
                                    "def c1, 1.5, 0.0, 0.0, 0.0\nmov oPos, v0\nsgn r0, c0, r1, r2\n"
                                    "add oD0, r0, c1\n"))
    dev.SetVertexShader(vs)
    dev.SetFVF(D3DFVF_XYZ)

    def scene():
        dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0x00FF0000, 1.0, 0)
        draw(dev, FULL)
    assert color_match(probe(dev, [(320, 240)], scene)[(320, 240)], 0x8000FF)


def test_mova(make_device):
    # visual.c test_mova: vs_1_1 "mov a0.x" floors, vs_2_0 mova rounds (R19); the index picks
    # c[a0.x + 3] of seven colours
    dev = wine_device(make_device)
    defs = ("def c0, 1, 0, 0, 1\ndef c1, 1, 1, 0, 1\ndef c2, 0, 1, 0, 1\ndef c3, 0, 1, 1, 1\n"
            "def c4, 0, 0, 1, 1\ndef c5, 1, 0, 1, 1\ndef c6, 1, 1, 1, 1\n")
    mov = dev.CreateVertexShader(asm("vs_1_1\ndcl_position v0\n" + defs + "mov a0.x, c7.x\n"
                                     "mov oD0, c[a0.x + 3]\nmov oPos, v0\n"))
    mova = dev.CreateVertexShader(asm("vs_2_0\ndcl_position v0\n" + defs + "mova a0.x, c7.x\n"
                                      "mov oD0, c[a0.x + 3]\nmov oPos, v0\n"))
    dev.SetVertexDeclaration(decl(dev, (0, D3DDECLTYPE_FLOAT3, D3DDECLUSAGE_POSITION, 0)))
    inputs = [-2.4, -1.6, -0.4, 0.4, 1.6, 2.4]
    results = {mov: [0xFF0000, 0xFFFF00, 0x00FF00, 0x00FFFF, 0x0000FF, 0xFF00FF],
               mova: [0xFFFF00, 0xFFFF00, 0x00FFFF, 0x00FFFF, 0xFF00FF, 0xFF00FF]}
    quad = np.array([[-1, -1, 0], [-1, 1, 0], [1, -1, 0], [1, 1, 0]], np.float32)
    for vs, want in results.items():
        dev.SetVertexShader(vs)
        for x, w in zip(inputs, want):
            dev.SetVertexShaderConstantF(7, [x, 0, 0, 0], 1)

            def scene():
                dev.Clear(0, None, D3DCLEAR_TARGET, 0, 0.0, 0)
                draw(dev, quad)
            assert probe(dev, [(320, 240)], scene)[(320, 240)] == w, (x, vs.version)


# ---------------------------------------------------------------- loops
def test_loop_index(make_device):
    # visual.c loop_index_test: i0 = (2, 10, -3): aL = 10, then 7 -> c11 + c8 = (0, 1, 0)
    dev = wine_device(make_device)
    vs = dev.CreateVertexShader(asm("vs_2_0\ndcl_position v0\nmov r0, c0\nloop aL, i0\n"
                                    "add r0, r0, c[aL + 1]\nendloop\nmov oPos, v0\nmov oD0, r0\n"))
    dev.SetVertexShader(vs)
    dev.SetFVF(D3DFVF_XYZ)
    one = [1.0] * 4
    dev.SetVertexShaderConstantF(0, [0.0] * 4, 1)
    for k in range(1, 16):
        dev.SetVertexShaderConstantF(k, one, 1)
    dev.SetVertexShaderConstantF(8, [1, 1, 0, 0], 1)
    dev.SetVertexShaderConstantF(11, [-1, 0, 0, 0], 1)
    dev.SetVertexShaderConstantI(0, [2, 10, -3, 0], 1)

    def scene():
        dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0x00FF0000, 1.0, 0)
        draw(dev, FULL)
    assert color_match(probe(dev, [(320, 240)], scene)[(320, 240)], 0x00FF00)


def test_nested_loop(make_device):
    # visual.c nested_loop_test: 4 x 4 iterations of + 1/32 give 0.5 in red
    dev = wine_device(make_device)
    ps = dev.CreatePixelShader(asm("ps_3_0\ndef c0, 0, 0, 0, 1\ndef c1, 0.03125, 0, 0, 0\n"
                                   "defi i0, 4, 0, 2, 0\nmov r0, c0\nloop aL, i0\nloop aL, i0\n"
                                   "add r0, r0, c1\nendloop\nendloop\nmov oC0, r0\n"))
    dev.SetPixelShader(ps)
    dev.SetVertexShader(vs3_passthrough(dev))
    dev.SetFVF(D3DFVF_XYZ)

    def scene():
        dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0x0000FF00, 1.0, 0)
        draw(dev, FULL)
    assert color_match(probe(dev, [(360, 240)], scene)[(360, 240)], 0x800000)


# ---------------------------------------------------------------- ps_1_x cnd and co-issue
CND_QUADS = [  # (strip of x y z u v w, where each is read)
    (np.array([[-1, -1, .1, 0, 0, 1], [-1, 0, .1, 0, 1, 0], [0, -1, .1, 1, 0, 1], [0, 0, .1, 1, 1, 0]], np.float32)),
    (np.array([[0, -1, .1, 0, 0, 1], [0, 0, .1, 0, 1, 0], [1, -1, .1, 1, 0, 1], [1, 0, .1, 1, 1, 0]], np.float32)),
    (np.array([[0, 0, .1, 0, 0, 1], [0, 1, .1, 0, 1, 0], [1, 0, .1, 1, 0, 1], [1, 1, .1, 1, 1, 0]], np.float32)),
    (np.array([[-1, 0, .1, 0, 0, 1], [-1, 1, .1, 0, 1, 0], [0, 0, .1, 1, 0, 1], [0, 1, .1, 1, 1, 0]], np.float32)),
]
CND_1X = ("def c0, 1, 0, 0, 0\ntexcoord t0\nmov r0, t0\ndp3 r1, r0, c0\nmov r0.a, r1.a\n"
          "cnd r0, r0.a, c1, c2\n")
CND_14 = "ps_1_4\ndef c0, 0, 0, 0, 1\ntexcrd r0.xyz, t0\nmov r0.a, c0.a\ncnd r0, r0, c1, c2\n"
CO_1X = ("def c0, 1, 0, 0, 0\ndef c3, 0.5, 0.5, 0.5, 0\ntexcoord t0\nmov r0, t0\nsub r0, r0, c3\n"
         "add r1, c0, c0\ndp3 r1, r0, r1\nmov r0.a, r1.a\n+cnd r0.rgb, r0.a, c1, c2\n")
CO_14 = "ps_1_4\ndef c0, 0, 0, 0, 1\ntexcrd r0.xyz, t0\nmov r0.a, c0.a\n+cnd r0.rgb, r0, c1, c2\n"
CO2_1X = ("def c0, 1, 0, 0, 0\ndef c3, 0.5, 0.5, 0.5, 0\ntexcoord t0\nmov r0, t0\nsub r0, r0, c3\n"
          "add r1, c0, c0\ndp3 r1, r0, r1\nmov r0, r1\nmov r0.rgb, r1.a\n+cnd r0.a, r0.a, c1, c2\n"
          "mov r0.rgb, r0.a\n")
CO2_14 = ("ps_1_4\ndef c0, 0, 0, 0, 1\ntexcrd r0.xyz, t0\nmov r0.a, r0.x\nmov r1.rgb, c0.a\n"
          "+cnd r1.a, r0.a, c1, c2\nmov r0.rgb, r1.a\nmov r0.a, c0.a\n")


def _cnd_run(dev, sources, c1, c2, probes):
    shaders = [dev.CreatePixelShader(asm(s)) for s in sources]
    dev.SetPixelShaderConstantF(1, c1, 1)
    dev.SetPixelShaderConstantF(2, c2, 1)
    dev.SetFVF(D3DFVF_XYZ | D3DFVF_TEX1)
    out = {}
    for k, points in enumerate(probes):
        def scene(k=k):
            dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0xFF00FFFF, 1.0, 0)
            dev.SetPixelShader(shaders[k])
            draw(dev, CND_QUADS[k], 24)
        out.update(probe(dev, points, scene))
    return out


def test_cnd(make_device):
    # visual.c cnd_test: ps_1_1 - 1_3 cnd compares r0.a with 0.5 for all components, ps_1_4 each
    # component; quads 1-3 are ps_1_1, 1_2, 1_3, quad 4 ps_1_4
    dev = wine_device(make_device)
    sources = ["ps_1_1\n" + CND_1X, "ps_1_2\n" + CND_1X, "ps_1_3\n" + CND_1X, CND_14]
    probes = [[(158, 358), (162, 358), (158, 362), (162, 362)], [(478, 358), (482, 358), (478, 362), (482, 362)],
              [(478, 118), (482, 118), (478, 122), (482, 122)], [(158, 118), (162, 118), (158, 122), (162, 122)]]
    got = _cnd_run(dev, sources, [0, 0, 0, 0], [1, 1, 1, 1], probes)
    for points in probes[:3]:
        assert got[points[0]] == 0xFFFFFF and got[points[2]] == 0xFFFFFF
        assert color_match(got[points[1]], 0) and color_match(got[points[3]], 0)
    assert [got[p] for p in probes[3]] == [0xFF00FF, 0x0000FF, 0xFFFFFF, 0x00FFFF]


def test_cnd_coissue(make_device):
    # cnd_test: a co-issued cnd on .rgb selects c1 everywhere in ps_1_1 - 1_3 (Windows quirk);
    # ps_1_4 is unchanged; co-issue on the .a instruction "works as expected"
    dev = wine_device(make_device)
    probes = [[(158, 358), (162, 358), (158, 362), (162, 362)], [(478, 358), (482, 358), (478, 362), (482, 362)],
              [(478, 118), (482, 118), (478, 122), (482, 122)], [(158, 118), (162, 118), (158, 122), (162, 122)]]
    got = _cnd_run(dev, ["ps_1_1\n" + CO_1X, "ps_1_2\n" + CO_1X, "ps_1_3\n" + CO_1X, CO_14],
                   [0, 1, 0, 0], [1, 0, 1, 1], probes)
    for points in probes[:3]:
        assert all(color_match(got[p], 0x00FF00) for p in points), [hex(got[p]) for p in points]
    assert [got[p] for p in probes[3]] == [0xFFFFFF, 0x00FFFF, 0xFF00FF, 0x0000FF]
    probes2 = [[(238, 358), (242, 358), (238, 362), (242, 362)], [(558, 358), (562, 358), (558, 362), (562, 362)],
               [(558, 118), (562, 118), (558, 122), (562, 122)], [(158, 118), (162, 118), (158, 122), (162, 122)]]
    got = _cnd_run(dev, ["ps_1_1\n" + CO2_1X, "ps_1_2\n" + CO2_1X, "ps_1_3\n" + CO2_1X, CO2_14],
                   [0, 1, 0, 0], [1, 0, 1, 1], probes2)
    for points in probes2[:3]:
        assert color_match(got[points[0]], 0xFFFFFF) and color_match(got[points[2]], 0xFFFFFF)
        assert color_match(got[points[1]], 0) and color_match(got[points[3]], 0)
    assert [got[p] for p in probes2[3]] == [0xFFFFFF, 0x000000, 0xFFFFFF, 0x000000]


# ---------------------------------------------------------------- nrm, special values
NRM_VS = ("vs_3_0\ndcl_position v0\ndcl_texcoord0 v1\ndcl_texcoord1 v2\ndcl_position o0\ndcl_texcoord0 o1\n"
          "dcl_texcoord1 o2\ndcl_texcoord2 o3\nmov o0, v0\nmov o1, v1\nmov o2, v2\nnrm r0, v2\nmov o3, r0\n")


@pytest.mark.parametrize("body,c0,want", [
    ("dcl_texcoord0 v0.xyz\nnrm r0, v0\n", (0, 0, 0, 0), 0xB4B400),
    ("dcl_texcoord0 v0.xyz\nmov r0, c0\nnrm r0.xyz, v0\nmov r0.z, r0.w\n", (0.1,) * 4, 0xB4B419),
    ("dcl_texcoord1 v0\nnrm r0, v0\n", (0, 0, 0, 0), 0x00F449),
    ("dcl_texcoord2 v0\nmov r0, v0\n", (0, 0, 0, 0), 0x00F449),                  # nrm in the vertex shader
    ("dcl_texcoord1 v0\nmov r0, c0\nnrm r0.xyz, v0\nmov r0.z, r0.w\n", (0.1,) * 4, 0x00F419),
    ("dcl_texcoord1 v0\nmov r0, c0\nnrm r0, v0.xy\n", (0.1,) * 4, 0x00B4B4),
    ("dcl_texcoord1 v0\nmov r0, c0\nnrm r0.xyz, v0.yw\n", (0.1,) * 4, 0xD06868),
    ("dcl_texcoord1 v0.xy\nmov r0, c0\nnrm r0, v0.xy\n", (0.1,) * 4, 0x00B4B4),
    ("nrm r0, c0\nmov r0.z, r0.w\n", (0, 0, 0, 0), 0x000000),                     # R14: nrm 0 = 0
    ("nrm r0, c0\nmov r0.z, r0.w\n", (2, 0, 0, 0.5), 0xFF0040),
    ("nrm r0, c0\nmov r0.z, r0.w\n", (1, 1, 1, 1), 0x939393),
    ("nrm r0, c0.yzwx\n", (1, 1, 0, 2), 0x7200E4),
])
def test_nrm(make_device, body, c0, want):
    # visual.c test_nrm_instruction
    dev = wine_device(make_device)
    dev.SetRenderState(D3DRS_ZENABLE, D3DZB_FALSE)
    dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
    dev.SetVertexDeclaration(decl(dev, (0, D3DDECLTYPE_FLOAT3, D3DDECLUSAGE_POSITION, 0),
                                  (12, D3DDECLTYPE_FLOAT2, D3DDECLUSAGE_TEXCOORD, 0),
                                  (20, D3DDECLTYPE_FLOAT4, D3DDECLUSAGE_TEXCOORD, 1)))
    dev.SetVertexShader(dev.CreateVertexShader(asm(NRM_VS)))
    dev.SetPixelShader(dev.CreatePixelShader(asm("ps_3_0\n" + body + "mov oC0, r0\n")))
    dev.SetPixelShaderConstantF(0, c0, 1)
    quad = np.array([[-1, -1, .1, 1, 1, 0, 1, .3, .5], [1, -1, .1, 1, 1, 0, 1, .3, .5],
                     [-1, 1, .1, 1, 1, 0, 1, .3, .5], [1, 1, .1, 1, 1, 0, 1, .3, .5]], np.float32)

    def scene():
        dev.Clear(0, None, D3DCLEAR_TARGET, 0x80808080, 0.0, 0)
        draw(dev, quad, 36)
    got = probe(dev, [(320, 240)], scene)[(320, 240)]
    assert color_match(got, want), hex(got)


FP_VS_HEAD = ("vs_2_0\ndef c0, 0.0, 0.5, 1.0, 2.0\ndef c1, %s\ndcl_position v0\ndcl_texcoord0 v1\n")
FP_VS_FOOT = ("mul r0.y, r0.x, c0.w\nsge r0.z, r0.x, r0.y\nsge r0.y, r0, r0.x\nmul r0.z, r0.y, r0\n"
              "max r0.w, -r0.z, r0.z\nslt r0.y, r0.x, r0.x\nadd r0.z, r0.y, r0.y\nslt r0.y, c0.x, r0.w\n"
              "max r0.w, -r0.z, r0.z\nadd r0.z, -r0.y, c0\nslt r0.w, c0.x, r0\nmul r0.z, r0.w, r0\n"
              "mad r0.y, r0.z, c0, r0\nmov oT0.xy, r0\nmov oPos, v0\n")
FP_PS = ("ps_2_0\ndef c0, 0.0, 0.5, 1.0, 2.0\ndcl t0.xy\nmax r1.x, t0, c0\nmin r0.x, t0, c0\n"
         "add r0.x, r0, -r1\nmad r1.x, t0, c0.w, -t0\nabs r2.x, r1\nabs r0.x, r0\nabs r1.x, t0\n"
         "cmp r2.x, -r2, c0.z, c0\nabs r2.x, r2\ncmp r1.x, -r1, c0.z, c0\nabs r1.x, r1\n"
         "cmp r3.x, -r2, c0.z, c0\ncmp r2.x, -r1, c0.z, c0\ncmp r0.x, -r0, c0.y, c0\nmul r2.x, r2, r3\n"
         "cmp r0.x, -r2, c0.z, r0\ncmp r0.y, -r1.x, r0.x, c0.x\nmov r0.xz, t0.yzxw\nmov r0.w, c0.z\n"
         "mov oC0, r0\n")


@pytest.mark.parametrize("name,body,accepted", [
    # the colours four Windows drivers gave (r500, r600, nv40, nv50): d3d9emu picks one each,
    # by the rules of docs/shader-arithmetic.md
    ("log", "log r0.x, v1.x\n", (0x000000, 0x000000, 0xFF0000, 0xFF7F00)),
    ("pow", "pow r0.x, v1.x, v1.x\n", (0x0000FF, 0x0000FF, 0x00FF00, 0x0000FF)),
    ("nrm", "nrm r0.xyz, v1.x\n", (0xFF0000, 0xFF0000, 0x00FF00, 0xFF0000)),
    ("rcp1", "rcp r0.x, v1.x\n", (0x0000FF, 0x0000FF, 0xFF00FF, 0xFF7F00)),
    ("rcp2", "rcp r0.x, -v1.x\n", (0x0000FF, 0x000000, 0xFF0000, 0xFF7F00)),
    ("rsq1", "rsq r0.x, v1.x\n", (0x0000FF, 0x0000FF, 0xFF00FF, 0xFF7F00)),
    ("rsq2", "rsq r0.x, -v1.x\n", (0x0000FF, 0x0000FF, 0xFF00FF, 0xFF7F00)),
    ("lit", "lit r0, v1.xxxx\nmov r0.x, r0.z\n", (0xFF0000,)),          # (Wine's comment says v0.z; the token is r0.z)
    ("def1", "mov r0.x, c1.x\n", (0x0000FF, 0x007F00, 0x00FF00, 0x007F00)),
    ("def2", "mov r0.x, c1.y\n", (0xFF0000, 0xFF7F00, 0xFF0000, 0xFF7F00)),
    ("def3", "mov r0.x, c1.z\n", (0xFF00FF, 0xFF7F00, 0xFF00FF, 0xFF7F00)),
])
def test_fp_special(make_device, name, body, accepted):
    # visual.c fp_special_test: NaN, infinities and zeros through log, pow, nrm, rcp, rsq, lit
    # and def; the texture coordinate's x is 0 everywhere
    dev = wine_device(make_device)
    dev.SetFVF(D3DFVF_XYZ | D3DFVF_TEX1 | D3DFVF_TEXCOORDSIZE1_0)
    dev.SetPixelShader(dev.CreatePixelShader(asm(FP_PS)))
    dev.SetRenderState(D3DRS_ZENABLE, D3DZB_FALSE)
    defs = "0x7fc00000, 0xff800000, 0x7f800000, 0"
    src = FP_VS_HEAD % "0, 0, 0, 0" + body + FP_VS_FOOT
    tokens = list(asm(src))
    # def c1 = (NaN, -inf, inf, 0): written as bits (the assembler has no spelling for them)
    k = tokens.index(0xA00F0001)
    tokens[k + 1:k + 5] = [int(x, 16) if x.strip().startswith("0x") else 0 for x in defs.split(",")]
    dev.SetVertexShader(dev.CreateVertexShader(tokens))
    quad = np.array([[-1, 1, 0, 0], [1, 1, 1, 0], [-1, -1, 0, 0], [1, -1, 1, 0]], np.float32)

    def scene():
        dev.Clear(0, None, D3DCLEAR_TARGET, 0xFF00FF00, 0.0, 0)
        draw(dev, quad, 16)
    got = probe(dev, [(320, 240)], scene)[(320, 240)]
    assert any(color_match(got, a) for a in accepted), (name, hex(got))


# ---------------------------------------------------------------- inputs, outputs, linkage
def test_vshader_input_semantics(make_device):
    # visual.c test_vshader_input: inputs are matched by usage and usage index, whatever the
    # element order; an input the declaration lacks reads 0 (newer drivers)
    dev = wine_device(make_device)
    swapped = {1: "vs_1_1\ndcl_position v0\ndcl_texcoord0 v1\ndcl_texcoord1 v2\nmov oPos, v0\nmov r1, v1\n"
                  "sub oD0, r1, v2\n",
               2: "vs_2_0\ndcl_position v0\ndcl_texcoord0 v1\ndcl_texcoord1 v2\nmov oPos, v0\nmov r1, v1\n"
                  "sub oD0, r1, v2\n",
               3: "vs_3_0\ndcl_position o0\ndcl_color o1\ndcl_position v0\ndcl_texcoord0 v1\n"
                  "dcl_texcoord1 v2\nmov o0, v0\nmov r1, v1\nsub o1, r1, v2\n"}
    ps3 = dev.CreatePixelShader(asm("ps_3_0\ndcl_color0 v0\nmov oC0, v0\n"))
    pos = (0, D3DDECLTYPE_FLOAT3, D3DDECLUSAGE_POSITION, 0)
    twotex = decl(dev, pos, (12, D3DDECLTYPE_FLOAT4, D3DDECLUSAGE_TEXCOORD, 0),
                  (28, D3DDECLTYPE_FLOAT4, D3DDECLUSAGE_TEXCOORD, 1))
    onetex = decl(dev, pos, (12, D3DDECLTYPE_FLOAT4, D3DDECLUSAGE_TEXCOORD, 0))
    wrongidx = decl(dev, pos, (12, D3DDECLTYPE_FLOAT4, D3DDECLUSAGE_TEXCOORD, 1),
                    (28, D3DDECLTYPE_FLOAT4, D3DDECLUSAGE_TEXCOORD, 2))
    rightorder = decl(dev, pos, (12, D3DDECLTYPE_FLOAT4, D3DDECLUSAGE_TEXCOORD, 1),
                      (28, D3DDECLTYPE_FLOAT4, D3DDECLUSAGE_TEXCOORD, 0))

    def q(x0, y0, tc):
        return np.array([[x0, y0, .1] + tc, [x0, y0 + 1, .1] + tc, [x0 + 1, y0, .1] + tc, [x0 + 1, y0 + 1, .1] + tc],
                        np.float32)
    quad1 = q(-1, -1, [1, 0, 1, 0, 0, -1, .5, 0])
    quad2 = q(0, -1, [1, 0, 0, 0, 0, 0, 0, 0])
    quad3 = np.array([[-1, 0, .1, -1, 0, 0, 0, 1, -1, 0, 0], [-1, 1, .1, -1, 0, 0, 0, 0, -1, 1, 0],
                      [0, 0, .1, -1, 0, 0, 0, 1, 0, 0, 0], [0, 1, .1, -1, 0, 0, 0, -1, 0, 0, 0]], np.float32)
    quad4 = q(0, 0, [1, 0, 1, 0, 0, -1, .5, 0])
    for version in (1, 2, 3):
        vs = dev.CreateVertexShader(asm(swapped[version]))
        draws = [(twotex, quad1, (160, 360)), (onetex, quad2, (480, 360)), (rightorder, quad4, (480, 160)),
                 (wrongidx, quad3, (160, 120))]
        got = {}
        for d, quad, p in draws:
            def scene(d=d, quad=quad):
                dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0xFFFF0000, 1.0, 0)
                dev.SetVertexShader(vs)
                dev.SetPixelShader(ps3 if version == 3 else None)
                dev.SetVertexDeclaration(d)
                draw(dev, quad, 44)
            got.update(probe(dev, [p], scene))
        assert color_match(got[(160, 360)], 0xFFFF80), hex(got[(160, 360)])
        assert got[(480, 360)] == 0xFF0000               # the missing texcoord1 reads 0
        assert color_match(got[(160, 120)], 0xFF0080) or got[(160, 120)] == 0xFF0000
        assert got[(480, 160)] == 0x000000


def test_vshader_input_types(make_device):
    # test_vshader_input, second part: a D3DCOLOR element read as a texcoord and as a colour,
    # UBYTE4 as a colour (scaled by 1/256 in the shader), FLOAT4 as a colour; no colour: 0
    dev = wine_device(make_device)
    pos = (0, D3DDECLTYPE_FLOAT3, D3DDECLUSAGE_POSITION, 0)
    d_texcolor = decl(dev, pos, (12, D3DDECLTYPE_D3DCOLOR, D3DDECLUSAGE_TEXCOORD, 0))
    d_color = decl(dev, pos, (12, D3DDECLTYPE_D3DCOLOR, D3DDECLUSAGE_COLOR, 0))
    d_ubyte = decl(dev, pos, (12, D3DDECLTYPE_UBYTE4, D3DDECLUSAGE_COLOR, 0))
    d_float = decl(dev, pos, (12, D3DDECLTYPE_FLOAT4, D3DDECLUSAGE_COLOR, 0))
    d_none = decl(dev, pos)
    ps3 = dev.CreatePixelShader(asm("ps_3_0\ndcl_color0 v0\nmov oC0, v0\n"))
    shaders = {
        1: ("vs_1_1\ndcl_position v0\ndcl_texcoord v1\nmov oPos, v0\nmov oD0, v1\n",
            "vs_1_1\ndcl_position v0\ndcl_color v1\nmov oPos, v0\nmul oD0, c0, v1\n"),
        2: ("vs_2_0\ndcl_position v0\ndcl_texcoord v1\nmov oPos, v0\nmov oD0, v1\n",
            "vs_2_0\ndcl_position v0\ndcl_color v1\nmov oPos, v0\nmul oD0, c0, v1\n"),
        3: ("vs_3_0\ndcl_position o0\ndcl_color o1\ndcl_position v0\ndcl_texcoord v1\nmov o0, v0\nmov o1, v1\n",
            "vs_3_0\ndcl_position o0\ndcl_color o1\ndcl_position v0\ndcl_color v1\nmov o0, v0\nmul o1, c0, v1\n"),
    }
    colour = np.zeros(4, [("p", "<f4", 3), ("c", "<u4")])
    colour["c"] = 0x00FF8040

    def cq(x0, y0):
        v = colour.copy()
        v["p"] = [[x0, y0, .1], [x0, y0 + 1, .1], [x0 + 1, y0, .1], [x0 + 1, y0 + 1, .1]]
        return v
    quad4 = np.array([[0, 0, .1, 1, 1, 0, 0], [0, 1, .1, 1, 1, 0, 0], [1, 0, .1, 1, 1, 0, 1], [1, 1, .1, 1, 1, 0, 1]],
                     np.float32)
    full = np.array([[-1, -1, .1], [-1, 1, .1], [1, -1, .1], [1, 1, .1]], np.float32)
    for version, (tc_src, col_src) in shaders.items():
        tc_vs, col_vs = dev.CreateVertexShader(asm(tc_src)), dev.CreateVertexShader(asm(col_src))
        cases = [(tc_vs, d_texcolor, cq(-1, -1), 16, None, (160, 360), 0xFF8040),
                 (col_vs, d_ubyte, cq(0, -1), 16, 1 / 256, (480, 360), 0x4080FF),
                 (col_vs, d_color, cq(-1, 0), 16, 1.0, (160, 120), 0xFF8040),
                 (col_vs, d_float, quad4, 28, 1.0, (480, 160), 0xFFFF00),
                 (col_vs, d_none, full, 12, 1.0, (160, 360), 0x000000)]
        for vs, d, data, stride, scale, p, want in cases:
            def scene(vs=vs, d=d, data=data, stride=stride, scale=scale):
                dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0xFF0000FF, 1.0, 0)
                dev.SetVertexShader(vs)
                dev.SetPixelShader(ps3 if version == 3 else None)
                if scale is not None:
                    dev.SetVertexShaderConstantF(0, [scale] * 4, 1)
                dev.SetVertexDeclaration(d)
                dev.DrawPrimitiveUP(D3DPT_TRIANGLESTRIP, 2, data, stride)
            got = probe(dev, [p], scene)[p]
            assert color_match(got, want), (version, hex(got), hex(want))


@pytest.mark.parametrize("ps_src,want", [
    # visual.c pretransformed_varying_test: a ps_3_0 reads every element of pre-transformed
    # vertices by its semantic (the "todo" ones too: Wine's values are the Windows ones)
    ("dcl_blendweight v0\nmov oC0, v0\n", 0x191919),
    ("dcl_blendindices v0\nmov oC0, v0\n", 0x333333),
    ("dcl_normal v0\nmov oC0, v0\n", 0x4C4C4C),
    ("dcl_texcoord0 v0\nmov oC0, v0\n", 0x808C8C),
    ("dcl_tangent v0\nmov oC0, v0\n", 0x999999),
    ("dcl_binormal v0\nmov oC0, v0\n", 0xB2B2B2),
    ("dcl_color0 v0\nmov oC0, v0\n", 0xE6E6E6),
    ("dcl_fog v0\nmov oC0, v0\n", 0x666666),
    ("dcl_depth v0\nmov oC0, v0\n", 0xCCCCCC),
    ("dcl_color1 v0\nmov oC0, v0\n", 0x4488FF),
    ("dcl_texcoord1 v0\nmov oC0, v0\n", 0x000000),
    ("dcl_texcoord1 v0\nmov oC0, v0.w\n", 0x000000),
])
def test_pretransformed_varyings(make_device, ps_src, want):
    dev = wine_device(make_device)
    usages = [D3DDECLUSAGE_BLENDWEIGHT, D3DDECLUSAGE_BLENDINDICES, D3DDECLUSAGE_NORMAL, D3DDECLUSAGE_FOG,
              D3DDECLUSAGE_TEXCOORD, D3DDECLUSAGE_TANGENT, D3DDECLUSAGE_BINORMAL, D3DDECLUSAGE_DEPTH]
    els = [(0, D3DDECLTYPE_FLOAT4, D3DDECLUSAGE_POSITIONT, 0)]
    els += [(16 + 16 * k, D3DDECLTYPE_FLOAT4, u, 0) for k, u in enumerate(usages)]
    els += [(144, D3DDECLTYPE_D3DCOLOR, D3DDECLUSAGE_COLOR, 0), (148, D3DDECLTYPE_D3DCOLOR, D3DDECLUSAGE_COLOR, 1)]
    dev.SetVertexDeclaration(decl(dev, *els))
    v = np.zeros(4, [("f", "<f4", 36), ("c", "<u4", 2)])
    rows = [.1] * 4 + [.2] * 4 + [.3] * 4 + [.4] * 4 + [.5, .55, .55, .55] + [.6, .6, .6, .7] + [.7, .7, .7, .6] + \
        [.8] * 4
    for k, (x, y) in enumerate(((0, 0), (640, 0), (0, 480), (640, 480))):
        v["f"][k] = [x, y, .1, 1] + rows
        v["c"][k] = [0xE6E6E6E6, 0x224488FF]
    dev.SetPixelShader(dev.CreatePixelShader(asm("ps_3_0\n" + ps_src)))

    def scene():
        dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0xFFFFFFFF, 1.0, 0)
        dev.DrawPrimitiveUP(D3DPT_TRIANGLESTRIP, 2, v, 152)
    got = probe(dev, [(360, 240)], scene)[(360, 240)]
    assert color_match(got, want), hex(got)


@pytest.mark.parametrize("vs_src,ps_src,want", [
    # visual.c test_color_clamping (the cases with a pixel shader): vs_1_x / vs_2_x colours are
    # saturated, vs_3_0 ones are not: (2 + 2) * 0.25 = 1 only in 3_0
    ("vs_1_1\ndcl_position v0\ndef c0, 1, 1, 1, 1\nmov oPos, v0\nadd oD0, c0, c0\nadd oD1, c0, c0\n",
     "ps_1_1\ndef c0, 0.25, 0.25, 0.25, 0.25\nadd r0, v0, v1\nmul r0, r0, c0\n", 0x7F7F7F),
    ("vs_2_0\ndcl_position v0\ndef c0, 1, 1, 1, 1\nmov oPos, v0\nadd oD0, c0, c0\nadd oD1, c0, c0\n",
     "ps_2_0\ndcl v0\ndcl v1\ndef c0, 0.25, 0.25, 0.25, 0.25\nmov r0, v0\nadd r0, r0, v1\nmul r0, r0, c0\n"
     "mov oC0, r0\n", 0x7F7F7F),
    ("vs_3_0\ndcl_position v0\ndcl_position o0\ndcl_color0 o1\ndcl_color1 o2\ndef c0, 1, 1, 1, 1\n"
     "mov o0, v0\nadd o1, c0, c0\nadd o2, c0, c0\n",
     "ps_3_0\ndcl_color0 v0\ndcl_color1 v1\ndef c0, 0.25, 0.25, 0.25, 0.25\nmov r0, v0\nadd r0, r0, v1\n"
     "mul oC0, r0, c0\n", 0xFFFFFF),
])
def test_color_clamping(make_device, vs_src, ps_src, want):
    dev = wine_device(make_device)
    dev.SetRenderState(D3DRS_ZENABLE, D3DZB_FALSE)
    dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
    dev.SetRenderState(D3DRS_LIGHTING, 0)
    dev.SetFVF(D3DFVF_XYZ)
    dev.SetVertexShader(dev.CreateVertexShader(asm(vs_src)))
    dev.SetPixelShader(dev.CreatePixelShader(asm(ps_src)))

    def scene():
        dev.Clear(0, None, D3DCLEAR_TARGET, 0xFF00FF00, 0.0, 0)
        draw(dev, FULL)
    assert color_match(probe(dev, [(320, 240)], scene)[(320, 240)], want)


VS1 = "vs_1_1\ndcl_position v0\nmov oPos, v0\n"
VS1P = "vs_1_1\ndcl_position v0\ndef c0, 0.5, 0.5, 0.5, 0.5\nmov oPos, v0\nmov oD0.x, c0\nmov oD1.x, c0\nmov oT0.x, c0\n"
VS2 = VS1.replace("vs_1_1", "vs_2_0")
VS2P = VS1P.replace("vs_1_1", "vs_2_0")
VS3 = "vs_3_0\ndcl_position v0\ndcl_position o0\nmov o0, v0\n"
VS3P = ("vs_3_0\ndcl_position v0\ndcl_position o0\ndcl_color0 o1\ndcl_color1 o2\ndcl_texcoord0 o3\n"
        "def c0, 0.5, 0.5, 0.5, 0.5\nmov o0, v0\nmov o1.x, c0\nmov o2.x, c0\nmov o3.x, c0\n")
PS1D, PS1S, PS1T = "ps_1_1\nmov r0, v0\n", "ps_1_1\nmov r0, v1\n", "ps_1_1\ntexcoord t0\nmov r0, t0\n"
PS2D, PS2S, PS2T = "ps_2_0\ndcl v0\nmov oC0, v0\n", "ps_2_0\ndcl v1\nmov oC0, v1\n", "ps_2_0\ndcl t0\nmov oC0, t0\n"
PS3S, PS3T = "ps_3_0\ndcl_color1 v1\nmov oC0, v1\n", "ps_3_0\ndcl_texcoord0 v0\nmov oC0, v0\n"


@pytest.mark.parametrize("vs_src,ps_src,want,zero_alpha", [
    # visual.c test_uninitialized_varyings: what a pixel stage reads from outputs the vertex
    # stage never wrote (Windows: diffuse white, specular and texcoords (0, 0, 0, 0 or 1))
    (VS1, None, 0xFFFFFFFF, False), (None, PS1T, 0xFF000000, True), (None, PS2T, 0xFF000000, True),
    (VS1, PS1D, 0xFFFFFFFF, False), (VS1, PS1S, 0xFF000000, True), (VS1, PS1T, 0xFF000000, True),
    (VS2, PS2D, 0xFFFFFFFF, False), (VS2, PS2S, 0xFF000000, True), (VS2, PS2T, 0xFF000000, True),
    (VS3, PS3S, 0xFF000000, True), (VS3, PS3T, 0xFF000000, True),
    (VS1P, None, 0xFF7FFFFF, False), (VS1P, PS1D, 0xFF7FFFFF, False), (VS1P, PS1S, 0xFF7F0000, True),
    (VS1P, PS1T, 0xFF7F0000, True), (VS2P, PS2D, 0xFF7FFFFF, False), (VS2P, PS2S, 0xFF7F0000, True),
    (VS2P, PS2T, 0xFF7F0000, True), (VS3P, PS3S, 0x007F0000, False), (VS3P, PS3T, 0xFF7F0000, True),
])
def test_uninitialized_varyings(make_device, vs_src, ps_src, want, zero_alpha):
    dev = wine_device(make_device)
    dev.SetRenderState(D3DRS_ZENABLE, D3DZB_FALSE)
    dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
    dev.SetFVF(D3DFVF_XYZ)
    dev.SetVertexShader(dev.CreateVertexShader(asm(vs_src)) if vs_src else None)
    dev.SetPixelShader(dev.CreatePixelShader(asm(ps_src)) if ps_src else None)

    def scene():
        dev.Clear(0, None, D3DCLEAR_TARGET, 0xFF00FF00, 0.0, 0)
        draw(dev, FULL)
    probe(dev, [(320, 240)], scene)
    got = pixel(dev, 320, 240)

    def match(a, b):
        return color_match(a, b) and abs((a >> 24) - (b >> 24)) <= 1
    assert match(got, want) or (zero_alpha and match(got, want & 0x00FFFFFF)), hex(got)


def test_position_index(make_device):
    # visual.c test_position_index: POSITION1 is an ordinary varying between vs_3_0 and ps_3_0
    # (and dcl_position0 is refused in a ps_3_0)
    from d3d9emu import D3DError, D3DXSHADER_SKIPVALIDATION
    dev = wine_device(make_device)
    dev.SetVertexDeclaration(decl(dev, (0, D3DDECLTYPE_FLOAT3, D3DDECLUSAGE_POSITION, 0),
                                  (12, D3DDECLTYPE_FLOAT3, D3DDECLUSAGE_POSITION, 1)))
    vs = dev.CreateVertexShader(asm("vs_3_0\ndcl_position0 v0\ndcl_position1 v1\ndcl_position0 o0\n"
                                    "dcl_position1 o1\ndcl_texcoord0 o2\nmov o0, v0\nmov o1, v1\nmov o2, v1\n"))
    vs2 = dev.CreateVertexShader(asm("vs_3_0\ndcl_position0 v0\ndcl_position1 v1\ndcl_position0 o0\n"
                                     "dcl_texcoord0 o2\nmov o0, v0\nmov o2, v1\n"))
    with pytest.raises(D3DError):
        dev.CreatePixelShader(asm("ps_3_0\ndcl_position0 v0\nmov oC0, v0\n", D3DXSHADER_SKIPVALIDATION))
    ps = dev.CreatePixelShader(asm("ps_3_0\ndcl_position1 v0\nmov oC0, v0\n"))
    ps2 = dev.CreatePixelShader(asm("ps_3_0\ndcl_texcoord0 v0\nmov oC0, v0\n"))
    quad = np.array([[-1, -1, .5, 1, 0, 0], [-1, 1, .5, 1, 0, 0], [1, -1, .5, 0, 1, 0], [1, 1, .5, 0, 1, 0]],
                    np.float32)
    want = {(80, 240): 0xDF2000, (240, 240): 0x9F6000, (400, 240): 0x609F00, (560, 240): 0x20DF00}
    for v, p in ((vs, ps), (vs, ps2), (vs2, ps2)):
        def scene(v=v, p=p):
            dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0x00FF00FF, 1.0, 0)
            dev.SetVertexShader(v)
            dev.SetPixelShader(p)
            draw(dev, quad, 24)
        got = probe(dev, list(want), scene)
        for point, w in want.items():
            assert color_match(got[point], w), (point, hex(got[point]))


def test_vface(make_device):
    # visual.c vface_register_test: vFace >= 0 for triangles clockwise on screen, < 0 for the
    # others (culling off): cmp r0, vFace, green, red
    dev = wine_device(make_device)
    dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
    dev.SetVertexShader(vs3_passthrough(dev))
    dev.SetPixelShader(dev.CreatePixelShader(asm("ps_3_0\ndef c0, 0, 1, 0, 0\ndef c1, 1, 0, 0, 0\ndcl vFace\n"
                                                 "mov r1, c1\ncmp r0, vFace, c0, r1\nmov oC0, r0\n")))
    dev.SetFVF(D3DFVF_XYZ)
    tris = np.array([[-1, -1, .1], [1, -1, .1], [-1, 0, .1], [1, -1, .1], [1, 0, .1], [-1, 0, .1],
                     [-1, 0, .1], [-1, 1, .1], [1, 0, .1], [1, 0, .1], [-1, 1, .1], [1, 1, .1]], np.float32)

    def scene():
        dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0xFF0000FF, 1.0, 0)
        dev.DrawPrimitiveUP(D3DPT_TRIANGLELIST, 4, tris, 12)
    got = probe(dev, [(160, 360), (160, 120)], scene)
    assert got[(160, 360)] == 0xFF0000 and got[(160, 120)] == 0x00FF00


def test_fragment_coords(make_device):
    # visual.c test_fragment_coords: vPos holds the pixel's integer coordinates (pixel exact)
    from d3d9emu import D3DFMT_X8R8G8B8
    dev = wine_device(make_device)
    dev.SetVertexShader(vs3_passthrough(dev))
    ps = dev.CreatePixelShader(asm("ps_3_0\ndcl vPos.xy\nsub r0.xy, vPos.xy, c0.zw\nmov r1, c0\nmov r2.a, c0.y\n"
                                   "mov r2.r, c0.y\ncmp r2.g, r0.x, r1.x, r1.y\ncmp r2.b, r0.y, r1.x, r1.y\n"
                                   "mov oC0, r2\n"))
    frac = dev.CreatePixelShader(asm("ps_3_0\ndef c0, 0, 0, 0, 0\ndcl vPos.xy\nmov r0, c0\nfrc r0.xy, vPos.xy\n"
                                     "mov oC0, r0\n"))
    dev.SetPixelShader(ps)
    dev.SetFVF(D3DFVF_XYZ)
    quad = np.array([[-1, -1, .1, 0, 0], [-1, 1, .1, 0, 1], [1, -1, .1, 1, 0], [1, 1, .1, 1, 1]], np.float32)
    dev.SetPixelShaderConstantF(0, [1, 0, 320, 240], 1)

    def scene():
        dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0xFF0000FF, 1.0, 0)
        draw(dev, quad, 20)
    got = probe(dev, [(319, 239), (320, 239), (319, 240), (320, 240)], scene, pad=0)
    assert got == {(319, 239): 0x000000, (320, 239): 0x00FF00, (319, 240): 0x0000FF, (320, 240): 0x00FFFF}
    # an offscreen 32x32 target, centre (16, 16)
    rt = dev.CreateRenderTarget(32, 32, D3DFMT_X8R8G8B8, 0, 0, True)
    back = dev.GetBackBuffer(0, 0)
    dev.SetPixelShaderConstantF(0, [1, 0, 16, 16], 1)
    dev.SetRenderTarget(0, rt)
    dev.Clear(0, None, D3DCLEAR_ZBUFFER, 0, 1.0, 0)     # (Wine's first clear covered the whole depth buffer)
    draw(dev, quad, 20)
    px = rt.pixels() & 0x00FFFFFF
    assert (px[14, 14], px[14, 18], px[18, 14], px[18, 18]) == (0x000000, 0x00FF00, 0x0000FF, 0x00FFFF)
    dev.SetPixelShader(frac)
    dev.Clear(0, None, D3DCLEAR_TARGET, 0xFF0000FF, 0.0, 0)
    draw(dev, quad, 20)
    assert rt.pixels()[14, 14] & 0x00FFFFFF == 0
    dev.SetRenderTarget(0, back)


@pytest.mark.parametrize("version", ["ps_1_1", "ps_2_0"])
def test_texkill(make_device, version):
    # visual.c texkill_test: a pixel is killed where a texture coordinate component is below 0:
    # x, y, z in ps_1_x, all four in ps_2_0 (R24)
    dev = wine_device(make_device)
    vertex = np.array([[-1, -1, 1, -.1, .9, .9, -.1], [-1, 1, 1, -.1, .9, -.1, .9],
                       [1, -1, 0, .9, -.1, .9, -.1], [1, 1, 0, .9, -.1, -.1, .9]], np.float32)
    if version == "ps_1_1":
        ps = dev.CreatePixelShader(asm("ps_1_1\ndef c0, 1, 0, 0, 1\ntexkill t0\nmov r0, c0\n"))
        clear, drawn = 0xFF00FF00, 0xFF0000
    else:
        ps = dev.CreatePixelShader(asm("ps_2_0\ndcl t0\ndef c0, 0, 0, 1, 1\ntexkill t0\nmov oC0, c0\n"))
        clear, drawn = 0xFFFFFF00, 0x0000FF
    dev.SetPixelShader(ps)
    dev.SetFVF(D3DFVF_XYZ | D3DFVF_TEXCOORDSIZE4_0 | D3DFVF_TEX1)
    kept = {1: [(66, 49), (575, 49), (66, 433), (66, 430), (575, 433), (575, 430)],
            2: [(66, 49), (575, 49), (66, 430), (575, 430)]}[1 if version == "ps_1_1" else 2]
    points = [(63, 46), (66, 46), (63, 49), (66, 49), (578, 46), (575, 46), (578, 49), (575, 49),
              (63, 430), (63, 433), (66, 433), (66, 430), (578, 430), (578, 433), (575, 433), (575, 430)]

    def scene():
        dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, clear, 1.0, 0)
        draw(dev, vertex, 28)
    got = probe(dev, points, scene, pad=0)
    for p in points:
        assert got[p] == (drawn if p in kept else clear & 0xFFFFFF), (p, hex(got[p]))


def test_vshader_float16(make_device):
    # visual.c test_vshader_float16: FLOAT16_4 colours through a vs_1_1 (half 1.0 = 0x3c00)
    from d3d9emu import D3DDECLTYPE_FLOAT16_4
    dev = wine_device(make_device)
    dev.SetRenderState(D3DRS_LIGHTING, 0)
    dev.SetVertexDeclaration(decl(dev, (0, D3DDECLTYPE_FLOAT3, D3DDECLUSAGE_POSITION, 0),
                                  (12, D3DDECLTYPE_FLOAT16_4, D3DDECLUSAGE_COLOR, 0)))
    dev.SetVertexShader(dev.CreateVertexShader(asm("vs_1_1\ndcl_position v0\ndcl_color v1\nmov oPos, v0\n"
                                                   "mov oD0, v1\n")))
    vtx = np.dtype([("p", "<f4", 3), ("c", "<u4", 2)])
    cases = [((-1, -1), (0x3C000000, 0), (160, 360), 0x00FF00), ((0, -1), (0x00003C00, 0), (480, 360), 0xFF0000),
             ((0, 0), (0, 0x00003C00), (480, 120), 0x0000FF), ((-1, 0), (0, 0x3C000000), (160, 120), 0x000000)]
    for (x0, y0), c, p, want in cases:
        q = np.zeros(4, vtx)
        q["p"] = [[x0, y0, .1], [x0, y0 + 1, .1], [x0 + 1, y0, .1], [x0 + 1, y0 + 1, .1]]
        q["c"] = c

        def scene(q=q):
            dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0xFF000000, 1.0, 0)
            dev.DrawPrimitiveUP(D3DPT_TRIANGLESTRIP, 2, q, 20)
        assert probe(dev, [p], scene)[p] == want
