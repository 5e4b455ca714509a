"""The coverage-revealing form of a scene: which primitive covered each pixel, how many times.

See the package docstring (d3d9emu.compare) for what it forces and why both devices must give
identical coverage frames.

A draw run by a vertex shader is positioned by the shader: its coverage form takes each
device's own clip-space positions (``shader_positions``: the shader run on that device, its
oPos rounded to float32 on both) as POSITION with identity transforms, and no shader. The two
devices' coverage frames then differ only where their float32 vertex shader arithmetic
differed (``affected_primitives``), which d3d9emu.compare counts apart.
"""
import numpy as np

from .. import device as device_module
from .._ffi import lib
from ..d3dx.math import D3DXMatrixIdentity
from ..ref.fetch import decode, type_size
from ..ref.pipeline import assemble, vertex_count
from .scene import Draw, Scene, Text, replay

_TRIANGLES = (lib.D3DPT_TRIANGLELIST, lib.D3DPT_TRIANGLESTRIP, lib.D3DPT_TRIANGLEFAN)
_LINES = (lib.D3DPT_LINELIST, lib.D3DPT_LINESTRIP)


COVERAGE_STATES = [
    (lib.D3DRS_LIGHTING, 0), (lib.D3DRS_SHADEMODE, lib.D3DSHADE_FLAT), (lib.D3DRS_SPECULARENABLE, 0),
    (lib.D3DRS_ZENABLE, lib.D3DZB_FALSE), (lib.D3DRS_ALPHATESTENABLE, 0), (lib.D3DRS_COLORWRITEENABLE, 0xF),
    (lib.D3DRS_ALPHABLENDENABLE, 1), (lib.D3DRS_SRCBLEND, lib.D3DBLEND_ONE),
    (lib.D3DRS_DESTBLEND, lib.D3DBLEND_ZERO), (lib.D3DRS_BLENDOP, lib.D3DBLENDOP_ADD),
    (lib.D3DRS_SEPARATEALPHABLENDENABLE, 1), (lib.D3DRS_SRCBLENDALPHA, lib.D3DBLEND_ONE),
    (lib.D3DRS_DESTBLENDALPHA, lib.D3DBLEND_ONE), (lib.D3DRS_BLENDOPALPHA, lib.D3DBLENDOP_ADD),
]


def _decode_usage(draw, usage):
    """The float4 values of the element of a usage (index 0) for every vertex, or None."""
    raw = draw.vertices.view(np.uint8).reshape(len(draw.vertices), draw.stride)
    for e in draw.element_list():
        if e.Usage == usage and e.UsageIndex == 0:
            return decode(e.Type, raw[:, e.Offset:e.Offset + type_size(e.Type)]), e
    return None, None


def assembled(draw):
    """Vertex rows (into draw.vertices) of each primitive the draw assembles: (count, corners)."""
    n = vertex_count(draw.primitive, draw.count)
    if draw.indices is None:
        rows = draw.start_vertex + np.arange(n) if draw.buffers else np.arange(n)
    else:
        start = draw.start_index if draw.buffers else 0
        base = draw.base_vertex if draw.buffers else 0
        rows = base + draw.indices[start:start + n].astype(np.int64)
    return rows[assemble(draw.primitive, draw.count)]


class _ClipRecorder:
    """A device hook (device.set_recorder) that keeps, for each draw a vertex shader runs, the
    clip-space positions of the draw's vertex rows."""

    def __init__(self, scene):
        self.rows = [len(d.vertices) for d in scene.draws if not isinstance(d, Text)]
        self.positions = []
        self.colours = []

    def clear(self, *args):
        pass

    def draw(self, dev, desc):
        k = len(self.positions)
        sh = dev._shaders
        if sh.vs is None or dev._decl.pretransformed:
            self.positions.append(None)
            self.colours.append(None)
            return
        out = dev.process_vertices(0, self.rows[k], clip=True)
        self.positions.append(out["clip"])
        self.colours.append(np.concatenate([out["diffuse"], out["specular"]], axis=1))


def shader_positions(scene, devtype):
    """For each draw of the scene (Text left out): the clip-space positions of its vertex rows
    as the vertex shader gives them on a device of devtype, or None where no vertex shader
    runs. None for a scene without vertex shaders."""
    return shader_outputs(scene, devtype)[0]


def shader_outputs(scene, devtype):
    """(positions, colours): shader_positions, and for the same draws the vertex shader's
    COLOR0 and COLOR1 of each vertex row ((n, 8) float32). (None, None) for a scene without
    vertex shaders."""
    from ..testing import make_device
    from .scene import ShaderCode
    if not any(isinstance(a, ShaderCode) and a.kind == "vs" for d in scene.draws for c in d.calls for a in c[1:]):
        return None, None
    dev = make_device(scene.width, scene.height, scene.format, scene.depth, devtype=devtype)
    rec = _ClipRecorder(scene)
    previous = device_module.set_recorder(rec)
    try:
        replay(dev, scene)
    finally:
        device_module.set_recorder(previous)
    return rec.positions, rec.colours


