"""Rasterization: which pixels a triangle, line or point covers, and its varyings there.

Everything about *coverage* is exact integer arithmetic, so the reference device and the C
device agree pixel for pixel:

* **Snapping.** A screen position s snaps to X = floor(256 s + 1/2): 8 bits of sub-pixel
  precision (D3D9EMU_SUBPIXEL_BITS). All coverage decisions use the snapped integers only.
* **Pixel centres are at integer coordinates** (D3D9, not D3D10): pixel (i, j) is sampled at
  (256 i, 256 j) in snapped units.
* **Orientation.** The signed area A = (X1 - X0)(Y2 - Y0) - (X2 - X0)(Y1 - Y0) is positive for
  a triangle that is clockwise on screen (y grows downward). A == 0 draws nothing.
* **Edge functions.** For an edge a -> b of a clockwise triangle,
  E(p) = (bx - ax)(py - ay) - (by - ay)(px - ax) is positive on the inside. A pixel is covered
  when E > 0 for all three edges, or E == 0 on a *top* edge (horizontal, dy == 0 with dx > 0:
  the interior is below) or a *left* edge (dy < 0) — the top-left rule, which makes triangles
  that share an edge cover each pixel on it exactly once.
* **Lines** use the diamond-exit rule: along the major axis the pixel at integer position i is
  drawn when the line leaves its diamond |x - i| + |y - j| < 1/2, i.e. for start < i + 1/2 <=
  end (walking in +i; mirrored when walking in -i); D3DRS_LASTPIXEL adds one more pixel, the
  one holding the end point. The minor coordinate is the line's, rounded half up.
* **Points** are squares of side s centred on the snapped position: pixel i is lit when
  X - 256 s/2 <= 256 i < X + 256 s/2 (half-size snapped too), and likewise for j.

Triangles are rasterized in batches (``Triangles``, ``triangle_fragments``): every triangle of a
batch is tested at the pixel centres of its own bounding box, all at once; lines and points one
at a time.

Interpolation is perspective-correct, in float64, from the snapped positions. The barycentric
weight l_k of vertex k at a pixel is the edge function of the opposite edge divided by A —
exact integers divided once. Depth is affine in screen space (z/w is linear on the screen);
the varyings are weighted by 1/w, m_k = l_k rhw_k / sum(l rhw), which is the affine l_k when
the three rhw are equal (and is then computed that way). See ``interpolate``.
"""
import numpy as np

from .state import GUARD_BAND, MAX_POINT_SIZE, SUBPIXEL

HALF = SUBPIXEL // 2


def screen_ok(p):
    """Whether rasterization accepts a screen position: within twice the guard band (16384
    pixels), which keeps every snapped product inside 64 bits. Clipping leaves positions in
    the guard band up to rounding; only a degenerate cut — on w == 0 where an edge passes
    through the clip-space origin, or from in + t (out - in) cancelling when the ends' w differ
    enormously — lands elsewhere (or on NaN). Triangles, lines and points with such a corner
    are not drawn (and count as zero area for culling)."""
    limit = 2.0 * GUARD_BAND
    return bool(abs(p.sx) <= limit and abs(p.sy) <= limit)      # False for NaN too


def snap(s):
    """Screen coordinate (float) -> snapped integer, floor(256 s + 1/2), as a Python int."""
    return int(np.floor(float(s) * SUBPIXEL + 0.5))


