"""Live windows: what a program presents, shown on the screen, with its keyboard and mouse
(the optional extra ``pip install "d3d9emu[window]"``, which brings pygame-ce).

The frameworks open one when asked (``app.InitD3D(..., window=True)``, ``D3DApp(...,
window=True)``, or ``D3D9EMU_WINDOW=1`` for unmodified programs; headless is the default):
the window of an HWND (d3d9emu/window.py) becomes a real window of its client size, every
``Present`` of a device drawing to that HWND shows the back buffer in it (stretched to the
client area, alpha ignored as a screen does), and ``pump()`` — called by the message loops and
by Present — turns the window's events into what a Win32 program sees:

- keys held feed ``GetAsyncKeyState`` (virtual-key codes) and the DirectInput keyboard
  (DIK_ scan codes, by key position); presses and releases are posted as WM_KEYDOWN / WM_KEYUP;
- mouse motion, buttons and wheel feed the DirectInput mouse (lX, lY, lZ in WHEEL_DELTA units,
  rgbButtons: left, right, middle, X1, X2) and the VK_LBUTTON ... codes;
- closing the window posts WM_CLOSE, resizing it WM_SIZE and WM_EXITSIZEMOVE, minimising and
  restoring WM_SIZE, focus changes WM_ACTIVATE.

Why pygame-ce: its wheels on PyPI carry SDL2 for Linux, macOS and Windows (nothing else to
install, no OpenGL needed — a software rasterizer's frame is a blit), it takes numpy-backed
frames without a copy (``pygame.image.frombuffer``), its ``pygame.Window`` gives several
windows per process with per-window events and raw key scan codes (which map one to one onto
DirectInput's), and it is actively maintained with frequent releases.
"""
import os

from ._ffi import lib

_pygame = None
_windows = {}                    # hwnd -> LiveWindow
keys_down = set()                # VK codes held in any live window (GetAsyncKeyState)
dik_down = set()                 # DIK codes held (the DirectInput keyboard)
buttons_down = set()             # DirectInput mouse buttons held (0 left, 1 right, 2 middle, 3-4 X)
_motion = [0, 0, 0]              # mouse motion and wheel since the last mouse read
messages = []                    # (hwnd, msg, wParam, lParam) posted by pump(), taken by the loops


class WindowUnavailable(RuntimeError):
    """A live window was asked for and cannot be opened here (the reason says why)."""


def _import_pygame():
    global _pygame
    if _pygame is None:
        os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
        try:
            import pygame
        except ImportError as e:
            raise WindowUnavailable("a live window needs the window extra: pip install \"d3d9emu[window]\" "
                                    "(pygame-ce; %s)" % e) from None
        if not hasattr(pygame, "Window"):
            raise WindowUnavailable("a live window needs pygame-ce 2.4 or newer (pygame.Window); pygame %s is "
                                    "installed: pip install \"d3d9emu[window]\"" % pygame.version.ver)
        _pygame = pygame
    return _pygame


_HEADLESS_DRIVERS = ("offscreen", "dummy")


def _init_display(pg):
    """Start SDL's video; refuse the headless drivers SDL falls back to without a display
    (a window nobody sees), unless SDL_VIDEODRIVER asks for one by name (tests do)."""
    import sys
    asked = os.environ.get("SDL_VIDEODRIVER", "").strip().lower()
    if sys.platform.startswith("linux") and not asked and not (os.environ.get("DISPLAY") or
                                                               os.environ.get("WAYLAND_DISPLAY")):
        raise WindowUnavailable("no display to open a window on (neither DISPLAY nor WAYLAND_DISPLAY is set); "
                                "run on a desktop, over ssh -X, or under xvfb-run")
    if not pg.display.get_init():
        try:
            pg.display.init()
        except pg.error as e:
            raise WindowUnavailable("no display to open a window on (%s)" % e) from None
    driver = pg.display.get_driver()
    if driver in _HEADLESS_DRIVERS and asked != driver:
        raise WindowUnavailable("no display to open a window on (SDL found only its %r video driver)" % driver)


def unavailable_reason():
    """None when a live window can be opened here, else why not (no pygame-ce, no display)."""
    try:
        _init_display(_import_pygame())
    except WindowUnavailable as e:
        return str(e)
    return None


