"""The lighting samples' frames: golden images plus probes of what a person checks at a glance
(book 1, chapter 5, and the lecture's point-light grid; README.md's samples table).

Every expected value below was worked out by hand from the lighting equations
(docs/behaviour.md §3.3) and the cameras; the arithmetic is in the comments. Pixel positions
come from projecting chosen surface points; colours are round(255 * sat(...)). Probes sit where
every vertex around the point gives the same clamped value (so Gouraud interpolation cannot
move it), or carry a tolerance that says why.
"""

import numpy as np
import pytest



def px(img, x, y):
    return tuple(int(c) for c in img[y, x, :3])


def colours(img):
    """The set of RGB colours in a frame."""
    c = img[..., :3].astype(np.uint32)
    packed = np.unique((c[..., 0] << 16) | (c[..., 1] << 8) | c[..., 2])
    return {(int(v >> 16), int(v >> 8 & 255), int(v & 255)) for v in packed}


def near(img, x, y, expected, tol):
    got = np.array(px(img, x, y))
    assert np.abs(got - np.array(expected)).max() <= tol, "(%d, %d) is %s, expected %s +- %d" % (
        x, y, tuple(got), expected, tol)


# ------------------------------------------------------------------ LitPyramid (book 1, ch. 5)
def test_lit_pyramid(matches_golden, sample):
    img = sample("lit_pyramid")          # 2 frames, dt 0.6: the last one at y = 0.6 rad
    matches_golden(img, "lit_pyramid", 2)
    # RotationY(0.6): c = cos 0.6 = 0.82534, s = sin 0.6 = 0.56464; L = -Direction = (-1, 0, 0).
    # Front face normal (0, .707, -.707), renormalized, becomes (-s/sqrt2, 1/sqrt2, -c/sqrt2)
    # = (-0.39926, 0.70711, -0.58361): N.L = 0.39926, ambient 0.6 + diffuse 0.39926 = 0.99926,
    # plus specular 0.3 (N.H)^5 (at the apex H = norm(L + (0,0,-1)), N.H = 0.695, 0.3*0.162 =
    # 0.049) > 1: pure white.
    assert px(img, 300, 240) == (255, 255, 255)
    assert px(img, 250, 240) == (255, 255, 255) and px(img, 330, 280) == (255, 255, 255)
    # Right face normal (.707c, .707, -.707s) = (0.58361, 0.70711, -0.39926): N.L < 0, ambient
    # only, no specular: 0.6 * 255 = 153.
    assert px(img, 380, 230) == (153, 153, 153) and px(img, 400, 240) == (153, 153, 153)
    # apex (320,160): the projected apex is (320, 160.0); above it and the corners are black
    assert px(img, 320, 150) == (0, 0, 0)
    for x, y in ((5, 5), (634, 5), (5, 474), (634, 474)):
        assert px(img, x, y) == (0, 0, 0)
    # only the two faces' colours appear
    assert colours(img) == {(0, 0, 0), (153, 153, 153), (255, 255, 255)}


def test_lit_pyramid_edge_on(sample):
    img = sample("lit_pyramid", "--frames", "1")   # y = 0
    # At y = 0 the side faces are edge-on and the back face is culled; the front face normal
    # (0, .707, -.707) has N.L = 0 -> ambient 0.6 only (specular needs N.L > 0): grey 153.
    assert colours(img) == {(0, 0, 0), (153, 153, 153)}
    assert px(img, 320, 220) == (153, 153, 153)


