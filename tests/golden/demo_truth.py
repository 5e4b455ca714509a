"""The book 2 demos' frames worked out independently, in numpy float64: the lecture's lighting
equations evaluated at pixels found by casting rays from the eye.

Perspective-correct interpolation of a vertex output is barycentric interpolation in world space
on the triangle's plane, so for the pixel whose centre's ray hits a triangle at world point P
with barycentrics (b0, b1, b2), a per-vertex demo's colour is sum(b_k * saturate(colour_k)) and
a per-pixel demo's pixel shader sees sum(b_k * normalW_k) and P. Nothing here runs the
compiler, the effect runtime or the rasterizer: the camera matrices are the D3DX formulas
written out, the meshes' vertices are read from their buffers (the scene's input data), and a
pixel counts only where the answer cannot depend on the rasterizer's conventions: at least
EDGE_MARGIN pixels inside its triangle's projected edges and with the next surface behind it
clearly apart in depth.
"""
import numpy as np

EDGE_MARGIN = 0.05          # pixels; vertices snap to 1/256 px
DEPTH_GAP = 2e-5            # in [0, 1] depth; D24 steps are 6e-8


# ---------------------------------------------------------------- camera (D3DX formulas)
class Camera:
    """D3DXMatrixLookAtLH(eye, at, up) and D3DXMatrixPerspectiveFovLH(fov, w/h, zn, zf), in
    float64, and the ray through a pixel centre (D3D9 samples pixel (x, y) at screen (x, y))."""

    def __init__(self, eye, at, up, fov, width, height, zn=1.0, zf=5000.0):
        self.eye = np.asarray(eye, np.float64)
        z = np.asarray(at, np.float64) - self.eye
        z /= np.linalg.norm(z)
        x = np.cross(np.asarray(up, np.float64), z)
        x /= np.linalg.norm(x)
        y = np.cross(z, x)
        self.axes = np.stack([x, y, z])                    # rows: view x, y, z in world space
        self.ys = 1.0 / np.tan(fov / 2)
        self.xs = self.ys / (width / height)
        self.w, self.h, self.zn, self.zf = width, height, zn, zf
        V = np.eye(4)
        V[:3, :3] = self.axes.T
        V[3, :3] = -self.axes @ self.eye
        P = np.zeros((4, 4))
        P[0, 0], P[1, 1] = self.xs, self.ys
        P[2, 2], P[2, 3] = zf / (zf - zn), 1.0
        P[3, 2] = -zn * zf / (zf - zn)
        self.view, self.proj = V, P

    @classmethod
    def on_circle(cls, radius, height, theta, width=800, height_px=600):
        """Book 2's camera: eye (R cos theta, H, R sin theta) looking at the origin, up +y, fov pi/4."""
        eye = [radius * np.cos(theta), height, radius * np.sin(theta)]
        return cls(eye, [0, 0, 0], [0, 1, 0], np.pi / 4, width, height_px)

    def rays(self, px, py):
        """World directions (N, 3) of the rays through pixel centres (px, py), scaled so that
        their view-space z is 1 (the hit's parameter t is then its view depth)."""
        nx = 2.0 * np.asarray(px, np.float64) / self.w - 1.0
        ny = 1.0 - 2.0 * np.asarray(py, np.float64) / self.h
        return (nx / self.xs)[:, None] * self.axes[0] + (ny / self.ys)[:, None] * self.axes[1] + self.axes[2]

    def depth(self, t):
        """[0, 1] depth of view depth t."""
        return self.zf / (self.zf - self.zn) * (1.0 - self.zn / t)

    def screen(self, p):
        """Screen positions (..., 2) and view depths (...) of world points (..., 3)."""
        v = (p - self.eye) @ self.axes.T
        with np.errstate(divide="ignore", invalid="ignore"):
            sx = (v[..., 0] * self.xs / v[..., 2] + 1.0) * self.w / 2
            sy = (1.0 - v[..., 1] * self.ys / v[..., 2]) * self.h / 2
        return np.stack([sx, sy], -1), v[..., 2]


