"""One draw through every stage of the reference pipeline.

    indices -> fetch -> vertex stage -> primitive assembly -> clip / cull -> rasterize -> fragments

``draw`` is what the device calls for D3DDEVTYPE_REF (through RefBackend); ``process_vertices``
serves IDirect3DDevice9.ProcessVertices. Primitives are assembled, clipped and culled one at a
time, in order, in plain Python; the surviving triangles are then rasterized in batches and the
fragments of the whole draw go through the fragment operations together (numpy) — in an order
that gives exactly the result of drawing the primitives one by one (fragment.FragmentQueue).

Primitive assembly (docs/behaviour.md §7.1), for primitive k of a draw:

    TRIANGLELIST   (3k, 3k+1, 3k+2)
    TRIANGLESTRIP  (k, k+1, k+2) for even k, (k, k+2, k+1) for odd k (one winding for the strip)
    TRIANGLEFAN    (k+1, k+2, 0)                  (the first vertex, for flat shading, is k+1)
    LINELIST       (2k, 2k+1);   LINESTRIP (k, k+1);   POINTLIST (k)

Triangles: a triangle with an invalid vertex (non-finite clip coordinates) is dropped, and so
is one with all three vertices outside the same plane. One entirely inside the clip volume is
rasterized from its vertices' screen positions; any other is clipped (clip.py) into a convex
polygon, the polygon's new corners are projected, and the polygon is drawn as a fan from its
first corner. Culling (D3DRS_CULLMODE) looks at the snapped signed area — for a clipped
polygon at the sum of its fan triangles' areas, and fan triangles that snapping turned the
other way round (slivers) are skipped. D3DFILL_WIREFRAME and D3DFILL_POINT draw the edges or
corners of the original triangle once it has survived culling. A corner that is not
raster.screen_ok (a degenerate cut) gives its triangles zero area: they are not drawn.

Lines are clipped parametrically (clip.clip_line) and drawn by raster.line_fragments; a point
is drawn only when its vertex is inside the clip volume.
"""
import numpy as np

from .._ffi import ffi, lib
from . import clip as clipping
from .fetch import Inputs
from .fragment import FragmentQueue, Target
from .raster import ScreenVertex, Triangles, line_fragments, point_fragments, snapped_area, triangle_fragments
from .state import DrawState
from .vertex import process, process_programmable, project

def vertex_count(primitive_type, count):
    """Vertices count primitives use; 0 for an unknown type (the C device's rule, one table)."""
    return lib.d3d9emu_primitive_vertices(primitive_type, count)


def vertex_numbers(desc, n, err):
    """The vertex number of each of the draw's n vertices, checked against vertex_limit before
    anything is read. Returns an int64 array, or None after filling the error record."""
    limit = int(desc.vertex_limit)
    if desc.index_size == 0:
        numbers = int(desc.first_vertex) + np.arange(n, dtype=np.int64)
        if n and numbers[-1] >= limit:
            err.index_position = -1
            err.vertex = int(numbers[-1])
            return None
        return numbers
    raw = np.frombuffer(ffi.buffer(desc.indices, n * desc.index_size), "<u2" if desc.index_size == 2 else "<u4")
    numbers = int(desc.base_vertex) + raw.astype(np.int64)
    bad = np.nonzero((numbers < 0) | (numbers >= limit))[0]
    if len(bad):
        k = int(bad[0])
        err.index_position = k
        err.vertex = int(numbers[k])
        return None
    return numbers


def assemble(primitive_type, count):
    """Positions in the draw's vertex list of each primitive's vertices: (count, 1, 2 or 3)."""
    k = np.arange(count, dtype=np.int64)
    if primitive_type == lib.D3DPT_TRIANGLELIST:
        return np.stack([3 * k, 3 * k + 1, 3 * k + 2], axis=1)
    if primitive_type == lib.D3DPT_TRIANGLESTRIP:
        odd = (k & 1) == 1
        return np.stack([k, np.where(odd, k + 2, k + 1), np.where(odd, k + 1, k + 2)], axis=1)
    if primitive_type == lib.D3DPT_TRIANGLEFAN:
        return np.stack([k + 1, k + 2, np.zeros_like(k)], axis=1)
    if primitive_type == lib.D3DPT_LINELIST:
        return np.stack([2 * k, 2 * k + 1], axis=1)
    if primitive_type == lib.D3DPT_LINESTRIP:
        return np.stack([k, k + 1], axis=1)
    return k[:, None]                                       # POINTLIST