# ---------------------------------------- the four shapes (book 1, ch. 5: directional and point light)
# Camera: eye E = (0, 5, -7) looking at the origin: f = (0, -0.58124, 0.81373), r = (1, 0, 0),
# u = (0, 0.81373, 0.58124); fov pi/4 at 640x480: 320 * xScale = 240 * yScale = 579.41 px.
# A point p projects to x = 320 + 579.41 (d.r)/(d.f), y = 240 - 579.41 (d.u)/(d.f), d = p - E.
#   sphere point (-0.8, -2, -0.6) (normal (-0.8, 0, -0.6)): d.f = 9.2766 -> (270, 363)
#   sphere point ( 0.8, -2, -0.6) (normal ( 0.8, 0, -0.6)): (370, 363)
#   sphere point (0, -2, -1) (normal (0, 0, -1)): d.f = 8.9511, d.u = -2.2087 -> (320, 383)
#   sphere top, normals within 18 deg of +y: column 320 from y = 291 to 307
#   cylinder cap centre (3, 0, -1) (normal (0, 0, -1)): d.f = 7.7886 -> (543, 283)
#   cylinder side (2.5, 0, 0) (normal (-1, 0, 0)): d.f = 8.6023 -> (488, 240)
#   cylinder side (3.4045, 0.294, 0) (normal (0.809, 0.588, 0)): d.f = 8.4314 -> (554, 224)
#   torus front (-3, 1, -0.5) (normal (0, 0, -1)): d.f = 7.6142 -> (92, 200)
#   torus outer left (-4.25, 0, -0.433) (normal (-0.5, 0, -0.866)): (22, 258)
#   torus right tube (-1.646, 0, -0.354) (normal (0.707, 0, -0.707)): (205, 254)
#   torus hole wall (-3.5, 0, 0) (normal (1, 0, 0), seen through the hole): (84, 240)
# Slices are 18 deg apart (stacks 9 deg on the sphere); each probe's neighbours were checked
# to clamp to the same value.

def _teapot_halves(img):
    """(mean x, mean y) of the teapot's saturated pixels and of its 60 % pixels."""
    box = img[40:190, 200:460, :3].astype(int)
    ys, xs = np.nonzero((box[..., 0] == 255) & (box[..., 1] == 0))
    ys2, xs2 = np.nonzero((box[..., 0] == 153) & (box[..., 1] == 0))
    assert len(xs) > 100 and len(xs2) > 100
    return (xs.mean(), ys.mean()), (xs2.mean(), ys2.mean())


def test_directional_light(matches_golden, sample):
    img = sample("directional_light")
    matches_golden(img, "directional_light", 2)
    # L = -norm(1, 0, 0.25) = (-0.97014, 0, -0.24254); ambient 0.6, diffuse 1, no specular.
    # sphere left (-0.8, 0, -0.6): N.L = 0.77611 + 0.14552 = 0.922 -> 1.52, saturated
    assert px(img, 270, 363) == (0, 0, 255)
    # sphere right (0.8, 0, -0.6): N.L = -0.776 + 0.146 < 0 -> 0.6 * 255 = 153
    assert px(img, 370, 363) == (0, 0, 153)
    # cylinder (yellow): left side (-1, 0, 0): N.L = 0.970 -> saturated; side (0.809, 0.588, 0):
    # N.L = -0.785 -> 153; the flat near cap (0, 0, -1): N.L = 0.24254 -> 0.84254 * 255 = 214.85
    assert px(img, 488, 240) == (255, 255, 0)
    assert px(img, 554, 224) == (153, 153, 0)
    assert px(img, 543, 283) == (215, 215, 0)
    # torus (green): outer left (-0.5, 0, -0.866): N.L = 0.485 + 0.210 = 0.695 -> saturated;
    # right tube (0.707, 0, -0.707): N.L = -0.686 + 0.171 < 0 -> 153; front face (0, 0, -1):
    # 214.85, its tube neighbours (0, +-0.309, -0.951) give 0.6 + 0.2307 -> 211.8, so 212..215
    assert px(img, 22, 258) == (0, 255, 0)
    assert px(img, 205, 254) == (0, 153, 0)
    near(img, 92, 200, (0, 213, 0), 3)
    # hole wall (1, 0, 0): N.L = -0.970 -> 153
    assert px(img, 84, 240) == (0, 153, 0)
    # teapot: its saturated side is the left one (the light comes from -x)
    (sx, _), (dx, _) = _teapot_halves(img)
    assert sx + 30 < dx
    # no highlights: specular is off, so no pixel mixes in a third channel
    assert (img[..., :3].min(-1) == 0).all()
    for x, y in ((5, 5), (634, 5), (5, 474), (634, 474), (320, 240)):
        assert px(img, x, y) == (0, 0, 0)