def requested(window=None):
    """Whether a framework should open a live window: ``window`` when given, otherwise the
    environment variable D3D9EMU_WINDOW (1 / true / yes)."""
    if window is not None:
        return bool(window)
    return os.environ.get("D3D9EMU_WINDOW", "").strip().lower() in ("1", "true", "yes", "on")


# ---------------------------------------------------------------- key tables
def _scan_to_dik(pg):
    """pygame scan codes (USB key positions) -> DirectInput DIK_ codes (set-1 scan codes)."""
    pairs = {c: c for c in "ABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789"}
    pairs.update({"F%d" % i: "F%d" % i for i in range(1, 13)})
    pairs.update({"KP%d" % i: "NUMPAD%d" % i for i in range(10)})
    pairs.update({
        "ESCAPE": "ESCAPE", "MINUS": "MINUS", "EQUALS": "EQUALS", "BACKSPACE": "BACK", "TAB": "TAB",
        "LEFTBRACKET": "LBRACKET", "RIGHTBRACKET": "RBRACKET", "RETURN": "RETURN", "LCTRL": "LCONTROL",
        "SEMICOLON": "SEMICOLON", "APOSTROPHE": "APOSTROPHE", "GRAVE": "GRAVE", "LSHIFT": "LSHIFT",
        "BACKSLASH": "BACKSLASH", "COMMA": "COMMA", "PERIOD": "PERIOD", "SLASH": "SLASH", "RSHIFT": "RSHIFT",
        "KP_MULTIPLY": "MULTIPLY", "LALT": "LMENU", "SPACE": "SPACE", "CAPSLOCK": "CAPITAL",
        "NUMLOCKCLEAR": "NUMLOCK", "SCROLLLOCK": "SCROLL", "KP_MINUS": "SUBTRACT", "KP_PLUS": "ADD",
        "KP_PERIOD": "DECIMAL", "KP_ENTER": "NUMPADENTER", "RCTRL": "RCONTROL", "KP_DIVIDE": "DIVIDE",
        "PRINTSCREEN": "SYSRQ", "RALT": "RMENU", "PAUSE": "PAUSE", "HOME": "HOME", "UP": "UP",
        "PAGEUP": "PRIOR", "LEFT": "LEFT", "RIGHT": "RIGHT", "END": "END", "DOWN": "DOWN",
        "PAGEDOWN": "NEXT", "INSERT": "INSERT", "DELETE": "DELETE", "LGUI": "LWIN", "RGUI": "RWIN",
        "APPLICATION": "APPS", "NONUSBACKSLASH": "OEM_102", "KP_EQUALS": "NUMPADEQUALS",
    })
    out = {}
    for scan, dik in pairs.items():
        code = getattr(pg, "KSCAN_" + scan, None)
        if code is not None:
            out[code] = getattr(lib, "DIK_" + dik)
    return out


def _key_to_vk(pg):
    """pygame key codes (by the layout's meaning, as Windows' virtual keys) -> VK codes."""
    out = {getattr(pg, "K_" + c.lower()): ord(c) for c in "ABCDEFGHIJKLMNOPQRSTUVWXYZ"}
    out.update({getattr(pg, "K_%d" % i): ord(str(i)) for i in range(10)})
    out.update({getattr(pg, "K_F%d" % i): getattr(lib, "VK_F%d" % i) for i in range(1, 13)})
    out.update({getattr(pg, "K_KP%d" % i, getattr(pg, "K_KP_%d" % i, None)): getattr(lib, "VK_NUMPAD%d" % i)
                for i in range(10)})
    names = {
        "BACKSPACE": "BACK", "TAB": "TAB", "RETURN": "RETURN", "PAUSE": "PAUSE", "CAPSLOCK": "CAPITAL",
        "ESCAPE": "ESCAPE", "SPACE": "SPACE", "PAGEUP": "PRIOR", "PAGEDOWN": "NEXT", "END": "END",
        "HOME": "HOME", "LEFT": "LEFT", "UP": "UP", "RIGHT": "RIGHT", "DOWN": "DOWN", "PRINTSCREEN": "SNAPSHOT",
        "INSERT": "INSERT", "DELETE": "DELETE", "LGUI": "LWIN", "RGUI": "RWIN", "MENU": "APPS",
        "KP_MULTIPLY": "MULTIPLY", "KP_PLUS": "ADD", "KP_MINUS": "SUBTRACT", "KP_PERIOD": "DECIMAL",
        "KP_DIVIDE": "DIVIDE", "KP_ENTER": "RETURN", "NUMLOCKCLEAR": "NUMLOCK", "SCROLLLOCK": "SCROLL",
        "LSHIFT": "LSHIFT", "RSHIFT": "RSHIFT", "LCTRL": "LCONTROL", "RCTRL": "RCONTROL",
        "LALT": "LMENU", "RALT": "RMENU", "SEMICOLON": "OEM_1", "EQUALS": "OEM_PLUS", "COMMA": "OEM_COMMA",
        "MINUS": "OEM_MINUS", "PERIOD": "OEM_PERIOD", "SLASH": "OEM_2", "BACKQUOTE": "OEM_3",
        "LEFTBRACKET": "OEM_4", "BACKSLASH": "OEM_5", "RIGHTBRACKET": "OEM_6", "QUOTE": "OEM_7",
    }
    for key, vk in names.items():
        code = getattr(pg, "K_" + key, None)
        if code is not None:
            out[code] = getattr(lib, "VK_" + vk)
    out.pop(None, None)
    return out


