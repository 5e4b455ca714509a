"""Issue 14: no Python input can corrupt C memory, and every failure is a D3DError or a clear
TypeError. Each memory-safety finding is reproduced here with the calls that found it; the
ones that crashed the process run in a child process, so the test reports a crash instead of
dying with it."""
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from helpers import TL_DTYPE, TL_FVF, clear, frame, tl_vertices
from d3d9emu import *
from d3d9emu.testing import make_device as plain_device


def invalid(fn, *args, match=None, hr=D3DERR_INVALIDCALL):
    with pytest.raises(D3DError) as e:
        fn(*args)
    assert e.value.hr == hr, str(e.value)
    if match:
        assert match in str(e.value), str(e.value)
    return e.value


def run_child(code):
    """Run code in a fresh interpreter; -> (returncode, stdout). A crash is a negative code."""
    prelude = "import numpy as np\nfrom d3d9emu import *\nfrom d3d9emu.testing import make_device\n"
    p = subprocess.run([sys.executable, "-c", prelude + textwrap.dedent(code)], capture_output=True, text=True,
                       timeout=120)
    return p.returncode, p.stdout + p.stderr


# ------------------------------------------------------------- 1. a failed setter changes nothing
def test_failed_stream_source_leaves_the_binding(device):
    vb = device.CreateVertexBuffer(60, 0, TL_FVF, D3DPOOL_MANAGED, None)
    vb.Lock(0, 0, 0, TL_DTYPE)[:3] = tl_vertices([(0, 0), (40, 0), (0, 40)], 0xFFFF0000)
    vb.Unlock()
    small = device.CreateVertexBuffer(20, 0, TL_FVF, D3DPOOL_MANAGED, None)
    device.SetFVF(TL_FVF)
    device.SetStreamSource(0, vb, 0, 20)
    for bad in ((0, small, 0.0, 20), (0, small, 0, 20.0), (0, small, "0", 20), (0.0, small, 0, 20)):
        with pytest.raises(TypeError, match="must be an integer"):
            device.SetStreamSource(*bad)
        got = device.GetStreamSource(0)
        assert got[0] is vb and got[1:] == (0, 20)
        got[0].Release()
    invalid(device.SetStreamSource, 0, small, 0, 1000, match="MaxStreamStride")
    got = device.GetStreamSource(0)
    assert got[0] is vb
    got[0].Release()
    clear(device)
    device.DrawPrimitive(D3DPT_TRIANGLELIST, 0, 1)
    assert (frame(device)[5, 5] == [255, 0, 0, 255]).all()


def test_issue_example_float_offset_then_draw():
    # the issue's reproducer segfaulted: C kept a NULL stream pointer Python thought was bound
    code, out = run_child("""
        dev = make_device(64, 64)
        vb = dev.CreateVertexBuffer(600, 0, D3DFVF_XYZ | D3DFVF_DIFFUSE, D3DPOOL_MANAGED, None)
        dev.SetFVF(D3DFVF_XYZ | D3DFVF_DIFFUSE)
        try:
            dev.SetStreamSource(0, vb, 0.0, 20)
        except TypeError as e:
            print("TypeError", e)
        try:
            dev.DrawPrimitive(D3DPT_TRIANGLELIST, 0, 3)
        except D3DError as e:
            print("D3DError", e)
        print("alive")
    """)
    assert code == 0, out
    assert "TypeError OffsetInBytes must be an integer" in out and "has no vertex buffer" in out, out


def test_up_draw_with_bad_arguments_leaves_stream_zero_unbound(device):
    vb = device.CreateVertexBuffer(60, 0, TL_FVF, D3DPOOL_MANAGED, None)
    device.SetFVF(TL_FVF)
    device.SetStreamSource(0, vb, 0, 20)
    v = tl_vertices([(0, 0), (40, 0), (0, 40)])
    with pytest.raises(TypeError):
        device.DrawPrimitiveUP(D3DPT_TRIANGLELIST, 1, v, 20.0)
    with pytest.raises(TypeError):
        device.DrawIndexedPrimitiveUP(D3DPT_TRIANGLELIST, 0, 3, 1, [0, 1, 2], D3DFMT_INDEX16, v, 20)
    # a failed UP call changed nothing: stream 0 is still the vertex buffer
    got = device.GetStreamSource(0)
    assert got[0] is vb
    got[0].Release()
    device.DrawPrimitiveUP(D3DPT_TRIANGLELIST, 1, v, 20)
    assert device.GetStreamSource(0) == (None, 0, 0)


