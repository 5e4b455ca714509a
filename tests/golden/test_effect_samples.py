"""Book 2's effect demos (samples/*_demo.py, drawn through samples/fx/): golden images, probes of
what a person checks at a glance (README.md's samples table), and every demo against the
lecture's equations evaluated independently in numpy float64 at thousands of pixels
(demo_truth.py: rays from the eye, world-space barycentrics, the equations per vertex or per
pixel as the demo's effect computes them).

The shaders run on the reference device until the C device's shader VM lands."""
import os
import sys

import numpy as np
import pytest

from d3d9emu import DIK_G, D3DXCreateTeapot, D3DXCreateCylinder, D3DXCreateSphere, dinput
from d3d9emu.testing import make_device

sys.path.insert(0, os.path.dirname(__file__))
from demo_truth import (Camera, Mesh, cast, directional, grid_mesh, mesh_arrays, normalize,  # noqa: E402
                        per_pixel_pixels, per_vertex_pixels, point_light, to8)


_FRAMES = {}


@pytest.fixture
def frame(sample, devtype):
    """sample(name, *args), each frame rendered once per device type in this module (the
    comparisons between demos reuse them)."""
    def get(name, *args):
        key = (devtype, name) + args
        if key not in _FRAMES:
            _FRAMES[key] = sample(name, *args)
        return _FRAMES[key]
    return get

STATS_BOX = (260, 90)       # GfxStats' text at the top left: x < 260, y < 90 is left out
STEP = 5                    # every 5th pixel in x and y


def C(*v):
    return np.array(v, np.float64)


def px(img, x, y):
    return tuple(int(c) for c in img[y, x, :3])


def translation(x, y, z):
    m = np.eye(4)
    m[3, :3] = [x, y, z]
    return m


def rotation_x(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[1, 0, 0, 0], [0, c, s, 0], [0, -s, c, 0], [0, 0, 0, 1.0]])


_MESHES = {}


def d3dx_mesh(name):
    """The D3DX shapes the demos draw, as arrays (their vertex data are the scenes' input)."""
    if name not in _MESHES:
        dev = make_device(4, 4)
        make = {"cylinder": lambda: D3DXCreateCylinder(dev, 1.0, 1.0, 6.0, 20, 20, None, None),
                "sphere": lambda: D3DXCreateSphere(dev, 1.0, 20, 20, None, None),
                "teapot": lambda: D3DXCreateTeapot(dev, None)}[name]
        mesh = make()
        _MESHES[name] = mesh_arrays(mesh)
        mesh.Release()
        dev.Release()
    return _MESHES[name]


def pillars_scene():
    """The Point Light and Spotlight Demos' geometry: the 100x100 grid, 14 cylinders stood up
    by RotationX(pi/2) at (+-10, 3, z), 14 spheres at (+-10, 7.5, z), z = -30..30 step 10."""
    meshes = [grid_mesh("grid", 100, 100, 1.0, 1.0)]
    for z in range(-30, 31, 10):
        for x in (-10.0, 10.0):
            meshes.append(Mesh("cylinder", *d3dx_mesh("cylinder"), rotation_x(np.pi / 2) @ translation(x, 3.0, z)))
    for z in range(-30, 31, 10):
        for x in (-10.0, 10.0):
            meshes.append(Mesh("sphere", *d3dx_mesh("sphere"), translation(x, 7.5, z)))
    return meshes


PILLAR_MTRL = {"grid": dict(ambient=C(0, 0, 1, 1), diffuse=C(0, 0, 1, 1), spec=C(1, 1, 1, 1), power=16.0),
               "cylinder": dict(ambient=C(1, 0, 0, 1), diffuse=C(1, 0, 0, 1), spec=C(1, 1, 1, 1), power=8.0),
               "sphere": dict(ambient=C(0, 1, 0, 1), diffuse=C(0, 1, 0, 1), spec=C(1, 1, 1, 1), power=8.0)}


def sample_pixels(w, h, step=STEP):
    yy, xx = np.mgrid[0:h:step, 0:w:step]
    keep = ~((xx < STATS_BOX[0]) & (yy < STATS_BOX[1]))
    return xx[keep].ravel(), yy[keep].ravel()


