"""Real windows on an Xvfb server: programs run as a user runs them, their windows read back
with xwd and compared with the frames they rendered, and keys and mouse sent through XTEST
(xdotool) as a keyboard would."""
import os

import numpy as np
from PIL import Image

from xwin import Program, focus, screenshot, window_of, xdotool

HERE = os.path.dirname(os.path.abspath(__file__))
PROGRAMS = os.path.join(HERE, "programs")
SAMPLES = os.path.join(os.path.dirname(os.path.dirname(HERE)), "samples")


def png(path):
    return np.asarray(Image.open(path).convert("RGB"))


def test_book1_window_shows_the_frame_and_keys_reach_GetAsyncKeyState(xdisplay, tmp_path):
    p = Program([os.path.join(PROGRAMS, "book1_keys.py"), tmp_path], xdisplay)
    try:
        p.expect("VK_LEFT 0")                             # 3 frames presented, no key held
        win = window_of(p.proc.pid, xdisplay)
        focus(win, xdisplay)
        shot = screenshot(win, xdisplay)
        frame = png(tmp_path / "left0.png")
        assert shot.shape == frame.shape == (240, 320, 3)
        assert (shot == frame).all()                      # the window shows the frame, pixel for pixel
        assert tuple(shot[230, 5]) == (0x20, 0x40, 0xA0)  # the blue clear (alpha 0 in the buffer)
        xdotool(xdisplay, "keydown", "Left")              # held: GetAsyncKeyState(VK_LEFT) & 0x8000
        p.expect("VK_LEFT 1")
        held = screenshot(win, xdisplay)
        assert (held == png(tmp_path / "left1.png")).all() and tuple(held[230, 5]) == (0xC0, 0x20, 0x20)
        xdotool(xdisplay, "keyup", "Left")
        p.expect("VK_LEFT 0")
        xdotool(xdisplay, "key", "Escape")                # the book's WndProc: Esc destroys the window
        line = p.expect("exit")
        assert line.startswith("exit 0 frames ") and p.wait() == 0
    finally:
        p.kill()


def test_book2_D3DApp_reads_the_keyboard_and_mouse_through_DirectInput(xdisplay):
    p = Program([os.path.join(PROGRAMS, "book2_input.py")], xdisplay)
    try:
        p.expect("ready")
        win = window_of(p.proc.pid, xdisplay)
        focus(win, xdisplay)
        shot = screenshot(win, xdisplay)
        assert shot.shape == (600, 800, 3) and (shot == (0x40, 0x40, 0x40)).all()
        xdotool(xdisplay, "mousemove", "--window", win, 400, 300)
        xdotool(xdisplay, "keydown", "w")
        p.expect("input W=1 LMB=0")
        assert (screenshot(win, xdisplay) == (0x20, 0x80, 0x20)).all()
        xdotool(xdisplay, "keyup", "w")
        p.expect("input W=0 LMB=0")
        before = [int(v) for v in p.seen[-1].split("mouse=")[1].split(",")]
        xdotool(xdisplay, "mousemove_relative", "--", 30, -20)
        line = p.expect("input W=0 LMB=0 mouse=%d,%d" % (before[0] + 30, before[1] - 20))
        xdotool(xdisplay, "mousedown", 1)
        p.expect("input W=0 LMB=1")
        xdotool(xdisplay, "mouseup", 1)
        p.expect("input W=0 LMB=0")
        xdotool(xdisplay, "key", "q")                     # the demo posts WM_CLOSE: run() ends
        assert p.expect("exit") == "exit 0" and p.wait() == 0
        assert line
    finally:
        p.kill()


def test_fly_the_point_light_camera(xdisplay, tmp_path):
    """The book's point-light sample with --window: the arrow keys orbit the camera."""
    out = tmp_path / "last.png"
    p = Program([os.path.join(SAMPLES, "point_light.py"), "--window", "--out", out], xdisplay)
    try:
        win = window_of(p.proc.pid, xdisplay)
        focus(win, xdisplay)
        first = _steady(win, xdisplay)                    # the scene from the start position
        assert first.shape == (480, 640, 3) and first.max() > 0
        xdotool(xdisplay, "keydown", "Right")             # angle += 0.5 rad/s while held
        import time
        time.sleep(1.0)
        xdotool(xdisplay, "keyup", "Right")
        moved = _steady(win, xdisplay)
        changed = (np.abs(moved.astype(int) - first.astype(int)).max(-1) > 16).mean()
        assert changed > 0.02, "the camera did not move (%.4f of the pixels changed)" % changed
        xdotool(xdisplay, "key", "Escape")
        assert p.wait() == 0
        assert (png(out) == moved).all()                  # the window showed the last frame
    finally:
        p.kill()


def _steady(win, env, timeout=20.0):
    """A screenshot once two taken 0.2 s apart agree and show something."""
    import time
    end = time.monotonic() + timeout
    last = None
    while time.monotonic() < end:
        shot = screenshot(win, env)
        if last is not None and shot.max() > 0 and (shot == last).all():
            return shot
        last = shot
        time.sleep(0.2)
    raise AssertionError("the window never showed a steady frame")
