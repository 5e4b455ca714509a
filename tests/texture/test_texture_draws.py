"""Textured draws on the reference device: tests derived from Wine's d3d9 visual.c (the values
it records on Windows), the fixed-function stage cascade with D3DTA_TEXTURE, texture
coordinates (TEXCOORDINDEX, texture transforms, projection) and the shader texture
instructions (texld / texldp / texldb / texldl / texldd / dsx / dsy)."""
import warnings

import numpy as np
import pytest

from d3d9emu import *
from d3d9emu.testing import frame
from d3d9emu.testing.plugin import textures_ref_only

pytestmark = textures_ref_only()

REF = D3DDEVTYPE_REF
XYZ_TEX = np.dtype([("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("u", "<f4"), ("v", "<f4")])
TL = np.dtype([("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("rhw", "<f4"), ("c", "<u4"), ("s", "<u4"),
               ("u", "<f4"), ("v", "<f4")])


def fill(tex, level, argb):
    d = tex.GetLevelDesc(level)
    lr = tex.LockRect(level, None, 0)
    lr.pBits[:d.Height, :4 * d.Width].view(np.uint32)[...] = argb
    tex.UnlockRect(level)


def rgb(dev, x, y):
    p = frame(dev)[y, x]
    return (int(p[0]) << 16) | (int(p[1]) << 8) | int(p[2])


def quad_xyz(x0, y0, x1, y1):
    v = np.zeros(4, XYZ_TEX)
    v["x"], v["y"] = [x0, x0, x1, x1], [y0, y1, y0, y1]
    v["u"], v["v"] = [0, 0, 1, 1], [0, 1, 0, 1]
    return v


def test_maxmip_wine_visual(make_device):
    """Wine visual.c maxmip_test (Windows values), at a quarter of its size with the texture
    still magnified: three levels red / green / blue; with MIPFILTER NONE, MAXMIPLEVEL is
    ignored (level 0); with POINT, MAXMIPLEVEL 0..2 picks that level and 3 the last one."""
    dev = make_device(160, 120, D3DFMT_X8R8G8B8)
    tex = dev.CreateTexture(32, 32, 3, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED, None)
    for lv, c in enumerate((0xFFFF0000, 0xFF00FF00, 0xFF0000FF)):
        fill(tex, lv, c)
    dev.SetTexture(0, tex)
    dev.SetFVF(D3DFVF_XYZ | D3DFVF_TEX1)
    dev.SetRenderState(D3DRS_LIGHTING, FALSE)
    quads = [quad_xyz(-1, -1, 0, 0), quad_xyz(0, -1, 1, 0), quad_xyz(0, 0, 1, 1), quad_xyz(-1, 0, 0, 1)]
    probes = [(40, 90), (120, 90), (120, 30), (40, 30)]            # MAXMIPLEVEL 0, 1, 2, 3
    for mip, want in ((D3DTEXF_NONE, [0xFF0000] * 4), (D3DTEXF_POINT, [0xFF0000, 0x00FF00, 0x0000FF, 0x0000FF])):
        dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0xFFFFFFFF, 1.0, 0)
        dev.SetSamplerState(0, D3DSAMP_MIPFILTER, mip)
        for k, q in enumerate(quads):
            dev.SetSamplerState(0, D3DSAMP_MAXMIPLEVEL, k)
            dev.DrawPrimitiveUP(D3DPT_TRIANGLESTRIP, 2, q, XYZ_TEX.itemsize)
        assert [rgb(dev, x, y) for x, y in probes] == want


def tl_quad(w, h, diffuse=0xFFFFFFFF, specular=0, uv=(0, 1, 0, 1)):
    v = np.zeros(4, TL)
    v["x"], v["y"] = [-0.5, w - 0.5, -0.5, w - 0.5], [-0.5, -0.5, h - 0.5, h - 0.5]
    v["z"], v["rhw"], v["c"], v["s"] = 0.5, 1.0, diffuse, specular
    u0, u1, v0, v1 = uv
    v["u"], v["v"] = [u0, u1, u0, u1], [v0, v0, v1, v1]
    return v


def draw_tl(dev, v):
    dev.SetFVF(D3DFVF_XYZRHW | D3DFVF_DIFFUSE | D3DFVF_SPECULAR | D3DFVF_TEX1)
    dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0x00000000, 1.0, 0)
    dev.DrawPrimitiveUP(D3DPT_TRIANGLESTRIP, 2, v, TL.itemsize)
    return frame(dev)


def solid_texture(dev, argb, stage=0):
    tex = dev.CreateTexture(2, 2, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED, None)
    fill(tex, 0, argb)
    dev.SetTexture(stage, tex)
    return tex


def unpack(c):
    return np.array([(c >> 16) & 255, (c >> 8) & 255, c & 255, (c >> 24) & 255]) / 255.0


def q8(x):
    return np.floor(np.clip(x, 0, 1) * 255 + 0.5).astype(int)


T, D, F, S = 0x80C04020, 0xFF608040, 0x40204080, 0x00101010     # texture, diffuse, TFACTOR, specular
t, d, f = unpack(T), unpack(D), unpack(F)
# expected results written from the D3DTOP definitions (docs' D3DTEXTUREOP page), rgb then alpha
OPS = [
    (D3DTOP_SELECTARG1, t), (D3DTOP_SELECTARG2, d), (D3DTOP_MODULATE, t * d), (D3DTOP_MODULATE2X, 2 * t * d),
    (D3DTOP_MODULATE4X, 4 * t * d), (D3DTOP_ADD, t + d), (D3DTOP_ADDSIGNED, t + d - 0.5),
    (D3DTOP_ADDSIGNED2X, 2 * (t + d - 0.5)), (D3DTOP_SUBTRACT, t - d), (D3DTOP_ADDSMOOTH, t + d - t * d),
    (D3DTOP_BLENDDIFFUSEALPHA, t * d[3] + d * (1 - d[3])), (D3DTOP_BLENDTEXTUREALPHA, t * t[3] + d * (1 - t[3])),
    (D3DTOP_BLENDFACTORALPHA, t * f[3] + d * (1 - f[3])), (D3DTOP_BLENDTEXTUREALPHAPM, t + d * (1 - t[3])),
    (D3DTOP_BLENDCURRENTALPHA, t * d[3] + d * (1 - d[3])),
    (D3DTOP_MODULATEALPHA_ADDCOLOR, t + t[3] * d), (D3DTOP_MODULATECOLOR_ADDALPHA, t * d + t[3]),
    (D3DTOP_MODULATEINVALPHA_ADDCOLOR, (1 - t[3]) * d + t), (D3DTOP_MODULATEINVCOLOR_ADDALPHA, (1 - t) * d + t[3]),
    (D3DTOP_DOTPRODUCT3, np.full(4, 4 * np.dot(t[:3] - 0.5, d[:3] - 0.5))),
    (D3DTOP_MULTIPLYADD, f + t * d), (D3DTOP_LERP, f * t + (1 - f) * d),
]


@pytest.mark.parametrize("op,want", OPS, ids=[str(o) for o, _ in OPS])
def test_every_colour_op_with_a_texture(make_device, op, want):
    dev = make_device(4, 4)
    solid_texture(dev, T)
    dev.SetRenderState(D3DRS_TEXTUREFACTOR, F)
    dev.SetTextureStageState(0, D3DTSS_COLOROP, op)
    dev.SetTextureStageState(0, D3DTSS_COLORARG1, D3DTA_TEXTURE)
    dev.SetTextureStageState(0, D3DTSS_COLORARG2, D3DTA_DIFFUSE)
    dev.SetTextureStageState(0, D3DTSS_COLORARG0, D3DTA_TFACTOR)
    dev.SetTextureStageState(0, D3DTSS_ALPHAOP, D3DTOP_SELECTARG1)
    dev.SetTextureStageState(0, D3DTSS_ALPHAARG1, D3DTA_DIFFUSE)
    with warnings.catch_warnings():
        if op != D3DTOP_SELECTARG2:           # the texture cascade runs and honours TEXTUREFACTOR: no report
            warnings.simplefilter("error", D3D9EmuWarning)
        img = draw_tl(dev, tl_quad(4, 4, D))
    alpha = want[3] if op == D3DTOP_DOTPRODUCT3 else d[3]      # DOTPRODUCT3 writes alpha too
    expect = list(q8(want[:3])) + [q8(alpha)]
    assert np.abs(img[1, 2].astype(int) - expect).max() <= 1, (img[1, 2], expect)


def test_two_stages_temp_modifiers_and_specular(make_device):
    dev = make_device(4, 4)
    solid_texture(dev, T, 0)
    solid_texture(dev, 0xFF204060, 1)
    t1 = unpack(0xFF204060)
    dev.SetRenderState(D3DRS_TEXTUREFACTOR, F)
    dev.SetRenderState(D3DRS_SPECULARENABLE, TRUE)
    # stage 0: TEMP = complement(texture0) * diffuse; stage 1: CURRENT = texture1 + TEMP.alpha-replicated
    dev.SetTextureStageState(0, D3DTSS_COLORARG1, D3DTA_TEXTURE | D3DTA_COMPLEMENT)
    dev.SetTextureStageState(0, D3DTSS_COLORARG2, D3DTA_DIFFUSE)
    dev.SetTextureStageState(0, D3DTSS_ALPHAOP, D3DTOP_SELECTARG1)
    dev.SetTextureStageState(0, D3DTSS_ALPHAARG1, D3DTA_TEXTURE)
    dev.SetTextureStageState(0, D3DTSS_RESULTARG, D3DTA_TEMP)
    dev.SetTextureStageState(1, D3DTSS_COLOROP, D3DTOP_ADD)
    dev.SetTextureStageState(1, D3DTSS_COLORARG1, D3DTA_TEXTURE)
    dev.SetTextureStageState(1, D3DTSS_COLORARG2, D3DTA_TEMP | D3DTA_ALPHAREPLICATE)
    dev.SetTextureStageState(1, D3DTSS_ALPHAOP, D3DTOP_SELECTARG1)
    dev.SetTextureStageState(1, D3DTSS_ALPHAARG1, D3DTA_CURRENT)
    dev.SetTextureStageState(1, D3DTSS_TEXCOORDINDEX, 0)
    img = draw_tl(dev, tl_quad(4, 4, D, S))
    temp = np.append((1 - t[:3]) * d[:3], t[3])
    rgb_ = np.clip(t1[:3] + temp[3], 0, 1) + unpack(S)[:3]
    expect = list(q8(rgb_)) + [q8(d[3])]                  # CURRENT alpha is still the diffuse alpha
    assert np.abs(img[2, 1].astype(int) - expect).max() <= 1, (img[2, 1], expect)


def test_a_stage_reading_an_unbound_texture_ends_the_cascade(make_device):
    dev = make_device(4, 4)
    solid_texture(dev, T, 0)
    dev.SetTextureStageState(1, D3DTSS_COLOROP, D3DTOP_ADD)         # stage 1 has no texture
    img = draw_tl(dev, tl_quad(4, 4, D))
    assert np.abs(img[1, 1].astype(int) - (list(q8(t[:3] * d[:3])) + [q8(t[3])])).max() <= 1


def test_texture_transform_translates_2d_coordinates_with_the_third_row(make_device):
    """D3D9 applies D3DTS_TEXTUREn to (u, v, 1, 0) for 2D coordinates with COUNT2: the
    translation of a 2D texture matrix is its third row (_31, _32)."""
    dev = make_device(8, 8)
    tex = dev.CreateTexture(2, 1, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED, None)
    lr = tex.LockRect(0, None, 0)
    lr.pBits[0, :8].view(np.uint32)[:] = [0xFFFF0000, 0xFF00FF00]
    tex.UnlockRect(0)
    dev.SetTexture(0, tex)
    m = D3DXMATRIX()
    D3DXMatrixIdentity(m)
    m._31 = 0.5                                                     # u + 0.5: the green texel
    dev.SetTransform(D3DTS_TEXTURE0, m)
    dev.SetRenderState(D3DRS_LIGHTING, FALSE)
    dev.SetFVF(D3DFVF_XYZ | D3DFVF_TEX1)
    q = quad_xyz(-1, -1, 1, 1)
    q["u"] = [0, 0, 0.5, 0.5]                                       # u 0..0.5 (-> 0.5..1)
    for flags, want in ((D3DTTFF_COUNT2, (0, 255, 0)), (D3DTTFF_DISABLE, (255, 0, 0))):
        dev.SetTextureStageState(0, D3DTSS_TEXTURETRANSFORMFLAGS, flags)
        dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0, 1.0, 0)
        dev.DrawPrimitiveUP(D3DPT_TRIANGLESTRIP, 2, q, XYZ_TEX.itemsize)
        assert tuple(frame(dev)[4, 2][:3]) == want


def test_projected_coordinates_divide_per_pixel(make_device):
    """COUNT3 | PROJECTED: u / q and v / q after interpolation (a 3-component coordinate)."""
    dev = make_device(8, 8)
    tex = dev.CreateTexture(2, 1, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED, None)
    lr = tex.LockRect(0, None, 0)
    lr.pBits[0, :8].view(np.uint32)[:] = [0xFFFF0000, 0xFF00FF00]
    tex.UnlockRect(0)
    dev.SetTexture(0, tex)
    dt = np.dtype([("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("rhw", "<f4"), ("u", "<f4"), ("v", "<f4"),
                   ("q", "<f4")])
    v = np.zeros(4, dt)
    v["x"], v["y"] = [-0.5, 7.5, -0.5, 7.5], [-0.5, -0.5, 7.5, 7.5]
    v["z"], v["rhw"] = 0.5, 1.0
    # (u, q) = (0.3, 1) on the left, (0.3, 0.4) on the right: u / q crosses 0.5 where
    # 0.3 / (1 - 0.6 s) = 0.5, s = 2/3 of the way, not at the affine midpoint of u
    v["u"], v["v"], v["q"] = [0.3, 0.3, 0.3, 0.3], 0.5, [1.0, 0.4, 1.0, 0.4]
    dev.SetFVF(D3DFVF_XYZRHW | D3DFVF_TEX1 | D3DFVF_TEXCOORDSIZE3(0))
    dev.SetTextureStageState(0, D3DTSS_TEXTURETRANSFORMFLAGS, D3DTTFF_COUNT3 | D3DTTFF_PROJECTED)
    dev.SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_SELECTARG1)
    dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0, 1.0, 0)
    dev.DrawPrimitiveUP(D3DPT_TRIANGLESTRIP, 2, v, dt.itemsize)
    img = frame(dev)
    # pixel x samples s = (x + 0.5) / 8: red while s < 2/3 (x <= 4), green from x = 5
    assert [tuple(img[3, x][:3]) for x in (0, 4, 5, 7)] == [(255, 0, 0), (255, 0, 0), (0, 255, 0), (0, 255, 0)]


