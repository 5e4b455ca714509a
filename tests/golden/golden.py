"""Golden-image comparison: a stored PNG, a per-channel tolerance, and on failure the actual
frame, a difference image and a list of the worst pixels in tests/_output/."""
import importlib.util
import os

import numpy as np
from PIL import Image

HERE = os.path.dirname(os.path.abspath(__file__))
EXPECTED = os.path.join(HERE, "expected")
OUTPUT = os.path.join(os.path.dirname(HERE), "_output")
SAMPLES = os.path.join(os.path.dirname(os.path.dirname(HERE)), "samples")


def load_sample(name):
    spec = importlib.util.spec_from_file_location("sample_" + name, os.path.join(SAMPLES, name + ".py"))
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def render_sample(name, *args):
    return load_sample(name).main(["--out", ""] + list(args))


def compare_golden(name, actual, tolerance, update=False, max_bad_fraction=0.0):
    """Compare RGBA `actual` with expected/<name>.png channel by channel. Pixels differing by
    more than `tolerance` in any channel count as bad; at most max_bad_fraction may be."""
    path = os.path.join(EXPECTED, name + ".png")
    if update or not os.path.exists(path):
        if not update:
            raise AssertionError("no golden image %s; run pytest --update-golden and review it" % path)
        Image.fromarray(actual[..., :3]).save(path)
        return
    expected = np.asarray(Image.open(path).convert("RGB"))
    assert expected.shape == actual[..., :3].shape, "size differs from the golden image"
    diff = np.abs(expected.astype(int) - actual[..., :3].astype(int))
    bad = diff.max(-1) > tolerance
    if bad.mean() > max_bad_fraction:
        os.makedirs(OUTPUT, exist_ok=True)
        Image.fromarray(actual[..., :3]).save(os.path.join(OUTPUT, name + "_actual.png"))
        scaled = np.clip(diff * 8, 0, 255).astype(np.uint8)
        Image.fromarray(scaled).save(os.path.join(OUTPUT, name + "_diff.png"))
        worst = np.argsort(diff.max(-1).ravel())[::-1][:20]
        with open(os.path.join(OUTPUT, name + "_diff.txt"), "w") as f:
            for k in worst:
                y, x = divmod(int(k), diff.shape[1])
                f.write("(%d, %d) expected %s actual %s\n" % (x, y, expected[y, x], actual[y, x, :3]))
        raise AssertionError("%s: %d pixels (%.3f%%) differ by more than %d; max diff %d; see %s"
                             % (name, bad.sum(), 100 * bad.mean(), tolerance, diff.max(), OUTPUT))
