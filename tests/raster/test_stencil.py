"""The stencil test and operations (docs/behaviour.md §2.10), on both devices: every
D3DSTENCILOP on each of the three paths (stencil fail, depth fail, pass), the compare functions
with reference and mask, the write mask, two-sided stencil, stencil clears, the alpha test's
place before the stencil, formats without a stencil, and lines."""
import numpy as np
import pytest

from helpers import draw_tl, frame, tl_vertices
from d3d9emu import *

W, H = 16, 8


def stencil(dev):
    return (dev.GetDepthStencilSurface().pixels() & 0xFF).astype(np.int64)


def depth24(dev):
    return dev.GetDepthStencilSurface().pixels() >> 8


def quad(dev, z=0.5, color=0xFFFFFFFF, x0=0, x1=W, ccw=False):
    pts = [(x0, 0, z), (x1, 0, z), (x0, H, z), (x1, H, z)]
    if ccw:
        pts = [pts[1], pts[0], pts[3], pts[2]]
    draw_tl(dev, D3DPT_TRIANGLESTRIP, tl_vertices(pts, color))


def setup(make_device, s0, fmt=D3DFMT_D24S8):
    dev = make_device(W, H, depth=fmt)
    dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER | (D3DCLEAR_STENCIL if fmt == D3DFMT_D24S8 else 0),
              0xFF000000, 0.5, s0)
    dev.SetRenderState(D3DRS_STENCILENABLE, TRUE)
    dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
    return dev


def op_result(op, s, ref):
    """D3DSTENCILOP by the documentation's words, on 8 bits."""
    return {D3DSTENCILOP_KEEP: s, D3DSTENCILOP_ZERO: 0, D3DSTENCILOP_REPLACE: ref,
            D3DSTENCILOP_INCRSAT: min(s + 1, 255), D3DSTENCILOP_DECRSAT: max(s - 1, 0),
            D3DSTENCILOP_INVERT: 255 - s, D3DSTENCILOP_INCR: (s + 1) % 256, D3DSTENCILOP_DECR: (s - 1) % 256}[op]


OPS = [D3DSTENCILOP_KEEP, D3DSTENCILOP_ZERO, D3DSTENCILOP_REPLACE, D3DSTENCILOP_INCRSAT, D3DSTENCILOP_DECRSAT,
       D3DSTENCILOP_INVERT, D3DSTENCILOP_INCR, D3DSTENCILOP_DECR]


@pytest.mark.parametrize("path", ["fail", "zfail", "pass"])
@pytest.mark.parametrize("op", OPS)
@pytest.mark.parametrize("s0", [0x00, 0x80, 0xFF])
def test_stencil_op_on_each_path(path, op, s0, make_device):
    dev = setup(make_device, s0)
    ref = 0x42
    dev.SetRenderState(D3DRS_STENCILREF, ref)
    dev.SetRenderState(D3DRS_STENCILFUNC, D3DCMP_NEVER if path == "fail" else D3DCMP_ALWAYS)
    dev.SetRenderState(D3DRS_ZFUNC, D3DCMP_NEVER if path == "zfail" else D3DCMP_ALWAYS)
    other = D3DSTENCILOP_INVERT if op != D3DSTENCILOP_INVERT else D3DSTENCILOP_ZERO
    for state, p in ((D3DRS_STENCILFAIL, "fail"), (D3DRS_STENCILZFAIL, "zfail"), (D3DRS_STENCILPASS, "pass")):
        dev.SetRenderState(state, op if p == path else other)
    quad(dev, z=0.25, color=0xFF00FF00)
    assert (stencil(dev) == op_result(op, s0, ref)).all()
    drawn = (frame(dev)[:, :, 1] == 255)
    assert drawn.all() == (path == "pass") and drawn.any() == (path == "pass")
    # the depth written only by passing fragments, and the stencil write kept the depth
    z = depth24(dev)
    expect = round(0.25 * 0xFFFFFF) if path == "pass" else round(0.5 * 0xFFFFFF)
    assert (z == expect).all()


@pytest.mark.parametrize("func", [D3DCMP_NEVER, D3DCMP_LESS, D3DCMP_EQUAL, D3DCMP_LESSEQUAL, D3DCMP_GREATER,
                                  D3DCMP_NOTEQUAL, D3DCMP_GREATEREQUAL, D3DCMP_ALWAYS])
