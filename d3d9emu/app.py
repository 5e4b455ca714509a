"""The first book's framework (Luna, Introduction to 3D Game Programming with DirectX 9.0,
d3dUtility.h/.cpp, namespace d3d), ported for headless use::

    from d3d9emu import app as d3d
    Device = d3d.InitD3D(None, 640, 480, True, D3DDEVTYPE_HAL)
    d3d.EnterMsgLoop(Display, frames=60, dt=1 / 60)

Headless by default: EnterMsgLoop calls Display(timeDelta) for a fixed number of frames with
a fixed time step (so frames are repeatable), and GetAsyncKeyState reports no key pressed
unless a script presses one. With a live window (``InitD3D(..., window=True)`` or
D3D9EMU_WINDOW=1; the ``window`` extra, d3d9emu/live.py) Present shows each frame,
EnterMsgLoop runs until the window is closed (or Esc, as the book's WndProc) with the time
step measured, and the keyboard and mouse feed GetAsyncKeyState and DirectInput. Colours,
materials and light helpers have the book's values (d3dUtility.h of book 1).

The second book's framework (Introduction to 3D Game Programming with DirectX 9.0c: A Shader
Approach: d3dApp, d3dUtil, GfxStats, DirectInput, Vertex) is here too, under the book's names::

    from d3d9emu import *
    from d3d9emu import app
    from d3d9emu.app import D3DApp, GfxStats, DirectInput, Mtrl, GenTriGrid, ReleaseCOM

    class HelloApp(D3DApp):
        def __init__(self, hInstance, winCaption, devType, requestedVP):
            D3DApp.__init__(self, hInstance, winCaption, devType, requestedVP)
            self.mGfxStats = GfxStats()
        def updateScene(self, dt):
            self.mGfxStats.update(dt)
            app.gDInput.poll()
        def drawScene(self):
            app.gd3dDevice.Clear(0, 0, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0xFFFFFFFF, 1.0, 0)
            ...
            app.gd3dDevice.Present(0, 0, 0, 0)

    theApp = HelloApp(None, "Hello", D3DDEVTYPE_HAL, D3DCREATE_HARDWARE_VERTEXPROCESSING)
    app.gd3dApp = theApp
    app.gDInput = DirectInput(DISCL_NONEXCLUSIVE | DISCL_FOREGROUND, DISCL_NONEXCLUSIVE | DISCL_FOREGROUND)
    theApp.run(frames=60, dt=1 / 60)

The globals gd3dApp, gd3dDevice and gDInput are this module's attributes (``app.gd3dDevice``):
the device appears when D3DApp's constructor creates it, so read it through the module. The
window is a headless 800x600 one; run() processes posted messages (PostMessage: WM_SIZE,
WM_KEYDOWN, WM_ACTIVATE, WM_CLOSE ...) through msgProc before each frame, then calls
updateScene(dt) and drawScene() with a fixed dt; input comes from d3d9emu.dinput.script.
``D3DApp(..., window=True)`` (or D3D9EMU_WINDOW=1) puts the window on the screen: run() then
goes on until it is closed, dt is measured, and the window's events arrive as messages.
"""
import argparse
import os

import collections
import ctypes

import numpy as np

from ._ffi import lib
from .constants import D3DCOLOR_XRGB
from .d3dx.math import D3DXCOLOR, D3DXVECTOR2, D3DXVECTOR3
from .direct3d9 import Direct3DCreate9
from .hresult import HR, D3DError
from . import live
from .progress import Progress
from .types import D3DLIGHT9, D3DMATERIAL9, D3DPRESENT_PARAMETERS, FLOAT, RECT, Structure, D3DCOLOR

# ---------------------------------------------------------------- colours (d3dUtility.h)
WHITE = D3DXCOLOR(0xFFFFFFFF)
BLACK = D3DXCOLOR(0xFF000000)
RED = D3DXCOLOR(0xFFFF0000)
GREEN = D3DXCOLOR(0xFF00FF00)
BLUE = D3DXCOLOR(0xFF0000FF)
YELLOW = D3DXCOLOR(0xFFFFFF00)
CYAN = D3DXCOLOR(0xFF00FFFF)
MAGENTA = D3DXCOLOR(0xFFFF00FF)


# ---------------------------------------------------------------- device creation and the loop
def InitD3D(hInstance=None, width=640, height=480, windowed=True, deviceType=lib.D3DDEVTYPE_HAL, *,
            window=None, caption="Direct3D9App"):
    """Create the device as the book does: A8R8G8B8 back buffer, DISCARD, auto depth-stencil
    D24S8 (retrying with D16), hardware vertex processing when the caps offer it.
    ``windowed`` is the book's argument (D3D9's windowed rather than full-screen mode).
    ``window=True`` (default: the environment variable D3D9EMU_WINDOW) also puts a
    width x height window titled ``caption`` on the screen, as the book's CreateWindow does:
    Present then shows the frames there (raises live.WindowUnavailable without the window
    extra or a display)."""
    global MainWindow
    hwnd = None
    if live.requested(window):
        from .window import CreateHeadlessWindow, show_live
        hwnd = CreateHeadlessWindow(caption, width, height, lib.WS_OVERLAPPEDWINDOW)
        show_live(hwnd)
    MainWindow = hwnd
    d3d9 = Direct3DCreate9(lib.D3D_SDK_VERSION)
    caps = d3d9.GetDeviceCaps(lib.D3DADAPTER_DEFAULT, deviceType)
    vp = (lib.D3DCREATE_HARDWARE_VERTEXPROCESSING if caps.DevCaps & lib.D3DDEVCAPS_HWTRANSFORMANDLIGHT
          else lib.D3DCREATE_SOFTWARE_VERTEXPROCESSING)
    d3dpp = D3DPRESENT_PARAMETERS()
    d3dpp.BackBufferWidth = width
    d3dpp.BackBufferHeight = height
    d3dpp.BackBufferFormat = lib.D3DFMT_A8R8G8B8
    d3dpp.BackBufferCount = 1
    d3dpp.MultiSampleType = lib.D3DMULTISAMPLE_NONE
    d3dpp.MultiSampleQuality = 0
    d3dpp.SwapEffect = lib.D3DSWAPEFFECT_DISCARD
    d3dpp.hDeviceWindow = hwnd
    d3dpp.Windowed = windowed
    d3dpp.EnableAutoDepthStencil = True
    d3dpp.AutoDepthStencilFormat = lib.D3DFMT_D24S8
    d3dpp.Flags = 0
    d3dpp.FullScreen_RefreshRateInHz = lib.D3DPRESENT_RATE_DEFAULT
    d3dpp.PresentationInterval = lib.D3DPRESENT_INTERVAL_IMMEDIATE
    try:
        device = d3d9.CreateDevice(lib.D3DADAPTER_DEFAULT, deviceType, hwnd, vp, d3dpp)
    except D3DError:
        d3dpp.AutoDepthStencilFormat = lib.D3DFMT_D16
        device = d3d9.CreateDevice(lib.D3DADAPTER_DEFAULT, deviceType, hwnd, vp, d3dpp)
    d3d9.Release()
    if _capture_dir:
        device.capture_frames(_capture_dir)
    return device


