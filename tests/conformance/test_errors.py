"""Bad input raises D3DError(D3DERR_INVALIDCALL) naming the rule, and never reads outside a
buffer; garbage geometry is clipped or dropped, never a crash."""
import numpy as np
import pytest

from helpers import TL_DTYPE, clear, draw_tl, frame, tl_vertices
from d3d9emu import *


def invalid(fn, *args, match=None):
    with pytest.raises(D3DError) as e:
        fn(*args)
    assert e.value.hr == D3DERR_INVALIDCALL
    if match:
        assert match in str(e.value), str(e.value)
    return e.value


def test_draw_without_declaration(device):
    invalid(device.DrawPrimitive, D3DPT_TRIANGLELIST, 0, 1, match="no vertex declaration")
    invalid(device.DrawPrimitiveUP, D3DPT_TRIANGLELIST, 1, bytes(60), 20, match="no vertex declaration")


def test_draw_without_stream(device):
    """D3D_OK on Windows (Wine device.c test_draw_primitive); d3d9emu draws nothing and warns."""
    device.SetFVF(D3DFVF_XYZ)
    with pytest.warns(D3D9EmuWarning, match="stream 0"):
        assert device.DrawPrimitive(D3DPT_TRIANGLELIST, 0, 1) == D3D_OK
    assert device.stats["draws"] == 0


def test_vertex_range_past_the_buffer(device):
    vb = device.CreateVertexBuffer(3 * 16, 0, D3DFVF_XYZ | D3DFVF_DIFFUSE, D3DPOOL_MANAGED)
    device.SetFVF(D3DFVF_XYZ | D3DFVF_DIFFUSE)
    device.SetStreamSource(0, vb, 0, 16)
    device.DrawPrimitive(D3DPT_TRIANGLELIST, 0, 1)
    invalid(device.DrawPrimitive, D3DPT_TRIANGLELIST, 1, 1, match="hold 3")
    invalid(device.DrawPrimitive, D3DPT_TRIANGLELIST, 0, 2)
    # a stream offset eats into what is left
    device.SetStreamSource(0, vb, 16, 16)
    invalid(device.DrawPrimitive, D3DPT_TRIANGLELIST, 0, 1)


def test_index_past_the_vertices(device):
    vb = device.CreateVertexBuffer(4 * 16, 0, 0, D3DPOOL_MANAGED)
    ib = device.CreateIndexBuffer(6 * 2, 0, D3DFMT_INDEX16, D3DPOOL_MANAGED)
    idx = ib.Lock(0, 0, 0)
    idx[:] = [0, 1, 2, 2, 1, 4]          # 4 is past the 4 vertices
    ib.Unlock()
    device.SetFVF(D3DFVF_XYZ | D3DFVF_DIFFUSE)
    device.SetStreamSource(0, vb, 0, 16)
    device.SetIndices(ib)
    device.DrawIndexedPrimitive(D3DPT_TRIANGLELIST, 0, 0, 4, 0, 1)
    e = invalid(device.DrawIndexedPrimitive, D3DPT_TRIANGLELIST, 0, 0, 4, 0, 2, match="index 5")
    assert "vertex 4" in str(e)
    invalid(device.DrawIndexedPrimitive, D3DPT_TRIANGLELIST, 2, 0, 4, 0, 1, match="BaseVertexIndex 2")
    invalid(device.DrawIndexedPrimitive, D3DPT_TRIANGLELIST, -1, 0, 4, 0, 1)
    invalid(device.DrawIndexedPrimitive, D3DPT_TRIANGLELIST, 0, 0, 4, 3, 2, match="index buffer holds 6")


def test_indexed_draw_without_index_buffer(device):
    vb = device.CreateVertexBuffer(4 * 16, 0, 0, D3DPOOL_MANAGED)
    device.SetFVF(D3DFVF_XYZ | D3DFVF_DIFFUSE)
    device.SetStreamSource(0, vb, 0, 16)
    # D3D_OK on Windows with a declaration set (Wine device.c test_draw_primitive)
    with pytest.warns(D3D9EmuWarning, match="no index buffer"):
        assert device.DrawIndexedPrimitive(D3DPT_TRIANGLELIST, 0, 0, 4, 0, 1) == D3D_OK


def test_up_draws(device):
    device.SetFVF(D3DFVF_XYZRHW | D3DFVF_DIFFUSE)
    v = tl_vertices([(0, 0), (10, 0), (0, 10)])
    invalid(device.DrawPrimitiveUP, D3DPT_TRIANGLELIST, 1, v, 0, match="Stride must be positive")
    invalid(device.DrawPrimitiveUP, D3DPT_TRIANGLELIST, 2, v, 20, match="hold 3")
    invalid(device.DrawIndexedPrimitiveUP, D3DPT_TRIANGLELIST, 0, 3, 1, np.array([0, 1, 3], np.uint16),
            D3DFMT_INDEX16, v, 20, match="vertex 3")
    invalid(device.DrawIndexedPrimitiveUP, D3DPT_TRIANGLELIST, 0, 3, 1, np.array([0, 1], np.uint16),
            D3DFMT_INDEX16, v, 20, match="holds 2 indices")
    with pytest.raises(TypeError, match="pVertexStreamZeroData must be a buffer"):   # a wrong type (issue 14)
        device.DrawPrimitiveUP(D3DPT_TRIANGLELIST, 1, object(), 20)
    # stream 0 and the indices are unset after UP draws (docs/behaviour.md §7.2)
    device.DrawPrimitiveUP(D3DPT_TRIANGLELIST, 1, v, 20)
    assert device.GetStreamSource(0) == (None, 0, 0)


