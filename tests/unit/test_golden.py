"""d3d9emu.testing.assert_frame_matches and the plugin's assert_frame fixture: what passes,
what fails, and the files a failure leaves."""
import importlib.metadata

import numpy as np
import pytest
from PIL import Image

from d3d9emu import *
from d3d9emu.testing import FrameMismatch, assert_frame_matches, make_device


def gradient(h=12, w=16):
    img = np.zeros((h, w, 4), np.uint8)
    img[..., 0] = np.arange(w)[None, :] * 15
    img[..., 1] = np.arange(h)[:, None] * 20
    img[..., 2] = 77
    img[..., 3] = 255
    return img


def save(path, rgb):
    Image.fromarray(rgb).save(path)


def read(path):
    return np.asarray(Image.open(path).convert("RGB"))


def test_identical_frame_matches(tmp_path):
    img = gradient()
    save(tmp_path / "g.png", img[..., :3])
    assert assert_frame_matches(img, tmp_path / "g.png") == 0
    assert not (tmp_path / "diffs").exists()


def test_tolerance_is_per_channel_and_bad_fraction_counts_pixels(tmp_path):
    img = gradient()
    save(tmp_path / "g.png", img[..., :3])
    off = img.copy()
    off[3, 4, 1] += 2                       # one pixel, one channel, 2 steps
    assert assert_frame_matches(off, tmp_path / "g.png", tol=2, diff_dir=tmp_path / "d") == 0
    with pytest.raises(FrameMismatch) as e:
        assert_frame_matches(off, tmp_path / "g.png", tol=1, diff_dir=tmp_path / "d")
    assert e.value.bad_pixels == 1 and e.value.max_error == 2
    assert e.value.worst[0] == (4, 3, tuple(img[3, 4, :3]), tuple(off[3, 4, :3]))
    # one bad pixel of 192 is 0.52 %: allowed at 1 %, not at 0.5 %
    assert assert_frame_matches(off, tmp_path / "g.png", tol=1, max_bad_fraction=0.01, diff_dir=tmp_path / "d") == 1
    with pytest.raises(FrameMismatch):
        assert_frame_matches(off, tmp_path / "g.png", tol=1, max_bad_fraction=0.005, diff_dir=tmp_path / "d")


def test_failure_writes_expected_actual_and_diff(tmp_path):
    img = gradient()
    save(tmp_path / "scene.png", img[..., :3])
    off = img.copy()
    off[5, 6, :3] = (0, 0, 0)
    off[1, 1, 2] = 80                        # differs by 3
    with pytest.raises(FrameMismatch) as e:
        assert_frame_matches(off, tmp_path / "scene.png", tol=0, diff_dir=tmp_path / "out")
    expected, actual, diff = e.value.files
    assert [p.split("/")[-1] for p in e.value.files] == ["scene-expected.png", "scene-actual.png", "scene-diff.png"]
    for p in e.value.files:
        assert p in str(e.value)
    assert (read(expected) == img[..., :3]).all() and (read(actual) == off[..., :3]).all()
    d = read(diff)
    # the difference brightened so its largest value is 255; unchanged pixels are black
    # (5, 6) was (90, 100, 77), now black: the peak is 100 -> 255 / 100 per step, rounded
    assert tuple(img[5, 6, :3]) == (90, 100, 77)
    assert tuple(d[5, 6]) == (230, 255, 196)          # 229.5, 255, 196.35
    assert tuple(d[1, 1]) == (0, 0, 8)                # 3 steps: 7.65
    mask = np.ones(d.shape[:2], bool)
    mask[5, 6] = mask[1, 1] = False
    assert d[mask].max() == 0


def test_missing_golden_keeps_the_frame(tmp_path):
    img = gradient()
    with pytest.raises(FrameMismatch, match="no golden image .*--d3d9emu-update-goldens"):
        assert_frame_matches(img, tmp_path / "new.png", diff_dir=tmp_path / "out")
    assert (read(tmp_path / "out" / "new-actual.png") == img[..., :3]).all()


def test_size_mismatch(tmp_path):
    save(tmp_path / "g.png", gradient(8, 8)[..., :3])
    with pytest.raises(FrameMismatch, match="the frame is 16x12, the golden image 8x8"):
        assert_frame_matches(gradient(), tmp_path / "g.png", diff_dir=tmp_path / "out")