class _Draw:
    """The per-draw context the primitive functions share."""

    BATCH = 4096               # triangles rasterized together

    def __init__(self, state, verts, shader, target, stats):
        self.state, self.v, self.shader, self.stats = state, verts, shader, stats
        self.fragments = FragmentQueue(state, target, shader)
        self.triangles = Triangles(state.flat, state.flat_columns)
        self.face = getattr(shader, "layout", None) and shader.layout.face

    def screen(self, i):
        v = self.v
        return ScreenVertex(v.sx[i], v.sy[i], v.sz[i], v.rhw[i], v.vary[i])

    def emit(self, frags):
        """Queue a line's or point's fragments (after the triangles queued before it)."""
        self.rasterize()
        self.stats["fragments"] += self.fragments.add(frags)

    def fill(self, corners, flat, area):
        """Queue one triangle (culling already decided) for rasterization; ``area`` (its snapped
        signed area, or its polygon's) gives vFace: +1 clockwise on screen, -1 otherwise."""
        if self.face is not None:
            sign = 1.0 if area > 0 else -1.0
            corners = [ScreenVertex(c.sx, c.sy, c.sz, c.rhw, _with(c.vary, self.face, sign)) for c in corners]
            if flat is not None:
                flat = _with(flat, self.face, sign)
        self.triangles.add(corners, flat)
        if len(self.triangles) >= self.BATCH:
            self.rasterize()

    def rasterize(self):
        """Rasterize the queued triangles and queue their fragments."""
        if len(self.triangles):
            tiles, boxed = triangle_fragments(self.state, self.triangles)
            self.stats["triangles_rasterized"] += boxed
            for frags in tiles:        # tile by tile: memory stays bounded for large triangles
                self.stats["fragments"] += self.fragments.add(frags)
            self.triangles = Triangles(self.state.flat, self.state.flat_columns)

    def finish(self):
        self.rasterize()
        self.fragments.flush()

    def culled(self, area):
        """Whether a (snapped, signed) area is removed by D3DRS_CULLMODE; area 0 always is."""
        if area == 0:
            return True
        if self.state.cull == lib.D3DCULL_CW:
            return area > 0
        if self.state.cull == lib.D3DCULL_CCW:
            return area < 0
        return False

    # ---------------------------------------------------------------- points and lines
    def point(self, i, vary):
        """A point at vertex i; drawn only when its centre is inside the clip volume."""
        if self.v.code[i] != 0:
            return
        self.emit(point_fragments(self.state, self.screen(i), self.v.psize[i], vary))

    def line(self, i, j, flat_vary=None):
        """The line from vertex i to vertex j, clipped parametrically when needed."""
        v, st = self.v, self.state
        ci, cj = int(v.code[i]), int(v.code[j])
        if (ci | cj) & clipping.INVALID or (ci & cj):
            return
        a, b = self.screen(i), self.screen(j)
        if ci | cj:
            span = clipping.clip_line(st, v.clip[i], v.clip[j], ci, cj)
            if span is None:
                return
            t0, t1 = span

            def at(t):
                c = v.clip[i] + t * (v.clip[j] - v.clip[i])
                sx, sy, sz, rhw = project(st, c)
                return ScreenVertex(sx, sy, sz, rhw, v.vary[i] + t * (v.vary[j] - v.vary[i]))
            if t0 > 0.0:
                a = at(t0)
            if t1 < 1.0:
                b = at(t1)
        self.emit(line_fragments(st, a, b, flat_vary))

    # ---------------------------------------------------------------- triangles
    def outline(self, tri):
        """Wireframe or point fill of a triangle that survived culling."""
        flat = self.v.vary[tri[0]] if self.state.flat else None
        if self.state.fill == lib.D3DFILL_POINT:
            for i in tri:
                self.point(i, flat if flat is not None else self.v.vary[i])
            return
        for a, b in ((0, 1), (1, 2), (2, 0)):
            self.line(tri[a], tri[b], flat)

    def triangle(self, tri):
        v, st = self.v, self.state
        codes = [int(v.code[i]) for i in tri]
        self.stats["triangles"] += 1
        if (codes[0] | codes[1] | codes[2]) & clipping.INVALID:
            return
        if codes[0] & codes[1] & codes[2]:
            return                                          # all outside one plane
        flat = v.vary[tri[0]] if st.flat else None
        if not (codes[0] | codes[1] | codes[2]):
            corners = [self.screen(i) for i in tri]
            area = snapped_area(corners)
            if self.culled(area):
                return
            if st.fill == lib.D3DFILL_SOLID:
                self.fill(corners, flat, area)
            else:
                self.outline(tri)
            return
        # Clip, project the new corners, and draw the polygon as a fan.
        self.stats["triangles_clipped"] += 1
        poly = [clipping.ClipVertex(v.clip[i], v.vary[i], self.screen(i)) for i in tri]
        poly = clipping.clip_polygon(st, poly, codes[0] | codes[1] | codes[2])
        if len(poly) < 3:
            return
        for c in poly:
            if c.screen is None:
                c.screen = ScreenVertex(*project(st, c.clip), c.vary)
        corners = [c.screen for c in poly]
        fan = [(0, k, k + 1) for k in range(1, len(corners) - 1)]
        areas = [snapped_area([corners[a], corners[b], corners[c]]) for a, b, c in fan]
        total = sum(areas)
        if self.culled(total):
            return
        if st.fill != lib.D3DFILL_SOLID:
            self.outline(tri)
            return
        for (a, b, c), area in zip(fan, areas):
            if area == 0 or (area > 0) != (total > 0):
                continue                    # a sliver snapping turned over, or off screen
            self.fill([corners[a], corners[b], corners[c]], flat, total)


