"""Geometry of the D3DX shape meshes and D3DXComputeNormals, as plain numpy arrays.

Every shape function returns ``(vertices, faces)``:

* ``vertices``: float32, shape (V, 6) = position xyz, normal xyz, i.e. the
  D3DFVF_XYZ | D3DFVF_NORMAL layout (24 bytes per vertex, C-contiguous);
* ``faces``: uint16, shape (F, 3), three indices per triangle.

The frame is left-handed and every face is clockwise seen from outside:
``cross(v1 - v0, v2 - v0)`` points outward, so the faces survive the default
D3DCULL_CCW (docs/behaviour.md §2.1, §8). Invalid parameters raise ``ValueError``; the mesh
wrapper maps that to D3DERR_INVALIDCALL.

Box, polygon, sphere, cylinder and torus reproduce the vertex and face order of
native D3DX / Wine (docs/behaviour.md §8.1-8.5), including float32 arithmetic: angles of the
sphere, cylinder and torus advance by repeated float32 addition (``angle += step``),
the polygon uses ``i * step``. sinf/cosf are computed in float64 and rounded to
float32 (in effect the correctly rounded results), so the output does not depend on
the platform's libm; a C sinf agrees to within an ulp (docs/behaviour.md §8: compare with ~1e-5).

The teapot is tessellated here from Newell's Bezier patches; D3DX's own teapot
counts are unverified (docs/behaviour.md §8.6), so it is not claimed to match them.
"""
import operator

import numpy as np

from . import teapot_data

__all__ = ["box", "polygon", "sphere", "cylinder", "torus", "teapot",
           "compute_normals", "adjacency_to_point_reps", "TEAPOT_DIVISIONS"]

_F32 = np.float32
# D3DX_PI is the float constant 3.141592654f.
_PI = _F32(3.141592654)
# 16-bit index buffers (docs/behaviour.md §8 common) cannot address more vertices than this.
_MAX_VERTICES = 0xFFFF + 1


# --------------------------------------------------------------------------------------
# helpers

def _nonneg(name, value):
    """A FLOAT parameter that must not be negative (the native test is ``value < 0``)."""
    try:
        v = _F32(value)
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be a number (FLOAT), not {type(value).__name__}") from None
    if v < 0:
        raise ValueError(f"{name} must be >= 0 (got {value!r})")
    return v


def _count(name, value, minimum):
    """A UINT parameter with a lower limit."""
    try:
        v = operator.index(value)
    except TypeError:
        raise TypeError(f"{name} must be an integer (UINT), not {type(value).__name__}") from None
    if v < minimum:
        raise ValueError(f"{name} must be >= {minimum} (got {v})")
    return v


def _check_vertex_count(shape, n):
    if n > _MAX_VERTICES:
        raise ValueError(f"{shape} needs {n} vertices; 16-bit indices address at most "
                         f"{_MAX_VERTICES}")


def _sincosf(angles):
    """sinf/cosf of float32 angles, correctly rounded to float32."""
    a = np.asarray(angles, dtype=_F32).astype(np.float64)
    return np.sin(a).astype(_F32), np.cos(a).astype(_F32)


def _accumulate(start, step, n):
    """``n`` float32 values start, start+step, ... by repeated float32 addition (§8)."""
    out = np.empty(n, dtype=_F32)
    value, step = _F32(start), _F32(step)
    for i in range(n):
        out[i] = value
        value = _F32(value + step)
    return out


def _normalize_f32(v):
    """D3DXVec3Normalize on rows of a float32 (..., 3) array; zero stays zero."""
    v = np.asarray(v, dtype=_F32)
    length = np.sqrt(v[..., 0] * v[..., 0] + v[..., 1] * v[..., 1] + v[..., 2] * v[..., 2])
    safe = np.where(length == 0, _F32(1), length)
    return np.where(length[..., None] == 0, _F32(0), v / safe[..., None]).astype(_F32)