def test_every_setter_converts_before_it_stores(device):
    """Each setter given a bad argument in its last position raises and leaves its state."""
    m = D3DMATERIAL9()
    m.Diffuse = D3DXCOLOR(1, 0, 0, 1)
    device.SetMaterial(m)
    with pytest.raises(TypeError, match="pMaterial must be a D3DMATERIAL9"):
        device.SetMaterial([1.0] * 17)
    assert device.GetMaterial().Diffuse.r == 1.0
    light = D3DLIGHT9()
    light.Type = D3DLIGHT_DIRECTIONAL
    with pytest.raises(TypeError, match="Index must be an integer"):
        device.SetLight(0.5, light)
    with pytest.raises(TypeError, match="pLight must be a D3DLIGHT9"):
        device.SetLight(3, "light")
    invalid(device.GetLight, 3, match="never set")
    with pytest.raises(TypeError, match="Value must be an integer"):
        device.SetRenderState(D3DRS_ZENABLE, None)
    with pytest.raises(TypeError, match="holds a DWORD"):
        device.SetRenderState(D3DRS_ZENABLE, 0.5)
    assert device.GetRenderState(D3DRS_ZENABLE) == D3DZB_TRUE
    with pytest.raises(TypeError, match="pViewport must be a D3DVIEWPORT9"):
        device.SetViewport((0, 0, 10, 10, 0.0, 1.0))
    with pytest.raises(TypeError, match="pRect must be a RECT"):
        device.SetScissorRect((0, 0, 1, 1))
    with pytest.raises(TypeError, match="pMatrix must be a D3DMATRIX"):
        device.SetTransform(D3DTS_WORLD, "identity")
    with pytest.raises(TypeError, match="FVF must be an integer"):
        device.SetFVF(2.0)
    with pytest.raises(TypeError, match="pPlane must be 4 numbers"):
        device.SetClipPlane(0, (1, 2, 3))
    assert device.GetClipPlane(0) == (0.0, 0.0, 0.0, 0.0)


# ------------------------------------------------------------- 2. integers converted before arithmetic
def test_numpy_counts_do_not_wrap_in_the_validation():
    # np.uint16(65535) + 2 wrapped to 1 vertex in the check while C read 65,537 indices
    code, out = run_child("""
        dev = make_device(64, 64)
        dev.SetFVF(D3DFVF_XYZRHW | D3DFVF_DIFFUSE)
        v = np.zeros(8 * 5, np.float32)
        idx = np.zeros(8, np.uint16)
        try:
            dev.DrawIndexedPrimitiveUP(D3DPT_TRIANGLEFAN, 0, 8, np.uint16(65535), idx, D3DFMT_INDEX16, v, 20)
        except D3DError as e:
            print("D3DError", e)
        print("alive")
    """)
    assert code == 0, out
    assert "holds 8 indices; the draw needs 65537" in out, out


@pytest.mark.parametrize("width", [np.int8, np.uint8, np.int16, np.uint16, np.int32, np.uint32, np.int64,
                                   np.uint64])
def test_numpy_scalars_of_every_width(device, width):
    v = tl_vertices([(0, 0), (40, 0), (0, 40)], 0xFF00FF00)
    device.SetFVF(TL_FVF)
    clear(device)
    device.DrawPrimitiveUP(width(D3DPT_TRIANGLELIST), width(1), v, width(20))
    assert (frame(device)[5, 5] == [0, 255, 0, 255]).all()
    invalid(device.DrawPrimitiveUP, D3DPT_TRIANGLELIST, width(2), v, 20, match="hold 3")
    device.SetRenderState(D3DRS_CULLMODE, width(D3DCULL_NONE))
    assert device.GetRenderState(D3DRS_CULLMODE) == D3DCULL_NONE
    device.Clear(width(0), None, width(D3DCLEAR_TARGET), width(0x7F), 1.0, width(0))