# ---------------------------------------------------------------- shaders
def ps(src):
    buf, _ = D3DXAssembleShader(src, len(src), None, None, 0)
    return buf


def mip_texture(dev):
    """64x64, 7 levels: level k is grey 32 k + 16 (so each level is recognisable)."""
    tex = dev.CreateTexture(64, 64, 0, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED, None)
    for lv in range(tex.GetLevelCount()):
        g = 32 * lv + 16
        fill(tex, lv, 0xFF000000 | g << 16 | g << 8 | g)
    dev.SetTexture(0, tex)
    dev.SetSamplerState(0, D3DSAMP_MIPFILTER, D3DTEXF_POINT)
    return tex


def draw_shader(dev, src, uv=(0, 1, 0, 1), w=16, h=16):
    dev.SetPixelShader(dev.CreatePixelShader(ps(src)))
    return draw_tl(dev, tl_quad(w, h, uv=uv))


def test_texld_matches_the_fixed_function_stage(make_device):
    dev = make_device(16, 16)
    rng = np.random.default_rng(2)
    tex = dev.CreateTexture(8, 8, 0, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED, None)
    for lv in range(tex.GetLevelCount()):
        d = tex.GetLevelDesc(lv)
        fill(tex, lv, rng.integers(0, 2 ** 32, (d.Height, d.Width), dtype=np.uint64).astype(np.uint32))
    dev.SetTexture(0, tex)
    for s, val in ((D3DSAMP_MINFILTER, D3DTEXF_LINEAR), (D3DSAMP_MAGFILTER, D3DTEXF_LINEAR),
                   (D3DSAMP_MIPFILTER, D3DTEXF_LINEAR), (D3DSAMP_ADDRESSU, D3DTADDRESS_MIRROR)):
        dev.SetSamplerState(0, s, val)
    dev.SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_SELECTARG1)
    uv = (-0.8, 1.9, 0.2, 0.9)
    fixed = draw_tl(dev, tl_quad(16, 16, uv=uv))
    shaded = draw_shader(dev, "ps_2_0\ndcl t0.xy\ndcl_2d s0\ntexld r0, t0, s0\nmov oC0, r0\n", uv)
    assert np.array_equal(fixed, shaded)
    assert len(np.unique(fixed.reshape(-1, 4), axis=0)) > 20        # a real image, not a flat colour


