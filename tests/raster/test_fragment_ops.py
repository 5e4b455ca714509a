"""Alpha test, blending, colour write mask, scissor, lines, points and fill modes."""
import numpy as np
import pytest

from helpers import clear, count_mode, coverage, draw_tl, frame, tl_vertices
from d3d9emu import *


def fullscreen(dev, color, z=0.5):
    w = dev.GetViewport().Width
    h = dev.GetViewport().Height
    draw_tl(dev, D3DPT_TRIANGLESTRIP, tl_vertices([(0, 0, z), (w, 0, z), (0, h, z), (w, h, z)], color))


def pixel(dev, x=4, y=4):
    return tuple(int(c) for c in frame(dev)[y, x])


@pytest.mark.parametrize("func,ref,alpha,kept", [
    (D3DCMP_GREATER, 0x80, 0x81, True), (D3DCMP_GREATER, 0x80, 0x80, False),
    (D3DCMP_LESS, 0x80, 0x7F, True), (D3DCMP_EQUAL, 0x40, 0x40, True), (D3DCMP_NEVER, 0, 0xFF, False),
    (D3DCMP_GREATEREQUAL, 0x80, 0x80, True), (D3DCMP_NOTEQUAL, 0x80, 0x80, False),
])
def test_alpha_test(func, ref, alpha, kept, make_device):
    dev = make_device(8, 8)
    clear(dev, 0xFF000000)
    dev.SetRenderState(D3DRS_ALPHATESTENABLE, TRUE)
    dev.SetRenderState(D3DRS_ALPHAFUNC, func)
    dev.SetRenderState(D3DRS_ALPHAREF, ref)
    fullscreen(dev, (alpha << 24) | 0x00FFFFFF)
    assert (pixel(dev)[0] == 255) == kept
    # a rejected fragment writes no depth either
    d = dev.GetDepthStencilSurface().to_depth()[4, 4]
    assert (abs(d - 0.5) < 1e-6) == kept


def blend_expect(src, dst, fs, fd, op=lambda s, d: s + d):
    """One channel of the blend equation in float64, then to 8 bits (docs/behaviour.md §2.6)."""
    return int(np.floor(np.clip(op(src * fs, dst * fd), 0, 1) * 255 + 0.5))


def test_blend_srcalpha_invsrcalpha(make_device):
    dev = make_device(8, 8)
    clear(dev, 0xFF2040FF)
    dev.SetRenderState(D3DRS_ALPHABLENDENABLE, TRUE)
    dev.SetRenderState(D3DRS_SRCBLEND, D3DBLEND_SRCALPHA)
    dev.SetRenderState(D3DRS_DESTBLEND, D3DBLEND_INVSRCALPHA)
    fullscreen(dev, 0x60FF8000)          # alpha 0x60
    a = 0x60 / 255
    r, g, b, _ = pixel(dev)
    assert r == blend_expect(1.0, 0x20 / 255, a, 1 - a)
    assert g == blend_expect(0x80 / 255, 0x40 / 255, a, 1 - a)
    assert b == blend_expect(0.0, 1.0, a, 1 - a)


@pytest.mark.parametrize("op,fn", [
    (D3DBLENDOP_SUBTRACT, lambda s, d: s - d), (D3DBLENDOP_REVSUBTRACT, lambda s, d: d - s),
])
def test_blend_ops(op, fn, make_device):
    dev = make_device(8, 8)
    clear(dev, 0xFF404040)
    dev.SetRenderState(D3DRS_ALPHABLENDENABLE, TRUE)
    dev.SetRenderState(D3DRS_BLENDOP, op)
    dev.SetRenderState(D3DRS_SRCBLEND, D3DBLEND_ONE)
    dev.SetRenderState(D3DRS_DESTBLEND, D3DBLEND_ONE)
    fullscreen(dev, 0xFFC0C0C0)
    assert pixel(dev)[0] == blend_expect(0xC0 / 255, 0x40 / 255, 1, 1, fn)