# ---------------------------------------------------------------- geometry
class Mesh:
    """Triangles of one drawn object in world space: positions (V, 3), normals (V, 3) of its
    vertices after the world transform, indices (T, 3), and a world-space bounding sphere."""

    def __init__(self, name, pos_local, nrm_local, indices, world):
        world = np.asarray(world, np.float64)
        self.name = name
        self.pos_local = np.asarray(pos_local, np.float64)
        self.nrm_local = np.asarray(nrm_local, np.float64)
        self.world = world
        self.world_inv_t = np.linalg.inv(world).T
        h = np.c_[self.pos_local, np.ones(len(self.pos_local))]
        self.pos = (h @ world)[:, :3]
        n = (np.c_[self.nrm_local, np.zeros(len(self.nrm_local))] @ self.world_inv_t)[:, :3]
        self.nrm = n / np.linalg.norm(n, axis=1, keepdims=True)      # normalize(mul(float4(n, 0), WIT))
        self.idx = np.asarray(indices, np.int64).reshape(-1, 3)
        self.centre = self.pos.mean(0)
        self.radius = np.linalg.norm(self.pos - self.centre, axis=1).max()
        self.cell = None           # a grid's (rows, cols, dx, dz) for the fast lookup


def mesh_arrays(mesh):
    """(positions, normals, indices) of a D3DX mesh's vertex and index buffers (XYZ | NORMAL)."""
    stride = mesh.GetNumBytesPerVertex()
    raw = np.array(mesh.LockVertexBuffer(0)).view(np.uint8)[:mesh.GetNumVertices() * stride]
    mesh.UnlockVertexBuffer()
    f = raw.view(np.float32).reshape(mesh.GetNumVertices(), stride // 4)
    ib = np.array(mesh.LockIndexBuffer(0))
    mesh.UnlockIndexBuffer()
    return f[:, 0:3].astype(np.float64), f[:, 3:6].astype(np.float64), ib[:mesh.GetNumFaces() * 3].astype(np.int64)


def grid_mesh(name, rows, cols, dx, dz):
    """Book 2's GenTriGrid in the xz-plane, centred on the origin, every normal +y; computed here
    from the book's description (row i at z = depth/2 - i dz, column j at x = -width/2 + j dx;
    cells (i,j) (i,j+1) (i+1,j) and (i+1,j) (i,j+1) (i+1,j+1))."""
    i, j = np.mgrid[0:rows, 0:cols]
    width, depth = (cols - 1) * dx, (rows - 1) * dz
    pos = np.stack([-width / 2 + j * dx, np.zeros_like(i, float), depth / 2 - i * dz], -1).reshape(-1, 3)
    pos = pos.astype(np.float32).astype(np.float64)
    a = (np.arange(rows - 1)[:, None] * cols + np.arange(cols - 1)[None, :]).ravel()
    idx = np.stack([a, a + 1, a + cols, a + cols, a + 1, a + cols + 1], 1).reshape(-1, 3)
    m = Mesh(name, pos, np.tile([0.0, 1.0, 0.0], (len(pos), 1)), idx, np.eye(4))
    m.cell = (rows, cols, dx, dz)
    return m


def _intersect(orig, dirs, tri):
    """Moller-Trumbore: t (R, T) of rays (R, 3) from orig against triangles (T, 3, 3), inf
    where they miss or meet the triangle's back (det <= 0: counter-clockwise on screen, which
    D3DCULL_CCW, the default, culls); barycentrics (R, T, 3)."""
    e1 = tri[:, 1] - tri[:, 0]
    e2 = tri[:, 2] - tri[:, 0]
    pvec = np.cross(dirs[:, None, :], e2[None])
    det = np.einsum("tk,rtk->rt", e1, pvec)
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = 1.0 / det
        s = orig - tri[:, 0]                                     # (T, 3)
        u = np.einsum("tk,rtk->rt", s, pvec) * inv
        q = np.cross(s, e1)                                      # (T, 3)
        v = np.einsum("rk,tk->rt", dirs, q) * inv
        t = np.einsum("tk,tk->t", e2, q)[None] * inv
    hit = (det > 1e-300) & (u >= 0) & (v >= 0) & (u + v <= 1) & (t > 0)
    t = np.where(hit, t, np.inf)
    return t, np.stack([1 - u - v, u, v], -1)


def cast(camera, meshes, px, py, chunk=256):
    """For each pixel centre: the nearest hit as mesh index (-1 where the ray meets nothing),
    triangle index, barycentrics (3,), world point and view depth t, and whether the pixel is
    safe to compare: the rays through the four corners of a square of half-side EDGE_MARGIN
    around the centre meet the same triangle (or all miss), so every edge and silhouette is
    further than EDGE_MARGIN, and the next surface behind is DEPTH_GAP or more further."""
    px = np.asarray(px, np.float64)
    py = np.asarray(py, np.float64)
    hits = _nearest(camera, meshes, px, py, chunk)
    safe = ~(hits["gap"] < DEPTH_GAP)
    for ox, oy in ((-1, -1), (1, -1), (-1, 1), (1, 1)):
        h = _nearest(camera, meshes, px + ox * EDGE_MARGIN, py + oy * EDGE_MARGIN, chunk)
        safe &= (h["mesh"] == hits["mesh"]) & ((h["tri"] == hits["tri"]) | (hits["mesh"] < 0))
    hits["safe"] = safe
    return hits


def _nearest(camera, meshes, px, py, chunk):
    n = len(px)
    dirs = camera.rays(px, py)
    best_t = np.full(n, np.inf)
    second_t = np.full(n, np.inf)
    best_m = np.full(n, -1)
    best_tri = np.zeros(n, np.int64)
    best_b = np.zeros((n, 3))
    for mi, m in enumerate(meshes):
        if m.cell is not None:
            t, tri, b = _cast_grid(camera, m, dirs)
        else:
            t, tri, b = _cast_mesh(camera, m, dirs, px, py, chunk)
        nearer = t < best_t
        second_t = np.where(nearer, best_t, np.minimum(second_t, t))
        best_t = np.where(nearer, t, best_t)
        best_m = np.where(nearer, mi, best_m)
        best_tri = np.where(nearer, tri, best_tri)
        best_b = np.where(nearer[:, None], b, best_b)
    hit = best_m >= 0
    point = camera.eye + dirs * np.where(hit, best_t, 0)[:, None]
    with np.errstate(invalid="ignore"):
        gap = np.where(np.isfinite(second_t), camera.depth(second_t) - camera.depth(np.where(hit, best_t, 1.0)),
                       np.inf)
    return {"mesh": best_m, "tri": best_tri, "bary": best_b, "point": point, "t": best_t, "gap": gap}


BOX_MARGIN = 1.0            # pixels around a triangle's projected bounding box


def _screen_boxes(camera, m):
    """Each triangle's projected bounding box (x0, x1, y0, y1), grown by BOX_MARGIN, and
    whether it is wholly in front of the eye (a ray through a pixel outside the box of such a
    triangle cannot meet it; the others are tested against every ray)."""
    if getattr(m, "_boxes_for", None) is not camera:
        scr, vz = camera.screen(m.pos)
        tri_xy = scr[m.idx]                                   # (T, 3, 2)
        front = (vz[m.idx] > 1e-6).all(1)
        lo = np.where(front[:, None], tri_xy.min(1), -np.inf) - BOX_MARGIN
        hi = np.where(front[:, None], tri_xy.max(1), np.inf) + BOX_MARGIN
        m._boxes, m._boxes_for = (lo[:, 0], hi[:, 0], lo[:, 1], hi[:, 1]), camera
    return m._boxes


def _intersect_pairs(orig, dirs, tri):
    """_intersect for ray k against triangle k (rays (P, 3), triangles (P, 3, 3)): the same
    formulas element by element."""
    e1 = tri[:, 1] - tri[:, 0]
    e2 = tri[:, 2] - tri[:, 0]
    pvec = np.cross(dirs, e2)
    det = np.einsum("pk,pk->p", e1, pvec)
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = 1.0 / det
        s = orig - tri[:, 0]
        u = np.einsum("pk,pk->p", s, pvec) * inv
        q = np.cross(s, e1)
        v = np.einsum("pk,pk->p", dirs, q) * inv
        t = np.einsum("pk,pk->p", e2, q) * inv
    hit = (det > 1e-300) & (u >= 0) & (v >= 0) & (u + v <= 1) & (t > 0)
    return np.where(hit, t, np.inf), np.stack([1 - u - v, u, v], -1)


def _cast_mesh(camera, m, dirs, px, py, chunk):
    """The nearest front-facing hit of each ray on mesh m: only the (ray, triangle) pairs
    whose pixel lies in the triangle's screen box are intersected (the others cannot hit), in
    chunks of rays; ties go to the lower triangle index, as an argmin over all would."""
    n = len(dirs)
    t_out = np.full(n, np.inf)
    tri_out = np.zeros(n, np.int64)
    b_out = np.zeros((n, 3))
    # rays that pass the bounding sphere
    oc = camera.eye - m.centre
    dn = dirs / np.linalg.norm(dirs, axis=1, keepdims=True)
    proj = dn @ oc
    close = (oc @ oc - proj ** 2) <= (m.radius * 1.001) ** 2
    cand = np.nonzero(close)[0]
    tris = m.pos[m.idx]
    x0, x1, y0, y1 = _screen_boxes(camera, m)
    step = max(1, (chunk * 4096) // max(len(tris), 1))
    for s in range(0, len(cand), step):
        rows = cand[s:s + step]
        rx, ry = px[rows, None], py[rows, None]
        r, k = np.nonzero((rx >= x0) & (rx <= x1) & (ry >= y0) & (ry <= y1))
        if len(r) == 0:
            continue
        t, b = _intersect_pairs(camera.eye, dirs[rows[r]], tris[k])
        order = np.lexsort((k, t, r))                         # per ray: nearest, then lowest index
        r, k, t, b = r[order], k[order], t[order], b[order]
        first = np.ones(len(r), bool)
        first[1:] = r[1:] != r[:-1]
        r, k, t, b = r[first], k[first], t[first], b[first]
        got = np.isfinite(t)
        dst = rows[r[got]]
        t_out[dst] = t[got]
        tri_out[dst] = k[got]
        b_out[dst] = b[got]
    return t_out, tri_out, b_out


def _cast_grid(camera, m, dirs):
    """The grid: the plane y = 0, then the two triangles of the cell the point falls in."""
    rows, cols, dx, dz = m.cell
    n = len(dirs)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = -camera.eye[1] / dirs[:, 1]
    p = camera.eye + dirs * np.where(t > 0, t, 0)[:, None]
    width, depth = (cols - 1) * dx, (rows - 1) * dz
    j = np.floor((p[:, 0] + width / 2) / dx).astype(np.int64)
    i = np.floor((depth / 2 - p[:, 2]) / dz).astype(np.int64)
    inside = (t > 0) & (i >= 0) & (i < rows - 1) & (j >= 0) & (j < cols - 1)
    cell = np.where(inside, i * (cols - 1) + j, 0)
    t_out = np.full(n, np.inf)
    tri_out = np.zeros(n, np.int64)
    b_out = np.zeros((n, 3))
    for half in (0, 1):
        tri = 2 * cell + half
        corners = m.pos[m.idx[tri]]
        e1 = corners[:, 1] - corners[:, 0]
        e2 = corners[:, 2] - corners[:, 0]
        # barycentrics in the xz-plane
        rel = p - corners[:, 0]
        det = e1[:, 0] * e2[:, 2] - e1[:, 2] * e2[:, 0]
        u = (rel[:, 0] * e2[:, 2] - rel[:, 2] * e2[:, 0]) / det
        v = (e1[:, 0] * rel[:, 2] - e1[:, 2] * rel[:, 0]) / det
        ok = inside & (u >= 0) & (v >= 0) & (u + v <= 1) & ~np.isfinite(t_out)
        t_out[ok] = t[ok]
        tri_out[ok] = tri[ok]
        b_out[ok] = np.stack([1 - u - v, u, v], -1)[ok]
    return t_out, tri_out, b_out


# ---------------------------------------------------------------- the lecture's equations
def normalize(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def reflect(i, n):
    return i - 2 * np.sum(i * n, axis=-1, keepdims=True) * n


def dot(a, b):
    return np.sum(a * b, axis=-1, keepdims=True)


def point_light(posW, normalW, eye, mtrl, light, spot=None):
    """pointlight.fx / spotlight.fx per vertex: ambient + (diffuse + spec) / A, times the spot
    factor max(-L.d, 0)^power for a spot light (ambient included). mtrl: ambient, diffuse,
    spec (4 each), power; light: ambient, diffuse, spec, pos, atten (and dir, spot_power)."""
    to_light = light["pos"] - posW
    L = normalize(to_light)
    amb = (mtrl["ambient"] * light["ambient"])[:3]
    s = np.maximum(dot(normalW, L), 0.0)
    diffuse = s * (mtrl["diffuse"] * light["diffuse"])[:3]
    to_eye = normalize(eye - posW)
    r = reflect(-L, normalW)
    t = np.maximum(dot(r, to_eye), 0.0) ** mtrl["power"]
    spec = t * (mtrl["spec"] * light["spec"])[:3]
    d = np.linalg.norm(to_light, axis=-1, keepdims=True)
    a0, a1, a2 = light["atten"]
    A = a0 + a1 * d + a2 * d * d
    color = amb + (diffuse + spec) / A
    if spot is not None:
        color = np.maximum(dot(-L, light["dir"]), 0.0) ** light["spot_power"] * color
    return color


def directional(posW, normalW, eye, light_vec, mtrl, light, terms):
    """The chapter 10 directional-light effects: terms is a subset of {"ambient", "diffuse",
    "spec"} (diffuse.fx, ambientdiffuse.fx, ambientdiffusespec.fx and phong.fx)."""
    L = np.asarray(light_vec, np.float64)
    color = np.zeros(posW.shape[:-1] + (3,))
    if "ambient" in terms:
        color = color + (mtrl["ambient"] * light["ambient"])[:3]
    if "diffuse" in terms:
        color = color + np.maximum(dot(L, normalW), 0.0) * (mtrl["diffuse"] * light["diffuse"])[:3]
    if "spec" in terms:
        to_eye = normalize(eye - posW)
        r = reflect(-L, normalW)
        t = np.maximum(dot(r, to_eye), 0.0) ** mtrl["power"]
        color = color + t * (mtrl["spec"] * light["spec"])[:3]
    return color


def to8(c):
    """A colour in [0, 1] to 8 bits as D3D9 writes it: floor(saturate(c) * 255 + 1/2)."""
    return np.floor(np.clip(c, 0.0, 1.0) * 255.0 + 0.5)


def per_vertex_pixels(hits, meshes, vertex_color):
    """Expected RGB (N, 3) where the demo lights per vertex: vertex_color(mesh) gives each
    vertex's colour (V, 3); the vs_2_0 COLOR output is saturated, then interpolated."""
    out = np.zeros((len(hits["mesh"]), 3))
    for mi, m in enumerate(meshes):
        sel = hits["mesh"] == mi
        if not sel.any():
            continue
        vc = np.clip(vertex_color(m), 0.0, 1.0)
        corners = vc[m.idx[hits["tri"][sel]]]                        # (k, 3, 3)
        out[sel] = np.einsum("kv,kvc->kc", hits["bary"][sel], corners)
    return to8(out)


def per_pixel_pixels(hits, meshes, pixel_color):
    """Expected RGB (N, 3) where the demo lights per pixel: pixel_color(normalW, posW) with the
    interpolated (unnormalised) world normal and the world point."""
    out = np.zeros((len(hits["mesh"]), 3))
    for mi, m in enumerate(meshes):
        sel = hits["mesh"] == mi
        if not sel.any():
            continue
        n = np.einsum("kv,kvc->kc", hits["bary"][sel], m.nrm[m.idx[hits["tri"][sel]]])
        out[sel] = pixel_color(n, hits["point"][sel])
    return to8(out)
