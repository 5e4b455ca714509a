"""Fixtures of the live-window tests (d3d9emu/live.py, the optional ``window`` extra).

Without pygame-ce, or (for the tests of a real window) without Xvfb and the X tools, these
tests skip and say what to install; with D3D9EMU_REQUIRE_OPTIONAL naming ``window`` (CI sets
it, having installed them) a missing piece fails the tests instead of skipping them.
"""
import os
import shutil
import subprocess

import pytest

from d3d9emu import app, live

X_TOOLS = {"Xvfb": "xvfb", "xdotool": "xdotool", "xwd": "x11-apps"}


def required():
    return "window" in os.environ.get("D3D9EMU_REQUIRE_OPTIONAL", "").replace(",", " ").split()


def missing(reason):
    if required():
        pytest.fail(reason + " (D3D9EMU_REQUIRE_OPTIONAL asks for the window tests)")
    pytest.skip(reason)


def need_pygame():
    try:
        import pygame
    except ImportError:
        missing('pygame-ce is not installed: pip install "d3d9emu[window]"')
    if not hasattr(pygame, "Window"):
        missing('pygame-ce >= 2.4 is needed (pygame.Window): pip install "d3d9emu[window]"')
    return pygame


@pytest.fixture
def offscreen(monkeypatch):
    """pygame-ce on SDL's offscreen video driver (no display needed): live windows open, take
    frames and events in this process. Every window is closed afterwards."""
    pg = need_pygame()
    monkeypatch.setenv("SDL_VIDEODRIVER", "offscreen")
    if pg.display.get_init():
        pg.display.quit()
    yield pg
    for hwnd in list(live._windows):
        live.close_window(hwnd)
    app.MainWindow = None
    app.pressed_keys.clear()
    app._messages.clear()
    live.messages.clear()
    pg.display.quit()


@pytest.fixture(scope="session")
def xdisplay(tmp_path_factory):
    """An Xvfb server of its own: the environment (DISPLAY=:N) for programs run on it."""
    need_pygame()
    for tool, package in X_TOOLS.items():
        if shutil.which(tool) is None:
            missing("%s is not installed (Debian: apt-get install %s)" % (tool, package))
    read, write = os.pipe()
    log = open(tmp_path_factory.mktemp("xvfb") / "xvfb.log", "w")
    server = subprocess.Popen(["Xvfb", "-displayfd", str(write), "-screen", "0", "1024x768x24", "-nolisten", "tcp",
                               "-noreset"], pass_fds=(write,), stdout=log, stderr=log)
    os.close(write)
    number = b""
    with os.fdopen(read, "rb") as f:
        while not number.endswith(b"\n"):
            c = f.read(1)
            if not c:
                break
            number += c
    if not number.strip():
        server.kill()
        missing("Xvfb did not start (see %s)" % log.name)
    env = dict(os.environ, DISPLAY=":" + number.decode().strip())
    env.pop("SDL_VIDEODRIVER", None)
    env.pop("WAYLAND_DISPLAY", None)
    env.pop("D3D9EMU_WINDOW", None)
    yield env
    server.terminate()
    server.wait(10)
    log.close()
