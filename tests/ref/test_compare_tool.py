"""The comparison tool itself: metrics, the coverage-revealing render, capture, the command."""
import json
import math
import os
import sys

import numpy as np
import pytest

from d3d9emu import *
from d3d9emu import compare
from d3d9emu.compare import (Draw, Scene, color_metrics, compare_scene, coverage_maps, coverage_scene, render,
                             sample_names, sample_scene)
from d3d9emu.compare.hard_cases import TL, TL_FVF, records
from d3d9emu.compare.scene import uses_shaders
from d3d9emu.testing import hal_runs_shaders
from d3d9emu.testing.plugin import SHADERS_REF_ONLY

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(__file__)), "golden"))
from golden import render_sample  # noqa: E402


def test_color_metrics_by_hand():
    # one channel of one pixel of 16 off by 10: max 10, mean 10/16, 1/16 of the pixels differ,
    # MSE = 100 / (16 pixels * 3 channels), PSNR = 10 log10(255^2 * 48 / 100) = 44.943 dB
    a = np.zeros((4, 4, 4), np.uint8)
    b = a.copy()
    b[1, 2, 0] = 10
    m = color_metrics(b, a, channels=3)
    assert m["max_error"] == [10, 0, 0]
    assert m["mean_error"] == [10 / 16, 0.0, 0.0]
    assert m["differing_share"] == 1 / 16
    assert m["psnr"] == pytest.approx(44.943, abs=1e-3)
    assert m["worst"] == (2, 1, [10, 0, 0], [0, 0, 0])
    assert color_metrics(a, a)["psnr"] == math.inf


def _quad(x0, y0, x1, y1):
    return [(x0, y0, 0.5, 1), (x1, y0, 0.5, 1), (x0, y1, 0.5, 1), (x1, y1, 0.5, 1)]


def test_coverage_frame_holds_last_primitive_and_count(devtype):
    # Strip quad (0,0)-(4,4): triangle 1 is (0,0) (4,0) (0,4), triangle 2 the odd one reversed,
    # (4,0) (4,4) (0,4) — with the default CULL_CCW it survives only if the expansion keeps that
    # order. The diagonal x + y = 4 is a left edge of triangle 2 (dy < 0 from (0,4) to (4,0))
    # and a right edge of triangle 1, so triangle 2 owns it. Then quad (2,0)-(6,4) on top:
    # triangles 3 ((x-2) + y < 4) and 4. Pixel (0,3): 1 only. (1,3): on the diagonal, 2.
    # (3,1): 2 then 3 -> id 3, count 2. (5,3): 4 only. (7,7): nothing.
    draws = [Draw(D3DPT_TRIANGLESTRIP, 2, records(TL, [(*p, 0xFFFFFFFF) for p in _quad(0, 0, 4, 4)]), TL_FVF),
             Draw(D3DPT_TRIANGLESTRIP, 2, records(TL, [(*p, 0xFFFFFFFF) for p in _quad(2, 0, 6, 4)]), TL_FVF)]
    cov = coverage_scene(Scene("t", draws, 8, 8))
    assert [d.primitive for d in cov.draws] == [D3DPT_TRIANGLELIST] * 2
    ids, counts = coverage_maps(render(cov, devtype).rgba)
    assert (ids[1, 3], counts[1, 3]) == (3, 2)
    assert (ids[3, 0], counts[3, 0]) == (1, 1)
    assert (ids[3, 1], counts[3, 1]) == (2, 1)
    assert (ids[3, 5], counts[3, 5]) == (4, 1)
    assert (ids[7, 7], counts[7, 7]) == (0, 0)
    assert counts.sum() == 16 + 16


def test_coverage_mismatch_is_seen():
    # the same draw with one corner moved by 1/256 pixel across a pixel centre: a coverage
    # difference of exactly the pixels that changed hands
    a = Scene("a", [Draw(D3DPT_TRIANGLELIST, 1, records(TL, [(0, 0, .5, 1, 0xFFFFFFFF), (8, 0, .5, 1, 0xFFFFFFFF),
                                                             (0, 8, .5, 1, 0xFFFFFFFF)]), TL_FVF)], 8, 8)
    b = Scene("b", [Draw(D3DPT_TRIANGLELIST, 1, records(TL, [(0, 0, .5, 1, 0xFFFFFFFF), (8.004, 0, .5, 1, 0xFFFFFFFF),
                                                             (0, 8.004, .5, 1, 0xFFFFFFFF)]), TL_FVF)], 8, 8)
    ca = coverage_maps(render(coverage_scene(a), D3DDEVTYPE_REF).rgba)[1]
    cb = coverage_maps(render(coverage_scene(b), D3DDEVTYPE_REF).rgba)[1]
    # the hypotenuse x + y = 8 holds pixel centres (1,7) .. (7,1): excluded (a right edge) in a,
    # inside in b
    assert (cb - ca).sum() == 7 and ((cb - ca) >= 0).all()