def test_blend_min_max_ignore_factors(make_device):
    dev = make_device(8, 8)
    clear(dev, 0xFF40C040)
    dev.SetRenderState(D3DRS_ALPHABLENDENABLE, TRUE)
    dev.SetRenderState(D3DRS_SRCBLEND, D3DBLEND_ZERO)
    dev.SetRenderState(D3DRS_DESTBLEND, D3DBLEND_ZERO)
    dev.SetRenderState(D3DRS_BLENDOP, D3DBLENDOP_MAX)
    fullscreen(dev, 0xFF808080)
    assert pixel(dev)[:3] == (0x80, 0xC0, 0x80)
    dev.SetRenderState(D3DRS_BLENDOP, D3DBLENDOP_MIN)
    fullscreen(dev, 0xFF608060)
    assert pixel(dev)[:3] == (0x60, 0x80, 0x60)


def test_blend_factor_and_destcolor(make_device):
    dev = make_device(8, 8)
    clear(dev, 0xFF808080)
    dev.SetRenderState(D3DRS_ALPHABLENDENABLE, TRUE)
    dev.SetRenderState(D3DRS_SRCBLEND, D3DBLEND_BLENDFACTOR)
    dev.SetRenderState(D3DRS_DESTBLEND, D3DBLEND_DESTCOLOR)
    dev.SetRenderState(D3DRS_BLENDFACTOR, 0xFF400000)   # factor (0.25, 0, 0) on rgb
    fullscreen(dev, 0xFFFFFFFF)
    d = 0x80 / 255
    assert pixel(dev)[0] == blend_expect(1.0, d, 0x40 / 255, d)
    assert pixel(dev)[1] == blend_expect(1.0, d, 0.0, d)


def test_colorwriteenable_mask(make_device):
    dev = make_device(8, 8)
    clear(dev, 0xFF112233)
    dev.SetRenderState(D3DRS_COLORWRITEENABLE, D3DCOLORWRITEENABLE_RED | D3DCOLORWRITEENABLE_BLUE)
    fullscreen(dev, 0xFFFFFFFF)
    assert pixel(dev)[:3] == (0xFF, 0x22, 0xFF)


def test_scissor_rect(make_device):
    dev = make_device(16, 16)
    count_mode(dev)
    r = RECT()
    r.left, r.top, r.right, r.bottom = 2, 3, 7, 11
    dev.SetScissorRect(r)
    dev.SetRenderState(D3DRS_SCISSORTESTENABLE, TRUE)
    fullscreen(dev, 1)
    cov = coverage(dev)
    assert cov.sum() == 5 * 8 and (cov[3:11, 2:7] == 1).all()


def test_x8r8g8b8_writes_opaque_alpha(make_device):
    dev = make_device(8, 8, fmt=D3DFMT_X8R8G8B8)
    clear(dev, 0x00000000)
    fullscreen(dev, 0x00FF0000)
    raw = dev.GetBackBuffer(0, 0, D3DBACKBUFFER_TYPE_MONO).pixels()[4, 4]
    assert raw == 0xFFFF0000


def test_lines_follow_the_diamond_rule(make_device):
    dev = make_device(16, 16)
    count_mode(dev)
    draw_tl(dev, D3DPT_LINELIST, tl_vertices([(2, 5), (10, 5)], 1))
    cov = coverage(dev)
    # pixels 2..9 exit their diamonds; LASTPIXEL (default TRUE) adds the end pixel 10
    assert cov[5].tolist() == [0, 0] + [1] * 9 + [0] * 5 and cov.sum() == 9
    count_mode(dev)
    dev.SetRenderState(D3DRS_LASTPIXEL, FALSE)
    draw_tl(dev, D3DPT_LINELIST, tl_vertices([(2, 5), (10, 5)], 1))
    assert coverage(dev).sum() == 8


