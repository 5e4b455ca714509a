"""Book 1, chapter 8 (stenciling): the stencil mirror and the planar shadow, golden images and
probes worked out from the scene (README.md's samples table says what a correct frame shows)."""
import math

import numpy as np

from d3d9emu import D3DRS_STENCILENABLE, samples


def screen_x(p, angle):
    """Column of world point p for the samples' orbit camera (radius 20, height 3, looking at
    the origin; D3DXMatrixLookAtLH and PerspectiveFovLH(pi/4, 4/3) written out)."""
    eye = np.array([math.cos(angle) * 20.0, 3.0, math.sin(angle) * 20.0])
    z = -eye / np.linalg.norm(eye)
    x = np.cross([0.0, 1.0, 0.0], z)
    x /= np.linalg.norm(x)
    d = np.asarray(p, float) - eye
    cx, cz = d @ x, d @ z
    return (1.0 + cx / cz / math.tan(math.pi / 8) / (4.0 / 3.0)) * 320.0


ANGLE = 1.5 * math.pi - 0.5 * 0.8          # A held through one frame of 0.8 s


def yellow(img):
    return (img[..., 0] > 200) & (img[..., 1] > 200) & (img[..., 2] < 80)


def test_stencil_mirror(matches_golden, sample):
    img = sample("stencil_mirror")
    matches_golden(img, "stencil_mirror", 2, max_bad_fraction=0.0005)
    edge = screen_x((-2.5, 3.0, 0.0), ANGLE)                 # the mirror's left edge, about 249
    assert 240 < edge < 258
    e = int(round(edge))
    rows = slice(130, 175)                                   # the reflected teapot's rows
    y = yellow(img[rows])
    # the reflection is drawn inside the mirror only: nothing yellow just left of its edge,
    # the reflected body right of it
    assert not y[:, e - 30:e - 1].any()
    assert y[:, e + 1:e + 30].sum() > 200
    # the real teapot, right of centre, whole
    assert y[:, 380:520].sum() > 2000
    assert tuple(img[50, 20, :3]) == (0, 0, 0) and tuple(img[250, 300, :3]) == (255, 255, 255)


def test_planar_shadow(matches_golden, sample):
    img = sample("planar_shadow")
    matches_golden(img, "planar_shadow", 2, max_bad_fraction=0.0005)
    rgb = img[..., :3].astype(int)
    grey = (rgb[..., 0] == rgb[..., 1]) & (rgb[..., 1] == rgb[..., 2]) & (rgb[..., 0] > 0) & (rgb[..., 0] < 255)
    # one shade only: white blended half with black (0.5 * 255 rounds to 128), never twice
    assert set(np.unique(rgb[grey][:, 0])) == {128}
    assert grey.sum() > 800
    # the shadow lies on the floor where the light puts the teapot's centre: (0, 3, -7.5) moved
    # along (0.707, -0.707, 0.707) down to y = 0 is (3, 0, -4.5)
    ys, xs = np.nonzero(grey)
    assert abs(np.median(xs) - screen_x((3.0, 0.0, -4.5), ANGLE)) < 25


def test_planar_shadow_needs_the_stencil():
    """Without the stencil test the flattened teapot's overlapping triangles darken some floor
    pixels twice (to 64): the sample's STENCILPASS INCR / EQUAL 0 is what keeps one shade."""
    m = samples.load("planar_shadow")
    shadow = m.RenderShadow

    def without_stencil():
        real = m.Device.SetRenderState
        m.Device.SetRenderState = lambda s, v: real(s, 0 if s == D3DRS_STENCILENABLE else v)
        try:
            shadow()
        finally:
            m.Device.SetRenderState = real
    m.RenderShadow = without_stencil
    rgb = m.main(["--out", ""])[..., :3].astype(int)
    grey = (rgb[..., 0] == rgb[..., 1]) & (rgb[..., 1] == rgb[..., 2]) & (rgb[..., 0] > 0) & (rgb[..., 0] < 255)
    assert set(np.unique(rgb[grey][:, 0])) == {64, 128}