class _Clock:
    """timeGetTime() of the headless loop: milliseconds advanced by EnterMsgLoop's fixed dt."""
    ms = 0.0


def timeGetTime():
    return int(_Clock.ms)


MainWindow = None          # the HWND InitD3D made for its live window (None: headless)


def EnterMsgLoop(display, frames=None, dt=None):
    """The book's message loop: handle the posted messages (WM_QUIT ends the loop and its
    wParam is returned; the others go to WndProc, or to gd3dApp.msgProc when there is one),
    then call display(timeDelta).

    Headless: ``frames`` frames (default 1) with timeDelta = ``dt`` seconds (default 0), fixed
    so frames repeat exactly. With a live window: until the window is closed (WM_CLOSE ->
    DestroyWindow -> WM_DESTROY -> PostQuitMessage, as the book's WndProc) or ``frames``
    frames if given, with timeDelta measured as the book's timeGetTime difference unless
    ``dt`` fixes it. The clock (timeGetTime, QueryPerformanceCounter) advances by timeDelta."""
    # headless, book 1's loop has no messages to handle (as before the live window existed)
    return _loop(lambda timeDelta: display(timeDelta), frames, dt, paused=lambda: False,
                 proc=lambda hwnd, msg, wParam, lParam: globals()["WndProc"](hwnd, msg, wParam, lParam),
                 messages=live.any_open(), clock_first=False)


_current_proc = None        # the window procedure of the running loop (DestroyWindow's WM_DESTROY)


def _loop(step, frames, dt, paused, proc, messages=True, clock_first=True):
    """The message loop of both frameworks (see EnterMsgLoop and D3DApp.run); ``proc`` is the
    window procedure, proc(hwnd, msg, wParam, lParam). The clock advances before the frame
    (book 2's run reads the counter first) or after it (book 1's display)."""
    global _current_proc
    import time
    is_live = live.any_open()
    if frames is None and not is_live:
        frames = 1
    if dt is None and not is_live:
        dt = 0.0
    bar = Progress(frames if frames and frames > 1 and not is_live else 0, "frames")
    last = time.perf_counter()
    n = 0
    previous, _current_proc = _current_proc, proc
    try:
        while frames is None or n < frames:
            code = _dispatch_messages(proc) if messages else None
            if code is not None:
                return code
            if is_live and not live.any_open():
                return 0                  # the window went away without WM_QUIT
            now = time.perf_counter()
            timeDelta = dt if dt is not None else now - last
            last = now
            n += 1
            if clock_first:
                _Clock.ms += timeDelta * 1000.0
            if paused():
                if is_live:
                    time.sleep(0.02)      # the book's Sleep(20) while paused
                continue
            step(timeDelta)
            if not clock_first:
                _Clock.ms += timeDelta * 1000.0
            if bar.total:
                bar.update()
        return 0
    finally:
        _current_proc = previous
        bar.close()


def _dispatch_messages(proc):
    """Hand the queued messages (and the live windows' events) to proc; WM_QUIT's wParam,
    or None."""
    live.pump()
    _messages.extend(live.take_messages())
    while _messages:
        hwnd, msg, wParam, lParam = _messages.popleft()
        if msg == lib.WM_QUIT:
            return wParam
        proc(hwnd, msg, wParam, lParam)
    return None


# The image files a frame is saved as, by extension (Pillow writes them)
FRAME_FORMATS = {".png": "PNG", ".bmp": "BMP", ".jpg": "JPEG", ".jpeg": "JPEG", ".tga": "TGA", ".ppm": "PPM"}


def frame_format(path):
    """The Pillow format of an image path by its extension; ValueError for another extension."""
    ext = os.path.splitext(str(path))[1].lower()
    if ext not in FRAME_FORMATS:
        raise ValueError("%s: the image file must end in %s" % (path, ", ".join(sorted(FRAME_FORMATS))))
    return FRAME_FORMATS[ext]


def SaveFrame(device, path):
    """Write the device's back buffer to an image file (PNG, BMP, JPEG, TGA or PPM, by the
    file's extension) as the window would have shown it: opaque RGB. (D3DXSaveSurfaceToFile of
    an A8R8G8B8 surface keeps the alpha channel, as D3DX does - a frame cleared to 0x00000000
    would look transparent.)"""
    from PIL import Image
    fmt = frame_format(path)
    rgb = Frame(device)[:, :, :3]
    Image.fromarray(rgb.copy(), "RGB").save(str(path), fmt)