def _with(vary, col, value):
    out = np.array(vary, np.float64)
    out[col] = value
    return out


def _uses_shaders(device, state):
    """(uses the vertex shader, uses a pixel shader) for a draw: POSITIONT bypasses the vertex
    shader (Wine wined3d use_vs)."""
    sh = device._shaders
    return sh.vs is not None and not state.pretransformed, sh.ps is not None


def _prepare(device, desc, numbers):
    """Fetch and transform the run of vertices the draw names. Returns (state, verts, shader,
    local) where local maps the draw's vertex numbers to rows of the run."""
    first = int(numbers.min())
    n = int(numbers.max()) - first + 1
    state = DrawState(device, desc.decl)
    uses_vs, uses_ps = _uses_shaders(device, state)
    if uses_vs or uses_ps:
        verts, shader = process_programmable(state, desc, first, n, device._shaders, uses_vs)
    else:
        verts, shader = process(state, Inputs(desc, first, n))
    return state, verts, shader, numbers - first


def new_stats():
    """Counters of a reference device, as RefBackend.stats keeps them: the C device's names
    (struct d3d9emu_stats) with the same meaning."""
    return {"draws": 0, "vertices": 0, "triangles": 0, "triangles_clipped": 0, "triangles_rasterized": 0,
            "fragments": 0}


def draw(device, desc, stats=None):
    """Draw desc (struct d3d9emu_draw) into the device's targets. Returns an HRESULT.
    stats: a dict of counters (new_stats) to update."""
    stats = stats if stats is not None else new_stats()
    err = device._err
    err.index_position = -1
    err.vertex = -1
    if desc.primitive_count == 0:
        return lib.D3D_OK
    if desc.decl == ffi.NULL or (desc.decl.position < 0 and device._shaders.vs is None):
        return lib.D3DERR_INVALIDCALL
    n = vertex_count(desc.primitive_type, desc.primitive_count)
    if n == 0 or desc.index_size not in (0, 2, 4):
        return lib.D3DERR_INVALIDCALL
    numbers = vertex_numbers(desc, n, err)
    if numbers is None:
        return lib.D3DERR_INVALIDCALL
    state, verts, shader, local = _prepare(device, desc, numbers)
    ctx = _Draw(state, verts, shader, Target(device), stats)
    stats["draws"] += 1
    stats["vertices"] += len(verts.code)
    prims = local[assemble(desc.primitive_type, desc.primitive_count)]
    ptype = desc.primitive_type
    for prim in prims.tolist():
        if ptype in (lib.D3DPT_TRIANGLELIST, lib.D3DPT_TRIANGLESTRIP, lib.D3DPT_TRIANGLEFAN):
            ctx.triangle(prim)
        elif ptype in (lib.D3DPT_LINELIST, lib.D3DPT_LINESTRIP):
            ctx.line(prim[0], prim[1], verts.vary[prim[0]] if state.flat else None)
        else:
            ctx.point(prim[0], verts.vary[prim[0]])
    ctx.finish()
    return lib.D3D_OK


def process_vertices(device, desc, count, out, clip=None):
    """ProcessVertices: screen x, y, z, rhw and the diffuse and specular colours of vertices
    first_vertex .. first_vertex + count - 1, into out (count, 12) float32, and with clip
    ((count, 4) float64) their clip-space positions. A transformed vertex is projected even
    when it lies outside the clip volume (w == 0 gives inf / NaN)."""
    err = device._err
    err.index_position = -1
    err.vertex = -1
    if count == 0:
        return lib.D3D_OK
    if desc.decl == ffi.NULL or (desc.decl.position < 0 and device._shaders.vs is None):
        return lib.D3DERR_INVALIDCALL
    first = int(desc.first_vertex)
    if first + count - 1 >= int(desc.vertex_limit):
        err.vertex = first + count - 1
        return lib.D3DERR_INVALIDCALL
    state = DrawState(device, desc.decl)
    if _uses_shaders(device, state)[0]:
        verts, shader = process_programmable(state, desc, first, count, device._shaders, True)
    else:
        verts, shader = process(state, Inputs(desc, first, count))
    diffuse, specular = shader.vertex_colors()
    with np.errstate(invalid="ignore", over="ignore"):
        out[:, 0] = verts.sx
        out[:, 1] = verts.sy
        out[:, 2] = verts.sz
        out[:, 3] = verts.rhw
        out[:, 4:8] = diffuse
        out[:, 8:12] = specular
    if clip is not None:
        clip[:] = verts.clip
    return lib.D3D_OK