# the generic codes Windows also reports while either side's key is down
_GENERIC_VK = {"LSHIFT": "SHIFT", "RSHIFT": "SHIFT", "LCONTROL": "CONTROL", "RCONTROL": "CONTROL",
               "LMENU": "MENU", "RMENU": "MENU"}
_tables = {}


def _tables_for(pg):
    if not _tables:
        _tables["dik"] = _scan_to_dik(pg)
        _tables["vk"] = _key_to_vk(pg)
        _tables["generic"] = {getattr(lib, "VK_" + k): getattr(lib, "VK_" + v) for k, v in _GENERIC_VK.items()}
        # pygame buttons 1 left, 2 middle, 3 right, 6 / 7 X1 / X2 (4 and 5 are the wheel's
        # legacy button events: the wheel comes as MOUSEWHEEL) -> DirectInput button, VK code
        _tables["buttons"] = {1: (0, lib.VK_LBUTTON), 3: (1, lib.VK_RBUTTON), 2: (2, lib.VK_MBUTTON),
                              6: (3, lib.VK_XBUTTON1), 7: (4, lib.VK_XBUTTON2)}
    return _tables


# ---------------------------------------------------------------- windows
class LiveWindow:
    """The on-screen window of one HWND."""

    def __init__(self, hwnd, record):
        """record: the HWND's HeadlessWindow (caption and client size; kept up to date here
        when the user resizes the window, as Windows does before sending WM_SIZE)."""
        pg = _import_pygame()
        caption, width, height = record.caption, record.client_width, record.client_height
        _init_display(pg)
        try:
            self._win = pg.Window(str(caption), (int(width), int(height)), resizable=True)
        except pg.error as e:
            raise WindowUnavailable("the window could not be opened (%s)" % e) from None
        self.hwnd = hwnd
        self.record = record
        self.presented = 0
        self._surface = self._win.get_surface()
        self._pending_size = None

    @property
    def size(self):
        return tuple(self._win.size)

    def resize(self, width, height):
        """Make the client area width x height (the framework resized its window)."""
        if (int(width), int(height)) != self.size:
            self._pending_size = (int(width), int(height))     # its WINDOWSIZECHANGED is ours
            self._win.size = (int(width), int(height))
            self._surface = self._win.get_surface()

    def set_caption(self, caption):
        self._win.title = str(caption)

    def present(self, rgba):
        """Show an (H, W, 4) uint8 RGBA frame, stretched to the client area; alpha ignored."""
        pg = _pygame
        h, w = rgba.shape[:2]
        img = pg.image.frombuffer(rgba, (w, h), "RGBX")
        self._surface = self._win.get_surface()
        if (w, h) != self._surface.get_size():
            img = pg.transform.scale(img, self._surface.get_size())
        self._surface.blit(img, (0, 0))
        self._win.flip()
        self.presented += 1

    def close(self):
        if self._win is not None:
            self._win.destroy()
            self._win = None


def open_window(hwnd, record):
    """Show the HWND's window (its HeadlessWindow record) on the screen; raises
    WindowUnavailable when it cannot be."""
    win = _windows.get(hwnd)
    if win is None:
        win = _windows[hwnd] = LiveWindow(hwnd, record)
    return win


def _lparam(lo, hi):
    return (int(hi) & 0xFFFF) << 16 | (int(lo) & 0xFFFF)