def check_equations(img, camera, meshes, expected_of, background, min_safe):
    """Compare img with expected_of(hits) (RGB per pixel) at the safe sampled pixels: each
    within 1 of the float64 value, at most 1 % of them off by one. Returns the hits."""
    h, w = img.shape[:2]
    xs, ys = sample_pixels(w, h)
    hits = cast(camera, meshes, xs, ys)
    want = expected_of(hits)
    want[hits["mesh"] < 0] = background
    got = img[ys, xs, :3].astype(np.int64)
    safe = hits["safe"]
    assert safe.sum() >= min_safe, "only %d pixels to compare" % safe.sum()
    diff = np.abs(got - want).max(1)
    worst = np.argsort(-(diff * safe))[:5]
    detail = ", ".join("(%d,%d) got %s want %s" % (xs[k], ys[k], tuple(got[k]), tuple(want[k].astype(int)))
                       for k in worst if safe[k] and diff[k] > 1)
    assert diff[safe].max() <= 1, detail
    assert (diff[safe] == 1).mean() <= 0.01, "%d of %d pixels off by one" % ((diff[safe] == 1).sum(), safe.sum())
    return hits


# ---------------------------------------------------------------- Point Light Demo
def point_light_truth(img, radius=50.0, height=20.0, theta=1.2 * np.pi, light_z=0.0, min_safe=12000):
    h, w = img.shape[:2]
    cam = Camera.on_circle(radius, height, theta, w, h)
    meshes = pillars_scene()
    light = dict(ambient=C(.4, .4, .4, 1), diffuse=C(1, 1, 1, 1), spec=C(1, 1, 1, 1), pos=C(0, 3, light_z),
                 atten=(1.0, 0.0, 0.0))
    return check_equations(img, cam, meshes, lambda hits: per_vertex_pixels(
        hits, meshes, lambda m: point_light(m.pos, m.nrm, cam.eye, PILLAR_MTRL[m.name], light)),
        background=255, min_safe=min_safe)


def test_point_light_demo(matches_golden, frame):
    img = frame("point_light_demo")
    assert img.shape[:2] == (600, 800)
    matches_golden(img, "point_light_demo", 2)
    point_light_truth(img)
    # at a glance: the sky band; the grid under the light (the screen centre is the origin,
    # 3 below the light): ambient 0.4 + N.L 1 saturates blue, and the reflection points
    # straight up, away from the eye (R.V = 20/sqrt(2900) = 0.37, ^16 ~ 1e-7): (0, 0, 255)
    assert px(img, 400, 100) == (255, 255, 255)
    assert px(img, 400, 300) == (0, 0, 255)
    # the glare at the mirror point: red and green rise to white; 160 px lower (R.V)^16 has
    # faded to 10 %, where the fixed-function (N.H)^16 of point_light_grid is still 145
    assert min(px(img, 400, 337)[:2]) > 200 and max(px(img, 400, 500)[:2]) < 40
    # the bottom corners of the grid are dark blue: N.L = 3/sqrt(9+r^2) small, 0.4 ambient
    for x in (5, 795):
        assert px(img, x, 595)[:2] == (0, 0) and 110 <= px(img, x, 595)[2] <= 140
    # GfxStats: black text at the top left
    assert img[5:80, 5:200, :3].min() == 0


def test_point_light_demo_animated(frame):
    """Three frames of 0.5 s with the mouse moving 20 units a frame, in a 400x300 window: the
    light at z = 25 sin(1.5), the camera turned by 3 x 20/100 rad; the resize goes through
    WM_EXITSIZEMOVE (onLostDevice, Reset, onResetDevice rebuilding the projection)."""
    img = frame("point_light_demo", "--frames", "3", "--dt", "0.5", "--orbit", "20", "--size", "400x300")
    assert img.shape[:2] == (300, 400)
    point_light_truth(img, theta=1.2 * np.pi + 0.6, light_z=25.0 * np.sin(1.5), min_safe=2500)


# ---------------------------------------------------------------- Spotlight Demo
def spot_light_truth(img, spot_power=16.0, min_safe=12000):
    h, w = img.shape[:2]
    cam = Camera.on_circle(50.0, 20.0, 1.2 * np.pi, w, h)
    meshes = pillars_scene()
    light = dict(ambient=C(.4, .4, .4, 1), diffuse=C(1, 1, 1, 1), spec=C(1, 1, 1, 1), pos=cam.eye,
                 atten=(1.0, 0.0, 0.0), dir=normalize(-cam.eye), spot_power=spot_power)
    return check_equations(img, cam, meshes, lambda hits: per_vertex_pixels(
        hits, meshes, lambda m: point_light(m.pos, m.nrm, cam.eye, PILLAR_MTRL[m.name], light, spot=True)),
        background=255, min_safe=min_safe)


