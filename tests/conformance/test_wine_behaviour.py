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


# ------------------------------------------------------------------ streams, declarations, FVF
class PosColor(Structure):
    _fields_ = [("x", FLOAT), ("y", FLOAT), ("z", FLOAT), ("color", DWORD)]


# Wine's test draws two triangles (6 vertices) from its 4-vertex quad, which Windows does not
# check; d3d9emu checks every vertex a draw reads, so here the list has its 6 vertices.
RED_QUAD = (PosColor * 6)(PosColor(-1, -1, 0, 0xFFFF0000), PosColor(-1, 1, 0, 0xFFFF0000),
                          PosColor(1, 1, 0, 0xFFFF0000), PosColor(1, -1, 0, 0xFFFF0000),
                          PosColor(-1, -1, 0, 0xFFFF0000), PosColor(1, 1, 0, 0xFFFF0000))
QUAD6 = np.array([0, 1, 2, 3, 0, 2], np.uint16)
POS_COLOR = [D3DVERTEXELEMENT9(0, 0, D3DDECLTYPE_FLOAT3, D3DDECLMETHOD_DEFAULT, D3DDECLUSAGE_POSITION, 0),
             D3DVERTEXELEMENT9(0, 12, D3DDECLTYPE_D3DCOLOR, D3DDECLMETHOD_DEFAULT, D3DDECLUSAGE_COLOR, 0),
             D3DDECL_END()]


def stream0(dev):
    vb, offset, stride = dev.GetStreamSource(0)
    if vb is not None:
        vb.Release()
    return vb, offset, stride


def test_draw_primitive_stream_rules(make_device):
    """Wine device.c test_draw_primitive, step by step with the values Windows returns."""
    dev = make_device(32, 32)
    dev.SetRenderState(D3DRS_LIGHTING, FALSE)
    decl = dev.CreateVertexDeclaration(POS_COLOR)
    vb = dev.CreateVertexBuffer(ctypes.sizeof(RED_QUAD), 0, 0, D3DPOOL_DEFAULT)
    vb.Lock(0, 0, 0)[:] = np.frombuffer(bytes(RED_QUAD), np.uint8)
    vb.Unlock()
    ib = dev.CreateIndexBuffer(QUAD6.nbytes, 0, D3DFMT_INDEX16, D3DPOOL_DEFAULT)
    ib.Lock(0, 0, 0)[:] = QUAD6
    ib.Unlock()
    stride = ctypes.sizeof(PosColor)
    dev.SetStreamSource(0, vb, 0, stride)
    dev.BeginScene()
    dev.SetVertexDeclaration(None)
    with pytest.raises(D3DError) as e:                       # no declaration: INVALIDCALL
        dev.DrawPrimitive(D3DPT_TRIANGLELIST, 0, 2)
    assert e.value.hr == D3DERR_INVALIDCALL
    assert stream0(dev) == (vb, 0, stride)
    with pytest.raises(D3DError):
        dev.DrawPrimitiveUP(D3DPT_TRIANGLELIST, 2, RED_QUAD, stride)
    assert stream0(dev) == (None, 0, stride)                 # a failed UP draw keeps the stride
    dev.SetIndices(ib)
    with pytest.raises(D3DError):
        dev.DrawIndexedPrimitiveUP(D3DPT_TRIANGLELIST, 0, 4, 2, QUAD6, D3DFMT_INDEX16, RED_QUAD, stride)
    assert dev.GetIndices() is None                          # and unsets the indices
    dev.SetVertexDeclaration(decl)
    with pytest.warns(D3D9EmuWarning):                       # stream 0 has no buffer: D3D_OK
        assert dev.DrawPrimitive(D3DPT_TRIANGLELIST, 0, 2) == D3D_OK
    assert dev.DrawPrimitiveUP(D3DPT_TRIANGLELIST, 2, RED_QUAD, stride) == D3D_OK
    assert stream0(dev) == (None, 0, 0)                      # a successful one clears it
    dev.SetIndices(None)
    # no indices, no stream: D3D_OK (the warning about stream 0 came once, above)
    assert dev.DrawIndexedPrimitive(D3DPT_TRIANGLELIST, 0, 0, 4, 0, 2) == D3D_OK
    dev.SetIndices(ib)
    assert dev.DrawIndexedPrimitive(D3DPT_TRIANGLELIST, 0, 0, 4, 0, 2) == D3D_OK
    assert dev.DrawIndexedPrimitiveUP(D3DPT_TRIANGLELIST, 0, 4, 2, QUAD6, D3DFMT_INDEX16, RED_QUAD, stride) == D3D_OK
    dev.EndScene()
    assert tuple(frame(dev)[16, 16, :3]) == (255, 0, 0)     # the UP draws drew