def test_stencil_func_ref_and_mask(func, make_device):
    """(ref & mask) FUNC (stencil & mask), per pixel: the stencil holds 0..15 across the
    columns (drawn with REPLACE), then a quad is tested against ref 0x37 under mask 0x0F."""
    dev = setup(make_device, 0)
    dev.SetRenderState(D3DRS_ZFUNC, D3DCMP_ALWAYS)
    dev.SetRenderState(D3DRS_ZWRITEENABLE, FALSE)
    dev.SetRenderState(D3DRS_STENCILPASS, D3DSTENCILOP_REPLACE)
    for x in range(W):
        dev.SetRenderState(D3DRS_STENCILREF, 0x30 | x)
        quad(dev, x0=x, x1=x + 1)
    dev.Clear(0, None, D3DCLEAR_TARGET, 0xFF000000, 0, 0)
    dev.SetRenderState(D3DRS_STENCILPASS, D3DSTENCILOP_KEEP)
    dev.SetRenderState(D3DRS_STENCILFUNC, func)
    dev.SetRenderState(D3DRS_STENCILREF, 0x37)
    dev.SetRenderState(D3DRS_STENCILMASK, 0x0F)
    quad(dev, color=0xFFFF0000)
    a = 0x37 & 0x0F
    ops = {D3DCMP_NEVER: lambda b: False, D3DCMP_LESS: lambda b: a < b, D3DCMP_EQUAL: lambda b: a == b,
           D3DCMP_LESSEQUAL: lambda b: a <= b, D3DCMP_GREATER: lambda b: a > b, D3DCMP_NOTEQUAL: lambda b: a != b,
           D3DCMP_GREATEREQUAL: lambda b: a >= b, D3DCMP_ALWAYS: lambda b: True}
    red = frame(dev)[0, :, 0] == 255
    assert list(red) == [ops[func](x) for x in range(W)]
    assert list(stencil(dev)[0]) == [0x30 | x for x in range(W)]


def test_stencil_write_mask(make_device):
    dev = setup(make_device, 0xA5)
    dev.SetRenderState(D3DRS_ZFUNC, D3DCMP_ALWAYS)
    dev.SetRenderState(D3DRS_STENCILPASS, D3DSTENCILOP_REPLACE)
    dev.SetRenderState(D3DRS_STENCILREF, 0x3C)
    dev.SetRenderState(D3DRS_STENCILWRITEMASK, 0x0F)
    quad(dev)
    assert (stencil(dev) == (0xA5 & 0xF0) | (0x3C & 0x0F)).all()


def test_two_sided_stencil(make_device):
    """TWOSIDEDSTENCILMODE: counter-clockwise triangles (on screen) take the CCW_* states;
    without it, both faces take the STENCIL* ones (in the spirit of Wine stencil_cull_test)."""
    dev = setup(make_device, 0x10)
    dev.SetRenderState(D3DRS_ZFUNC, D3DCMP_ALWAYS)
    dev.SetRenderState(D3DRS_STENCILPASS, D3DSTENCILOP_INCR)
    dev.SetRenderState(D3DRS_CCW_STENCILPASS, D3DSTENCILOP_DECR)
    dev.SetRenderState(D3DRS_CCW_STENCILFUNC, D3DCMP_ALWAYS)
    quad(dev, x0=0, x1=8)                   # clockwise
    quad(dev, x0=8, x1=16, ccw=True)        # counter-clockwise, one-sided: INCR as well
    assert (stencil(dev) == 0x11).all()
    dev.SetRenderState(D3DRS_TWOSIDEDSTENCILMODE, TRUE)
    quad(dev, x0=0, x1=8)
    quad(dev, x0=8, x1=16, ccw=True)
    s = stencil(dev)
    assert (s[:, :8] == 0x12).all() and (s[:, 8:] == 0x10).all()
    dev.SetRenderState(D3DRS_CCW_STENCILFUNC, D3DCMP_NEVER)       # CCW fails: its FAIL op
    dev.SetRenderState(D3DRS_CCW_STENCILFAIL, D3DSTENCILOP_ZERO)
    quad(dev, x0=8, x1=16, ccw=True)
    assert (stencil(dev)[:, 8:] == 0).all()


def test_stencil_clear_leaves_depth(make_device):
    dev = make_device(W, H)
    dev.Clear(0, None, D3DCLEAR_ZBUFFER | D3DCLEAR_STENCIL, 0, 0.75, 0x5A)
    dev.Clear(0, None, D3DCLEAR_STENCIL, 0, 0.0, 0x1C3)            # 8 bits kept
    assert (stencil(dev) == 0xC3).all()
    assert (depth24(dev) == round(0.75 * 0xFFFFFF)).all()
    dev.Clear(0, None, D3DCLEAR_ZBUFFER, 0, 0.25, 0)
    assert (stencil(dev) == 0xC3).all()


