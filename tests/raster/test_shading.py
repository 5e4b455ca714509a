"""Flat and Gouraud shading against the lecture's scanline formulas; perspective correction."""
import numpy as np
import pytest

from helpers import clear, draw_tl, frame, make_device, tl_vertices
from d3d9emu import *

# The lecture's triangle: vertex 1 on top, 2 bottom-left, 3 right (screen pixels).
P1, P2, P3 = (30.0, 4.0), (4.0, 56.0), (60.0, 50.0)
I1, I2, I3 = np.array([255, 0, 0]), np.array([0, 255, 0]), np.array([0, 0, 255])


def lecture_gouraud(xp, ys):
    """I_a, I_b on the edges 1-2 and 1-3 at scanline ys, then I_p between them (lecture slide
    'Gouraud Shading'), in float64."""
    (x1, y1), (x2, y2), (x3, y3) = P1, P2, P3
    ia = I1 - (I1 - I2) * (y1 - ys) / (y1 - y2)
    ib = I1 - (I1 - I3) * (y1 - ys) / (y1 - y3)
    xa = x1 - (x1 - x2) * (y1 - ys) / (y1 - y2)
    xb = x1 - (x1 - x3) * (y1 - ys) / (y1 - y3)
    return ib - (ib - ia) * (xb - xp) / (xb - xa), xa, xb


def draw_lecture_triangle(dev, shade):
    dev.SetRenderState(D3DRS_SHADEMODE, shade)
    dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
    colors = [D3DCOLOR_XRGB(*I1), D3DCOLOR_XRGB(*I2), D3DCOLOR_XRGB(*I3)]
    draw_tl(dev, D3DPT_TRIANGLELIST, tl_vertices([P1, P2, P3], colors, rhw=0.5))


def test_gouraud_matches_lecture_scanline_formulas():
    dev = make_device(64, 64)
    clear(dev)
    draw_lecture_triangle(dev, D3DSHADE_GOURAUD)
    img = frame(dev).astype(int)
    checked = 0
    for ys in range(6, 49):         # scanlines crossing edges 1-2 and 1-3
        _, xa, xb = lecture_gouraud(0, ys)
        for xp in range(int(np.ceil(xa)) + 1, int(np.floor(xb))):
            expect, _, _ = lecture_gouraud(xp, ys)
            assert np.abs(img[ys, xp, :3] - expect).max() <= 1, (xp, ys, img[ys, xp], expect)
            checked += 1
    assert checked > 800


def test_flat_uses_first_vertex_everywhere():
    dev = make_device(64, 64)
    clear(dev)
    draw_lecture_triangle(dev, D3DSHADE_FLAT)
    img = frame(dev)
    covered = img[..., :3].any(-1)
    assert covered.sum() > 1000
    assert (img[covered][:, :3] == I1).all()


@pytest.mark.parametrize("prim,verts,first", [
    # strip: triangle k's first vertex is k; fan: triangle k's is k+1 (spec digest §2.3)
    (D3DPT_TRIANGLESTRIP, [(2, 2), (30, 2), (2, 30), (30, 30)], [0, 1]),
    (D3DPT_TRIANGLEFAN, [(16, 16), (2, 2), (30, 2), (30, 30)], [1, 2]),
])
def test_flat_provoking_vertex_of_strips_and_fans(prim, verts, first):
    dev = make_device(32, 32)
    clear(dev)
    dev.SetRenderState(D3DRS_SHADEMODE, D3DSHADE_FLAT)
    dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
    colors = [0xFFFF0000, 0xFF00FF00, 0xFF0000FF, 0xFFFFFF00]
    draw_tl(dev, prim, tl_vertices(verts, colors))
    img = frame(dev)
    seen = {tuple(c) for c in img[img[..., :3].any(-1)][:, :3]}
    expect = {tuple(int(colors[i] >> s & 255) for s in (16, 8, 0)) for i in first}
    assert seen == expect


def test_perspective_correct_interpolation():
    # Two vertices with rhw 1 and one with rhw 1/4: along the edge the colour follows
    # (c0 rhw0 (1-t) + c1 rhw1 t) / (rhw0 (1-t) + rhw1 t), not the screen-linear t.
    dev = make_device(64, 8)
    clear(dev)
    dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
    v = tl_vertices([(0, 0, 0.5, 1.0), (64, 0, 0.5, 0.25), (0, 8, 0.5, 1.0)],
                    [0xFF000000, 0xFFFF0000, 0xFF000000])
    # make the third vertex continue the edge so row 0 sees a pure 0 -> 1 ramp
    v[2]["x"], v[2]["y"] = 0, 64
    v[2]["rhw"] = 1.0
    draw_tl(dev, D3DPT_TRIANGLELIST, v)
    row = frame(dev)[0, :, 0].astype(float)
    for x in (8, 16, 32, 48):
        t = x / 64.0
        expect = 255 * (0.25 * t) / (1.0 * (1 - t) + 0.25 * t)
        assert abs(row[x] - expect) <= 1, (x, row[x], expect)


def test_specular_added_only_with_specularenable(device):
    clear(device)
    device.SetFVF(D3DFVF_XYZRHW | D3DFVF_DIFFUSE | D3DFVF_SPECULAR)
    v = np.zeros(4, [("p", "<f4", 4), ("d", "<u4"), ("s", "<u4")])
    v["p"] = [(0, 0, 0.5, 1), (64, 0, 0.5, 1), (0, 64, 0.5, 1), (64, 64, 0.5, 1)]
    v["d"] = 0xFF402000
    v["s"] = 0xFF101010
    device.DrawPrimitiveUP(D3DPT_TRIANGLESTRIP, 2, v, v.itemsize)
    assert tuple(frame(device)[10, 10, :3]) == (0x40, 0x20, 0x00)
    device.SetRenderState(D3DRS_SPECULARENABLE, TRUE)
    device.DrawPrimitiveUP(D3DPT_TRIANGLESTRIP, 2, v, v.itemsize)
    assert tuple(frame(device)[10, 10, :3]) == (0x50, 0x30, 0x10)


def test_missing_vertex_colour_is_white_when_unlit(device):
    clear(device)
    device.SetFVF(D3DFVF_XYZRHW)
    v = np.array([(0, 0, 0.5, 1), (64, 0, 0.5, 1), (0, 64, 0.5, 1)], np.float32)
    device.DrawPrimitiveUP(D3DPT_TRIANGLELIST, 1, v, 16)
    assert tuple(frame(device)[5, 5]) == (255, 255, 255, 255)