@pytest.mark.parametrize("src,level", [
    ("ps_2_0\ndcl t0.xy\ndcl_2d s0\ntexld r0, t0, s0\nmov oC0, r0\n", 2),            # 64 texels / 16 px: lambda 2
    ("ps_2_0\ndef c0, 0, 0, 0, 2\ndcl t0.xy\ndcl_2d s0\nmov r1, t0\nmov r1.w, c0.w\n"
     "texldb r0, r1, s0\nmov oC0, r0\n", 4),                                          # bias +2
    ("ps_3_0\ndef c0, 0, 0, 0, 5\ndcl_texcoord0 v0.xy\ndcl_2d s0\nmov r1, v0\nmov r1.w, c0.w\n"
     "texldl r0, r1, s0\nmov oC0, r0\n", 5),                                          # lod 5
    ("ps_2_x\ndef c0, 0.0625, 0, 0, 0\ndcl t0.xy\ndcl_2d s0\n"
     "texldd r0, t0, s0, c0, c0\nmov oC0, r0\n", 2),                                  # 64 / 16 texels a pixel
    ("ps_2_0\ndef c0, 0, 0, 0, 2\ndcl t0.xy\ndcl_2d s0\nmul r1, t0, c0.w\nmov r1.w, c0.w\n"
     "texldp r0, r1, s0\nmov oC0, r0\n", 2),                                          # (2u, 2v) / 2
])
def test_shader_texture_instructions_pick_their_level(make_device, src, level):
    dev = make_device(16, 16)
    mip_texture(dev)
    img = draw_shader(dev, src)
    g = 32 * level + 16
    assert tuple(img[5, 6][:3]) == (g, g, g)


