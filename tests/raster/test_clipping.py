"""Clipping: near and far planes are real geometric cuts, geometry behind the eye disappears,
huge coordinates go through the guard band."""
import numpy as np
import pytest

from helpers import clear, count_mode, coverage, draw_tl, frame, tl_vertices
from d3d9emu import *

W = H = 64
XYZ_DT = np.dtype([("p", "<f4", 3), ("c", "<u4")])


def setup_perspective(dev, zn=1.0, zf=100.0, fov=D3DX_PI / 2):
    dev.SetRenderState(D3DRS_LIGHTING, FALSE)
    dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
    dev.SetTransform(D3DTS_PROJECTION, D3DXMatrixPerspectiveFovLH(None, fov, 1.0, zn, zf))
    dev.SetFVF(D3DFVF_XYZ | D3DFVF_DIFFUSE)


def verts(points, color=0xFFFFFFFF):
    v = np.zeros(len(points), XYZ_DT)
    v["p"] = points
    v["c"] = color
    return v


def project(p, zn=1.0, zf=100.0):
    """Screen position of a camera-space point under PerspectiveFovLH(pi/2, 1, zn, zf) on a
    64x64 viewport, computed here from the formulas of docs/behaviour.md §1.2 and §1.5."""
    x, y, z = p
    ndc = np.array([x / z, y / z])
    return np.array([(1 + ndc[0]) * W / 2, (1 - ndc[1]) * H / 2])


def test_ground_plane_crossing_the_near_plane_is_cut_not_dropped(make_device):
    # A floor quad at y = -1 from z = -5 (behind the eye) to z = 20. Its visible part is the
    # floor from the near plane (z = 1) on: every row below the horizon down to where the
    # near-plane cut meets the screen, which here is below the bottom edge (y/z = -1 at z = 1
    # maps to screen y = 64), so all rows from the horizon row to the bottom are covered.
    dev = make_device(W, H)
    count_mode(dev)
    setup_perspective(dev)
    quad = verts([(-50, -1, -5), (50, -1, -5), (-50, -1, 20), (50, -1, 20)], 0x00000001)
    dev.DrawPrimitiveUP(D3DPT_TRIANGLESTRIP, 2, quad, XYZ_DT.itemsize)
    cov = coverage(dev)
    assert cov.max() == 1
    far_row = project((0, -1, 20))[1]           # the quad's far edge, just below the horizon
    rows = np.nonzero(cov.any(1))[0]
    assert rows.min() == int(np.ceil(far_row)) and rows.max() == H - 1
    assert (cov[int(np.ceil(far_row)) + 1:, :] == 1).all()
    assert dev.stats["triangles_clipped"] == 2


def test_near_cut_matches_precut_geometry(make_device):
    # The same triangle drawn once crossing the near plane (the device cuts it) and once cut
    # by hand at the near plane z = zn in camera space: the coverages agree.
    zn = 1.0
    a, b, c = np.array([-3.0, -2.0, 0.25]), np.array([3.0, -2.0, 0.25]), np.array([0.0, 2.0, 6.0])
    def cut(p, q):   # point on segment p-q with z = zn
        t = (zn - p[2]) / (q[2] - p[2])
        return p + t * (q - p)
    pa, pb = cut(a, c), cut(b, c)
    dev1, dev2 = make_device(W, H), make_device(W, H)
    for dev in (dev1, dev2):
        count_mode(dev)
        setup_perspective(dev, zn=zn)
    dev1.DrawPrimitiveUP(D3DPT_TRIANGLELIST, 1, verts([a, b, c], 1), XYZ_DT.itemsize)
    dev2.DrawPrimitiveUP(D3DPT_TRIANGLELIST, 1, verts([pa, pb, c], 1), XYZ_DT.itemsize)
    c1, c2 = coverage(dev1), coverage(dev2)
    assert c1.sum() > 300
    # the cut edges coincide up to float rounding: at most a few pixels along it may differ
    assert np.abs(c1 - c2).sum() <= 3


def test_geometry_behind_the_eye_is_invisible(make_device):
    dev = make_device(W, H)
    count_mode(dev)
    setup_perspective(dev)
    tri = verts([(-1, -1, -2), (1, -1, -2), (0, 1, -2)], 1)
    dev.DrawPrimitiveUP(D3DPT_TRIANGLELIST, 1, tri, XYZ_DT.itemsize)
    # behind and in front of the eye with w crossing 0 between
    tri2 = verts([(-1, -1, -0.001), (1, -1, -0.001), (0, 1, -1e-6)], 1)
    dev.DrawPrimitiveUP(D3DPT_TRIANGLELIST, 1, tri2, XYZ_DT.itemsize)
    assert coverage(dev).sum() == 0


def test_far_plane_cuts(make_device):
    dev = make_device(W, H)
    count_mode(dev)
    setup_perspective(dev, zf=10.0)
    # a wall straddling the far plane: only its near half (z < 10) remains
    wall = verts([(-30, -30, 5), (30, -30, 5), (-30, 30, 15), (30, 30, 15)], 1)
    dev.DrawPrimitiveUP(D3DPT_TRIANGLESTRIP, 2, wall, XYZ_DT.itemsize)
    cov = coverage(dev)
    # the wall's height at camera z: y = -30 + 60 (z - 5) / 10; the far cut at z = 10 is y = 0,
    # the horizon row 32: rows above it are empty, rows below covered
    assert cov[:31].sum() == 0 and (cov[34:] == 1).all()


def test_w_close_to_zero_and_huge_coordinates(make_device):
    dev = make_device(W, H)
    count_mode(dev)
    setup_perspective(dev, zn=1e-4)
    tris = verts([(-1e6, -1e6, 1e-4), (1e6, -1e6, 1e-4), (0, 1e6, 5.0),
                  (-1e20, 1, 2), (1e20, 1, 2), (0, 3e20, 2.0),
                  (-5, -5, 1e-7), (5, -5, 1e-7), (0, 5, 3.0)], 1)
    dev.DrawPrimitiveUP(D3DPT_TRIANGLELIST, 3, tris, XYZ_DT.itemsize)
    cov = coverage(dev)
    assert cov.max() <= 3 and cov.sum() > 0


@pytest.mark.parametrize("z,drawn", [(-0.01, False), (0.0, True), (1.0, True), (1.01, False)])
def test_pretransformed_depth_is_clipped_to_0_1(z, drawn, make_device):
    # XYZRHW vertices with z outside [0, 1] are depth-clipped when there is a depth test, as Wine
    # and DXVK do (docs/behaviour.md §6.5); without one they are drawn (tests/conformance/
    # test_wine_behaviour.py, Wine zenable_test)
    dev = make_device(16, 16)
    count_mode(dev)
    dev.SetRenderState(D3DRS_ZENABLE, D3DZB_TRUE)
    dev.SetRenderState(D3DRS_ZFUNC, D3DCMP_ALWAYS)
    dev.SetRenderState(D3DRS_ZWRITEENABLE, FALSE)
    draw_tl(dev, D3DPT_TRIANGLESTRIP, tl_vertices([(0, 0, z), (16, 0, z), (0, 16, z), (16, 16, z)], 1))
    assert (coverage(dev).sum() == 256) == drawn