def _pack(positions, normals, faces):
    vertices = np.empty((len(positions), 6), dtype=_F32)
    vertices[:, :3] = positions
    vertices[:, 3:] = normals
    return vertices, np.ascontiguousarray(faces, dtype=np.uint16).reshape(-1, 3)


def _ring_order(slices):
    """Slice s and its predecessor p, in the order the native loops emit them.

    The faces for s = 1..slices-1 come first and the closing face (s = 0, p = slices-1)
    last (§8.3, §8.4).
    """
    s = np.r_[1:slices, 0]
    return s, (s - 1) % slices


# --------------------------------------------------------------------------------------
# §8.1 box

# Unit-cube corners (sign of x, y, z times 0.5) and the normal of each group of four.
_BOX_CORNERS = np.array([
    (-1, -1, -1), (-1, -1, +1), (-1, +1, +1), (-1, +1, -1),
    (-1, +1, -1), (-1, +1, +1), (+1, +1, +1), (+1, +1, -1),
    (+1, +1, -1), (+1, +1, +1), (+1, -1, +1), (+1, -1, -1),
    (-1, -1, +1), (-1, -1, -1), (+1, -1, -1), (+1, -1, +1),
    (-1, -1, +1), (+1, -1, +1), (+1, +1, +1), (-1, +1, +1),
    (-1, -1, -1), (-1, +1, -1), (+1, +1, -1), (+1, -1, -1),
], dtype=_F32) * _F32(0.5)
_BOX_NORMALS = np.repeat(np.array([
    (-1, 0, 0), (0, 1, 0), (1, 0, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1),
], dtype=_F32), 4, axis=0)


def box(width, height, depth):
    """D3DXCreateBox: 24 vertices (4 per face, flat normals), 12 faces (§8.1)."""
    size = np.array([_nonneg("width", width), _nonneg("height", height),
                     _nonneg("depth", depth)], dtype=_F32)
    base = 4 * np.arange(6)[:, None]
    faces = (base + np.array([0, 1, 2, 2, 3, 0])).reshape(12, 3)
    return _pack(_BOX_CORNERS * size, _BOX_NORMALS, faces)


# --------------------------------------------------------------------------------------
# §8.2 polygon

def polygon(length, sides):
    """D3DXCreatePolygon: a regular n-gon fan in the xy plane, edge ``length`` (§8.2)."""
    length = _nonneg("length", length)
    sides = _count("sides", sides, 3)
    _check_vertex_count("polygon", sides + 1)
    half_step = _PI / _F32(sides)
    scale = _F32(0.5) * length / _sincosf(half_step)[0]
    # The polygon multiplies (i * step) rather than accumulating.
    angles = (half_step * _F32(2)) * np.arange(sides, dtype=_F32)
    sin_a, cos_a = _sincosf(angles)

    positions = np.zeros((sides + 1, 3), dtype=_F32)
    positions[1:, 0] = cos_a * scale
    positions[1:, 1] = sin_a * scale
    normals = np.zeros((sides + 1, 3), dtype=_F32)
    normals[:, 2] = 1

    i = np.arange(sides)
    faces = np.stack([np.zeros(sides, int), i + 1, (i + 1) % sides + 1], axis=1)
    return _pack(positions, normals, faces)


# --------------------------------------------------------------------------------------
# §8.3 sphere