def ceil_div(n, d):
    return -((-n) // d)


def signed_area(X, Y):
    """Twice the signed area of the snapped triangle; > 0 when clockwise on screen."""
    return (X[1] - X[0]) * (Y[2] - Y[0]) - (X[2] - X[0]) * (Y[1] - Y[0])


def snapped_area(corners):
    """signed_area of three ScreenVertex after snapping; 0 when a corner is not screen_ok."""
    if not all(screen_ok(p) for p in corners):
        return 0
    return signed_area([snap(p.sx) for p in corners], [snap(p.sy) for p in corners])


class ScreenVertex:
    """A vertex ready for rasterization: screen sx, sy, depth sz, rhw and its varyings."""

    __slots__ = ("sx", "sy", "sz", "rhw", "vary")

    def __init__(self, sx, sy, sz, rhw, vary):
        self.sx, self.sy, self.sz, self.rhw, self.vary = float(sx), float(sy), float(sz), float(rhw), vary


class Fragments:
    """Pixels produced by primitives, in primitive order (each primitive's pixels distinct):
    x, y (int64), depth z (float64) and the interpolated varyings (m, k). ``quad``, when the
    draw samples textures (state.needs_quads): (m, 4, k) the varyings at the four pixels of
    each fragment's 2x2 quad, (x0, y0), (x0 + 1, y0), (x0, y0 + 1), (x0 + 1, y0 + 1) with
    x0 = x & ~1, y0 = y & ~1 - a triangle's plane extended past its edges (helper pixels);
    for lines and points every corner holds the fragment's own varyings (no derivatives).
    ``ccw``, for triangles: whether each fragment's triangle is counter-clockwise on screen
    (bool; None: all clockwise, as lines and points are - two-sided stencil reads it)."""

    __slots__ = ("x", "y", "z", "vary", "quad", "ccw")

    def __init__(self, x, y, z, vary, quad=None, ccw=None):
        self.x, self.y, self.z, self.vary, self.quad, self.ccw = x, y, z, vary, quad, ccw

    def select(self, keep):
        return Fragments(self.x[keep], self.y[keep], self.z[keep], self.vary[keep],
                         None if self.quad is None else self.quad[keep],
                         None if self.ccw is None else self.ccw[keep])

    def __len__(self):
        return len(self.x)


class Triangles:
    """Triangles waiting to be rasterized together, in primitive order: per triangle the three
    ScreenVertex and, for D3DSHADE_FLAT, the provoking vertex's varyings. ``columns``: the
    varyings flat shading applies to (a bool mask; None for all of them)."""

    def __init__(self, flat, columns=None):
        self.flat = flat
        self.columns = columns
        self.corners, self.provoking = [], []

    def add(self, corners, flat_vary=None):
        self.corners.append(corners)
        self.provoking.append(flat_vary)

    def __len__(self):
        return len(self.corners)


def triangles_coverage(X, Y, rect):
    """Pixels covered by clockwise snapped triangles (A > 0) inside rect = (x0, y0, x1, y1).

    X, Y: (m, 3) int64 corners. Every triangle is tested at the pixel centres of its snapped
    bounding box (clipped to the rectangle). Returns (tiles, boxed): ``tiles`` yields, tile by
    tile in order, (tri, i, j, weights): for each covered pixel its triangle's index
    (ascending), column, row and the (n, 3) barycentric weights of the triangle's corners
    there; ``boxed`` says per triangle whether its box held any pixel centre at all. A tile
    holds at most TILE_PIXELS candidates, so memory stays bounded for any triangle size."""
    area = (X[:, 1] - X[:, 0]) * (Y[:, 2] - Y[:, 0]) - (X[:, 2] - X[:, 0]) * (Y[:, 1] - Y[:, 0])
    assert (area > 0).all()
    rx0, ry0, rx1, ry1 = rect
    i0 = np.maximum(-((-X.min(axis=1)) // SUBPIXEL), rx0)
    i1 = np.minimum(X.max(axis=1) // SUBPIXEL, rx1 - 1)
    j0 = np.maximum(-((-Y.min(axis=1)) // SUBPIXEL), ry0)
    j1 = np.minimum(Y.max(axis=1) // SUBPIXEL, ry1 - 1)
    width, height = np.maximum(i1 - i0 + 1, 0), np.maximum(j1 - j0 + 1, 0)
    boxed = (width > 0) & (height > 0)
    tiles = (_covered_pixels(X, Y, area, tri, i, j) for tri, i, j in _candidate_tiles(i0, j0, width, height))
    return tiles, boxed


# Candidate pixels tested at once: the arrays of one tile stay near 25 MB however large the
# triangles are (a full-screen triangle's box alone was 893 MiB of float64 before).
TILE_PIXELS = 1 << 18


def _candidate_tiles(i0, j0, width, height):
    """The candidate pixels, in order (box of triangle 0 row by row, then triangle 1, ...), as
    (tri, i, j) tiles of at most TILE_PIXELS pixels: whole boxes of small triangles together,
    bands of rows of a large one."""
    size = width * height
    t, n = 0, len(size)
    while t < n:
        if size[t] > TILE_PIXELS:
            rows = max(1, TILE_PIXELS // int(width[t]))
            for r0 in range(0, int(height[t]), rows):
                r1 = min(int(height[t]), r0 + rows)
                k = np.arange((r1 - r0) * int(width[t]))
                yield (np.full(len(k), t), i0[t] + k % width[t], j0[t] + r0 + k // width[t])
            t += 1
            continue
        # the run of triangles [t, u) whose boxes fit one tile
        cum = np.cumsum(size[t:])
        u = t + max(1, int(np.searchsorted(cum, TILE_PIXELS, side="right")))
        sz = size[t:u]
        tri = np.repeat(np.arange(t, u), sz)
        k = np.arange(len(tri)) - np.repeat(np.cumsum(sz) - sz, sz)
        yield tri, i0[tri] + k % width[tri], j0[tri] + k // width[tri]
        t = u


def _covered_pixels(X, Y, area, tri, i, j):
    """The candidates (tri, i, j) a triangle covers, with their barycentric weights."""
    px, py = i * SUBPIXEL, j * SUBPIXEL
    covered = np.ones(len(tri), bool)
    edge_values = []
    for a, b in ((0, 1), (1, 2), (2, 0)):
        ax, ay = X[tri, a], Y[tri, a]
        dx, dy = X[tri, b] - ax, Y[tri, b] - ay
        E = dx * (py - ay) - dy * (px - ax)
        top_left = (dy < 0) | ((dy == 0) & (dx > 0))
        covered &= (E > 0) | ((E == 0) & top_left)
        edge_values.append(E)
    # Edge 0->1 is opposite corner 2, 1->2 opposite corner 0, 2->0 opposite corner 1.
    E01, E12, E20 = (e[covered] for e in edge_values)
    tri = tri[covered]
    weights = np.stack([E12, E20, E01], axis=1).astype(np.float64) / area[tri, None].astype(np.float64)
    return tri, i[covered], j[covered], weights


def interpolate(weights, values, rhw):
    """Perspective-correct interpolation at pixels with barycentric weights (n, 3) of corner
    values (n, 3, k), the corners' 1/w being rhw (n, 3).

    Written relative to corner 0, value = a0 + m1 (a1 - a0) + m2 (a2 - a0), so that a value
    equal at the three corners comes out exactly equal everywhere (a depth of exactly 0.5 is
    a rounding tie of D24: noise of 1e-17 would decide it). The weights m are the screen
    barycentrics l, corrected for perspective, m_k = l_k rhw_k / sum(l rhw) — or l itself where
    the three rhw are equal."""
    lw = weights * rhw
    total = lw[:, 0] + lw[:, 1] + lw[:, 2]
    affine = (rhw[:, 0] == rhw[:, 1]) & (rhw[:, 1] == rhw[:, 2])
    m1 = np.where(affine, weights[:, 1], lw[:, 1] / total)
    m2 = np.where(affine, weights[:, 2], lw[:, 2] / total)
    a0, a1, a2 = values[:, 0], values[:, 1], values[:, 2]
    return a0 + m1[:, None] * (a1 - a0) + m2[:, None] * (a2 - a0)


def triangle_fragments(state, batch):
    """Rasterize a Triangles batch (culling already decided by the caller, which also checked
    A != 0). Returns (the Fragments of the triangles, in order, as a generator of tiles - each
    to be used before the next is made, so memory stays bounded - and how many triangles had a
    pixel centre of the raster rectangle in their bounding box: the C device's "rasterized"
    count)."""
    X = np.array([[snap(p.sx) for p in c] for c in batch.corners], np.int64)
    Y = np.array([[snap(p.sy) for p in c] for c in batch.corners], np.int64)
    corners = [list(c) for c in batch.corners]
    ccw = np.zeros(len(corners), bool)
    for t, c in enumerate(corners):                  # walk every triangle clockwise
        if (X[t, 1] - X[t, 0]) * (Y[t, 2] - Y[t, 0]) - (X[t, 2] - X[t, 0]) * (Y[t, 1] - Y[t, 0]) < 0:
            ccw[t] = True
            corners[t] = [c[0], c[2], c[1]]
            X[t] = X[t, [0, 2, 1]]
            Y[t] = Y[t, [0, 2, 1]]
    tiles, boxed = triangles_coverage(X, Y, state.rect)
    sz = np.array([[p.sz for p in c] for c in corners])
    values = np.array([[p.vary for p in c] for c in corners])
    rhw = np.array([[p.rhw for p in c] for c in corners])
    provoking = np.stack(batch.provoking) if batch.flat else None
    needs_quads = getattr(state, "needs_quads", False)

    def fragments():
        for tri, i, j, weights in tiles:
            with np.errstate(invalid="ignore", over="ignore", divide="ignore"):
                # depth is affine on the screen (z/w is linear in screen space)
                z = interpolate(weights, sz[tri, :, None], np.ones((len(tri), 3)))[:, 0]
                if batch.flat and batch.columns is None:
                    vary = provoking[tri]
                else:
                    vary = interpolate(weights, values[tri], rhw[tri])
                    if batch.flat:
                        cols = batch.columns
                        vary[:, cols] = provoking[tri][:, cols]
                quad = _quad_varyings(X, Y, tri, i, j, values[tri], rhw[tri], vary) if needs_quads else None
            yield Fragments(i, j, z, vary, quad, ccw[tri])
    return fragments(), int(boxed.sum())


def _quad_varyings(X, Y, tri, i, j, values, rhw, vary):
    """The varyings at the four pixels of each fragment's 2x2 quad (Fragments.quad): the same
    barycentric formula as coverage, at pixel centres inside or outside the triangle; the
    fragment's own pixel keeps its value exactly (flat columns included)."""
    area = ((X[:, 1] - X[:, 0]) * (Y[:, 2] - Y[:, 0]) - (X[:, 2] - X[:, 0]) * (Y[:, 1] - Y[:, 0]))[tri]
    quad = np.empty((len(i), 4, vary.shape[1]))
    x0, y0 = i & ~1, j & ~1
    for q, (dx_, dy_) in enumerate(((0, 0), (1, 0), (0, 1), (1, 1))):
        px, py = (x0 + dx_) * SUBPIXEL, (y0 + dy_) * SUBPIXEL
        e = []
        for a, b in ((0, 1), (1, 2), (2, 0)):
            ax, ay = X[tri, a], Y[tri, a]
            e.append((X[tri, b] - ax) * (py - ay) - (Y[tri, b] - ay) * (px - ax))
        w = np.stack([e[1], e[2], e[0]], axis=1).astype(np.float64) / area[:, None].astype(np.float64)
        quad[:, q] = interpolate(w, values, rhw)
    own = (j & 1) * 2 + (i & 1)
    quad[np.arange(len(i)), own] = vary
    return quad


def line_fragments(state, a, b, flat_vary=None):
    """Rasterize the line a -> b (ScreenVertex) with the diamond-exit rule (module docstring).
    Pixels outside the raster rectangle across the minor axis are left for the fragment stage
    to drop. Returns Fragments."""
    nothing = Fragments(np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0), np.zeros((0, len(a.vary))))
    if not (screen_ok(a) and screen_ok(b)):
        return nothing
    X0, Y0, X1, Y1 = snap(a.sx), snap(a.sy), snap(b.sx), snap(b.sy)
    DX, DY = X1 - X0, Y1 - Y0
    if DX == 0 and DY == 0:
        return nothing
    x_major = abs(DX) >= abs(DY)
    M0, M1, m0 = (X0, X1, Y0) if x_major else (Y0, Y1, X0)
    dM, dm = (DX, DY) if x_major else (DY, DX)
    extra = 1 if state.last_pixel else 0
    rx0, ry0, rx1, ry1 = state.rect
    lo, hi = (rx0, rx1 - 1) if x_major else (ry0, ry1 - 1)
    if dM > 0:
        # pixels i with M0 < 256 i + 128 <= M1, then one more for the last pixel
        first = (M0 - HALF) // SUBPIXEL + 1
        last = (M1 - HALF) // SUBPIXEL + extra
        first, last = max(first, lo), min(last, hi)
        major = np.arange(first, last + 1, dtype=np.int64)
    else:
        # walking toward -i: pixels i with M1 <= 256 i - 128 < M0
        first = ceil_div(M0 + HALF, SUBPIXEL) - 1
        last = ceil_div(M1 + HALF, SUBPIXEL) - extra
        first, last = min(first, hi), max(last, lo)
        major = np.arange(first, last - 1, -1, dtype=np.int64)
    # minor coordinate: floor(m(i) + 1/2) with m(i) = m0 + (256 i - M0) dm / dM, exactly
    sign = 1 if dM > 0 else -1
    num = (m0 * dM + (major * SUBPIXEL - M0) * dm + HALF * dM) * sign
    minor = num // (SUBPIXEL * dM * sign)
    # parameter along the line at the pixel's major coordinate
    s = np.clip((major * SUBPIXEL - M0).astype(np.float64) / float(dM), 0.0, 1.0)
    z = a.sz + s * (b.sz - a.sz)
    cols = getattr(state, "flat_columns", None)
    if flat_vary is not None and cols is None:
        vary = np.broadcast_to(flat_vary, (len(major), len(flat_vary)))
    else:
        with np.errstate(invalid="ignore", over="ignore", divide="ignore"):
            iw = a.rhw + s * (b.rhw - a.rhw)
            pa, pb = a.vary * a.rhw, b.vary * b.rhw
            vary = (pa + s[:, None] * (pb - pa)) / iw[:, None]
        if flat_vary is not None:
            vary[:, cols] = np.asarray(flat_vary)[cols]
    x, y = (major, minor) if x_major else (minor, major)
    return Fragments(x, y, z, vary, _flat_quad(state, vary))


def _flat_quad(state, vary):
    """Lines and points: every quad corner holds the fragment's varyings (Fragments.quad)."""
    if not getattr(state, "needs_quads", False):
        return None
    return np.repeat(np.asarray(vary, np.float64)[:, None, :], 4, axis=1)


def point_size(state, psize):
    """The rendered size of a point: D3DRS_POINTSIZE or the vertex PSIZE, clamped to
    [POINTSIZE_MIN, POINTSIZE_MAX] and to the device maximum (256). None for no point (NaN or
    not positive). Comparisons are done on float32 values, as the states store them."""
    size = np.float32(psize)
    if np.isnan(size):
        return None
    if size < np.float32(state.point_min):
        size = np.float32(state.point_min)
    if size > np.float32(state.point_max):
        size = np.float32(state.point_max)
    if size > MAX_POINT_SIZE:
        size = np.float32(MAX_POINT_SIZE)
    if not size > 0.0:
        return None
    return float(size)


def point_fragments(state, p, psize, vary):
    """The square of a point (ScreenVertex p) of the given PSIZE. Returns Fragments."""
    size = point_size(state, psize)
    nothing = Fragments(np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0), np.zeros((0, len(vary))))
    if size is None or not screen_ok(p):
        return nothing
    half = int(np.floor(size * HALF + 0.5))
    X, Y = snap(p.sx), snap(p.sy)
    rx0, ry0, rx1, ry1 = state.rect
    # X - half <= 256 i < X + half
    i0, i1 = max(ceil_div(X - half, SUBPIXEL), rx0), min(ceil_div(X + half, SUBPIXEL) - 1, rx1 - 1)
    j0, j1 = max(ceil_div(Y - half, SUBPIXEL), ry0), min(ceil_div(Y + half, SUBPIXEL) - 1, ry1 - 1)
    if i0 > i1 or j0 > j1:
        return nothing
    jj, ii = np.mgrid[j0:j1 + 1, i0:i1 + 1]
    m = ii.size
    vary = np.broadcast_to(vary, (m, len(vary)))
    return Fragments(ii.ravel().astype(np.int64), jj.ravel().astype(np.int64), np.full(m, p.sz), vary,
                     _flat_quad(state, vary))