def test_line_strip_and_diagonal(make_device):
    dev = make_device(16, 16)
    count_mode(dev)
    dev.SetRenderState(D3DRS_LASTPIXEL, FALSE)
    draw_tl(dev, D3DPT_LINESTRIP, tl_vertices([(1, 1), (9, 9), (9, 1)], 1))
    cov = coverage(dev)
    assert all(cov[i, i] == 1 for i in range(1, 9))   # the diagonal: one pixel per column
    assert all(cov[y, 9] == 1 for y in range(2, 9))    # back up the column (9 is the start)
    assert cov.max() == 1


@pytest.mark.parametrize("x,y,expect", [(5.5, 5.5, (5, 5)), (5.4, 5.6, (5, 6)), (5.0, 5.0, (5, 5))])
def test_point_size_one_lights_one_pixel(x, y, expect, make_device):
    # pixel (ceil(x - 0.5), ceil(y - 0.5)) (docs/behaviour.md §1.6)
    dev = make_device(16, 16)
    count_mode(dev)
    draw_tl(dev, D3DPT_POINTLIST, tl_vertices([(x, y)], 1))
    cov = coverage(dev)
    assert cov.sum() == 1 and cov[expect[1], expect[0]] == 1


def test_point_size_three(make_device):
    dev = make_device(16, 16)
    count_mode(dev)
    dev.SetRenderState(D3DRS_POINTSIZE, 3.0)
    draw_tl(dev, D3DPT_POINTLIST, tl_vertices([(10, 10)], 1))
    cov = coverage(dev)
    # x - 1.5 <= i < x + 1.5: 9, 10, 11
    assert cov.sum() == 9 and (cov[9:12, 9:12] == 1).all()


def test_wireframe_and_point_fill_modes(make_device):
    dev = make_device(32, 32)
    count_mode(dev)
    dev.SetRenderState(D3DRS_FILLMODE, D3DFILL_WIREFRAME)
    tri = tl_vertices([(4, 4), (28, 4), (4, 28)], 1)
    draw_tl(dev, D3DPT_TRIANGLELIST, tri)
    cov = coverage(dev)
    assert cov[4, 10] >= 1 and cov[10, 4] >= 1 and cov[10, 10] == 0     # edges, hollow inside
    count_mode(dev)
    dev.SetRenderState(D3DRS_FILLMODE, D3DFILL_POINT)
    draw_tl(dev, D3DPT_TRIANGLELIST, tri)
    assert coverage(dev).sum() == 3


def test_gouraud_line_colours_interpolate(make_device):
    dev = make_device(16, 4)
    clear(dev)
    dev.SetRenderState(D3DRS_ZENABLE, FALSE)
    draw_tl(dev, D3DPT_LINELIST, tl_vertices([(0, 1), (16, 1)], [0xFF000000, 0xFFFF0000]))
    row = frame(dev)[1, :, 0].astype(int)
    assert abs(row[8] - 128) <= 2 and row[1] < row[8] < row[15]


def _factor(f, s, d, k):
    """One D3DBLEND factor (r, g, b, a) by the table of docs/behaviour.md §2.6, in float64."""
    one = (1.0,) * 4
    return {D3DBLEND_ZERO: (0.0,) * 4, D3DBLEND_ONE: one, D3DBLEND_SRCCOLOR: s,
            D3DBLEND_INVSRCCOLOR: tuple(1 - v for v in s), D3DBLEND_SRCALPHA: (s[3],) * 4,
            D3DBLEND_INVSRCALPHA: (1 - s[3],) * 4, D3DBLEND_DESTALPHA: (d[3],) * 4,
            D3DBLEND_INVDESTALPHA: (1 - d[3],) * 4, D3DBLEND_DESTCOLOR: d,
            D3DBLEND_INVDESTCOLOR: tuple(1 - v for v in d),
            D3DBLEND_SRCALPHASAT: (min(s[3], 1 - d[3]),) * 3 + (1.0,),
            D3DBLEND_BLENDFACTOR: k, D3DBLEND_INVBLENDFACTOR: tuple(1 - v for v in k)}[f]


