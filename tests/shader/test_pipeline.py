"""Shaders in the draw pipeline: a vertex shader with the fixed-function pixel stage,
fixed-function vertex processing with a pixel shader, pre-transformed vertices, flat shading,
alpha and depth after the pixel shader, points and lines, software vertex processing,
ProcessVertices. Where a shader computes what fixed function computes, the frames must be
equal pixel for pixel."""
import numpy as np
import pytest

from d3d9emu import (D3DBLEND_ONE, D3DCLEAR_TARGET, D3DCLEAR_ZBUFFER, D3DCMP_GREATER, D3DCMP_LESS,
                     D3DCREATE_MIXED_VERTEXPROCESSING, D3DCULL_NONE, D3DDECLTYPE_FLOAT4,
                     D3DDECLUSAGE_TEXCOORD, D3DFVF_DIFFUSE, D3DFVF_XYZ, D3DFVF_XYZRHW, D3DPOOL_MANAGED,
                     D3DPT_LINELIST, D3DPT_POINTLIST, D3DPT_TRIANGLELIST, D3DPT_TRIANGLESTRIP,
                     D3DRS_ALPHAFUNC, D3DRS_ALPHAREF, D3DRS_ALPHATESTENABLE, D3DRS_CULLMODE, D3DRS_LIGHTING,
                     D3DRS_SHADEMODE, D3DRS_ZFUNC, D3DSHADE_FLAT, D3DError, D3DSBT_ALL)
from d3d9emu.testing import frame
from shader_helpers import asm, decl, pixel, rgb


COLORED = np.dtype([("p", "<f4", 3), ("c", "<u4")])


def tris():
    """Two overlapping coloured triangles in clip space (identity transforms: clip = position)."""
    v = np.zeros(6, COLORED)
    v["p"] = [[-0.9, -0.8, 0.2], [-0.1, 0.9, 0.6], [0.8, -0.5, 0.4],
              [-0.7, 0.6, 0.5], [0.9, 0.7, 0.1], [0.2, -0.9, 0.9]]
    v["c"] = [0xFFFF0000, 0xFF00FF00, 0xFF0000FF, 0x80FFFF00, 0xFF00FFFF, 0x40FF00FF]
    return v


def setup(dev):
    dev.SetRenderState(D3DRS_LIGHTING, 0)
    dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
    dev.SetFVF(D3DFVF_XYZ | D3DFVF_DIFFUSE)


