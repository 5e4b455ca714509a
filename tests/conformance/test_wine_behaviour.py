"""Device behaviours recorded on Windows by Wine's d3d9 tests (visual.c, device.c): each test
rebuilds the situation of one Wine test in its own scene and checks the values Windows gave.
The Wine test each follows is named in its docstring."""
import ctypes

import numpy as np
import pytest

from helpers import clear, draw_tl, frame, tl_vertices
from d3d9emu import *


class NVertex(Structure):
    _fields_ = [("x", FLOAT), ("y", FLOAT), ("z", FLOAT), ("nx", FLOAT), ("ny", FLOAT), ("nz", FLOAT),
                ("color", DWORD)]


NFVF = D3DFVF_XYZ | D3DFVF_NORMAL | D3DFVF_DIFFUSE
QUAD_INDICES = np.array([0, 1, 2, 2, 3, 0], np.uint16)


def matrix(*rows):
    m = D3DXMATRIX()
    for i, r in enumerate(rows):
        for j, v in enumerate(r):
            m.m[i][j] = v
    return m


def nquad(corners, z, normal, color=0xFF0000FF):
    """A quad of four NVertex corners (x, y) at depth z (or (x, y, z) corners)."""
    out = (NVertex * 4)()
    for k, c in enumerate(corners):
        x, y, zz = (c + (z,))[:3]
        out[k] = NVertex(x, y, zz, *normal, color)
    return out


IDENTITY = matrix((1, 0, 0, 0), (0, 1, 0, 0), (0, 0, 1, 0), (0, 0, 0, 1))
SQUARE = [(-1.0, -1.0), (-1.0, 1.0), (1.0, 1.0), (1.0, -1.0)]


@pytest.mark.parametrize("world,quad,expected", [
    # "Lit quad with light": the normal faces the light
    (IDENTITY, nquad(SQUARE, 0.0, (0, 0, -1)), (0, 0, 255)),
    # "... with singular world matrix": lit as with the identity (d3d9 on every Windows)
    (matrix((1, 0, 1, 0), (0, 1, 0, 0), (1, 0, 1, 0), (0, 0, 0.5, 1)), nquad(SQUARE, 0.0, (0, 0, -1)), (0, 0, 255)),
    # "... with transformation matrix": a rotation and a translation carry the normal along
    (matrix((0, 0, 1, 0), (0, 1, 0, 0), (-1, 0, 0, 0), (10, 10, 10, 1)),
     nquad([(-10, -11, 11), (-10, -9, 11), (-10, -9, 9), (-10, -11, 9)], None, (-1, 0, 0)), (0, 0, 255)),
    # "... with non-affine matrix": the full 4x4 inverse sends the normal to zero: black
    (matrix((1, 0, 0, 0), (0, 1, 0, 0), (0, 0, 1, -1), (10, 10, 10, 0)),
     nquad([(-11, -11), (-11, -9), (-9, -9), (-9, -11)], -10.0, (0, 0, -1)), (0, 0, 0)),
], ids=["identity", "singular", "transformed", "non_affine"])
def test_lit_quad_world_matrices(world, quad, expected, make_device):
    """Wine visual.c lighting_test: light 0 enabled with its default values (white, along +z),
    the default (black) material, diffuse from the vertex colour, view and projection identity,
    CLIPPING and ZENABLE off; the centre pixel after each world matrix."""
    dev = make_device(64, 48)
    dev.Clear(0, None, D3DCLEAR_TARGET, 0xFFFFFFFF, 0.0, 0)
    dev.SetTransform(D3DTS_VIEW, IDENTITY)
    dev.SetTransform(D3DTS_PROJECTION, IDENTITY)
    dev.SetTransform(D3DTS_WORLD, world)
    dev.SetRenderState(D3DRS_CLIPPING, FALSE)
    dev.SetRenderState(D3DRS_ZENABLE, FALSE)
    dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
    dev.SetRenderState(D3DRS_LIGHTING, TRUE)
    dev.LightEnable(0, TRUE)
    dev.SetFVF(NFVF)
    dev.DrawIndexedPrimitiveUP(D3DPT_TRIANGLELIST, 0, 4, 2, QUAD_INDICES, D3DFMT_INDEX16, quad, ctypes.sizeof(NVertex))
    assert tuple(int(c) for c in frame(dev)[24, 32, :3]) == expected


class Vec3(Structure):
    _fields_ = [("x", FLOAT), ("y", FLOAT), ("z", FLOAT)]


VIEWPORT_QUAD = (Vec3 * 4)(Vec3(-1.5, -0.5, 0.1), Vec3(-1.5, 0.5, 0.1), Vec3(0.5, -0.5, 0.1), Vec3(0.5, 0.5, 0.1))


def viewport(x, y, w, h, minz=0.0, maxz=0.0):
    vp = D3DVIEWPORT9()
    vp.X, vp.Y, vp.Width, vp.Height, vp.MinZ, vp.MaxZ = x, y, w, h, minz, maxz
    return vp


