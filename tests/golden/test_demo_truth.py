"""demo_truth's ray casting prunes (ray, triangle) pairs by the triangles' screen boxes: it must
find what testing every triangle finds."""
import os
import sys

import numpy as np

from d3d9emu import D3DXCreateTeapot
from d3d9emu.testing import make_device

sys.path.insert(0, os.path.dirname(__file__))
from demo_truth import Camera, Mesh, _cast_mesh, _intersect, mesh_arrays  # noqa: E402


def test_pruned_cast_equals_every_triangle_tested():
    dev = make_device(4, 4)
    teapot = D3DXCreateTeapot(dev, None)
    mesh = Mesh("teapot", *mesh_arrays(teapot), np.eye(4))
    cam = Camera.on_circle(6.0, 3.0, 1.2 * np.pi, 800, 600)
    rng = np.random.default_rng(5)
    px = rng.uniform(250, 550, 400)
    py = rng.uniform(150, 450, 400)
    dirs = cam.rays(px, py)
    t, tri, b = _cast_mesh(cam, mesh, dirs, px, py, 64)
    all_t, all_b = _intersect(cam.eye, dirs, mesh.pos[mesh.idx])
    k = np.argmin(all_t, axis=1)
    want_t = all_t[np.arange(len(px)), k]
    hit = np.isfinite(want_t)
    assert hit.sum() > 150 and (~hit).sum() > 20            # both kinds of pixel are there
    assert (np.isfinite(t) == hit).all()
    assert (tri[hit] == k[hit]).all()
    assert np.allclose(t[hit], want_t[hit], rtol=1e-12)
    assert np.allclose(b[hit], all_b[np.arange(len(px)), k][hit], atol=1e-12)
