"""DirectInput 8, headless: DirectInput8Create, the system keyboard and mouse, and a script
that plays the input a program reads.

    from d3d9emu import *
    di = DirectInput8Create(None, DIRECTINPUT_VERSION, IID_IDirectInput8, None)
    kb = di.CreateDevice(GUID_SysKeyboard, None)
    kb.SetDataFormat(c_dfDIKeyboard)
    kb.SetCooperativeLevel(hwnd, DISCL_NONEXCLUSIVE | DISCL_FOREGROUND)
    kb.Acquire()
    keys = bytearray(256)
    kb.GetDeviceState(256, keys)          # keys[DIK_W] & 0x80 while W is held

Headless there is no keyboard or mouse: what the devices report comes from ``dinput.script``
(no key held, no motion, unless a program or a test says otherwise); with a live window
(d3d9emu/live.py) the window's keyboard and mouse are added to it::

    from d3d9emu import dinput
    dinput.script.press(DIK_W)                      # held until released
    dinput.script.move(dx=12)                       # mouse motion read by the next mouse poll
    dinput.script.queue(keys=[DIK_S], dx=-3)        # one poll's state, then the held state again
    dinput.script.lose()                            # the next reads fail with DIERR_INPUTLOST

As in DirectInput, a failing call raises D3DError with the DIERR_ code (not acquired, wrong
size, wrong data format, ...).
"""
import collections
import ctypes
import re
import uuid

from . import live
from ._ffi import lib
from .hresult import D3DError
from .resource import Unknown
from .types import _struct

_CONSTANT = re.compile(r"^(DIK|DISCL|DIERR)_[A-Z0-9_]+$|^(DI_OK|DI_NOEFFECT|DIRECTINPUT_VERSION)$")
CONSTANTS = {n: getattr(lib, n) for n in dir(lib) if _CONSTANT.match(n)}
globals().update(CONSTANTS)

DIMOUSESTATE = _struct("DIMOUSESTATE")
DIMOUSESTATE2 = _struct("DIMOUSESTATE2")

# GUIDs of dinput.h
GUID_SysMouse = uuid.UUID("6F1D2B60-D5A0-11CF-BFC7-444553540000")
GUID_SysKeyboard = uuid.UUID("6F1D2B61-D5A0-11CF-BFC7-444553540000")
IID_IDirectInput8A = uuid.UUID("BF798030-483A-4DA2-AA99-5D64ED369700")
IID_IDirectInput8W = uuid.UUID("BF798031-483A-4DA2-AA99-5D64ED369700")
IID_IDirectInput8 = IID_IDirectInput8A


class DIDATAFORMAT:
    """One of the predefined data formats (c_dfDIKeyboard, c_dfDIMouse, c_dfDIMouse2)."""

    def __init__(self, name, kind, dwDataSize):
        self.name, self.kind, self.dwDataSize = name, kind, dwDataSize

    def __repr__(self):
        return self.name


c_dfDIKeyboard = DIDATAFORMAT("c_dfDIKeyboard", "keyboard", 256)
c_dfDIMouse = DIDATAFORMAT("c_dfDIMouse", "mouse", ctypes.sizeof(DIMOUSESTATE))
c_dfDIMouse2 = DIDATAFORMAT("c_dfDIMouse2", "mouse", ctypes.sizeof(DIMOUSESTATE2))


def _error(hr, message):
    return D3DError(hr, message)