def test_dsx_dsy_are_quad_differences(make_device):
    dev = make_device(16, 16)
    # u runs 0 .. 1 over 16 pixels: d/dx = 1/16; v 0 .. 0.5: d/dy = 1/32; scaled by 8 into colour
    src = ("ps_2_x\ndef c0, 8, 8, 0, 1\ndcl t0.xy\ndsx r0, t0\ndsy r1, t0\nmov r2, c0.z\n"
           "mul r2.x, r0.x, c0.x\nmul r2.y, r1.y, c0.y\nmov r2.w, c0.w\nmov oC0, r2\n")
    img = draw_shader(dev, src, uv=(0, 1, 0, 0.5))
    assert tuple(img[7, 9][:3]) == (128, 64, 0)


FACE_COLOURS = [0xFFFF0000, 0xFF00FF00, 0xFF0000FF, 0xFFFFFF00, 0xFF00FFFF, 0xFFFF00FF]


def cube_texture(dev):
    """A 2x2-texel cube map: every face a solid colour but its texel (0, 1) (left column,
    bottom row), which is white."""
    cube = dev.CreateCubeTexture(2, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED, None)
    for face, c in enumerate(FACE_COLOURS):
        lr = cube.LockRect(face, 0, None, 0)
        px = lr.pBits[:2, :8].view(np.uint32)
        px[...] = c
        px[1, 0] = 0xFFFFFFFF
        cube.UnlockRect(face, 0)
    dev.SetTexture(0, cube)
    return cube