def test_spot_light_demo(matches_golden, frame):
    img = frame("spot_light_demo")
    matches_golden(img, "spot_light_demo", 2)
    spot_light_truth(img)
    # the headlight's disc: the origin at the screen centre, straight ahead (spot 1, A = 1):
    # 0.4 + N.L = 20/sqrt(2900) = 0.371 -> 0.771 * 255 = 197
    assert px(img, 400, 300) == (0, 0, 197)
    # falling off outward, nearly black in the corners; the sky stays white
    assert 85 <= px(img, 200, 450)[2] <= 110 and px(img, 5, 595)[2] < 20 and px(img, 795, 300)[2] < 35
    assert px(img, 400, 100) == (255, 255, 255)
    # the ball above the near pillar at the centre: lit from the eye, its middle white-green
    r, g, b = px(img, 441, 266)
    assert g == 255 and r > 150 and r == b


def test_spot_light_demo_key_g(frame):
    """G held for two frames of 0.2 s: the spot power rises by 25 dt a frame, to 26."""
    dinput.script.press(DIK_G)
    try:
        img = frame("spot_light_demo", "--frames", "2", "--dt", "0.2", "--size", "400x300")
    finally:
        dinput.script.clear()
    spot_light_truth(img, spot_power=26.0, min_safe=2500)


# ---------------------------------------------------------------- the teapot demos
TEAPOT_VALUES = dict(ambient=C(0, 0, 1, 1), diffuse=C(0, 0, 1, 1), spec=C(.8, .8, .8, 1), power=8.0)
WHITE_LIGHT = dict(ambient=C(.4, .4, .4, 1), diffuse=C(1, 1, 1, 1), spec=C(1, 1, 1, 1))


def teapot_truth(img, radius, height, terms, per_pixel=False):
    h, w = img.shape[:2]
    cam = Camera.on_circle(radius, height, 1.2 * np.pi, w, h)
    meshes = [Mesh("teapot", *d3dx_mesh("teapot"), np.eye(4))]
    L = C(0, 0, -1)
    if per_pixel:
        def expected(hits):
            return per_pixel_pixels(hits, meshes, lambda n, p: directional(
                p, normalize(n), cam.eye, L, TEAPOT_VALUES, WHITE_LIGHT, terms))
    else:
        def expected(hits):
            return per_vertex_pixels(hits, meshes, lambda m: directional(
                m.pos, m.nrm, cam.eye, L, TEAPOT_VALUES, WHITE_LIGHT, terms))
    return check_equations(img, cam, meshes, expected, background=0xEE, min_safe=700)


def teapot_mask(img):
    m = ~(img[..., :3] == 0xEE).all(-1)
    m[:STATS_BOX[1], :STATS_BOX[0]] = False
    return m


def test_diffuse_demo(matches_golden, frame):
    img = frame("diffuse_demo")
    matches_golden(img, "diffuse_demo", 2)
    teapot_truth(img, 10.0, 5.0, {"diffuse"})
    m = teapot_mask(img)
    # blue only, from black (no ambient) to saturated
    assert img[m][:, :2].max() == 0 and img[m][:, 2].min() == 0 and img[m][:, 2].max() == 255


def test_ambient_diffuse_demo(matches_golden, frame):
    img = frame("ambient_diffuse_demo")
    matches_golden(img, "ambient_diffuse_demo", 2)
    teapot_truth(img, 10.0, 5.0, {"ambient", "diffuse"})
    m = teapot_mask(img)
    assert img[m][:, :2].max() == 0 and img[m][:, 2].min() == 102
    # the same silhouette as the diffuse demo, 0.4 * 255 = 102 brighter where no vertex clamps
    # (each vertex's colour saturates before it is interpolated: a dim pixel next to a bright
    # vertex, at the lid's sharp edges, is lifted less)
    base = frame("diffuse_demo")
    assert (teapot_mask(base) == m).all()
    dim = m & (base[..., 2] <= 100)
    lift = img[dim][:, 2].astype(int) - base[dim][:, 2].astype(int)
    assert dim.sum() > 3000 and (np.abs(lift - 102) <= 1).mean() > 0.98 and lift.max() <= 103


def test_specular_demo(matches_golden, frame):
    img = frame("specular_demo")
    matches_golden(img, "specular_demo", 2)
    teapot_truth(img, 6.0, 3.0, {"ambient", "diffuse", "spec"})
    m = teapot_mask(img)
    assert img[m][:, 2].min() == 102
    # the highlight right of and below the centre of the body
    red = np.where(m, img[..., 0], 0)
    y, x = np.unravel_index(np.argmax(red), red.shape)
    assert 420 < x < 480 and 320 < y < 380 and red[y, x] > 150