FACTORS = [D3DBLEND_ZERO, D3DBLEND_ONE, D3DBLEND_SRCCOLOR, D3DBLEND_INVSRCCOLOR, D3DBLEND_SRCALPHA,
           D3DBLEND_INVSRCALPHA, D3DBLEND_DESTALPHA, D3DBLEND_INVDESTALPHA, D3DBLEND_DESTCOLOR,
           D3DBLEND_INVDESTCOLOR, D3DBLEND_SRCALPHASAT, D3DBLEND_BLENDFACTOR, D3DBLEND_INVBLENDFACTOR]


def _unit(c):
    return ((c >> 16 & 255) / 255, (c >> 8 & 255) / 255, (c & 255) / 255, (c >> 24) / 255)


@pytest.mark.parametrize("factor", FACTORS)
@pytest.mark.parametrize("side", ["src", "dest"])
def test_every_blend_factor(factor, side, make_device):
    """Each D3DBLEND as the source factor (destination ONE) and as the destination factor
    (source ONE), with separate alpha factors, against the table worked out in float64; the
    A8R8G8B8 target holds a destination alpha."""
    dst_c, src_c, k_c = 0x60306090, 0x90C04020, 0x40A0C060
    dev = make_device(8, 8, D3DFMT_A8R8G8B8)
    clear(dev, dst_c)
    dev.SetRenderState(D3DRS_ALPHABLENDENABLE, TRUE)
    dev.SetRenderState(D3DRS_SRCBLEND, factor if side == "src" else D3DBLEND_ONE)
    dev.SetRenderState(D3DRS_DESTBLEND, factor if side == "dest" else D3DBLEND_ONE)
    dev.SetRenderState(D3DRS_SEPARATEALPHABLENDENABLE, TRUE)
    dev.SetRenderState(D3DRS_SRCBLENDALPHA, D3DBLEND_SRCALPHA)
    dev.SetRenderState(D3DRS_DESTBLENDALPHA, D3DBLEND_ZERO)
    dev.SetRenderState(D3DRS_BLENDFACTOR, k_c)
    fullscreen(dev, src_c)
    s, d, k = _unit(src_c), _unit(dst_c), _unit(k_c)
    fs = _factor(factor if side == "src" else D3DBLEND_ONE, s, d, k)
    fd = _factor(factor if side == "dest" else D3DBLEND_ONE, s, d, k)
    want = [blend_expect(s[i], d[i], fs[i], fd[i]) for i in range(3)] + [blend_expect(s[3], d[3], s[3], 0.0)]
    got = pixel(dev)
    assert max(abs(g - w) for g, w in zip(got, want)) <= 1, (got, want)


@pytest.mark.parametrize("legacy,fs_fd", [(D3DBLEND_BOTHSRCALPHA, (D3DBLEND_SRCALPHA, D3DBLEND_INVSRCALPHA)),
                                          (D3DBLEND_BOTHINVSRCALPHA, (D3DBLEND_INVSRCALPHA, D3DBLEND_SRCALPHA))])
def test_legacy_both_factors_override_destblend(legacy, fs_fd, make_device):
    dst_c, src_c = 0xFF3060C0, 0x60C04020
    dev = make_device(8, 8)
    clear(dev, dst_c)
    dev.SetRenderState(D3DRS_ALPHABLENDENABLE, TRUE)
    dev.SetRenderState(D3DRS_SRCBLEND, legacy)
    dev.SetRenderState(D3DRS_DESTBLEND, D3DBLEND_ZERO)       # overridden
    fullscreen(dev, src_c)
    s, d = _unit(src_c), _unit(dst_c)
    fs, fd = (_factor(f, s, d, (1,) * 4) for f in fs_fd)
    want = [blend_expect(s[i], d[i], fs[i], fd[i]) for i in range(3)]
    assert max(abs(g - w) for g, w in zip(pixel(dev)[:3], want)) <= 1