# direction -> (face, white?): faces by the major axis; on +X the direction (1, -0.5, 0.5) has
# sc = -z, tc = -y, so u = 0.25, v = 0.75: texel (0, 1) - the D3D9 / GL face table (Wine maps
# D3DCUBEMAP_FACES one to one onto GL's faces)
CUBE_PROBES = [((1, 0.1, 0.2), 0, False), ((1, -0.5, 0.5), 0, True), ((-1, 0.1, -0.2), 1, False),
               ((0.1, 1, 0.2), 2, False), ((-0.5, 1, 0.5), 2, True), ((0.2, -1, 0.1), 3, False),
               ((0.1, 0.2, 1), 4, False), ((-0.5, -0.5, 1), 4, True), ((-0.1, 0.2, -1), 5, False),
               ((0.5, -0.5, -1), 5, True)]


@pytest.mark.parametrize("direction,face,white", CUBE_PROBES)
def test_cube_maps_pick_the_major_axis_face(make_device, direction, face, white):
    dev = make_device(4, 4)
    cube_texture(dev)
    dt = np.dtype([("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("rhw", "<f4"), ("s", "<f4"), ("t", "<f4"),
                   ("r", "<f4")])
    v = np.zeros(4, dt)
    v["x"], v["y"] = [-0.5, 3.5, -0.5, 3.5], [-0.5, -0.5, 3.5, 3.5]
    v["z"], v["rhw"] = 0.5, 1.0
    v["s"], v["t"], v["r"] = direction
    dev.SetFVF(D3DFVF_XYZRHW | D3DFVF_TEX1 | D3DFVF_TEXCOORDSIZE3(0))
    dev.SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_SELECTARG1)
    dev.SetSamplerState(0, D3DSAMP_ADDRESSU, D3DTADDRESS_WRAP)      # cube faces clamp whatever it says
    dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0, 1.0, 0)
    dev.DrawPrimitiveUP(D3DPT_TRIANGLESTRIP, 2, v, dt.itemsize)
    want = 0xFFFFFF if white else FACE_COLOURS[face] & 0xFFFFFF
    assert rgb(dev, 1, 2) == want