def draw_frame(dev, vs=None, ps=None, data=None):
    dev.SetVertexShader(vs)
    dev.SetPixelShader(ps)
    dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0xFF202020, 1.0, 0)
    data = tris() if data is None else data
    dev.DrawPrimitiveUP(D3DPT_TRIANGLELIST, len(data) // 3, data, data.dtype.itemsize)
    return frame(dev)


PASS_VS = "vs_1_1\ndcl_position v0\ndcl_color v1\nmov oPos, v0\nmov oD0, v1\n"
PASS_PS = "ps_2_0\ndcl v0\nmov oC0, v0\n"


@pytest.mark.parametrize("flat", [False, True])
def test_shaders_that_do_what_fixed_function_does_give_its_frame(make_device, flat):
    dev = make_device(48, 40)
    setup(dev)
    if flat:
        dev.SetRenderState(D3DRS_SHADEMODE, D3DSHADE_FLAT)
    ff = draw_frame(dev)
    vs = dev.CreateVertexShader(asm(PASS_VS))
    ps = dev.CreatePixelShader(asm(PASS_PS))
    assert np.array_equal(draw_frame(dev, vs=vs), ff)                    # VS + fixed-function pixels
    assert np.array_equal(draw_frame(dev, ps=ps), ff)                    # fixed-function vertices + PS
    assert np.array_equal(draw_frame(dev, vs=vs, ps=ps), ff)
    vs3 = dev.CreateVertexShader(asm("vs_3_0\ndcl_position v0\ndcl_color v1\ndcl_position o0\ndcl_color o5\n"
                                     "mov o0, v0\nmov o5, v1\n"))
    ps3 = dev.CreatePixelShader(asm("ps_3_0\ndcl_color v3\nmov oC0, v3\n"))
    assert np.array_equal(draw_frame(dev, vs=vs3, ps=ps3), ff)           # linked by semantic, not register
    assert (ff != ff[0, 0]).any()                                       # (the frame shows the triangles)


def test_flat_shading_applies_to_colours_only(make_device):
    dev = make_device(32, 32)
    setup(dev)
    dev.SetRenderState(D3DRS_SHADEMODE, D3DSHADE_FLAT)
    vs = dev.CreateVertexShader(asm("vs_2_0\ndcl_position v0\ndcl_color v1\nmov oPos, v0\nmov oD0, v1\n"
                                    "mov oT0, v1\n"))
    colour = dev.CreatePixelShader(asm(PASS_PS))
    texcoord = dev.CreatePixelShader(asm("ps_2_0\ndcl t0\nmov oC0, t0\n"))
    v = np.zeros(3, COLORED)
    v["p"] = [[-1, -1, .5], [-1, 3, .5], [3, -1, .5]]
    v["c"] = [0xFFFF0000, 0xFF00FF00, 0xFF0000FF]
    flat = draw_frame(dev, vs, colour, v)
    assert (flat[..., :3] == [255, 0, 0]).all()                          # the first vertex's colour
    smooth = draw_frame(dev, vs, texcoord, v)
    assert len(np.unique(smooth[..., 1])) > 8                           # texture coordinates interpolate


def test_alpha_test_and_blending_see_the_pixel_shader_colour(make_device):
    dev = make_device(16, 16)
    setup(dev)
    ps = dev.CreatePixelShader(asm("ps_2_0\ndef c0, 1, 0.5, 0, 0.25\nmov oC0, c0\n"))
    quad = np.zeros(4, COLORED)
    quad["p"] = [[-1, -1, .5], [-1, 1, .5], [1, -1, .5], [1, 1, .5]]
    dev.SetPixelShader(ps)
    dev.SetRenderState(D3DRS_ALPHATESTENABLE, 1)
    dev.SetRenderState(D3DRS_ALPHAFUNC, D3DCMP_GREATER)
    dev.SetRenderState(D3DRS_ALPHAREF, 0x80)
    dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0xFF000000, 1.0, 0)
    dev.DrawPrimitiveUP(D3DPT_TRIANGLESTRIP, 2, quad, 16)
    assert rgb(dev, 8, 8) == 0                                          # alpha 0.25 fails > 0.5
    dev.SetRenderState(D3DRS_ALPHAREF, 0x20)
    dev.DrawPrimitiveUP(D3DPT_TRIANGLESTRIP, 2, quad, 16)
    assert pixel(dev, 8, 8) == 0x40FF8000


def test_odepth_replaces_the_interpolated_depth(make_device):
    dev = make_device(16, 16)
    setup(dev)
    quad = np.zeros(4, COLORED)
    quad["p"] = [[-1, -1, .1], [-1, 1, .1], [1, -1, .1], [1, 1, .1]]
    quad["c"] = 0xFF00FF00
    ps = dev.CreatePixelShader(asm("ps_2_0\ndcl v0\ndef c0, 0.75, 0, 0, 0\nmov oC0, v0\nmov oDepth, c0.x\n"))
    dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0xFF000000, 1.0, 0)
    dev.SetPixelShader(ps)
    dev.DrawPrimitiveUP(D3DPT_TRIANGLESTRIP, 2, quad, 16)
    depth = dev.GetDepthStencilSurface().to_depth()
    assert np.allclose(depth, 0.75, atol=1e-6)
    # a fixed-function quad at z = 0.5 now passes LESS, one at 0.9 does not
    dev.SetPixelShader(None)
    dev.SetRenderState(D3DRS_ZFUNC, D3DCMP_LESS)
    quad["p"][:, 2] = 0.9
    quad["c"] = 0xFFFF0000
    dev.DrawPrimitiveUP(D3DPT_TRIANGLESTRIP, 2, quad, 16)
    assert rgb(dev, 8, 8) == 0x00FF00
    quad["p"][:, 2] = 0.5
    dev.DrawPrimitiveUP(D3DPT_TRIANGLESTRIP, 2, quad, 16)
    assert rgb(dev, 8, 8) == 0xFF0000


def test_killed_pixels_write_no_depth(make_device):
    dev = make_device(16, 16)
    setup(dev)
    quad = np.zeros(4, COLORED)
    quad["p"] = [[-1, -1, .2], [-1, 1, .2], [1, -1, .2], [1, 1, .2]]
    ps = dev.CreatePixelShader(asm("ps_2_0\ndef c0, -1, 0, 0, 0\ntexkill c0\nmov oC0, c0\n".replace(
        "texkill c0", "mov r0, c0\ntexkill r0")))
    dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0xFF0000FF, 1.0, 0)
    dev.SetPixelShader(ps)
    dev.DrawPrimitiveUP(D3DPT_TRIANGLESTRIP, 2, quad, 16)
    assert rgb(dev, 5, 5) == 0x0000FF
    assert np.allclose(dev.GetDepthStencilSurface().to_depth(), 1.0)


