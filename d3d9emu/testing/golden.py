"""Golden-image comparison for programs' own tests, in the way of matplotlib's image tests.

    from d3d9emu.testing import assert_frame_matches
    assert_frame_matches(dev, "goldens/teapot.png", tol=2)

compares what the device shows (its back buffer; or a surface, or an (H, W, 3|4) uint8 array)
with a stored PNG. A pixel is bad when any of its channels differs by more than ``tol`` (in
1/255 steps); the frame matches when at most ``max_bad_fraction`` of its pixels are bad (0 by
default: none). On a mismatch the files ``NAME-expected.png``, ``NAME-actual.png`` and
``NAME-diff.png`` (the absolute difference, brightened so the largest is white) go to
``diff_dir`` and ``FrameMismatch`` (an AssertionError) names them and the worst pixels.

Colour only, as a screen shows it: alpha is ignored unless ``alpha=True`` (then the golden
stores and compares RGBA). ``update=True`` writes the golden from the frame instead of
comparing; under pytest, ``--d3d9emu-update-goldens`` does that for every comparison (review
the new images before committing them) and ``--d3d9emu-diff-dir`` chooses ``diff_dir``.
"""
import os

import numpy as np

DEFAULT_DIFF_DIR = "frame-diffs"

# set by the pytest plugin from its command-line options (None: not under the plugin)
_options = {"update": None, "diff_dir": None}


class FrameMismatch(AssertionError):
    """A frame differs from its golden image. Attributes: golden, bad_pixels, bad_fraction,
    max_error, worst ([(x, y, expected, actual), ...]) and files (expected, actual, diff)."""


def frame_array(frame, alpha=False):
    """The RGB (or RGBA with alpha=True) uint8 array of a frame: an (H, W, 3|4) uint8 array,
    an IDirect3DSurface9 (or anything with to_rgba()), or a device (its first back buffer)."""
    if hasattr(frame, "GetBackBuffer") and not hasattr(frame, "to_rgba"):
        frame = frame.GetBackBuffer(0, 0)
    if hasattr(frame, "to_rgba"):
        frame = frame.to_rgba()
    a = np.asarray(frame)
    if a.dtype != np.uint8 or a.ndim != 3 or a.shape[2] not in (3, 4):
        raise TypeError("a frame is an (H, W, 3) or (H, W, 4) uint8 array, a surface or a device, not %s of %s"
                        % ("array %s" % (a.shape,) if a.ndim else type(frame).__name__, a.dtype))
    if alpha:
        if a.shape[2] == 3:
            a = np.concatenate([a, np.full(a.shape[:2] + (1,), 255, np.uint8)], axis=2)
        return np.ascontiguousarray(a)
    return np.ascontiguousarray(a[..., :3])


def _save(array, path):
    from PIL import Image
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    Image.fromarray(array, "RGBA" if array.shape[2] == 4 else "RGB").save(path, "PNG")


def _load(path, alpha):
    from PIL import Image
    with Image.open(path) as im:
        return np.asarray(im.convert("RGBA" if alpha else "RGB"))


def difference_image(expected, actual):
    """|expected - actual| per channel as an opaque RGB image, scaled so the largest
    difference is 255 (the alpha difference, when compared, shows as grey)."""
    d = np.abs(expected.astype(np.int16) - actual.astype(np.int16))
    rgb = d[..., :3]
    if d.shape[2] == 4:
        rgb = np.maximum(rgb, d[..., 3:4])
    peak = max(int(rgb.max()), 1)
    return ((rgb.astype(np.int32) * 510 + peak) // (2 * peak)).astype(np.uint8)     # rounded half up


def assert_frame_matches(frame, golden, tol=0, max_bad_fraction=0.0, diff_dir=None, update=None, alpha=False):
    """Assert that ``frame`` matches the PNG file ``golden`` (see the module docstring).
    Returns the number of bad pixels (0 unless max_bad_fraction allows some)."""
    actual = frame_array(frame, alpha)
    golden = os.fspath(golden)
    if not 0 <= tol <= 255:
        raise ValueError("tol is a per-channel difference 0..255, not %r" % (tol,))
    if update is None:
        update = bool(_options["update"])
    if diff_dir is None:
        diff_dir = _options["diff_dir"] or DEFAULT_DIFF_DIR
    if update:
        _save(actual, golden)
        return 0
    stem = os.path.splitext(os.path.basename(golden))[0]
    files = tuple(os.path.join(diff_dir, "%s-%s.png" % (stem, kind)) for kind in ("expected", "actual", "diff"))
    if not os.path.exists(golden):
        _save(actual, files[1])
        raise FrameMismatch("no golden image %s; the frame is in %s. Review it and copy it there, or run pytest "
                            "with --d3d9emu-update-goldens" % (golden, files[1]))
    expected = _load(golden, alpha)
    if expected.shape != actual.shape:
        _save(expected, files[0])
        _save(actual, files[1])
        raise FrameMismatch("%s: the frame is %dx%d, the golden image %dx%d; see %s and %s" % (
            golden, actual.shape[1], actual.shape[0], expected.shape[1], expected.shape[0], files[0], files[1]))
    err = np.abs(expected.astype(np.int16) - actual.astype(np.int16)).max(axis=2)
    bad = err > tol
    nbad = int(bad.sum())
    fraction = nbad / bad.size
    if fraction <= max_bad_fraction:
        return nbad
    _save(expected, files[0])
    _save(actual, files[1])
    _save(difference_image(expected, actual), files[2])
    order = np.argsort(err, axis=None)[::-1][:5]
    worst = []
    for k in order:
        y, x = divmod(int(k), err.shape[1])
        worst.append((x, y, tuple(int(v) for v in expected[y, x]), tuple(int(v) for v in actual[y, x])))
    e = FrameMismatch("%s: %d pixels (%.3f%%) differ by more than %d (allowed %.3f%%), the largest by %d; "
                      "worst (x, y) expected -> actual: %s; see %s" % (
                          golden, nbad, 100.0 * fraction, tol, 100.0 * max_bad_fraction, int(err.max()),
                          ", ".join("(%d, %d) %s -> %s" % w for w in worst), ", ".join(files)))
    e.golden, e.bad_pixels, e.bad_fraction, e.max_error, e.worst, e.files = (
        golden, nbad, fraction, int(err.max()), worst, files)
    raise e