def test_texld_of_a_cube_sampler(make_device):
    dev = make_device(4, 4)
    cube_texture(dev)
    src = "ps_2_0\ndef c0, -1, 0.1, 0.2, 0\ndcl_cube s0\ntexld r0, c0, s0\nmov oC0, r0\n"
    draw_shader(dev, src, w=4, h=4)
    assert rgb(dev, 2, 2) == FACE_COLOURS[1] & 0xFFFFFF


@pytest.mark.parametrize("normal,face", [((0, 0, -1), 5), ((-0.6, 0.2, -0.77), 1)])
def test_reflection_vector_coordinates_look_up_the_cube(make_device, normal, face):
    """TCI_CAMERASPACEREFLECTIONVECTOR without a local viewer: r = u - 2 (n.u) n with u =
    (0, 0, 1). A normal facing the camera reflects back to -Z; (-0.6, 0.2, -0.77) gives r =
    (-0.924, 0.308, -0.186): -X, at face coordinates (0.40, 0.33)."""
    dev = make_device(8, 8)
    cube_texture(dev)
    dt = np.dtype([("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("nx", "<f4"), ("ny", "<f4"), ("nz", "<f4")])
    v = np.zeros(4, dt)
    v["x"], v["y"], v["z"] = [-1, 1, -1, 1], [1, 1, -1, -1], 0.5
    v["nx"], v["ny"], v["nz"] = normal
    dev.SetFVF(D3DFVF_XYZ | D3DFVF_NORMAL)
    dev.SetRenderState(D3DRS_LIGHTING, FALSE)
    dev.SetRenderState(D3DRS_LOCALVIEWER, FALSE)
    dev.SetTextureStageState(0, D3DTSS_TEXCOORDINDEX, D3DTSS_TCI_CAMERASPACEREFLECTIONVECTOR)
    dev.SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_SELECTARG1)
    dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0, 1.0, 0)
    dev.DrawPrimitiveUP(D3DPT_TRIANGLESTRIP, 2, v, dt.itemsize)
    assert rgb(dev, 4, 4) == FACE_COLOURS[face] & 0xFFFFFF


def test_render_to_texture_then_sample_it(make_device):
    """A D3DUSAGE_RENDERTARGET texture's level as the render target: what a Clear and a draw
    leave there is what the next draw samples (the texture is marked changed by both)."""
    dev = make_device(8, 8)
    rt = dev.CreateTexture(4, 4, 1, D3DUSAGE_RENDERTARGET, D3DFMT_A8R8G8B8, D3DPOOL_DEFAULT, None)
    level = rt.GetSurfaceLevel(0)
    back = dev.GetRenderTarget(0)
    dev.SetRenderTarget(0, level)
    dev.Clear(0, None, D3DCLEAR_TARGET, 0xFF336699, 1.0, 0)
    dev.SetTexture(0, rt)
    dev.SetRenderTarget(0, back)
    img = draw_tl(dev, tl_quad(8, 8))
    assert rgb(dev, 2, 5) == 0x336699
    dev.SetTexture(0, None)
    dev.SetRenderTarget(0, level)
    dev.SetRenderState(D3DRS_ZENABLE, D3DZB_FALSE)
    tri = tl_quad(4, 4, diffuse=0xFFC08040)
    dev.SetFVF(D3DFVF_XYZRHW | D3DFVF_DIFFUSE | D3DFVF_SPECULAR | D3DFVF_TEX1)
    dev.DrawPrimitiveUP(D3DPT_TRIANGLESTRIP, 2, tri, TL.itemsize)            # fills the texture
    dev.SetRenderTarget(0, back)
    dev.SetTexture(0, rt)
    img = draw_tl(dev, tl_quad(8, 8))
    assert rgb(dev, 2, 5) == 0xC08040 and tuple(img[7, 7][:3]) == (0xC0, 0x80, 0x40)
    level.Release()
    back.Release()


def test_texture_transform_flags_wine_visual(make_device):
    """Wine visual.c texture_transform_flags_test (Windows values), on a 64x64 gradient (red =
    y / 64, green = x / 64 as Wine fills it, CLAMP, point sampling) and a smaller device: each
    quad's colour tells which texel its (u, v) became."""
    dev = make_device(64, 48, D3DFMT_X8R8G8B8)
    size = 64
    tex = dev.CreateTexture(size, size, 1, 0, D3DFMT_X8R8G8B8, D3DPOOL_MANAGED, None)
    lr = tex.LockRect(0, None, 0)
    y, x = np.mgrid[0:size, 0:size]
    r, g = (y * 255.0 / size).astype(np.uint32), (x * 255.0 / size).astype(np.uint32)
    lr.pBits[:size, :4 * size].view(np.uint32)[...] = 0xFF000000 | r << 16 | g << 8
    tex.UnlockRect(0)
    dev.SetTexture(0, tex)
    for s, val in ((D3DSAMP_ADDRESSU, D3DTADDRESS_CLAMP), (D3DSAMP_ADDRESSV, D3DTADDRESS_CLAMP)):
        dev.SetSamplerState(0, s, val)
    dev.SetRenderState(D3DRS_LIGHTING, FALSE)

    def texel(u, v):                         # the colour of the texel (u, v) samples
        i, j = min(int(u * size), size - 1), min(int(v * size), size - 1)
        return (int(j * 255.0 / size) << 16) | (int(i * 255.0 / size) << 8)

    def quad(x0, y0, x1, y1, u, v):
        q = np.zeros(4, XYZ_TEX)
        q["x"], q["y"], q["z"], q["u"], q["v"] = [x0, x0, x1, x1], [y0, y1, y0, y1], 0.1, u, v
        return q

    def matrix(**entries):
        m = D3DXMATRIX()
        for k, val in entries.items():
            setattr(m, k, val)
        return m

    def draw(q, flags, m):
        dev.SetTransform(D3DTS_TEXTURE0, m)
        dev.SetTextureStageState(0, D3DTSS_TEXTURETRANSFORMFLAGS, flags)
        dev.SetFVF(D3DFVF_XYZ | D3DFVF_TEX1)
        dev.DrawPrimitiveUP(D3DPT_TRIANGLESTRIP, 2, q, XYZ_TEX.itemsize)

    dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0xFF0000FF, 1.0, 0)
    draw(quad(-1, -1, 0, 0, 1, 1), D3DTTFF_DISABLE, matrix())             # the matrix is ignored
    draw(quad(-1, 0, 0, 1, 1, 1), D3DTTFF_COUNT2, matrix())               # zero matrix: (0, 0)
    draw(quad(0, 0, 1, 1, 0.5, 0.5), D3DTTFF_COUNT4, matrix(_31=1.0, _42=1.0))   # (u, v, 1, 0) -> (1, 0)
    tl = np.zeros(4, np.dtype([("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("rhw", "<f4"), ("u", "<f4"),
                               ("v", "<f4")]))
    tl["x"], tl["y"], tl["z"], tl["rhw"], tl["u"], tl["v"] = [32, 32, 64, 64], [48, 24, 48, 24], 0.1, 1.0, 0.0, 1.0
    dev.SetTransform(D3DTS_TEXTURE0, matrix())
    dev.SetFVF(D3DFVF_XYZRHW | D3DFVF_TEX1)                                # XYZRHW: not transformed
    dev.SetTextureStageState(0, D3DTSS_TEXTURETRANSFORMFLAGS, D3DTTFF_COUNT2)
    dev.DrawPrimitiveUP(D3DPT_TRIANGLESTRIP, 2, tl, tl.dtype.itemsize)
    assert [rgb(dev, *p) for p in ((16, 36), (16, 12), (48, 12), (48, 36))] == [
        texel(1, 1), 0x000000, texel(1, 0), texel(0, 1)]
    # Windows: FFFF00 (FEFE00), 000000, 00FF00 (00FE00), FF0000 with a 4096-texel gradient

    dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0xFF0000FF, 1.0, 0)
    draw(quad(-1, -1, 0, 0, 0.8, 0.2), D3DTTFF_COUNT2, matrix(_32=1.0))   # (u, v, 1, 0) -> (0, 1)
    draw(quad(0, -1, 1, 0, 0.8, 0.2), D3DTTFF_COUNT1, matrix(_32=1.0))    # COUNT1: (u, v) as given
    draw(quad(-1, 0, 0, 1, 0.5, 1.0), D3DTTFF_COUNT2, matrix())
    draw(quad(0, 0, 1, 1, 0.5, 1.0), D3DTTFF_COUNT1, matrix())
    assert [rgb(dev, *p) for p in ((16, 36), (16, 12), (48, 12), (48, 36))] == [
        texel(0, 1), 0x000000, texel(0.5, 1.0), texel(0.8, 0.2)]
    # Windows: FF0000, 000000, FF8000 (FE7F00), 33CC00