@pytest.mark.parametrize("vp,rect", [
    ((0, 0, 640, 480), (0, 120, 480, 360)),
    ((0, 0, 320, 240), (0, 60, 240, 180)),
    ((0, 0, 1280, 960), (0, 240, 960, 720)),
    ((0, 0, 2000, 1600), (0, 400, 1600, 1200)),
    ((100, 100, 640, 480), (100, 220, 580, 460)),
    ((0, 0, 8192, 8192), None),
])
def test_viewports_larger_than_the_target(vp, rect, make_device):
    """Wine visual.c test_viewport: on a 640x480 target SetViewport succeeds for viewports up to
    8192x8192 (MinZ = MaxZ = 0, as its initialisers leave them) and the quad x in [-1.5, 0.5],
    y in [-0.5, 0.5] covers the rectangle [x0, x1) x [y0, y1) of the viewport, clipped to the
    target; the 8192 viewport puts it below the target entirely."""
    dev = make_device(640, 480, depth=None)
    dev.SetFVF(D3DFVF_XYZ)
    dev.SetRenderState(D3DRS_LIGHTING, FALSE)
    dev.Clear(0, None, D3DCLEAR_TARGET, 0xFF000000, 1.0, 0)
    dev.SetViewport(viewport(*vp))
    assert (dev.GetViewport().Width, dev.GetViewport().Height) == vp[2:]
    dev.DrawPrimitiveUP(D3DPT_TRIANGLESTRIP, 2, VIEWPORT_QUAD, ctypes.sizeof(Vec3))
    drawn = frame(dev)[:, :, 0] == 255        # no diffuse: white
    want = np.zeros_like(drawn)
    if rect is not None:
        x0, y0, x1, y1 = rect
        want[y0:min(y1, 480), x0:min(x1, 640)] = True
    assert (drawn == want).all(), np.argwhere(drawn != want)[:4]


def test_clear_with_a_larger_viewport(make_device):
    """Clear is limited to the viewport, and a viewport larger than the target clears all of
    the target and nothing past it."""
    dev = make_device(32, 16)
    dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0xFF000000, 1.0, 0)
    dev.SetViewport(viewport(8, 4, 100, 100, 0.0, 1.0))
    dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0xFFFF0000, 0.25, 0)
    red = frame(dev)[:, :, 0] == 255
    assert red[4:, 8:].all() and not red[:4].any() and not red[:, :8].any()
    z = dev.GetDepthStencilSurface().to_depth()
    assert np.allclose(z[4:, 8:], 0.25) and np.allclose(z[:4], 1.0)


@pytest.mark.parametrize("minz,maxz", [(0.5, 0.5), (0.5, 0.25), (0.0, 0.0)])
def test_empty_depth_range_is_minz_plus_0_001(minz, maxz, make_device):
    """MaxZ <= MinZ: SetViewport accepts it, GetViewport returns it as set, and depth is
    written as if MaxZ were MinZ + 0.001 (DXVK's rule; Wine test_viewport sets MinZ = MaxZ
    = 0 and draws): a z = 1 vertex writes MinZ + 0.001, a z = 0 vertex MinZ."""
    dev = make_device(16, 8, depth=D3DFMT_D32F_LOCKABLE)
    dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0xFF000000, 1.0, 0)
    dev.SetViewport(viewport(0, 0, 16, 8, minz, maxz))
    got = dev.GetViewport()
    assert (got.MinZ, got.MaxZ) == (minz, maxz)
    dev.SetRenderState(D3DRS_ZFUNC, D3DCMP_ALWAYS)
    draw_tl(dev, D3DPT_TRIANGLESTRIP, tl_vertices([(0, 0, 1.0), (8, 0, 1.0), (0, 8, 1.0), (8, 8, 1.0)]))
    draw_tl(dev, D3DPT_TRIANGLESTRIP, tl_vertices([(8, 0, 0.0), (16, 0, 0.0), (8, 8, 0.0), (16, 8, 0.0)]))
    z = dev.GetDepthStencilSurface().to_depth()
    assert z[4, 4] == np.float32(np.float32(minz) + np.float32(0.001))
    assert z[4, 12] == np.float32(minz)


ZQUAD = [(0, 48, -0.5), (0, 0, -0.5), (64, 48, 1.5), (64, 0, 1.5)]


@pytest.mark.parametrize("zenable,depth", [(D3DZB_FALSE, D3DFMT_D24S8), (D3DZB_TRUE, None)])
def test_pretransformed_z_unclipped_without_depth_test(zenable, depth, make_device):
    """Wine visual.c zenable_test: with ZENABLE FALSE, a pre-transformed quad whose z runs
    from -0.5 to 1.5 covers the whole target (no near or far clipping); likewise with no depth
    surface bound."""
    dev = make_device(64, 48, depth=depth)
    dev.Clear(0, None, D3DCLEAR_TARGET, 0xFF0000FF, 0.0, 0)
    dev.SetRenderState(D3DRS_ZENABLE, zenable)
    draw_tl(dev, D3DPT_TRIANGLESTRIP, tl_vertices(ZQUAD, 0xFF00FF00))
    f = frame(dev)
    assert (f[:, :, 1] == 255).all() and (f[:, :, 2] == 0).all()


def test_pretransformed_z_clipped_with_depth_test(make_device):
    """With a depth test, z outside [0, 1] is clipped: the strip keeps its middle band only."""
    dev = make_device(64, 48)
    dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0xFF0000FF, 1.0, 0)
    dev.SetRenderState(D3DRS_ZFUNC, D3DCMP_ALWAYS)
    draw_tl(dev, D3DPT_TRIANGLESTRIP, tl_vertices(ZQUAD, 0xFF00FF00))
    green = frame(dev)[:, :, 1] == 255
    # z = -0.5 + 2 x / 64: inside [0, 1] for x in [16, 48]
    assert green[:, 20:44].all() and not green[:, :12].any() and not green[:, 52:].any()