def test_point_light(matches_golden, sample):
    img = sample("point_light")
    matches_golden(img, "point_light", 2)
    # Light at the origin, ambient 0.6, attenuation 1: L = norm(-p), 153 wherever N.L <= 0.
    # sphere top (0, 1, 0) at (0, -1, 0): N.L = 1; 9 deg toward the camera N.L = 0.952, 18 deg
    # 0.825: all saturated over column 320, y 291..307
    assert px(img, 320, 300) == (0, 0, 255)
    # sphere front (0, 0, -1) at (0, -2, -1): L = (0, 2, 1)/2.236, N.L = -0.447 -> 153
    assert px(img, 320, 383) == (0, 0, 153)
    # cylinder: left side (-1, 0, 0) at (2.5, 0, 0): N.L = 1 -> saturated; side (0.809, 0.588, 0)
    # at (3.4045, 0.294, 0): N.L < 0 -> 153; near cap (0, 0, -1) at z = -1: L has z = +1/|p|,
    # N.L < 0 -> 153 (it was 215 under the directional light)
    assert px(img, 488, 240) == (255, 255, 0)
    assert px(img, 554, 224) == (153, 153, 0)
    assert px(img, 543, 283) == (153, 153, 0)
    # torus: the hole wall (1, 0, 0) at (-3.5, 0, 0) faces the light: N.L = 1 (tube and ring
    # neighbours 0.936, 0.964) -> saturated; the front (0, 0, -1) at (-3, 1, -0.5):
    # L = (3, -1, 0.5)/3.2016, N.L = -0.156 -> 153; the outer left (-0.5, 0, -0.866) at
    # (-4.25, 0, -0.433): N.L < 0 -> 153
    assert px(img, 84, 240) == (0, 255, 0)
    assert px(img, 92, 200) == (0, 153, 0)
    assert px(img, 22, 258) == (0, 153, 0)
    # teapot: lit on its underside. The light is 2 below its centre: a body normal tilted
    # down by a from the horizontal, at radius ~1.5, has N.L > 0 only for tan a > 1.5/2 (a > 37
    # deg), and faces the eye (E - p ~ (0, 3, -5.5)) only for tan a < 1.83 (a < 61 deg). So down
    # column 320 the body is flat 153 and only a band along its bottom edge is lit.
    assert (img[80:171, 320, 0] == 153).all() and (img[80:171, 320, 1:3] == 0).all()
    assert img[175:191, 320, 0].max() > 180
    assert (img[..., :3].min(-1) == 0).all()
    for x, y in ((5, 5), (634, 5), (5, 474), (634, 474), (320, 240)):
        assert px(img, x, y) == (0, 0, 0)