def Frame(device):
    """The back buffer as an (H, W, 4) RGBA numpy array."""
    surf = device.GetBackBuffer(0, 0, lib.D3DBACKBUFFER_TYPE_MONO)
    rgba = surf.to_rgba()
    surf.Release()
    return rgba


# ---------------------------------------------------------------- input
# the virtual-key codes (VK_LEFT, VK_ESCAPE, ...; 'A'..'Z' are ord('A')...) of winuser.h
globals().update({_n: getattr(lib, _n) for _n in dir(lib) if _n.startswith("VK_")})
pressed_keys = set()       # a script may add VK_* codes to hold keys down


def GetAsyncKeyState(vk):
    """0x8000 while the key is held: in a live window's keyboard or mouse, or because a
    script put it in pressed_keys; 0 otherwise (headless, no key is ever held)."""
    vk = int(vk)
    return 0x8000 if vk in pressed_keys or vk in live.keys_down else 0


def WndProc(hwnd, msg, wParam, lParam):
    """Book 1's window procedure (each sample of the book defines this one): WM_DESTROY
    quits, Esc destroys the window. A port may assign its own to ``d3d.WndProc``."""
    if msg == lib.WM_DESTROY:
        PostQuitMessage(0)
    elif msg == lib.WM_KEYDOWN and wParam == lib.VK_ESCAPE:
        DestroyWindow(hwnd)
    return DefWindowProc(hwnd, msg, wParam, lParam)


# ---------------------------------------------------------------- Release / Delete
def Release(obj):
    if obj is not None:
        obj.Release()


def Delete(obj):
    return None


# ---------------------------------------------------------------- materials (chapter 5)
def InitMtrl(a, d, s, e, p):
    mtrl = D3DMATERIAL9()
    mtrl.Ambient = a
    mtrl.Diffuse = d
    mtrl.Specular = s
    mtrl.Emissive = e
    mtrl.Power = p
    return mtrl


WHITE_MTRL = InitMtrl(WHITE, WHITE, WHITE, BLACK, 2.0)
RED_MTRL = InitMtrl(RED, RED, RED, BLACK, 2.0)
GREEN_MTRL = InitMtrl(GREEN, GREEN, GREEN, BLACK, 2.0)
BLUE_MTRL = InitMtrl(BLUE, BLUE, BLUE, BLACK, 2.0)
YELLOW_MTRL = InitMtrl(YELLOW, YELLOW, YELLOW, BLACK, 2.0)


# ---------------------------------------------------------------- lights (chapter 5)
def InitDirectionalLight(direction, color):
    light = D3DLIGHT9()
    light.Type = lib.D3DLIGHT_DIRECTIONAL
    light.Ambient = color * 0.6
    light.Diffuse = color
    light.Specular = color * 0.6
    light.Direction = direction
    return light


def InitPointLight(position, color):
    light = D3DLIGHT9()
    light.Type = lib.D3DLIGHT_POINT
    light.Ambient = color * 0.6
    light.Diffuse = color
    light.Specular = color * 0.6
    light.Position = position
    light.Range = 1000.0
    light.Falloff = 1.0
    light.Attenuation0 = 1.0
    light.Attenuation1 = 0.0
    light.Attenuation2 = 0.0
    return light


def InitSpotLight(position, direction, color):
    light = D3DLIGHT9()
    light.Type = lib.D3DLIGHT_SPOT
    light.Ambient = color * 0.0
    light.Diffuse = color
    light.Specular = color * 0.6
    light.Position = position
    light.Direction = direction
    light.Range = 1000.0
    light.Falloff = 1.0
    light.Attenuation0 = 1.0
    light.Attenuation1 = 0.0
    light.Attenuation2 = 0.0
    light.Theta = 0.4
    light.Phi = 0.9
    return light


# ---------------------------------------------------------------- sample command line
SAMPLE_PROG = None          # the program name the samples' --help shows (the d3d9emu command sets it)
_capture_dir = None         # a sample's --capture: the devices InitD3D and D3DApp create capture there
_window_requested = None    # a sample's --window: D3DApp opens a live window when not told otherwise


def sample_arguments(argv, name, frames=1, dt=0.0, options=(), shaders=False, book2=False):
    """The command line every sample takes: --out FILE (png/bmp), --frames, --dt, --ref,
    --window, --capture; a sample adds its own as (flag, argparse keywords) pairs in options.
    ``shaders=True`` for a sample that draws with shaders: it then runs on the reference device
    unless the C device runs shaders (``hal_runs_shaders()``), and its --help says which.
    ``book2=True`` adds the options of run_sample (a D3DApp demo): --size WxH and --orbit DX."""
    p = argparse.ArgumentParser(prog=SAMPLE_PROG, description="d3d9emu sample %s: renders headless (or in a "
                                "window with --window) and saves the last frame" % name)
    for flag, kw in options:
        p.add_argument(flag, **kw)
    if book2:
        p.add_argument("--size", default=None, help="WxH: resize the window before the first frame (WM_SIZE "
                       "handling: onLostDevice, Reset, onResetDevice); the book's window is 800x600")
        p.add_argument("--orbit", type=float, default=0.0, help="mouse x motion each frame (DirectInput, "
                       "scripted): the book's camera turns DX/100 radians a frame")
    p.add_argument("--out", default=name + ".png",
                   help="image file for the last frame (.png, .bmp, .jpg, .tga or .ppm)")
    p.add_argument("--frames", type=int, default=None,
                   help="frames to run (default %d; with --window: until the window is closed)" % frames)
    p.add_argument("--dt", type=float, default=None,
                   help="seconds per frame (default %s; with --window: measured)" % dt)
    hal = not shaders or hal_runs_shaders()
    p.add_argument("--ref", action="store_true",
                   help="render with the reference device (D3DDEVTYPE_REF)" + (
                       "" if hal else "; this sample draws with shaders, which the C device does not run "
                                      "yet, so it runs on the reference device in any case"))
    p.add_argument("--window", action="store_true",
                   help="show the frames in a window (pip install \"d3d9emu[window]\"); the arrow keys work")
    p.add_argument("--capture", metavar="DIR", help="also write every presented frame as DIR/frame_NNNNN.png")
    args = p.parse_args(argv)
    global _capture_dir, _window_requested
    _capture_dir = args.capture
    args.window = args.window or live.requested()
    _window_requested = args.window or None
    if args.window:
        reason = live.unavailable_reason()
        if reason:
            p.error("--window: " + reason)
    if not args.window:
        args.frames = frames if args.frames is None else args.frames
        args.dt = dt if args.dt is None else args.dt
    args.device_type = lib.D3DDEVTYPE_REF if args.ref or not hal else lib.D3DDEVTYPE_HAL
    if args.out:
        try:
            frame_format(args.out)
        except ValueError as e:
            p.error(str(e))
        folder = os.path.dirname(os.path.abspath(args.out))
        os.makedirs(folder, exist_ok=True)
    return args


