"""IDirect3DDevice9: validation and state in Python, the draw path in a backend.

Every setter is validate -> store: render states, transforms, the viewport, the material and
the active lights are written straight into the C struct d3d9emu_state, which both backends
read. A draw fills one struct d3d9emu_draw and hands it to the backend: the C rasterizer for
D3DDEVTYPE_HAL, the float64 numpy pipeline of d3d9emu.ref for D3DDEVTYPE_REF. DrawPrimitiveUP,
DrawIndexedPrimitiveUP and ID3DXMesh.DrawSubset all end in the same _submit call.

Quirks follow Windows where Wine's tests (which run on Windows) or DXVK document it; each
carries its evidence, collected in docs/behaviour.md.
"""
import ctypes
import functools
import os
import threading
from types import SimpleNamespace

import numpy as np

from ._args import (float32_bits, null, structure, to_bool, to_color, to_dword, to_float, to_int, to_int32,
                    to_uint)
from ._ffi import ffi, lib
from .buffers import IDirect3DIndexBuffer9, IDirect3DVertexBuffer9
from .caps import device_caps, display_mode
from .d3dx.math import D3DXMATRIX
from .fidelity import lenient, notice, report, strict_from_environment
from .hresult import D3DError, invalid_call
from .ref import RefBackend
from .resource import Unknown
from .shader.objects import IDirect3DPixelShader9, IDirect3DVertexShader9, ShaderBindings, create_shader
from .samplers import SamplerBindings, check_hal_draw, program_samples_textures
from .texstages import TextureStages
from . import texture_groups  # noqa: F401  (registers the texture state-block groups)
from .surface import DEPTH_FORMATS, RENDER_TARGET_FORMATS, IDirect3DSurface9, format_name
from .types import (D3DDECL_END, D3DLIGHT9, D3DMATERIAL9, D3DMATRIX, D3DPRESENT_PARAMETERS, D3DRECT,
                    D3DVIEWPORT9, RECT)
from .vertexdecl import FVFDeclaration, IDirect3DVertexDeclaration9, elements_from_fvf
from .vm.stage import HalShader, build_link

D3D_OK = lib.D3D_OK
_U32 = 0xFFFFFFFF
_MAX_STRIDE = lib.D3D9EMU_MAX_STREAM_STRIDE
_MAX_VIEWPORT = 1 << 24  # X + Width, Y + Height (docs/behaviour.md §1.5)
_MAX_PRIMITIVES = lib.D3D9EMU_MAX_PRIMITIVES
_ENABLED_LIGHT = 128      # GetLightEnable reports 128, not TRUE (DXVK "weird quirk", docs/behaviour.md §3.7)
HEADLESS_WIDTH, HEADLESS_HEIGHT = 640, 480

_STENCIL_FORMATS = (lib.D3DFMT_D24S8,)
# vertices n primitives use, a*n + b, per D3DPRIMITIVETYPE: read once from C, where the rule
# lives (d3d9emu_primitive_vertices, docs/behaviour.md §7.1); a dict, since a draw asks for it
_PRIMITIVE_RULE = {t: (lib.d3d9emu_primitive_vertices(t, 1) - lib.d3d9emu_primitive_vertices(t, 0),
                       lib.d3d9emu_primitive_vertices(t, 0))
                   for t in (getattr(lib, n) for n in dir(lib) if n.startswith("D3DPT_"))
                   if lib.d3d9emu_primitive_vertices(t, 1)}
_MATRIX_BYTES = ctypes.sizeof(D3DMATRIX)
_MATERIAL_BYTES = ctypes.sizeof(D3DMATERIAL9)


# the D3D9EMU_RS_* bits of every render-state slot, read once from the table in
# csrc/render_states.h (0: not a D3DRENDERSTATETYPE value)
_RS_INFO = tuple(lib.d3d9emu_render_state_info(i) for i in range(lib.D3D9EMU_RENDER_STATE_SLOTS))


def _default_render_states():
    st = ffi.new("struct d3d9emu_state *")
    lib.d3d9emu_state_reset(st, 0, 1, 1)
    return tuple(int(v) for v in st.rs)


_RS_DEFAULTS = _default_render_states()
# the states d3d9emu stores but does not emulate (render_states.h: IGNORED)
_RS_UNMODELLED = frozenset(i for i, info in enumerate(_RS_INFO)
                           if info and not info & (lib.D3D9EMU_RS_USED | lib.D3D9EMU_RS_NO_EFFECT))


def _render_state_info(State):
    """(State as an int, its D3D9EMU_RS_* bits), after checking it is a D3DRENDERSTATETYPE value."""
    State = to_int(State, "State")
    info = _RS_INFO[State] if 0 <= State < len(_RS_INFO) else 0
    if not info:
        raise invalid_call("render state %r is not a D3DRENDERSTATETYPE value" % (State,))
    return State, info

# The recording hook (d3d9emu.compare.capture records programs through it): while one is set,
# every device reports each Clear and each draw to it, before doing it.
_recorder = None


def set_recorder(recorder):
    """Install ``recorder`` as the hook every device reports to (None removes it); returns the
    hook installed before. A device calls ``recorder.clear(device, Count, pRects, Flags, Color,
    Z, Stencil)`` before each Clear and ``recorder.draw(device, desc)`` before it submits a
    draw (desc: the filled cffi ``struct d3d9emu_draw *``); ``device._snapshot()`` gives the
    state the draw reads."""
    global _recorder
    previous, _recorder = _recorder, recorder
    return previous


def _dword(value, name="Value"):
    """A render-state value as the DWORD D3D9 stores: ints (negative ones wrap), bools,
    floats (their bits, for the float states; rounded to float32 as C does, so 1e39 is +inf),
    D3DXCOLOR (its D3DCOLOR). Anything else is a TypeError naming the parameter."""
    if isinstance(value, (float, np.floating)):
        return float32_bits(value, name)
    return to_dword(value, name)


