"""Small draws on two threads (csrc/queue.c): drawn whole by the worker from a queue, or by
the calling thread beside it when no queued draw can touch the same pixels. The frames and
counters are those of one thread, whatever the order the draws were rasterized in."""
import numpy as np
import pytest

from helpers import render_with_threads as render
from d3d9emu import *

COUNTERS = ("fragments", "triangles", "triangles_clipped", "triangles_rasterized", "vertices", "draws")


def camera(dev, eye=(0, 0, -20), zenable=True):
    dev.SetTransform(D3DTS_VIEW, D3DXMatrixLookAtLH(None, D3DXVECTOR3(*eye), D3DXVECTOR3(0, 0, 0),
                                                    D3DXVECTOR3(0, 1, 0)))
    dev.SetTransform(D3DTS_PROJECTION, D3DXMatrixPerspectiveFovLH(None, D3DX_PI / 3, 4 / 3, 0.5, 100))
    light = D3DLIGHT9()
    light.Type = D3DLIGHT_DIRECTIONAL
    light.Diffuse = D3DXCOLOR(1, 1, 1, 1)
    light.Direction = D3DXVECTOR3(0.3, -0.5, 1)
    dev.SetLight(0, light)
    dev.LightEnable(0, TRUE)
    dev.SetRenderState(D3DRS_ZENABLE, D3DZB_TRUE if zenable else D3DZB_FALSE)


def spheres(positions, zenable=True, eye=(0, 0, -20)):
    """One D3DX sphere (760 triangles: queued, not shared by rows) per position, each with
    its own material and world matrix."""
    def scene(dev):
        camera(dev, eye, zenable)
        sph = D3DXCreateSphere(dev, 1, 20, 20)
        for k, p in enumerate(positions):
            m = D3DMATERIAL9()
            m.Diffuse = m.Ambient = D3DXCOLOR((k * 0.37) % 1, (k * 0.61) % 1, (k * 0.13) % 1, 1)
            dev.SetMaterial(m)
            dev.SetTransform(D3DTS_WORLD, D3DXMatrixTranslation(None, *p))
            sph.DrawSubset(0)
    return scene


APART = [(x, y, 0) for y in (-4, 0, 4) for x in (-9, -3, 3, 9)]         # no two boxes meet
PILED = [(0.3 * k - 2, 0.2 * k - 1, 0.1 * k) for k in range(16)]        # every box meets the next
MIXED = [APART[0], APART[5], (-8.5, -3.5, 0), APART[10], APART[5], (0, 0, 0), APART[11]]
# a sphere cut by the near plane (its box: the whole screen) amid spheres apart
NEAR = APART[:6] + [(0.4, 0.3, -18.8)] + APART[6:] + [(-0.5, 0, -18.7)] + APART[:4]


@pytest.mark.parametrize("positions,zenable,beside", [
    (APART, True, True), (PILED, True, False), (PILED, False, False), (MIXED, False, None),
    (NEAR, False, None)], ids=["apart", "piled", "piled_no_depth", "mixed_no_depth", "near_plane"])
def test_queued_draws_bit_identical(positions, zenable, beside):
    # without depth the last draw wins: any draw rasterized out of order over another shows
    scene = spheres(positions, zenable)
    one, two = render(1, scene), render(2, scene)
    assert np.array_equal(one[0], two[0]) and np.array_equal(one[1], two[1])
    assert len(np.unique(one[0])) > 20
    for counter in COUNTERS:
        assert one[2][counter] == two[2][counter], counter
    assert one[2]["queued_draws"] == 0 and two[2]["queued_draws"] > 0
    # each sphere queued, drawn beside the queue, or (its box large: cut by the near plane)
    # shared by rows
    assert (two[2]["queued_draws"] + two[2]["draws_beside_queue"] + two[2]["threaded_draws"] ==
            len(positions))
    if beside is not None:
        assert (two[2]["draws_beside_queue"] > 0) == beside


def test_large_mesh_shared_by_rows():
    # a sphere filling the screen: one thread would rasterize it alone from the queue, so
    # both share its rows instead (its vertices transformed once)
    scene = spheres([(0, 0, -18.4), (8, 5, 0), (0.1, 0, -18.4)])
    one, two = render(1, scene), render(2, scene)
    assert np.array_equal(one[0], two[0]) and np.array_equal(one[1], two[1])
    for counter in COUNTERS:
        assert one[2][counter] == two[2][counter], counter
    assert two[2]["threaded_draws"] == 2 and two[2]["queued_draws"] + two[2]["draws_beside_queue"] == 1


def test_queued_draws_near_plane_cut():
    scene = spheres(NEAR)
    one = render(1, scene)
    assert one[2]["triangles_clipped"] > 0        # the case the whole-screen box is for


def grid_indices(n):
    tris = []
    for i in range(n - 1):
        for j in range(n - 1):
            a, b, c, d = i * n + j, i * n + j + 1, (i + 1) * n + j, (i + 1) * n + j + 1
            tris += [(a, c, b), (b, c, d)]
    return np.array(tris, np.uint16)