_SCENES = {}


def captured(name):
    if name not in _SCENES:
        _SCENES[name] = sample_scene(name)
    return _SCENES[name]


@pytest.mark.parametrize("name", sample_names())
def test_captured_samples_replay_exactly(name):
    scene = captured(name)
    shaders, hal = uses_shaders(scene), hal_runs_shaders()
    if not shaders or hal:
        assert (render(scene, D3DDEVTYPE_HAL).rgba == render_sample(name)).all()
    # the capture is the device's input whatever the device: a shader sample's replay is checked
    # on the C device once it runs shaders (each REF frame of the pillar demos takes seconds),
    # on REF until then
    if not shaders or not hal:
        assert (render(scene, D3DDEVTYPE_REF).rgba == render_sample(name, "--ref")).all()


# Samples with a documented float32 / float64 difference: (largest error, most differing pixels, why)
SAMPLE_LIMITS = {
    # The light (0.707, -0.707, 0.707) is exactly diagonal, and a reflected teapot vertex with a
    # normal (a, 0, -a) is exactly perpendicular to it: N.L is 0 in float64 (REF: no specular) and
    # rounds to a few 1e-8 in float32 (HAL: the specular term, 0.084, switches on) - the N.L > 0
    # rule's edge, like the light_range_rounding hard case. 12 pixels of the reflection.
    "stencil_mirror": (24, 40, "N.L exactly 0 at a reflected teapot vertex: float32 rounds it above 0"),
}


@pytest.mark.parametrize("name", sample_names())
def test_samples_hal_against_ref(name):
    scene = captured(name)
    if uses_shaders(scene) and not hal_runs_shaders():
        pytest.skip(SHADERS_REF_ONLY)
    c = compare_scene(scene)
    assert c.covered_pixels > 0 and c.coverage_mismatches == 0 and not c.counter_mismatches
    if name in SAMPLE_LIMITS:
        worst, pixels, _ = SAMPLE_LIMITS[name]
        assert c.max_channel_error <= worst and c.differing_share * scene.width * scene.height <= pixels
        return
    assert c.max_channel_error <= 1 and c.differing_share <= compare.MAX_DIFFERING
    # vertex shader scenes: where the devices' float32 positions differ by an ulp, a few pixels
    # change hands (counted apart); a few, never a visible share
    assert c.coverage_vs_ulp <= 1e-3 * c.covered_pixels and c.color_vs_flips <= 1e-3 * c.covered_pixels
    for hal, ref in c.counter_vs_ulp.values():
        assert abs(hal - ref) <= 1e-4 * ref


def test_command(capsys, tmp_path):
    assert compare.main(["docs_fill_rule", "--json", "--out", str(tmp_path)]) == 0
    row = json.loads(capsys.readouterr().out)
    assert row["name"] == "docs_fill_rule" and row["coverage_mismatches"] == 0 and row["covered_pixels"] == 25
    assert (tmp_path / "docs_fill_rule.png").exists()
    assert compare.main(["--list"]) == 0
    assert "fan_1000" in capsys.readouterr().out


def test_small_errors_in_ref_are_caught(monkeypatch):
    # The comparison is sensitive: a diffuse material 0.3 % too bright in REF's lighting, or
    # snapping one 1/256 pixel off, makes the hard cases fail.
    from d3d9emu.ref import lighting, raster
    from d3d9emu.compare.hard_cases import hard_case
    assert compare_scene(hard_case("eight_lights")).ok
    light = lighting.light
    monkeypatch.setattr(lighting, "light", lambda p, V, N, Cd, Ca, Cs, Ce: light(p, V, N, Cd * 1.003, Ca, Cs, Ce))
    assert not compare_scene(hard_case("eight_lights")).ok
    monkeypatch.undo()
    snap = raster.snap
    monkeypatch.setattr(raster, "snap", lambda s: snap(s) + 1)
    assert compare_scene(hard_case("grid_watertight_tl")).coverage_mismatches > 0