def run_sample(theApp, args):
    """The headless end of a book 2 demo's WinMain (after gd3dApp and gDInput are set): the
    --size resize and --orbit mouse motion of sample_arguments(book2=True), run(frames, dt),
    the last frame saved to --out; then the demo, gDInput and the device released (the book's
    destructors) and the globals cleared. Returns the frame as an (H, W, 4) RGBA array."""
    from . import dinput
    from .window import set_client_size
    size = getattr(args, "size", None)
    if size:
        w, h = (int(n) for n in size.lower().split("x"))
        set_client_size(theApp.getMainWnd(), w, h)
        PostMessage(theApp.getMainWnd(), lib.WM_EXITSIZEMOVE, 0, 0)
    orbit = getattr(args, "orbit", 0.0)
    if orbit and args.frames:
        for _ in range(args.frames):
            dinput.script.queue(dx=orbit)
    global gd3dApp, gd3dDevice, gDInput
    try:
        theApp.run(frames=args.frames, dt=args.dt)
        frame = Frame(gd3dDevice)
        if args.out:
            SaveFrame(gd3dDevice, args.out)
    finally:
        if gDInput is not None:
            gDInput.Release()
        release = getattr(theApp, "Release", None)
        if release is not None:
            release()
        gd3dDevice.Release()
        gd3dApp = gd3dDevice = gDInput = None
        dinput.script.clear()
        _messages.clear()
    return frame


def hal_runs_shaders():
    """Whether the C device (D3DDEVTYPE_HAL) draws with shaders bound (d3d9emu.testing's probe)."""
    from .testing import hal_runs_shaders as probe
    return probe()


# ==================================================================================================
# Book 2: d3dUtil.h, d3dApp.h/.cpp, GfxStats, DirectInput, Vertex.h
# ==================================================================================================
# Win32 numbers msgProc uses (csrc/d3d9types.h)
globals().update({_n: getattr(lib, _n) for _n in dir(lib) if _n.startswith(("WM_", "WA_", "SIZE_", "SM_", "WS_"))})

gd3dApp = None          # the D3DApp (the book's WinMain sets it; D3DApp's constructor does too)
gd3dDevice = None       # created by D3DApp.initDirect3D
gDInput = None          # the DirectInput object the program creates

EPSILON = 0.001
INFINITY = float(np.finfo(np.float32).max)      # the book's FLT_MAX


def ReleaseCOM(x):
    """Release x if it is not None. C++'s macro also sets x to 0; in Python write
    ``self.mFX = ReleaseCOM(self.mFX)`` for that (it returns None)."""
    if x is not None:
        x.Release()
    return None


class Mtrl(Structure):
    """Book 2's material (d3dUtil.h), sent to effects with SetValue: 3 colours and a power,
    packed (52 bytes). Mtrl() is white with power 8, Mtrl(a, d, s, power) as the book."""
    _fields_ = [("ambient", D3DXCOLOR), ("diffuse", D3DXCOLOR), ("spec", D3DXCOLOR), ("specPower", FLOAT)]

    def __init__(self, a=None, d=None, s=None, power=8.0):
        super().__init__(WHITE if a is None else a, WHITE if d is None else d, WHITE if s is None else s, power)


class DirLight(Structure):
    """Book 2's directional light (d3dUtil.h): colours and dirW, packed (60 bytes)."""
    _fields_ = [("ambient", D3DXCOLOR), ("diffuse", D3DXCOLOR), ("spec", D3DXCOLOR), ("dirW", D3DXVECTOR3)]


class SpotLight(Structure):
    """Book 2's spot light (the later chapters' d3dUtil.h): colours, posW, dirW, spotPower."""
    _fields_ = [("ambient", D3DXCOLOR), ("diffuse", D3DXCOLOR), ("spec", D3DXCOLOR), ("posW", D3DXVECTOR3),
                ("dirW", D3DXVECTOR3), ("spotPower", FLOAT)]