def test_alpha_test_comes_before_the_stencil(make_device):
    """A fragment the alpha test rejects changes no stencil value."""
    dev = setup(make_device, 7)
    dev.SetRenderState(D3DRS_ZFUNC, D3DCMP_ALWAYS)
    dev.SetRenderState(D3DRS_STENCILPASS, D3DSTENCILOP_ZERO)
    dev.SetRenderState(D3DRS_STENCILZFAIL, D3DSTENCILOP_ZERO)
    dev.SetRenderState(D3DRS_ALPHATESTENABLE, TRUE)
    dev.SetRenderState(D3DRS_ALPHAFUNC, D3DCMP_GREATER)
    dev.SetRenderState(D3DRS_ALPHAREF, 0x80)
    quad(dev, color=0x40FFFFFF, x0=0, x1=8)                  # rejected
    quad(dev, color=0xC0FFFFFF, x0=8, x1=16)                 # kept
    s = stencil(dev)
    assert (s[:, :8] == 7).all() and (s[:, 8:] == 0).all()


def test_stencil_without_a_stencil_format(make_device):
    """D24X8 has no stencil: STENCILENABLE changes nothing, the draw is as without it."""
    dev = setup(make_device, 0, fmt=D3DFMT_D24X8)
    dev.SetRenderState(D3DRS_STENCILFUNC, D3DCMP_NEVER)
    dev.SetRenderState(D3DRS_ZFUNC, D3DCMP_ALWAYS)
    quad(dev, color=0xFF00FF00)
    assert (frame(dev)[:, :, 1] == 255).all()


def test_stencil_with_z_disabled(make_device):
    """ZENABLE FALSE: the depth test counts as passed, the stencil still works."""
    dev = setup(make_device, 3)
    dev.SetRenderState(D3DRS_ZENABLE, D3DZB_FALSE)
    dev.SetRenderState(D3DRS_STENCILPASS, D3DSTENCILOP_INCR)
    dev.SetRenderState(D3DRS_STENCILZFAIL, D3DSTENCILOP_ZERO)
    quad(dev, z=0.9)
    assert (stencil(dev) == 4).all()


def test_stencil_on_lines(make_device):
    dev = setup(make_device, 0)
    dev.SetRenderState(D3DRS_ZFUNC, D3DCMP_ALWAYS)
    dev.SetRenderState(D3DRS_TWOSIDEDSTENCILMODE, TRUE)
    dev.SetRenderState(D3DRS_STENCILPASS, D3DSTENCILOP_INCR)
    dev.SetRenderState(D3DRS_CCW_STENCILPASS, D3DSTENCILOP_DECR)
    draw_tl(dev, D3DPT_LINELIST, tl_vertices([(0, 2), (W, 2)]))
    s = stencil(dev)
    assert (s[2] == 1).all() and s.sum() == W                # lines take the clockwise states


def _ps(dev, text):
    buf, _ = D3DXAssembleShader(text, len(text), None, None, 0)
    return dev.CreatePixelShader(buf)


@pytest.mark.parametrize("odepth", [False, True])
def test_stencil_with_a_pixel_shader(odepth, make_device):
    """A pixel-shader draw takes the same stencil test and operations (after the alpha test,
    with the depth test's result), two-sided, with and without oDepth."""
    dev = setup(make_device, 0x10)
    src = "ps_2_0\ndef c0, 1, 0, 0, 0.75\ndef c1, 0.25, 0, 0, 0\nmov oC0, c0\n" + ("mov oDepth, c1.x\n" if odepth else "")
    dev.SetPixelShader(_ps(dev, src))
    dev.SetRenderState(D3DRS_TWOSIDEDSTENCILMODE, TRUE)
    dev.SetRenderState(D3DRS_STENCILPASS, D3DSTENCILOP_INCR)
    dev.SetRenderState(D3DRS_STENCILZFAIL, D3DSTENCILOP_ZERO)
    dev.SetRenderState(D3DRS_CCW_STENCILFUNC, D3DCMP_ALWAYS)
    dev.SetRenderState(D3DRS_CCW_STENCILPASS, D3DSTENCILOP_DECR)
    quad(dev, z=0.75, x0=0, x1=8)                 # depth 0.75 (or oDepth 0.25) against 0.5
    quad(dev, z=0.75, x0=8, x1=16, ccw=True)
    s = stencil(dev)
    if odepth:                                    # passes: INCR clockwise, DECR counter-clockwise
        assert (s[:, :8] == 0x11).all() and (s[:, 8:] == 0x0F).all()
        assert (frame(dev)[:, :, 0] == 255).all()
    else:                                         # the depth test fails: clockwise ZFAIL ZERO,
        assert (s[:, :8] == 0).all() and (s[:, 8:] == 0x10).all()   # CCW_STENCILZFAIL is KEEP
        assert not (frame(dev)[:, :, 0] == 255).any()
    dev.SetRenderState(D3DRS_ALPHATESTENABLE, TRUE)   # alpha 0.75 fails GREATER 0xF0: no change
    dev.SetRenderState(D3DRS_ALPHAFUNC, D3DCMP_GREATER)
    dev.SetRenderState(D3DRS_ALPHAREF, 0xF0)
    before = stencil(dev)
    quad(dev, z=0.25)
    assert (stencil(dev) == before).all()