# ---------------------------------------------------------------- the script
class InputScript:
    """What the headless keyboard and mouse report."""

    def __init__(self):
        self.clear()

    def clear(self):
        """No key or button held, no motion, nothing queued or lost."""
        self.keys = set()
        self.buttons = set()
        self._motion = [0, 0, 0]
        self._keyboard_queue = collections.deque()
        self._mouse_queue = collections.deque()
        self._lost = set()

    def press(self, *keys):
        """Hold DIK_ keys down until release()."""
        for k in keys:
            self.keys.add(_key(k))

    def release(self, *keys):
        for k in keys:
            self.keys.discard(_key(k))

    def press_button(self, *buttons):
        """Hold mouse buttons (0 left, 1 right, 2 middle, ... 7)."""
        for b in buttons:
            self.buttons.add(_button(b))

    def release_button(self, *buttons):
        for b in buttons:
            self.buttons.discard(_button(b))

    def move(self, dx=0, dy=0, dz=0):
        """Mouse motion (mickeys; dz is the wheel), reported by the next mouse read."""
        self._motion[0] += int(dx)
        self._motion[1] += int(dy)
        self._motion[2] += int(dz)

    def queue(self, keys=(), dx=0, dy=0, dz=0, buttons=()):
        """One poll's input: the next keyboard read also sees ``keys`` down, the next mouse read
        reports this motion and also sees ``buttons`` down. Entries are read in order, one per
        GetDeviceState of each device."""
        self._keyboard_queue.append(frozenset(_key(k) for k in keys))
        self._mouse_queue.append((int(dx), int(dy), int(dz), frozenset(_button(b) for b in buttons)))

    def lose(self, keyboard=True, mouse=True):
        """The next read of these devices fails with DIERR_INPUTLOST and unacquires them (as
        when another application takes the input)."""
        if keyboard:
            self._lost.add("keyboard")
        if mouse:
            self._lost.add("mouse")

    # read by the devices
    def _take_lost(self, kind):
        if kind in self._lost:
            self._lost.discard(kind)
            return True
        return False

    def _keyboard(self):
        down = self.keys | live.dik_down
        if self._keyboard_queue:
            down |= self._keyboard_queue.popleft()
        state = bytearray(256)
        for k in down:
            state[k] = 0x80
        return state

    def _mouse(self):
        dx, dy, dz = (a + b for a, b in zip(self._motion, live.take_motion()))
        self._motion = [0, 0, 0]
        buttons = self.buttons | live.buttons_down
        if self._mouse_queue:
            qx, qy, qz, qb = self._mouse_queue.popleft()
            dx, dy, dz = dx + qx, dy + qy, dz + qz
            buttons |= qb
        return dx, dy, dz, buttons


def _key(k):
    k = int(k)
    if not 0 <= k < 256:
        raise ValueError("DIK_ key codes are 0..255, not %d" % k)
    return k


def _button(b):
    b = int(b)
    if not 0 <= b < 8:
        raise ValueError("mouse buttons are 0..7, not %d" % b)
    return b


script = InputScript()