def test_bools_and_floats_where_ints_go(device):
    v = tl_vertices([(0, 0), (40, 0), (0, 40)])
    device.SetFVF(TL_FVF)
    assert device.DrawPrimitiveUP(D3DPT_TRIANGLELIST, True, v, 20) == D3D_OK
    for bad in (1.0, np.float32(1), "1", None, [1]):
        with pytest.raises(TypeError, match="PrimitiveCount must be an integer"):
            device.DrawPrimitiveUP(D3DPT_TRIANGLELIST, bad, v, 20)


def test_base_vertex_index_outside_int32(device):
    vb = device.CreateVertexBuffer(60, 0, TL_FVF, D3DPOOL_MANAGED, None)
    ib = device.CreateIndexBuffer(6, 0, D3DFMT_INDEX16, D3DPOOL_MANAGED, None)
    device.SetFVF(TL_FVF)
    device.SetStreamSource(0, vb, 0, 20)
    device.SetIndices(ib)
    for base in (2 ** 31, -2 ** 31 - 1, 2 ** 40):
        invalid(device.DrawIndexedPrimitive, D3DPT_TRIANGLELIST, base, 0, 3, 0, 1, match="does not fit an INT")
    invalid(device.DrawIndexedPrimitive, D3DPT_TRIANGLELIST, -2 ** 31, 0, 3, 0, 1, match="outside the")


# ------------------------------------------------------------- 3. empty rectangles draw nothing
def _many_triangles(n, w, h, seed=1, spread=0.0):
    rng = np.random.default_rng(seed)
    v = np.zeros((n, 3), TL_DTYPE)
    v["x"] = rng.uniform(-spread * w, (1 + spread) * w, (n, 3))
    v["y"] = rng.uniform(-spread * h, (1 + spread) * h, (n, 3))
    v["z"] = rng.uniform(-0.5, 1.5, (n, 3)) if spread else 0.5      # some need clipping
    v["rhw"] = 1.0
    v["color"] = 0xFFFF0000
    return v.reshape(-1)


@pytest.mark.parametrize("rect", [(10, 200, 100, 50), (300, 10, 400, 50), (50, 50, 50, 90), (100, 10, 20, 60)])
def test_empty_scissor_draws_nothing_on_every_path(make_device, rect):
    dev = make_device(256, 256, threads=2)
    dev.SetFVF(TL_FVF)
    dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
    dev.SetRenderState(D3DRS_SCISSORTESTENABLE, TRUE)
    r = RECT()
    r.left, r.top, r.right, r.bottom = rect
    dev.SetScissorRect(r)
    clear(dev, 0xFF000000)          # clipped by the scissor too: nothing
    before = dev.stats
    # shared by rows (20,000 triangles, some to be clipped), queued (3,000), small (1)
    for n in (20000, 3000, 1):
        v = _many_triangles(n, 256, 256, spread=0.5)
        dev.DrawPrimitiveUP(D3DPT_TRIANGLELIST, n, v, 20)
        idx = np.arange(3 * n, dtype=np.uint32)
        dev.DrawIndexedPrimitiveUP(D3DPT_TRIANGLELIST, 0, 3 * n, n, idx, D3DFMT_INDEX32, v, 20)
    dev.DrawPrimitiveUP(D3DPT_LINELIST, 1000, _many_triangles(1000, 256, 256)[:2000], 20)
    dev.DrawPrimitiveUP(D3DPT_POINTLIST, 1000, _many_triangles(1000, 256, 256)[:1000], 20)
    after = dev.stats
    assert not frame(dev)[..., :3].any()
    assert after["draws"] - before["draws"] == 8
    for k in ("threaded_draws", "queued_draws", "triangles_rasterized", "fragments"):
        assert after.get(k, 0) == before.get(k, 0), k


def test_scissor_disjoint_from_a_small_viewport(make_device):
    dev = make_device(128, 128)
    vp = D3DVIEWPORT9(0, 0, 32, 32, 0.0, 1.0)
    dev.SetViewport(vp)
    dev.SetRenderState(D3DRS_SCISSORTESTENABLE, TRUE)
    r = RECT()
    r.left, r.top, r.right, r.bottom = 64, 64, 128, 128
    dev.SetScissorRect(r)
    dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
    dev.Clear(0, None, D3DCLEAR_TARGET, 0xFFFFFFFF, 1.0, 0)
    dev.SetFVF(TL_FVF)
    dev.DrawPrimitiveUP(D3DPT_TRIANGLESTRIP, 2, tl_vertices([(0, 0), (128, 0), (0, 128), (128, 128)]), 20)
    assert not frame(dev)[..., :3].any()