def sphere(radius, slices, stacks):
    """D3DXCreateSphere: poles on z, 2 + slices*(stacks-1) vertices (§8.3)."""
    radius = _nonneg("radius", radius)
    slices = _count("slices", slices, 2)
    stacks = _count("stacks", stacks, 2)
    n_vertices = 2 + slices * (stacks - 1)
    _check_vertex_count("sphere", n_vertices)

    # phi starts on +y and steps clockwise seen from +z; theta is measured from +z.
    phi = _accumulate(_PI / _F32(2), _F32(-2) * _PI / _F32(slices), slices)
    theta_step = _PI / _F32(stacks)
    theta = _accumulate(theta_step, theta_step, stacks - 1)
    sin_phi, cos_phi = _sincosf(phi)
    sin_theta, cos_theta = (x[:, None] for x in _sincosf(theta))

    ring_normals = np.stack(np.broadcast_arrays(
        sin_theta * cos_phi, sin_theta * sin_phi, cos_theta), axis=-1)
    r_sin = radius * sin_theta
    ring_positions = np.stack(np.broadcast_arrays(
        r_sin * cos_phi, r_sin * sin_phi, radius * cos_theta), axis=-1)

    positions = np.concatenate([[(0, 0, radius)], ring_positions.reshape(-1, 3),
                                [(0, 0, -radius)]]).astype(_F32)
    normals = np.concatenate([[(0, 0, 1)], ring_normals.reshape(-1, 3),
                              [(0, 0, -1)]]).astype(_F32)

    def vi(s, k):
        return k * slices + s + 1

    last = n_vertices - 1
    s, p = _ring_order(slices)
    zero = np.zeros_like(s)
    top = np.stack([zero, vi(s, 0), vi(p, 0)], axis=1)
    k = np.arange(1, stacks - 1)[:, None]
    band = np.stack([
        np.stack(np.broadcast_arrays(vi(p, k - 1), vi(s, k - 1), vi(p, k)), axis=-1),
        np.stack(np.broadcast_arrays(vi(s, k - 1), vi(s, k), vi(p, k)), axis=-1),
    ], axis=2).reshape(-1, 3)
    bottom_ring = stacks - 2
    bottom = np.stack([vi(p, bottom_ring), vi(s, bottom_ring), zero + last], axis=1)
    return _pack(positions, normals, np.concatenate([top, band, bottom]))


# --------------------------------------------------------------------------------------
# §8.4 cylinder

def cylinder(radius1, radius2, length, slices, stacks):
    """D3DXCreateCylinder: axis along z, radius1 at z = -length/2 (§8.4).

    The caps are separate fans over duplicated ring vertices (hard edges).
    """
    radius1 = _nonneg("radius1", radius1)
    radius2 = _nonneg("radius2", radius2)
    length = _nonneg("length", length)
    slices = _count("slices", slices, 2)
    stacks = _count("stacks", stacks, 1)
    n_vertices = 2 + slices * (stacks + 3)
    _check_vertex_count("cylinder", n_vertices)

    theta = _accumulate(_PI / _F32(2), _F32(-2) * _PI / _F32(slices), slices)
    sin_t, cos_t = _sincosf(theta)
    delta_radius = radius1 - radius2
    # Side rings 1..stacks+1: z and radius also advance by float32 addition; the top
    # cap reuses the values of the last side ring.
    z = _accumulate(-length / _F32(2), length / _F32(stacks), stacks + 1)
    ring_radius = _accumulate(radius1, -(delta_radius / _F32(stacks)), stacks + 1)
    with np.errstate(divide="ignore", invalid="ignore"):
        z_normal = delta_radius / length
    if np.isnan(z_normal):          # 0/0: a flat disc with equal radii
        z_normal = _F32(0)

    def ring(radius, height):
        return np.stack([radius * cos_t, radius * sin_t,
                         np.full(slices, height, dtype=_F32)], axis=1)

    if np.isinf(z_normal):
        # length 0 with different radii: the side is a flat annulus. Take the limit of
        # the normal as length -> 0 rather than the NaN that normalising inf gives.
        side_normal = np.tile([0, 0, np.sign(z_normal)], (slices, 1)).astype(_F32)
    else:
        side_normal = _normalize_f32(np.stack(
            [cos_t, sin_t, np.full(slices, z_normal, dtype=_F32)], axis=1))
    down = np.tile(np.array([0, 0, -1], dtype=_F32), (slices, 1))
    up = -down

    positions = [[(0, 0, z[0])], ring(radius1, z[0])]
    normals = [[(0, 0, -1)], down]
    for j in range(stacks + 1):
        positions.append(ring(ring_radius[j], z[j]))
        normals.append(side_normal)
    positions += [ring(ring_radius[-1], z[-1]), [(0, 0, z[-1])]]
    normals += [up, [(0, 0, 1)]]
    positions = np.concatenate(positions).astype(_F32)
    normals = np.concatenate(normals).astype(_F32)

    def vi(s, j):
        return j * slices + s + 1

    last = n_vertices - 1
    top_ring = stacks + 2
    s, p = _ring_order(slices)
    zero = np.zeros_like(s)
    bottom = np.stack([zero, vi(p, 0), vi(s, 0)], axis=1)
    j = np.arange(2, stacks + 2)[:, None]
    side = np.stack([
        np.stack(np.broadcast_arrays(vi(p, j - 1), vi(p, j), vi(s, j - 1)), axis=-1),
        np.stack(np.broadcast_arrays(vi(s, j - 1), vi(p, j), vi(s, j)), axis=-1),
    ], axis=2).reshape(-1, 3)
    top = np.stack([vi(p, top_ring), zero + last, vi(s, top_ring)], axis=1)
    return _pack(positions, normals, np.concatenate([bottom, side, top]))