def affected_primitives(scene, a, b, limit=None):
    """The coverage ids (1, 2, ...) of the primitives with a corner whose vertex shader position
    differs between positions a and b (shader_positions of two devices). With limit: a and b
    are the colours of shader_outputs, and a corner counts where a colour differs by more than
    limit (a vertex shader that picks a colour by a comparison near its edge)."""
    ids, next_id = [], 1
    k = 0
    for d in scene.draws:
        if isinstance(d, Text):
            continue
        prims = assembled(d)
        pa, pb = a[k], b[k]
        if pa is not None:
            if limit is None:
                moved = np.any(pa.view(np.uint64) != pb.view(np.uint64), axis=1)
            else:
                moved = np.any(np.abs(pa.astype(np.float64) - pb) > limit, axis=1)
            hit = np.nonzero(moved[prims].any(axis=1))[0]
            ids += (next_id + hit).tolist()
        next_id += len(prims)
        k += 1
    return np.array(ids, np.int64)


_SHADER_CALLS = ("SetVertexShader", "SetPixelShader")
_IDENTITY = D3DXMatrixIdentity(None)
_TRANSFORMS = (lib.D3DTS_WORLD, lib.D3DTS_VIEW, lib.D3DTS_PROJECTION)


def coverage_scene(scene, positions=None, only=None, depth=False):
    """The coverage-revealing form of a scene (see the package docstring). positions: the
    shader_positions of one device (draws a vertex shader runs take them); only: coverage ids
    to draw (the others are left out), or None for all; depth: keep the scene's depth test, so
    each pixel's id is the primitive that won it (its counts then mean nothing)."""
    draws = []
    next_id = 1
    carried = []
    transforms = {}                 # the transforms set so far (a shader draw's are identity)
    k = -1
    for d in scene.draws:
        if isinstance(d, Text):
            carried += d.calls          # text covers nothing; its calls (a Clear) go on
            continue
        k += 1
        for call in d.calls:
            if call[0] == "SetTransform":
                transforms[call[1]] = call[2]
        shader_pos = positions[k] if positions is not None else None
        if shader_pos is not None:
            pos, pos_elem = shader_pos.astype(np.float32), None
        else:
            pos, pos_elem = _decode_usage(d, lib.D3DDECLUSAGE_POSITIONT)
        if pos is None:
            pos, pos_elem = _decode_usage(d, lib.D3DDECLUSAGE_POSITION)
        psize, _ = _decode_usage(d, lib.D3DDECLUSAGE_PSIZE)
        prims = assembled(d)
        m, corners = prims.shape
        fields = [("pos", "<f4", 4)] + ([("psize", "<f4")] if psize is not None else []) + [("color", "<u4")]
        out = np.zeros(m * corners, np.dtype(fields))
        rows = prims.ravel()
        out["pos"] = pos[rows]
        if psize is not None:
            out["psize"] = psize[rows, 0]
        ids = next_id + np.arange(m, dtype=np.uint32)
        out["color"] = np.repeat(0x01000000 | (ids & 0xFFFFFF), corners)
        next_id += m
        if only is not None:
            keep = np.repeat(np.isin(ids, only), corners)
            out = out[keep]
            m = len(out) // corners
            if m == 0:
                carried += [c for c in d.calls if c[0] not in _SHADER_CALLS]
                continue
        usage = pos_elem.Usage if pos_elem is not None else lib.D3DDECLUSAGE_POSITION
        elements = [(0, 0, lib.D3DDECLTYPE_FLOAT4, 0, usage, 0)]
        offset = 16
        if psize is not None:
            elements.append((0, offset, lib.D3DDECLTYPE_FLOAT1, 0, lib.D3DDECLUSAGE_PSIZE, 0))
            offset += 4
        elements.append((0, offset, lib.D3DDECLTYPE_D3DCOLOR, 0, lib.D3DDECLUSAGE_COLOR, 0))
        kind = (lib.D3DPT_TRIANGLELIST if d.primitive in _TRIANGLES else
                lib.D3DPT_LINELIST if d.primitive in _LINES else lib.D3DPT_POINTLIST)
        # A Clear between draws (captured programs) clears the coverage too, to 0. No shader
        # is bound: a shader draw's positions are its clip positions, under identity transforms.
        calls = [c if c[0] != "Clear" else c[:4] + (0,) + c[5:] for c in carried + d.calls
                 if c[0] not in _SHADER_CALLS]
        carried = []
        calls += [("SetTransform", t, _IDENTITY if shader_pos is not None else transforms.get(t, _IDENTITY))
                  for t in _TRANSFORMS]
        calls += [("SetRenderState", s, v) for s, v in COVERAGE_STATES
                  if not (depth and s == lib.D3DRS_ZENABLE)]
        draws.append(Draw(kind, m, out, elements=elements, calls=calls))
    return Scene(scene.name + "/coverage", draws, scene.width, scene.height, lib.D3DFMT_A8R8G8B8,
                 scene.depth, clear_color=0, clear_z=1.0)


def coverage_maps(rgba):
    """(ids, counts) of a coverage frame: the last primitive's number and the write count."""
    p = rgba.astype(np.int64)
    return (p[..., 0] << 16) | (p[..., 1] << 8) | p[..., 2], p[..., 3]