# ------------------------------------------------------------- failures that were not D3DErrors
def test_float_states_and_colours_beyond_float32(device):
    device.SetRenderState(D3DRS_POINTSIZE, 1e39)           # C's float conversion: +inf
    assert device.GetRenderState(D3DRS_POINTSIZE) == 0x7F800000
    device.SetRenderState(D3DRS_FOGSTART, -1e300)
    assert device.GetRenderState(D3DRS_FOGSTART) == 0xFF800000
    device.SetRenderState(D3DRS_FOGEND, 3.4028235e38)       # rounds to FLT_MAX, not inf
    assert device.GetRenderState(D3DRS_FOGEND) == 0x7F7FFFFF
    with pytest.raises(TypeError, match="Color must be a D3DCOLOR"):
        device.Clear(0, None, D3DCLEAR_TARGET, 1e39, 1.0, 0)
    with pytest.raises(TypeError, match="Color must be a D3DCOLOR"):
        device.Clear(0, None, D3DCLEAR_TARGET, "red", 1.0, 0)
    with pytest.raises(TypeError, match="Color must be a D3DCOLOR"):
        device.Clear(0, None, D3DCLEAR_TARGET, 0.5, 1.0, 0)
    device.Clear(0, None, D3DCLEAR_TARGET, D3DXCOLOR(0, 0, 1, 1), 1.0, 0)
    assert (frame(device)[0, 0] == [0, 0, 255, 255]).all()
    device.Clear(0, None, D3DCLEAR_TARGET, -1, 1.0, 0)      # (D3DCOLOR)-1: white
    assert (frame(device)[0, 0] == 255).all()


@pytest.mark.parametrize("z, stored", [(float("nan"), 0.0), (2.0, 1.0), (-1.0, 0.0), (float("inf"), 1.0),
                                       (float("-inf"), 0.0), (1e300, 1.0)])
def test_clear_depth_outside_zero_one(make_device, z, stored):
    # Clear's Z is clamped to [0, 1] (docs/behaviour.md §7.4); NaN is stored as 0, the float to
    # unorm rule of D3D10+ hardware (NaN converts to 0)
    dev = make_device(8, 8, depth=D3DFMT_D32F_LOCKABLE)
    dev.Clear(0, None, D3DCLEAR_ZBUFFER, 0, z, 0)
    assert (dev.GetDepthStencilSurface().to_depth() == stored).all()
    dev.Clear(0, None, D3DCLEAR_ZBUFFER, 0, 0.25, 0)
    dev = make_device(8, 8, depth=D3DFMT_D24S8)
    dev.Clear(0, None, D3DCLEAR_ZBUFFER, 0, z, 0)
    assert (dev.GetDepthStencilSurface().to_depth() == stored).all()


def test_clear_flags_and_rects(device):
    device.Clear(0, None, np.uint32(D3DCLEAR_TARGET), 0, 1.0, 0)
    invalid(device.Clear, 0, None, 0x10, 0, 1.0, 0, match="not D3DCLEAR_* bits")
    invalid(device.Clear, 0, None, 2 ** 40, 0, 1.0, 0, match="does not fit a DWORD")
    with pytest.raises(TypeError, match="pRects must hold D3DRECTs"):
        device.Clear(2, [1, 2], D3DCLEAR_TARGET, 0, 1.0, 0)
    with pytest.raises(TypeError, match="pRects must be NULL"):
        device.Clear(1, 5, D3DCLEAR_TARGET, 0, 1.0, 0)
    invalid(device.Clear, 3, [D3DRECT(0, 0, 4, 4)], D3DCLEAR_TARGET, 0, 1.0, 0, match="holds 1 D3DRECTs")
    with pytest.raises(TypeError, match="Z must be a number"):
        device.Clear(0, None, D3DCLEAR_ZBUFFER, 0, None, 0)


