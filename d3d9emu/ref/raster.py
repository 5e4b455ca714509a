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

Interpolation is perspective-correct, in float64, from the snapped positions. The barycentric
weight l_k of vertex k at a pixel is the edge function of the opposite edge divided by A —
exact integers divided once. Depth is affine in screen space (z/w is linear on the screen);
the varyings are weighted by 1/w, m_k = l_k rhw_k / sum(l rhw), which is the affine l_k when
the three rhw are equal (and is then computed that way). See ``interpolate``.
"""
import numpy as np

from .state import SUBPIXEL, MAX_POINT_SIZE

HALF = SUBPIXEL // 2


def snap(s):
    """Screen coordinate (float) -> snapped integer, floor(256 s + 1/2), as a Python int."""
    return int(np.floor(float(s) * SUBPIXEL + 0.5))


def ceil_div(n, d):
    return -((-n) // d)


def signed_area(X, Y):
    """Twice the signed area of the snapped triangle; > 0 when clockwise on screen."""
    return (X[1] - X[0]) * (Y[2] - Y[0]) - (X[2] - X[0]) * (Y[1] - Y[0])


class ScreenVertex:
    """A vertex ready for rasterization: screen sx, sy, depth sz, rhw and its varyings."""

    __slots__ = ("sx", "sy", "sz", "rhw", "vary")

    def __init__(self, sx, sy, sz, rhw, vary):
        self.sx, self.sy, self.sz, self.rhw, self.vary = float(sx), float(sy), float(sz), float(rhw), vary


class Fragments:
    """Pixels produced by one primitive (all distinct): x, y (int64), depth z (float64) and the
    interpolated varyings (m, k)."""

    __slots__ = ("x", "y", "z", "vary")

    def __init__(self, x, y, z, vary):
        self.x, self.y, self.z, self.vary = x, y, z, vary

    def __len__(self):
        return len(self.x)


def triangle_coverage(X, Y, rect):
    """Pixels covered by a clockwise snapped triangle (A > 0) inside rect = (x0, y0, x1, y1).

    Returns (i, j, weights): pixel columns and rows (int64 arrays) and the (m, 3) barycentric
    weights of the three vertices at those pixel centres; None when no pixel centre of the
    rectangle lies in the triangle's bounding box."""
    area = signed_area(X, Y)
    assert area > 0
    rx0, ry0, rx1, ry1 = rect
    # Candidate pixels: centres inside the snapped bounding box, within the raster rectangle.
    i0 = max(ceil_div(min(X), SUBPIXEL), rx0)
    i1 = min(max(X) // SUBPIXEL, rx1 - 1)
    j0 = max(ceil_div(min(Y), SUBPIXEL), ry0)
    j1 = min(max(Y) // SUBPIXEL, ry1 - 1)
    if i0 > i1 or j0 > j1:
        return None
    jj, ii = np.mgrid[j0:j1 + 1, i0:i1 + 1]
    ii, jj = ii.ravel().astype(np.int64), jj.ravel().astype(np.int64)
    px, py = ii * SUBPIXEL, jj * SUBPIXEL
    covered = np.ones(ii.shape, bool)
    edge_values = []
    for a, b in ((0, 1), (1, 2), (2, 0)):
        dx, dy = X[b] - X[a], Y[b] - Y[a]
        E = dx * (py - Y[a]) - dy * (px - X[a])
        top_left = dy < 0 or (dy == 0 and dx > 0)
        covered &= (E > 0) | ((E == 0) & top_left)
        edge_values.append(E)
    # Edge 0->1 is opposite vertex 2, 1->2 opposite 0, 2->0 opposite 1.
    E01, E12, E20 = (e[covered] for e in edge_values)
    weights = np.stack([E12, E20, E01], axis=1).astype(np.float64) / float(area)
    return ii[covered], jj[covered], weights


def interpolate(weights, values, rhw):
    """Perspective-correct interpolation of per-vertex values (3, k) at pixels with the given
    barycentric weights (m, 3); rhw (3,) are the vertices' 1/w.

    Written relative to vertex 0, value = a0 + m1 (a1 - a0) + m2 (a2 - a0), so that a value
    equal at the three vertices comes out exactly equal everywhere (a depth of exactly 0.5 is
    a rounding tie of D24: noise of 1e-17 would decide it). The weights m are the screen
    barycentrics l, corrected for perspective, m_k = l_k rhw_k / sum(l rhw) — or l itself when
    the three rhw are equal."""
    if rhw[0] == rhw[1] == rhw[2]:
        m1, m2 = weights[:, 1], weights[:, 2]
    else:
        lw = weights * rhw
        total = lw[:, 0] + lw[:, 1] + lw[:, 2]
        m1, m2 = lw[:, 1] / total, lw[:, 2] / total
    return values[0] + m1[:, None] * (values[1] - values[0]) + m2[:, None] * (values[2] - values[0])


def triangle_fragments(state, v, flat_vary=None):
    """Rasterize a triangle of three ScreenVertex, already known to be drawn (culling done by
    the caller, which also checks A != 0). flat_vary: the provoking vertex's varyings for
    D3DSHADE_FLAT, else None. Returns Fragments, or None when the triangle's bounding box
    holds no pixel centre of the raster rectangle."""
    X = [snap(p.sx) for p in v]
    Y = [snap(p.sy) for p in v]
    if signed_area(X, Y) < 0:                 # walk every triangle clockwise
        v = [v[0], v[2], v[1]]
        X = [X[0], X[2], X[1]]
        Y = [Y[0], Y[2], Y[1]]
    covered = triangle_coverage(X, Y, state.rect)
    if covered is None:
        return None
    i, j, weights = covered
    # depth is affine on the screen (z/w is linear in screen space)
    z = interpolate(weights, np.array([[p.sz] for p in v]), np.ones(3))[:, 0]
    if flat_vary is not None:
        vary = np.broadcast_to(flat_vary, (len(i), len(flat_vary)))
    else:
        values = np.stack([p.vary for p in v])
        rhw = np.array([p.rhw for p in v])
        with np.errstate(invalid="ignore", over="ignore", divide="ignore"):
            vary = interpolate(weights, values, rhw)
    return Fragments(i, j, z, vary)


def line_fragments(state, a, b, flat_vary=None):
    """Rasterize the line a -> b (ScreenVertex) with the diamond-exit rule (module docstring).
    Pixels outside the raster rectangle across the minor axis are left for the fragment stage
    to drop. Returns Fragments."""
    X0, Y0, X1, Y1 = snap(a.sx), snap(a.sy), snap(b.sx), snap(b.sy)
    DX, DY = X1 - X0, Y1 - Y0
    if DX == 0 and DY == 0:
        return Fragments(np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0), np.zeros((0, len(a.vary))))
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
    if flat_vary is not None:
        vary = np.broadcast_to(flat_vary, (len(major), len(flat_vary)))
    else:
        with np.errstate(invalid="ignore", over="ignore", divide="ignore"):
            iw = a.rhw + s * (b.rhw - a.rhw)
            pa, pb = a.vary * a.rhw, b.vary * b.rhw
            vary = (pa + s[:, None] * (pb - pa)) / iw[:, None]
    x, y = (major, minor) if x_major else (minor, major)
    return Fragments(x, y, z, vary)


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
    if size is None:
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
    return Fragments(ii.ravel().astype(np.int64), jj.ravel().astype(np.int64), np.full(m, p.sz),
                     np.broadcast_to(vary, (m, len(vary))))
