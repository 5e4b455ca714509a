"""HAL against REF: the metrics of one scene (colour, coverage, counters, depth) and images."""
import math
import os

import numpy as np

from .._ffi import lib
from .coverage import affected_primitives, coverage_maps, coverage_scene, shader_outputs
from .scene import MAX_DIFFERING, render

COUNTERS = ("draws", "vertices", "triangles", "triangles_clipped", "triangles_rasterized", "fragments")

class Comparison:
    """HAL against REF for one scene. Colour errors are in 1/255 steps (8-bit values)."""

    def __init__(self, name):
        self.name = name

    def as_dict(self):
        keys = ["name", "coverage_mismatches", "coverage_vs_ulp", "covered_pixels", "max_error", "mean_error",
                "differing_share", "psnr", "worst", "depth_max_lsb", "tolerance", "note",
                "hal_seconds", "ref_seconds", "counter_mismatches", "counter_vs_ulp", "moved_primitives", "color_vs_flips",
                "stencil_mismatches"]
        return {k: getattr(self, k, None) for k in keys}

    @property
    def max_channel_error(self):
        return int(max(self.max_error))

    @property
    def ok(self):
        """Coverage and counters identical, and colours within the scene's tolerance."""
        colours = self.max_channel_error <= self.tolerance
        if self.tolerance <= 1:
            colours = colours and self.differing_share <= MAX_DIFFERING
        return (self.coverage_mismatches == 0 and not self.counter_mismatches and colours
                and not getattr(self, "stencil_mismatches", 0))


def color_metrics(a, b, channels=4):
    """Metrics of rgba frame a against b (uint8, (H, W, 4)), over the first ``channels``
    channels: dict of max_error and mean_error (per channel), differing_share, psnr (dB,
    inf when identical) and worst = (x, y, a value, b value) of the largest error."""
    a = a[..., :channels].astype(np.int64)
    b = b[..., :channels].astype(np.int64)
    diff = np.abs(a - b)
    mse = float((diff.astype(np.float64) ** 2).mean())
    psnr = math.inf if mse == 0.0 else 10.0 * math.log10(255.0 ** 2 / mse)
    per_pixel = diff.max(axis=-1)
    y, x = np.unravel_index(int(np.argmax(per_pixel)), per_pixel.shape)
    return {
        "max_error": [int(v) for v in diff.reshape(-1, channels).max(axis=0)],
        "mean_error": [float(v) for v in diff.reshape(-1, channels).mean(axis=0)],
        "differing_share": float((per_pixel > 0).mean()),
        "psnr": psnr,
        "worst": (int(x), int(y), [int(v) for v in a[y, x]], [int(v) for v in b[y, x]]),
    }


def depth_lsb_difference(a, b, fmt):
    """Largest difference of two raw depth buffers, in units of the format's last bit."""
    if a is None or b is None:
        return None
    if fmt in (lib.D3DFMT_D24S8, lib.D3DFMT_D24X8):
        a, b = a >> 8, b >> 8
    if fmt == lib.D3DFMT_D32F_LOCKABLE:
        ia = a.view(np.int32).astype(np.int64)
        ib = b.view(np.int32).astype(np.int64)
        return int(np.abs(ia - ib).max())
    return int(np.abs(a.astype(np.int64) - b.astype(np.int64)).max())