def test_pretransformed_vertices_bypass_the_vertex_shader(make_device):
    dev = make_device(16, 16)
    dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
    dev.SetFVF(D3DFVF_XYZRHW | D3DFVF_DIFFUSE)
    v = np.zeros(4, [("p", "<f4", 4), ("c", "<u4")])
    v["p"] = [[0, 0, .5, 1], [16, 0, .5, 1], [0, 16, .5, 1], [16, 16, .5, 1]]
    v["c"] = 0xFF123456
    dev.SetVertexShader(dev.CreateVertexShader(asm("vs_1_1\ndcl_position v0\nmov oPos, c0\nmov oD0, c0\n")))
    dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0, 1.0, 0)
    dev.DrawPrimitiveUP(D3DPT_TRIANGLESTRIP, 2, v, 20)
    assert rgb(dev, 8, 8) == 0x123456


def test_points_take_their_size_from_opts(make_device):
    dev = make_device(32, 32)
    setup(dev)
    vs = dev.CreateVertexShader(asm("vs_1_1\ndcl_position v0\ndcl_color v1\ndef c0, 6, 0, 0, 0\nmov oPos, v0\n"
                                    "mov oD0, v1\nmov oPts, c0.x\n"))
    v = np.zeros(1, COLORED)
    v["p"] = [[0.0, 0.0, 0.5]]
    v["c"] = 0xFFFFFFFF
    dev.SetVertexShader(vs)
    dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0, 1.0, 0)
    dev.DrawPrimitiveUP(D3DPT_POINTLIST, 1, v, 16)
    lit = frame(dev)[..., 0] > 0
    assert lit.sum() == 36 and lit[13:19, 13:19].all()
    line = np.zeros(2, COLORED)
    line["p"] = [[-0.5, 0.25, .5], [0.5, 0.25, .5]]
    line["c"] = 0xFF00FF00
    dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0, 1.0, 0)
    dev.DrawPrimitiveUP(D3DPT_LINELIST, 1, line, 16)
    row = frame(dev)[12, :, 1]
    assert (row[8:24] == 255).all() and row[:7].max() == 0


def test_software_vertex_processing_on_a_mixed_device(make_device):
    # visual.c test_mvp_software_vertex_shaders: a shader defining c256 draws in software mode;
    # relative reads reach c256 in software mode and read 0 beyond c255 in hardware mode
    dev = make_device(16, 16, flags=D3DCREATE_MIXED_VERTEXPROCESSING)
    setup(dev)
    quad = np.zeros(4, COLORED)
    quad["p"] = [[-1, -1, 0], [-1, 1, 0], [1, -1, 0], [1, 1, 0]]
    quad["c"] = 0xFFFF0000
    from shader_helpers import renumbered
    from d3d9emu._ffi import lib
    pure_sw = dev.CreateVertexShader(renumbered(asm("vs_2_0\ndcl_position v0\ndef c255, 1, 1, 1, 1\nmov oD0, c255\n"
                                                    "mov oPos, v0\n"), lib.D3DSPR_CONST, 255, 256))
    reladdr = dev.CreateVertexShader(asm("vs_2_0\ndcl_position v0\ndef c1, 1, 1, 1, 1\nmova a0.x, c0.x\n"
                                         "mov oD0, c[a0.x]\nmov oD0.z, c1\nmov oPos, v0\n"))
    dev.SetVertexShader(pure_sw)
    dev.SetSoftwareVertexProcessing(True)
    dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0, 0.0, 0)
    dev.DrawPrimitiveUP(D3DPT_TRIANGLESTRIP, 2, quad, 16)
    assert rgb(dev, 5, 5) == 0xFFFFFF
    dev.SetVertexShader(reladdr)
    dev.SetVertexShaderConstantF(0, [256, 0, 0, 0], 1)
    dev.SetVertexShaderConstantF(256, [0, 1, 0, 1], 1)
    dev.DrawPrimitiveUP(D3DPT_TRIANGLESTRIP, 2, quad, 16)
    assert rgb(dev, 5, 5) == 0x00FFFF                                   # c[256] is the colour set
    dev.SetSoftwareVertexProcessing(False)
    dev.DrawPrimitiveUP(D3DPT_TRIANGLESTRIP, 2, quad, 16)
    assert rgb(dev, 5, 5) == 0x0000FF                                   # c[256] reads 0 in hardware mode


