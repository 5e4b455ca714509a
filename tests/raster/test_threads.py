"""Two threads draw exactly the frame one thread draws (each pixel has one owner, written in
primitive order), for the draws large enough to be shared."""
import os
import sys

import numpy as np
import pytest

from helpers import TL_DTYPE, render_with_threads as render
from d3d9emu import *

pytestmark = pytest.mark.hal_only("the C device's rasterizer threads")


def big_quads(dev):
    # 4 vertices covering the screen: vertices on one thread, rasterization shared
    dev.SetRenderState(D3DRS_ZFUNC, D3DCMP_LESS)
    dev.SetFVF(D3DFVF_XYZRHW | D3DFVF_DIFFUSE)
    for k, z in enumerate((0.9, 0.5, 0.7)):
        v = np.zeros(4, TL_DTYPE)
        v["x"], v["y"] = [0, 320, 0, 320], [0, 0, 240, 240]
        v["z"], v["rhw"] = z, 1.0
        v["color"] = [0xFFFF0000 >> (8 * k), 0xFF00FF00, 0xFF0000FF, 0xFFFFFFFF]
        dev.DrawPrimitiveUP(D3DPT_TRIANGLESTRIP, 2, v, TL_DTYPE.itemsize)


def draw_screen_triangles(dev, rng, pts):
    """One DrawPrimitiveUP of pretransformed triangles (pts: n x 3 x 2 pixels), each at one
    random depth, random vertex colours, no culling."""
    n = len(pts)
    v = np.zeros(3 * n, TL_DTYPE)
    v["x"], v["y"] = pts[..., 0].ravel(), pts[..., 1].ravel()
    v["z"] = np.repeat(rng.uniform(0, 1, n), 3)
    v["rhw"] = 1.0
    v["color"] = rng.integers(0, 2**32, 3 * n, dtype=np.uint32)
    dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
    dev.SetFVF(D3DFVF_XYZRHW | D3DFVF_DIFFUSE)
    dev.DrawPrimitiveUP(D3DPT_TRIANGLELIST, n, v, TL_DTYPE.itemsize)


def many_triangles(dev):
    # 20,000 random small and large triangles in one draw: vertices split between the threads,
    # chunked, every ZFUNC-relevant overlap resolved in primitive order
    rng = np.random.default_rng(11)
    n = 20000
    c = rng.uniform([0, 0], [320, 240], (n, 2))
    size = rng.choice([2.0, 6.0, 40.0], n)
    draw_screen_triangles(dev, rng, c[:, None, :] + rng.uniform(-1, 1, (n, 3, 2)) * size[:, None, None])


def grid_mesh(n, order):
    """An n x n lit grid's vertices and its triangles' indices, in row order or shuffled."""
    xs = np.linspace(-20, 20, n, dtype=np.float32)
    gx, gz = np.meshgrid(xs, xs)
    verts = np.zeros((n * n, 6), np.float32)
    verts[:, 0], verts[:, 1], verts[:, 2] = gx.ravel(), np.cos(gz.ravel()) * 0.5, gz.ravel()
    verts[:, 4] = 1.0
    tris = []
    for i in range(n - 1):
        for j in range(n - 1):
            a, b, c_, d = i * n + j, i * n + j + 1, (i + 1) * n + j, (i + 1) * n + j + 1
            tris += [(a, c_, b), (b, c_, d)]
    tris = np.array(tris, np.uint16)
    if order == "shuffled":
        tris = tris[np.random.default_rng(3).permutation(len(tris))]
    return verts, tris


def lit_camera(dev):
    m = D3DMATERIAL9()
    m.Diffuse = m.Ambient = D3DXCOLOR(1.0, 0.6, 0.2, 1.0)
    dev.SetMaterial(m)
    dev.LightEnable(0, TRUE)
    dev.SetRenderState(D3DRS_AMBIENT, 0xFF202020)
    dev.SetTransform(D3DTS_VIEW, D3DXMatrixLookAtLH(None, D3DXVECTOR3(0, 3, -15), D3DXVECTOR3(0, 0, 0),
                                                    D3DXVECTOR3(0, 1, 0)))
    dev.SetTransform(D3DTS_PROJECTION, D3DXMatrixPerspectiveFovLH(None, D3DX_PI / 3, 4 / 3, 0.5, 100))
    dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
    dev.SetFVF(D3DFVF_XYZ | D3DFVF_NORMAL)


def lit_grid(dev):
    # an indexed 80x80 grid in perspective, lit, with clipping at the near plane
    verts, tris = grid_mesh(80, "rows")
    lit_camera(dev)
    dev.DrawIndexedPrimitiveUP(D3DPT_TRIANGLELIST, 0, len(verts), len(tris), tris.ravel(),
                               D3DFMT_INDEX16, verts, 24)