def compare_scene(scene, generic=False, images=False):
    """Render scene (and its coverage form) on HAL and REF; returns a Comparison. With
    images=True, the frames and difference images are attached (hal, ref, diff, coverage_diff)."""
    c = Comparison(scene.name)
    c.tolerance, c.note = scene.tolerance, scene.note
    hal = render(scene, lib.D3DDEVTYPE_HAL, generic)
    ref = render(scene, lib.D3DDEVTYPE_REF)
    c.hal_seconds, c.ref_seconds = hal.seconds, ref.seconds
    channels = 4 if scene.format == lib.D3DFMT_A8R8G8B8 else 3
    c.depth_max_lsb = depth_lsb_difference(hal.depth, ref.depth, scene.depth)
    # vertex shader draws: each device's coverage from its own shader positions; mismatches
    # where a primitive with a vertex the two devices' float32 shader arithmetic put apart
    # covers a pixel (on either device) are counted apart, as coverage_vs_ulp
    (hal_pos, hal_col), (ref_pos, ref_col) = (shader_outputs(scene, lib.D3DDEVTYPE_HAL),
                                              shader_outputs(scene, lib.D3DDEVTYPE_REF))
    hal_cov = render(coverage_scene(scene, hal_pos), lib.D3DDEVTYPE_HAL, generic)
    ref_cov = render(coverage_scene(scene, ref_pos), lib.D3DDEVTYPE_REF)
    hal_ids, hal_counts = coverage_maps(hal_cov.rgba)
    ref_ids, ref_counts = coverage_maps(ref_cov.rgba)
    mismatch = (hal_ids != ref_ids) | (hal_counts != ref_counts)
    moved = affected_primitives(scene, hal_pos, ref_pos) if hal_pos is not None else np.zeros(0, np.int64)
    c.moved_primitives = len(moved)
    by_vs = np.zeros_like(mismatch)
    if len(moved) and mismatch.any():
        for devtype, pos in ((lib.D3DDEVTYPE_HAL, hal_pos), (lib.D3DDEVTYPE_REF, ref_pos)):
            _, counts = coverage_maps(render(coverage_scene(scene, pos, only=moved), devtype, generic).rgba)
            by_vs |= counts > 0
    by_vs &= mismatch
    if len(moved):
        # which primitive wins a pixel's depth test can differ too where primitives meet at
        # nearly the same depth (a wireframe's lines at their shared vertices)
        win = [coverage_maps(render(coverage_scene(scene, pos, depth=True), devtype, generic).rgba)[0]
               for devtype, pos in ((lib.D3DDEVTYPE_HAL, hal_pos), (lib.D3DDEVTYPE_REF, ref_pos))]
        by_vs |= (win[0] != win[1]) & (np.isin(win[0], moved) | np.isin(win[1], moved))
    c.coverage_vs_ulp = int(by_vs.sum())
    mismatch &= ~by_vs
    c.coverage_mismatches = int(mismatch.sum())
    # the colours of the pixels whose coverage the shader positions decided differently are
    # not compared (they are counted above), nor those of primitives with a vertex whose shader
    # colours the devices put more than 2/255 apart (a colour chosen by a comparison whose
    # operands, within the rule table's bounds, fall on different sides: counted as
    # color_vs_flips, in pixels)
    excluded = by_vs.copy()
    c.color_vs_flips = 0
    if hal_col is not None:
        flipped = affected_primitives(scene, hal_col, ref_col, limit=2.0 / 255.0)
        if len(flipped):
            _, counts = coverage_maps(render(coverage_scene(scene, ref_pos, only=flipped),
                                             lib.D3DDEVTYPE_REF).rgba)
            c.color_vs_flips = int((counts > 0).sum())
            excluded |= counts > 0
    hal_rgba = hal.rgba
    if excluded.any():
        hal_rgba = hal.rgba.copy()
        hal_rgba[excluded] = ref.rgba[excluded]
    m = color_metrics(hal_rgba, ref.rgba, channels)
    if scene.coverage_only:
        m["max_error"] = [0] * channels
    for k, v in m.items():
        setattr(c, k, v)
    # the stencil (the low byte of D24S8) must match exactly
    c.stencil_mismatches = (int(((hal.depth ^ ref.depth) & 0xFF).astype(bool).sum())
                            if scene.depth == lib.D3DFMT_D24S8 and hal.depth is not None else 0)
    # Both devices count the same things: primitives assembled, clipped, rasterized, fragments.
    # Where the vertex shader's float32 positions differ (moved primitives), the fragment
    # count may too: that difference is reported apart, as counter_vs_ulp.
    counters = {k: (hal.stats[k], ref.stats[k]) for k in COUNTERS if hal.stats[k] != ref.stats[k]}
    c.counter_vs_ulp = {}
    if len(moved) and "fragments" in counters:
        c.counter_vs_ulp["fragments"] = counters.pop("fragments")
    c.counter_mismatches = counters
    c.covered_pixels = int((ref_counts > 0).sum())
    c.ref_counts, c.hal_counts = ref_counts, hal_counts
    if images:
        c.hal, c.ref = hal.rgba, ref.rgba
        c.diff = difference_image(hal.rgba, ref.rgba, channels)
        c.coverage_diff = mismatch
    return c


def difference_image(a, b, channels=4, gain=32):
    """|a - b| per channel times gain, as an opaque RGB image (alpha error shown as grey)."""
    d = np.abs(a.astype(np.int64) - b.astype(np.int64))
    out = np.zeros(a.shape[:2] + (4,), np.uint8)
    out[..., :3] = np.clip(d[..., :3] * gain, 0, 255)
    if channels == 4:
        out[..., :3] = np.maximum(out[..., :3], np.clip(d[..., 3:4] * gain, 0, 255))
    out[..., 3] = 255
    return out


def save_images(c, folder):
    """Write <name>.png: HAL | REF | colour difference x32 | coverage mismatches (magenta)."""
    from PIL import Image      # Pillow loads only when images are asked for
    os.makedirs(folder, exist_ok=True)
    h, w = c.hal.shape[:2]
    cov = np.zeros((h, w, 4), np.uint8)
    cov[..., 3] = 255
    cov[c.coverage_diff] = (255, 0, 255, 255)
    strip = np.concatenate([c.hal, c.ref, c.diff, cov], axis=1).copy()
    strip[..., 3] = 255
    path = os.path.join(folder, c.name.replace("/", "_") + ".png")
    Image.fromarray(strip, "RGBA").convert("RGB").save(path)
    return path
