"""Property tests (hypothesis) of the validation arithmetic against a plain-integer model: counts,
strides, offsets and index ranges, with the arguments given as Python ints, bools and numpy
integers of every width. The device must accept exactly what the model accepts, and what it
accepts must draw (C's own check of every index agrees)."""
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from d3d9emu import *
from d3d9emu._args import to_dword, to_int32, to_uint
from d3d9emu.testing import make_device

WIDTHS = [int, np.int8, np.uint8, np.int16, np.uint16, np.int32, np.uint32, np.int64, np.uint64]
# vertices n primitives use, per type (docs/behaviour.md §7.1): the model
RULE = {D3DPT_POINTLIST: (1, 0), D3DPT_LINELIST: (2, 0), D3DPT_LINESTRIP: (1, 1), D3DPT_TRIANGLELIST: (3, 0),
        D3DPT_TRIANGLESTRIP: (1, 2), D3DPT_TRIANGLEFAN: (1, 2)}
SETTINGS = settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])


def as_width(value, width):
    """value in the numpy type ``width`` if it fits there, else None (not representable)."""
    if width is int:
        return value
    info = np.iinfo(width)
    return width(value) if info.min <= value <= info.max else None


@st.composite
def typed_int(draw, lo, hi):
    v = draw(st.integers(lo, hi))
    w = draw(st.sampled_from(WIDTHS))
    t = as_width(v, w)
    return v, (t if t is not None else v)


@given(st.integers(-2 ** 70, 2 ** 70), st.sampled_from(WIDTHS))
@settings(max_examples=300, deadline=None)
def test_conversions_match_the_integer_model(v, width):
    t = as_width(v, width)
    if t is None:
        return
    for conv, ok, model in ((to_uint, 0 <= v < 2 ** 32, v), (to_int32, -2 ** 31 <= v < 2 ** 31, v),
                            (to_dword, -2 ** 31 <= v < 2 ** 32, v & 0xFFFFFFFF)):
        if ok:
            assert conv(t, "x") == model and type(conv(t, "x")) is int
        else:
            with pytest.raises(D3DError):
                conv(t, "x")


@pytest.fixture(scope="module")
def dev():
    d = make_device(16, 16, threads=1)
    d.SetFVF(D3DFVF_XYZRHW | D3DFVF_DIFFUSE)
    return d


@given(ptype=st.sampled_from(sorted(RULE)), count=typed_int(0, 70000), start=typed_int(0, 70000),
       length=st.integers(20, 4000), offset=st.sampled_from([0, 4, 8, 16, 20, 400]),
       stride=st.sampled_from([20, 24, 32, 64, 508]))
@SETTINGS
def test_draw_primitive_accepts_what_the_model_accepts(dev, ptype, count, start, length, offset, stride):
    (count, tcount), (start, tstart) = count, start
    vb = dev.CreateVertexBuffer(length, 0, 0, D3DPOOL_SYSTEMMEM, None)
    if offset > length:
        with pytest.raises(D3DError):
            dev.SetStreamSource(0, vb, offset, stride)
        return
    dev.SetStreamSource(0, vb, offset, stride)
    a, b = RULE[ptype]
    n = a * count + b
    avail = length - offset
    limit = 0 if avail < 20 else (avail - 20) // stride + 1        # the declaration reads 20 bytes
    ok = count == 0 or (count <= 16777215 and start + n <= limit)
    if ok:
        assert dev.DrawPrimitive(ptype, tstart, tcount) == D3D_OK
    else:
        with pytest.raises(D3DError):
            dev.DrawPrimitive(ptype, tstart, tcount)


@given(ptype=st.sampled_from(sorted(RULE)), count=typed_int(0, 40000), start=typed_int(0, 40000),
       base=typed_int(-40, 40), nidx=st.integers(1, 600), nverts=st.integers(1, 50), top=st.integers(0, 60),
       wide=st.booleans())
@SETTINGS
def test_draw_indexed_primitive_accepts_what_the_model_accepts(dev, ptype, count, start, base, nidx, nverts, top,
                                                               wide):
    (count, tcount), (start, tstart), (base, tbase) = count, start, base
    vb = dev.CreateVertexBuffer(20 * nverts, 0, 0, D3DPOOL_SYSTEMMEM, None)
    dev.SetStreamSource(0, vb, 0, 20)
    dtype = np.uint32 if wide else np.uint16
    ib = dev.CreateIndexBuffer(nidx * dtype().itemsize, 0, D3DFMT_INDEX32 if wide else D3DFMT_INDEX16,
                               D3DPOOL_SYSTEMMEM, None)
    idx = np.arange(nidx, dtype=np.int64) % (top + 1)
    ib.Lock(0, 0, 0)[:] = idx.astype(dtype)
    ib.Unlock()
    dev.SetIndices(ib)
    a, b = RULE[ptype]
    n = a * count + b
    ok = count == 0 or (count <= 16777215 and start + n <= nidx and
                        all(0 <= base + int(i) < nverts for i in idx[start:start + n]))
    if ok:
        assert dev.DrawIndexedPrimitive(ptype, tbase, 0, nverts, tstart, tcount) == D3D_OK
    else:
        with pytest.raises(D3DError):
            dev.DrawIndexedPrimitive(ptype, tbase, 0, nverts, tstart, tcount)


@given(ptype=st.sampled_from(sorted(RULE)), count=typed_int(0, 70000), nidx=st.integers(0, 400),
       nverts=st.integers(1, 40), top=st.integers(0, 50))
@SETTINGS
def test_draw_indexed_primitive_up_accepts_what_the_model_accepts(dev, ptype, count, nidx, nverts, top):
    count, tcount = count
    idx = (np.arange(nidx) % (top + 1)).astype(np.uint16)
    verts = np.zeros(nverts, [("p", "<f4", 4), ("c", "<u4")])
    a, b = RULE[ptype]
    n = a * count + b
    ok = count == 0 or (count <= 16777215 and n <= nidx and all(int(i) < nverts for i in idx[:n]))
    if ok:
        assert dev.DrawIndexedPrimitiveUP(ptype, 0, nverts, tcount, idx, D3DFMT_INDEX16, verts, 20) == D3D_OK
    else:
        with pytest.raises(D3DError):
            dev.DrawIndexedPrimitiveUP(ptype, 0, nverts, tcount, idx, D3DFMT_INDEX16, verts, 20)
    # afterwards stream 0 has no buffer and offset 0; a draw that failed once stream 0 was
    # bound leaves the UP stride, as Windows does (docs/behaviour.md §7.2)
    vb, offset, stride = dev.GetStreamSource(0)
    assert (vb, offset) == (None, 0) and stride in ((0,) if ok else (0, 20))
