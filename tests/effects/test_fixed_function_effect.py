"""An effect that computes D3D9's own per-vertex lighting draws the fixed-function frame.

tests/effects/fx/fixedpointlight.fx is pointlight.fx's interface (the same parameters and
technique name) with fixed function's equation inside: Blinn's half vector toward the eye
(LOCALVIEWER), the light's three terms attenuated, no specular where N.L <= 0, diffuse and
specular saturated apart (COLOR0 / COLOR1) and added in the pixel shader. The Point Light Demo
drawn through it (samples/point_light_demo.py with the effect swapped in) must give
samples/point_light_grid.py's Gouraud frame, the same scene through SetLight / SetMaterial,
within 1/255 at every pixel outside the demo's GfxStats text.

Where they may differ by that 1/255, and why: fixed function lights in camera space (the
positions and normals multiplied by World x View), the effect in world space, so the lighting
vectors carry different float rounding (identical in exact arithmetic: the view is a rotation
and a translation); the effect's specular add happens in the pixel shader, fixed function's in
the fragment stage after it; and the C device's fixed function computes in float32.
"""
import os
import shutil
import sys

import numpy as np
import pytest

from d3d9emu import D3DDEVTYPE_REF


HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "golden"))
from golden import load_sample, render_sample  # noqa: E402


def test_fixed_function_equation_as_an_effect_draws_the_fixed_function_frame(devtype, tmp_path, monkeypatch):
    shutil.copy(os.path.join(HERE, "fx", "fixedpointlight.fx"), tmp_path / "pointlight.fx")
    demo = load_sample("point_light_demo")
    monkeypatch.setattr(demo, "FX_DIR", str(tmp_path))
    ref = ["--ref"] if devtype == D3DDEVTYPE_REF else []
    effect_frame = demo.main(["--out", ""] + ref)[..., :3].astype(np.int64)
    outside_text = np.ones(effect_frame.shape[:2], bool)
    outside_text[:90, :260] = False
    for flags in (["--ref"], []):                  # fixed function on REF and on the C device
        ff = render_sample("point_light_grid", "--shade", "gouraud", *flags)[..., :3].astype(np.int64)
        diff = np.abs(effect_frame - ff).max(-1)[outside_text]
        assert diff.max() <= 1, (flags, diff.max())
        assert (diff == 1).mean() < 0.001, (flags, (diff == 1).sum())
    # and it is not the lecture's effect: pointlight.fx's (R.V)^16 glare differs a lot
    lecture = render_sample("point_light_demo", *ref)[..., :3].astype(np.int64)
    assert np.abs(lecture - effect_frame).max() > 100