# --------------------------------------------------------------------------------------
# §8.5 torus

def torus(inner_radius, outer_radius, sides, rings):
    """D3DXCreateTorus: ring around the z axis in the xy plane (§8.5).

    ``inner_radius`` is the tube radius, ``outer_radius`` the distance from the origin
    to the tube centre.
    """
    inner = _nonneg("inner_radius", inner_radius)
    outer = _nonneg("outer_radius", outer_radius)
    sides = _count("sides", sides, 3)
    rings = _count("rings", rings, 3)
    _check_vertex_count("torus", sides * rings)

    theta = _accumulate(0, _F32(-2) * _PI / _F32(rings), rings)
    phi = _accumulate(0, _F32(2) * _PI / _F32(sides), sides)
    sin_t, cos_t = (x[:, None] for x in _sincosf(theta))   # ring i: rows
    sin_p, cos_p = _sincosf(phi)                            # side j: columns

    tube = inner * cos_p + outer
    positions = np.stack(np.broadcast_arrays(tube * cos_t, tube * sin_t, inner * sin_p),
                         axis=-1).reshape(-1, 3)
    normals = np.stack(np.broadcast_arrays(cos_p * cos_t, cos_p * sin_t, sin_p),
                       axis=-1).reshape(-1, 3)

    i = np.arange(rings)[:, None]
    j = np.arange(sides)[None, :]
    a = i * sides + j
    b = i * sides + (j + 1) % sides
    c = ((i + 1) % rings) * sides + j
    d = ((i + 1) % rings) * sides + (j + 1) % sides
    faces = np.stack([np.stack([a, b, c], axis=-1), np.stack([c, b, d], axis=-1)],
                     axis=2).reshape(-1, 3)
    return _pack(positions, normals, faces)


# --------------------------------------------------------------------------------------
# §8.6 teapot

# Quads per patch edge. 6 x 6 quads on each of the 32 patches gives 2304 triangles, less
# 6 degenerate ones at each of the 8 patches that collapse to a point (lid apex, bottom
# centre): 2256 faces and, after welding, 1178 vertices. Those are the counts commonly
# reported for D3DX's teapot, which nobody here has verified (docs/behaviour.md §8.6), so the
# vertex order and exact positions are not claimed to match D3DX.
TEAPOT_DIVISIONS = 6

# Newell's data is right-handed with z up, body on z = 0, spout toward +x. D3DX's frame
# is left-handed with y up. The exact transform used here:
#     x' = 0.5 * x,   y' = 0.5 * (z - 1.5),   z' = 0.5 * y
# Swapping y and z turns the right-handed model into the same, unmirrored shape in a
# left-handed frame; the half scale gives x from -1.5 (handle) to about +1.76 (spout
# tip), y from -0.75 (bottom) to 0.825 (lid knob), z within +-1 (body radius 1).
_TEAPOT_SCALE = 0.5
_TEAPOT_Z_OFFSET = 1.5
_WELD_EPSILON = 1e-5


