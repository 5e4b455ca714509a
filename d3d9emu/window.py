"""Headless windows: HWND handles (plain ints, so they fit D3DPRESENT_PARAMETERS.hDeviceWindow)
with a caption and a client area, for book 2's framework and the device.

A device created with a zero back-buffer size takes its window's client size, as D3D9 does;
without a window (hwnd None) it uses 640x480.

``show_live(hwnd)`` puts a window on the screen (d3d9emu/live.py, the ``window`` extra): from
then on Present shows the frames of the devices drawing to it, and resizing or destroying the
HWND here resizes or closes the real window.
"""
import itertools

_windows = {}
_handles = itertools.count(0x00010010, 0x10)


class HeadlessWindow:
    def __init__(self, caption, width, height, style):
        self.caption = caption
        self.client_width = int(width)
        self.client_height = int(height)
        self.style = style
        self.visible = False
        self.live = None            # a live.LiveWindow while the window is on the screen


def CreateHeadlessWindow(caption, width, height, style=0):
    """-> HWND of a new window with a client area of width x height pixels."""
    hwnd = next(_handles)
    _windows[hwnd] = HeadlessWindow(caption, width, height, style)
    return hwnd


def get_window(hwnd):
    """The HeadlessWindow of a handle, or None."""
    if hwnd is None:
        return None
    try:
        return _windows.get(int(hwnd))
    except (TypeError, ValueError, OverflowError):
        return None


def client_size(hwnd):
    """(width, height) of the window's client area, or None for an unknown handle."""
    w = get_window(hwnd)
    return None if w is None else (w.client_width, w.client_height)


def set_client_size(hwnd, width, height):
    w = get_window(hwnd)
    if w is not None:
        w.client_width, w.client_height = int(width), int(height)
        if w.live is not None:
            w.live.resize(width, height)


def DestroyHeadlessWindow(hwnd):
    w = _windows.pop(int(hwnd), None)
    if w is not None and w.live is not None:
        from . import live
        live.close_window(int(hwnd))
        w.live = None


def show_live(hwnd):
    """Open the HWND's window on the screen -> live.LiveWindow (live.WindowUnavailable when
    there is no pygame-ce or no display)."""
    from . import live
    w = get_window(hwnd)
    if w is None:
        raise ValueError("show_live: %r is not a window handle" % (hwnd,))
    if w.live is None:
        w.live = live.open_window(int(hwnd), w)
        w.visible = True
    return w.live


def present(hwnd, surface):
    """Show a presented back buffer in the HWND's live window; False when it has none."""
    w = get_window(hwnd)
    if w is None or w.live is None:
        return False
    from . import live
    return live.present(int(hwnd), surface)