def get(hwnd):
    """The LiveWindow of an HWND, or None (headless)."""
    if hwnd is None or not _windows:
        return None
    try:
        return _windows.get(int(hwnd))
    except (TypeError, ValueError):
        return None


def any_open():
    return bool(_windows)


def close_window(hwnd):
    win = _windows.pop(hwnd, None)
    if win is not None:
        win.close()
    if not _windows:
        _release_all_input()


def present(hwnd, surface):
    """Device.Present: show the surface in the HWND's live window, if it has one."""
    win = get(hwnd)
    if win is None:
        return False
    win.present(surface.to_rgba())
    pump()
    return True


def _release_all_input():
    keys_down.clear()
    dik_down.clear()
    buttons_down.clear()
    take_motion()


def take_motion():
    """(dx, dy, dz) of the mouse since the last call (the DirectInput mouse's read)."""
    out = tuple(_motion)
    _motion[:] = [0, 0, 0]
    return out


def _add_motion(dx, dy, dz):
    _motion[0] += int(dx)
    _motion[1] += int(dy)
    _motion[2] += int(dz)


def pump():
    """Handle the live windows' pending events: update the held keys and buttons, the
    DirectInput devices' live input, and post the Win32 messages to ``messages``."""
    if not _windows:
        return
    pg = _pygame
    tables = _tables_for(pg)
    by_id = {w._win.id: w for w in _windows.values() if w._win is not None}
    for e in pg.event.get():
        win = getattr(e, "window", None)
        target = by_id.get(getattr(win, "id", None)) if win is not None else None
        hwnd = target.hwnd if target is not None else next(iter(_windows))
        t = e.type
        if t in (pg.KEYDOWN, pg.KEYUP):
            down = t == pg.KEYDOWN
            dik = tables["dik"].get(e.scancode)
            if dik is not None:
                (dik_down.add if down else dik_down.discard)(dik)
            vk = tables["vk"].get(e.key)
            if vk is not None:
                for code in (vk, tables["generic"].get(vk)):
                    if code is not None:
                        (keys_down.add if down else keys_down.discard)(code)
                # WM_KEYDOWN names a modifier by its generic code (VK_SHIFT, not VK_LSHIFT)
                messages.append((hwnd, lib.WM_KEYDOWN if down else lib.WM_KEYUP,
                                 tables["generic"].get(vk, vk), 0))
        elif t == pg.MOUSEMOTION:
            _add_motion(e.rel[0], e.rel[1], 0)
        elif t in (pg.MOUSEBUTTONDOWN, pg.MOUSEBUTTONUP):
            b = tables["buttons"].get(e.button)
            if b is not None:
                down = t == pg.MOUSEBUTTONDOWN
                (buttons_down.add if down else buttons_down.discard)(b[0])
                (keys_down.add if down else keys_down.discard)(b[1])
        elif t == pg.MOUSEWHEEL:
            _add_motion(0, 0, int(e.y) * lib.WHEEL_DELTA)
        elif t == pg.WINDOWCLOSE:
            messages.append((hwnd, lib.WM_CLOSE, 0, 0))
        elif t == pg.WINDOWSIZECHANGED and target is not None:
            if target._pending_size == (e.x, e.y):
                target._pending_size = None
                continue
            target.record.client_width, target.record.client_height = int(e.x), int(e.y)
            messages.append((hwnd, lib.WM_SIZE, lib.SIZE_RESTORED, _lparam(e.x, e.y)))
            messages.append((hwnd, lib.WM_EXITSIZEMOVE, 0, 0))
        elif t == pg.WINDOWMINIMIZED:
            messages.append((hwnd, lib.WM_SIZE, lib.SIZE_MINIMIZED, 0))
        elif t == pg.WINDOWRESTORED and target is not None:
            messages.append((hwnd, lib.WM_SIZE, lib.SIZE_RESTORED, _lparam(*target.size)))
        elif t == pg.WINDOWFOCUSGAINED:
            messages.append((hwnd, lib.WM_ACTIVATE, lib.WA_ACTIVE, 0))
        elif t == pg.WINDOWFOCUSLOST:
            # a window losing the focus gets no key releases: nothing stays held
            _release_all_input()
            messages.append((hwnd, lib.WM_ACTIVATE, lib.WA_INACTIVE, 0))


def take_messages():
    """The posted messages since the last call, oldest first."""
    out = list(messages)
    messages.clear()
    return out