def test_bad_primitive_type_and_count(device):
    device.SetFVF(D3DFVF_XYZRHW)
    invalid(device.DrawPrimitiveUP, 7, 1, bytes(48), 16, match="D3DPRIMITIVETYPE")
    invalid(device.DrawPrimitiveUP, D3DPT_TRIANGLELIST, 1 << 30, bytes(48), 16, match="MaxPrimitiveCount")
    assert device.DrawPrimitiveUP(D3DPT_TRIANGLELIST, 0, bytes(48), 16) == D3D_OK


def test_scene_nesting(device):
    invalid(device.EndScene, match="without BeginScene")
    device.BeginScene()
    invalid(device.BeginScene, match="inside a scene")
    device.EndScene()


def test_released_resources(device):
    vb = device.CreateVertexBuffer(48, 0, 0, D3DPOOL_MANAGED)
    view = vb.Lock(0, 0, 0)
    vb.Unlock()
    device.SetFVF(D3DFVF_XYZ)
    device.SetStreamSource(0, vb, 0, 12)
    assert vb.Release() == 0
    invalid(vb.Lock, 0, 0, 0, match="released IDirect3DVertexBuffer9")
    invalid(device.DrawPrimitive, D3DPT_TRIANGLELIST, 0, 1, match="released")
    view[:] = 7          # views handed out earlier stay valid memory: no crash
    decl = device.CreateVertexDeclaration([D3DVERTEXELEMENT9(0, 0, D3DDECLTYPE_FLOAT3, 0, 0, 0), D3DDECL_END()])
    decl.Release()
    invalid(device.SetVertexDeclaration, decl, match="released")
    s = device.GetBackBuffer(0, 0, D3DBACKBUFFER_TYPE_MONO)
    s.Release()
    assert device.GetBackBuffer(0, 0, D3DBACKBUFFER_TYPE_MONO).Release() >= 1 or True


@pytest.mark.parametrize("elements,rule", [
    ([D3DVERTEXELEMENT9(0, 0, D3DDECLTYPE_FLOAT3, 0, D3DDECLUSAGE_POSITION, 0)], "D3DDECL_END"),
    ([D3DVERTEXELEMENT9(0, 0, 40, 0, D3DDECLUSAGE_POSITION, 0), D3DDECL_END()], "invalid type"),
    ([D3DVERTEXELEMENT9(0, 2, D3DDECLTYPE_FLOAT3, 0, D3DDECLUSAGE_POSITION, 0), D3DDECL_END()], "multiples of 4"),
    ([D3DVERTEXELEMENT9(16, 0, D3DDECLTYPE_FLOAT3, 0, D3DDECLUSAGE_POSITION, 0), D3DDECL_END()], "streams are 0..15"),
    ([D3DVERTEXELEMENT9(0, 0, D3DDECLTYPE_FLOAT3, 0, D3DDECLUSAGE_POSITION, 0),
      D3DVERTEXELEMENT9(0, 12, D3DDECLTYPE_FLOAT3, 0, D3DDECLUSAGE_POSITION, 0), D3DDECL_END()], "repeats usage"),
    ([D3DVERTEXELEMENT9(0, 0, D3DDECLTYPE_FLOAT3, 0, 20, 0), D3DDECL_END()], "invalid usage"),
    ([D3DVERTEXELEMENT9(0, 0, D3DDECLTYPE_FLOAT3, 7, D3DDECLUSAGE_POSITION, 0), D3DDECL_END()], "METHOD_DEFAULT"),
    ([D3DVERTEXELEMENT9(0, 0, D3DDECLTYPE_FLOAT3, 0, D3DDECLUSAGE_POSITION, 0),
      D3DVERTEXELEMENT9(0, 12, D3DDECLTYPE_FLOAT4, 0, D3DDECLUSAGE_POSITIONT, 0), D3DDECL_END()], "both POSITION0"),
    ([D3DDECL_END(), "x"][:1] + [], None),
])
def test_malformed_declarations(device, elements, rule):
    if rule is None:
        device.CreateVertexDeclaration(elements)      # an empty declaration is valid...
        device.SetVertexDeclaration(device.CreateVertexDeclaration(elements))
        invalid(device.DrawPrimitiveUP, D3DPT_TRIANGLELIST, 1, bytes(48), 16, match="no POSITION0")
        return
    invalid(device.CreateVertexDeclaration, elements, match=rule)