def test_update_writes_the_golden(tmp_path):
    img = gradient()
    assert assert_frame_matches(img, tmp_path / "sub" / "g.png", update=True) == 0
    assert (read(tmp_path / "sub" / "g.png") == img[..., :3]).all()


def test_devices_surfaces_and_alpha(tmp_path):
    dev = make_device(16, 8)
    dev.Clear(0, None, D3DCLEAR_TARGET, 0x00336699, 1.0, 0)       # alpha 0, as the books clear
    save(tmp_path / "g.png", np.tile(np.array([0x33, 0x66, 0x99], np.uint8), (8, 16, 1)))
    assert_frame_matches(dev, tmp_path / "g.png")                 # what a screen shows: no alpha
    assert_frame_matches(dev.GetBackBuffer(0, 0), tmp_path / "g.png")
    # alpha=True stores and compares RGBA: the opaque golden differs in alpha everywhere
    with pytest.raises(FrameMismatch, match="128 pixels"):
        assert_frame_matches(dev, tmp_path / "g.png", alpha=True, diff_dir=tmp_path / "out")
    assert_frame_matches(dev, tmp_path / "a.png", alpha=True, update=True)
    assert_frame_matches(dev, tmp_path / "a.png", alpha=True)
    with Image.open(tmp_path / "a.png") as im:
        assert im.mode == "RGBA"


def test_bad_frames_are_type_errors(tmp_path):
    with pytest.raises(TypeError, match="uint8 array"):
        assert_frame_matches(np.zeros((4, 4, 3), np.float32), tmp_path / "g.png")
    with pytest.raises(TypeError, match="uint8 array"):
        assert_frame_matches("frame.png", tmp_path / "g.png")
    with pytest.raises(ValueError, match="0..255"):
        assert_frame_matches(gradient(), tmp_path / "g.png", tol=300)


def test_plugin_is_a_pytest11_entry_point():
    eps = importlib.metadata.entry_points(group="pytest11")
    assert any(ep.value == "d3d9emu.testing.plugin" for ep in eps)


USER_TESTS = '''
import os
from d3d9emu import *
from d3d9emu.testing import make_device

def test_scene(assert_frame):
    dev = make_device(16, 8)
    dev.Clear(0, None, D3DCLEAR_TARGET, int(os.environ.get("SCENE_COLOR", "0xFF336699"), 16), 1.0, 0)
    assert_frame(dev, "goldens/scene.png", tol=1)
'''


def test_plugin_fixture_update_compare_and_fail(pytester, monkeypatch):
    # no conftest: the entry point loads the plugin, as in any project with d3d9emu installed
    pytester.makepyfile(test_user=USER_TESTS)
    r = pytester.runpytest_subprocess("-p", "no:cacheprovider", "--d3d9emu-update-goldens")
    r.assert_outcomes(passed=1)
    golden = pytester.path / "goldens" / "scene.png"
    assert golden.exists() and tuple(read(golden)[0, 0]) == (0x33, 0x66, 0x99)
    r.stdout.fnmatch_lines(["*d3d9emu: 1 golden images written*", "*goldens/scene.png"])
    pytester.runpytest_subprocess("-p", "no:cacheprovider").assert_outcomes(passed=1)
    monkeypatch.setenv("SCENE_COLOR", "0xFF336A99")      # green 0x66 -> 0x6A: over tol 1
    r = pytester.runpytest_subprocess("-p", "no:cacheprovider", "--d3d9emu-diff-dir", "out")
    r.assert_outcomes(failed=1)
    r.stdout.fnmatch_lines(["*FrameMismatch*128 pixels*differ by more than 1*"])
    out = pytester.path / "out" / "test_user.py_test_scene"
    assert sorted(p.name for p in out.iterdir()) == ["scene-actual.png", "scene-diff.png", "scene-expected.png"]
    monkeypatch.setenv("SCENE_COLOR", "0xFF336799")      # within tol 1
    pytester.runpytest_subprocess("-p", "no:cacheprovider").assert_outcomes(passed=1)