def test_clear_count_with_null_rects_clears_everything(device):
    # Wine visual.c clear_test (run on Windows): "Clear with count = 1, rect = NULL" clears all
    for null_rects in (0, None):
        device.Clear(0, 0, D3DCLEAR_TARGET, 0xFF000000, 1.0, 0)
        device.Clear(1, null_rects, D3DCLEAR_TARGET, 0xFF00FF00, 1.0, 0)
        assert (frame(device)[..., 1] == 255).all()


def test_front_buffer_data_arguments(device):
    invalid(device.GetFrontBufferData, 0, None, match="pDestSurface is NULL")
    invalid(device.GetFrontBufferData, 0, 0, match="pDestSurface is NULL")
    dst = device.CreateOffscreenPlainSurface(64, 64, D3DFMT_A8R8G8B8, D3DPOOL_SYSTEMMEM, None)
    invalid(device.GetFrontBufferData, 1, dst, match="swap chain 1")
    assert device.GetFrontBufferData(0, dst) == D3D_OK


@pytest.mark.parametrize("length", [2 ** 31, 2 ** 32 - 1])
def test_huge_buffers_are_out_of_memory(device, length):
    invalid(device.CreateVertexBuffer, length, 0, 0, D3DPOOL_DEFAULT, None, hr=D3DERR_OUTOFVIDEOMEMORY,
            match="D3D9EMU_MAX_RESOURCE_BYTES")
    invalid(device.CreateVertexBuffer, length, 0, 0, D3DPOOL_MANAGED, None, hr=E_OUTOFMEMORY)
    invalid(device.CreateIndexBuffer, length, 0, D3DFMT_INDEX16, D3DPOOL_SYSTEMMEM, None, hr=E_OUTOFMEMORY)
    assert device.GetAvailableTextureMem() == 512 * 2 ** 20      # the documented limit


@pytest.mark.parametrize("length", [2 ** 40, 2 ** 64, -1])
def test_lengths_beyond_a_uint(device, length):
    invalid(device.CreateVertexBuffer, length, 0, 0, D3DPOOL_MANAGED, None, match="Length")
    invalid(device.CreateIndexBuffer, length, 0, D3DFMT_INDEX16, D3DPOOL_MANAGED, None, match="Length")


def test_huge_meshes(device):
    for faces in (2 ** 28, 2 ** 40, 2 ** 64):
        with pytest.raises(D3DError) as e:
            D3DXCreateMeshFVF(faces, 3, D3DXMESH_MANAGED, D3DFVF_XYZ, device)
        assert e.value.hr in (E_OUTOFMEMORY, D3DERR_INVALIDCALL), str(e.value)
    with pytest.raises(D3DError) as e:
        D3DXCreateMeshFVF(1, 2 ** 27, D3DXMESH_MANAGED | D3DXMESH_32BIT, D3DFVF_XYZ, device)
    assert e.value.hr == E_OUTOFMEMORY


def test_wrong_types_in_structures(device):
    m = D3DMATERIAL9()
    with pytest.raises(TypeError):
        m.Power = "shiny"
    light = D3DLIGHT9()
    with pytest.raises(TypeError):
        light.Type = "spot"
    with pytest.raises(TypeError, match="pRects must hold D3DRECTs"):
        device.Clear(1, [RECT()], D3DCLEAR_TARGET, 0, 1.0, 0)


def test_ref_device_with_a_target_larger_than_its_depth_surface():
    # the REF device raised IndexError; both devices draw only where depth exists
    frames = []
    for devtype in (D3DDEVTYPE_HAL, D3DDEVTYPE_REF):
        dev = plain_device(32, 32, devtype=devtype)
        rt = dev.CreateRenderTarget(64, 64, D3DFMT_A8R8G8B8, 0, 0, False, None)
        dev.SetRenderTarget(0, rt)
        dev.Clear(0, None, D3DCLEAR_TARGET, 0xFF000000, 1.0, 0)
        dev.Clear(0, None, D3DCLEAR_ZBUFFER, 0, 1.0, 0)
        dev.SetFVF(TL_FVF)
        dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
        dev.DrawPrimitiveUP(D3DPT_TRIANGLESTRIP, 2, tl_vertices([(0, 0), (64, 0), (0, 64), (64, 64)]), 20)
        frames.append(rt.to_rgba())
    assert (frames[0] == frames[1]).all()
    assert frames[0][:32, :32, 0].all() and not frames[0][40:, 40:, 0].any()