def shuffled_grid(dev):
    # triangles in random order: the two halves use nearly every vertex, so the threads split
    # the vertices instead of each transforming its own triangles' (the fallback)
    verts, tris = grid_mesh(60, "shuffled")
    lit_camera(dev)
    dev.DrawIndexedPrimitiveUP(D3DPT_TRIANGLELIST, 0, len(verts), len(tris), tris.ravel(),
                               D3DFMT_INDEX16, verts, 24)


def strip_grid(dev):
    # one indexed strip over the grid's rows, joined by degenerate triangles
    n = 60
    verts, _ = grid_mesh(n, "rows")
    idx = []
    for i in range(n - 1):
        if i:
            idx += [idx[-1], i * n]
        for j in range(n):
            idx += [i * n + j, (i + 1) * n + j]
    lit_camera(dev)
    dev.DrawIndexedPrimitiveUP(D3DPT_TRIANGLESTRIP, 0, len(verts), len(idx) - 2, np.array(idx, np.uint16),
                               D3DFMT_INDEX16, verts, 24)


def wireframe_and_points(dev):
    many_triangles(dev)
    dev.SetRenderState(D3DRS_FILLMODE, D3DFILL_WIREFRAME)
    many_triangles(dev)


def stencil_triangles(dev):
    # two-sided stencil counting overlaps (INCR clockwise, DECR counter-clockwise): each
    # stencil byte must have one writer, in primitive order, like the colour
    dev.SetRenderState(D3DRS_STENCILENABLE, TRUE)
    dev.SetRenderState(D3DRS_TWOSIDEDSTENCILMODE, TRUE)
    dev.SetRenderState(D3DRS_STENCILPASS, D3DSTENCILOP_INCR)
    dev.SetRenderState(D3DRS_STENCILZFAIL, D3DSTENCILOP_INVERT)
    dev.SetRenderState(D3DRS_CCW_STENCILPASS, D3DSTENCILOP_DECR)
    dev.SetRenderState(D3DRS_CCW_STENCILFUNC, D3DCMP_ALWAYS)
    many_triangles(dev)
    dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
    many_triangles(dev)


# scene: whether its shared draws have each thread transform its own triangles' vertices
SCENES = {big_quads: False, many_triangles: True, lit_grid: True, shuffled_grid: False, strip_grid: True,
          wireframe_and_points: True, stencil_triangles: True}


@pytest.mark.parametrize("scene", list(SCENES), ids=[f.__name__ for f in SCENES])
def test_two_threads_bit_identical(scene):
    one = render(1, scene)
    two = render(2, scene)
    assert np.array_equal(one[0], two[0])
    assert np.array_equal(one[1], two[1])
    # the same work was done: every fragment counted once
    for counter in ("fragments", "triangles", "triangles_clipped", "triangles_rasterized", "vertices"):
        assert one[2][counter] == two[2][counter]
    assert one[2]["threaded_draws"] == 0 and two[2]["threaded_draws"] > 0
    assert two[2]["busy_ns_main"] > 0 and two[2]["busy_ns_worker"] > 0
    assert (two[2]["private_vertex_draws"] > 0) == SCENES[scene]


def band_of_triangles(y_lo, y_hi):
    # all the work in a few rows: the cost split lands at (or next to) an edge of the screen
    # (5,000 triangles: a draw shared row by row, not queued whole)
    def scene(dev):
        rng = np.random.default_rng(5)
        n = 5000
        c = rng.uniform([0, y_lo], [320, y_hi], (n, 2))
        pts = c[:, None, :] + rng.uniform(-4, 4, (n, 3, 2))
        # every 100th reaches past the guard band, within the same rows: clipped
        pts[::100, 0, 0], pts[::100, 1, 0] = -60000.0, 60000.0
        draw_screen_triangles(dev, rng, pts)
    return scene


@pytest.mark.parametrize("rows", [(0, 6), (232, 240), (100, 104)])
def test_two_threads_work_in_few_rows(rows):
    scene = band_of_triangles(*rows)
    one, two = render(1, scene), render(2, scene)
    assert np.array_equal(one[0], two[0]) and np.array_equal(one[1], two[1])
    assert one[2]["fragments"] == two[2]["fragments"] and two[2]["threaded_draws"] > 0
    for counter in ("triangles", "triangles_clipped", "triangles_rasterized"):
        assert one[2][counter] == two[2][counter]
    assert one[2]["triangles_clipped"] >= 50