def test_phong_demo(matches_golden, frame):
    img = frame("phong_demo")
    matches_golden(img, "phong_demo", 2)
    teapot_truth(img, 6.0, 3.0, {"ambient", "diffuse", "spec"}, per_pixel=True)
    # against the per-vertex specular demo: the same silhouette, a brighter peak, and the
    # same colours away from the highlight
    vertex = frame("specular_demo")
    m = teapot_mask(img)
    assert (teapot_mask(vertex) == m).all()
    assert img[..., 0][m].max() > vertex[..., 0][m].max()
    far = m & (vertex[..., 0] == 0) & (img[..., 0] == 0)
    assert np.abs(img[far][:, 2].astype(int) - vertex[far][:, 2]).mean() < 2


# ---------------------------------------------------------------- chapter 9
CUBE_CORNERS = C([-1, -1, -1], [-1, 1, -1], [1, 1, -1], [1, -1, -1], [-1, -1, 1], [-1, 1, 1], [1, 1, 1], [1, -1, 1])
CUBE_COLOURS = C([1, 1, 1], [0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 0], [0, 1, 1], [1, 0, 1])
CUBE_INDICES = [0, 1, 2, 0, 2, 3, 4, 6, 5, 4, 7, 6, 4, 5, 1, 4, 1, 0, 3, 2, 6, 3, 6, 7, 1, 5, 6, 1, 6, 2,
                4, 0, 3, 4, 3, 7]


def test_colored_cube_demo(matches_golden, frame):
    img = frame("colored_cube_demo")
    matches_golden(img, "colored_cube_demo", 2)
    h, w = img.shape[:2]
    cam = Camera.on_circle(10.0, 5.0, 1.2 * np.pi, w, h)
    cube = Mesh("cube", CUBE_CORNERS, np.zeros((8, 3)) + [0, 1, 0], CUBE_INDICES, np.eye(4))
    check_equations(img, cam, [cube], lambda hits: per_vertex_pixels(hits, [cube], lambda m: CUBE_COLOURS),
                    background=0xEE, min_safe=700)
    # the fixed-function port draws the same frame (without the GfxStats text)
    ff = frame("color_cube")
    m = np.ones(img.shape[:2], bool)
    m[:STATS_BOX[1], :STATS_BOX[0]] = False
    assert np.abs(ff[m][:, :3].astype(int) - img[m][:, :3]).max() <= 1


def test_colored_waves_demo(matches_golden, frame):
    """Wireframe lines carry their end vertices' colours: at each grid vertex that projects
    within 0.1 px of a pixel centre, with no other vertex within 4 px on screen, the pixel shows
    the band of |y| heightcolor.fx gives the vertex (y = the two waves in float64). A few are
    drawn over by lines of another part of the wave: 90 % must match."""
    img = frame("colored_waves_demo", "--frames", "2", "--dt", "0.75")
    matches_golden(img, "colored_waves_demo", 2, max_bad_fraction=0.002)
    h, w = img.shape[:2]
    t = 1.5                                           # gTime: dt added in each frame's updateScene
    grid = grid_mesh("waves", 100, 100, 0.5, 0.5)
    x, z = grid.pos[:, 0], grid.pos[:, 2]
    d = np.sqrt(x * x + z * z)
    y = 0.8 * np.sin(1.0 * d - t * 1.0 + 0.0) + 0.2 * np.sin(8.0 * d - t * 8.0 + 1.0)
    bands = np.array([[0, 0, 0], [0, 0, 255], [0, 255, 0], [255, 0, 0], [255, 255, 0]])
    edges = [0.2, 0.5, 0.8, 1.0]
    band = np.searchsorted(edges, np.abs(y), side="left")
    clear = np.abs(np.abs(y)[:, None] - np.array(edges)).min(1) > 1e-4    # float32 may pick either side
    cam = Camera.on_circle(25.0, 15.0, 1.2 * np.pi, w, h)
    scr, vz = cam.screen(np.stack([x, y, z], -1))
    sx, sy = np.round(scr[:, 0]).astype(int), np.round(scr[:, 1]).astype(int)
    near = (np.abs(scr - np.round(scr)) < 0.1).all(1) & (vz > 1)
    inside = (sx >= 0) & (sx < w) & (sy >= 0) & (sy < h) & ~((sx < STATS_BOX[0]) & (sy < STATS_BOX[1]))
    sel = [k for k in np.nonzero(near & clear & inside)[0]
           if (np.abs(scr - scr[k]).max(1) < 4).sum() == 1]
    assert len(sel) > 50, len(sel)
    got = img[sy[sel], sx[sel], :3].astype(int)
    match = np.abs(got - bands[band[sel]]).max(1) <= 12
    assert match.mean() >= 0.9, match.mean()
    # black, blue, green and red vertices among them (yellow, |y| > 1, is rare)
    assert set(band[sel][match]) >= {0, 1, 2, 3}