# ------------------------------------------------------------- slow paths
@pytest.mark.hal_only("the timing of a million triangles; the REF draws them at its own pace")
def test_draw_subset_with_a_million_attribute_runs(device):
    import time
    faces = 1 << 20
    mesh = D3DXCreateMeshFVF(faces, 3, D3DXMESH_MANAGED | D3DXMESH_32BIT, D3DFVF_XYZ, device)
    mesh.LockIndexBuffer()[:] = np.tile(np.arange(3, dtype=np.uint32), faces)
    mesh.UnlockIndexBuffer()
    a = mesh.LockAttributeBuffer(0)
    a[:] = np.arange(faces) % 2                      # a run per face
    mesh.UnlockAttributeBuffer()
    before = device.stats["draws"]
    t0 = time.perf_counter()
    mesh.DrawSubset(0)
    mesh.DrawSubset(1)
    elapsed = time.perf_counter() - t0
    assert elapsed < 3.0, elapsed            # 4.7 s per million runs before (one draw each)
    assert device.stats["draws"] - before == 2


def test_draw_subset_of_many_runs_draws_what_its_runs_draw(make_device):
    """The gathered draw of a subset of many runs gives the frame of one draw per run."""
    rng = np.random.default_rng(7)
    frames = []
    for gathered in (True, False):
        dev = make_device(64, 64)
        mesh = D3DXCreateSphere(dev, 1.0, 24, 16)
        n = mesh.GetNumFaces()
        a = mesh.LockAttributeBuffer(0)
        a[:] = np.random.default_rng(7).integers(0, 3, n)
        mesh.UnlockAttributeBuffer()
        dev.SetTransform(D3DTS_VIEW, D3DXMatrixLookAtLH(None, D3DXVECTOR3(0, 0, -3), D3DXVECTOR3(0, 0, 0),
                                                        D3DXVECTOR3(0, 1, 0)))
        dev.SetTransform(D3DTS_PROJECTION, D3DXMatrixPerspectiveFovLH(None, D3DX_PI / 4, 1, 1, 10))
        dev.SetRenderState(D3DRS_LIGHTING, FALSE)
        dev.SetRenderState(D3DRS_FILLMODE, D3DFILL_WIREFRAME)      # every edge shows the order
        clear(dev)
        for subset in (2, 0):
            if gathered:
                mesh.DrawSubset(subset)
            else:
                dev._bind_geometry(mesh._decl, mesh._vb, mesh._stride, mesh._ib)
                runs = mesh._subset_runs(subset)
                assert len(runs) > 16
                for first, count, lo, nv in runs:
                    dev.DrawIndexedPrimitive(D3DPT_TRIANGLELIST, 0, lo, nv, first * 3, count)
        frames.append(frame(dev))
    assert (frames[0] == frames[1]).all()
    assert frames[0].any()
    del rng


def test_ref_large_triangle_memory_stays_bounded():
    import tracemalloc
    dev = plain_device(2048, 2048, devtype=D3DDEVTYPE_REF)
    dev.SetFVF(TL_FVF)
    dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
    v = tl_vertices([(-16000, -16000), (16000, -16000), (0, 16000)], 0xFF0000FF)
    dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0, 1.0, 0)
    tracemalloc.start()
    dev.DrawPrimitiveUP(D3DPT_TRIANGLELIST, 1, v, 20)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    print(peak)
    assert peak < 200 * 2 ** 20, peak
    assert frame(dev)[1024, 1024, 2] == 255


def test_a_ref_frame_of_a_normal_scene_stays_under_a_second():
    """Issue 14: the reference device draws point_light (four lit D3DX meshes, 640x480) in well
    under a second (0.3-0.5 s measured with both cores busy); the bound leaves room for a slow CI."""
    import importlib.util
    import os
    import time
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    spec = importlib.util.spec_from_file_location("point_light_ref", os.path.join(root, "samples", "point_light.py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    t0 = time.perf_counter()
    module.main(["--ref", "--out", "", "--frames", "1"])
    assert time.perf_counter() - t0 < 2.0