def rewritten_buffers(dev):
    # the application rewrites the index buffer and its own vertex array straight after each
    # draw: a queued draw must have taken what it needs during the call
    camera(dev, zenable=False)
    n = 20
    xs = np.linspace(-3, 3, n, dtype=np.float32)
    gx, gy = np.meshgrid(xs, xs)
    verts = np.zeros((n * n, 6), np.float32)
    verts[:, 0], verts[:, 1], verts[:, 5] = gx.ravel(), gy.ravel(), -1.0
    tris = grid_indices(n)
    ib = dev.CreateIndexBuffer(tris.nbytes, 0, D3DFMT_INDEX16, D3DPOOL_MANAGED)
    vb = dev.CreateVertexBuffer(verts.nbytes, 0, D3DFVF_XYZ | D3DFVF_NORMAL, D3DPOOL_MANAGED)
    dev.SetFVF(D3DFVF_XYZ | D3DFVF_NORMAL)
    m = D3DMATERIAL9()
    for k, x in enumerate((-8, -4, 0, 4, 8)):
        dev.SetStreamSource(0, vb, 0, 24)          # the UP draws below unbind both
        dev.SetIndices(ib)
        m.Diffuse = m.Ambient = D3DXCOLOR(0.2 * k, 1 - 0.2 * k, 0.5, 1)
        dev.SetMaterial(m)
        dev.SetTransform(D3DTS_WORLD, D3DXMatrixTranslation(None, x, 0, 0))
        vb.Lock(0, 0, 0, np.float32)[:] = verts.ravel()
        vb.Unlock()
        ib.Lock(0, 0, 0)[:] = tris.ravel()
        ib.Unlock()
        dev.DrawIndexedPrimitive(D3DPT_TRIANGLELIST, 0, 0, n * n, 0, len(tris))
        ib.Lock(0, 0, 0)[:] = 0                     # every triangle degenerate
        ib.Unlock()
        vb.Lock(0, 0, 0, np.float32)[:] = 0.0
        vb.Unlock()
        up = verts.copy()
        up[:, 1] += 3.5
        dev.DrawIndexedPrimitiveUP(D3DPT_TRIANGLELIST, 0, n * n, len(tris), tris, D3DFMT_INDEX16, up, 24)
        up[:] = 0.0
        flat = verts[tris[: len(tris) // 2].ravel()] - np.float32([0, 3.5, 0, 0, 0, 0])
        dev.DrawPrimitiveUP(D3DPT_TRIANGLELIST, len(tris) // 2, flat, 24)
        flat[:] = 0.0


def test_queued_draws_keep_the_data_of_the_call():
    one, two = render(1, rewritten_buffers), render(2, rewritten_buffers)
    assert np.array_equal(one[0], two[0]) and np.array_equal(one[1], two[1])
    assert len(np.unique(one[0])) > 5
    assert two[2]["queued_draws"] > 0
    for counter in COUNTERS:
        assert one[2][counter] == two[2][counter], counter


def random_scene(seed):
    """Meshes queued whole, boxes too small to queue, a wireframe torus and a large grid shared
    by rows, in random order and places, blended (the order shows in every overlap)."""
    def scene(dev):
        rng = np.random.default_rng(seed)
        camera(dev, eye=(0, 0, -30), zenable=bool(seed % 2))   # spread out: often apart
        # lit per pixel, the rasterization outlasts the vertex stage: the queue fills up and
        # the calling thread draws some meshes beside it
        dev.SetRenderState(D3DRS_SHADEMODE, D3DSHADE_PHONG if seed % 3 else D3DSHADE_GOURAUD)
        dev.SetRenderState(D3DRS_ALPHABLENDENABLE, TRUE)
        dev.SetRenderState(D3DRS_SRCBLEND, D3DBLEND_SRCALPHA)
        dev.SetRenderState(D3DRS_DESTBLEND, D3DBLEND_INVSRCALPHA)
        meshes = [D3DXCreateSphere(dev, 1, 20, 20), D3DXCreateCylinder(dev, 0.5, 1, 2, 16, 12),
                  D3DXCreateTorus(dev, 0.3, 1, 16, 24), D3DXCreateBox(dev, 1, 1, 1)]
        big = grid_indices(80)
        xs = np.linspace(-12, 12, 80, dtype=np.float32)
        gx, gy = np.meshgrid(xs, xs)
        verts = np.zeros((80 * 80, 6), np.float32)
        verts[:, 0], verts[:, 1], verts[:, 2], verts[:, 5] = gx.ravel(), gy.ravel() * 0.7, 3.0, -1.0
        m = D3DMATERIAL9()
        for k in range(60):
            m.Diffuse = m.Ambient = D3DXCOLOR(*rng.uniform(0.1, 1, 3), rng.uniform(0.3, 0.9))
            dev.SetMaterial(m)
            x, y, z = rng.uniform([-15, -10, -4], [15, 10, 4])
            dev.SetTransform(D3DTS_WORLD, D3DXMatrixRotationY(None, rng.uniform(0, 6)) *
                             D3DXMatrixTranslation(None, x, y, z))
            kind = rng.integers(0, 24)           # mostly queued meshes, in runs
            if kind == 23:
                dev.SetTransform(D3DTS_WORLD, D3DXMatrixIdentity(None))
                dev.SetFVF(D3DFVF_XYZ | D3DFVF_NORMAL)
                dev.DrawIndexedPrimitiveUP(D3DPT_TRIANGLELIST, 0, len(verts), len(big), big,
                                           D3DFMT_INDEX16, verts, 24)
            elif kind == 22:
                dev.SetRenderState(D3DRS_FILLMODE, D3DFILL_WIREFRAME)
                meshes[2].DrawSubset(0)
                dev.SetRenderState(D3DRS_FILLMODE, D3DFILL_SOLID)
            else:
                meshes[kind % 3 if kind < 21 else 3].DrawSubset(0)
    return scene


@pytest.mark.parametrize("seed", range(6))
def test_random_mixed_draws_bit_identical(seed):
    scene = random_scene(seed)
    one, two = render(1, scene), render(2, scene)
    assert np.array_equal(one[0], two[0]) and np.array_equal(one[1], two[1])
    for counter in COUNTERS:
        assert one[2][counter] == two[2][counter], counter
    assert two[2]["queued_draws"] > 0 and two[2]["threaded_draws"] > 0