def clears_between_draws(dev):
    # once draws are shared, large clears are too (split at the last frame's largest draw):
    # whole-target, rectangle, depth-only and stencil-only (the kept bits) clears
    many_triangles(dev)
    dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER | D3DCLEAR_STENCIL, 0xFF336699, 0.75, 0x5A)
    lit_grid(dev)
    dev.Clear(1, [D3DRECT(10, 30, 300, 200)], D3DCLEAR_ZBUFFER, 0, 0.25, 0)
    many_triangles(dev)
    dev.Clear(1, [D3DRECT(0, 0, 320, 239)], D3DCLEAR_STENCIL, 0, 0.0, 0xC3)
    dev.Clear(1, [D3DRECT(0, 100, 320, 240)], D3DCLEAR_TARGET, 0xFF00FF00, 0.0, 0)


def test_two_threads_share_clears():
    one, two = render(1, clears_between_draws), render(2, clears_between_draws)
    assert np.array_equal(one[0], two[0]) and np.array_equal(one[1], two[1])
    assert one[2]["threaded_fills"] == 0 and two[2]["threaded_fills"] >= 3


def rgba_reference(px, fmt):
    """RGBA bytes of an (H, W) uint32 A8R8G8B8 or X8R8G8B8 array, by byte indexing."""
    b = px.view(np.uint8).reshape(px.shape[0], px.shape[1], 4)
    out = b[:, :, [2, 1, 0, 3]].copy()
    if fmt == D3DFMT_X8R8G8B8:
        out[..., 3] = 255
    return out


@pytest.mark.parametrize("threads", [1, 2])
def test_read_back_shared_after_shared_draws(threads, make_device):
    # once draws are shared, to_rgba is too (at the split row of the frame's largest draw)
    dev = make_device(320, 240, threads=threads)
    dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0x00000000, 1.0, 0)
    many_triangles(dev)
    back = dev.GetBackBuffer(0, 0, 0)
    raw = back.pixels().copy()
    assert len(np.unique(raw)) > 1000            # a frame worth comparing
    assert np.array_equal(back.to_rgba(), rgba_reference(raw, back.GetDesc().Format))
    assert (dev.stats["threaded_readbacks"] > 0) == (threads == 2)


def test_deferred_draws_are_finished_before_any_read(make_device):
    # a large solid draw returns once this thread has drawn its rows; the worker's rows must
    # be complete before Python reads the pixels, the depth or the counters, or rebinds
    # the target - each read below comes straight after such a draw
    def frame(dev):
        dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0xFF000000, 1.0, 0)
        many_triangles(dev)
    one = render(1, many_triangles)
    dev = make_device(320, 240, threads=2)
    for _ in range(20):
        frame(dev)
        assert np.array_equal(dev.GetBackBuffer(0, 0, 0).pixels(), one[0])
        frame(dev)
        assert np.array_equal(dev.GetDepthStencilSurface().LockRect(None, 0).pBits.view(np.uint32)[:, :320],
                              one[1])
        dev.GetDepthStencilSurface().UnlockRect()
        frame(dev)
        assert np.array_equal(dev.GetBackBuffer(0, 0, 0).to_rgba(), rgba_reference(one[0], D3DFMT_A8R8G8B8))
    s = dev.stats
    assert s["deferred_draws"] > 0 and s["deferred_draws"] == s["threaded_draws"]
    before = dev.stats["fragments"]
    frame(dev)
    assert dev.stats["fragments"] - before == one[2]["fragments"]


def test_target_switched_straight_after_a_deferred_draw(make_device):
    # switching targets waits for the worker (under tools/sanitize.sh a write into the dropped
    # target would also be reported): each target gets its own whole frame
    one = render(1, many_triangles)
    dev = make_device(320, 240, threads=2)
    first = dev.CreateRenderTarget(320, 240, D3DFMT_A8R8G8B8, D3DMULTISAMPLE_NONE, 0, False)
    second = dev.CreateRenderTarget(320, 240, D3DFMT_A8R8G8B8, D3DMULTISAMPLE_NONE, 0, False)
    dev.SetRenderTarget(0, first)
    dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0xFF000000, 1.0, 0)
    many_triangles(dev)
    dev.SetRenderTarget(0, second)     # the draw into first is still running here
    assert np.array_equal(first.pixels(), one[0])
    dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0xFF000000, 1.0, 0)
    many_triangles(dev)
    dev.SetRenderTarget(0, first)      # and the draw into second here
    del second                         # which nothing else holds
    import gc
    gc.collect()
    assert np.array_equal(first.pixels(), one[0])
    assert dev.stats["deferred_draws"] >= 2