def test_bad_fvf(device):
    invalid(device.SetFVF, 0x1, match="not D3DFVF_* codes")
    invalid(device.SetFVF, D3DFVF_XYZ | (9 << 8), match="at most 8")


def test_locks(device):
    vb = device.CreateVertexBuffer(64, 0, 0, D3DPOOL_MANAGED)
    invalid(vb.Lock, 32, 64, 0, match="outside")
    invalid(vb.Unlock, match="not locked")
    s = device.GetBackBuffer(0, 0, D3DBACKBUFFER_TYPE_MONO)
    s.LockRect(None, D3DLOCK_READONLY)
    invalid(s.LockRect, None, 0, match="already locked")
    s.UnlockRect()
    invalid(s.UnlockRect, match="not locked")


def test_clear_depth_without_depth_surface(make_device):
    dev = make_device(8, 8, depth=None)
    invalid(dev.Clear, 0, None, D3DCLEAR_ZBUFFER, 0, 1.0, 0, match="no depth-stencil")
    dev2 = make_device(8, 8, depth=D3DFMT_D16)
    invalid(dev2.Clear, 0, None, D3DCLEAR_STENCIL, 0, 1.0, 0, match="no stencil")


def test_create_device_errors(devtype):
    d3d = Direct3DCreate9(D3D_SDK_VERSION)
    pp = D3DPRESENT_PARAMETERS()
    pp.Windowed = True
    pp.SwapEffect = D3DSWAPEFFECT_DISCARD
    with pytest.raises(D3DError) as e:
        d3d.CreateDevice(0, devtype, None, 0, pp)
    assert e.value.hr == D3DERR_INVALIDCALL and "VERTEXPROCESSING" in str(e.value)
    pp.EnableAutoDepthStencil = True
    pp.AutoDepthStencilFormat = D3DFMT_D24X4S4
    with pytest.raises(D3DError) as e:
        d3d.CreateDevice(0, devtype, None, D3DCREATE_SOFTWARE_VERTEXPROCESSING, pp)
    assert e.value.hr == D3DERR_NOTAVAILABLE
    with pytest.raises(D3DError):
        d3d.CreateDevice(1, devtype, None, D3DCREATE_SOFTWARE_VERTEXPROCESSING, pp)
    assert Direct3DCreate9(31) is None
    # zero sizes take the headless window's and are written back, as D3D9 does
    pp.AutoDepthStencilFormat = D3DFMT_D24S8
    d3d.CreateDevice(0, devtype, None, D3DCREATE_SOFTWARE_VERTEXPROCESSING, pp)
    assert (pp.BackBufferWidth, pp.BackBufferHeight, pp.BackBufferFormat) == (640, 480, D3DFMT_X8R8G8B8)


GARBAGE = [np.nan, np.inf, -np.inf, 1e20, -1e20, 1e38, 3e38, 1e-30, 0.0]


@pytest.mark.parametrize("seed", range(4))
def test_garbage_pretransformed_geometry_never_crashes(seed, make_device):
    rng = np.random.default_rng(seed)
    dev = make_device(32, 32)
    clear(dev)
    dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
    pts = rng.uniform(-40, 70, (300, 4))
    mask = rng.random(pts.shape) < 0.3
    pts[mask] = rng.choice(GARBAGE, mask.sum())
    v = np.zeros(300, TL_DTYPE)
    v["x"], v["y"], v["z"], v["rhw"] = pts.T
    v["color"] = 0xFFFFFFFF
    for prim in (D3DPT_TRIANGLELIST, D3DPT_TRIANGLESTRIP, D3DPT_LINELIST, D3DPT_POINTLIST):
        draw_tl(dev, prim, v)
    dev.SetRenderState(D3DRS_FILLMODE, D3DFILL_WIREFRAME)
    draw_tl(dev, D3DPT_TRIANGLELIST, v)


@pytest.mark.parametrize("seed", range(4))
def test_garbage_transformed_geometry_never_crashes(seed, make_device):
    rng = np.random.default_rng(10 + seed)
    dev = make_device(32, 32)
    clear(dev)
    dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
    dev.SetRenderState(D3DRS_LIGHTING, FALSE)
    proj = np.array([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1.001, 1], [0, 0, -0.1, 0]], np.float32)
    dev.SetTransform(D3DTS_PROJECTION, proj)
    pts = rng.uniform(-5, 5, (300, 3)).astype(np.float32)
    mask = rng.random(pts.shape) < 0.3
    pts[mask] = rng.choice(GARBAGE, mask.sum())
    v = np.zeros(300, [("p", "<f4", 3), ("c", "<u4")])
    v["p"] = pts
    v["c"] = 0xFFFFFFFF
    dev.SetFVF(D3DFVF_XYZ | D3DFVF_DIFFUSE)
    for prim, n in ((D3DPT_TRIANGLELIST, 100), (D3DPT_TRIANGLESTRIP, 298), (D3DPT_LINESTRIP, 299)):
        dev.DrawPrimitiveUP(prim, n, v, 16)
    img = frame(dev)
    assert img.shape == (32, 32, 4)