def _bernstein(t):
    """Cubic Bernstein basis and its derivative at parameters t, each (len(t), 4)."""
    t = np.asarray(t, dtype=np.float64)[:, None]
    s = 1 - t
    basis = np.hstack([s ** 3, 3 * t * s * s, 3 * t * t * s, t ** 3])
    deriv = np.hstack([-3 * s * s, 3 * s * s - 6 * t * s, 6 * t * s - 3 * t * t, 3 * t * t])
    return basis, deriv


# Normals of welded duplicates must agree to within about 25 degrees; on the teapot's
# smooth seams they agree to 1e-4.
_WELD_MIN_DOT = 0.9


def _first_occurrence(keys):
    """Ids for equal keys (rows), numbered by first occurrence; and each id's first row."""
    _, first, inverse = np.unique(keys, axis=0, return_index=True, return_inverse=True)
    order = np.argsort(first)
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    return rank[inverse.ravel()], first[order]


def _split_by_normal(point, unit, valid):
    """Cluster index within each welded point, so that only agreeing normals share one.

    Greedy in vertex order: a vertex joins the first cluster of its point whose first
    normal it agrees with; vertices without a normal join cluster 0.
    """
    cluster = np.zeros(len(point), dtype=np.int64)
    # Only points whose normals disagree need the loop: compare with the point's mean.
    mean = np.zeros((point.max() + 1, 3))
    np.add.at(mean, point, unit)
    norm = np.linalg.norm(mean, axis=1, keepdims=True)
    mean = np.divide(mean, norm, out=np.zeros_like(mean), where=norm > 0)
    dot = np.einsum("ij,ij->i", unit, mean[point])
    for p in np.unique(point[valid & (dot < _WELD_MIN_DOT)]):
        heads = []
        for v in np.nonzero((point == p) & valid)[0]:
            for c, head in enumerate(heads):
                if unit[v] @ head >= _WELD_MIN_DOT:
                    cluster[v] = c
                    break
            else:
                cluster[v] = len(heads)
                heads.append(unit[v])
    return cluster


