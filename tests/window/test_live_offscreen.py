"""Live windows in this process on SDL's offscreen driver: what Present puts in the window, and
how the window's events become GetAsyncKeyState, DirectInput state and window messages. (The
events are posted with pygame.event.post here; test_xvfb.py sends real X input to real windows.)"""
import ctypes
import sys

import numpy as np
import pytest

from d3d9emu import *
from d3d9emu import app as d3d, live
from d3d9emu.app import (D3DApp, DirectInput, WA_INACTIVE, WM_ACTIVATE, WM_KEYDOWN, WM_KEYUP)
from d3d9emu.window import set_client_size

TL = np.dtype([("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("rhw", "<f4"), ("c", "<u4")])


def draw_frame(dev, clear=0x00336699):
    """A clear whose alpha is 0 (as the books clear) and a pre-transformed triangle."""
    dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, clear, 1.0, 0)
    dev.BeginScene()
    dev.SetFVF(D3DFVF_XYZRHW | D3DFVF_DIFFUSE)
    tri = np.array([(4, 4, 0.5, 1, 0xFFFF0000), (60, 10, 0.5, 1, 0xFF00FF00), (20, 44, 0.5, 1, 0xFF0000FF)], TL)
    dev.DrawPrimitiveUP(D3DPT_TRIANGLELIST, 1, tri, TL.itemsize)
    dev.EndScene()
    dev.Present(None, None, None, None)
    return dev.GetBackBuffer(0, 0).to_rgba()


def window_pixels(pg, hwnd):
    surf = live.get(hwnd)._win.get_surface()
    w, h = surf.get_size()
    return np.frombuffer(pg.image.tobytes(surf, "RGB"), np.uint8).reshape(h, w, 3)


def event(pg, kind, hwnd, **kw):
    pg.event.post(pg.event.Event(kind, window=live.get(hwnd)._win, **kw))


def key(pg, hwnd, down, k, scan):
    event(pg, pg.KEYDOWN if down else pg.KEYUP, hwnd, key=k, scancode=scan, mod=0, unicode="")


def key_messages():
    """The keyboard messages the windows posted (the offscreen driver also reports focus)."""
    return [m for m in live.take_messages() if m[1] in (WM_KEYDOWN, WM_KEYUP)]


def test_headless_stays_the_default(monkeypatch):
    monkeypatch.delenv("D3D9EMU_WINDOW", raising=False)
    dev = d3d.InitD3D(None, 32, 24, True, D3DDEVTYPE_HAL)
    assert d3d.MainWindow is None and not live.any_open()
    dev.Present(None, None, None, None)
    assert dev.frame_count == 1 and not live.any_open()


def test_present_shows_the_frame(offscreen):
    dev = d3d.InitD3D(None, 64, 48, True, D3DDEVTYPE_HAL, window=True, caption="t")
    rgba = draw_frame(dev)
    assert rgba[0, 63, 3] == 0                          # the clear's alpha is 0 ...
    shown = window_pixels(offscreen, d3d.MainWindow)
    assert shown.shape == (48, 64, 3) and (shown == rgba[..., :3]).all()   # ... and the screen ignores it
    assert live.get(d3d.MainWindow).presented == 1


def test_present_stretches_to_the_client_area(offscreen):
    dev = d3d.InitD3D(None, 64, 48, True, D3DDEVTYPE_HAL, window=True)
    set_client_size(d3d.MainWindow, 128, 96)            # the window grew; the back buffer did not
    assert live.get(d3d.MainWindow).size == (128, 96)
    rgba = draw_frame(dev)
    shown = window_pixels(offscreen, d3d.MainWindow)
    assert (shown == rgba[..., :3].repeat(2, axis=0).repeat(2, axis=1)).all()


def test_keys_feed_GetAsyncKeyState_DirectInput_and_messages(offscreen):
    pg = offscreen
    d3d.InitD3D(None, 32, 24, True, D3DDEVTYPE_HAL, window=True)
    hwnd = d3d.MainWindow
    di = DirectInput8Create(None, DIRECTINPUT_VERSION, IID_IDirectInput8, None)
    kb = di.CreateDevice(GUID_SysKeyboard, None)
    kb.SetDataFormat(c_dfDIKeyboard)
    kb.SetCooperativeLevel(hwnd, DISCL_NONEXCLUSIVE | DISCL_FOREGROUND)
    kb.Acquire()
    live.take_messages()
    key(pg, hwnd, True, pg.K_LEFT, pg.KSCAN_LEFT)
    key(pg, hwnd, True, pg.K_w, pg.KSCAN_W)
    key(pg, hwnd, True, pg.K_LSHIFT, pg.KSCAN_LSHIFT)
    live.pump()
    for vk in (d3d.VK_LEFT, ord("W"), d3d.VK_SHIFT, d3d.VK_LSHIFT):
        assert d3d.GetAsyncKeyState(vk) == 0x8000
    assert d3d.GetAsyncKeyState(d3d.VK_RIGHT) == 0 and d3d.GetAsyncKeyState(d3d.VK_RSHIFT) == 0
    keys = kb.GetDeviceState(256)
    assert {i for i in range(256) if keys[i] & 0x80} == {DIK_LEFT, DIK_W, DIK_LSHIFT}
    assert key_messages() == [(hwnd, WM_KEYDOWN, d3d.VK_LEFT, 0), (hwnd, WM_KEYDOWN, ord("W"), 0),
                                    (hwnd, WM_KEYDOWN, d3d.VK_SHIFT, 0)]    # as Windows names it
    key(pg, hwnd, False, pg.K_LEFT, pg.KSCAN_LEFT)
    keys = kb.GetDeviceState(256)                       # GetDeviceState pumps the window itself
    assert d3d.GetAsyncKeyState(d3d.VK_LEFT) == 0 and not keys[DIK_LEFT] and keys[DIK_W] == 0x80
    assert key_messages() == [(hwnd, WM_KEYUP, d3d.VK_LEFT, 0)]
    # losing the focus releases everything (no key-up arrives for what was held)
    event(pg, pg.WINDOWFOCUSLOST, hwnd)
    keys = kb.GetDeviceState(256)
    assert not any(keys) and d3d.GetAsyncKeyState(ord("W")) == 0
    assert live.take_messages()[-1] == (hwnd, WM_ACTIVATE, WA_INACTIVE, 0)


def test_mouse_feeds_DirectInput(offscreen):
    pg = offscreen
    d3d.InitD3D(None, 32, 24, True, D3DDEVTYPE_HAL, window=True)
    hwnd = d3d.MainWindow
    di = DirectInput8Create(None, DIRECTINPUT_VERSION, IID_IDirectInput8, None)
    mouse = di.CreateDevice(GUID_SysMouse, None)
    mouse.SetDataFormat(c_dfDIMouse2)
    mouse.SetCooperativeLevel(hwnd, DISCL_NONEXCLUSIVE | DISCL_FOREGROUND)
    mouse.Acquire()
    for rel in ((5, -3), (7, 1)):
        event(pg, pg.MOUSEMOTION, hwnd, pos=(10, 10), rel=rel, buttons=(0, 0, 0), touch=False)
    event(pg, pg.MOUSEBUTTONDOWN, hwnd, pos=(10, 10), button=3, touch=False)
    event(pg, pg.MOUSEBUTTONDOWN, hwnd, pos=(10, 10), button=4, touch=False)    # the wheel's legacy button
    event(pg, pg.MOUSEWHEEL, hwnd, x=0, y=2, flipped=False, touch=False, precise_x=0.0, precise_y=2.0)
    st = DIMOUSESTATE2()
    mouse.GetDeviceState(ctypes.sizeof(st), st)
    assert (st.lX, st.lY, st.lZ) == (12, -2, 2 * 120)   # the wheel in WHEEL_DELTA units
    assert list(st.rgbButtons) == [0, 0x80, 0, 0, 0, 0, 0, 0]    # right button is DirectInput's 1
    assert d3d.GetAsyncKeyState(d3d.VK_RBUTTON) == 0x8000 and d3d.GetAsyncKeyState(d3d.VK_LBUTTON) == 0
    mouse.GetDeviceState(ctypes.sizeof(st), st)
    assert (st.lX, st.lY, st.lZ) == (0, 0, 0) and st.rgbButtons[1] == 0x80   # motion is read once
    event(pg, pg.MOUSEBUTTONUP, hwnd, pos=(10, 10), button=3, touch=False)
    mouse.GetDeviceState(ctypes.sizeof(st), st)
    assert st.rgbButtons[1] == 0


def test_close_ends_EnterMsgLoop(offscreen):
    pg = offscreen
    dev = d3d.InitD3D(None, 32, 24, True, D3DDEVTYPE_HAL, window=True)
    hwnd = d3d.MainWindow
    deltas = []

    def Display(timeDelta):
        deltas.append(timeDelta)
        draw_frame(dev)
        if len(deltas) == 3:
            event(pg, pg.WINDOWCLOSE, hwnd)              # the title bar's close button
    # WM_CLOSE -> DefWindowProc -> DestroyWindow -> WM_DESTROY -> the book's WndProc quits
    assert d3d.EnterMsgLoop(Display) == 0
    assert len(deltas) == 3 and all(t >= 0 for t in deltas) and not live.any_open()


def test_escape_ends_EnterMsgLoop_and_a_port_may_bring_its_WndProc(offscreen, monkeypatch):
    pg = offscreen
    dev = d3d.InitD3D(None, 32, 24, True, D3DDEVTYPE_HAL, window=True)
    hwnd = d3d.MainWindow
    frames = []

    def Display(timeDelta):
        frames.append(timeDelta)
        draw_frame(dev)
        if len(frames) == 2:
            key(pg, hwnd, True, pg.K_ESCAPE, pg.KSCAN_ESCAPE)
    assert d3d.EnterMsgLoop(Display, dt=0.25) == 0
    assert frames == [0.25, 0.25] and not live.any_open()
    # a port's own WndProc gets the messages
    d3d.InitD3D(None, 32, 24, True, D3DDEVTYPE_HAL, window=True)
    seen = []

    def WndProc(h, msg, wParam, lParam):
        seen.append(msg)
        if msg == WM_KEYDOWN and wParam == ord("Q"):
            d3d.PostQuitMessage(7)
        return 0
    monkeypatch.setattr(d3d, "WndProc", WndProc)
    key(pg, d3d.MainWindow, True, pg.K_q, pg.KSCAN_Q)
    assert d3d.EnterMsgLoop(lambda dt: None) == 7 and WM_KEYDOWN in seen


def test_frames_bounds_a_live_loop(offscreen):
    dev = d3d.InitD3D(None, 32, 24, True, D3DDEVTYPE_HAL, window=True)
    n = []
    assert d3d.EnterMsgLoop(lambda dt: [n.append(dt), draw_frame(dev)], frames=4, dt=0.5) == 0
    assert n == [0.5] * 4 and live.any_open()


class Demo(D3DApp):
    def __init__(self):
        self.lost = self.reset = 0
        self.drawn = []
        D3DApp.__init__(self, None, "Demo", D3DDEVTYPE_HAL, D3DCREATE_HARDWARE_VERTEXPROCESSING, window=True)

    def onLostDevice(self):
        self.lost += 1

    def onResetDevice(self):
        self.reset += 1

    def drawScene(self):
        d3d.gd3dDevice.Clear(0, None, D3DCLEAR_TARGET, 0xFF804020, 1.0, 0)
        d3d.gd3dDevice.Present(0, 0, 0, 0)
        self.drawn.append(d3d.gd3dDevice.GetBackBuffer(0, 0).GetDesc().Width)


def test_D3DApp_window_resize_pause_and_close(offscreen):
    pg = offscreen
    demo = Demo()
    d3d.gd3dApp = demo
    hwnd = demo.getMainWnd()
    assert live.get(hwnd).size == (800, 600)
    assert demo.run(frames=2) == 0 and demo.drawn == [800, 800]
    shown = window_pixels(pg, hwnd)
    assert shown.shape == (600, 800, 3) and (shown == (0x80, 0x40, 0x20)).all()
    # the user drags the window to 640x400: WM_SIZE, WM_EXITSIZEMOVE -> Reset to the new size
    event(pg, pg.WINDOWSIZECHANGED, hwnd, x=640, y=400)
    assert demo.run(frames=1) == 0 and demo.drawn[-1] == 640 and (demo.lost, demo.reset) == (1, 1)
    assert d3d.GetClientRect(hwnd).right == 640
    # focus lost pauses the application (no frames drawn), focus gained resumes it
    event(pg, pg.WINDOWFOCUSLOST, hwnd)
    demo.run(frames=3)
    assert len(demo.drawn) == 3 and demo.mAppPaused
    event(pg, pg.WINDOWFOCUSGAINED, hwnd)
    demo.run(frames=1)
    assert len(demo.drawn) == 4 and not demo.mAppPaused
    # closing the window ends run() (WM_CLOSE -> DestroyWindow -> WM_DESTROY -> WM_QUIT)
    event(pg, pg.WINDOWCLOSE, hwnd)
    assert demo.run() == 0 and not live.any_open() and len(demo.drawn) == 4
    d3d.gd3dApp = None


def test_D3DApp_DirectInput_from_the_window(offscreen):
    pg = offscreen
    demo = Demo()
    d3d.gd3dApp = demo
    d3d.gDInput = DirectInput(DISCL_NONEXCLUSIVE | DISCL_FOREGROUND, DISCL_NONEXCLUSIVE | DISCL_FOREGROUND)
    key(pg, demo.getMainWnd(), True, pg.K_w, pg.KSCAN_W)
    event(pg, pg.MOUSEMOTION, demo.getMainWnd(), pos=(1, 1), rel=(-4, 9), buttons=(1, 0, 0), touch=False)
    event(pg, pg.MOUSEBUTTONDOWN, demo.getMainWnd(), pos=(1, 1), button=1, touch=False)
    d3d.gDInput.poll()
    assert d3d.gDInput.keyDown(DIK_W) and not d3d.gDInput.keyDown(DIK_S)
    assert (d3d.gDInput.mouseDX(), d3d.gDInput.mouseDY()) == (-4.0, 9.0) and d3d.gDInput.mouseButtonDown(0)
    d3d.gDInput.Release()
    d3d.gDInput = None
    d3d.gd3dApp = None


def test_no_display_or_no_pygame_is_a_clear_error(monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.delenv("SDL_VIDEODRIVER", raising=False)
    if _has_pygame():
        if live._pygame is not None and live._pygame.display.get_init():
            live._pygame.display.quit()
        with pytest.raises(live.WindowUnavailable, match="neither DISPLAY nor WAYLAND_DISPLAY"):
            d3d.InitD3D(None, 32, 24, True, D3DDEVTYPE_HAL, window=True)
        assert "DISPLAY" in live.unavailable_reason()
    monkeypatch.setattr(live, "_pygame", None)
    monkeypatch.setitem(sys.modules, "pygame", None)           # as if pygame-ce were not installed
    with pytest.raises(live.WindowUnavailable, match=r'pip install "d3d9emu\[window\]"'):
        d3d.InitD3D(None, 32, 24, True, D3DDEVTYPE_HAL, window=True)
    # D3D9EMU_WINDOW=1 asks for the window in unmodified programs
    monkeypatch.setenv("D3D9EMU_WINDOW", "1")
    with pytest.raises(live.WindowUnavailable):
        d3d.InitD3D(None, 32, 24, True, D3DDEVTYPE_HAL)
    with pytest.raises(SystemExit):                             # a sample's --window: an argparse error
        d3d.sample_arguments(["--window"], "x")
    assert not live.any_open()


def _has_pygame():
    try:
        import pygame  # noqa: F401
        return True
    except ImportError:
        return False