def GenTriGrid(numVertRows, numVertCols, dx, dz, center, verts=None, indices=None):
    """Book 2's grid in the xz-plane centred on ``center``: row i at z = depth/2 - i*dz,
    column j at x = -width/2 + j*dx (float arithmetic as the book's), then translated by
    center; each cell is the triangles (i,j) (i,j+1) (i+1,j) and (i+1,j) (i,j+1) (i+1,j+1),
    clockwise seen from +y. Like the C++ (std::vector out-parameters), lists passed as verts
    and indices are filled (D3DXVECTOR3s and ints); the function also returns the vertices as
    an (N, 3) float32 array and the indices as a uint32 array."""
    f = np.float32
    rows, cols = int(numVertRows), int(numVertCols)
    if rows < 2 or cols < 2:
        raise ValueError("GenTriGrid needs at least 2 vertex rows and columns")
    cell_rows, cell_cols = rows - 1, cols - 1
    width, depth = f(cell_cols) * f(dx), f(cell_rows) * f(dz)
    x_offset, z_offset = -width * f(0.5), depth * f(0.5)
    i = np.arange(rows, dtype=f)[:, None]
    j = np.arange(cols, dtype=f)[None, :]
    v = np.zeros((rows, cols, 3), f)
    v[..., 0] = j * f(dx) + x_offset
    v[..., 2] = -i * f(dz) + z_offset
    v += np.array([center.x, center.y, center.z], f)    # D3DXVec3TransformCoord by the translation
    v = v.reshape(-1, 3)
    r = np.arange(cell_rows, dtype=np.uint32)[:, None] * np.uint32(cols)
    c = np.arange(cell_cols, dtype=np.uint32)[None, :]
    a = (r + c).ravel()
    idx = np.stack([a, a + 1, a + cols, a + cols, a + 1, a + cols + 1], axis=1).astype(np.uint32).ravel()
    if verts is not None:
        verts[:] = [D3DXVECTOR3(*p) for p in v.tolist()]
    if indices is not None:
        indices[:] = idx.tolist()
    return v, idx


# ---------------------------------------------------------------- Vertex.h
def _vertex_init(self, args, parts):
    """VertexPN(x, y, z, nx, ny, nz) or VertexPN(pos, normal): flat floats or one value per field."""
    if len(args) == len(parts) or not args:
        Structure.__init__(self, *args)
        return
    if len(args) != sum(parts):
        raise TypeError("%s takes %d values or %d fields" % (type(self).__name__, sum(parts), len(parts)))
    vals, k = [], 0
    for n in parts:
        vals.append(args[k] if n == 1 else tuple(args[k:k + n]))
        k += n
    Structure.__init__(self, *vals)


class VertexPos(Structure):
    _fields_ = [("pos", D3DXVECTOR3)]
    Decl = None

    def __init__(self, *args):
        _vertex_init(self, args, (3,))


class VertexCol(Structure):
    _fields_ = [("pos", D3DXVECTOR3), ("col", D3DCOLOR)]
    Decl = None

    def __init__(self, *args):
        _vertex_init(self, args, (3, 1))


class VertexPN(Structure):
    _fields_ = [("pos", D3DXVECTOR3), ("normal", D3DXVECTOR3)]
    Decl = None

    def __init__(self, *args):
        _vertex_init(self, args, (3, 3))


class VertexPNT(Structure):
    _fields_ = [("pos", D3DXVECTOR3), ("normal", D3DXVECTOR3), ("tex0", D3DXVECTOR2)]
    Decl = None

    def __init__(self, *args):
        _vertex_init(self, args, (3, 3, 2))


def _element(offset, decltype, usage):
    from .types import D3DVERTEXELEMENT9
    return D3DVERTEXELEMENT9(0, offset, decltype, lib.D3DDECLMETHOD_DEFAULT, usage, 0)


def InitAllVertexDeclarations():
    """Create each Vertex type's Decl on gd3dDevice (POSITION0, COLOR0 as D3DCOLOR, NORMAL0,
    TEXCOORD0), as the book's Vertex.cpp does."""
    from .types import D3DDECL_END
    f3, pos, nrm = lib.D3DDECLTYPE_FLOAT3, lib.D3DDECLUSAGE_POSITION, lib.D3DDECLUSAGE_NORMAL
    VertexPos.Decl = gd3dDevice.CreateVertexDeclaration([_element(0, f3, pos), D3DDECL_END()])
    VertexCol.Decl = gd3dDevice.CreateVertexDeclaration(
        [_element(0, f3, pos), _element(12, lib.D3DDECLTYPE_D3DCOLOR, lib.D3DDECLUSAGE_COLOR), D3DDECL_END()])
    VertexPN.Decl = gd3dDevice.CreateVertexDeclaration([_element(0, f3, pos), _element(12, f3, nrm), D3DDECL_END()])
    VertexPNT.Decl = gd3dDevice.CreateVertexDeclaration(
        [_element(0, f3, pos), _element(12, f3, nrm), _element(24, lib.D3DDECLTYPE_FLOAT2, lib.D3DDECLUSAGE_TEXCOORD),
         D3DDECL_END()])


def DestroyAllVertexDeclarations():
    for v in (VertexPos, VertexCol, VertexPN, VertexPNT):
        v.Decl = ReleaseCOM(v.Decl)


# ---------------------------------------------------------------- headless Win32
_messages = collections.deque()


def LOWORD(v):
    return int(v) & 0xFFFF


def HIWORD(v):
    return (int(v) >> 16) & 0xFFFF


def MAKELPARAM(lo, hi):
    return (int(hi) & 0xFFFF) << 16 | (int(lo) & 0xFFFF)


def PostMessage(hWnd, Msg, wParam=0, lParam=0):
    """Queue a window message; D3DApp.run() hands it to msgProc before the next frame."""
    _messages.append((hWnd, int(Msg), int(wParam), int(lParam)))
    return True


def PostQuitMessage(nExitCode=0):
    _messages.append((None, lib.WM_QUIT, int(nExitCode), 0))


def DefWindowProc(hWnd, Msg, wParam, lParam):
    """What Windows does by default: WM_CLOSE destroys the window; nothing else here."""
    if Msg == lib.WM_CLOSE and hWnd is not None:
        DestroyWindow(hWnd)
    return 0


def _send(msg, wParam=0, lParam=0, hwnd=None):
    """SendMessage to the window procedure: the running loop's (book 2's MainWndProc, which
    hands every message to gd3dApp.msgProc, or book 1's WndProc); outside a loop,
    gd3dApp.msgProc when there is an application."""
    if _current_proc is not None:
        return _current_proc(hwnd, msg, wParam, lParam)
    if gd3dApp is not None:
        return gd3dApp.msgProc(msg, wParam, lParam)
    return globals()["WndProc"](hwnd, msg, wParam, lParam)