# ------------------------------------------------------------------ SpotLight (book 1, ch. 5)
def test_spot_light(matches_golden, sample):
    img = sample("spot_light")
    matches_golden(img, "spot_light", 2)
    # The light sits at the eye (0, 0, -5) and points down +z, so a surface point seen at pixel
    # distance rho from (320, 240) is at angle atan(rho / 240) from the spot axis (fov pi/2:
    # 240 px per unit tangent both ways). cos(Phi/2) = cos 0.45 = 0.90045, cos(Theta/2) =
    # cos 0.2 = 0.98007; the outer cone is a circle of 240 * tan 0.45 = 116 px. Allowing one
    # triangle of Gouraud spill (about 20 px), everything beyond 140 px is pure black: ambient 0.
    h, w = img.shape[:2]
    yy, xx = np.mgrid[0:h, 0:w]
    outside = np.hypot(xx + 0.5 - 320, yy + 0.5 - 240) > 140
    assert img[..., :3][outside].max() == 0
    # the upright cylinder: its nearest visible point is 26.0 deg off the axis (> 25.8): black
    assert img[200:281, 445:500, :3].max() == 0
    # sphere centre ray (320, 336): rho = 96, cos = 240/258.5 = 0.92848, spot = (0.92848 -
    # 0.90045)/0.07962 = 0.352; the ray passes through the centre (0, -2, 0), so N = -ray = L,
    # N.L = 1 and N.H = 1 (H = L, the eye is the light): diffuse 0.352 + specular
    # 0.6 * 0.352 = 0.211 (BLUE_MTRL's specular is blue) = 0.563 -> 144. The specular's power 20
    # falls fast between vertices 9 deg apart: +-8.
    near(img, 320, 336, (0, 0, 144), 8)
    # (320, 300): rho 60, ray (0, -0.25, 1) hits the sphere at t = 4.511, p = (0, -1.128,
    # -0.489), N = (0, 0.872, -0.489), L = (0, 0.2426, -0.9701): N.L = 0.686; spot
    # (0.9701 - 0.90045)/0.07962 = 0.875: 0.600 (+ 0.6*0.875*0.686^20 = 0.0003) -> 153; the spot
    # factor is clamped and not linear across a triangle: +-15
    near(img, 320, 300, (0, 0, 153), 15)
    # sphere lit on its upper edge: (320, 380) is 140 px out -> black
    assert px(img, 320, 381) == (0, 0, 0)
    # torus inner edge (240, 240): rho 80, cos 0.94868, spot 0.606; the ray (-1/3, 0, 1) meets
    # the right tube (centre (-2, 0, 0), r 0.5, in the y = 0 plane) at t = 4.7326,
    # p = (-1.5775, 0, -0.2674), N = (0.845, 0, -0.535), L = (0.3162, 0, -0.9487): N.L = 0.775
    # -> 0.606 * 0.775 = 0.469 (+ spec 0.002) -> 120; coarse 18 deg tube: +-15
    near(img, 240, 240, (0, 120, 0), 15)
    # teapot: its lower edge is lit, its top (rho >= 145) black
    assert img[150:181, 310:331, 0].max() > 100
    assert img[40:96, 200:460, :3].max() == 0
    # specular colours are the materials' own, so nothing turns white
    assert (img[..., :3].min(-1) == 0).all()


