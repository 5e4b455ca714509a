"""Disagreements found while building the reference device, each with a minimal repro.

A test marked ``xfail(strict=True)`` states what should hold and fails today because of a
defect outside d3d9emu/ref (in the C device); when the defect is fixed the test
passes, strict xfail turns that into a failure, and the mark should be removed. The REF side of
each finding is asserted normally.
"""
import numpy as np
import pytest

from d3d9emu import *
from d3d9emu.compare import Draw, Scene, compare_scene, create_device
from d3d9emu.ref.scenes import TL, TL_FVF, perspective_fov_lh, records, rs

# A pre-transformed triangle with one corner very far away (rhw 1e-30, w = 1e30) and one just
# beyond the guard band (x = 16400 > 16384). Cutting the edge between them from the inside
# corner, P = in + t (out - in) with t ~ 1 - 1e-33, cancels to garbage: the cut lands near
# w = 0 / outside the guard band, so it has no usable screen position. REF drops the triangle
# (pipeline.usable_cut); the C device projects it anyway, snaps NaN / huge values with
# (int64_t)floor(...) — undefined behaviour — and draws hundreds of pixels.
FAR_AND_BEYOND = [(10.0, 10.0, 0.5, 1e-30), (16400.0, 12.0, 0.5, 1.0), (12.0, 30.0, 0.5, 1.0)]


def _far_and_beyond_scene(fill=D3DFILL_SOLID):
    v = records(TL, [(x, y, z, w, 0xFFFFFFFF) for x, y, z, w in FAR_AND_BEYOND])
    return Scene("far_and_beyond", [Draw(D3DPT_TRIANGLELIST, 1, v, TL_FVF,
                                         calls=[rs(D3DRS_CULLMODE, D3DCULL_NONE), rs(D3DRS_FILLMODE, fill)])], 32, 32)


def test_ref_drops_a_cut_without_screen_position():
    c = compare_scene(_far_and_beyond_scene())
    assert c.ref_bad_cuts > 0 and c.covered_pixels == 0


@pytest.mark.xfail(strict=True, reason="HAL bug: clip.c projects and snaps cuts at w ~ 0 / far outside "
                                       "the guard band (UB in snap(), int64 overflow in setup)")
@pytest.mark.parametrize("fill", [D3DFILL_SOLID, D3DFILL_WIREFRAME, D3DFILL_POINT])
def test_hal_drops_a_cut_without_screen_position(fill):
    assert compare_scene(_far_and_beyond_scene(fill)).coverage_mismatches == 0


def _process_at_eye(devtype):
    """ProcessVertices of a vertex in front of the camera, then of one at the eye (w = 0)."""
    dev = create_device(devtype, 8, 8)
    dev.SetTransform(D3DTS_PROJECTION, perspective_fov_lh(1.0, 1.0, 1.0, 100.0))
    vb = dev.CreateVertexBuffer(12, 0, D3DFVF_XYZ, D3DPOOL_MANAGED)
    dev.SetFVF(D3DFVF_XYZ)
    dev.SetStreamSource(0, vb, 0, 12)
    out = []
    for p in [(0.5, 0.5, 5.0), (0.0, 0.0, 0.0)]:
        vb.Lock(0, 0, 0)[:] = np.array(p, np.float32).view(np.uint8)
        vb.Unlock()
        out.append(dev.process_vertices(0, 1)["position"][0].copy())
    return out


def test_ref_process_vertices_at_the_eye_is_not_a_stale_value():
    first, at_eye = _process_at_eye(D3DDEVTYPE_REF)
    assert np.isfinite(first).all()
    assert not np.isfinite(at_eye[:2]).any()        # x / w with w = 0: no position


@pytest.mark.xfail(strict=True, reason="HAL bug: d3d9emu_process_vertices reports pv[i].sx.. of a vertex "
                                       "with code != 0 and w == 0, which vertex.c never wrote (stale)")
def test_hal_process_vertices_at_the_eye_is_not_a_stale_value():
    first, at_eye = _process_at_eye(D3DDEVTYPE_HAL)
    assert not (at_eye == first).all()
