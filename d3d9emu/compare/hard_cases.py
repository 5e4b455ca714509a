"""The hard cases and random scenes of the HAL-against-REF comparison (d3d9emu.compare).

``HARD_CASES`` maps a name to a function building a small ``Scene`` (64x64 unless noted) that
stresses one thing: slivers, sub-pixel triangles, vertices on pixel centres, huge coordinates,
the near plane and w close to 0, NaN and Inf, depth precision, extreme projections,
watertightness, lighting corner cases... ``random_scene(seed)`` builds a random scene (random
geometry, states, lights and materials) from a seed, reproducibly.

The matrix helpers below follow the D3DX formulas of docs/behaviour.md §1.2 in float32.
"""
import math

import numpy as np

from .._ffi import lib
from ..types import D3DLIGHT9, D3DMATERIAL9, D3DVIEWPORT9, RECT
from .scene import Draw, Scene

# ------------------------------------------------------------------------------------ helpers
TL = np.dtype([("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("rhw", "<f4"), ("color", "<u4")])
TL_FVF = lib.D3DFVF_XYZRHW | lib.D3DFVF_DIFFUSE
XYZC = np.dtype([("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("color", "<u4")])
XYZC_FVF = lib.D3DFVF_XYZ | lib.D3DFVF_DIFFUSE
XYZN = np.dtype([("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("nx", "<f4"), ("ny", "<f4"), ("nz", "<f4")])
XYZN_FVF = lib.D3DFVF_XYZ | lib.D3DFVF_NORMAL
XYZNCS = np.dtype([("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("nx", "<f4"), ("ny", "<f4"), ("nz", "<f4"),
                   ("color", "<u4"), ("spec", "<u4")])
XYZNCS_FVF = lib.D3DFVF_XYZ | lib.D3DFVF_NORMAL | lib.D3DFVF_DIFFUSE | lib.D3DFVF_SPECULAR
XYZPC = np.dtype([("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("psize", "<f4"), ("color", "<u4")])
XYZPC_FVF = lib.D3DFVF_XYZ | lib.D3DFVF_PSIZE | lib.D3DFVF_DIFFUSE


def records(dtype, rows):
    return np.array([tuple(r) for r in rows], dtype)


def rs(state, value):
    return ("SetRenderState", state, value)


def transform(which, m):
    return ("SetTransform", which, np.asarray(m, np.float32))


def identity():
    return np.eye(4, dtype=np.float32)


def translation(x, y, z):
    m = identity()
    m[3, :3] = (x, y, z)
    return m


def scaling(x, y, z):
    return np.diag(np.array([x, y, z, 1.0], np.float32))


def rotation_y(a):
    m = identity()
    c, s = np.float32(math.cos(a)), np.float32(math.sin(a))
    m[0, 0], m[0, 2], m[2, 0], m[2, 2] = c, -s, s, c
    return m


def rotation_x(a):
    m = identity()
    c, s = np.float32(math.cos(a)), np.float32(math.sin(a))
    m[1, 1], m[1, 2], m[2, 1], m[2, 2] = c, s, -s, c
    return m


def perspective_fov_lh(fovy, aspect, zn, zf):
    ys = np.float32(1.0) / np.float32(math.tan(fovy / 2.0))
    m = np.zeros((4, 4), np.float32)
    m[0, 0], m[1, 1] = ys / np.float32(aspect), ys
    m[2, 2] = np.float32(zf) / (np.float32(zf) - np.float32(zn))
    m[2, 3] = 1.0
    m[3, 2] = np.float32(zn) * np.float32(zf) / (np.float32(zn) - np.float32(zf))
    return m


def look_at_lh(eye, at, up):
    eye, at, up = (np.asarray(v, np.float32) for v in (eye, at, up))

    def norm(v):
        n = np.float32(np.sqrt(np.dot(v, v)))
        return v / n if n else v
    z = norm(at - eye)
    x = norm(np.cross(up, z).astype(np.float32))
    y = np.cross(z, x).astype(np.float32)
    m = identity()
    m[:3, 0], m[:3, 1], m[:3, 2] = x, y, z
    m[3, :3] = (-np.dot(x, eye), -np.dot(y, eye), -np.dot(z, eye))
    return m


def camera(eye=(0.0, 0.0, -5.0), at=(0.0, 0.0, 0.0), fovy=math.pi / 4, zn=1.0, zf=1000.0, aspect=1.0):
    """Calls setting a look-at view and a perspective projection."""
    return [transform(lib.D3DTS_VIEW, look_at_lh(eye, at, (0, 1, 0))),
            transform(lib.D3DTS_PROJECTION, perspective_fov_lh(fovy, aspect, zn, zf))]


def light(kind, diffuse=(1, 1, 1, 1), specular=(0, 0, 0, 0), ambient=(0, 0, 0, 0), position=(0, 0, 0),
          direction=(0, 0, 1), range_=1000.0, falloff=1.0, att=(1.0, 0.0, 0.0), theta=0.0, phi=0.0):
    l = D3DLIGHT9()
    l.Type = kind
    l.Diffuse, l.Specular, l.Ambient = tuple(diffuse), tuple(specular), tuple(ambient)
    l.Position, l.Direction = tuple(position), tuple(direction)
    l.Range, l.Falloff = range_, falloff
    l.Attenuation0, l.Attenuation1, l.Attenuation2 = att
    l.Theta, l.Phi = theta, phi
    return l


def material(diffuse=(1, 1, 1, 1), ambient=(0, 0, 0, 0), specular=(0, 0, 0, 0), emissive=(0, 0, 0, 0), power=0.0):
    m = D3DMATERIAL9()
    m.Diffuse, m.Ambient, m.Specular, m.Emissive = tuple(diffuse), tuple(ambient), tuple(specular), tuple(emissive)
    m.Power = power
    return m


def lights_calls(lights):
    """SetLight + LightEnable for each light (index = position in the list)."""
    out = []
    for i, l in enumerate(lights):
        out += [("SetLight", i, l), ("LightEnable", i, True)]
    return out


def argb(r, g, b, a=255):
    return ((int(a) & 255) << 24) | ((int(r) & 255) << 16) | ((int(g) & 255) << 8) | (int(b) & 255)


def random_colors(rng, n):
    c = rng.integers(0, 256, size=(n, 4))
    return [argb(*row) for row in c]


def grid_mesh(n, size=2.0, z=0.0, jitter=0.0, rng=None):
    """An (n+1) x (n+1) vertex grid in the xy plane over [-size/2, size/2]^2 (jittered inside,
    so edges are shared exactly: no T-junctions) and its indexed triangle list (clockwise
    seen from -z)."""
    t = np.linspace(-size / 2, size / 2, n + 1)
    xs, ys = np.meshgrid(t, t[::-1])
    if jitter and rng is not None:
        inner = np.zeros_like(xs, bool)
        inner[1:-1, 1:-1] = True
        step = size / n
        xs = xs + np.where(inner, rng.uniform(-jitter, jitter, xs.shape) * step, 0.0)
        ys = ys + np.where(inner, rng.uniform(-jitter, jitter, ys.shape) * step, 0.0)
    idx = []
    for r in range(n):
        for c in range(n):
            a, b = r * (n + 1) + c, r * (n + 1) + c + 1
            d, e = a + n + 1, b + n + 1
            if (r + c) % 2:
                idx += [a, b, e, a, e, d]
            else:
                idx += [a, b, d, b, e, d]
    return xs.ravel(), ys.ravel(), np.full(xs.size, z), np.array(idx, np.uint16)


# ------------------------------------------------------------------------------------ registry
HARD_CASES = {}


def hard(fn):
    HARD_CASES[fn.__name__] = (fn, (fn.__doc__ or "").strip().split("\n")[0])
    return fn


def hard_case(name):
    return HARD_CASES[name][0]()


def tl_triangles(tris, colors=None, calls=(), primitive=lib.D3DPT_TRIANGLELIST):
    """A pre-transformed draw from a list of (x, y, z, rhw) corners."""
    flat = [v for tri in tris for v in tri] if primitive == lib.D3DPT_TRIANGLELIST else list(tris)
    if colors is None:
        colors = [argb(40 + (37 * i) % 200, 60 + (91 * i) % 190, 80 + (53 * i) % 170) for i in range(len(flat))]
    vs = records(TL, [(x, y, z, w, c) for (x, y, z, w), c in zip(flat, colors)])
    count = len(flat) // 3 if primitive == lib.D3DPT_TRIANGLELIST else len(flat) - 2
    return Draw(primitive, count, vs, TL_FVF, calls=list(calls))


NO_CULL = rs(lib.D3DRS_CULLMODE, lib.D3DCULL_NONE)


# ------------------------------------------------------------------------------------ rasterization
@hard
def docs_fill_rule():
    """The D3D9 docs' top-left example: two triangles sharing a diagonal, 15 + 10 pixels."""
    tris = [[(0, 0, .5, 1), (5, 0, .5, 1), (5, 5, .5, 1)], [(0, 5, .5, 1), (0, 0, .5, 1), (5, 5, .5, 1)]]
    return Scene("docs_fill_rule", [tl_triangles(tris, [0xFFFF0000] * 3 + [0xFF00FF00] * 3)], 8, 8)


@hard
def slivers():
    """Slivers of area below 1e-3 px^2: random long ones, short ones from pixel centres that snap
    one sub-pixel unit thick (the fill rule decides), and nearly collinear 3D ones."""
    rng = np.random.default_rng(11)
    tris = []
    for k in range(60):                                    # long: 0.5 |ab| h < 1e-3
        a = rng.uniform(-4, 68, 2)
        b = a + rng.uniform(-40, 40, 2)
        length = float(np.hypot(*(b - a)))
        h = rng.uniform(0.0, 2e-3 / max(length, 1e-3))
        nrm = np.array([-(b - a)[1], (b - a)[0]]) / max(length, 1e-9)
        c = a + rng.uniform(0.1, 0.9) * (b - a) + h * nrm
        z = rng.uniform(0.1, 0.9)
        tris.append([(a[0], a[1], z, 1.0), (b[0], b[1], z, 1.0), (c[0], c[1], z, 1.0)])
    dirs = [(1, 0), (0, 1), (-1, 0), (0, -1), (1, 1), (-1, 1), (1, -1), (-1, -1), (2, 1), (1, -2)]
    for k in range(80):                                    # short, through a pixel centre
        p = rng.integers(2, 62, 2).astype(float)
        d = np.array(dirs[k % len(dirs)], float)
        d = d / np.hypot(*d) * rng.uniform(0.2, 0.5)
        side = 1.0 if k % 2 else -1.0
        off = side * np.array([-d[1], d[0]]) / np.hypot(*d) * (0.6 / 256.0)
        a, b = p - 0.5 * d, p + 0.5 * d                   # the centre p is on the edge a-b
        c = p + off                                       # area <= 0.5 * 0.5 * 0.0024 < 1e-3
        tris.append([(a[0], a[1], 0.5, 1.0), (b[0], b[1], 0.5, 1.0), (c[0], c[1], 0.5, 1.0)])
    xs = []                                                # 3D: the third corner 1e-5 off the line
    for k in range(30):
        p = rng.uniform(-1.5, 1.5, 3)
        q = p + rng.uniform(-1.5, 1.5, 3)
        r = p + rng.uniform(0.2, 0.8) * (q - p) + rng.uniform(-1e-5, 1e-5, 3)
        for v in (p, q, r):
            xs.append((v[0], v[1], v[2], argb(*rng.integers(0, 256, 3))))
    d2 = Draw(lib.D3DPT_TRIANGLELIST, 30, records(XYZC, xs), XYZC_FVF,
              calls=[NO_CULL, rs(lib.D3DRS_LIGHTING, 0)] + camera())
    return Scene("slivers", [tl_triangles(tris, calls=[NO_CULL]), d2])


@hard
def subpixel_triangles():
    """Triangles smaller than a pixel, some holding a pixel centre, both windings."""
    rng = np.random.default_rng(12)
    tris = []
    for k in range(200):
        c = rng.uniform(0, 63, 2)
        if k % 2:
            c = np.round(c) + rng.uniform(-0.3, 0.3, 2)    # near a pixel centre
        pts = c + rng.uniform(-0.5, 0.5, (3, 2)) * rng.uniform(0.05, 1.0)
        if k % 4 == 3:
            pts[0] = np.round(pts[0])                      # a corner exactly on a pixel centre
        tris.append([(p[0], p[1], 0.5, 1.0) for p in pts])
    for k in range(64):                                    # an edge exactly through a centre
        c = np.array([4 + 8 * (k % 8), 4 + 8 * (k // 8)], float)
        ang = k * 0.7
        d = np.array([math.cos(ang), math.sin(ang)]) * 0.4
        e = np.array([-d[1], d[0]]) * rng.uniform(0.2, 1.0)
        tris.append([(*(c - d), 0.5, 1.0), (*(c + d), 0.5, 1.0), (*(c + 0.3 * d + e), 0.5, 1.0)])
    return Scene("subpixel_triangles", [tl_triangles(tris, calls=[NO_CULL])])


@hard
def pixel_centres():
    """Vertices exactly on pixel centres, edges along rows, columns and diagonals through them."""
    tris = []
    for r in range(8):
        for c in range(8):
            x0, y0, x1, y1 = 8 * c, 8 * r, 8 * c + 8, 8 * r + 8
            if (r + c) % 2:
                tris += [[(x0, y0, .5, 1), (x1, y0, .5, 1), (x1, y1, .5, 1)],
                         [(x0, y0, .5, 1), (x1, y1, .5, 1), (x0, y1, .5, 1)]]
            else:
                tris += [[(x0, y0, .5, 1), (x1, y0, .5, 1), (x0, y1, .5, 1)],
                         [(x1, y0, .5, 1), (x1, y1, .5, 1), (x0, y1, .5, 1)]]
    # edges of slope 1/2 and 2 through centres, and a fan on one centre
    extra = [[(3, 3, .4, 1), (33, 18, .4, 1), (3, 18, .4, 1)], [(40, 2, .4, 1), (50, 22, .4, 1), (40, 22, .4, 1)]]
    hub = (32, 40)
    ring = [(32 + 10 * math.cos(a), 40 + 10 * math.sin(a)) for a in np.linspace(0, 2 * math.pi, 9)[:-1]]
    ring = [(round(x), round(y)) for x, y in ring]
    for i in range(8):
        extra.append([(hub[0], hub[1], .3, 1), (*ring[i], .3, 1), (*ring[(i + 1) % 8], .3, 1)])
    return Scene("pixel_centres", [tl_triangles(tris, calls=[NO_CULL]), tl_triangles(extra, calls=[NO_CULL])])


@hard
def huge_coordinates():
    """Coordinates of 1e6, 1e20 and 3e38, beyond the guard band, pre-transformed and transformed."""
    big = [1e6, -1e6, 1e20, -1e20, 3e38, -3e38]
    tris = []
    for k, b in enumerate(big):
        tris.append([(32, 32, .5, 1), (b, 10 + 7 * k, .5, 1), (b, 40 + 3 * k, .5, 1)])
        tris.append([(10 + 5 * k, 20, .5, 1), (30 + 2 * k, b, .5, 1), (b, b, .5, 1)])
    tris.append([(-1e20, -1e20, .5, 1), (1e20, -1e20, .5, 1), (0, 1e20, .5, 1)])   # covers the screen
    d1 = tl_triangles(tris, calls=[NO_CULL])
    # transformed: identity matrices, so clip = (x, y, z, 1)
    xs = []
    for k, b in enumerate(big):
        xs += [(0.1 * k - 0.3, 0.0, 0.5, 0xFF00FF00 + k), (b, 0.5, 0.5, 0xFF0000FF), (b, -0.5, 0.5, 0xFFFF0000)]
        xs += [(-0.5, 0.1 * k, 0.3, 0xFFFFFF00), (0.0, b, 0.3, 0xFF00FFFF), (b, b, 0.3, 0xFFFF00FF)]
    d2 = Draw(lib.D3DPT_TRIANGLELIST, len(xs) // 3, records(XYZC, xs), XYZC_FVF,
              calls=[NO_CULL, rs(lib.D3DRS_LIGHTING, 0)])
    return Scene("huge_coordinates", [d1, d2])


@hard
def near_plane_w0():
    """Triangles crossing the near plane and the eye plane, with w = 1e-7, 1e-30 and 0."""
    # Projection with w = view z: PerspectiveFovLH with zn = 0.01
    calls = [NO_CULL, rs(lib.D3DRS_LIGHTING, 0)] + camera(eye=(0, 0, 0), at=(0, 0, 1), zn=0.01, zf=100.0)
    zs = [1e-7, 1e-30, 0.0, -1e-7, 0.01, 0.0100001, 0.02, -1.0]
    xs = []
    for k, z in enumerate(zs):
        xs += [(-0.5 + 0.1 * k, -0.5, z, 0xFFFF0000), (0.5, -0.4 + 0.1 * k, 2.0, 0xFF00FF00),
               (-0.3, 0.6, 1.0 + k, 0xFF0000FF)]
        xs += [(0.0, 0.0, z, 0xFFFFFFFF), (1.0, 1.0, 5.0, 0xFF808080), (-1.0, 1.0 - 0.2 * k, 0.5, 0xFF00FFFF)]
    return Scene("near_plane_w0", [Draw(lib.D3DPT_TRIANGLELIST, len(xs) // 3, records(XYZC, xs), XYZC_FVF,
                                        calls=calls)])


@hard
def behind_eye():
    """Triangles entirely behind the eye, partly behind, and one through the eye."""
    calls = [NO_CULL, rs(lib.D3DRS_LIGHTING, 0)] + camera(eye=(0, 0, -2), at=(0, 0, 0), zn=0.5, zf=50.0)
    xs = [(-1, -1, -5, 0xFFFF0000), (1, -1, -5, 0xFFFF0000), (0, 1, -6, 0xFFFF0000),       # behind
          (-1, -1, -4, 0xFF00FF00), (1, -0.5, 3, 0xFF00FF00), (0, 1, 2, 0xFF00FF00),       # partly
          (0, 0, -2, 0xFF0000FF), (2, 0.2, 4, 0xFF0000FF), (-1.5, 1.5, 1, 0xFF0000FF),     # vertex at the eye
          (-3, -0.2, -10, 0xFFFFFF00), (3, -0.1, -10, 0xFFFFFF00), (0, -0.3, 10, 0xFFFFFF00),
          (0.3, 0.3, -2.0000001, 0xFFFF00FF), (0.9, 0.2, 8, 0xFFFF00FF), (0.1, 0.9, 6, 0xFFFF00FF)]
    return Scene("behind_eye", [Draw(lib.D3DPT_TRIANGLELIST, 5, records(XYZC, xs), XYZC_FVF, calls=calls)])


@hard
def degenerate_cuts():
    """Cuts that land near w = 0 or far outside the guard band: a corner at w = 1e30 next to one
    beyond the guard band, an edge through the clip-space origin, a vertex with negative rhw."""
    tris = [[(10.0, 10.0, 0.5, 1e-30), (16400.0, 12.0, 0.5, 1.0), (12.0, 30.0, 0.5, 1.0)],
            [(0.0, 0.0, 0.5, 1.0), (31.0, 31.0, 0.5, 1.0), (0.0, 0.0, 0.5, -1.0)],
            [(5.0, 0.0, 0.2, 1.0), (30.0, 10.0, 0.5, 1.0), (0.0, 0.0, 0.0, -1.0)],
            [(0.0, 0.0, 0.5, 1.4e-45), (16385.0, 0.0, 0.5, 1.0), (0.0, 1.0, 0.5, 1.0)],
            [(40.0, 50.0, 0.5, 1e-30), (-16500.0, 52.0, 0.5, 1.0), (45.0, 60.0, 0.5, 2.0)]]
    draws = [tl_triangles(tris, calls=[NO_CULL, rs(lib.D3DRS_FILLMODE, fill)]) for fill in (3, 2, 1)]
    return Scene("degenerate_cuts", draws, 32, 32)


@hard
def degenerate():
    """Collinear and repeated vertices, zero-area triangles, degenerate strip stitching."""
    tris = [[(5, 5, .5, 1), (20, 20, .5, 1), (35, 35, .5, 1)],      # collinear
            [(10, 40, .5, 1), (10, 40, .5, 1), (30, 50, .5, 1)],    # repeated
            [(7, 7, .5, 1), (7, 7, .5, 1), (7, 7, .5, 1)],          # a point
            [(2, 60, .5, 1), (60, 60, .5, 1), (31, 60, .5, 1)],     # horizontal line
            [(50.2, 3, .5, 1), (50.2, 30, .5, 1), (50.2, 15, .5, 1)],
            [(40, 40, .5, 1), (50, 40.001, .5, 1), (60, 40.002, .5, 1)]]   # nearly collinear
    strip = [(0, 0, .5, 1), (0, 10, .5, 1), (10, 0, .5, 1), (10, 10, .5, 1), (10, 10, .5, 1),   # stitch
             (30, 20, .5, 1), (30, 20, .5, 1), (30, 30, .5, 1), (40, 20, .5, 1), (40, 30, .5, 1)]
    return Scene("degenerate", [tl_triangles(tris, calls=[NO_CULL]),
                                tl_triangles(strip, calls=[NO_CULL], primitive=lib.D3DPT_TRIANGLESTRIP)])


@hard
def nan_inf_positions():
    """NaN and +-Inf in positions (x, y, z, w / rhw): those triangles go, the rest stay."""
    nan, inf = float("nan"), float("inf")
    bad = [nan, inf, -inf]
    tris = []
    for k, b in enumerate(bad):
        tris.append([(b, 10, .5, 1), (30, 5 + 8 * k, .5, 1), (20, 30, .5, 1)])
        tris.append([(40, 40, b, 1), (60, 45, .5, 1), (50, 60, .5, 1)])
        tris.append([(5, 40, .5, b), (25, 42, .5, 1), (10, 62, .5, 1)])
        tris.append([(30 + 3 * k, 20, .5, 1), (60, 20 + 5 * k, .5, 1), (45, 35, .5, 1)])   # fine
    d1 = tl_triangles(tris, calls=[NO_CULL])
    xs = []
    for k, b in enumerate(bad):
        xs += [(b, 0, 0.5, 0xFFFF0000), (0.5, 0.5, 0.5, 0xFFFF0000), (-0.5, 0.5, 0.5, 0xFFFF0000)]
        xs += [(-0.9 + 0.2 * k, -0.9, 0.5, 0xFF00FF00), (-0.5, -0.2, 0.5, 0xFF00FF00), (-0.95, -0.3, 0.5, 0xFF00FF00)]
    d2 = Draw(lib.D3DPT_TRIANGLELIST, len(xs) // 3, records(XYZC, xs), XYZC_FVF,
              calls=[NO_CULL, rs(lib.D3DRS_LIGHTING, 0)])
    return Scene("nan_inf_positions", [d1, d2])


@hard
def nan_inf_normals_colours():
    """NaN and Inf in normals (lit) and in float colours (unlit FLOAT4 COLOR0): never NaN pixels."""
    nan, inf = float("nan"), float("inf")
    normals = [(0, 0, -1), (nan, 0, -1), (inf, 0, -1), (0, -inf, 0), (nan, nan, nan), (inf, inf, -inf)]
    vs = []
    for k, n in enumerate(normals):
        x0 = -1.0 + k / 3.0
        vs += [(x0, -1, 0, *n), (x0 + 0.3, 1, 0, *n), (x0 + 0.3, -1, 0, *n)]
    l = light(lib.D3DLIGHT_DIRECTIONAL, diffuse=(1, 1, 1, 1), specular=(1, 1, 1, 1), ambient=(0.2, 0.2, 0.2, 1),
              direction=(0.3, -0.2, 1))
    calls = [NO_CULL, ("SetMaterial", material((0.8, 0.6, 0.4, 1), (0.3, 0.3, 0.3, 1), (1, 1, 1, 1), power=8)),
             rs(lib.D3DRS_SPECULARENABLE, 1)] + lights_calls([l]) + camera(eye=(0, 0, -3))
    d1 = Draw(lib.D3DPT_TRIANGLELIST, len(normals), records(XYZN, vs), XYZN_FVF, calls=calls)
    d1b = Draw(lib.D3DPT_TRIANGLELIST, len(normals), records(XYZN, vs), XYZN_FVF,
               calls=[rs(lib.D3DRS_NORMALIZENORMALS, 1), transform(lib.D3DTS_WORLD, translation(0, 0, 0.5))])
    # float colours: a FLOAT4 COLOR0 element
    fdt = np.dtype([("p", "<f4", 4), ("c", "<f4", 4)])
    fc = [(nan, 0.5, 0.5, 1), (0.5, nan, 0.5, 1), (1, 1, 1, nan), (0.2, 0.4, 0.6, 1)]
    fv = np.zeros(12, fdt)
    for k in range(4):
        x0 = 4 + 15 * k
        fv[3 * k:3 * k + 3]["p"] = [(x0, 40, .5, 1), (x0 + 12, 42, .5, 1), (x0 + 4, 60, .5, 1)]
        fv[3 * k:3 * k + 3]["c"] = [fc[k], (0.1, 0.9, 0.3, 1), (0.7, 0.2, 0.8, 0.5)]
    elements = [(0, 0, lib.D3DDECLTYPE_FLOAT4, 0, lib.D3DDECLUSAGE_POSITIONT, 0),
                (0, 16, lib.D3DDECLTYPE_FLOAT4, 0, lib.D3DDECLUSAGE_COLOR, 0)]
    d2 = Draw(lib.D3DPT_TRIANGLELIST, 4, fv, elements=elements, calls=[rs(lib.D3DRS_SPECULARENABLE, 0)])
    return Scene("nan_inf_normals_colours", [d1, d1b, d2])


# ------------------------------------------------------------------------------------ depth
def _z_exact(name, fmt):
    quads = []
    # z exactly 0 and 1 (pre-transformed), drawn LESSEQUAL then LESS over each other
    for k, (z, f) in enumerate([(0.0, lib.D3DCMP_LESSEQUAL), (1.0, lib.D3DCMP_LESSEQUAL),
                                (1.0, lib.D3DCMP_LESS), (0.0, lib.D3DCMP_LESS), (0.5, lib.D3DCMP_EQUAL)]):
        x0 = 2 + 12 * k
        tris = [[(x0, 2, z, 1), (x0 + 10, 2, z, 1), (x0 + 10, 60, z, 1)], [(x0, 2, z, 1), (x0 + 10, 60, z, 1), (x0, 60, z, 1)]]
        quads.append(tl_triangles(tris, [0xFF000000 | (0x30 * (k + 1) << 8)] * 6, calls=[rs(lib.D3DRS_ZFUNC, f)]))
        tris2 = [[(x0 + 3, 10, z, 1), (x0 + 8, 10, z, 1), (x0 + 8, 50, z, 1)]]
        quads.append(tl_triangles(tris2, [0xFFFF0000 | (0x20 * k)] * 3))
    # through the projection: a quad whose depth runs from exactly 0 to exactly 1
    vs = [(-1, -1, 0, 0xFFFFFFFF), (1, -1, 1, 0xFF0000FF), (1, -0.5, 1, 0xFF00FF00), (-1, -0.5, 0, 0xFFFF0000)]
    d = Draw(lib.D3DPT_TRIANGLELIST, 2, records(XYZC, [vs[0], vs[3], vs[2], vs[0], vs[2], vs[1]]), XYZC_FVF,
             calls=[NO_CULL, rs(lib.D3DRS_LIGHTING, 0), rs(lib.D3DRS_ZFUNC, lib.D3DCMP_LESSEQUAL)])
    return Scene(name, quads + [d], depth=fmt, clear_z=1.0)


@hard
def z_exact_d16():
    """Depth exactly 0 and 1 with D16 (LESS, LESSEQUAL, EQUAL against a clear of 1)."""
    return _z_exact("z_exact_d16", lib.D3DFMT_D16)


@hard
def z_exact_d24():
    """Depth exactly 0 and 1 with D24S8."""
    return _z_exact("z_exact_d24", lib.D3DFMT_D24S8)


@hard
def z_exact_d32():
    """Depth exactly 0 and 1 with D32."""
    return _z_exact("z_exact_d32", lib.D3DFMT_D32)


@hard
def z_exact_d32f():
    """Depth exactly 0 and 1 with D32F_LOCKABLE."""
    return _z_exact("z_exact_d32f", lib.D3DFMT_D32F_LOCKABLE)


def _coplanar(name, fmt):
    calls = [NO_CULL, rs(lib.D3DRS_LIGHTING, 0)] + camera(eye=(0, 1.5, -4), at=(0, 0, 0), zn=0.1, zf=1000.0)
    draws = []
    for k, (dz, color) in enumerate([(0.0, 0xFFFF0000), (1e-6, 0xFF00FF00), (-1e-6, 0xFF0000FF),
                                     (1e-4, 0xFFFFFF00), (0.0, 0xFF00FFFF)]):
        rot = rotation_y(0.1 * k)
        xs = []
        for x, z in [(-2, -2), (2, -2), (2, 2), (-2, -2), (2, 2), (-2, 2)]:
            p = np.array([x, dz, z, 1.0], np.float32) @ rot
            xs.append((p[0], p[1], p[2], color))
        extra = [rs(lib.D3DRS_ZFUNC, lib.D3DCMP_EQUAL if k == 4 else lib.D3DCMP_LESSEQUAL)]
        draws.append(Draw(lib.D3DPT_TRIANGLELIST, 2, records(XYZC, xs), XYZC_FVF, calls=calls + extra))
    # the same triangles again with ZFUNC EQUAL (multipass): must hit exactly where the first did
    draws.append(Draw(lib.D3DPT_TRIANGLELIST, 2, draws[0].vertices.copy(), XYZC_FVF,
                      calls=[rs(lib.D3DRS_ZFUNC, lib.D3DCMP_EQUAL), rs(lib.D3DRS_ZWRITEENABLE, 0)]))
    draws[-1].vertices["color"] = 0xFFFFFFFF
    return Scene(name, draws, depth=fmt)


@hard
def coplanar_d16():
    """Nearly coplanar surfaces (offsets 1e-6, 1e-4) and an EQUAL second pass, D16."""
    return _coplanar("coplanar_d16", lib.D3DFMT_D16)


@hard
def coplanar_d24():
    """Nearly coplanar surfaces and an EQUAL second pass, D24S8."""
    return _coplanar("coplanar_d24", lib.D3DFMT_D24S8)


@hard
def extreme_projection():
    """Near plane 1e-4, far plane 1e7: geometry from 1e-4 to 1e7 deep, D24 depth."""
    calls = [NO_CULL, rs(lib.D3DRS_LIGHTING, 0)] + camera(eye=(0, 0, 0), at=(0, 0, 1), zn=1e-4, zf=1e7)
    xs = []
    for k, z in enumerate([1e-4, 2e-4, 1e-3, 1.0, 100.0, 1e5, 9.9e6, 1e7, 1.1e7]):
        s = z * 0.8
        xs += [(-s, -s + 0.05 * k * s, z, 0xFF000000 | (30 * k) << 16), (s, -s, z * 1.5, 0xFF00FF00),
               (0.2 * s, s, z * 0.9, 0xFF0000FF)]
    return Scene("extreme_projection", [Draw(lib.D3DPT_TRIANGLELIST, len(xs) // 3, records(XYZC, xs),
                                             XYZC_FVF, calls=calls)], depth=lib.D3DFMT_D24S8)


@hard
def extreme_projection_d32f():
    """Near plane 1e-4, far 1e7, with a float depth buffer."""
    s = extreme_projection()
    s.name, s.depth = "extreme_projection_d32f", lib.D3DFMT_D32F_LOCKABLE
    return s


@hard
def perspective_extreme_w():
    """Colour gradients on triangles spanning w from 1e-3 to 1e6 (near 1e-4, far 1e7)."""
    calls = [NO_CULL, rs(lib.D3DRS_LIGHTING, 0)] + camera(eye=(0, 0, 0), at=(0, 0, 1), zn=1e-4, zf=1e7)
    xs = []
    for k, (near, far) in enumerate([(1e-3, 1e2), (1e-3, 1e4), (1e-2, 1e6), (1.0, 1e6), (1e-3, 1.0)]):
        x0 = -0.8 + 0.35 * k
        xs += [(x0 * near, -0.8 * near, near, 0xFFFF0000), (x0 * far, 0.9 * far, far, 0xFF00FF00),
               ((x0 + 0.3) * near, 0.5 * near, near, 0xFF0000FF)]
    return Scene("perspective_extreme_w", [Draw(lib.D3DPT_TRIANGLELIST, len(xs) // 3, records(XYZC, xs), XYZC_FVF,
                                                calls=calls)], depth=lib.D3DFMT_D24S8)


@hard
def rhw_extreme_ratio():
    """Pre-transformed triangles whose rhw differ by 1e4 .. 1e31 (documented HAL precision limit)."""
    tris, colors = [], []
    for k, (big, small) in enumerate([(10, 1e-3), (10, 1e-5), (10, 1e-6), (10, 1e-7), (5.4, 1e-30)]):
        x0, y0 = 2 + 30 * (k % 2), 2 + 20 * (k // 2)      # the large-rhw corner first
        tris.append([(x0 + 28, y0 + 4, 0.5, big), (x0 + 9, y0 + 18, 0.5, small * 0.5), (x0, y0, 0.5, small)])
        colors += [0xFFFF00FF, 0xFF00FF00, 0xFF000000]
    return Scene("rhw_extreme_ratio", [tl_triangles(tris, colors, calls=[NO_CULL])], tolerance=255,
                 note="HAL interpolates 1/w and c/w with float32 plane equations: where 1/w is ~1e-6 of its "
                      "largest value in the triangle, rounding swamps it (errors of 3/255 at a ratio of 1e6, "
                      "up to 255/255 at 1e8, on the pixels next to the small-rhw edge)")


@hard
def depth_funcs():
    """All eight ZFUNCs, with and without depth writes, over a sloped surface."""
    draws = []
    base = [[(0, 0, 0.2, 1), (64, 0, 0.8, 1), (64, 64, 0.5, 1)], [(0, 0, 0.2, 1), (64, 64, 0.5, 1), (0, 64, 0.5, 1)]]
    draws.append(tl_triangles(base, [0xFF404040] * 6))
    for k, f in enumerate(range(1, 9)):
        x0 = 8 * k
        tris = [[(x0, 0, 0.5, 1), (x0 + 8, 0, 0.5, 1), (x0 + 8, 64, 0.3, 1)], [(x0, 0, 0.5, 1), (x0 + 8, 64, 0.3, 1), (x0, 64, 0.7, 1)]]
        draws.append(tl_triangles(tris, [0xFF000000 | (k * 30) << 16 | 0xFF] * 6,
                                  calls=[rs(lib.D3DRS_ZFUNC, f), rs(lib.D3DRS_ZWRITEENABLE, k % 2)]))
        draws.append(tl_triangles([[(x0 + 2, 10, 0.45, 1), (x0 + 6, 10, 0.45, 1), (x0 + 4, 50, 0.55, 1)]],
                                  [0xFF00FF00] * 3, calls=[rs(lib.D3DRS_ZFUNC, lib.D3DCMP_LESS)]))
    return Scene("depth_funcs", draws)


# ------------------------------------------------------------------------------------ watertight
@hard
def fan_1000():
    """A fan of 1000 triangles around one point, covering the viewport: every pixel exactly once."""
    n = 1000
    r = 60.0
    ang = np.linspace(0.0, 2.0 * math.pi, n + 1)
    ring = [(31.37 + r * math.cos(a), 30.71 + r * math.sin(a)) for a in ang[:-1]]
    ring.append(ring[0])                                   # close the fan on the same vertex
    pts = [(31.37, 30.71, 0.5, 1.0)] + [(x, y, 0.5, 1.0) for x, y in ring]
    colors = [0xFFFFFFFF] + random_colors(np.random.default_rng(3), n + 1)
    vs = records(TL, [(*p, c) for p, c in zip(pts, colors)])
    return Scene("fan_1000", [Draw(lib.D3DPT_TRIANGLEFAN, n, vs, TL_FVF, calls=[NO_CULL])])


@hard
def grid_watertight():
    """A jittered T-junction-free grid over and beyond the viewport, through a perspective camera."""
    rng = np.random.default_rng(5)
    x, y, z, idx = grid_mesh(12, size=3.0, jitter=0.35, rng=rng)
    colors = random_colors(rng, len(x))
    vs = records(XYZC, zip(x, y, z, colors))
    calls = [NO_CULL, rs(lib.D3DRS_LIGHTING, 0), transform(lib.D3DTS_WORLD, rotation_x(0.4))] + camera(eye=(0, 0, -2.2))
    return Scene("grid_watertight", [Draw(lib.D3DPT_TRIANGLELIST, len(idx) // 3, vs, XYZC_FVF, indices=idx, calls=calls)])


@hard
def grid_watertight_tl():
    """A jittered T-junction-free pre-transformed grid (vertices off and on pixel centres)."""
    rng = np.random.default_rng(6)
    x, y, z, idx = grid_mesh(9, size=80.0, jitter=0.4, rng=rng)
    x, y = x + 32.0, y + 32.0
    y[::7] = np.round(y[::7])
    colors = random_colors(rng, len(x))
    vs = records(TL, zip(x, y, np.full(len(x), 0.5), np.ones(len(x)), colors))
    return Scene("grid_watertight_tl", [Draw(lib.D3DPT_TRIANGLELIST, len(idx) // 3, vs, TL_FVF, indices=idx,
                                             calls=[rs(lib.D3DRS_CULLMODE, lib.D3DCULL_CW)])])


@hard
def long_strips():
    """Long thin triangle strips (0.3 px and 0.01 px wide, 200 triangles), and a fan of slivers."""
    draws = []
    for k, (w, ang) in enumerate([(0.3, 0.2), (0.01, 0.9), (0.7, -0.5)]):
        n = 100
        t = np.linspace(0, 1, n + 1)
        cx, cy = 2 + 60 * t * math.cos(ang) + (0 if ang > 0 else 0), 5 + 10 * k + 55 * t * math.sin(abs(ang))
        nx, ny = -math.sin(ang) * w / 2, math.cos(ang) * w / 2
        pts = []
        for i in range(n + 1):
            pts += [(cx[i] + nx, cy[i] + ny, 0.5, 1.0), (cx[i] - nx, cy[i] - ny, 0.5, 1.0)]
        draws.append(tl_triangles(pts, calls=[NO_CULL], primitive=lib.D3DPT_TRIANGLESTRIP))
    return Scene("long_strips", draws)


# ------------------------------------------------------------------------------------ lighting
def _lit_grid(n=6, normals="bumpy", rng=None):
    """A lit grid mesh (XYZ|NORMAL|DIFFUSE|SPECULAR) in the xy plane facing -z."""
    x, y, z, idx = grid_mesh(n, size=2.0)
    rng = rng or np.random.default_rng(0)
    if normals == "bumpy":
        nrm = np.stack([0.5 * np.sin(3 * x), 0.5 * np.cos(2 * y), -np.ones_like(x)], axis=1)
    else:
        nrm = np.tile([0.0, 0.0, -1.0], (len(x), 1))
    colors = random_colors(rng, len(x))
    specs = random_colors(rng, len(x))
    vs = records(XYZNCS, [(x[i], y[i], z[i], *nrm[i], colors[i], specs[i]) for i in range(len(x))])
    return vs, idx


def _lit_scene(name, lights, mat, extra=(), n=6, world=None, phong=False, tolerance=1, note="", normals="bumpy"):
    vs, idx = _lit_grid(n, normals)
    calls = [NO_CULL, ("SetMaterial", mat), rs(lib.D3DRS_SPECULARENABLE, 1)] + lights_calls(lights)
    calls += camera(eye=(0, 0, -3))
    if world is not None:
        calls.append(transform(lib.D3DTS_WORLD, world))
    if phong:
        calls.append(rs(lib.D3DRS_SHADEMODE, lib.D3DSHADE_PHONG))
    calls += list(extra)
    return Scene(name, [Draw(lib.D3DPT_TRIANGLELIST, len(idx) // 3, vs, XYZNCS_FVF, indices=idx, calls=calls)],
                 tolerance=tolerance, note=note)


MAT = material((0.8, 0.7, 0.6, 0.9), (0.3, 0.3, 0.35, 1), (0.9, 0.9, 0.9, 1), (0.05, 0.02, 0.0, 0), power=12.0)
MATERIAL_ONLY = [rs(lib.D3DRS_DIFFUSEMATERIALSOURCE, lib.D3DMCS_MATERIAL),
                 rs(lib.D3DRS_SPECULARMATERIALSOURCE, lib.D3DMCS_MATERIAL)]


def eight_lights_list(scale=0.35):
    """Eight lights of every type; colours scaled so that their sum stays mostly below 1."""
    return [_scaled(l, scale) for l in _eight_lights()]


def _scaled(l, k):
    for field in ("Diffuse", "Specular", "Ambient"):
        c = getattr(l, field)
        setattr(l, field, (c.r * k, c.g * k, c.b * k, c.a))
    return l


def _eight_lights():
    return [
        light(lib.D3DLIGHT_DIRECTIONAL, (0.3, 0.2, 0.1, 1), (0.5, 0.5, 0.5, 1), (0.05, 0.05, 0.05, 1), direction=(0.2, -0.3, 1)),
        light(lib.D3DLIGHT_DIRECTIONAL, (0.1, 0.3, 0.2, 1), (0.2, 0.6, 0.2, 1), direction=(-1, 0.5, 0.5)),
        light(lib.D3DLIGHT_POINT, (0.5, 0.1, 0.1, 1), (1, 0.3, 0.3, 1), (0.1, 0, 0, 1), position=(-1, 1, -1),
              range_=4.0, att=(0.5, 0.3, 0.1)),
        light(lib.D3DLIGHT_POINT, (0.1, 0.1, 0.6, 1), (0.3, 0.3, 1, 1), position=(1, -1, -0.5), range_=2.5,
              att=(1.0, 0.0, 0.5)),
        light(lib.D3DLIGHT_SPOT, (0.6, 0.6, 0.2, 1), (1, 1, 0.5, 1), position=(0, 0, -2), direction=(0.1, 0.1, 1),
              theta=0.3, phi=0.8, falloff=1.0),
        light(lib.D3DLIGHT_SPOT, (0.2, 0.5, 0.5, 1), (0.4, 1, 1, 1), position=(1, 1, -2), direction=(-0.5, -0.5, 1),
              theta=0.5, phi=0.5, falloff=1.0, att=(0.2, 0.2, 0.0)),
        light(lib.D3DLIGHT_SPOT, (0.4, 0.2, 0.6, 1), (0.5, 0.2, 0.8, 1), position=(-1, -1, -1.5), direction=(0.4, 0.4, 1),
              theta=0.2, phi=1.2, falloff=2.5),
        light(lib.D3DLIGHT_POINT, (0.3, 0.3, 0.3, 1), (0.2, 0.2, 0.2, 1), (0.05, 0.05, 0.1, 1), position=(0, 0, -1),
              range_=1000.0, att=(0.0, 0.0, 1.0)),
    ]


@hard
def eight_lights():
    """Eight lights at once: directional, point and spot, with specular and a local viewer."""
    return _lit_scene("eight_lights", eight_lights_list(), MAT, n=8)


@hard
def eight_lights_material():
    """Eight lights, material colours only, non-local viewer, NORMALIZENORMALS."""
    return _lit_scene("eight_lights_material", eight_lights_list(), MAT, n=8,
                      extra=MATERIAL_ONLY + [rs(lib.D3DRS_LOCALVIEWER, 0), rs(lib.D3DRS_NORMALIZENORMALS, 1)])


@hard
def light_range_boundary():
    """Point lights whose Range ends exactly on grid vertices (lit at d == Range, exact in
    float32 and float64)."""
    # Camera space is world space moved by (0, 0, 3). Light 0 sits 0.75 in front of the corner
    # (-1, -1): the vertices (0, -1) and (-1, 0) are at d = sqrt(1 + 0.5625) = 1.25 = Range.
    # Light 1 at (1, 1, -0.75): (1, 0) and (0, 1) likewise; (1/3, 1) etc. are not exact.
    ls = [light(lib.D3DLIGHT_POINT, (1, 0.5, 0.2, 1), (1, 1, 1, 1), (0.2, 0.2, 0.2, 1), position=(-1, -1, -0.75),
                range_=1.25, att=(1, 0, 0)),
          light(lib.D3DLIGHT_POINT, (0.2, 0.5, 1, 1), (1, 1, 1, 1), (0.1, 0.1, 0.3, 1), position=(1, 1, -0.75),
                range_=1.25, att=(0.5, 0.5, 0))]
    return _lit_scene("light_range_boundary", ls, MAT, n=2, normals="flat")


@hard
def light_range_rounding():
    """A Range that vertices reach exactly in float32 but not in float64 (documented difference)."""
    # d = sqrt(2) at the vertices (+-1, 0): float32 rounds it to float32(sqrt(2)) = Range (lit),
    # float64 keeps it just above (unlit). Both are right to their precision.
    ls = [light(lib.D3DLIGHT_POINT, (1, 0.5, 0.2, 1), (1, 1, 1, 1), (0.2, 0.2, 0.2, 1), position=(0, 0, -1),
                range_=float(np.float32(math.sqrt(2.0))), att=(1, 0, 0))]
    return _lit_scene("light_range_rounding", ls, MAT, n=6, normals="flat", tolerance=255,
                      note="d = sqrt(2) equals Range in float32 (HAL: lit) but exceeds it in float64 (REF: unlit)")


@hard
def huge_normals():
    """Normals of length 1e30 with NORMALIZENORMALS (documented difference: float32 overflow)."""
    ls = [light(lib.D3DLIGHT_DIRECTIONAL, (1, 1, 1, 1), (1, 1, 1, 1), (0.2, 0.2, 0.2, 1), direction=(0.3, -0.2, 1))]
    vs = records(XYZN, [(-1, -1, 0, 1e30, 0, -1e30), (-1, 1, 0, 0, 1e30, -1e30), (1, 1, 0, 0, 0, -1e30),
                        (-1, -1, 0, 1e30, 0, -1e30), (1, 1, 0, 0, 0, -1e30), (1, -1, 0, 1e19, 1e19, -1e19)])
    calls = [NO_CULL, ("SetMaterial", MAT), rs(lib.D3DRS_NORMALIZENORMALS, 1)] + lights_calls(ls) + camera(eye=(0, 0, -3))
    return Scene("huge_normals", [Draw(lib.D3DPT_TRIANGLELIST, 2, vs, XYZN_FVF, calls=calls)], tolerance=255,
                 note="|n|^2 overflows float32 for |n| > 1.8e19: HAL normalises to 0 (only ambient light), "
                      "REF in float64 to the unit normal")


@hard
def light_zero_attenuation():
    """All-zero attenuation factors (1/0 -> FLT_MAX) on a point and a spot light."""
    ls = [light(lib.D3DLIGHT_DIRECTIONAL, (0.3, 0.3, 0.3, 1), (0.3, 0.3, 0.3, 1), direction=(0.1, 0.2, 1)),
          light(lib.D3DLIGHT_POINT, (0.001, 0.0, 0.0, 1), (0.0, 0.0, 0.0, 1), (0.0, 0.0, 0.0, 1), position=(0.5, 0.5, -1),
                range_=1.2, att=(0, 0, 0)),
          light(lib.D3DLIGHT_SPOT, (0.0, 0.0, 0.001, 1), (0, 0, 0, 0), position=(-0.5, 0, -2), direction=(0, 0, 1),
                theta=0.2, phi=0.6, att=(0, 0, 0))]
    return _lit_scene("light_zero_attenuation", ls, MAT, n=6)


@hard
def spot_cones():
    """Spot lights: Theta == Phi, Falloff 0, 1 and 4, cones crossing the grid."""
    ls = [light(lib.D3DLIGHT_SPOT, (1, 0.3, 0.3, 1), (1, 1, 1, 1), position=(-0.5, -0.5, -2), direction=(0, 0, 1),
                theta=0.4, phi=0.4),
          light(lib.D3DLIGHT_SPOT, (0.3, 1, 0.3, 1), (1, 1, 1, 1), position=(0.5, -0.5, -2), direction=(0, 0, 1),
                theta=0.2, phi=0.9, falloff=0.0),
          light(lib.D3DLIGHT_SPOT, (0.3, 0.3, 1, 1), (1, 1, 1, 1), position=(0.5, 0.5, -2), direction=(0, 0, 1),
                theta=0.1, phi=1.0, falloff=4.0),
          light(lib.D3DLIGHT_SPOT, (0.6, 0.6, 0.6, 1), (1, 1, 1, 1), position=(-0.5, 0.5, -2), direction=(0.1, -0.1, 1),
                theta=0.0, phi=0.7, falloff=1.0)]
    return _lit_scene("spot_cones", ls, MAT, n=10, normals="flat")


@hard
def specular_viewers():
    """Blinn highlights: local and non-local viewer, Power 0 and 50, lights behind the surface."""
    ls = [light(lib.D3DLIGHT_DIRECTIONAL, (0.5, 0.5, 0.5, 1), (1, 1, 1, 1), direction=(0.3, 0.3, 1)),
          light(lib.D3DLIGHT_DIRECTIONAL, (0.5, 0.2, 0.2, 1), (1, 0.5, 0.5, 1), direction=(0, 0, -1)),   # behind
          light(lib.D3DLIGHT_POINT, (0.2, 0.2, 0.5, 1), (0.5, 0.5, 1, 1), position=(0.3, -0.3, -0.5))]
    s1 = _lit_scene("specular_viewers", ls, material(specular=(1, 1, 1, 1), power=50.0), n=8)
    d = s1.draws[0]
    more = []
    for k, (viewer, power) in enumerate([(0, 50.0), (1, 0.0), (0, 0.0)]):
        calls = [rs(lib.D3DRS_LOCALVIEWER, viewer), ("SetMaterial", material(specular=(1, 1, 1, 1), power=power)),
                 transform(lib.D3DTS_WORLD, translation(0.0, 0.0, 0.2 * (k + 1)) @ scaling(0.5, 0.5, 1))]
        more.append(Draw(d.primitive, d.count, d.vertices, d.fvf, indices=d.indices, calls=calls))
    s1.draws += more
    return s1


@hard
def material_sources():
    """Every material source: COLOR1, COLOR2, MATERIAL, with COLORVERTEX on and off, no specular colour."""
    ls = [light(lib.D3DLIGHT_DIRECTIONAL, (0.4, 0.4, 0.4, 1), (0.5, 0.5, 0.5, 1), (0.15, 0.15, 0.15, 1), direction=(0.2, 0.1, 1)),
          light(lib.D3DLIGHT_POINT, (0.25, 0.15, 0.05, 1), (0.3, 0.3, 0.1, 1), (0.05, 0.1, 0.05, 1), position=(0, 0, -1))]
    s = _lit_scene("material_sources", ls, MAT, n=4)
    base = s.draws[0]
    S = [lib.D3DRS_DIFFUSEMATERIALSOURCE, lib.D3DRS_AMBIENTMATERIALSOURCE, lib.D3DRS_SPECULARMATERIALSOURCE,
         lib.D3DRS_EMISSIVEMATERIALSOURCE]
    combos = [(1, 2, 1, 2), (2, 1, 2, 1), (0, 0, 0, 0), (1, 1, 1, 1), (2, 2, 2, 2), (0, 1, 2, 0)]
    draws = []
    for k, combo in enumerate(combos + [(1, 2, 1, 2)]):
        tx, ty = -0.75 + 0.5 * (k % 4), -0.5 + 1.0 * (k // 4)
        calls = list(base.calls) if k == 0 else []
        calls += [rs(st, v) for st, v in zip(S, combo)]
        calls += [rs(lib.D3DRS_COLORVERTEX, 0 if k == len(combos) else 1),
                  transform(lib.D3DTS_WORLD, scaling(0.24, 0.45, 1) @ translation(tx, ty, 0))]
        draws.append(Draw(base.primitive, base.count, base.vertices, base.fvf, indices=base.indices, calls=calls))
    # a vertex format with a diffuse colour but no specular one: COLOR2 falls back to the material
    vs = records(np.dtype([("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("nx", "<f4"), ("ny", "<f4"), ("nz", "<f4"),
                           ("color", "<u4")]),
                 [(-1, 0.6, 0, 0, 0, -1, 0xFF20C040), (1, 0.6, 0, 0.3, 0, -1, 0x80FF0000), (0, 1, 0, 0, 0.3, -1, 0xFFFFFFFF)])
    draws.append(Draw(lib.D3DPT_TRIANGLELIST, 1, vs, lib.D3DFVF_XYZ | lib.D3DFVF_NORMAL | lib.D3DFVF_DIFFUSE,
                      calls=[rs(lib.D3DRS_SPECULARMATERIALSOURCE, lib.D3DMCS_COLOR2),
                             rs(lib.D3DRS_EMISSIVEMATERIALSOURCE, lib.D3DMCS_COLOR2),
                             rs(lib.D3DRS_COLORVERTEX, 1), transform(lib.D3DTS_WORLD, identity())]))
    s.draws = draws
    return s


@hard
def singular_world():
    """Normal matrix corner cases: a singular world matrix (identity normals), non-uniform scale."""
    ls = [light(lib.D3DLIGHT_DIRECTIONAL, (0.9, 0.8, 0.7, 1), (1, 1, 1, 1), (0.2, 0.2, 0.2, 1), direction=(0.5, 0.2, 1))]
    s = _lit_scene("singular_world", ls, MAT, n=4, world=scaling(1, 0, 1) @ rotation_x(0.9))
    base = s.draws[0]
    s.draws.append(Draw(base.primitive, base.count, base.vertices, base.fvf, indices=base.indices,
                        calls=[transform(lib.D3DTS_WORLD, scaling(0.3, 2.5, 1) @ translation(-0.6, 0, 0))]))
    s.draws.append(Draw(base.primitive, base.count, base.vertices, base.fvf, indices=base.indices,
                        calls=[transform(lib.D3DTS_WORLD, scaling(0.3, 2.5, 1) @ translation(0.6, 0, 0)),
                               rs(lib.D3DRS_NORMALIZENORMALS, 1)]))
    return s


@hard
def no_normals_lit():
    """Lit vertices without normals: only emissive and ambient light; no lights at all."""
    vs = records(XYZC, [(-1, -1, 0, 0xFF336699), (-1, 1, 0, 0xFFFFFFFF), (1, 1, 0, 0xFF00FF00), (-1, -1, 0, 0xFF336699),
                        (1, 1, 0, 0xFF00FF00), (1, -1, 0, 0xFFFF0000)])
    ls = [light(lib.D3DLIGHT_POINT, (1, 1, 1, 1), (1, 1, 1, 1), (0.4, 0.3, 0.2, 1), position=(0, 0, -1), att=(0.5, 0.5, 0.0)),
          light(lib.D3DLIGHT_DIRECTIONAL, (1, 1, 1, 1), (1, 1, 1, 1), (0.1, 0.2, 0.3, 1))]
    calls = [NO_CULL, ("SetMaterial", MAT), rs(lib.D3DRS_AMBIENT, 0xFF404040), rs(lib.D3DRS_SPECULARENABLE, 1),
             rs(lib.D3DRS_AMBIENTMATERIALSOURCE, lib.D3DMCS_COLOR1)] + lights_calls(ls) + camera(eye=(0, 0, -3))
    d1 = Draw(lib.D3DPT_TRIANGLELIST, 2, vs, XYZC_FVF, calls=calls + [transform(lib.D3DTS_WORLD, scaling(0.5, 0.5, 1))])
    d2 = Draw(lib.D3DPT_TRIANGLELIST, 2, vs, XYZC_FVF,
              calls=[("LightEnable", 0, False), ("LightEnable", 1, False),
                     transform(lib.D3DTS_WORLD, scaling(0.4, 0.4, 1) @ translation(0.5, 0.5, -0.1))])
    return Scene("no_normals_lit", [d1, d2])


@hard
def overbright_clamp():
    """Lights summing far above 1 (clamped per vertex), negative light colours, emissive > 1."""
    ls = [light(lib.D3DLIGHT_DIRECTIONAL, (3, 2, 1, 1), (4, 4, 4, 1), (2, 2, 2, 1), direction=(0, 0, 1)),
          light(lib.D3DLIGHT_POINT, (-2, 0.5, -1, 1), (-1, 1, 0, 1), (-0.5, 0, 0, 1), position=(0, 0, -1))]
    return _lit_scene("overbright_clamp", ls, material((0.9, 0.4, 0.2, 2.0), (0.5, 0.5, 0.5, 1), (1, 1, 1, 1),
                                                       (-0.2, 0.1, 1.5, 1), power=3.0), n=6)


@hard
def phong_shading():
    """D3DSHADE_PHONG: per-pixel lighting, five lights, a coarse bumpy grid (unit and non-unit normals)."""
    return _lit_scene("phong_shading", eight_lights_list()[:5], MAT, n=3, phong=True)


@hard
def phong_variants():
    """Phong with NORMALIZENORMALS, a non-local viewer, clipped triangles, wireframe and points."""
    s = _lit_scene("phong_variants", eight_lights_list(), MAT, n=3, phong=True,
                   extra=[rs(lib.D3DRS_NORMALIZENORMALS, 1), rs(lib.D3DRS_LOCALVIEWER, 0)])
    base = s.draws[0]
    more = [[transform(lib.D3DTS_WORLD, translation(0.3, 0.2, -2.2)), rs(lib.D3DRS_NORMALIZENORMALS, 0)],
            [transform(lib.D3DTS_WORLD, scaling(0.5, 0.5, 1) @ translation(-0.5, 0.5, -0.5)),
             rs(lib.D3DRS_FILLMODE, lib.D3DFILL_WIREFRAME)],
            [transform(lib.D3DTS_WORLD, scaling(0.5, 0.5, 1) @ translation(0.5, -0.5, -0.5)),
             rs(lib.D3DRS_FILLMODE, lib.D3DFILL_POINT), rs(lib.D3DRS_POINTSIZE, 3.0)]]
    for calls in more:
        s.draws.append(Draw(base.primitive, base.count, base.vertices, base.fvf, indices=base.indices, calls=calls))
    return s


@hard
def phong_unlit():
    """D3DSHADE_PHONG with lighting off behaves like Gouraud on both devices."""
    rng = np.random.default_rng(9)
    tris = [[(rng.uniform(0, 64), rng.uniform(0, 64), rng.uniform(0, 1), rng.uniform(0.2, 1)) for _ in range(3)]
            for _ in range(12)]
    return Scene("phong_unlit", [tl_triangles(tris, random_colors(rng, 36),
                                              calls=[NO_CULL, rs(lib.D3DRS_SHADEMODE, lib.D3DSHADE_PHONG)])])


# ------------------------------------------------------------------------------------ pixel state
@hard
def flat_shading():
    """Flat shading takes the first vertex: lists, strips (odd triangles reversed) and fans."""
    rng = np.random.default_rng(4)
    pts = [(4 + 8 * (i // 2), 8 + 16 * (i % 2), 0.5, 1) for i in range(14)]
    strip = tl_triangles(pts, random_colors(rng, 14), primitive=lib.D3DPT_TRIANGLESTRIP,
                         calls=[NO_CULL, rs(lib.D3DRS_SHADEMODE, lib.D3DSHADE_FLAT), rs(lib.D3DRS_SPECULARENABLE, 1)])
    fan_pts = [(32, 48, 0.5, 1)] + [(32 + 15 * math.cos(a), 48 + 15 * math.sin(a), 0.5, 1) for a in np.linspace(0, 6, 9)]
    fan = tl_triangles(fan_pts, random_colors(rng, 10), primitive=lib.D3DPT_TRIANGLEFAN)
    lst = tl_triangles([[(2, 34, .5, 1), (14, 36, .5, 1), (6, 62, .5, 1)], [(50, 34, .5, 1), (62, 60, .5, 1), (48, 62, .5, 1)]],
                       random_colors(rng, 6))
    return Scene("flat_shading", [strip, fan, lst])


@hard
def pretransformed_rhw():
    """XYZRHW with different rhw per vertex (perspective-correct colours) and rhw = 0 (read as 1)."""
    rng = np.random.default_rng(8)
    tris = []
    for k in range(10):
        tris.append([(rng.uniform(-10, 74), rng.uniform(-10, 74), rng.uniform(0, 1),
                      float(rng.choice([0.0, 1.0, rng.uniform(0.01, 5.0)]))) for _ in range(3)])
    return Scene("pretransformed_rhw", [tl_triangles(tris, random_colors(rng, 30), calls=[NO_CULL])])


@hard
def blend_modes():
    """Every blend factor and operation, separate alpha, BLENDFACTOR, write masks (A8R8G8B8)."""
    rng = np.random.default_rng(10)
    draws = [tl_triangles([[(0, 0, .5, 1), (64, 0, .5, 1), (64, 64, .5, 1)], [(0, 0, .5, 1), (64, 64, .5, 1), (0, 64, .5, 1)]],
                          [0x80FF8040, 0x40204080, 0xC0C0C0C0, 0x80FF8040, 0xC0C0C0C0, 0x10808080])]
    factors = list(range(1, 16))
    ops = [1, 2, 3, 4, 5]
    k = 0
    for src in factors:
        for dst in (factors[(src * 7) % 15], factors[(src * 3 + 1) % 15]):
            op = ops[k % 5]
            x0, y0 = 2 + 6 * (k % 10), 2 + 20 * (k // 10)
            calls = [rs(lib.D3DRS_ALPHABLENDENABLE, 1), rs(lib.D3DRS_SRCBLEND, src), rs(lib.D3DRS_DESTBLEND, dst),
                     rs(lib.D3DRS_BLENDOP, op), rs(lib.D3DRS_BLENDFACTOR, 0x9060C030),
                     rs(lib.D3DRS_SEPARATEALPHABLENDENABLE, k % 3 == 0),
                     rs(lib.D3DRS_SRCBLENDALPHA, factors[(k * 5) % 15]), rs(lib.D3DRS_DESTBLENDALPHA, factors[(k * 2) % 15]),
                     rs(lib.D3DRS_BLENDOPALPHA, ops[(k + 2) % 5]),
                     rs(lib.D3DRS_COLORWRITEENABLE, 0xF if k % 4 else (k // 4) % 16)]
            tris = [[(x0, y0, .5, 1), (x0 + 6, y0, .5, 1), (x0 + 6, y0 + 18, .5, 1)],
                    [(x0, y0, .5, 1), (x0 + 6, y0 + 18, .5, 1), (x0, y0 + 18, .5, 1)]]
            draws.append(tl_triangles(tris, random_colors(rng, 6), calls=calls))
            k += 1
    return Scene("blend_modes", draws, format=lib.D3DFMT_A8R8G8B8, clear_color=0x80406080)


@hard
def blend_x8():
    """Blending against an X8R8G8B8 target (destination alpha reads as 1)."""
    s = blend_modes()
    s.name, s.format = "blend_x8", lib.D3DFMT_X8R8G8B8
    return s


@hard
def alpha_test():
    """Alpha test with every ALPHAFUNC on alpha gradients, with depth writes."""
    draws = []
    for k, f in enumerate(range(1, 9)):
        x0 = 8 * k
        tris = [[(x0, 0, 0.5, 1), (x0 + 8, 0, 0.5, 1), (x0 + 8, 64, 0.5, 1)], [(x0, 0, 0.5, 1), (x0 + 8, 64, 0.5, 1), (x0, 64, 0.5, 1)]]
        colors = [0x13FF0000, 0x13FF0000, 0xF100FF00, 0x13FF0000, 0xF100FF00, 0xF100FF00]
        draws.append(tl_triangles(tris, colors, calls=[rs(lib.D3DRS_ALPHATESTENABLE, 1), rs(lib.D3DRS_ALPHAFUNC, f),
                                                       rs(lib.D3DRS_ALPHAREF, 0x7B + k)]))
    draws.append(tl_triangles([[(0, 20, 0.6, 1), (64, 20, 0.6, 1), (64, 40, 0.6, 1)]], [0xFFFFFFFF] * 3,
                              calls=[rs(lib.D3DRS_ALPHATESTENABLE, 0)]))
    return Scene("alpha_test", draws)


@hard
def scissor_viewport():
    """A viewport smaller than the target and a scissor rectangle, geometry crossing both."""
    vp = D3DVIEWPORT9(7, 5, 40, 50, 0.2, 0.8)
    sc = RECT(12, 0, 60, 40)
    xs = [(-1.5, -1.5, 0.5, 0xFFFF0000), (1.5, -1.2, 0.2, 0xFF00FF00), (0, 1.6, 0.9, 0xFF0000FF),
          (-0.5, -0.5, 0.1, 0xFFFFFF00), (0.9, 0.95, 0.4, 0xFF00FFFF), (-0.99, 0.99, 0.7, 0xFFFF00FF)]
    calls = [NO_CULL, rs(lib.D3DRS_LIGHTING, 0), ("SetViewport", vp), ("SetScissorRect", sc),
             rs(lib.D3DRS_SCISSORTESTENABLE, 1)]
    d = Draw(lib.D3DPT_TRIANGLELIST, 2, records(XYZC, xs), XYZC_FVF, calls=calls)
    tl = tl_triangles([[(0, 0, 0.5, 1), (64, 2, 0.5, 1), (30, 64, 0.5, 1)]], calls=[rs(lib.D3DRS_SCISSORTESTENABLE, 0)])
    lines = Draw(lib.D3DPT_LINELIST, 3, records(XYZC, [(-2, 0, .5, 0xFFFFFFFF), (2, 0.3, .5, 0xFFFFFFFF),
                                                        (0.2, -2, .5, 0xFF808080), (0.3, 2, .5, 0xFF808080),
                                                        (-1, -1, .5, 0xFFFF8000), (1, 1, .5, 0xFF0080FF)]),
                 XYZC_FVF, calls=[rs(lib.D3DRS_SCISSORTESTENABLE, 1)])
    return Scene("scissor_viewport", [d, tl, lines])


@hard
def lines_points():
    """Lines in every octant (LASTPIXEL on and off, clipped ends), points of many sizes (PSIZE)."""
    rng = np.random.default_rng(13)
    draws = []
    pts = []
    for k in range(24):
        a = 32 + 12 * np.array([math.cos(k * 0.27), math.sin(k * 0.27)])
        b = 32 + (30 + 5 * (k % 3)) * np.array([math.cos(k * 0.27 + 0.05), math.sin(k * 0.27 + 0.05)])
        if k % 5 == 0:
            a, b = np.round(a), np.round(b) + 0.5
        pts += [(a[0], a[1], 0.5, 1.0), (b[0], b[1], 0.5, 0.5)]
    vs = records(TL, [(*p, c) for p, c in zip(pts, random_colors(rng, len(pts)))])
    draws.append(Draw(lib.D3DPT_LINELIST, 24, vs, TL_FVF, calls=[rs(lib.D3DRS_LASTPIXEL, 1)]))
    vs2 = vs.copy()
    vs2["x"] += 0.37
    draws.append(Draw(lib.D3DPT_LINESTRIP, 47, vs2, TL_FVF, calls=[rs(lib.D3DRS_LASTPIXEL, 0)]))
    # transformed lines crossing the near plane and the guard band
    xs = [(-3e5, 0.1, 0.5, 0xFFFFFFFF), (3e5, 0.2, 0.5, 0xFFFF0000), (0.1, -0.5, -0.5, 0xFF00FF00), (0.2, 0.6, 0.9, 0xFF0000FF),
          (0.5, 0.5, 0.5, 0xFFFFFF00), (0.5, 0.5, 0.5, 0xFFFFFF00)]
    draws.append(Draw(lib.D3DPT_LINELIST, 3, records(XYZC, xs), XYZC_FVF,
                      calls=[rs(lib.D3DRS_LIGHTING, 0), rs(lib.D3DRS_LASTPIXEL, 1), rs(lib.D3DRS_SHADEMODE, lib.D3DSHADE_FLAT)]))
    # points: PSIZE per vertex, clamped by POINTSIZE_MIN / MAX
    pv = []
    for k in range(30):
        pv.append((rng.uniform(-1.1, 1.1), rng.uniform(-1.1, 1.1), rng.uniform(0, 1),
                   float([0.0, 0.5, 1.0, 1.5, 2.0, 3.7, 8.0, 300.0, -1.0, float("nan")][k % 10]),
                   argb(*rng.integers(0, 256, 4))))
    draws.append(Draw(lib.D3DPT_POINTLIST, 30, records(XYZPC, pv), XYZPC_FVF,
                      calls=[rs(lib.D3DRS_SHADEMODE, lib.D3DSHADE_GOURAUD), rs(lib.D3DRS_POINTSIZE_MIN, 0.5),
                             rs(lib.D3DRS_POINTSIZE_MAX, 6.0)]))
    pv2 = records(XYZC, [(x, y, z, c) for x, y, z, _, c in pv])
    draws.append(Draw(lib.D3DPT_POINTLIST, 30, pv2, XYZC_FVF,
                      calls=[rs(lib.D3DRS_POINTSIZE, 2.5), rs(lib.D3DRS_POINTSIZE_MIN, 1.0), rs(lib.D3DRS_POINTSIZE_MAX, 64.0)]))
    return Scene("lines_points", draws)


@hard
def fill_modes():
    """Wireframe and point fill modes after culling, on clipped and unclipped triangles, flat too."""
    rng = np.random.default_rng(14)
    draws = []
    for k, (fill, cull, shade) in enumerate([(lib.D3DFILL_WIREFRAME, lib.D3DCULL_CCW, lib.D3DSHADE_GOURAUD),
                                             (lib.D3DFILL_WIREFRAME, lib.D3DCULL_NONE, lib.D3DSHADE_FLAT),
                                             (lib.D3DFILL_POINT, lib.D3DCULL_CW, lib.D3DSHADE_GOURAUD),
                                             (lib.D3DFILL_POINT, lib.D3DCULL_NONE, lib.D3DSHADE_FLAT)]):
        xs = []
        for _ in range(6):
            c = rng.uniform(-1.2, 1.2, 2)
            for _ in range(3):
                p = c + rng.uniform(-0.6, 0.6, 2)
                xs.append((p[0], p[1], rng.uniform(-0.3, 1.2), argb(*rng.integers(0, 256, 3))))
        draws.append(Draw(lib.D3DPT_TRIANGLELIST, 6, records(XYZC, xs), XYZC_FVF,
                          calls=[rs(lib.D3DRS_LIGHTING, 0), rs(lib.D3DRS_FILLMODE, fill), rs(lib.D3DRS_CULLMODE, cull),
                                 rs(lib.D3DRS_SHADEMODE, shade), rs(lib.D3DRS_POINTSIZE, 1.0 + k)]))
    return Scene("fill_modes", draws)


@hard
def decl_types():
    """Vertex buffers with base vertex and start index, packed declaration types (SHORT4N, FLOAT16,
    UBYTE4N, DEC3N normals), 32-bit indices."""
    rng = np.random.default_rng(15)
    n = 40
    dt = np.dtype([("p", "<i2", 4), ("n", "<u4"), ("c", "<u1", 4), ("s", "<f2", 4)])
    v = np.zeros(n, dt)
    v["p"] = np.stack([rng.integers(-30000, 30000, n), rng.integers(-30000, 30000, n),
                       rng.integers(0, 32767, n), np.full(n, 32767)], axis=1)
    nx, ny = rng.integers(-200, 200, n), rng.integers(-200, 200, n)
    nz = np.full(n, -400)
    v["n"] = (nx & 0x3FF) | ((ny & 0x3FF) << 10) | ((nz & 0x3FF) << 20)
    v["c"] = rng.integers(0, 256, (n, 4))
    v["s"] = rng.uniform(0, 1, (n, 4)).astype(np.float16)
    elements = [(0, 0, lib.D3DDECLTYPE_SHORT4N, 0, lib.D3DDECLUSAGE_POSITION, 0),
                (0, 8, lib.D3DDECLTYPE_DEC3N, 0, lib.D3DDECLUSAGE_NORMAL, 0),
                (0, 12, lib.D3DDECLTYPE_UBYTE4N, 0, lib.D3DDECLUSAGE_COLOR, 0),
                (0, 16, lib.D3DDECLTYPE_FLOAT16_4, 0, lib.D3DDECLUSAGE_COLOR, 1)]
    idx = rng.integers(0, 30, 60).astype(np.uint32)
    ls = [light(lib.D3DLIGHT_DIRECTIONAL, (0.7, 0.7, 0.7, 1), (1, 1, 1, 1), (0.2, 0.2, 0.2, 1), direction=(0.2, 0.3, 1))]
    calls = [NO_CULL, ("SetMaterial", MAT), rs(lib.D3DRS_SPECULARENABLE, 1)] + lights_calls(ls)
    d1 = Draw(lib.D3DPT_TRIANGLELIST, 18, v, elements=elements, indices=idx, calls=calls, buffers=True,
              base_vertex=7, start_index=3)
    d2 = Draw(lib.D3DPT_TRIANGLESTRIP, 10, v, elements=elements, calls=[rs(lib.D3DRS_LIGHTING, 0)], buffers=True,
              start_vertex=20)
    return Scene("decl_types", [d1, d2])


# ------------------------------------------------------------------------------------ random scenes
RANDOM_KINDS = ("pretransformed", "perspective_lit", "perspective_unlit", "lines_points", "fragment_ops")


def random_scene(seed):
    """A random scene (reproducible from the seed). The kind cycles with the seed: see RANDOM_KINDS."""
    rng = np.random.default_rng(1000 + seed)
    kind = RANDOM_KINDS[seed % len(RANDOM_KINDS)]
    fmt = lib.D3DFMT_A8R8G8B8 if rng.random() < 0.5 else lib.D3DFMT_X8R8G8B8
    depth = [lib.D3DFMT_D24S8, lib.D3DFMT_D16, lib.D3DFMT_D32, lib.D3DFMT_D32F_LOCKABLE, None][int(rng.integers(0, 5))]
    size = int(rng.choice([32, 48, 64]))
    draws = []
    for k in range(int(rng.integers(1, 4))):
        calls = _random_states(rng, kind)
        if kind == "pretransformed":
            draws.append(_random_tl(rng, size, calls))
        elif kind == "lines_points":
            draws.append(_random_lines_points(rng, calls))
        else:
            lit = kind == "perspective_lit" or (kind == "fragment_ops" and rng.random() < 0.5)
            draws.append(_random_3d(rng, calls, lit))
    note = ""
    tol = 1
    return Scene("random_%d_%s" % (seed, kind), draws, size, size, fmt, depth,
                 clear_color=argb(*rng.integers(0, 256, 4)), clear_z=float(rng.choice([1.0, 1.0, 0.999])),
                 tolerance=tol, note=note)


RANDOM_PS_VERSIONS = ("ps_2_0", "ps_3_0", "ps_2_x")
_RANDOM_PS_VERTEX = np.dtype([("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("rhw", "<f4"), ("c0", "<u4"),
                              ("c1", "<u4"), ("t0", "<f4", 4), ("t1", "<f4", 4)])
_RANDOM_PS_FVF = (lib.D3DFVF_XYZRHW | lib.D3DFVF_DIFFUSE | lib.D3DFVF_SPECULAR | lib.D3DFVF_TEX2
                  | (2 << 16) | (2 << 18))       # D3DFVF_TEXCOORDSIZE4(0) | D3DFVF_TEXCOORDSIZE4(1)


def random_shader_scene(seed):
    """A random pixel shader scene (reproducible from the seed): a program of the bytecode
    generator (d3d9emu.shader.generate: every arithmetic and flow-control instruction of the
    version, predication, relative addressing, texkill) on four random pre-transformed
    triangles with two colours and two float4 texture coordinates, random constants; the
    version cycles through RANDOM_PS_VERSIONS. Many programs discard every pixel (texkill of
    random values) or saturate to one colour; some vary across the triangles. (Random vertex
    shaders are left out: their positions would be random too.)"""
    from ..shader.generate import random_tokens
    from .scene import ShaderCode
    version = RANDOM_PS_VERSIONS[seed % len(RANDOM_PS_VERSIONS)]
    rng = np.random.default_rng(5000 + seed)
    n = 4
    v = np.zeros(3 * n, _RANDOM_PS_VERTEX)
    v["x"], v["y"] = rng.uniform(-8, 40, 3 * n), rng.uniform(-8, 40, 3 * n)
    v["z"], v["rhw"] = rng.uniform(0, 1, 3 * n), rng.uniform(0.2, 2, 3 * n)
    v["c0"] = rng.integers(0, 2 ** 32, 3 * n, dtype=np.uint64).astype(np.uint32)
    v["c1"] = rng.integers(0, 2 ** 32, 3 * n, dtype=np.uint64).astype(np.uint32)
    v["t0"], v["t1"] = rng.uniform(-2, 2, (3 * n, 4)), rng.uniform(-2, 2, (3 * n, 4))
    consts = rng.uniform(-2, 2, (32, 4)).astype(np.float32)
    calls = [NO_CULL, ("SetPixelShader", ShaderCode("ps", random_tokens(seed, version))),
             ("SetPixelShaderConstantF", 0, consts.ravel(), 32)]
    return Scene("random_ps_%d_%s" % (seed, version), [Draw(lib.D3DPT_TRIANGLELIST, n, v, _RANDOM_PS_FVF,
                                                            calls=calls)], 32, 32)


def _random_states(rng, kind):
    calls = [rs(lib.D3DRS_CULLMODE, int(rng.choice([1, 2, 3]))),
             rs(lib.D3DRS_FILLMODE, int(rng.choice([3, 3, 3, 2, 1]))),
             rs(lib.D3DRS_SHADEMODE, int(rng.choice([1, 2, 2, 3]))),
             rs(lib.D3DRS_ZENABLE, int(rng.random() < 0.8)),
             rs(lib.D3DRS_ZFUNC, int(rng.choice([2, 4, 4, 6, 8]))),
             rs(lib.D3DRS_ZWRITEENABLE, int(rng.random() < 0.8)),
             rs(lib.D3DRS_SPECULARENABLE, int(rng.random() < 0.5))]
    if kind == "fragment_ops" or rng.random() < 0.2:
        calls += [rs(lib.D3DRS_ALPHABLENDENABLE, int(rng.random() < 0.7)),
                  rs(lib.D3DRS_SRCBLEND, int(rng.integers(1, 16))), rs(lib.D3DRS_DESTBLEND, int(rng.integers(1, 16))),
                  rs(lib.D3DRS_BLENDOP, int(rng.integers(1, 6))),
                  rs(lib.D3DRS_SEPARATEALPHABLENDENABLE, int(rng.random() < 0.5)),
                  rs(lib.D3DRS_SRCBLENDALPHA, int(rng.integers(1, 16))),
                  rs(lib.D3DRS_DESTBLENDALPHA, int(rng.integers(1, 16))),
                  rs(lib.D3DRS_BLENDOPALPHA, int(rng.integers(1, 6))),
                  rs(lib.D3DRS_BLENDFACTOR, argb(*rng.integers(0, 256, 4))),
                  rs(lib.D3DRS_ALPHATESTENABLE, int(rng.random() < 0.5)),
                  rs(lib.D3DRS_ALPHAFUNC, int(rng.integers(1, 9))), rs(lib.D3DRS_ALPHAREF, int(rng.integers(0, 256))),
                  rs(lib.D3DRS_COLORWRITEENABLE, int(rng.choice([0xF, 0xF, 0x7, 0x8, 0x5])))]
    if rng.random() < 0.25:
        calls += [("SetScissorRect", RECT(int(rng.integers(0, 20)), int(rng.integers(0, 20)), int(rng.integers(20, 70)),
                                          int(rng.integers(20, 70)))), rs(lib.D3DRS_SCISSORTESTENABLE, 1)]
    else:
        calls.append(rs(lib.D3DRS_SCISSORTESTENABLE, 0))
    return calls


def _random_tl(rng, size, calls):
    n = int(rng.integers(1, 25))
    prim = int(rng.choice([lib.D3DPT_TRIANGLELIST, lib.D3DPT_TRIANGLESTRIP, lib.D3DPT_TRIANGLEFAN]))
    nv = 3 * n if prim == lib.D3DPT_TRIANGLELIST else n + 2
    spread = float(rng.choice([size * 0.3, size * 1.2, size * 4.0]))
    xy = rng.uniform(-spread * 0.5, spread * 0.5, (nv, 2)) + size / 2
    if rng.random() < 0.3:
        xy = np.round(xy * 2) / 2                          # on pixel centres and halves
    z = rng.uniform(-0.1, 1.1, nv)
    rhw = rng.choice([1.0, 0.5]) if rng.random() < 0.5 else rng.uniform(0.05, 3.0, nv)
    rhw = np.broadcast_to(rhw, (nv,))
    vs = records(TL, zip(xy[:, 0], xy[:, 1], z, rhw, random_colors(rng, nv)))
    return Draw(prim, n, vs, TL_FVF, calls=calls)


def _random_3d(rng, calls, lit):
    n = int(rng.integers(1, 20))
    prim = int(rng.choice([lib.D3DPT_TRIANGLELIST, lib.D3DPT_TRIANGLESTRIP, lib.D3DPT_TRIANGLEFAN]))
    nv = 3 * n if prim == lib.D3DPT_TRIANGLELIST else n + 2
    p = rng.normal(0, 1.2, (nv, 3))
    nrm = rng.normal(0, 1, (nv, 3))
    vs = records(XYZNCS, [(*p[i], *nrm[i], c, s) for i, (c, s) in enumerate(zip(random_colors(rng, nv),
                                                                               random_colors(rng, nv)))])
    eye = rng.normal(0, 1, 3)
    eye = eye / np.linalg.norm(eye) * rng.uniform(1.5, 6)
    zn = float(rng.choice([0.01, 0.1, 1.0]))
    calls = calls + camera(eye=tuple(eye), at=tuple(rng.normal(0, 0.3, 3)), zn=zn, zf=float(rng.choice([10.0, 100.0, 1e4])),
                           fovy=float(rng.uniform(0.5, 1.6)))
    calls.append(transform(lib.D3DTS_WORLD, rotation_y(rng.uniform(0, 6)) @ scaling(*rng.uniform(0.5, 1.5, 3))))
    calls.append(rs(lib.D3DRS_LIGHTING, int(lit)))
    if lit:
        lights = []
        for i in range(int(rng.integers(0, 9))):
            t = int(rng.choice([1, 2, 3]))
            lights.append(light(t, tuple(rng.uniform(0, 0.7, 4)), tuple(rng.uniform(0, 0.7, 4)), tuple(rng.uniform(0, 0.3, 4)),
                                position=tuple(rng.normal(0, 2, 3)), direction=tuple(rng.normal(0, 1, 3)),
                                range_=float(rng.uniform(1, 10)), falloff=float(rng.choice([0.0, 1.0, 2.0])),
                                att=tuple(rng.uniform(0, 1, 3) + [0.1, 0, 0]),
                                theta=float(rng.uniform(0, 1)), phi=float(rng.uniform(1, 3))))
        calls += lights_calls(lights)
        calls.append(("SetMaterial", material(tuple(rng.uniform(0, 1, 4)), tuple(rng.uniform(0, 1, 4)),
                                              tuple(rng.uniform(0, 1, 4)), tuple(rng.uniform(0, 0.3, 4)),
                                              power=float(rng.choice([0.0, 2.0, 10.0, 60.0])))))
        calls += [rs(lib.D3DRS_AMBIENT, argb(*rng.integers(0, 100, 4))),
                  rs(lib.D3DRS_LOCALVIEWER, int(rng.random() < 0.5)),
                  rs(lib.D3DRS_NORMALIZENORMALS, int(rng.random() < 0.5)),
                  rs(lib.D3DRS_COLORVERTEX, int(rng.random() < 0.7)),
                  rs(lib.D3DRS_DIFFUSEMATERIALSOURCE, int(rng.integers(0, 3))),
                  rs(lib.D3DRS_AMBIENTMATERIALSOURCE, int(rng.integers(0, 3))),
                  rs(lib.D3DRS_SPECULARMATERIALSOURCE, int(rng.integers(0, 3))),
                  rs(lib.D3DRS_EMISSIVEMATERIALSOURCE, int(rng.integers(0, 3)))]
    if rng.random() < 0.5:
        idx = rng.integers(0, nv, nv).astype(np.uint16)
        return Draw(prim, n, vs, XYZNCS_FVF, indices=idx, calls=calls)
    return Draw(prim, n, vs, XYZNCS_FVF, calls=calls)


def _random_lines_points(rng, calls):
    prim = int(rng.choice([lib.D3DPT_LINELIST, lib.D3DPT_LINESTRIP, lib.D3DPT_POINTLIST]))
    n = int(rng.integers(1, 30))
    nv = 2 * n if prim == lib.D3DPT_LINELIST else (n + 1 if prim == lib.D3DPT_LINESTRIP else n)
    p = rng.uniform(-1.5, 1.5, (nv, 3))
    p[:, 2] = rng.uniform(-0.2, 1.2, nv)
    ps = rng.choice([0.5, 1.0, 2.0, 3.3, 7.0], nv)
    vs = records(XYZPC, zip(p[:, 0], p[:, 1], p[:, 2], ps, random_colors(rng, nv)))
    calls = calls + [rs(lib.D3DRS_LIGHTING, 0), rs(lib.D3DRS_LASTPIXEL, int(rng.random() < 0.5)),
                     rs(lib.D3DRS_POINTSIZE_MAX, float(rng.choice([4.0, 64.0])))]
    return Draw(prim, n, vs, XYZPC_FVF, calls=calls)


# ------------------------------------------------------------------------------------ shaders
# Scenes that bind vertex and pixel shaders. They are kept apart from HARD_CASES until the C
# device runs shaders (its VM integration joins them to the comparison): ``python -m
# d3d9emu.compare --shaders`` renders them, and reports the HAL side as missing meanwhile.
SHADER_CASES = {}


def shader_hard(fn):
    SHADER_CASES[fn.__name__] = (fn, (fn.__doc__ or "").strip().split("\n")[0])
    return fn


def shader_case(name):
    return SHADER_CASES[name][0]()


def _asm(kind, src):
    from ..d3dx.shader import D3DXAssembleShader
    from .scene import ShaderCode
    buf, _ = D3DXAssembleShader(src, len(src), None, None, 0)
    data = bytes(buf.GetBufferPointer())
    return ShaderCode(kind, np.frombuffer(data, "<u4"))


class _ConstantRecorder:
    """Stands in for a device under ID3DXConstantTable's setters: records the constant calls."""

    def __init__(self):
        self.calls = []

    def SetVertexShaderConstantF(self, start, data, count):
        self.calls.append(("SetVertexShaderConstantF", start, np.array(data, np.float32).ravel()[:4 * count], count))

    def SetPixelShaderConstantF(self, start, data, count):
        self.calls.append(("SetPixelShaderConstantF", start, np.array(data, np.float32).ravel()[:4 * count], count))


def _fx(name, entry, profile, values):
    """A shader compiled from samples/fx/<name> and the calls that set its constants."""
    import os
    from ..hlsl.api import D3DXCompileShaderFromFile
    from .scene import ShaderCode
    samples = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "samples")
    buf, _, table = D3DXCompileShaderFromFile(os.path.join(samples, "fx", name), None, None, entry, profile, 0)
    rec = _ConstantRecorder()
    for param, value in values.items():
        if table.GetConstantByName(None, param) is None:
            continue
        value = np.asarray(value, np.float32)
        if value.shape == (4, 4):
            table.SetMatrix(rec, param, value)
        else:
            table.SetFloatArray(rec, param, value.ravel(), value.size)
    kind = "vs" if profile.startswith("vs") else "ps"
    return ShaderCode(kind, np.frombuffer(bytes(buf.GetBufferPointer()), "<u4")), rec.calls


def _lit_grid_xyzn(n=8, bump=0.3, seed=3):
    rng = np.random.default_rng(seed)
    xs, ys, zs, idx = grid_mesh(n, 2.0, 0.0)
    zs = zs + rng.uniform(-bump, bump, zs.shape).astype(np.float32)
    normals = rng.normal(size=(len(xs), 3)) * 0.3 + np.array([0, 0, -1.0])
    normals /= np.linalg.norm(normals, axis=1)[:, None]
    v = records(XYZN, [(x, y, z, a, b, c) for (x, y, z), (a, b, c) in zip(zip(xs, ys, zs), normals)])
    return v, idx


def _mat_mul(a, b):
    return (np.asarray(a, np.float64) @ np.asarray(b, np.float64)).astype(np.float32)


@shader_hard
def shader_point_light_vs():
    """The lecture's PointLightVS (samples/fx/pointlight.fx, compiled by d3d9emu's HLSL compiler)
    per vertex on a bumpy grid, a pass-through ps_2_0."""
    v, idx = _lit_grid_xyzn()
    world = rotation_x(0.5)
    view, proj = look_at_lh((0.0, -1.0, -3.5), (0, 0, 0), (0, 1, 0)), perspective_fov_lh(math.pi / 4, 1.0, 1.0, 100.0)
    world_it = np.linalg.inv(world.astype(np.float64)).T.astype(np.float32)
    vs, consts = _fx("pointlight.fx", "PointLightVS", "vs_2_0", {
        "gWorld": world, "gWorldInvTrans": world_it, "gWVP": _mat_mul(_mat_mul(world, view), proj),
        "gEyePosW": [0.0, -1.0, -3.5], "gAmbientMtrl": [0.1, 0.2, 0.6, 1], "gDiffuseMtrl": [0.2, 0.4, 1.0, 1],
        "gSpecMtrl": [1, 1, 1, 1], "gSpecPower": [8.0], "gAmbientLight": [0.4, 0.4, 0.4, 1],
        "gDiffuseLight": [1, 1, 1, 1], "gSpecLight": [1, 1, 1, 1], "gLightPosW": [0.3, 0.5, -1.5],
        "gAttenuation012": [0.2, 0.3, 0.05]})
    ps = _asm("ps", "ps_2_0\ndcl v0\nmov oC0, v0\n")
    calls = [NO_CULL, ("SetVertexShader", vs), ("SetPixelShader", ps)] + consts
    return Scene("shader_point_light_vs", [Draw(lib.D3DPT_TRIANGLELIST, len(idx) // 3, v, XYZN_FVF, indices=idx,
                                                calls=calls)])


@shader_hard
def shader_phong_ps():
    """The lecture's Phong Shading Demo (samples/fx/phong.fx): normals and positions interpolated,
    lighting per pixel in ps_2_0 (normalize, reflect, pow of max(., 0))."""
    v, idx = _lit_grid_xyzn(seed=5)
    world = rotation_y(0.4)
    view, proj = look_at_lh((0.0, 0.0, -3.2), (0, 0, 0), (0, 1, 0)), perspective_fov_lh(math.pi / 4, 1.0, 1.0, 100.0)
    world_it = np.linalg.inv(world.astype(np.float64)).T.astype(np.float32)
    values = {"gWorld": world, "gWorldInverseTranspose": world_it, "gWVP": _mat_mul(_mat_mul(world, view), proj),
              "gEyePosW": [0.0, 0.0, -3.2], "gAmbientMtrl": [0.2, 0.2, 0.2, 1], "gDiffuseMtrl": [0.9, 0.5, 0.2, 1],
              "gSpecularMtrl": [1, 1, 1, 1], "gSpecularPower": [16.0], "gAmbientLight": [0.5, 0.5, 0.5, 1],
              "gDiffuseLight": [1, 1, 1, 1], "gSpecularLight": [1, 1, 1, 1], "gLightVecW": [0.3, 0.4, -0.866]}
    vs, vconsts = _fx("phong.fx", "PhongVS", "vs_2_0", values)
    ps, pconsts = _fx("phong.fx", "PhongPS", "ps_2_0", values)
    calls = [NO_CULL, ("SetVertexShader", vs), ("SetPixelShader", ps)] + vconsts + pconsts
    return Scene("shader_phong_ps", [Draw(lib.D3DPT_TRIANGLELIST, len(idx) // 3, v, XYZN_FVF, indices=idx,
                                          calls=calls)])


def _screen_quad(z=0.5):
    return records(XYZC, [(-1, -1, z, 0xFFFFFFFF), (-1, 1, z, 0xFFFFFFFF), (1, -1, z, 0xFFFFFFFF),
                          (1, 1, z, 0xFFFFFFFF)])


VS3_POSITION = "vs_3_0\ndcl_position v0\ndcl_position o0\nmov o0, v0\n"


@shader_hard
def shader_special_values():
    """rcp, rsq, log, exp, pow, nrm, frc, min/max and the legacy multiply on zeros, huge values,
    denormal-sized results and NaN, per pixel (vPos picks the operands)."""
    ps = _asm("ps", (
        "ps_3_0\ndcl vPos.xy\ndef c0, 0.0625, 0.03125, -4, 0.5\ndef c1, 0, 1, 2, 255\n"
        "mul r0.xy, vPos, c0.x\nfrc r1.xy, r0\nadd r0.xy, r0, -r1\nadd r0.xy, r0, c0.z\n"  # -4 .. 0 in steps
        "mul r2, r0.x, r0.y\nrcp r3.x, r2.x\nrsq r3.y, r0.x\nlog r3.z, r0.y\nexp r3.w, r2.x\n"
        "mul r4.x, r3.x, c1.x\nmul r4.y, r3.y, r0.x\npow r4.z, r0.x, r0.y\nnrm r5.xyz, r0.xyy\n"
        "max r4.w, r3.x, r3.z\nmad r6, r3, c0.y, r4\nmul_sat r6, r6, c0.w\nadd r6.xy, r6, r5\n"
        "mov oC0, r6\n"))
    calls = [("SetVertexShader", _asm("vs", VS3_POSITION)), ("SetPixelShader", ps)]
    return Scene("shader_special_values", [Draw(lib.D3DPT_TRIANGLESTRIP, 2, _screen_quad(), XYZC_FVF, calls=calls)])


@shader_hard
def shader_flow_control():
    """Dynamic flow control per pixel: a loop with break_comp, nested if_comp / else, predicated
    writes, callnz on p0, all driven by vPos."""
    ps = _asm("ps", (
        "ps_3_0\ndcl vPos.xy\ndef c0, 0.015625, 0.5, 0.125, 1\ndef c1, 0, 0.25, 0.75, 0.0625\n"
        "defi i0, 40, 0, 1, 0\n"
        "mul r0.xy, vPos, c0.x\nmov r1, c1.x\n"
        "loop aL, i0\nadd r1.x, r1.x, c1.w\nbreak_ge r1.x, r0.x\nif_lt r1.x, c1.y\nadd r1.y, r1.y, c0.z\nelse\n"
        "add r1.z, r1.z, c1.w\nendif\nendloop\n"
        "setp_gt p0.xy, r0, c0.y\n(p0.x) mov r1.w, c0.w\n(!p0.y) mov r1.z, c1.x\ncallnz l0, p0.y\n"
        "mov oC0, r1\nret\nlabel l0\nmul r1.xyz, r1, c0.y\nret\n"))
    calls = [("SetVertexShader", _asm("vs", VS3_POSITION)), ("SetPixelShader", ps)]
    return Scene("shader_flow_control", [Draw(lib.D3DPT_TRIANGLESTRIP, 2, _screen_quad(), XYZC_FVF, calls=calls)])


@shader_hard
def shader_relative_addressing():
    """A per-vertex palette: mova from the vertex colour picks c[a0.x + 8] (some indices past
    the constants read 0, R20), vs_1_1 mov a0 floors; Gouraud between vertices."""
    rng = np.random.default_rng(21)
    n = 40
    v = records(XYZC, [(x, y, 0.5, c) for x, y, c in zip(rng.uniform(-1, 1, n), rng.uniform(-1, 1, n),
                                                          rng.integers(0, 2 ** 32, n, dtype=np.uint64))])
    palette = [("SetVertexShaderConstantF", 8 + k, [(k * 37 % 11) / 10, (k * 53 % 7) / 6, (k % 5) / 4, 1], 1)
               for k in range(248)]
    vs2 = _asm("vs", "vs_2_0\ndcl_position v0\ndcl_color v1\ndef c0, 300, 0, 0, 0\nmul r0, v1, c0.x\n"
                     "mova a0.x, r0.x\nmov oD0, c[a0.x + 8]\nmov oPos, v0\n")
    vs1 = _asm("vs", "vs_1_1\ndcl_position v0\ndcl_color v1\ndef c0, 250, 0, 0, 0\nmul r0, v1, c0.x\n"
                     "mov a0.x, r0.y\nmov oD0, c[a0.x + 8]\nmov oPos, v0\n")
    draws = [Draw(lib.D3DPT_TRIANGLELIST, 6, v[:18], XYZC_FVF, calls=[NO_CULL, ("SetVertexShader", vs2)] + palette),
             Draw(lib.D3DPT_TRIANGLELIST, 6, v[18:36], XYZC_FVF, calls=[("SetVertexShader", vs1)])]
    return Scene("shader_relative_addressing", draws)


@shader_hard
def shader_texkill_depth():
    """texkill on an interpolated texture coordinate and oDepth written by the pixel shader,
    under a depth test against a second, fixed-function quad."""
    xyzt = np.dtype([("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("u", "<f4"), ("v", "<f4")])
    q = records(xyzt, [(-1, -1, 0.3, -1, -1), (-1, 1, 0.3, -1, 1), (1, -1, 0.3, 1, -1), (1, 1, 0.3, 1, 1)])
    ps = _asm("ps", "ps_2_0\ndcl t0.xy\ndef c0, 0.5, 0.25, 1, 0\ndef c1, 0, 0.5, 1, 1\nmul r0, t0.x, t0.y\n"
                    "add r0, r0, c0.y\ntexkill r0\nmad r1.x, t0.x, c0.y, c0.x\nmov oDepth, r1.x\nmov oC0, c1\n")
    back = _screen_quad(0.45)
    back["color"] = 0xFFC04000
    draws = [Draw(lib.D3DPT_TRIANGLESTRIP, 2, back, XYZC_FVF, calls=[NO_CULL, rs(lib.D3DRS_LIGHTING, 0)]),
             Draw(lib.D3DPT_TRIANGLESTRIP, 2, q, lib.D3DFVF_XYZ | lib.D3DFVF_TEX1, calls=[("SetPixelShader", ps)])]
    return Scene("shader_texkill_depth", draws)


@shader_hard
def shader_vs3_linkage():
    """vs_3_0 outputs in shuffled registers with packed components (two semantics in one
    register), read by a ps_3_0 through its own register numbering; flat shading keeps the
    texture coordinates interpolated."""
    rng = np.random.default_rng(8)
    v = records(XYZC, [(x, y, z, int(c)) for x, y, z, c in zip(rng.uniform(-1, 1, 9), rng.uniform(-1, 1, 9),
                                                                rng.uniform(0.1, 0.9, 9),
                                                                rng.integers(0, 2 ** 32, 9, dtype=np.uint64))])
    vs = _asm("vs", "vs_3_0\ndcl_position v0\ndcl_color v1\ndcl_texcoord2 o7.xy\ndcl_texcoord5 o7.zw\n"
                    "dcl_color0 o3\ndcl_position o9\nmov o9, v0\nmov o3, v1\nmov o7.xy, v0.yx\nmov o7.zw, v1.zw\n")
    ps = _asm("ps", "ps_3_0\ndcl_texcoord5 v4.zw\ndcl_color0 v1\ndcl_texcoord2 v0.xy\nmov r0.xy, v0\n"
                    "mov r0.zw, v4\nmad r0, r0, c0.x, c0.x\nlrp oC0, v1.w, r0, v1\n")
    draws = [Draw(lib.D3DPT_TRIANGLELIST, 3, v, XYZC_FVF,
                  calls=[NO_CULL, ("SetVertexShader", vs), ("SetPixelShader", ps),
                         ("SetPixelShaderConstantF", 0, [0.5, 0, 0, 0], 1), rs(lib.D3DRS_SHADEMODE, lib.D3DSHADE_FLAT)])]
    return Scene("shader_vs3_linkage", draws)


@shader_hard
def shader_ps1x():
    """ps_1_1 - ps_1_4 arithmetic with fixed-function vertices: constants clamped to [-1, 1],
    _bias/_bx2/1-x source modifiers, _x2/_d2 shifts, cnd, co-issue, texcoord."""
    tri = records(XYZC, [(-1, -1, 0.5, 0xFF2080C0), (-1, 1, 0.5, 0xFFC02040), (1, -1, 0.5, 0xFF40C020)])
    tri2 = records(XYZC, [(1, 1, 0.5, 0xFFFF8000), (1, -1, 0.5, 0xFF0080FF), (-1, 1, 0.5, 0xFF808080)])
    ps11 = _asm("ps", "ps_1_1\ndef c0, 2, -0.5, 0.75, 1\nmul_x2 r0, v0, c0\nadd_d2 r1, v0_bias, 1-c0\n"
                      "cnd r0, r0.a, r0, r1\n")
    ps14 = _asm("ps", "ps_1_4\ndef c0, 0.25, 0.5, 0.75, 1\nmov r0.rgb, v0_bx2\n+mov r0.a, c0.b\n"
                      "cnd r0, r0, c0, 1-c0\nmul_x4 r0.rgb, r0, c0.r\n")
    draws = [Draw(lib.D3DPT_TRIANGLELIST, 1, tri, XYZC_FVF, calls=[NO_CULL, rs(lib.D3DRS_LIGHTING, 0),
                                                                  ("SetPixelShader", ps11)]),
             Draw(lib.D3DPT_TRIANGLELIST, 1, tri2, XYZC_FVF, calls=[("SetPixelShader", ps14)])]
    return Scene("shader_ps1x", draws)


@shader_hard
def shader_loops_and_calls():
    """Static flow control in a vertex shader: loop aL with c[aL] reads, rep from int constants
    set by SetVertexShaderConstantI (counts beyond 255 clamp, R21), if b#, nested calls."""
    rng = np.random.default_rng(12)
    v = records(XYZC, [(x, y, 0.5, 0xFF000000) for x, y in zip(rng.uniform(-1, 1, 12), rng.uniform(-1, 1, 12))])
    vs = _asm("vs", "vs_2_0\ndcl_position v0\ndef c0, 0, 0, 0, 0\ndef c1, 0.01, 0.002, 0.0005, 0\nabs r0, v0\n"
                    "loop aL, i0\nadd r0, r0, c[aL + 2]\nendloop\nrep i1\nadd r0, r0, c1\nendrep\nif b0\ncall l0\n"
                    "endif\nmov oD0, r0\nmov oPos, v0\nret\nlabel l0\nmul r0.xyz, r0, c1.x\nadd r0.w, r0.w, c1.y\nret\n")
    consts = [("SetVertexShaderConstantF", 2 + k, [k / 40.0, (k % 3) / 10.0, 0.02, 0.1], 1) for k in range(20)]
    consts += [("SetVertexShaderConstantI", 0, [6, 3, 2, 0], 1), ("SetVertexShaderConstantI", 1, [400, 0, 0, 0], 1),
               ("SetVertexShaderConstantB", 0, [1], 1)]
    draws = [Draw(lib.D3DPT_TRIANGLELIST, 4, v, XYZC_FVF, calls=[NO_CULL, ("SetVertexShader", vs)] + consts)]
    return Scene("shader_loops_and_calls", draws)


# ------------------------------------------------------------------------------------ stencil
def _box(center, size):
    """The 12 triangles of an axis-aligned box, outward faces clockwise seen from outside."""
    cx, cy, cz = center
    sx, sy, sz = (s / 2 for s in size)
    c = [(cx + dx * sx, cy + dy * sy, cz + dz * sz) for dx in (-1, 1) for dy in (-1, 1) for dz in (-1, 1)]
    faces = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    tris = []
    for a, b, cc, d in faces:
        tris += [c[a], c[b], c[cc], c[a], c[cc], c[d]]
    return tris


@hard
def stencil_shadow_volume():
    """Two-sided stencil as in a depth-fail shadow volume: a floor and a box, a volume box
    through both drawn with CW ZFAIL DECR, CCW ZFAIL INCR (no colour, no depth write), then a
    dark quad where the stencil is not 0, in perspective."""
    calls = [NO_CULL, rs(lib.D3DRS_LIGHTING, 0)] + camera(eye=(0.3, 2.5, -4), at=(0, 0, 0), zn=0.5, zf=100.0)
    floor = [(-3, 0, -3, 0xFF80C080), (-3, 0, 3, 0xFF80C080), (3, 0, 3, 0xFF60A060),
             (-3, 0, -3, 0xFF80C080), (3, 0, 3, 0xFF60A060), (3, 0, -3, 0xFF60A060)]
    draws = [Draw(lib.D3DPT_TRIANGLELIST, 2, records(XYZC, floor), XYZC_FVF, calls=calls)]
    box = [(x, y, z, 0xFFC08040) for x, y, z in _box((0.4, 0.5, 0.3), (1, 1, 1))]
    draws.append(Draw(lib.D3DPT_TRIANGLELIST, 12, records(XYZC, box), XYZC_FVF))
    volume = [(x, y, z, 0xFFFFFFFF) for x, y, z in _box((0.9, 0.3, 0.5), (1.4, 3.0, 1.2))]
    vcalls = [rs(lib.D3DRS_STENCILENABLE, 1), rs(lib.D3DRS_TWOSIDEDSTENCILMODE, 1),
              rs(lib.D3DRS_ZWRITEENABLE, 0), rs(lib.D3DRS_COLORWRITEENABLE, 0),
              rs(lib.D3DRS_STENCILFUNC, lib.D3DCMP_ALWAYS), rs(lib.D3DRS_CCW_STENCILFUNC, lib.D3DCMP_ALWAYS),
              rs(lib.D3DRS_STENCILZFAIL, lib.D3DSTENCILOP_DECR), rs(lib.D3DRS_CCW_STENCILZFAIL, lib.D3DSTENCILOP_INCR)]
    draws.append(Draw(lib.D3DPT_TRIANGLELIST, 12, records(XYZC, volume), XYZC_FVF, calls=vcalls))
    shade = tl_triangles([[(0, 0, 0, 1), (64, 0, 0, 1), (64, 64, 0, 1)], [(0, 0, 0, 1), (64, 64, 0, 1), (0, 64, 0, 1)]],
                         [0x80000000] * 6,
                         calls=[rs(lib.D3DRS_COLORWRITEENABLE, 0xF), rs(lib.D3DRS_TWOSIDEDSTENCILMODE, 0),
                                rs(lib.D3DRS_ZENABLE, 0), rs(lib.D3DRS_STENCILFUNC, lib.D3DCMP_NOTEQUAL),
                                rs(lib.D3DRS_STENCILREF, 0), rs(lib.D3DRS_STENCILZFAIL, lib.D3DSTENCILOP_KEEP),
                                rs(lib.D3DRS_ALPHABLENDENABLE, 1), rs(lib.D3DRS_SRCBLEND, lib.D3DBLEND_SRCALPHA),
                                rs(lib.D3DRS_DESTBLEND, lib.D3DBLEND_INVSRCALPHA)])
    draws.append(shade)
    return Scene("stencil_shadow_volume", draws)


@hard
def stencil_ops_masks():
    """Every D3DSTENCILOP on overlapping triangles with masks: REPLACE / INCR / DECR / INVERT /
    INCRSAT / DECRSAT / ZERO passes under STENCILMASK and WRITEMASK, then EQUAL tests with
    several references, an alpha-tested pass and lines."""
    rng = np.random.default_rng(7)
    draws = []
    ops = [lib.D3DSTENCILOP_REPLACE, lib.D3DSTENCILOP_INCR, lib.D3DSTENCILOP_DECR, lib.D3DSTENCILOP_INVERT,
           lib.D3DSTENCILOP_INCRSAT, lib.D3DSTENCILOP_DECRSAT, lib.D3DSTENCILOP_ZERO, lib.D3DSTENCILOP_KEEP]
    for k, op in enumerate(ops * 2):
        tris = [[tuple(rng.uniform(-8, 72, 2)) + (float(rng.uniform(0.1, 0.9)), 1.0) for _ in range(3)]
                for _ in range(3)]
        calls = [NO_CULL, rs(lib.D3DRS_STENCILENABLE, 1), rs(lib.D3DRS_STENCILPASS, op),
                 rs(lib.D3DRS_STENCILZFAIL, ops[(k + 3) % 8]), rs(lib.D3DRS_STENCILFAIL, ops[(k + 5) % 8]),
                 rs(lib.D3DRS_STENCILFUNC, [lib.D3DCMP_ALWAYS, lib.D3DCMP_GREATER, lib.D3DCMP_LESSEQUAL][k % 3]),
                 rs(lib.D3DRS_STENCILREF, int(rng.integers(0, 256))), rs(lib.D3DRS_STENCILMASK, [0xFF, 0x3C][k % 2]),
                 rs(lib.D3DRS_STENCILWRITEMASK, [0xFF, 0xF0, 0x0F][k % 3]),
                 rs(lib.D3DRS_ALPHATESTENABLE, int(k % 4 == 1)), rs(lib.D3DRS_ALPHAREF, 0x70),
                 rs(lib.D3DRS_ALPHAFUNC, lib.D3DCMP_GREATER)]
        colors = [argb(*(int(v) for v in rng.integers(0, 256, 3)), int(rng.integers(0, 256))) for _ in range(9)]
        draws.append(tl_triangles(tris, colors, calls=calls))
    lines = records(TL, [(float(rng.uniform(0, 64)), float(rng.uniform(0, 64)), 0.3, 1.0, 0xFFFFFFFF)
                         for _ in range(16)])
    draws.append(Draw(lib.D3DPT_LINELIST, 8, lines, TL_FVF,
                      calls=[rs(lib.D3DRS_STENCILPASS, lib.D3DSTENCILOP_INVERT), rs(lib.D3DRS_STENCILFUNC, lib.D3DCMP_ALWAYS),
                             rs(lib.D3DRS_ALPHATESTENABLE, 0)]))
    for k, ref in enumerate([0, 1, 0x10, 0xFF]):
        x0 = 16 * k
        draws.append(tl_triangles([[(x0, 0, 0, 1), (x0 + 16, 0, 0, 1), (x0 + 16, 64, 0, 1)],
                                   [(x0, 0, 0, 1), (x0 + 16, 64, 0, 1), (x0, 64, 0, 1)]],
                                  [0xFF0000FF | (k * 0x3F << 16)] * 6,
                                  calls=[rs(lib.D3DRS_STENCILFUNC, lib.D3DCMP_EQUAL), rs(lib.D3DRS_STENCILREF, ref),
                                         rs(lib.D3DRS_STENCILMASK, 0xFF), rs(lib.D3DRS_STENCILPASS, lib.D3DSTENCILOP_KEEP),
                                         rs(lib.D3DRS_STENCILZFAIL, lib.D3DSTENCILOP_KEEP),
                                         rs(lib.D3DRS_STENCILFAIL, lib.D3DSTENCILOP_KEEP), rs(lib.D3DRS_ZENABLE, 0)]))
    return Scene("stencil_ops_masks", draws)