def DestroyWindow(hWnd):
    """Destroy the window (and close it on the screen when it is live); WM_DESTROY reaches
    the window procedure at once, as Windows sends it."""
    from .window import DestroyHeadlessWindow
    _send(lib.WM_DESTROY, 0, 0, hWnd)
    if hWnd is not None:
        DestroyHeadlessWindow(hWnd)
    return True


def GetSystemMetrics(nIndex):
    """SM_CXSCREEN / SM_CYSCREEN: the headless desktop's size (IDirect3D9's display mode)."""
    from .caps import DISPLAY_HEIGHT, DISPLAY_WIDTH
    return {lib.SM_CXSCREEN: DISPLAY_WIDTH, lib.SM_CYSCREEN: DISPLAY_HEIGHT}.get(int(nIndex), 0)


def GetClientRect(hWnd):
    from .window import client_size
    w, h = client_size(hWnd) or (0, 0)
    return RECT(0, 0, w, h)


def QueryPerformanceFrequency():
    """Counts per second of QueryPerformanceCounter (microseconds)."""
    return 1000000


def QueryPerformanceCounter():
    """The headless clock, advanced by the fixed time step of run() / EnterMsgLoop."""
    return int(round(_Clock.ms * 1000.0))


# ---------------------------------------------------------------- d3dApp
class D3DApp:
    """Book 2's application base class. The constructor makes the (headless, 800x600) main
    window and the device (gd3dDevice) the book's way; a demo overrides checkDeviceCaps,
    onLostDevice, onResetDevice, updateScene(dt), drawScene and, if it wants, msgProc."""

    def __init__(self, hInstance, winCaption, devType=lib.D3DDEVTYPE_HAL,
                 requestedVP=lib.D3DCREATE_HARDWARE_VERTEXPROCESSING, *, window=None):
        """The book's constructor. ``window=True`` (default: D3D9EMU_WINDOW) shows the main
        window on the screen (the window extra): Present shows the frames and run() goes on
        until the window is closed."""
        global gd3dApp
        self._live = live.requested(window if window is not None else _window_requested)
        self.mMainWndCaption = winCaption
        self.mDevType = devType
        self.mRequestedVP = requestedVP
        self.mhAppInst = hInstance
        self.mhMainWnd = None
        self.md3dObject = None
        self.mAppPaused = False
        self.md3dPP = D3DPRESENT_PARAMETERS()
        self._minOrMaxed = False
        gd3dApp = self              # the book sets it in WinMain right after; MainWndProc needs it
        self.initMainWindow()
        self.initDirect3D()

    def getAppInst(self):
        return self.mhAppInst

    def getMainWnd(self):
        return self.mhMainWnd

    # the framework methods a demo overrides
    def checkDeviceCaps(self):
        return True

    def onLostDevice(self):
        pass

    def onResetDevice(self):
        pass

    def updateScene(self, dt):
        pass

    def drawScene(self):
        pass

    def initMainWindow(self):
        """A headless window with an 800x600 client area (the book's AdjustWindowRect size)."""
        from .window import CreateHeadlessWindow, get_window, show_live
        self.mhMainWnd = CreateHeadlessWindow(self.mMainWndCaption, 800, 600, lib.WS_OVERLAPPEDWINDOW)
        get_window(self.mhMainWnd).visible = True
        if getattr(self, "_live", False):
            show_live(self.mhMainWnd)

    def initDirect3D(self):
        """Direct3DCreate9, the display-mode and device-type checks, HW vertex processing (and
        a pure device) when the caps offer it, the book's present parameters (back buffer 0x0:
        the window's client size; D3DFMT_UNKNOWN; D24S8), CreateDevice into gd3dDevice."""
        global gd3dDevice
        self.md3dObject = Direct3DCreate9(lib.D3D_SDK_VERSION)
        if self.md3dObject is None:
            raise D3DError(lib.E_FAIL, "Direct3DCreate9 FAILED")
        mode = self.md3dObject.GetAdapterDisplayMode(lib.D3DADAPTER_DEFAULT)
        HR(self.md3dObject.CheckDeviceType(lib.D3DADAPTER_DEFAULT, self.mDevType, mode.Format, mode.Format, True))
        HR(self.md3dObject.CheckDeviceType(lib.D3DADAPTER_DEFAULT, self.mDevType, lib.D3DFMT_X8R8G8B8,
                                           lib.D3DFMT_X8R8G8B8, False))
        caps = self.md3dObject.GetDeviceCaps(lib.D3DADAPTER_DEFAULT, self.mDevType)
        devBehaviorFlags = 0
        if caps.DevCaps & lib.D3DDEVCAPS_HWTRANSFORMANDLIGHT:
            devBehaviorFlags |= self.mRequestedVP
        else:
            devBehaviorFlags |= lib.D3DCREATE_SOFTWARE_VERTEXPROCESSING
        if caps.DevCaps & lib.D3DDEVCAPS_PUREDEVICE and devBehaviorFlags & lib.D3DCREATE_HARDWARE_VERTEXPROCESSING:
            devBehaviorFlags |= lib.D3DCREATE_PUREDEVICE
        pp = self.md3dPP
        pp.BackBufferWidth = 0
        pp.BackBufferHeight = 0
        pp.BackBufferFormat = lib.D3DFMT_UNKNOWN
        pp.BackBufferCount = 1
        pp.MultiSampleType = lib.D3DMULTISAMPLE_NONE
        pp.MultiSampleQuality = 0
        pp.SwapEffect = lib.D3DSWAPEFFECT_DISCARD
        pp.hDeviceWindow = self.mhMainWnd
        pp.Windowed = True
        pp.EnableAutoDepthStencil = True
        pp.AutoDepthStencilFormat = lib.D3DFMT_D24S8
        pp.Flags = 0
        pp.FullScreen_RefreshRateInHz = lib.D3DPRESENT_RATE_DEFAULT
        pp.PresentationInterval = lib.D3DPRESENT_INTERVAL_IMMEDIATE
        gd3dDevice = self.md3dObject.CreateDevice(lib.D3DADAPTER_DEFAULT, self.mDevType, self.mhMainWnd,
                                                  devBehaviorFlags, pp)
        if _capture_dir:
            gd3dDevice.capture_frames(_capture_dir)

    def run(self, frames=None, dt=None):
        """The message loop: before each frame the posted messages (and a live window's
        events) go to msgProc (WM_QUIT ends the loop and its wParam is returned); then,
        unless the app is paused or its device lost, updateScene(dt) and drawScene().

        Headless: ``frames`` frames (default 1) with a fixed ``dt`` (default 0), so frames
        repeat exactly. With a live window: until the window is closed, or ``frames`` frames
        if given, with dt measured between frames unless ``dt`` fixes it (while paused the
        loop sleeps 20 ms a turn, as the book's). The clock (QueryPerformanceCounter,
        timeGetTime) advances by dt."""
        if frames is not None:
            frames = int(frames)

        def step(dt):
            if not self.isDeviceLost():
                self.updateScene(dt)
                self.drawScene()
        return _loop(step, frames, dt, paused=lambda: self.mAppPaused,
                     proc=lambda hwnd, msg, wParam, lParam: self.msgProc(msg, wParam, lParam))

    def msgProc(self, msg, wParam, lParam):
        """The book's handling: WM_ACTIVATE pauses and resumes, WM_SIZE and WM_EXITSIZEMOVE
        reset the device to the new client size, WM_CLOSE destroys the window, WM_DESTROY
        quits, Esc leaves and 'F' enters full-screen mode."""
        from .window import client_size, set_client_size
        if msg == lib.WM_ACTIVATE:
            self.mAppPaused = LOWORD(wParam) == lib.WA_INACTIVE
        elif msg == lib.WM_SIZE:
            if gd3dDevice is not None:
                self.md3dPP.BackBufferWidth = LOWORD(lParam)
                self.md3dPP.BackBufferHeight = HIWORD(lParam)
                set_client_size(self.mhMainWnd, LOWORD(lParam), HIWORD(lParam))
                if wParam == lib.SIZE_MINIMIZED:
                    self.mAppPaused = True
                    self._minOrMaxed = True
                elif wParam == lib.SIZE_MAXIMIZED:
                    self.mAppPaused = False
                    self._minOrMaxed = True
                    self.onLostDevice()
                    HR(gd3dDevice.Reset(self.md3dPP))
                    self.onResetDevice()
                elif wParam == lib.SIZE_RESTORED:
                    self.mAppPaused = False
                    if self._minOrMaxed and self.md3dPP.Windowed:
                        self.onLostDevice()
                        HR(gd3dDevice.Reset(self.md3dPP))
                        self.onResetDevice()
                    self._minOrMaxed = False
        elif msg == lib.WM_EXITSIZEMOVE:
            w, h = client_size(self.mhMainWnd) or (self.md3dPP.BackBufferWidth, self.md3dPP.BackBufferHeight)
            self.md3dPP.BackBufferWidth = w
            self.md3dPP.BackBufferHeight = h
            self.onLostDevice()
            HR(gd3dDevice.Reset(self.md3dPP))
            self.onResetDevice()
        elif msg == lib.WM_CLOSE:
            DestroyWindow(self.mhMainWnd)
            return 0
        elif msg == lib.WM_DESTROY:
            PostQuitMessage(0)
        elif msg == lib.WM_KEYDOWN:
            if wParam == lib.VK_ESCAPE:
                self.enableFullScreenMode(False)
            elif wParam == ord("F"):
                self.enableFullScreenMode(True)
        return DefWindowProc(self.mhMainWnd, msg, wParam, lParam)

    def enableFullScreenMode(self, enable):
        """Switch to a full-screen X8R8G8B8 back buffer of the desktop's size, or back to the
        800x600 window, resetting the device in between (onLostDevice / onResetDevice)."""
        from .window import get_window, set_client_size
        win = get_window(self.mhMainWnd)
        pp = self.md3dPP
        if enable:
            if not pp.Windowed:
                return
            width, height = GetSystemMetrics(lib.SM_CXSCREEN), GetSystemMetrics(lib.SM_CYSCREEN)
            pp.BackBufferFormat = lib.D3DFMT_X8R8G8B8
            pp.BackBufferWidth = width
            pp.BackBufferHeight = height
            pp.Windowed = False
            if win is not None:
                win.style = lib.WS_POPUP
            set_client_size(self.mhMainWnd, width, height)
        else:
            if pp.Windowed:
                return
            pp.BackBufferFormat = lib.D3DFMT_UNKNOWN
            pp.BackBufferWidth = 800
            pp.BackBufferHeight = 600
            pp.Windowed = True
            if win is not None:
                win.style = lib.WS_OVERLAPPEDWINDOW
            set_client_size(self.mhMainWnd, 800, 600)
        self.onLostDevice()
        HR(gd3dDevice.Reset(pp))
        self.onResetDevice()

    def isDeviceLost(self):
        """The book's TestCooperativeLevel check: lost -> True (the frame is skipped); lost but
        resettable -> onLostDevice, Reset, onResetDevice and False. A headless device is never
        lost, so this is False unless a test makes TestCooperativeLevel fail."""
        try:
            hr = gd3dDevice.TestCooperativeLevel()
        except D3DError as e:
            hr = e.hr
        if hr == lib.D3DERR_DEVICELOST:
            return True
        if hr == lib.D3DERR_DRIVERINTERNALERROR:
            PostQuitMessage(0)
            return True
        if hr == lib.D3DERR_DEVICENOTRESET:
            self.onLostDevice()
            HR(gd3dDevice.Reset(self.md3dPP))
            self.onResetDevice()
            return False
        return False


