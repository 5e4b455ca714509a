"""The coverage-revealing form of a scene: which primitive covered each pixel, how many times.

See the package docstring (d3d9emu.compare) for what it forces and why both devices must give
identical coverage frames.
"""
import numpy as np

from .._ffi import lib
from ..ref.fetch import decode, type_size
from ..ref.pipeline import assemble, vertex_count
from .scene import Draw, Scene, Text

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


def coverage_scene(scene):
    """The coverage-revealing form of a scene (see the package docstring)."""
    draws = []
    next_id = 1
    carried = []
    for d in scene.draws:
        if isinstance(d, Text):
            carried += d.calls          # text covers nothing; its calls (a Clear) go on
            continue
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
        usage = pos_elem.Usage
        elements = [(0, 0, lib.D3DDECLTYPE_FLOAT4, 0, usage, 0)]
        offset = 16
        if psize is not None:
            elements.append((0, offset, lib.D3DDECLTYPE_FLOAT1, 0, lib.D3DDECLUSAGE_PSIZE, 0))
            offset += 4
        elements.append((0, offset, lib.D3DDECLTYPE_D3DCOLOR, 0, lib.D3DDECLUSAGE_COLOR, 0))
        kind = (lib.D3DPT_TRIANGLELIST if d.primitive in _TRIANGLES else
                lib.D3DPT_LINELIST if d.primitive in _LINES else lib.D3DPT_POINTLIST)
        # A Clear between draws (captured programs) clears the coverage too, to 0.
        calls = [c if c[0] != "Clear" else c[:4] + (0,) + c[5:] for c in carried + d.calls]
        carried = []
        calls += [("SetRenderState", s, v) for s, v in COVERAGE_STATES]
        draws.append(Draw(kind, m, out, elements=elements, calls=calls))
    return Scene(scene.name + "/coverage", draws, scene.width, scene.height, lib.D3DFMT_A8R8G8B8,
                 scene.depth, clear_color=0, clear_z=1.0)


def coverage_maps(rgba):
    """(ids, counts) of a coverage frame: the last primitive's number and the write count."""
    p = rgba.astype(np.int64)
    return (p[..., 0] << 16) | (p[..., 1] << 8) | p[..., 2], p[..., 3]