def _as_bytes(obj, size, what):
    """The size bytes of a D3D structure argument, from the struct or anything shaped like it
    (a D3DMATRIX, 16 numbers in a sequence or array)."""
    if isinstance(obj, ctypes.Structure) and ctypes.sizeof(obj) == size:
        return obj
    obj = null(obj)
    if obj is None:
        raise invalid_call("%s is NULL" % what)
    try:
        arr = np.ascontiguousarray(obj, dtype=np.float32)
    except (TypeError, ValueError):
        raise TypeError("%s must be a D3DMATRIX or %d numbers, not %s" % (what, size // 4, type(obj).__name__)) \
            from None
    if arr.nbytes != size:
        raise invalid_call("%s has %d bytes, expected %d" % (what, arr.nbytes, size))
    return arr


def _user_buffer(data, name, stride=None, index_size=None):
    """cffi view of the memory of a user vertex or index array (any buffer; a list of ctypes
    structures is packed into an array first). A numpy array is checked against what C will
    read: vertex data must be float32/32-bit or a structured dtype whose rows are ``stride``
    bytes; index data must have the index format's width."""
    data = null(data)
    if data is None:
        raise invalid_call("%s is NULL" % name)
    if isinstance(data, (list, tuple)) and data and isinstance(data[0], ctypes.Structure):
        data = (type(data[0]) * len(data))(*data)
    if isinstance(data, np.ndarray):
        _check_user_array(data, name, stride, index_size)
    try:
        return ffi.from_buffer(data)
    except TypeError:
        raise TypeError("%s must be a buffer (a ctypes array, bytes or a numpy array), not %s"
                        % (name, type(data).__name__)) from None


def _check_user_array(arr, name, stride, index_size):
    dt = arr.dtype
    if index_size is not None:
        if dt.kind not in "ui" or dt.itemsize != index_size:
            raise TypeError("%s is a %s array; the index format needs %d-byte indices (np.%s)"
                            % (name, dt, index_size, "uint16" if index_size == 2 else "uint32"))
        return
    if dt.fields is not None or dt.kind == "V":
        if stride is not None and dt.itemsize != stride:
            raise invalid_call("%s has %d-byte rows (its dtype), but VertexStreamZeroStride is %d"
                               % (name, dt.itemsize, stride))
        return
    if dt.kind == "f" and dt.itemsize != 4 or dt.kind in "uib" and dt.itemsize > 4 or dt.kind not in "fuib":
        raise TypeError("%s is a %s array: vertex data is float32 (np.float32), 8/16/32-bit integers, "
                        "or a structured dtype matching the vertex declaration" % (name, dt))
    if stride is not None and arr.ndim >= 2 and arr.shape[-1] * dt.itemsize != stride:
        raise invalid_call("%s has rows of %d bytes (%d x %s), but VertexStreamZeroStride is %d"
                           % (name, arr.shape[-1] * dt.itemsize, arr.shape[-1], dt, stride))


class _NoStream(Exception):
    """A draw's declaration reads a stream with no vertex buffer (Windows draws nothing and
    returns D3D_OK: Wine device.c test_draw_primitive)."""


class _UserStream:
    """Stream-0 memory of an UP draw: stands in for a vertex buffer for one draw."""
    _interface = "user memory"
    released = False

    def __init__(self, buf):
        self._buf = buf
        self._cptr = ffi.cast("uint8_t *", buf)
        self._length = len(buf)


class IDirect3DDevice9(Unknown):
    _interface = "IDirect3DDevice9"

    def __init__(self, d3d, devtype, hwnd, flags, pp):
        super().__init__()
        # held by the draws, Clear, the bindings C reads and the calls into C, so two threads
        # are never in one context's C at once; by every call of a D3DCREATE_MULTITHREADED
        # device (_MultithreadedDevice, the end of this module)
        self._lock = threading.RLock()
        devtype = to_uint(devtype, "DeviceType")
        flags = to_dword(flags, "BehaviorFlags")
        if flags & lib.D3DCREATE_MULTITHREADED and type(self) is IDirect3DDevice9:
            self.__class__ = _MultithreadedDevice
        pp = structure(pp, D3DPRESENT_PARAMETERS, "pPresentationParameters")
        vp_flags = flags & (lib.D3DCREATE_SOFTWARE_VERTEXPROCESSING | lib.D3DCREATE_HARDWARE_VERTEXPROCESSING |
                            lib.D3DCREATE_MIXED_VERTEXPROCESSING)
        if vp_flags not in (lib.D3DCREATE_SOFTWARE_VERTEXPROCESSING, lib.D3DCREATE_HARDWARE_VERTEXPROCESSING,
                            lib.D3DCREATE_MIXED_VERTEXPROCESSING):
            raise invalid_call("BehaviorFlags must have exactly one of D3DCREATE_SOFTWARE_, HARDWARE_ or "
                               "MIXED_VERTEXPROCESSING")
        self._d3d = d3d
        self._devtype = devtype
        self._hwnd = hwnd
        self._flags = flags
        self._ctx = ffi.gc(lib.d3d9emu_context_new(), lib.d3d9emu_context_free)
        if self._ctx == ffi.NULL:
            raise D3DError(lib.E_OUTOFMEMORY, "no memory for the rasterizer context")
        self._state = lib.d3d9emu_context_state(self._ctx)
        self._rs = self._state.rs
        self._stats = lib.d3d9emu_context_stats(self._ctx)
        self._err = lib.d3d9emu_context_error(self._ctx)
        self._desc = ffi.new("struct d3d9emu_draw *")
        self._material_slot = ffi.addressof(self._state, "material")
        self._limit_cache = None
        self._matrix_slots = {lib.D3DTS_WORLD: ffi.addressof(self._state, "world"),
                              lib.D3DTS_VIEW: ffi.addressof(self._state, "view"),
                              lib.D3DTS_PROJECTION: ffi.addressof(self._state, "projection")}
        if os.environ.get("D3D9EMU_FORCE_GENERIC"):
            self._state.options |= lib.D3D9EMU_OPT_FORCE_GENERIC
        self.set_threads(os.environ.get("D3D9EMU_THREADS", 0))
        if devtype == lib.D3DDEVTYPE_REF:
            self._backend = RefBackend(self)
        else:
            self._backend = None
        self._capture_dir = os.environ.get("D3D9EMU_CAPTURE_DIR") or None
        self.frame_count = 0
        self._strict = strict_from_environment()    # d3d9emu.fidelity
        self._reported = set()
        self._shaders = ShaderBindings(flags)
        self._links = {}
        self._linked = False
        self._samplers = SamplerBindings()
        self._stages = TextureStages()
        self._create_swap_chain(pp)
        self._reset_state()

    # ---------------------------------------------------------------- creation, reset
    def _create_swap_chain(self, pp):
        if pp.BackBufferWidth == 0 or pp.BackBufferHeight == 0:
            self._zero_size_from_window(pp)
        if pp.BackBufferFormat == lib.D3DFMT_UNKNOWN:
            if not pp.Windowed:
                raise invalid_call("D3DFMT_UNKNOWN back buffers are only allowed in windowed mode")
            pp.BackBufferFormat = lib.D3DFMT_X8R8G8B8   # the display format
        if pp.BackBufferFormat not in RENDER_TARGET_FORMATS:
            raise D3DError(lib.D3DERR_NOTAVAILABLE, "back buffer format %s is not supported (A8R8G8B8 and "
                           "X8R8G8B8 are)" % format_name(pp.BackBufferFormat))
        if pp.BackBufferCount == 0:
            pp.BackBufferCount = 1
        if pp.BackBufferCount > 3:
            raise invalid_call("BackBufferCount %d: at most 3" % pp.BackBufferCount)
        if pp.MultiSampleType != lib.D3DMULTISAMPLE_NONE:
            raise D3DError(lib.D3DERR_NOTAVAILABLE, "d3d9emu does not multisample")
        if pp.SwapEffect not in (lib.D3DSWAPEFFECT_DISCARD, lib.D3DSWAPEFFECT_FLIP, lib.D3DSWAPEFFECT_COPY):
            raise invalid_call("invalid SwapEffect %r" % pp.SwapEffect)
        if pp.EnableAutoDepthStencil and pp.AutoDepthStencilFormat not in DEPTH_FORMATS:
            raise D3DError(lib.D3DERR_NOTAVAILABLE, "depth-stencil format %s is not supported (D16, D24S8, "
                           "D24X8, D32, D32F_LOCKABLE are)" % format_name(pp.AutoDepthStencilFormat))
        w, h = pp.BackBufferWidth, pp.BackBufferHeight
        self._pp = D3DPRESENT_PARAMETERS.from_buffer_copy(pp)
        self._back_buffers = [IDirect3DSurface9(self, w, h, pp.BackBufferFormat, lib.D3DUSAGE_RENDERTARGET,
                                                lib.D3DPOOL_DEFAULT) for _ in range(pp.BackBufferCount)]
        self._auto_depth = None
        if pp.EnableAutoDepthStencil:
            self._auto_depth = IDirect3DSurface9(self, w, h, pp.AutoDepthStencilFormat,
                                                 lib.D3DUSAGE_DEPTHSTENCIL, lib.D3DPOOL_DEFAULT)
        self._front = None

    def _reset_state(self):
        rt = self._back_buffers[0]
        lib.d3d9emu_state_reset(self._state, int(self._auto_depth is not None), rt.width, rt.height)
        self._render_target = None
        self._depth = None
        self._bind_render_target(rt)
        self._bind_depth(self._auto_depth)
        self._streams = [None] * lib.D3D9EMU_MAX_STREAMS
        self._null_streams = {}        # stream -> (offset, stride) set with a NULL buffer
        self._unmodelled = set()       # IGNORED render states away from their defaults
        self._limit_cache = None
        for i in range(lib.D3D9EMU_MAX_STREAMS):
            self._desc.streams[i].data = ffi.NULL
        self._indices = None
        self._decl = None
        self._fvf = 0
        self._fvf_decls = {}
        self._desc.decl = ffi.NULL
        self._lights = {}
        self._light_on = set()
        self._other_transforms = {}
        self._in_scene = False
        self._clip_planes = {}
        self._software_vp = bool(self._flags & lib.D3DCREATE_SOFTWARE_VERTEXPROCESSING)
        self._shaders.reset()
        self._shaders.software = self._software_vp
        self._wire_shader_state()
        self._samplers.reset()
        self._stages.reset()

    def _finish_draws(self):
        """Wait for the worker thread's part of the last draw (csrc/schedule.c)."""
        with self._lock:
            lib.d3d9emu_finish(self._ctx)

    def _wire_shader_state(self):
        """Point the C state at the constant files (after creation and every reset, which
        clears the state); no shader, no linkage."""
        st = self._state
        self._links = {}
        for stage, consts in ((st.vs, self._shaders.vs_consts), (st.ps, self._shaders.ps_consts)):
            stage.shader = ffi.NULL
            stage.f = ffi.cast("float *", ffi.from_buffer(consts.f))
            stage.nf = len(consts.f)
            stage.i = ffi.cast("int32_t *", ffi.from_buffer(consts.i))
            stage.ni = len(consts.i)
            stage.b = ffi.cast("int32_t *", ffi.from_buffer(consts.b))
            stage.nb = len(consts.b)
        st.link = ffi.NULL
        self._linked = False

    def _link_shaders(self, colors=False):
        """Describe the draw's shaders to the C device (d3d9emu/vm/stage.py): the programs
        that run, the vertex-processing mode's float registers and the linkage, cached per
        vertex shader, pixel shader, declaration and D3DRS_SPECULARENABLE. colors:
        ProcessVertices (the vertex shader's COLOR0 and COLOR1, no pixel stage)."""
        sh = self._shaders
        st = self._state
        decl = self._decl
        uses_vs = sh.vs is not None and not decl.pretransformed
        for shader in (sh.vs if uses_vs else None, sh.ps if not colors else None):
            if shader is not None and shader._hal is None:
                check_hal_draw(self)          # a program that samples textures: E_NOTIMPL, said why
        vs = sh.vs._hal.variant(sh.vs_consts.i) if uses_vs else None
        ps = sh.ps._hal.variant(sh.ps_consts.i) if sh.ps is not None and not colors else None
        if vs is None and ps is None:
            if self._linked:
                st.link = ffi.NULL
                st.vs.shader = st.ps.shader = ffi.NULL
                self._linked = False
            return
        spec = ps is None and not colors and bool(self._rs[lib.D3DRS_SPECULARENABLE])
        key = (vs, ps, decl, spec, colors)
        link = self._links.get(key)
        if link is None:
            if len(self._links) >= 256:
                self._finish_draws()
                self._links.clear()
            link = self._links[key] = build_link(vs, ps, decl, spec, colors)
        st.link = link.c
        st.vs.shader = vs.c if vs is not None else ffi.NULL
        st.vs.nf = sh.vs_float_count()
        st.ps.shader = ps.c if link.runs_ps else ffi.NULL
        self._linked = True

    def __del__(self):
        # the worker may still be drawing into surfaces that go with this device
        ctx = getattr(self, "_ctx", None)
        if ctx is not None:
            lib.d3d9emu_finish(ctx)

    def _bind_render_target(self, surf):
        with self._lock:
            self._bind_render_target_locked(surf)

    def _bind_render_target_locked(self, surf):
        self._finish_draws()           # the worker may still write the old target
        t = self._state.target
        self._render_target = surf
        t.color = surf._cptr
        t.color_pitch = surf.pitch
        t.color_format = surf.format
        t.width, t.height = surf.width, surf.height
        vp = self._state.viewport
        vp.X = vp.Y = 0
        vp.Width, vp.Height = surf.width, surf.height
        vp.MinZ, vp.MaxZ = 0.0, 1.0
        sc = self._state.scissor
        sc.left = sc.top = 0
        sc.right, sc.bottom = surf.width, surf.height

    def _bind_depth(self, surf):
        with self._lock:
            self._bind_depth_locked(surf)

    def _bind_depth_locked(self, surf):
        self._finish_draws()
        t = self._state.target
        self._depth = surf
        if surf is None:
            t.depth = ffi.NULL
            t.depth_format = lib.D3DFMT_UNKNOWN
            t.depth_pitch = 0
            t.depth_width = t.depth_height = 0
        else:
            t.depth = surf._cptr
            t.depth_pitch = surf.pitch
            t.depth_format = surf.format
            t.depth_width, t.depth_height = surf.width, surf.height

    def Reset(self, pPresentationParameters):
        """Recreate the swap chain and return every state to its default (ZENABLE again from
        EnableAutoDepthStencil, docs/behaviour.md §4)."""
        self._check_alive()
        with self._lock:
            self._finish_draws()           # before the old swap chain's surfaces are dropped
            self._create_swap_chain(pPresentationParameters)
            self._reset_state()
        return D3D_OK

    def TestCooperativeLevel(self):
        self._check_alive()
        return D3D_OK      # a headless device is never lost

    def GetDirect3D(self):
        self._check_alive()
        self._d3d.AddRef()
        return self._d3d

    def GetDeviceCaps(self):
        self._check_alive()
        return device_caps(self._devtype, bool(self._flags & lib.D3DCREATE_SOFTWARE_VERTEXPROCESSING))

    def GetDisplayMode(self, iSwapChain=0):
        self._check_alive()
        return display_mode()

    def GetAvailableTextureMem(self):
        self._check_alive()
        return lib.D3D9EMU_MAX_RESOURCE_BYTES

    def EvictManagedResources(self):
        self._check_alive()
        return D3D_OK

    def GetNumberOfSwapChains(self):
        self._check_alive()
        return 1

    def SetSoftwareVertexProcessing(self, bSoftware):
        self._check_alive()
        self._software_vp = to_bool(bSoftware, "bSoftware")
        self._shaders.software = self._software_vp
        return D3D_OK

    def GetSoftwareVertexProcessing(self):
        self._check_alive()
        return int(self._software_vp)

    def ShowCursor(self, bShow):
        self._check_alive()
        return False

    def SetGammaRamp(self, iSwapChain, Flags, pRamp):
        self._check_alive()

    # ---------------------------------------------------------------- d3d9emu extensions
    def capture_frames(self, folder):
        """Write every presented frame to folder/frame_NNNNN.png (None stops). The environment
        variable D3D9EMU_CAPTURE_DIR does the same for unmodified programs."""
        self._capture_dir = os.fspath(folder) if folder is not None else None

    def set_threads(self, n):
        """Rasterizer threads: 1, 2, or 0 for two where the machine has two cores (the
        default; D3D9EMU_THREADS sets it for unmodified programs). Frames are bit-identical
        either way; only large draws (many vertices, or a large screen area) are shared."""
        n = to_int(int(n) if isinstance(n, str) else n, "n")
        if n not in (0, 1, 2):
            raise ValueError("threads must be 0 (automatic), 1 or 2, not %r" % n)
        with self._lock:
            self._finish_draws()           # a shared draw still running keeps its thread count
            self._state.threads = n

    def set_options(self, force_generic=None, simd=None, strict=None):
        """How the C rasterizer draws, for tests and measurements. ``force_generic=True`` runs
        every draw through the generic span functions instead of the specialised fast paths
        (D3D9EMU_FORCE_GENERIC=1 does the same for unmodified programs); ``simd=False`` gives
        the fast paths their portable C loops instead of the AVX-512 ones. None leaves an
        option as it is. Frames are bit-identical either way; the reference device has no
        fast paths and is not affected. ``strict=True``: Windows' rules exactly, and a
        D3DError for what d3d9emu would otherwise only warn about (d3d9emu.fidelity;
        D3D9EMU_STRICT=1 sets it for new devices)."""
        if strict is not None:
            self._strict = bool(strict)
        with self._lock:
            self._finish_draws()           # no option changes under a draw still running
            options = self._state.options
            for flag, on in ((lib.D3D9EMU_OPT_FORCE_GENERIC, force_generic),
                             (lib.D3D9EMU_OPT_NO_SIMD, None if simd is None else not simd)):
                if on is not None:
                    options = options | flag if on else options & ~flag
            self._state.options = options

    @property
    def stats(self):
        """Pipeline counters since creation (draws, triangles, fragments, ...) as a dict."""
        with self._lock:
            self._finish_draws()
            s = self._stats
            return {name: getattr(s, name) for name, _ in ffi.typeof("struct d3d9emu_stats").fields}

    @property
    def is_reference(self):
        return self._devtype == lib.D3DDEVTYPE_REF

    # ---------------------------------------------------------------- scenes, clear, present
    def BeginScene(self):
        self._check_alive()
        if self._in_scene:
            raise invalid_call("BeginScene inside a scene: EndScene was not called")
        self._in_scene = True
        return D3D_OK

    def EndScene(self):
        self._check_alive()
        if not self._in_scene:
            raise invalid_call("EndScene without BeginScene")
        self._in_scene = False
        return D3D_OK

    def _clip_rects(self, Count, pRects):
        """Rectangles (x1, y1, x2, y2) a Clear touches: each D3DRECT, intersected with the
        viewport and (SCISSORTESTENABLE) the scissor rectangle (docs/behaviour.md §7.4)."""
        vp = self._state.viewport
        rt = self._render_target       # a viewport may be larger than the target (§1.5)
        x0, y0 = vp.X, vp.Y
        x1, y1 = min(vp.X + vp.Width, rt.width), min(vp.Y + vp.Height, rt.height)
        if self._rs[lib.D3DRS_SCISSORTESTENABLE]:
            sc = self._state.scissor
            x0, y0, x1, y1 = max(x0, sc.left), max(y0, sc.top), min(x1, sc.right), min(y1, sc.bottom)
        if pRects is None:
            rects = [(x0, y0, x1, y1)] if (x1 > x0 and y1 > y0) else []
            return rects
        out = []
        for r in pRects:
            rx0, ry0, rx1, ry1 = max(r.x1, x0), max(r.y1, y0), min(r.x2, x1), min(r.y2, y1)
            if rx1 > rx0 and ry1 > ry0:
                out.append((rx0, ry0, rx1, ry1))
        return out

    @staticmethod
    def _clear_rects(Count, pRects):
        """Clear's Count D3DRECTs as a list (None for NULL), checked as the debug runtime does."""
        if pRects is None:
            return None
        if isinstance(pRects, D3DRECT):
            pRects = [pRects]
        try:
            items = list(pRects[:Count]) if hasattr(pRects, "__getitem__") else list(pRects)[:Count]
        except (TypeError, IndexError, KeyError):
            raise TypeError("pRects must be NULL (0 or None), a D3DRECT or a sequence of D3DRECTs, not %s"
                            % type(pRects).__name__) from None
        if len(items) < Count:
            raise invalid_call("Clear: Count is %d but pRects holds %d D3DRECTs" % (Count, len(items)))
        for r in items:
            if not isinstance(r, D3DRECT):
                raise TypeError("pRects must hold D3DRECTs, not %s" % type(r).__name__)
        return items

    def Clear(self, Count, pRects, Flags, Color, Z, Stencil):
        """Clear the render target, depth and stencil within the viewport."""
        self._check_alive()
        pRects = null(pRects)              # NULL spelled 0 (book 2: Clear(0, 0, ...))
        Count = to_uint(Count, "Count")
        Flags = to_dword(Flags, "Flags")
        Stencil = to_dword(Stencil, "Stencil")
        Z = to_float(Z, "Z")
        if Flags & lib.D3DCLEAR_TARGET:
            Color = to_color(Color, "Color")
        # Count != 0 with NULL rects clears the whole viewport (Wine visual.c clear_test,
        # run on Windows: "Clear with count = 1, rect = NULL" is green)
        if _recorder is not None:
            _recorder.clear(self, Count, pRects, Flags, Color, Z, Stencil)
        if Flags & ~(lib.D3DCLEAR_TARGET | lib.D3DCLEAR_ZBUFFER | lib.D3DCLEAR_STENCIL):
            raise invalid_call("Clear flags 0x%X are not D3DCLEAR_* bits" % Flags)
        rects = self._clear_rects(Count, pRects) if Count or pRects is None else None
        with self._lock:           # the bound surfaces and the fills, atomic against other threads
            return self._clear(Count, pRects, rects, Flags, Color, Z, Stencil)

    def _clear(self, Count, pRects, rects, Flags, Color, Z, Stencil):
        ds = self._depth
        if Flags & (lib.D3DCLEAR_ZBUFFER | lib.D3DCLEAR_STENCIL) and ds is None:
            raise invalid_call("Clear of ZBUFFER or STENCIL with no depth-stencil surface bound")
        if Flags & lib.D3DCLEAR_STENCIL and ds.format not in _STENCIL_FORMATS:
            raise invalid_call("Clear of STENCIL on a %s surface, which has no stencil" % format_name(ds.format))
        if Count == 0 and pRects is not None:
            return D3D_OK          # DXVK: nothing to clear
        rects = self._clip_rects(Count, rects)
        if Flags & lib.D3DCLEAR_TARGET:
            rt = self._render_target
            c = Color
            if rt.format == lib.D3DFMT_X8R8G8B8:
                c |= 0xFF000000        # the unused byte reads as opaque, as the draws write it
            for x0, y0, x1, y1 in rects:
                lib.d3d9emu_fill(self._ctx, rt._cptr, rt.pitch, 4, x0, y0, x1, y1, c, 0)
            self._touch_target()
        if Flags & (lib.D3DCLEAR_ZBUFFER | lib.D3DCLEAR_STENCIL):
            z, stencil = Z, Stencil & 0xFF    # encoded for the format in C (NaN as 0), beside the fill
            for x0, y0, x1, y1 in rects:
                x1, y1 = min(x1, ds.width), min(y1, ds.height)
                if x1 > x0 and y1 > y0:
                    hr = lib.d3d9emu_clear_depth(self._ctx, ds._cptr, ds.pitch, ds.format, x0, y0, x1, y1, Flags, z,
                                                 stencil)
                    if hr != D3D_OK:
                        raise D3DError(hr, "Clear of a %s surface" % format_name(ds.format))
        return D3D_OK

    def Present(self, pSourceRect=None, pDestRect=None, hDestWindowOverride=None, pDirtyRegion=None):
        """Counts the frame, shows it in the window when that window is live (d3d9emu.live:
        hDestWindowOverride, else the device window, else the focus window; stretched to its
        client area) and, when capturing, writes the back buffer to a PNG."""
        self._check_alive()
        with self._lock:
            self.frame_count += 1
            bb = self._back_buffers[0]
            self._front = bb.pixels().copy()
        from .window import present as present_to_window
        present_to_window(hDestWindowOverride or self._pp.hDeviceWindow or self._hwnd, bb)
        if self._capture_dir:
            # what the screen would show: opaque RGB (D3DXSaveSurfaceToFile keeps alpha, as D3DX)
            from PIL import Image
            os.makedirs(self._capture_dir, exist_ok=True)
            path = os.path.join(self._capture_dir, "frame_%05d.png" % self.frame_count)
            Image.fromarray(np.ascontiguousarray(bb.to_rgba()[:, :, :3]), "RGB").save(path, "PNG")
        return D3D_OK

    # ---------------------------------------------------------------- surfaces
    def GetBackBuffer(self, iSwapChain, iBackBuffer, Type=lib.D3DBACKBUFFER_TYPE_MONO):
        self._check_alive()
        iSwapChain, iBackBuffer = to_uint(iSwapChain, "iSwapChain"), to_uint(iBackBuffer, "iBackBuffer")
        if iSwapChain != 0:
            raise invalid_call("swap chain %r: the device has one, 0" % (iSwapChain,))
        if not 0 <= iBackBuffer < len(self._back_buffers):
            raise invalid_call("back buffer %r: the swap chain has %d" % (iBackBuffer, len(self._back_buffers)))
        s = self._back_buffers[iBackBuffer]
        s.AddRef()
        return s

    def GetRenderTarget(self, RenderTargetIndex=0):
        self._check_alive()
        RenderTargetIndex = to_uint(RenderTargetIndex, "RenderTargetIndex")
        if RenderTargetIndex != 0:
            raise D3DError(lib.D3DERR_NOTFOUND, "render target %r is not set" % (RenderTargetIndex,))
        self._render_target.AddRef()
        return self._render_target

    def SetRenderTarget(self, RenderTargetIndex, pRenderTarget):
        """Bind a render target; like D3D9, this resets the viewport and the scissor rectangle
        to the whole new target."""
        self._check_alive()
        RenderTargetIndex = to_uint(RenderTargetIndex, "RenderTargetIndex")
        pRenderTarget = null(pRenderTarget)
        if RenderTargetIndex != 0:
            raise invalid_call("render target index %r: d3d9emu has one (NumSimultaneousRTs = 1)"
                               % (RenderTargetIndex,))
        if pRenderTarget is None:
            raise invalid_call("render target 0 cannot be NULL (Wine device.c test_set_rt_vp_scissor)")
        if not isinstance(pRenderTarget, IDirect3DSurface9) or pRenderTarget.released:
            raise invalid_call("render target 0 must be a live surface")
        if not pRenderTarget._usage & lib.D3DUSAGE_RENDERTARGET:
            raise invalid_call("the surface was not created with D3DUSAGE_RENDERTARGET")
        self._bind_render_target(pRenderTarget)
        return D3D_OK

    def GetDepthStencilSurface(self):
        self._check_alive()
        if self._depth is None:
            raise D3DError(lib.D3DERR_NOTFOUND, "no depth-stencil surface is bound")
        self._depth.AddRef()
        return self._depth

    def SetDepthStencilSurface(self, pNewZStencil):
        self._check_alive()
        pNewZStencil = null(pNewZStencil)
        if pNewZStencil is not None:
            if not isinstance(pNewZStencil, IDirect3DSurface9) or pNewZStencil.released:
                raise invalid_call("the depth-stencil surface must be a live surface or None")
            if not pNewZStencil.is_depth:
                raise invalid_call("a %s surface is not a depth-stencil format" % format_name(pNewZStencil.format))
            rt = self._render_target
            if pNewZStencil.width < rt.width or pNewZStencil.height < rt.height:
                raise invalid_call("the depth-stencil surface is smaller than the render target")
        self._bind_depth(pNewZStencil)
        return D3D_OK

    def CreateRenderTarget(self, Width, Height, Format, MultiSample=0, MultisampleQuality=0,
                           Lockable=False, pSharedHandle=None):
        self._check_alive()
        Width, Height = to_uint(Width, "Width"), to_uint(Height, "Height")
        Format, MultiSample = to_uint(Format, "Format"), to_uint(MultiSample, "MultiSample")
        if Format not in RENDER_TARGET_FORMATS:
            raise D3DError(lib.D3DERR_NOTAVAILABLE, "render target format %s is not supported" % format_name(Format))
        if MultiSample != lib.D3DMULTISAMPLE_NONE:
            raise D3DError(lib.D3DERR_NOTAVAILABLE, "d3d9emu does not multisample")
        return IDirect3DSurface9(self, Width, Height, Format, lib.D3DUSAGE_RENDERTARGET, lib.D3DPOOL_DEFAULT)

    def CreateDepthStencilSurface(self, Width, Height, Format, MultiSample=0, MultisampleQuality=0,
                                  Discard=False, pSharedHandle=None):
        self._check_alive()
        Width, Height = to_uint(Width, "Width"), to_uint(Height, "Height")
        Format, MultiSample = to_uint(Format, "Format"), to_uint(MultiSample, "MultiSample")
        if Format not in DEPTH_FORMATS:
            raise D3DError(lib.D3DERR_NOTAVAILABLE, "depth-stencil format %s is not supported" % format_name(Format))
        if MultiSample != lib.D3DMULTISAMPLE_NONE:
            raise D3DError(lib.D3DERR_NOTAVAILABLE, "d3d9emu does not multisample")
        return IDirect3DSurface9(self, Width, Height, Format, lib.D3DUSAGE_DEPTHSTENCIL, lib.D3DPOOL_DEFAULT)

    def CreateOffscreenPlainSurface(self, Width, Height, Format, Pool, pSharedHandle=None):
        self._check_alive()
        Width, Height = to_uint(Width, "Width"), to_uint(Height, "Height")
        Format, Pool = to_uint(Format, "Format"), to_uint(Pool, "Pool")
        if Pool == lib.D3DPOOL_MANAGED:
            raise invalid_call("offscreen plain surfaces cannot be in D3DPOOL_MANAGED")
        if Format in DEPTH_FORMATS:
            raise invalid_call("offscreen plain surfaces cannot have a depth format")
        return IDirect3DSurface9(self, Width, Height, Format, 0, Pool)

    def GetRenderTargetData(self, pRenderTarget, pDestSurface):
        """Copy a render target into a SYSTEMMEM surface of the same size and format (§9)."""
        self._check_alive()
        src, dst = pRenderTarget, pDestSurface
        for s in (src, dst):
            if not isinstance(s, IDirect3DSurface9) or s.released:
                raise invalid_call("GetRenderTargetData needs two live surfaces")
        if src is dst:
            return D3D_OK          # DXVK: nothing to copy
        if not src._usage & lib.D3DUSAGE_RENDERTARGET:
            raise invalid_call("the source of GetRenderTargetData must be a render target")
        if dst._pool != lib.D3DPOOL_SYSTEMMEM:
            raise invalid_call("the destination of GetRenderTargetData must be in D3DPOOL_SYSTEMMEM")
        if (src.width, src.height, src.format) != (dst.width, dst.height, dst.format):
            raise invalid_call("GetRenderTargetData: size or format differ (%dx%d %s vs %dx%d %s)"
                               % (src.width, src.height, format_name(src.format), dst.width, dst.height,
                                  format_name(dst.format)))
        dst._data[...] = src._data
        return D3D_OK

    def GetFrontBufferData(self, iSwapChain, pDestSurface):
        """The last presented frame, converted to A8R8G8B8 (headless: the desktop is the back
        buffer's size)."""
        self._check_alive()
        if to_uint(iSwapChain, "iSwapChain") != 0:
            raise invalid_call("swap chain %r: the device has one, 0" % (iSwapChain,))
        dst = null(pDestSurface)
        if not isinstance(dst, IDirect3DSurface9) or dst.released:
            raise invalid_call("GetFrontBufferData needs a live destination surface (pDestSurface is %s)"
                               % ("NULL" if dst is None else type(dst).__name__))
        bb = self._back_buffers[0]
        if dst.format != lib.D3DFMT_A8R8G8B8 or (dst.width, dst.height) != (bb.width, bb.height):
            raise invalid_call("GetFrontBufferData needs an A8R8G8B8 surface of the back buffer's size")
        front = self._front if self._front is not None else np.zeros_like(bb.pixels())
        out = dst.pixels()
        out[...] = front
        if bb.format == lib.D3DFMT_X8R8G8B8:
            out |= np.uint32(0xFF000000)
        return D3D_OK

    # ---------------------------------------------------------------- render states
    def SetRenderState(self, State, Value):
        """Store a render state's DWORD; a float is accepted for the float states (POINTSIZE,
        FOGSTART, ...), which hold its bits. States that are not D3DRENDERSTATETYPE values are
        INVALIDCALL, as in GetRenderState (the D3D9 debug runtime rejects them)."""
        self._check_alive()
        State, info = _render_state_info(State)
        if isinstance(Value, (float, np.floating)) and not info & lib.D3D9EMU_RS_FLOAT:
            raise TypeError("%s holds a DWORD, not a float (floats are for the float states, such as "
                            "D3DRS_POINTSIZE)" % ffi.string(lib.d3d9emu_render_state_name(State)).decode())
        v = self._rs[State] = _dword(Value)
        if State in _RS_UNMODELLED:
            # reported when a draw relies on it (d3d9emu.fidelity, docs/behaviour.md §14)
            if v != _RS_DEFAULTS[State]:
                self._unmodelled.add(State)
            else:
                self._unmodelled.discard(State)
        return D3D_OK

    def GetRenderState(self, State):
        self._check_alive()
        State, _ = _render_state_info(State)
        return self._rs[State]

    # ---------------------------------------------------------------- transforms
    def _transform_slot(self, State):
        if type(State) is not int:
            State = to_int(State, "State")
        slot = self._matrix_slots.get(State)
        if slot is not None:
            return slot
        slot = self._matrix_slots.get(State)
        if slot is not None:
            return slot
        if lib.D3DTS_TEXTURE0 <= State <= lib.D3DTS_TEXTURE7 or 256 < State < 512:
            return None
        raise invalid_call("transform state %r is not a D3DTRANSFORMSTATETYPE" % (State,))

    def SetTransform(self, State, pMatrix):
        self._check_alive()
        src = _as_bytes(pMatrix, _MATRIX_BYTES, "pMatrix")
        slot = self._transform_slot(State)
        if slot is None:
            self._other_transforms[to_int(State, "State")] = D3DMATRIX.from_buffer_copy(memoryview(src).cast("B"))
        else:
            ffi.memmove(slot, src, _MATRIX_BYTES)
        return D3D_OK

    def GetTransform(self, State):
        self._check_alive()
        slot = self._transform_slot(State)
        out = D3DXMATRIX()
        if slot is None:
            m = self._other_transforms.get(to_int(State, "State"))
            if m is None:
                for i in range(4):
                    out.m[i][i] = 1.0
            else:
                ctypes.memmove(ctypes.addressof(out), ctypes.addressof(m), _MATRIX_BYTES)
        else:
            ffi.memmove(out, slot, _MATRIX_BYTES)
        return out

    def MultiplyTransform(self, State, pMatrix):
        """The transform becomes pMatrix x current (pMatrix is applied first, docs/behaviour.md §1.3)."""
        self._check_alive()
        cur = np.array(self.GetTransform(State).m, np.float32)
        m = np.frombuffer(memoryview(_as_bytes(pMatrix, _MATRIX_BYTES, "pMatrix")).cast("B"),
                          np.float32).reshape(4, 4)
        return self.SetTransform(State, np.ascontiguousarray(m @ cur, np.float32))

    # ---------------------------------------------------------------- viewport, scissor
    def SetViewport(self, pViewport):
        self._check_alive()
        vp = structure(pViewport, D3DVIEWPORT9, "pViewport")
        if vp.Width == 0 or vp.Height == 0:
            raise invalid_call("viewport of %dx%d: Width and Height must be positive" % (vp.Width, vp.Height))
        # Larger than the target is accepted and drawn clipped to it, as on Windows (Wine
        # visual.c test_viewport: 8192x8192 on 640x480; D3D8 refused them). The bound keeps the
        # rasterizer's int arithmetic exact.
        if vp.X + vp.Width > _MAX_VIEWPORT or vp.Y + vp.Height > _MAX_VIEWPORT:
            raise invalid_call("viewport (%d, %d, %d, %d) reaches past %d pixels, d3d9emu's limit"
                               % (vp.X, vp.Y, vp.Width, vp.Height, _MAX_VIEWPORT))
        ffi.memmove(ffi.addressof(self._state, "viewport"), vp, ctypes.sizeof(vp))
        return D3D_OK

    def GetViewport(self):
        self._check_alive()
        out = D3DVIEWPORT9()
        ffi.memmove(out, ffi.addressof(self._state, "viewport"), ctypes.sizeof(out))
        return out

    def SetScissorRect(self, pRect):
        self._check_alive()
        pRect = structure(pRect, RECT, "pRect")
        ffi.memmove(ffi.addressof(self._state, "scissor"), pRect, ctypes.sizeof(pRect))
        return D3D_OK

    def GetScissorRect(self):
        self._check_alive()
        out = RECT()
        ffi.memmove(out, ffi.addressof(self._state, "scissor"), ctypes.sizeof(out))
        return out

    # ---------------------------------------------------------------- material and lights
    def SetMaterial(self, pMaterial):
        self._check_alive()
        if type(pMaterial) is not D3DMATERIAL9:
            pMaterial = structure(pMaterial, D3DMATERIAL9, "pMaterial")
        ffi.memmove(self._material_slot, pMaterial, _MATERIAL_BYTES)
        return D3D_OK

    def GetMaterial(self):
        self._check_alive()
        out = D3DMATERIAL9()
        ffi.memmove(out, ffi.addressof(self._state, "material"), _MATERIAL_BYTES)
        return out

    def _update_active_lights(self):
        """The first 8 enabled lights by index are the ones D3D9 uses (DXVK, docs/behaviour.md §3.7)."""
        active = sorted(self._light_on)[:lib.D3D9EMU_MAX_LIGHTS]
        for k, i in enumerate(active):
            ffi.memmove(ffi.addressof(self._state.lights, k), self._lights[i], ctypes.sizeof(D3DLIGHT9))
        self._state.num_lights = len(active)

    def SetLight(self, Index, pLight):
        """Store light Index (indices are sparse DWORDs). Like Wine, an unknown Type or negative
        attenuation on a point or spot light is INVALIDCALL (docs/behaviour.md §3.7, §10 row 4)."""
        self._check_alive()
        Index = to_dword(Index, "Index")
        pLight = structure(pLight, D3DLIGHT9, "pLight")
        if pLight.Type not in (lib.D3DLIGHT_POINT, lib.D3DLIGHT_SPOT, lib.D3DLIGHT_DIRECTIONAL):
            raise invalid_call("light %d has invalid Type %r" % (Index, pLight.Type))
        if pLight.Type != lib.D3DLIGHT_DIRECTIONAL and min(pLight.Attenuation0, pLight.Attenuation1,
                                                           pLight.Attenuation2) < 0:
            raise invalid_call("light %d has a negative attenuation factor" % Index)
        self._lights[Index] = D3DLIGHT9.from_buffer_copy(pLight)
        if Index in self._light_on:
            self._update_active_lights()
        return D3D_OK

    def GetLight(self, Index):
        self._check_alive()
        light = self._lights.get(to_dword(Index, "Index"))
        if light is None:
            raise invalid_call("light %r was never set" % (Index,))
        return D3DLIGHT9.from_buffer_copy(light)

    def LightEnable(self, Index, Enable):
        """Enable or disable light Index; an index never set gets the default light first:
        white directional along +z (docs/behaviour.md §3.7)."""
        self._check_alive()
        Index = to_dword(Index, "Index")
        Enable = to_bool(Enable, "Enable")
        if Index not in self._lights:
            light = D3DLIGHT9()
            light.Type = lib.D3DLIGHT_DIRECTIONAL
            light.Diffuse = (1.0, 1.0, 1.0, 0.0)
            light.Direction = (0.0, 0.0, 1.0)
            self._lights[Index] = light
        if Enable:
            self._light_on.add(Index)
        else:
            self._light_on.discard(Index)
        self._update_active_lights()
        return D3D_OK

    def GetLightEnable(self, Index):
        self._check_alive()
        Index = to_dword(Index, "Index")
        if Index not in self._lights:
            raise invalid_call("light %r was never set" % (Index,))
        return _ENABLED_LIGHT if Index in self._light_on else 0

    def SetClipPlane(self, Index, pPlane):
        """Store user clip plane Index (0..5) as four floats (a, b, c, d). The fixed-function
        pipeline does not clip against them yet; state blocks keep them."""
        self._check_alive()
        Index = to_uint(Index, "Index")
        if Index >= lib.D3DMAXUSERCLIPPLANES:
            raise invalid_call("clip plane %d: there are D3DMAXUSERCLIPPLANES (%d)" % (Index, lib.D3DMAXUSERCLIPPLANES))
        pPlane = null(pPlane)
        if pPlane is None:
            raise invalid_call("pPlane is NULL")
        try:
            plane = tuple(float(x) for x in np.asarray(pPlane, np.float32).reshape(-1))
        except (TypeError, ValueError):
            raise TypeError("pPlane must be 4 numbers (a D3DXPLANE or a sequence), not %s"
                            % type(pPlane).__name__) from None
        if len(plane) != 4:
            raise TypeError("pPlane must be 4 numbers, it has %d" % len(plane))
        self._clip_planes[Index] = plane
        return D3D_OK

    def GetClipPlane(self, Index):
        """-> (a, b, c, d) of clip plane Index."""
        self._check_alive()
        Index = to_uint(Index, "Index")
        if Index >= lib.D3DMAXUSERCLIPPLANES:
            raise invalid_call("clip plane %d: there are D3DMAXUSERCLIPPLANES (%d)" % (Index, lib.D3DMAXUSERCLIPPLANES))
        return self._clip_planes.get(Index, (0.0, 0.0, 0.0, 0.0))

    # ---------------------------------------------------------------- resources
    def CreateVertexBuffer(self, Length, Usage, FVF, Pool, pSharedHandle=None):
        self._check_alive()
        FVF = to_dword(FVF, "FVF")
        if FVF:
            elements_from_fvf(FVF)       # validates the code
        return IDirect3DVertexBuffer9(self, Length, Usage, FVF, Pool)

    def CreateIndexBuffer(self, Length, Usage, Format, Pool, pSharedHandle=None):
        self._check_alive()
        return IDirect3DIndexBuffer9(self, Length, Usage, Format, Pool)

    def CreateVertexDeclaration(self, pVertexElements):
        self._check_alive()
        pVertexElements = null(pVertexElements)
        if pVertexElements is None:
            raise invalid_call("CreateVertexDeclaration needs an element list (pVertexElements is NULL)")
        return IDirect3DVertexDeclaration9(self, pVertexElements)

    def SetVertexDeclaration(self, pDecl):
        self._check_alive()
        pDecl = null(pDecl)
        if pDecl is not None:
            if not isinstance(pDecl, IDirect3DVertexDeclaration9):
                raise invalid_call("SetVertexDeclaration needs an IDirect3DVertexDeclaration9")
            pDecl._check_alive()
        self._set_decl(pDecl, pDecl._fvf if pDecl is not None else 0)
        return D3D_OK

    def _set_decl(self, decl, fvf):
        with self._lock:
            self._set_decl_locked(decl, fvf)

    def _set_decl_locked(self, decl, fvf):
        self._limit_cache = None
        self._decl = decl
        self._fvf = fvf
        self._desc.decl = decl._c if decl is not None else ffi.NULL

    def GetVertexDeclaration(self):
        self._check_alive()
        if self._decl is not None:
            self._decl.AddRef()
        return self._decl

    def SetFVF(self, FVF):
        """Set the vertex format by FVF code: the device uses the equivalent declaration, and
        GetVertexDeclaration returns it (SetFVF and SetVertexDeclaration replace each other)."""
        self._check_alive()
        FVF = to_dword(FVF, "FVF")
        if FVF == 0:
            return D3D_OK      # leaves the declaration (and GetFVF) alone, as Wine d3d9 SetFVF

        decl = self._fvf_decls.get(FVF)
        if decl is None:
            decl = FVFDeclaration(self, elements_from_fvf(FVF) + [_decl_end()])
            self._fvf_decls[FVF] = decl
        self._set_decl(decl, FVF)
        return D3D_OK

    def GetFVF(self):
        self._check_alive()
        return self._fvf

    def SetStreamSource(self, StreamNumber, pStreamData, OffsetInBytes, Stride):
        self._check_alive()
        # every argument converted and checked before anything is stored: Python's binding
        # and C's (pointer, stride, size) change together or not at all
        StreamNumber = to_uint(StreamNumber, "StreamNumber")
        pStreamData = null(pStreamData)
        OffsetInBytes, Stride = to_uint(OffsetInBytes, "OffsetInBytes"), to_uint(Stride, "Stride")
        if not 0 <= StreamNumber < lib.D3D9EMU_MAX_STREAMS:
            raise invalid_call("stream %r: streams are 0..15" % (StreamNumber,))
        if pStreamData is not None:
            if not isinstance(pStreamData, IDirect3DVertexBuffer9):
                raise invalid_call("SetStreamSource needs an IDirect3DVertexBuffer9 or NULL, not %s"
                                   % type(pStreamData).__name__)
            pStreamData._check_alive()
            if OffsetInBytes > pStreamData._length or OffsetInBytes % 4:
                raise invalid_call("stream offset %r must be a multiple of 4 within the %d-byte buffer"
                                   % (OffsetInBytes, pStreamData._length))
            if Stride > _MAX_STRIDE:
                raise invalid_call("stride %r: D3DCAPS9.MaxStreamStride is %d" % (Stride, _MAX_STRIDE))
        self._bind_stream(StreamNumber, pStreamData, OffsetInBytes, Stride)
        return D3D_OK

    def _bind_stream(self, n, vb, offset, stride):
        """Commit a validated stream binding to Python and C together (cannot fail)."""
        with self._lock:
            self._bind_stream_locked(n, vb, offset, stride)

    def _bind_stream_locked(self, n, vb, offset, stride):
        s = self._desc.streams[n]
        self._limit_cache = None
        if vb is None:
            # offset and stride are kept as given (DXVK SetStreamSource; GetStreamSource
            # returns them with the NULL buffer)
            self._streams[n] = None
            self._null_streams[n] = (int(offset), int(stride))
            s.data = ffi.NULL
            s.stride = s.size = 0
            return
        self._streams[n] = (vb, offset, stride)
        s.data = vb._cptr + offset
        s.stride = stride
        s.size = vb._length - offset

    def GetStreamSource(self, StreamNumber):
        """-> (vertex buffer or None, OffsetInBytes, Stride)."""
        self._check_alive()
        StreamNumber = to_uint(StreamNumber, "StreamNumber")
        if not 0 <= StreamNumber < lib.D3D9EMU_MAX_STREAMS:
            raise invalid_call("stream %r: streams are 0..15" % (StreamNumber,))
        src = self._streams[StreamNumber]
        if src is None:
            return (None,) + self._null_streams.get(StreamNumber, (0, 0))
        src[0].AddRef()
        return src

    def SetIndices(self, pIndexData):
        self._check_alive()
        pIndexData = null(pIndexData)
        if pIndexData is not None:
            if not isinstance(pIndexData, IDirect3DIndexBuffer9):
                raise invalid_call("SetIndices needs an IDirect3DIndexBuffer9")
            pIndexData._check_alive()
        self._indices = pIndexData
        return D3D_OK

    def GetIndices(self):
        self._check_alive()
        if self._indices is not None:
            self._indices.AddRef()
        return self._indices

    # ---------------------------------------------------------------- draws
    @staticmethod
    def _vertex_count(PrimitiveType, PrimitiveCount, name="PrimitiveCount"):
        """Vertices PrimitiveCount primitives use (the rule is C's, _PRIMITIVE_RULE); both
        arguments must be Python ints already (to_uint), so nothing wraps."""
        ab = _PRIMITIVE_RULE.get(PrimitiveType)
        if ab is None:
            raise invalid_call("primitive type %r is not a D3DPRIMITIVETYPE" % (PrimitiveType,))
        if not 0 <= PrimitiveCount <= lib.D3D9EMU_MAX_PRIMITIVES:
            raise invalid_call("%s %r exceeds D3DCAPS9.MaxPrimitiveCount (%d)"
                               % (name, PrimitiveCount, lib.D3D9EMU_MAX_PRIMITIVES))
        return ab[0] * PrimitiveCount + ab[1]

    def _vertex_limit(self):
        """Vertices every stream the declaration reads can supply, after the draw-time checks.
        Cached until a binding changes or a bound resource is released."""
        limit = self._limit_cache
        if limit is not None:
            return limit
        decl = self._decl
        if decl is None:
            raise invalid_call("draw with no vertex declaration or FVF set (SetVertexDeclaration or SetFVF)")
        if decl.released:
            raise invalid_call("the bound vertex declaration was released")
        if not decl.has_position and self._shaders.vs is None:
            raise invalid_call("the vertex declaration has no POSITION0 or POSITIONT0 element")
        limit = _U32
        for s, end in decl._stream_ends:
            src = self._streams[s]
            if src is None:
                raise _NoStream(s)
            vb, offset, stride = src
            if vb.released:
                raise invalid_call("use of a released IDirect3DVertexBuffer9 bound to stream %d" % s)
            avail = vb._length - offset
            if avail < end:
                return 0
            if stride:
                limit = min(limit, (avail - end) // stride + 1)
        self._limit_cache = limit
        return limit

    # ---------------------------------------------------------------- for d3d9emu's own modules
    def _bind_geometry(self, decl, vb, stride, ib):
        """Bind a vertex declaration, vb as stream 0 (offset 0, the given stride) and the index
        buffer ib, each only if it is not bound already: ID3DXMesh.DrawSubset binds its buffers
        before every subset, and one mesh is usually drawn many times in a row."""
        if self._decl is not decl:
            self.SetVertexDeclaration(decl)
        src = self._streams[0]
        if src is None or src[0] is not vb or src[1] != 0 or src[2] != stride:
            self.SetStreamSource(0, vb, 0, stride)
        if self._indices is not ib:
            self.SetIndices(ib)

    def _draw_index_array(self, indices):
        """A triangle list drawn with the bound declaration and streams from a numpy uint16 or
        uint32 index array (ID3DXMesh.DrawSubset's many runs of one subset, gathered), every
        index checked by C against the vertex buffers as usual."""
        with self._lock:
            return self._draw_index_array_locked(indices)

    def _draw_index_array_locked(self, indices):
        limit = self._vertex_limit()
        per = 3 * lib.D3D9EMU_MAX_PRIMITIVES
        for k in range(0, len(indices) - len(indices) % 3, per):
            part = np.ascontiguousarray(indices[k:k + per])
            keep = ffi.from_buffer(part)
            d = self._desc
            d.primitive_type = lib.D3DPT_TRIANGLELIST
            d.primitive_count = len(part) // 3
            d.base_vertex = 0
            d.index_size = part.itemsize
            d.indices = ffi.cast("uint8_t *", keep)
            d.vertex_limit = limit
            self._submit()
        return D3D_OK

    def _snapshot(self):
        """Copies of the state the next draw reads (for d3d9emu.compare.capture): every render
        state, the three transforms, viewport, scissor rectangle, material, the lights in use
        (the first 8 enabled ones by index, in that order), whether the render target is the
        first back buffer, and that back buffer's size and format with the automatic
        depth-stencil format (None without one); the bound shaders' token bytes (or None) and
        their constants (f, i, b) as numpy copies."""
        st = self._state
        bb = self._back_buffers[0]
        out = SimpleNamespace(
            render_states=[int(v) for v in self._rs],
            world=self.GetTransform(lib.D3DTS_WORLD), view=self.GetTransform(lib.D3DTS_VIEW),
            projection=self.GetTransform(lib.D3DTS_PROJECTION),
            viewport=self.GetViewport(), scissor=self.GetScissorRect(), material=self.GetMaterial(),
            lights=[], on_back_buffer=self._render_target is bb,
            back_buffer=(bb.width, bb.height, bb.format),
            auto_depth_format=self._auto_depth.format if self._auto_depth is not None else None)
        for k in range(st.num_lights):
            light = D3DLIGHT9()
            ffi.memmove(light, ffi.addressof(st.lights, k), ctypes.sizeof(light))
            out.lights.append(light)
        # the shaders (their tokens) and the first 256 / 224 float, 16 int and bool constants
        sh = self._shaders
        out.vertex_shader = sh.vs._bytes if sh.vs is not None else None
        out.pixel_shader = sh.ps._bytes if sh.ps is not None else None
        out.vs_constants = (sh.vs_consts.f[:256].copy(), sh.vs_consts.i[:16].copy(), sh.vs_consts.b[:16].copy())
        out.ps_constants = (sh.ps_consts.f.copy(), sh.ps_consts.i.copy(), sh.ps_consts.b.copy())
        return out

    def _resource_released(self, res):
        """A resource reached a count of zero: forget cached facts that depended on it."""
        self._limit_cache = None

    def _submit(self, ib=None):
        d = self._desc
        if self._strict:
            self._draw_ib = ib
            self._strict_draw_checks()
        if self._unmodelled:
            self._report_unmodelled()
        sh = self._shaders
        if sh.vs is not None or sh.ps is not None:
            self._check_shader_draw()
        if _recorder is not None:
            _recorder.draw(self, d)
        if self._backend is None:
            check_hal_draw(self)             # until the C device samples textures (d3d9emu/samplers.py)
            if sh.vs is not None or sh.ps is not None or self._linked:
                self._link_shaders()
            hr = lib.d3d9emu_draw(self._ctx, d)
        else:
            hr = self._backend.draw(d)
        if hr != 0:
            self._raise_draw_error(hr)
        self._touch_target()
        return D3D_OK

    def _touch_target(self):
        """A draw or Clear changed the render target: when it is a texture's level, the
        texture changed (d3d9emu/texture.py)."""
        tex = getattr(self._render_target, "_texture", None)
        if tex is not None:
            tex._changed(self._render_target._level)

    def _raise_draw_error(self, hr):
        hr &= _U32
        e = self._err
        d = self._desc
        if hr == lib.E_OUTOFMEMORY:
            raise D3DError(hr, "out of memory for the draw's vertices")
        if e.index_position >= 0:
            raise invalid_call("index %d of the draw names vertex %d (BaseVertexIndex %d), outside the "
                               "%d vertices the vertex buffers hold"
                               % (e.index_position, e.vertex, d.base_vertex, d.vertex_limit))
        if e.vertex >= 0:
            raise invalid_call("the draw reads vertex %d, outside the %d vertices the vertex buffers hold"
                               % (e.vertex, d.vertex_limit))
        raise D3DError(hr, "the draw failed")

    def _no_stream(self, e):
        """A draw reading a stream with no vertex buffer: D3D_OK and nothing drawn, as on
        Windows (Wine device.c test_draw_primitive), with a D3D9EmuWarning (Windows reads
        whatever its driver reads there)."""
        notice(self, ("no stream", e.args[0]), "a draw reads stream %d, which has no vertex buffer "
               "(SetStreamSource): D3D_OK, as on Windows, and nothing is drawn" % e.args[0])
        return D3D_OK

    def _report_unmodelled(self):
        """A draw with render states d3d9emu stores but does not emulate set away from their
        defaults: a D3D9EmuWarning once per state, D3DERR_NOTAVAILABLE in strict mode."""
        emulated = self._backend.emulated_states() if self._backend is not None else ()
        for state in sorted(self._unmodelled):
            if state in emulated:
                continue
            name = ffi.string(lib.d3d9emu_render_state_name(state)).decode()
            report(self, ("render state", state), "%s = 0x%X: d3d9emu does not emulate this render state, so "
                   "the frame may differ from Windows (docs/behaviour.md §14)" % (name, self._rs[state]),
                   lib.D3DERR_NOTAVAILABLE)

    def _strict_draw_checks(self):
        """Strict mode: Windows' rules for a draw that the default mode relaxes (§14)."""
        if not self._in_scene:
            lenient(self, None, "a draw outside BeginScene / EndScene")
        for k, src in enumerate(self._streams):
            if src is not None and getattr(src[0], "_locks", 0):
                lenient(self, None, "a draw from the vertex buffer on stream %d, which is still locked" % k)
        ib = self._draw_ib
        if ib is not None and ib._locks:
            lenient(self, None, "a draw from an index buffer that is still locked")

    def DrawPrimitive(self, PrimitiveType, StartVertex, PrimitiveCount):
        self._check_alive()
        if not (type(PrimitiveType) is int and type(StartVertex) is int and type(PrimitiveCount) is int):
            PrimitiveType = to_uint(PrimitiveType, "PrimitiveType")
            StartVertex, PrimitiveCount = to_uint(StartVertex, "StartVertex"), to_uint(PrimitiveCount, "PrimitiveCount")
        n = self._vertex_count(PrimitiveType, PrimitiveCount)   # refuses negative counts
        with self._lock:               # the bindings read and the draw, atomic against other threads
            try:
                limit = self._vertex_limit()
            except _NoStream as e:
                return self._no_stream(e)
            if PrimitiveCount == 0:
                return D3D_OK
            if StartVertex < 0 or StartVertex + n > limit:
                raise invalid_call("DrawPrimitive reads vertices %d..%d but the vertex buffers hold %d"
                                   % (StartVertex, StartVertex + n - 1, limit))
            d = self._desc
            d.primitive_type = PrimitiveType
            d.primitive_count = PrimitiveCount
            d.first_vertex = StartVertex
            d.index_size = 0
            d.vertex_limit = limit
            return self._submit()

    def DrawIndexedPrimitive(self, PrimitiveType, BaseVertexIndex, MinVertexIndex, NumVertices,
                             startIndex, primCount):
        """Index k of the draw names vertex BaseVertexIndex + indices[startIndex + k].
        MinVertexIndex and NumVertices are hints, as on real drivers; every index is still
        checked against the vertex buffers before anything is read."""
        if self._refs <= 0:
            self._check_alive()
        if not (type(PrimitiveType) is int and type(BaseVertexIndex) is int and type(MinVertexIndex) is int and
                type(NumVertices) is int and type(startIndex) is int and type(primCount) is int and
                -0x80000000 <= BaseVertexIndex <= 0x7FFFFFFF and MinVertexIndex >= 0 and NumVertices >= 0):
            PrimitiveType = to_uint(PrimitiveType, "PrimitiveType")
            BaseVertexIndex = to_int32(BaseVertexIndex, "BaseVertexIndex")
            MinVertexIndex, NumVertices = to_uint(MinVertexIndex, "MinVertexIndex"), to_uint(NumVertices, "NumVertices")
            startIndex, primCount = to_uint(startIndex, "startIndex"), to_uint(primCount, "primCount")
        ab = _PRIMITIVE_RULE.get(PrimitiveType)
        if ab is None or not 0 <= primCount <= _MAX_PRIMITIVES:
            self._vertex_count(PrimitiveType, primCount, "primCount")      # raises, naming the rule
        n = ab[0] * primCount + ab[1]
        with self._lock:           # the bindings read and the draw, atomic against other threads
            limit = self._limit_cache
            if limit is None:
                try:
                    limit = self._vertex_limit()
                except _NoStream as e:
                    return self._no_stream(e)
            ib = self._indices
            if ib is None:
                # D3D_OK on Windows with a declaration set (Wine device.c test_draw_primitive)
                notice(self, "no indices", "DrawIndexedPrimitive with no index buffer set (SetIndices): "
                       "D3D_OK, as on Windows, and nothing is drawn")
                return D3D_OK
            if ib._refs <= 0:
                raise invalid_call("use of a released IDirect3DIndexBuffer9")
            if primCount == 0 or NumVertices == 0:
                return D3D_OK          # DXVK: nothing to draw
            isize = ib.index_size
            if startIndex < 0 or startIndex + n > ib._length // isize:
                raise invalid_call("DrawIndexedPrimitive reads indices %d..%d but the index buffer holds %d"
                                   % (startIndex, startIndex + n - 1, ib.index_count))
            d = self._desc
            d.primitive_type = PrimitiveType
            d.primitive_count = primCount
            d.base_vertex = BaseVertexIndex
            d.index_size = isize
            d.indices = ib._cptr + startIndex * isize
            d.vertex_limit = limit
            return self._submit(ib)

    def _user_stream(self, data, stride):
        """The user memory of an UP draw, checked (stride already a Python int)."""
        if stride <= 0:
            raise invalid_call("VertexStreamZeroStride must be positive (it is %r)" % (stride,))
        if stride > _MAX_STRIDE:
            raise invalid_call("stride %r: D3DCAPS9.MaxStreamStride is %d" % (stride, _MAX_STRIDE))
        return _UserStream(_user_buffer(data, "pVertexStreamZeroData", stride=stride))

    def _with_user_stream(self, user, stride, draw):
        """Run draw() with the checked user memory as stream 0; afterwards stream 0 is unset
        (§7.2). Nothing can fail between the binding and the try, so stream 0 never stays
        bound to the user's memory."""
        with self._lock:
            self._bind_stream(0, user, 0, stride)
            # Afterwards stream 0 has no buffer, offset 0 and stride 0; a failed draw leaves
            # the UP stride (Wine device.c test_draw_primitive, values from Windows).
            kept = stride
            try:
                hr = draw()
                kept = 0
                return hr
            finally:
                self._bind_stream(0, None, 0, kept)

    def DrawPrimitiveUP(self, PrimitiveType, PrimitiveCount, pVertexStreamZeroData, VertexStreamZeroStride):
        self._check_alive()
        PrimitiveType, PrimitiveCount = to_uint(PrimitiveType, "PrimitiveType"), to_uint(PrimitiveCount, "PrimitiveCount")
        stride = to_uint(VertexStreamZeroStride, "VertexStreamZeroStride")
        self._vertex_count(PrimitiveType, PrimitiveCount)
        user = self._user_stream(pVertexStreamZeroData, stride)
        return self._with_user_stream(user, stride, lambda: self.DrawPrimitive(PrimitiveType, 0, PrimitiveCount))

    def DrawIndexedPrimitiveUP(self, PrimitiveType, MinVertexIndex, NumVertices, PrimitiveCount,
                               pIndexData, IndexDataFormat, pVertexStreamZeroData, VertexStreamZeroStride):
        """Afterwards stream 0 and the index buffer are unset, as in D3D9 (docs/behaviour.md §7.2)."""
        self._check_alive()
        PrimitiveType, PrimitiveCount = to_uint(PrimitiveType, "PrimitiveType"), to_uint(PrimitiveCount, "PrimitiveCount")
        MinVertexIndex, NumVertices = to_uint(MinVertexIndex, "MinVertexIndex"), to_uint(NumVertices, "NumVertices")
        IndexDataFormat = to_uint(IndexDataFormat, "IndexDataFormat")
        stride = to_uint(VertexStreamZeroStride, "VertexStreamZeroStride")
        n = self._vertex_count(PrimitiveType, PrimitiveCount)
        if IndexDataFormat not in (lib.D3DFMT_INDEX16, lib.D3DFMT_INDEX32):
            raise invalid_call("IndexDataFormat must be D3DFMT_INDEX16 or D3DFMT_INDEX32")
        isize = 2 if IndexDataFormat == lib.D3DFMT_INDEX16 else 4
        ibuf = _user_buffer(pIndexData, "pIndexData", index_size=isize)
        if PrimitiveCount and len(ibuf) < n * isize:       # a count of 0 draws nothing (§7.2)
            raise invalid_call("pIndexData holds %d indices; the draw needs %d" % (len(ibuf) // isize, n))
        user = self._user_stream(pVertexStreamZeroData, stride)

        def draw():
            try:
                limit = self._vertex_limit()
            except _NoStream as e:
                return self._no_stream(e)
            if PrimitiveCount == 0 or NumVertices == 0:
                return D3D_OK
            d = self._desc
            d.primitive_type = PrimitiveType
            d.primitive_count = PrimitiveCount
            d.base_vertex = 0
            d.index_size = isize
            d.indices = ffi.cast("uint8_t *", ibuf)
            d.vertex_limit = limit
            return self._submit()

        with self._lock:
            try:
                return self._with_user_stream(user, stride, draw)
            finally:
                self._indices = None

    def ProcessVertices(self, SrcStartIndex, DestIndex, VertexCount, pDestBuffer, pVertexDecl=None, Flags=0):
        """Software vertex processing: transform and light VertexCount vertices of the current
        streams into pDestBuffer, whose FVF must include D3DFVF_XYZRHW (and DIFFUSE and
        SPECULAR to receive the lit colours)."""
        self._check_alive()
        SrcStartIndex, DestIndex = to_uint(SrcStartIndex, "SrcStartIndex"), to_uint(DestIndex, "DestIndex")
        VertexCount, Flags = to_uint(VertexCount, "VertexCount"), to_dword(Flags, "Flags")
        pDestBuffer, pVertexDecl = null(pDestBuffer), null(pVertexDecl)
        if not isinstance(pDestBuffer, IDirect3DVertexBuffer9):
            raise invalid_call("ProcessVertices needs a destination IDirect3DVertexBuffer9")
        pDestBuffer._check_alive()
        fvf = pDestBuffer._fvf
        if pVertexDecl is not None:
            if not isinstance(pVertexDecl, IDirect3DVertexDeclaration9):
                raise invalid_call("pVertexDecl must be an IDirect3DVertexDeclaration9 or NULL")
            pVertexDecl._check_alive()
            fvf = pVertexDecl._fvf
        if (fvf & lib.D3DFVF_POSITION_MASK) != lib.D3DFVF_XYZRHW:
            raise invalid_call("the destination of ProcessVertices must have the FVF D3DFVF_XYZRHW")
        elements = elements_from_fvf(fvf)
        stride = sum(_decl_size(e) for e in elements)
        if (DestIndex + VertexCount) * stride > pDestBuffer._length:
            raise invalid_call("the destination buffer holds %d vertices; ProcessVertices writes up to %d"
                               % (pDestBuffer._length // stride, DestIndex + VertexCount))
        out = self.process_vertices(SrcStartIndex, VertexCount)
        dst = pDestBuffer._data[DestIndex * stride:(DestIndex + VertexCount) * stride].reshape(VertexCount, stride)
        for e in elements:
            if e.Usage == lib.D3DDECLUSAGE_POSITIONT:
                dst[:, e.Offset:e.Offset + 16] = out["position"].view(np.uint8).reshape(VertexCount, 16)
            elif e.Usage == lib.D3DDECLUSAGE_COLOR:
                c = out["diffuse" if e.UsageIndex == 0 else "specular"]
                packed = _pack_colors(c)
                dst[:, e.Offset:e.Offset + 4] = packed.view(np.uint8).reshape(VertexCount, 4)
        return D3D_OK

    def process_vertices(self, SrcStartIndex, VertexCount, clip=False):
        """d3d9emu extension: the vertex stage's float results for VertexCount vertices of the
        current streams, as a dict of numpy arrays: position (x, y, z, rhw in screen space),
        diffuse and specular (rgba floats in [0, 1]); with clip=True also "clip", the clip-space
        positions (float64, what clipping and projection start from: a vertex shader's oPos)."""
        self._check_alive()
        SrcStartIndex, VertexCount = to_uint(SrcStartIndex, "SrcStartIndex"), to_uint(VertexCount, "VertexCount")
        with self._lock:
            return self._process_vertices(SrcStartIndex, VertexCount, bool(clip))

    def _process_vertices(self, SrcStartIndex, VertexCount, clip):
        try:
            limit = self._vertex_limit()
        except _NoStream as e:
            raise invalid_call("stream %d, read by the vertex declaration, has no vertex buffer "
                               "(SetStreamSource)" % e.args[0]) from None
        if self._shaders.vs is not None:
            self._check_shader_draw(pixel=False)
        if SrcStartIndex < 0 or VertexCount < 0 or SrcStartIndex + VertexCount > limit:
            raise invalid_call("ProcessVertices reads vertices %d..%d but the vertex buffers hold %d"
                               % (SrcStartIndex, SrcStartIndex + VertexCount - 1, limit))
        # a copy of the draw record: this may run inside a draw (d3d9emu.compare's recorder)
        d = ffi.new("struct d3d9emu_draw *")
        ffi.memmove(d, self._desc, ffi.sizeof("struct d3d9emu_draw"))
        d.first_vertex = SrcStartIndex
        d.index_size = 0
        d.vertex_limit = limit
        res = np.zeros((VertexCount, 12), np.float32)
        positions = np.zeros((VertexCount, 4), np.float64)
        if VertexCount:
            if self._backend is None:
                self._link_shaders(colors=True)
                hr = lib.d3d9emu_process_vertices(self._ctx, d, VertexCount,
                                                  ffi.cast("struct d3d9emu_processed_vertex *",
                                                           ffi.from_buffer(res)),
                                                  ffi.cast("double *", ffi.from_buffer(positions)) if clip
                                                  else ffi.NULL)
            else:
                hr = self._backend.process_vertices(d, VertexCount, res, positions if clip else None)
            if hr != 0:
                self._raise_draw_error(hr)
        out = {"position": res[:, 0:4], "diffuse": res[:, 4:8], "specular": res[:, 8:12]}
        if clip:
            out["clip"] = positions
        return out

    # ---------------------------------------------------------------- shaders
    # (the objects, constant files and what a draw reads: d3d9emu/shader/objects.py)
    def CreateVertexShader(self, pFunction):
        """-> IDirect3DVertexShader9 from vs_1_1 .. vs_3_0 bytecode (ints, bytes, a numpy
        uint32 array, a ctypes DWORD array or an ID3DXBuffer), validated first; software and
        mixed vertex-processing devices take the software register files."""
        self._check_alive()
        return self._prepare_shader(create_shader(self, "vs", pFunction, self._shaders.limits))

    def CreatePixelShader(self, pFunction):
        """-> IDirect3DPixelShader9 from ps_1_1 .. ps_3_0 bytecode, validated first."""
        self._check_alive()
        return self._prepare_shader(create_shader(self, "ps", pFunction, self._shaders.limits))

    def _prepare_shader(self, shader):
        """On the C device, lower the shader to the VM once (d3d9emu/vm); a program the VM
        cannot hold (D3DError) is refused at creation."""
        if self._backend is None:
            if program_samples_textures(shader.program):
                # accepted as D3D9 does; the C device refuses drawing with it until it samples
                # textures (samplers.check_hal_draw), the reference device runs it
                shader._hal = None
                return shader
            try:
                shader._hal = HalShader(shader.program, shader.info)
            except BaseException:
                shader.Release()
                raise
        return shader

    def _bind_shader(self, kind, shader, cls):
        # A shader whose count reached 0 is accepted: the device and state blocks hold private
        # references in D3D9 (Wine wined3d), so such a pointer is still valid there.
        shader = null(shader)
        if shader is not None and not isinstance(shader, cls):
            raise invalid_call("Set%sShader needs an %s or None, not %s" % (
                "Vertex" if kind == "vs" else "Pixel", cls.__name__, type(shader).__name__))
        if kind == "vs":
            self._shaders.vs = shader
        else:
            self._shaders.ps = shader
        return D3D_OK

    def SetVertexShader(self, pShader):
        """Bind a vertex shader (None: fixed-function vertex processing). The shader's
        reference count does not change (Wine device.c test_get_set_vertex_shader)."""
        self._check_alive()
        return self._bind_shader("vs", pShader, IDirect3DVertexShader9)

    def GetVertexShader(self):
        """The bound vertex shader, with a reference added, or None."""
        self._check_alive()
        vs = self._shaders.vs
        if vs is not None:
            vs._revive()
        return vs

    def SetPixelShader(self, pShader):
        """Bind a pixel shader (None: the fixed-function pixel stage)."""
        self._check_alive()
        return self._bind_shader("ps", pShader, IDirect3DPixelShader9)

    def GetPixelShader(self):
        self._check_alive()
        ps = self._shaders.ps
        if ps is not None:
            ps._revive()
        return ps

    def SetVertexShaderConstantF(self, StartRegister, pConstantData, Vector4fCount):
        """Write Vector4fCount float4 registers from StartRegister: pConstantData is any
        sequence of numbers or buffer holding 4 * Vector4fCount floats."""
        self._check_alive()
        self._shaders.set_f("vs", "SetVertexShaderConstantF", StartRegister, pConstantData, Vector4fCount)
        return D3D_OK

    def GetVertexShaderConstantF(self, StartRegister, Vector4fCount):
        """-> numpy float32 array of 4 * Vector4fCount values."""
        self._check_alive()
        return self._shaders.get_f("vs", "GetVertexShaderConstantF", StartRegister, Vector4fCount)

    def SetVertexShaderConstantI(self, StartRegister, pConstantData, Vector4iCount):
        self._check_alive()
        self._shaders.set_i("vs", "SetVertexShaderConstantI", StartRegister, pConstantData, Vector4iCount)
        return D3D_OK

    def GetVertexShaderConstantI(self, StartRegister, Vector4iCount):
        """-> numpy int32 array of 4 * Vector4iCount values."""
        self._check_alive()
        return self._shaders.get_i("vs", "GetVertexShaderConstantI", StartRegister, Vector4iCount)

    def SetVertexShaderConstantB(self, StartRegister, pConstantData, BoolCount):
        self._check_alive()
        self._shaders.set_b("vs", "SetVertexShaderConstantB", StartRegister, pConstantData, BoolCount)
        return D3D_OK

    def GetVertexShaderConstantB(self, StartRegister, BoolCount):
        """-> numpy int32 array of BoolCount BOOLs."""
        self._check_alive()
        return self._shaders.get_b("vs", "GetVertexShaderConstantB", StartRegister, BoolCount)

    def SetPixelShaderConstantF(self, StartRegister, pConstantData, Vector4fCount):
        self._check_alive()
        self._shaders.set_f("ps", "SetPixelShaderConstantF", StartRegister, pConstantData, Vector4fCount)
        return D3D_OK

    def GetPixelShaderConstantF(self, StartRegister, Vector4fCount):
        self._check_alive()
        return self._shaders.get_f("ps", "GetPixelShaderConstantF", StartRegister, Vector4fCount)

    def SetPixelShaderConstantI(self, StartRegister, pConstantData, Vector4iCount):
        self._check_alive()
        self._shaders.set_i("ps", "SetPixelShaderConstantI", StartRegister, pConstantData, Vector4iCount)
        return D3D_OK

    def GetPixelShaderConstantI(self, StartRegister, Vector4iCount):
        self._check_alive()
        return self._shaders.get_i("ps", "GetPixelShaderConstantI", StartRegister, Vector4iCount)

    def SetPixelShaderConstantB(self, StartRegister, pConstantData, BoolCount):
        self._check_alive()
        self._shaders.set_b("ps", "SetPixelShaderConstantB", StartRegister, pConstantData, BoolCount)
        return D3D_OK

    def GetPixelShaderConstantB(self, StartRegister, BoolCount):
        self._check_alive()
        return self._shaders.get_b("ps", "GetPixelShaderConstantB", StartRegister, BoolCount)

    def _check_shader_draw(self, pixel=True):
        """A draw with a shader bound: the mode must suit the vertex shader (and the backend
        must run shaders: both devices do). ``pixel=False``: ProcessVertices, which runs no
        pixel shader."""
        sh = self._shaders
        decl = self._decl
        # a declaration with POSITIONT bypasses the vertex shader (Wine wined3d use_vs())
        uses_vs = sh.vs is not None and not (decl is not None and decl.pretransformed)
        uses_ps = pixel and sh.ps is not None
        if uses_vs:
            sh.check_draw()
        if (uses_vs or uses_ps) and self._backend is not None and not getattr(self._backend, "runs_shaders", False):
            raise invalid_call("a %s shader is bound, and the %s does not run shaders yet: bind None for "
                               "fixed function" % ("vertex" if uses_vs else "pixel",
                                                   "reference device" if self._backend is not None
                                                   else "C device (D3DDEVTYPE_HAL)"))

    # ---------------------------------------------------------------- textures and samplers
    # (the objects: d3d9emu/texture.py; the sampler table: d3d9emu/samplers.py)
    def CreateTexture(self, Width, Height, Levels, Usage, Format, Pool, pSharedHandle=None):
        """-> IDirect3DTexture9 (Levels 0: the whole chain down to 1x1)."""
        self._check_alive()
        from .texture import IDirect3DTexture9
        return IDirect3DTexture9(self, Width, Height, Levels, Usage, Format, Pool)

    def CreateCubeTexture(self, EdgeLength, Levels, Usage, Format, Pool, pSharedHandle=None):
        """-> IDirect3DCubeTexture9 of six EdgeLength x EdgeLength faces."""
        self._check_alive()
        from .texture import IDirect3DCubeTexture9
        return IDirect3DCubeTexture9(self, EdgeLength, Levels, Usage, Format, Pool)

    def UpdateTexture(self, pSourceTexture, pDestinationTexture):
        self._check_alive()
        from .texture import update_texture
        return update_texture(pSourceTexture, pDestinationTexture)

    def SetTexture(self, Stage, pTexture):
        """Bind a texture to sampler Stage (0..15, D3DDMAPSAMPLER, D3DVERTEXTEXTURESAMPLER0..3);
        None unbinds. Binding does not add a reference (Wine device.c test_refcount)."""
        self._check_alive()
        self._samplers.set_texture(Stage, pTexture)
        return D3D_OK

    def GetTexture(self, Stage):
        """The texture bound to sampler Stage, with a reference added, or None."""
        self._check_alive()
        return self._samplers.get_texture(Stage)

    def SetSamplerState(self, Sampler, Type, Value):
        self._check_alive()
        self._samplers.set_state(Sampler, Type, Value)
        return D3D_OK

    def GetSamplerState(self, Sampler, Type):
        self._check_alive()
        return self._samplers.get_state(Sampler, Type)

    def SetTextureStageState(self, Stage, Type, Value):
        """A D3DTSS_* state of texture stage Stage (0..7); d3d9emu/texstages.py."""
        self._check_alive()
        self._stages.set_state(Stage, Type, Value)
        return D3D_OK

    def GetTextureStageState(self, Stage, Type):
        self._check_alive()
        return self._stages.get_state(Stage, Type)

    # ---------------------------------------------------------------- state blocks, windows
    # (book 2's framework helper; the state-block registry is d3d9emu/stateblock.py)
    def CreateStateBlock(self, Type):
        """-> IDirect3DStateBlock9 holding the D3DSBT_ALL, PIXELSTATE or VERTEXSTATE states,
        captured now."""
        self._check_alive()
        if getattr(self, "_sb_recording", None) is not None:
            # Wine d3d8/d3d9 device CreateStateBlock; DXVK likewise
            raise invalid_call("CreateStateBlock while recording a state block")
        from .stateblock import create_state_block
        return create_state_block(self, Type)

    def BeginStateBlock(self):
        """Record the state setters called until EndStateBlock (they are not applied)."""
        self._check_alive()
        from .stateblock import begin_recording
        return begin_recording(self)

    def EndStateBlock(self):
        """-> the IDirect3DStateBlock9 holding the states set since BeginStateBlock."""
        self._check_alive()
        from .stateblock import end_recording
        return end_recording(self)

    def _zero_size_from_window(self, pp):
        """A zero back-buffer width or height takes the device window's client size (D3D9
        writes it back into the present parameters); headless without a window: 640x480."""
        from .window import client_size
        size = client_size(pp.hDeviceWindow) or client_size(self._hwnd) or (HEADLESS_WIDTH, HEADLESS_HEIGHT)
        if pp.BackBufferWidth == 0:
            pp.BackBufferWidth = size[0]
        if pp.BackBufferHeight == 0:
            pp.BackBufferHeight = size[1]


def _pack_colors(c):
    """float rgba in [0, 1] -> D3DCOLOR DWORDs, rounded to nearest."""
    q = np.floor(np.clip(np.nan_to_num(c), 0.0, 1.0) * 255.0 + 0.5).astype(np.uint32)
    return (q[:, 3] << 24) | (q[:, 0] << 16) | (q[:, 1] << 8) | q[:, 2]


def _decl_size(e):
    return lib.d3d9emu_decltype_size(e.Type)


def _decl_end():
    return D3DDECL_END()


# ---------------------------------------------------------------- one device, several threads
# D3D9 serialises the calls of a D3DCREATE_MULTITHREADED device; without the flag, calls from
# several threads are the program's bug, which must still not corrupt memory or hang: cffi
# releases the GIL inside every C call, so two threads could otherwise be in one context's C
# at once (two worker pools, scratch freed under the other thread) or commit halves of a
# binding each. So the draws, Clear, the bindings C reads and every call into C hold the
# device's re-entrant lock inside their bodies (once per draw, about 0.1 us), and the other
# setters commit with one store (a memmove, a dict item) that another thread sees whole. A
# D3DCREATE_MULTITHREADED device holds the lock in every call besides (the wrapper below
# costs about 1 us a call on the development machine, which D3D9's docs warn of too).
_LOCKED_PRIVATE = ("_finish_draws", "_bind_geometry", "_draw_index_array", "_snapshot", "_resource_released", "_update_active_lights",
                   "_check_shader_draw")


def _locked(fn):
    @functools.wraps(fn)
    def call(self, *args, **kwargs):
        with self._lock:
            return fn(self, *args, **kwargs)
    call._d3d9emu_locked = True
    return call


def _serialise(cls):
    for name, value in list(vars(cls).items()):
        if isinstance(value, property):
            setattr(cls, name, property(_locked(value.fget) if value.fget else None,
                                        _locked(value.fset) if value.fset else None, None, value.__doc__))
        elif callable(value) and not isinstance(value, (staticmethod, classmethod, type)) and (
                not name.startswith("_") or name in _LOCKED_PRIVATE):
            setattr(cls, name, _locked(value))
    for name in ("AddRef", "Release", "QueryInterface"):       # the reference count, too
        setattr(cls, name, _locked(getattr(Unknown, name)))
    return cls


class _MultithreadedDevice(IDirect3DDevice9):
    """A device created with D3DCREATE_MULTITHREADED: every call holds the device lock, as the
    D3D9 runtime serialises such a device's calls ("can degrade performance", the
    D3DCREATE docs). Without the flag only what memory safety needs is atomic: the draws,
    Clear, the bindings C reads (streams, declaration, targets) and the calls into C."""


_serialise(_MultithreadedDevice)