# ---------------------------------------------------------------- GfxStats
class GfxStats:
    """Frame rate and triangle / vertex counts drawn at the top left in 18-pixel black text
    (ID3DXFont), as the book's GfxStats. With the fixed time step the numbers repeat."""

    def __init__(self):
        from .d3dx.font import D3DXCreateFontIndirect, D3DXFONT_DESC
        self.mFPS = 0.0
        self.mMilliSecPerFrame = 0.0
        self.mNumTris = 0
        self.mNumVertices = 0
        self._numFrames = np.float32(0.0)        # the book's static locals of update(), in float
        self._timeElapsed = np.float32(0.0)
        fontDesc = D3DXFONT_DESC()
        fontDesc.Height = 18
        fontDesc.Width = 0
        fontDesc.Weight = 0
        fontDesc.MipLevels = 1
        fontDesc.Italic = False
        fontDesc.CharSet = lib.DEFAULT_CHARSET
        fontDesc.OutputPrecision = lib.OUT_DEFAULT_PRECIS
        fontDesc.Quality = lib.DEFAULT_QUALITY
        fontDesc.PitchAndFamily = lib.DEFAULT_PITCH | lib.FF_DONTCARE
        fontDesc.FaceName = "Times New Roman"
        self.mFont = D3DXCreateFontIndirect(gd3dDevice, fontDesc)

    def onLostDevice(self):
        HR(self.mFont.OnLostDevice())

    def onResetDevice(self):
        HR(self.mFont.OnResetDevice())

    def addVertices(self, n):
        self.mNumVertices += int(n)

    def subVertices(self, n):
        self.mNumVertices -= int(n)

    def addTriangles(self, n):
        self.mNumTris += int(n)

    def subTriangles(self, n):
        self.mNumTris -= int(n)

    def setTriCount(self, n):
        self.mNumTris = int(n)

    def setVertexCount(self, n):
        self.mNumVertices = int(n)

    def update(self, dt):
        """Count frames; once a second has passed, the frame rate is the frames counted."""
        f = np.float32
        self._numFrames = f(self._numFrames + f(1.0))
        self._timeElapsed = f(self._timeElapsed + f(dt))
        if self._timeElapsed >= f(1.0):
            self.mFPS = float(self._numFrames)
            self.mMilliSecPerFrame = float(f(1000.0) / self._numFrames)
            self._timeElapsed = f(0.0)
            self._numFrames = f(0.0)

    def text(self):
        return ("Frames Per Second = %.2f\nMilliseconds Per Frame = %.4f\nTriangle Count = %d\nVertex Count = %d"
                % (self.mFPS, self.mMilliSecPerFrame, self.mNumTris, self.mNumVertices))

    def display(self):
        R = RECT(5, 5, 0, 0)
        HR(self.mFont.DrawText(None, self.text(), -1, R, lib.DT_NOCLIP, D3DCOLOR_XRGB(0, 0, 0)))

    def Release(self):
        """The book's destructor: release the font."""
        self.mFont = ReleaseCOM(self.mFont)