def test_declarations_without_position_feed_a_vertex_shader(make_device):
    dev = make_device(16, 16)
    setup(dev)
    dev.SetVertexDeclaration(decl(dev, (0, D3DDECLTYPE_FLOAT4, D3DDECLUSAGE_TEXCOORD, 3)))
    dev.SetVertexShader(dev.CreateVertexShader(asm("vs_2_0\ndcl_texcoord3 v2\ndef c0, 1, 0.5, 0, 1\n"
                                                   "mov oPos, v2\nmov oD0, c0\n")))
    quad = np.array([[-1, -1, .5, 1], [-1, 1, .5, 1], [1, -1, .5, 1], [1, 1, .5, 1]], np.float32)
    dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0, 1.0, 0)
    dev.DrawPrimitiveUP(D3DPT_TRIANGLESTRIP, 2, quad, 16)
    assert rgb(dev, 8, 8) == 0xFF8000


def test_process_vertices_runs_the_vertex_shader(make_device):
    dev = make_device(64, 64)
    setup(dev)
    vb = dev.CreateVertexBuffer(2 * 16, 0, D3DFVF_XYZ | D3DFVF_DIFFUSE, D3DPOOL_MANAGED)
    v = vb.Lock(0, 0, 0, COLORED)
    v["p"] = [[0.5, -0.5, 0.25], [-1, 1, 1]]
    v["c"] = 0xFF000000
    vb.Unlock()
    dev.SetStreamSource(0, vb, 0, 16)
    dev.SetVertexShader(dev.CreateVertexShader(asm("vs_2_0\ndcl_position v0\ndef c0, 2, 2, 1, 1\n"
                                                   "def c1, 0.25, 0.5, 1, 1\nmul oPos, v0, c0\nmov oPos.w, c0.w\n"
                                                   "mov oD0, c1\n")))
    out = dev.process_vertices(0, 2)
    assert np.allclose(out["position"][0], [64, 64, 0.25, 1])          # x 1.0 -> right edge, y -1.0 -> bottom
    assert np.allclose(out["diffuse"][0], [0.25, 0.5, 1, 1])


def test_a_state_block_brings_back_shaders_and_constants_for_a_draw(make_device):
    dev = make_device(16, 16)
    setup(dev)
    vs = dev.CreateVertexShader(asm("vs_2_0\ndcl_position v0\nmov oPos, v0\nmov oD0, c7\n"))
    dev.SetVertexShader(vs)
    dev.SetVertexShaderConstantF(7, [0, 1, 0, 1], 1)
    block = dev.CreateStateBlock(D3DSBT_ALL)
    dev.SetVertexShader(None)
    dev.SetVertexShaderConstantF(7, [1, 0, 0, 1], 1)
    block.Apply()
    quad = np.zeros(4, COLORED)
    quad["p"] = [[-1, -1, .5], [-1, 1, .5], [1, -1, .5], [1, 1, .5]]
    dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0, 1.0, 0)
    dev.DrawPrimitiveUP(D3DPT_TRIANGLESTRIP, 2, quad, 16)
    assert rgb(dev, 8, 8) == 0x00FF00


def test_blend_with_a_pixel_shader(make_device):
    from d3d9emu import D3DRS_ALPHABLENDENABLE, D3DRS_DESTBLEND, D3DRS_SRCBLEND
    dev = make_device(16, 16)
    setup(dev)
    dev.SetPixelShader(dev.CreatePixelShader(asm("ps_2_0\ndef c0, 0.25, 0.5, 0, 1\nmov oC0, c0\n")))
    dev.SetRenderState(D3DRS_ALPHABLENDENABLE, 1)
    dev.SetRenderState(D3DRS_SRCBLEND, D3DBLEND_ONE)
    dev.SetRenderState(D3DRS_DESTBLEND, D3DBLEND_ONE)
    quad = np.zeros(4, COLORED)
    quad["p"] = [[-1, -1, .5], [-1, 1, .5], [1, -1, .5], [1, 1, .5]]
    dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0xFF400000, 1.0, 0)
    dev.DrawPrimitiveUP(D3DPT_TRIANGLESTRIP, 2, quad, 16)
    assert rgb(dev, 8, 8) == 0x808000


def test_vertex_shader_in_a_draw_that_reads_past_the_buffers_still_fails(make_device):
    dev = make_device(16, 16)
    setup(dev)
    dev.SetVertexShader(dev.CreateVertexShader(asm(PASS_VS)))
    vb = dev.CreateVertexBuffer(3 * 16, 0, 0, D3DPOOL_MANAGED)
    dev.SetStreamSource(0, vb, 0, 16)
    with pytest.raises(D3DError):
        dev.DrawPrimitive(D3DPT_TRIANGLELIST, 0, 2)