# ------------------------------------------- point-light grid (the lecture's Point Light Demo)
# Camera: E = (50 cos 1.2pi, 20, 50 sin 1.2pi) = (-40.4508, 20, -29.3893), looking at the
# origin: f = (0.751148, -0.371391, 0.545745), r = (0.587785, 0, -0.809017),
# u = (0.300462, 0.928472, 0.218298); yScale = cot(pi/8) = 2.414214, xScale = 1.810660.
# A pixel (x, y) looks along f + r*ndcx/xScale + u*ndcy/yScale, ndcx = (x+.5)/400 - 1,
# ndcy = 1 - (y+.5)/300; it meets the grid (y = 0) at t = 20/|dir.y|.
# Light (0, 3, 0), attenuation 1, ambient 0.4: grid blue = 0.4 + N.L, N.L = 3/sqrt(9 + r^2);
# specular (white, power 16) adds (N.H)^16 to every channel, H = norm(L + V).
def _grid_half(img, ox, phong):
    P = lambda x, y: px(img, ox + x, y)  # noqa: E731
    # (400, 300) looks at the origin: L = (0, 1, 0), V = norm(-E) = (-0.75115, 0.37139,
    # -0.54574), |L + V| = 1.65613, N.H = 0.82807, ^16 = 0.04886 -> 12.46 per pixel. Per vertex
    # the origin lies on the diagonal of the cell (+-0.5, +-0.5): vertex (-0.5, 0, -0.5) has
    # N.H = 0.8873 -> 0.1476, vertex (0.5, 0, 0.5) N.H = 0.7568 -> 0.0116; the mean 0.0796 -> 20.3.
    # Blue: 0.4 + 1 saturates.
    near(img, ox + 400, 300, (12, 12, 255) if phong else (20, 20, 255), 2)
    # (400, 337) hits p = (-5.378, 0, -3.907), 0.1 from the mirror point (-5.276, 0, -3.833)
    # where N.H = 1: white (per vertex the neighbouring vertices are a little lower)
    r, g, b = P(400, 337)
    assert b == 255 and r == g and r >= (252 if phong else 230)
    # bottom centre (400, 585): t = 27.123, p = (-23.290, 0, -16.921), |p - light| = 28.943:
    # N.L = 0.10365; L = (0.80469, 0.10365, 0.58463), V = (-0.58863, 0.68601, -0.42766),
    # N.H = 0.78966/0.83360 = 0.94729, ^16 = 0.4205 -> 107.2: the Blinn glare reaches the
    # bottom edge. Blue = 0.4 + 0.10365 + 0.4205 = 0.9241 -> 235.7.
    near(img, ox + 400, 585, (107, 107, 236), 3)
    # bottom corners: (10, 590) hits (-31.993, 0, -5.370), r^2 = 1052.4, N.L = 3/32.579 =
    # 0.09208 -> 0.49208 * 255 = 125.5; N.H = 0.60946, ^16 = 0.0004 -> 0. (790, 590) hits
    # (-14.972, 0, -28.798): r^2 = 1053.5, the same 125.5
    near(img, ox + 10, 590, (0, 0, 125), 1)
    near(img, ox + 790, 590, (0, 0, 125), 1)
    # white sky band: the far grid corner (49.5, 0, 49.5) projects to (333, 142)
    for x, y in ((400, 100), (333, 135), (20, 20), (780, 20)):
        assert P(x, y) == (255, 255, 255)
    # near row (x = -10) shows its outer side: the cylinder at (-10, 3, -20) projects to
    # (617, 397); its camera-facing normal (-0.955, 0, -0.295) has N.L = -0.454 - 0.260 < 0:
    # ambient only, 0.4 * 255 = 102, no specular. Its ball (-10, 7.5, -20) at (629, 309):
    # normal (-0.890, 0.365, -0.274) toward the eye, L = (0.463, -0.207, 0.862): N.L < 0.
    assert P(617, 397) == (102, 0, 0)
    assert P(629, 309) == (0, 102, 0)
    # far row (x = +10) shows its aisle side: the cylinder at (10, 3, 0) projects to (471, 230);
    # its eye-facing normal (-0.864, 0, -0.503) at (9.136, 3, -0.503): L = (-0.9985, 0, 0.055),
    # N.L = 0.835 -> red saturates; V = (-0.8285, 0.2840, -0.4827), N.H = 0.945, ^8 = 0.636 ->
    # green = blue = 162 at that normal; the pixel's own normal is a few degrees off: 120..200
    r, g, b = P(471, 230)
    assert r == 255 and g == b and 120 <= g <= 200
    # the two rows, lower right (near) to upper left (far): cylinder and ball centres
    for x, y in ((440, 344), (306, 304), (200, 272), (115, 247),      # x = -10, z = -10..20
                 (724, 279), (585, 252), (376, 212), (226, 183)):     # x = +10, z = -20..30
        c = P(x, y)
        assert c[0] >= 100 and c[1] == c[2] and c[0] > c[1], (x, y, c)
    for x, y in ((442, 266), (302, 234), (194, 209),                  # balls, x = -10
                 (735, 215), (590, 194), (375, 163)):                 # balls, x = +10
        c = P(x, y)
        assert c[1] >= 100 and c[0] == c[2] and c[1] > c[0], (x, y, c)


def test_point_light_grid(matches_golden, sample):
    img = sample("point_light_grid")    # --shade both: Gouraud left, Phong right
    assert img.shape[:2] == (600, 1600)
    matches_golden(img, "point_light_grid", 2)
    _grid_half(img, 0, phong=False)
    _grid_half(img, 800, phong=True)
    # the halves agree where no specular shows and differ in the highlights
    assert px(img, 617, 397) == px(img, 1417, 397)
    diff = np.abs(img[:, :800, :3].astype(int) - img[:, 800:, :3].astype(int)).max(-1)
    assert diff.max() > 40 and (diff > 8).mean() < 0.05