def teapot(divisions=TEAPOT_DIVISIONS):
    """The Utah teapot, tessellated from Newell's 32 bicubic Bezier patches (§8.6).

    Each patch is evaluated on a (divisions+1)^2 grid; vertices on patch seams are
    welded (positions equal within 1e-5 and Bezier normals agreeing); triangles that
    collapse at the lid apex and the bottom centre are dropped; normals come from the
    Bezier partial derivatives (averaged over welded duplicates), falling back to
    angle-weighted face normals where a derivative vanishes. Faces are clockwise seen
    from outside, like every D3DX shape.
    The surface is not watertight (as in Newell's data: the lid sits inside the rim,
    and the open ends of spout and handle run into the body).
    """
    n = _count("divisions", divisions, 1)
    control = np.asarray(teapot_data.VERTICES, dtype=np.float64)
    control = control[np.asarray(teapot_data.PATCHES)].reshape(-1, 4, 4, 3)
    n_patches = len(control)

    basis, deriv = _bernstein(np.linspace(0.0, 1.0, n + 1))
    pos = np.einsum("ui,vj,pijk->puvk", basis, basis, control)
    d_u = np.einsum("ui,vj,pijk->puvk", deriv, basis, control)
    d_v = np.einsum("ui,vj,pijk->puvk", basis, deriv, control)
    # In Newell's data cross(dP/du, dP/dv) points into the teapot on every patch, so
    # cross(dP/dv, dP/du) is the outward normal (in Newell's frame).
    normal = np.cross(d_v, d_u)

    swap = [0, 2, 1]                      # (x, y, z) -> (x, z, y)
    pos = _TEAPOT_SCALE * pos[..., swap]
    pos[..., 1] -= _TEAPOT_SCALE * _TEAPOT_Z_OFFSET
    normal = normal[..., swap]
    pos = pos.reshape(-1, 3)
    normal = normal.reshape(-1, 3)

    # Grid (i, j) of patch q is raw vertex q*(n+1)^2 + i*(n+1) + j. With u along i and
    # v along j, the triangles (i,j), (i+1,j), (i,j+1) and (i+1,j), (i+1,j+1), (i,j+1)
    # have cross(v1 - v0, v2 - v0) along cross(du, dv), which the y/z swap (a reflection)
    # turns outward in the left-handed frame.
    i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    corner = (i * (n + 1) + j).ravel()
    quad = np.stack([
        np.stack([corner, corner + n + 1, corner + 1], axis=1),
        np.stack([corner + n + 1, corner + n + 2, corner + 1], axis=1),
    ], axis=1).reshape(-1, 3)
    raw_faces = (np.arange(n_patches)[:, None, None] * (n + 1) ** 2 + quad).reshape(-1, 3)

    # Unit Bezier normals; where the surface collapses to a point (lid apex, bottom
    # centre) one derivative is zero and the normal is undefined there.
    length = np.linalg.norm(normal, axis=1)
    valid = length > 1e-9
    unit = np.zeros_like(normal)
    unit[valid] = normal[valid] / length[valid, None]

    # Weld seam duplicates: equal positions, and normals that agree (or are undefined).
    # The normal test only splits the one point where the lower end of the handle
    # touches the body, (-2, 0, 0.9) in Newell's frame: the handle keeps its own vertex
    # and normal there instead of a blend of the two surfaces. Welded vertices are
    # numbered in order of first occurrence (patch by patch, row by row).
    point, _ = _first_occurrence(np.round(pos / _WELD_EPSILON).astype(np.int64))
    cluster = _split_by_normal(point, unit, valid)
    weld, first = _first_occurrence(np.stack([point, cluster], axis=1))
    n_vertices = len(first)
    _check_vertex_count("teapot", n_vertices)
    positions = pos[first]

    faces = weld[raw_faces]
    keep = ((faces[:, 0] != faces[:, 1]) & (faces[:, 1] != faces[:, 2])
            & (faces[:, 2] != faces[:, 0]))
    faces = faces[keep]

    # Smooth normals: the average of the unit Bezier normals welded into each vertex;
    # where there are none (collapsed points), angle-weighted face normals (§8.7).
    summed = np.zeros((n_vertices, 3))
    np.add.at(summed, weld, unit)
    summed_len = np.linalg.norm(summed, axis=1)
    good = summed_len > 1e-6
    normals = np.zeros((n_vertices, 3))
    normals[good] = summed[good] / summed_len[good, None]
    if not good.all():
        fallback = compute_normals(positions, faces)
        normals[~good] = fallback[~good]
    return _pack(positions.astype(_F32), normals.astype(_F32), faces)


# --------------------------------------------------------------------------------------
# §8.7 D3DXComputeNormals

_NO_NEIGHBOUR = 0xFFFFFFFF


def adjacency_to_point_reps(faces, adjacency, n_vertices=None):
    """Point representatives from D3DX face adjacency (3 neighbour faces per face).

    Edge e of face f runs from corner e to corner e+1; ``adjacency[f][e]`` is the face
    across it, or 0xFFFFFFFF (or -1) for none. Two faces sharing an edge traverse it in
    opposite directions, so the vertices are matched crosswise. Each vertex's
    representative is the lowest vertex index of the point it belongs to.
    """
    faces = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
    adjacency = np.asarray(adjacency, dtype=np.int64).reshape(-1, 3)
    if adjacency.shape != faces.shape:
        raise ValueError(f"adjacency has {len(adjacency)} faces, the mesh {len(faces)}")
    n_faces = len(faces)
    if n_vertices is None:
        n_vertices = int(faces.max()) + 1 if n_faces else 0
    reps = np.arange(n_vertices)

    f, e = np.nonzero((adjacency >= 0) & (adjacency < n_faces)
                      & (adjacency != _NO_NEIGHBOUR))
    g = adjacency[f, e]
    back = adjacency[g] == f[:, None]           # which edge of g points back at f
    matched = back.any(axis=1) & (g != f)
    f, e, g = f[matched], e[matched], g[matched]
    k = back[matched].argmax(axis=1)
    a, b = faces[f, e], faces[f, (e + 1) % 3]
    c, d = faces[g, k], faces[g, (k + 1) % 3]
    left = np.concatenate([a, b])
    right = np.concatenate([d, c])

    # Union by minimum label, with pointer jumping, until nothing changes.
    while True:
        low = np.minimum(reps[left], reps[right])
        new = reps.copy()
        np.minimum.at(new, left, low)
        np.minimum.at(new, right, low)
        new = new[new]
        if np.array_equal(new, reps):
            return reps
        reps = new