def test_null_stream_source_keeps_offset_and_stride(device):
    """SetStreamSource with a NULL buffer stores its offset and stride (DXVK; Wine
    test_set_stream_source sets NULL with offsets 0..4, which must succeed for 0 and 4)."""
    vb = device.CreateVertexBuffer(512, 0, 0, D3DPOOL_DEFAULT)
    device.SetStreamSource(0, vb, 4, 32)
    for offset in (0, 4):
        device.SetStreamSource(0, None, offset, 0)
        assert device.GetStreamSource(0) == (None, offset, 0)
    device.SetStreamSource(0, None, 8, 32)
    assert device.GetStreamSource(0) == (None, 8, 32)


@pytest.mark.parametrize("usage,dtype,index,fvf", [
    (D3DDECLUSAGE_POSITION, D3DDECLTYPE_FLOAT3, 0, D3DFVF_XYZ),
    (D3DDECLUSAGE_POSITIONT, D3DDECLTYPE_FLOAT4, 0, D3DFVF_XYZRHW),
    (D3DDECLUSAGE_NORMAL, D3DDECLTYPE_FLOAT3, 0, 0),
    (D3DDECLUSAGE_PSIZE, D3DDECLTYPE_FLOAT1, 0, 0),
    (D3DDECLUSAGE_COLOR, D3DDECLTYPE_D3DCOLOR, 0, 0),
    (D3DDECLUSAGE_COLOR, D3DDECLTYPE_D3DCOLOR, 1, 0),
])
def test_declaration_to_fvf(usage, dtype, index, fvf, device):
    """Wine device.c's declaration-to-FVF table: a declaration of one element gives GetFVF its
    FVF, and a normal, point size, diffuse or specular alone gives 0 (values from Windows)."""
    decl = device.CreateVertexDeclaration([D3DVERTEXELEMENT9(0, 0, dtype, D3DDECLMETHOD_DEFAULT, usage, index),
                                           D3DDECL_END()])
    device.SetVertexDeclaration(decl)
    assert device.GetFVF() == fvf


def test_setfvf_0_leaves_the_declaration(device):
    """SetFVF(0) succeeds and changes nothing (Wine d3d9 SetFVF)."""
    decl = device.CreateVertexDeclaration(POS_COLOR)
    device.SetVertexDeclaration(decl)
    device.SetFVF(0)
    got = device.GetVertexDeclaration()
    assert got is decl
    got.Release()
    device.SetFVF(D3DFVF_XYZ | D3DFVF_DIFFUSE)
    device.SetFVF(0)
    assert device.GetFVF() == D3DFVF_XYZ | D3DFVF_DIFFUSE


def test_fvf_decl_management_refcounts(device):
    """Wine device.c test_fvf_decl_management, with its Windows counts: the declaration an FVF
    converts to is shared by every SetFVF of that code, and the device's own reference to it
    does not show in the count."""
    device.SetVertexDeclaration(None)
    device.SetFVF(D3DFVF_XYZRHW)
    d1 = device.GetVertexDeclaration()
    d2 = device.GetVertexDeclaration()
    assert d2 is d1
    assert [(e.Usage, e.Type) for e in d1.GetDeclaration()[:-1]] == [(D3DDECLUSAGE_POSITIONT, D3DDECLTYPE_FLOAT4)]
    device.SetFVF(D3DFVF_NORMAL)
    d3 = device.GetVertexDeclaration()
    assert d3 is not d1
    assert [(e.Usage, e.Type) for e in d3.GetDeclaration()[:-1]] == [(D3DDECLUSAGE_NORMAL, D3DDECLTYPE_FLOAT3)]
    device.SetFVF(D3DFVF_XYZRHW)
    d4 = device.GetVertexDeclaration()
    assert d4 is d1

    def count(obj):
        obj.AddRef()
        return obj.Release()
    assert (count(d1), count(d3)) == (3, 1)
    assert [d.Release() for d in (d4, d3, d2, d1)] == [2, 0, 1, 0]
    # the device still draws with it after its callers let go
    device.SetFVF(D3DFVF_XYZRHW | D3DFVF_DIFFUSE)
    assert draw_tl(device, D3DPT_TRIANGLELIST, tl_vertices([(0, 0), (8, 0), (0, 8)])) == D3D_OK
    device.SetFVF(D3DFVF_XYZRHW)
    assert device.GetVertexDeclaration() is d1 and count(d1) == 1