# ---------------------------------------------------------------- the interfaces
class IDirectInputDevice8(Unknown):
    _interface = "IDirectInputDevice8"

    def __init__(self, kind):
        super().__init__()
        self._kind = kind
        self._format = None
        self._coop = None
        self._acquired = False

    def SetDataFormat(self, lpdf):
        self._check_alive()
        if not isinstance(lpdf, DIDATAFORMAT):
            raise _error(lib.DIERR_INVALIDPARAM, "SetDataFormat needs c_dfDIKeyboard, c_dfDIMouse or c_dfDIMouse2")
        if self._acquired:
            raise _error(lib.DIERR_ACQUIRED, "SetDataFormat while the device is acquired")
        if lpdf.kind != self._kind:
            raise _error(lib.DIERR_INVALIDPARAM, "%r is not a data format of the system %s" % (lpdf, self._kind))
        self._format = lpdf
        return lib.DI_OK

    def SetCooperativeLevel(self, hwnd, dwFlags):
        self._check_alive()
        flags = int(dwFlags)
        excl = flags & (lib.DISCL_EXCLUSIVE | lib.DISCL_NONEXCLUSIVE)
        fore = flags & (lib.DISCL_FOREGROUND | lib.DISCL_BACKGROUND)
        if excl not in (lib.DISCL_EXCLUSIVE, lib.DISCL_NONEXCLUSIVE) or \
                fore not in (lib.DISCL_FOREGROUND, lib.DISCL_BACKGROUND):
            raise _error(lib.DIERR_INVALIDPARAM, "SetCooperativeLevel needs exactly one of DISCL_EXCLUSIVE / "
                         "DISCL_NONEXCLUSIVE and one of DISCL_FOREGROUND / DISCL_BACKGROUND (flags 0x%X)" % flags)
        self._coop = (hwnd, flags)
        return lib.DI_OK

    def Acquire(self):
        """DI_OK, or DI_NOEFFECT when already acquired."""
        self._check_alive()
        if self._format is None:
            raise _error(lib.DIERR_INVALIDPARAM, "Acquire before SetDataFormat")
        if self._acquired:
            return lib.DI_NOEFFECT
        self._acquired = True
        return lib.DI_OK

    def Unacquire(self):
        self._check_alive()
        if not self._acquired:
            return lib.DI_NOEFFECT
        self._acquired = False
        return lib.DI_OK

    def Poll(self):
        self._check_alive()
        if not self._acquired:
            raise _error(lib.DIERR_NOTACQUIRED, "Poll of a device that is not acquired")
        return lib.DI_NOEFFECT         # the system keyboard and mouse need no polling

    def GetDeviceState(self, cbData, lpvData=None):
        """Fill lpvData (a 256-byte buffer for the keyboard; a DIMOUSESTATE or DIMOUSESTATE2,
        or a buffer of its size, for the mouse) with the current state and return DI_OK;
        without lpvData, return a new filled bytearray or DIMOUSESTATE(2)."""
        self._check_alive()
        if not self._acquired:
            raise _error(lib.DIERR_NOTACQUIRED, "GetDeviceState of a device that is not acquired")
        size = self._format.dwDataSize
        if int(cbData) != size:
            raise _error(lib.DIERR_INVALIDPARAM, "GetDeviceState with cbData %d; %r is %d bytes"
                         % (cbData, self._format, size))
        live.pump()                      # a live window's latest keyboard and mouse events
        if script._take_lost(self._kind):
            self._acquired = False
            raise _error(lib.DIERR_INPUTLOST, "the %s input was lost (dinput.script.lose)" % self._kind)
        if self._kind == "keyboard":
            data = script._keyboard()
        else:
            dx, dy, dz, buttons = script._mouse()
            st = DIMOUSESTATE2() if size == ctypes.sizeof(DIMOUSESTATE2) else DIMOUSESTATE()
            st.lX, st.lY, st.lZ = dx, dy, dz
            for b in buttons:
                if b < len(st.rgbButtons):
                    st.rgbButtons[b] = 0x80
            data = bytes(st)
        if lpvData is None:
            if self._kind == "keyboard":
                return bytearray(data)
            return type(st).from_buffer_copy(data)
        view = memoryview(lpvData).cast("B")
        if view.nbytes < size:
            raise _error(lib.DIERR_INVALIDPARAM, "lpvData holds %d bytes; the state is %d" % (view.nbytes, size))
        view[:size] = data
        return lib.DI_OK


class IDirectInput8(Unknown):
    _interface = "IDirectInput8"

    def CreateDevice(self, rguid, pUnkOuter=None):
        """-> IDirectInputDevice8 for GUID_SysKeyboard or GUID_SysMouse."""
        self._check_alive()
        if rguid == GUID_SysKeyboard:
            return IDirectInputDevice8("keyboard")
        if rguid == GUID_SysMouse:
            return IDirectInputDevice8("mouse")
        raise _error(lib.DIERR_DEVICENOTREG, "device %r: d3d9emu has GUID_SysKeyboard and GUID_SysMouse" % (rguid,))


def DirectInput8Create(hinst, dwVersion, riidltf, pUnkOuter=None):
    """-> IDirectInput8 (C: DirectInput8Create(hinst, DIRECTINPUT_VERSION, IID_IDirectInput8,
    (void**)&di, 0): the out-parameter is the return value)."""
    v = int(dwVersion)
    if v < lib.DIRECTINPUT_VERSION:
        raise _error(lib.DIERR_OLDDIRECTINPUTVERSION, "DirectInput version 0x%04X is older than 0x0800" % v)
    if v > lib.DIRECTINPUT_VERSION:
        raise _error(lib.DIERR_BETADIRECTINPUTVERSION, "DirectInput version 0x%04X is newer than 0x0800" % v)
    if riidltf not in (IID_IDirectInput8A, IID_IDirectInput8W):
        raise _error(lib.DIERR_NOINTERFACE, "DirectInput8Create creates IID_IDirectInput8 only")
    return IDirectInput8()


__all__ = sorted(CONSTANTS) + [
    "DIMOUSESTATE", "DIMOUSESTATE2", "GUID_SysMouse", "GUID_SysKeyboard", "IID_IDirectInput8",
    "IID_IDirectInput8A", "IID_IDirectInput8W", "DIDATAFORMAT", "c_dfDIKeyboard", "c_dfDIMouse", "c_dfDIMouse2",
    "IDirectInput8", "IDirectInputDevice8", "DirectInput8Create",
]