def compute_normals(positions, faces, adjacency=None, *, point_reps=None,
                    weighting="angle"):
    """D3DXComputeNormals (docs/behaviour.md §8.7): per-vertex normals, float32 (V, 3).

    Each face's unit normal ``norm(cross(v1 - v0, v2 - v0))`` is added to its three
    corners weighted by the corner angle (``weighting="area"`` uses |cross|,
    ``"equal"`` uses 1), then each sum is normalised; a vertex that gets nothing (or a
    zero sum) keeps a zero normal, never NaN. With ``adjacency=None`` and
    ``point_reps=None`` every vertex index is its own point. ``adjacency`` (D3DX face
    adjacency, F x 3) or ``point_reps`` (V representatives) weld duplicates: their
    contributions are pooled and all of them get the pooled normal. Computed in float64.
    """
    positions = np.asarray(positions, dtype=np.float64)
    if positions.ndim != 2 or positions.shape[1] != 3:
        raise ValueError(f"positions must have shape (V, 3), not {positions.shape}")
    faces = np.asarray(faces, dtype=np.int64).reshape(-1, 3)
    n_vertices = len(positions)
    if len(faces) and (faces.min() < 0 or faces.max() >= n_vertices):
        raise ValueError("a face index is out of range")
    if adjacency is not None and point_reps is not None:
        raise ValueError("pass adjacency or point_reps, not both")
    if adjacency is not None:
        reps = adjacency_to_point_reps(faces, adjacency, n_vertices)
    elif point_reps is not None:
        reps = np.asarray(point_reps, dtype=np.int64).ravel()
        if reps.shape != (n_vertices,) or (n_vertices and (
                reps.min() < 0 or reps.max() >= n_vertices)):
            raise ValueError("point_reps must hold one valid vertex index per vertex")
    else:
        reps = np.arange(n_vertices)

    p = positions[faces]                                  # (F, 3 corners, xyz)
    cross = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    area = np.linalg.norm(cross, axis=1)
    unit = np.divide(cross, area[:, None], out=np.zeros_like(cross),
                     where=area[:, None] > 0)

    if weighting == "angle":
        e1 = np.roll(p, -1, axis=1) - p                   # corner c -> c+1
        e2 = np.roll(p, -2, axis=1) - p                   # corner c -> c+2
        lengths = np.linalg.norm(e1, axis=2) * np.linalg.norm(e2, axis=2)
        cos = np.divide(np.einsum("fck,fck->fc", e1, e2), lengths,
                        out=np.ones_like(lengths), where=lengths > 0)
        weight = np.where(lengths > 0, np.arccos(np.clip(cos, -1.0, 1.0)), 0.0)
    elif weighting == "area":
        weight = np.repeat(area[:, None], 3, axis=1)
    elif weighting == "equal":
        weight = np.ones(faces.shape)
    else:
        raise ValueError(f"weighting must be 'angle', 'area' or 'equal', not {weighting!r}")

    summed = np.zeros((n_vertices, 3))
    np.add.at(summed, reps[faces].ravel(), (unit[:, None, :] * weight[..., None])
              .reshape(-1, 3))
    summed = summed[reps]
    length = np.linalg.norm(summed, axis=1)
    normals = np.divide(summed, length[:, None], out=np.zeros_like(summed),
                        where=length[:, None] > 0)
    return normals.astype(_F32)