# ---------------------------------------------------------------- DirectInput (the book's class)
class DirectInput:
    """Book 2's DirectInput wrapper: the system keyboard and mouse (c_dfDIKeyboard,
    c_dfDIMouse2), polled once a frame. Headless input comes from d3d9emu.dinput.script."""

    def __init__(self, keyboardCoopFlags, mouseCoopFlags):
        from . import dinput as di
        self.mKeyboardState = bytearray(256)
        self.mMouseState = di.DIMOUSESTATE2()
        app, hinst, hwnd = gd3dApp, None, None
        if app is not None:
            hinst, hwnd = app.getAppInst(), app.getMainWnd()
        self.mDInput = di.DirectInput8Create(hinst, lib.DIRECTINPUT_VERSION, di.IID_IDirectInput8, None)
        self.mKeyboard = self.mDInput.CreateDevice(di.GUID_SysKeyboard, None)
        HR(self.mKeyboard.SetDataFormat(di.c_dfDIKeyboard))
        HR(self.mKeyboard.SetCooperativeLevel(hwnd, keyboardCoopFlags))
        HR(self.mKeyboard.Acquire())
        self.mMouse = self.mDInput.CreateDevice(di.GUID_SysMouse, None)
        HR(self.mMouse.SetDataFormat(di.c_dfDIMouse2))
        HR(self.mMouse.SetCooperativeLevel(hwnd, mouseCoopFlags))
        HR(self.mMouse.Acquire())

    def poll(self):
        """Read both devices; a device that fails (input lost) reads as idle and is acquired
        again for the next poll, as in the book."""
        from .types import ZeroMemory
        try:
            self.mKeyboard.GetDeviceState(len(self.mKeyboardState), self.mKeyboardState)
        except D3DError:
            ZeroMemory(self.mKeyboardState)
            _try_acquire(self.mKeyboard)
        try:
            self.mMouse.GetDeviceState(ctypes.sizeof(self.mMouseState), self.mMouseState)
        except D3DError:
            ZeroMemory(self.mMouseState)
            _try_acquire(self.mMouse)

    def keyDown(self, key):
        return (self.mKeyboardState[int(key)] & 0x80) != 0

    def mouseButtonDown(self, button):
        return (self.mMouseState.rgbButtons[int(button)] & 0x80) != 0

    def mouseDX(self):
        return float(self.mMouseState.lX)

    def mouseDY(self):
        return float(self.mMouseState.lY)

    def mouseDZ(self):
        return float(self.mMouseState.lZ)

    def Release(self):
        """The book's destructor."""
        self.mKeyboard.Unacquire()
        self.mMouse.Unacquire()
        self.mDInput = ReleaseCOM(self.mDInput)
        self.mKeyboard = ReleaseCOM(self.mKeyboard)
        self.mMouse = ReleaseCOM(self.mMouse)


def _try_acquire(device):
    try:
        device.Acquire()
    except D3DError:
        pass
