"""d3d9emu against Mesa's software rasterizers, in one run on one machine (not a test).

The scenes of bench/run.py (point_light, fill, tiny_tris, color_cube; 800x600) are drawn by

    d3d9emu-1t    d3d9emu's HAL device, dev.set_threads(1)
    d3d9emu-2t    d3d9emu's HAL device, dev.set_threads(2)
    llvmpipe-1t   Mesa llvmpipe through OSMesa, LP_NUM_THREADS=0 (rasterizes in the calling thread)
    llvmpipe      Mesa llvmpipe, its default threads (one per core)
    softpipe      Mesa softpipe (the reference gallium driver)

The GL side is fixed-function OpenGL through PyOpenGL + OSMesa: the same vertices and indices in
VBOs drawn with glDrawElements/glDrawArrays, glLight/glMaterial for the point light, the D3D
matrices loaded as they are (a row-vector D3D matrix is the column-major GL matrix) followed by
a clip-space fix-up (d3d_fix: D3D's z in [0, 1] to GL's [-1, 1], half a pixel of offset since
D3D9 samples at integer pixel centres, y mirrored so the frame comes back top-down and D3D's
clockwise front faces become GL's counter-clockwise ones), and an orthographic matrix with the
same conventions for the pretransformed (XYZRHW) scenes. The GL frames agree with d3d9emu's to
within rounding (the check lines). A frame is glClear + draws + glFinish + glReadPixels (BGRA)
into a fresh numpy array, as a d3d9emu frame is Clear + draws + EndScene + a copy of the back
buffer (bench/scenes.py, whose scene functions measure the d3d9emu side unchanged).

Each renderer and scene runs in its own subprocess (GALLIUM_DRIVER must be set before libOSMesa
loads); for each scene the renderers run one after the other, so the ratios of a scene compare
measurements taken seconds apart. Output: one JSON line per scene and renderer (medians over
repeats; slow renderers get fewer repeats, at least 3, within --budget seconds), then per scene
the d3d9emu/peer ratios of the frame times (< 1: d3d9emu is faster) and a check line comparing
each peer's frame with d3d9emu-1t's (and d3d9emu-2t's with d3d9emu-1t's, which must be
identical). --paired runs d3d9emu and one peer in one process instead, frames alternating, so
both see the same background load (steadier ratios on a shared machine). Without PyOpenGL or
libOSMesa it prints one line saying so and exits 0. bench/PEERS.md has results and caveats.

    python bench/peers.py                          # every scene, every renderer
    python bench/peers.py point_light --renderers d3d9emu-1t,llvmpipe-1t
    python bench/peers.py --paired --table         # paired ratios and a markdown table
    python bench/peers.py --png /tmp/peers         # also each renderer's last frame as a PNG

Install the peers (Debian 12 / Mesa 22.3): apt-get install -y libosmesa6; pip install PyOpenGL.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
# A script's sys.path starts with its own folder, not the working directory: put this tree first
# so that its d3d9emu is measured, not whichever one is installed.
sys.path.insert(0, HERE)
from common import checkout_paths  # noqa: E402
if sys.path[:1] != [ROOT]:
    sys.path[:0] = checkout_paths(ROOT)     # (when built here; else the installed package)

W, H = 800, 600
SCENES = ["point_light", "fill", "tiny_tris", "color_cube"]
RENDERERS = {
    "d3d9emu-1t": {"kind": "d3d9emu", "threads": 1},
    "d3d9emu-2t": {"kind": "d3d9emu", "threads": 2},
    "llvmpipe-1t": {"kind": "gl", "env": {"GALLIUM_DRIVER": "llvmpipe", "LP_NUM_THREADS": "0"}},
    "llvmpipe": {"kind": "gl", "env": {"GALLIUM_DRIVER": "llvmpipe"}},
    "softpipe": {"kind": "gl", "env": {"GALLIUM_DRIVER": "softpipe"}},
}
BASELINE = "d3d9emu-1t"


def median_ms(xs):
    return round(statistics.median(xs) * 1e3, 3)


def time_frames(frame, repeats, budget, warmup=2):
    """Medians of the frame's phases ({name: seconds}, as frame() returns them); the first
    warm-up frame sets how many repeats fit in the budget (at least 3, at most repeats)."""
    t0 = time.perf_counter()
    frame()
    first = time.perf_counter() - t0
    for _ in range(warmup - 1):
        frame()
    n = max(3, min(repeats, int(budget / max(first, 1e-6))))
    phases = {}
    totals = []
    for _ in range(n):
        t0 = time.perf_counter()
        parts = frame()
        totals.append(time.perf_counter() - t0)
        for k, v in (parts or {}).items():
            phases.setdefault(k, []).append(v)
    out = {"frame_ms": median_ms(totals), "repeats": n}
    for k, v in phases.items():
        out[k + "_ms"] = median_ms(v)
    return out


# ================================================================ d3d9emu worker
def d3d9emu_worker(scene, threads, repeats, frame_out):
    import scenes                                    # bench/scenes.py: the scenes, unchanged
    import d3d9emu
    devices, frames = [], []
    make_device, readback = scenes.make_device, scenes.readback

    def make_device_threads(*a, **k):
        dev = make_device(*a, **k)
        dev.set_threads(threads)
        devices.append(dev)
        return dev

    def readback_keep(dev):
        px = readback(dev)
        frames[:] = [px]                             # keeps a reference; no extra work
        return px
    scenes.make_device, scenes.readback = make_device_threads, readback_keep
    res = scenes.SCENES[scene](repeats)
    res = {"scene": scene, "renderer": "d3d9emu-%dt" % threads, **{k: v for k, v in res.items()
                                                                  if k != "scene"}}
    res["repeats"] = repeats
    res["threaded_draws"] = devices[0].stats["threaded_draws"] if devices else None
    res["module"] = os.path.dirname(d3d9emu.__file__)
    if frame_out and frames:
        import numpy as np
        np.save(frame_out, np.ascontiguousarray(frames[0][:, :, :3]))   # RGBA -> RGB
    return res


# ================================================================ GL worker
class GL:
    """PyOpenGL on OSMesa: a context with a 24-bit depth and 8-bit stencil buffer (as D24S8)
    and the raw entry points for the per-frame calls (pointers, no array conversion)."""

    def __init__(self):
        os.environ.setdefault("PYOPENGL_PLATFORM", "osmesa")
        import OpenGL
        OpenGL.ERROR_CHECKING = False
        OpenGL.ERROR_LOGGING = False
        import numpy as np
        from OpenGL import GL as gl
        from OpenGL import osmesa
        self.gl, self.np = gl, np
        from OpenGL.error import NullFunctionError
        try:
            self.ctx = osmesa.OSMesaCreateContextExt(osmesa.OSMESA_BGRA, 24, 8, 0, None)
        except NullFunctionError:
            raise RuntimeError("libOSMesa could not be loaded") from None
        if not self.ctx:
            raise RuntimeError("OSMesaCreateContextExt failed")
        self.buf = np.zeros((H, W, 4), np.uint8)
        if not osmesa.OSMesaMakeCurrent(self.ctx, self.buf, gl.GL_UNSIGNED_BYTE, W, H):
            raise RuntimeError("OSMesaMakeCurrent failed")
        self.renderer = gl.glGetString(gl.GL_RENDERER).decode()
        self.version = gl.glGetString(gl.GL_VERSION).decode()
        from OpenGL.raw.GL.VERSION import GL_1_0, GL_1_1, GL_1_5
        self.r10, self.r11, self.r15 = GL_1_0, GL_1_1, GL_1_5

    @staticmethod
    def fptr(a):
        """A float32 array as a ctypes float pointer (the raw entry points take it as is)."""
        import ctypes
        return a.ctypes.data_as(ctypes.POINTER(ctypes.c_float))

    @staticmethod
    def off(n):
        """A buffer offset or address as a void pointer."""
        import ctypes
        return ctypes.c_void_p(n)

    def buffer(self, target, array):
        gl = self.gl
        b = gl.glGenBuffers(1)
        gl.glBindBuffer(target, b)
        gl.glBufferData(target, array.nbytes, array, gl.GL_STATIC_DRAW)
        return b

    def common_state(self, depth_func):
        gl = self.gl
        gl.glViewport(0, 0, W, H)
        gl.glDisable(gl.GL_DITHER)
        gl.glEnable(gl.GL_DEPTH_TEST)
        gl.glDepthFunc(depth_func)
        gl.glClearDepth(1.0)
        gl.glEnable(gl.GL_CULL_FACE)
        gl.glCullFace(gl.GL_BACK)
        gl.glFrontFace(gl.GL_CCW)         # D3D's clockwise front faces, mirrored (d3d_fix)
        gl.glShadeModel(gl.GL_SMOOTH)
        gl.glDisable(gl.GL_LIGHTING)

    def load_matrix(self, mode, m):
        self.gl.glMatrixMode(mode)
        self.gl.glLoadMatrixf(self.np.ascontiguousarray(m, self.np.float32))

    def read_frame(self):
        """glReadPixels into a fresh array: BGRA, rows top-down (d3d_fix), so the same bytes in
        the same order as d3d9emu's D3DFMT_X8R8G8B8 back buffer."""
        out = self.np.empty((H, W, 4), self.np.uint8)
        self.r10.glReadPixels(0, 0, W, H, self.gl.GL_BGRA, self.gl.GL_UNSIGNED_BYTE, self.off(out.ctypes.data))
        return out


def d3d_fix(np):
    """Row-vector clip-space fix-up applied after a D3D projection, so that GL's window
    coordinates and depths equal D3D9's: z' = 2z - w (D3D's z in [0, 1]), x and y moved by half
    a pixel (D3D9 samples at integer pixel centres, GL at half-integers), and y mirrored: GL row
    k (counted from the bottom, row k in memory) is D3D's row k (counted from the top), so the
    frame comes back top-down like D3D's, and Mesa's fill convention (inclusive on the edge of
    smaller y) becomes D3D9's top-left rule. The mirror turns D3D's clockwise front faces into
    GL's counter-clockwise ones: glFrontFace(GL_CCW), glCullFace(GL_BACK)."""
    f = np.eye(4, dtype=np.float64)
    f[1, 1] = -1.0
    f[2, 2] = 2.0
    f[3, 2] = -1.0
    f[3, 0] = 1.0 / W
    f[3, 1] = 1.0 / H
    return f


def screen_ortho(np):
    """Row-vector matrix taking D3D screen coordinates (XYZRHW, rhw 1) to GL clip space with
    the conventions of d3d_fix: GL window x = x + 0.5, y = y + 0.5, z = z."""
    m = np.zeros((4, 4), np.float64)           # column-vector form first
    m[0, 0], m[0, 3] = 2.0 / W, 1.0 / W - 1.0
    m[1, 1], m[1, 3] = 2.0 / H, 1.0 / H - 1.0
    m[2, 2], m[2, 3] = 2.0, -1.0
    m[3, 3] = 1.0
    return m.T


def d3dcolor_rgba(c):
    return [((c >> 16) & 255) / 255.0, ((c >> 8) & 255) / 255.0, (c & 255) / 255.0,
            ((c >> 24) & 255) / 255.0]


def gl_point_light(g):
    """scenes.build_point_light_scene in fixed-function GL."""
    np, gl, r10, r11 = g.np, g.gl, g.r10, g.r11
    from d3d9emu import (D3DX_PI, D3DXMatrixIdentity, D3DXMatrixLookAtLH, D3DXMatrixPerspectiveFovLH,
                         D3DXMatrixRotationX, D3DXMatrixTranslation, D3DXVECTOR3)
    from d3d9emu.d3dx import shapes
    n, span = 100, 100.0
    xs = np.linspace(-span / 2, span / 2, n, dtype=np.float32)
    gx, gz = np.meshgrid(xs, xs[::-1])
    verts = np.zeros((n * n, 6), np.float32)
    verts[:, 0], verts[:, 2], verts[:, 4] = gx.ravel(), gz.ravel(), 1.0
    i, j = np.meshgrid(np.arange(n - 1), np.arange(n - 1), indexing="ij")
    a, b = i * n + j, i * n + j + 1
    c, d = a + n, b + n
    idx = np.stack([a, b, c, c, b, d], -1).reshape(-1).astype(np.uint16)
    meshes = [(verts, idx), shapes.cylinder(1, 1, 6, 20, 20), shapes.sphere(1, 20, 20)]
    bufs = []
    for v, f in meshes:
        v = np.ascontiguousarray(v, np.float32)
        f = np.ascontiguousarray(f, np.uint16).reshape(-1)
        bufs.append((g.buffer(gl.GL_ARRAY_BUFFER, v), g.buffer(gl.GL_ELEMENT_ARRAY_BUFFER, f), f.size))

    view = D3DXMatrixLookAtLH(None, D3DXVECTOR3(0, 40, -40), D3DXVECTOR3(0, 0, 0),
                              D3DXVECTOR3(0, 1, 0)).numpy().astype(np.float64)
    proj = D3DXMatrixPerspectiveFovLH(None, D3DX_PI / 4, 800 / 600, 1, 1000).numpy().astype(np.float64)
    rot = D3DXMatrixRotationX(None, D3DX_PI * 0.5)
    cyl_worlds = [rot * D3DXMatrixTranslation(None, x, 3, z) for x in (-10, 10) for z in range(-20, 21, 10)]
    sph_worlds = [D3DXMatrixTranslation(None, x, 7, z) for x in (-10, 10) for z in range(-20, 21, 10)]

    def mv(w):
        return np.ascontiguousarray(w.numpy().astype(np.float64) @ view, np.float32)
    grid_mv = [mv(D3DXMatrixIdentity(None))]
    cyl_mv, sph_mv = [mv(w) for w in cyl_worlds], [mv(w) for w in sph_worlds]
    keep = [grid_mv, cyl_mv, sph_mv]                       # the arrays behind the pointers
    grid_mv, cyl_mv, sph_mv = ([g.fptr(m) for m in ms] for ms in keep)

    g.common_state(gl.GL_LEQUAL)                           # D3DRS_ZFUNC default LESSEQUAL
    gl.glClearColor(1, 1, 1, 1)
    g.load_matrix(gl.GL_PROJECTION, proj @ d3d_fix(np))
    g.load_matrix(gl.GL_MODELVIEW, view)
    gl.glEnable(gl.GL_LIGHTING)
    gl.glEnable(gl.GL_LIGHT0)
    gl.glLightModelfv(gl.GL_LIGHT_MODEL_AMBIENT, (0, 0, 0, 1))   # D3DRS_AMBIENT 0
    gl.glLightModeli(gl.GL_LIGHT_MODEL_LOCAL_VIEWER, gl.GL_TRUE)  # D3DRS_LOCALVIEWER TRUE
    gl.glLightfv(gl.GL_LIGHT0, gl.GL_POSITION, (0, 10, 0, 1))   # eye space, through the view
    gl.glLightfv(gl.GL_LIGHT0, gl.GL_AMBIENT, (0.4, 0.4, 0.4, 1))
    gl.glLightfv(gl.GL_LIGHT0, gl.GL_DIFFUSE, (1, 1, 1, 1))
    gl.glLightfv(gl.GL_LIGHT0, gl.GL_SPECULAR, (0.6, 0.6, 0.6, 1))
    gl.glLightf(gl.GL_LIGHT0, gl.GL_CONSTANT_ATTENUATION, 0)
    gl.glLightf(gl.GL_LIGHT0, gl.GL_LINEAR_ATTENUATION, 0.1)
    gl.glLightf(gl.GL_LIGHT0, gl.GL_QUADRATIC_ATTENUATION, 0)
    gl.glEnableClientState(gl.GL_VERTEX_ARRAY)
    gl.glEnableClientState(gl.GL_NORMAL_ARRAY)

    def material(rgb):
        amb = np.array([*rgb, 1], np.float32)
        return [(gl.GL_AMBIENT, g.fptr(amb)), (gl.GL_DIFFUSE, g.fptr(amb.copy())),
                (gl.GL_SPECULAR, g.fptr(np.ones(4, np.float32))),
                (gl.GL_EMISSION, g.fptr(np.array([0, 0, 0, 1], np.float32)))]
    mats = [material((0, 0, 1)), material((1, 0, 0)), material((0, 1, 0))]
    draws = list(zip(bufs, mats, [grid_mv, cyl_mv, sph_mv]))
    FB, SH = gl.GL_FRONT_AND_BACK, gl.GL_SHININESS
    ABUF, EBUF = gl.GL_ARRAY_BUFFER, gl.GL_ELEMENT_ARRAY_BUFFER
    TRI, U16, FLOAT = gl.GL_TRIANGLES, gl.GL_UNSIGNED_SHORT, gl.GL_FLOAT
    clear_bits = gl.GL_COLOR_BUFFER_BIT | gl.GL_DEPTH_BUFFER_BIT
    glBindBuffer = g.r15.glBindBuffer
    NULL, AT12 = g.off(0), g.off(12)

    def draw():
        r10.glClear(clear_bits)
        for (vb, ib, count), mat, mvs in draws:
            for pname, value in mat:
                r10.glMaterialfv(FB, pname, value)
            r10.glMaterialf(FB, SH, 16.0)
            glBindBuffer(ABUF, vb)
            glBindBuffer(EBUF, ib)
            r11.glVertexPointer(3, FLOAT, 24, NULL)
            r11.glNormalPointer(FLOAT, 24, AT12)
            for m in mvs:
                r10.glLoadMatrixf(m)
                r11.glDrawElements(TRI, count, U16, NULL)
    draw.keep = keep
    return draw


def gl_screen_arrays(g, v, depth_func):
    """The state of the pretransformed scenes: SCREEN_VERTEX data v in a static VBO, pixel
    coordinates through screen_ortho, D3DCOLOR bytes as GL_BGRA colours."""
    np, gl, r11 = g.np, g.gl, g.r11
    g.buffer(gl.GL_ARRAY_BUFFER, v.ravel())
    g.common_state(depth_func)
    gl.glClearColor(0, 0, 0, 0)
    g.load_matrix(gl.GL_PROJECTION, screen_ortho(np))
    g.load_matrix(gl.GL_MODELVIEW, np.eye(4))
    gl.glEnableClientState(gl.GL_VERTEX_ARRAY)
    gl.glEnableClientState(gl.GL_COLOR_ARRAY)
    r11.glVertexPointer(4, gl.GL_FLOAT, v.dtype.itemsize, g.off(0))
    r11.glColorPointer(gl.GL_BGRA, gl.GL_UNSIGNED_BYTE, v.dtype.itemsize, g.off(16))
    return gl.GL_COLOR_BUFFER_BIT | gl.GL_DEPTH_BUFFER_BIT


def gl_fill(g):
    """scenes.scene_fill's quads (scenes.fill_quads)."""
    import scenes
    gl, r10, r11 = g.gl, g.r10, g.r11
    clear_bits = gl_screen_arrays(g, scenes.fill_quads(W, H), gl.GL_LESS)   # scene_fill sets D3DCMP_LESS
    STRIP = gl.GL_TRIANGLE_STRIP

    def draw():
        r10.glClear(clear_bits)
        for k in range(10):
            r11.glDrawArrays(STRIP, 4 * k, 4)
    return draw


def gl_tiny_tris(g):
    """scenes.scene_tiny_tris' triangles (scenes.tiny_tris_vertices)."""
    import scenes
    gl, r10, r11 = g.gl, g.r10, g.r11
    v = scenes.tiny_tris_vertices(W, H)
    clear_bits = gl_screen_arrays(g, v, gl.GL_LEQUAL)
    TRI, count = gl.GL_TRIANGLES, len(v)

    def draw():
        r10.glClear(clear_bits)
        r11.glDrawArrays(TRI, 0, count)
    return draw


def gl_color_cube(g):
    """samples/color_cube.py's vertex and index buffers and matrices, read back from a d3d9emu
    device after the sample's own Setup(), drawn in GL."""
    np, gl, r10, r11 = g.np, g.gl, g.r10, g.r11
    import scenes
    import color_cube as s
    s.Device = scenes.make_device(s.Width, s.Height)
    s.Setup()
    s.buildViewMtx()
    verts = np.array(s.mVB.Lock(0, 0, 0), np.uint8).copy()
    s.mVB.Unlock()
    idx = np.array(s.mIB.Lock(0, 0, 0), np.uint16).copy()
    s.mIB.Unlock()
    view = s.mView.numpy().astype(np.float64)
    proj = s.mProj.numpy().astype(np.float64)
    g.buffer(gl.GL_ARRAY_BUFFER, verts)
    g.buffer(gl.GL_ELEMENT_ARRAY_BUFFER, idx)
    g.common_state(gl.GL_LEQUAL)
    gl.glClearColor(*d3dcolor_rgba(0xffeeeeee))
    g.load_matrix(gl.GL_PROJECTION, proj @ d3d_fix(np))
    g.load_matrix(gl.GL_MODELVIEW, view)
    gl.glEnableClientState(gl.GL_VERTEX_ARRAY)
    gl.glEnableClientState(gl.GL_COLOR_ARRAY)
    r11.glVertexPointer(3, gl.GL_FLOAT, 16, g.off(0))
    r11.glColorPointer(gl.GL_BGRA, gl.GL_UNSIGNED_BYTE, 16, g.off(12))
    clear_bits = gl.GL_COLOR_BUFFER_BIT | gl.GL_DEPTH_BUFFER_BIT
    TRI, U16, count = gl.GL_TRIANGLES, gl.GL_UNSIGNED_SHORT, idx.size
    view32 = np.ascontiguousarray(view, np.float32)
    view_p, NULL = g.fptr(view32), g.off(0)

    def draw():
        r10.glClear(clear_bits)
        r10.glLoadMatrixf(view_p)                  # Display() sets the view every frame
        r11.glDrawElements(TRI, count, U16, NULL)
    draw.keep = view32
    return draw


GL_SCENES = {"point_light": gl_point_light, "fill": gl_fill, "tiny_tris": gl_tiny_tris,
             "color_cube": gl_color_cube}


def gl_worker(name, scene, repeats, budget, frame_out):
    g = GL()
    draw = GL_SCENES[scene](g)
    finish = g.r10.glFinish
    pc = time.perf_counter
    last = []

    def frame():
        t0 = pc()
        draw()
        t1 = pc()
        finish()
        t2 = pc()
        last[:] = [g.read_frame()]
        t3 = pc()
        return {"submit": t1 - t0, "finish": t2 - t1, "readback": t3 - t2}
    res = {"scene": scene, "renderer": name}
    res.update(time_frames(frame, repeats, budget))
    t = res["frame_ms"] / 1e3
    if scene == "fill":
        res["mpix_per_s"] = round(10 * W * H / t / 1e6, 1)
    elif scene == "tiny_tris":
        res["mtri_per_s"] = round(100_000 / t / 1e6, 2)
    # One more, untimed frame counting the samples that pass the depth test.
    gl = g.gl
    q = int(g.np.ravel(gl.glGenQueries(1))[0])
    gl.glBeginQuery(gl.GL_SAMPLES_PASSED, q)
    draw()
    gl.glEndQuery(gl.GL_SAMPLES_PASSED)
    res["samples_passed"] = int(gl.glGetQueryObjectuiv(q, gl.GL_QUERY_RESULT))
    g.r10.glFinish()
    res["gl_renderer"] = g.renderer
    res["lp_num_threads"] = os.environ.get("LP_NUM_THREADS")
    if frame_out and last:
        np = g.np
        np.save(frame_out, last[0][:, :, [2, 1, 0]])
    return res


def paired_worker(peer, scene, threads, repeats, budget):
    """d3d9emu (bench/scenes.py's frame for the scene, on a device with the given threads) and
    the peer in one process, frames alternating (d3d9emu first on even pairs, the peer first on
    odd ones), so both see the same background load; medians of each and of the pair ratios."""
    import run
    g = GL()
    draw = GL_SCENES[scene](g)          # first: gl_color_cube borrows the sample's module
    finish = g.r10.glFinish

    def gl_frame():
        draw()
        finish()
        g.read_frame()
    from common import WARMUP, capture_frame
    emu_frame = capture_frame(run, scene, threads)
    pc = time.perf_counter
    t0 = pc()
    for _ in range(WARMUP):
        emu_frame()
        gl_frame()
    pair = (pc() - t0) / WARMUP
    n = max(3, min(repeats, int(budget / max(pair, 1e-6))))
    te, tp = [], []
    for i in range(n):
        for f in ((emu_frame, gl_frame) if i % 2 == 0 else (gl_frame, emu_frame)):
            t0 = pc()
            f()
            (te if f is emu_frame else tp).append(pc() - t0)
    return {"scene": scene, "paired": "d3d9emu-%dt/%s" % (threads, peer), "d3d9emu_ms": median_ms(te),
            "peer_ms": median_ms(tp), "ratio": round(statistics.median(te) / statistics.median(tp), 3),
            "median_pair_ratio": round(statistics.median(a / b for a, b in zip(te, tp)), 3),
            "pairs": n, "gl_renderer": g.renderer}


def probe(name):
    """Can this peer make an OSMesa context with the driver asked for?"""
    try:
        g = GL()
    except Exception as e:  # ImportError (no PyOpenGL / libOSMesa), context failures
        return {"renderer": name, "skipped": "%s: %s" % (type(e).__name__, str(e).splitlines()[0] if str(e) else "")}
    want = RENDERERS[name]["env"]["GALLIUM_DRIVER"]
    if want not in g.renderer:
        return {"renderer": name, "skipped": "OSMesa gave %r, not %s" % (g.renderer, want)}
    return {"renderer": name, "gl_renderer": g.renderer, "gl_version": g.version}


# ================================================================ parent
def child_env(name):
    env = dict(os.environ)
    env.setdefault("OPENBLAS_NUM_THREADS", "1")
    env.pop("D3D9EMU_THREADS", None)
    env.pop("LP_NUM_THREADS", None)
    env["PYTHONPATH"] = os.pathsep.join([ROOT] + [p for p in [env.get("PYTHONPATH")] if p])
    spec = RENDERERS[name]
    if spec["kind"] == "gl":
        env["PYOPENGL_PLATFORM"] = "osmesa"
        env.update(spec["env"])
    return env


def run_child(name, args):
    cmd = [sys.executable, os.path.abspath(__file__), "--worker", name] + args
    p = subprocess.run(cmd, env=child_env(name), cwd=ROOT, capture_output=True, text=True)
    lines = [ln for ln in p.stdout.splitlines() if ln.startswith("{")]
    if p.returncode or not lines:
        tail = (p.stderr.strip().splitlines() or ["no output"])[-1]
        return {"renderer": name, "error": "exit %d: %s" % (p.returncode, tail)}
    return json.loads(lines[-1])


CLEAR_RGB = {"point_light": (255, 255, 255), "fill": (0, 0, 0), "tiny_tris": (0, 0, 0),
             "color_cube": (238, 238, 238)}


def compare(scene, a, b):
    """Coverage (pixels not of the clear colour) and differences of two (H, W, 3) frames."""
    import numpy as np
    bg = np.array(CLEAR_RGB[scene], np.uint8)
    d = np.abs(a.astype(np.int16) - b.astype(np.int16)).max(-1)
    return {"coverage_pct": [round(float(np.any(f != bg, -1).mean() * 100), 2) for f in (a, b)],
            "mean_abs_diff": round(float(np.abs(a.astype(np.int16) - b.astype(np.int16)).mean()), 2),
            "pixels_off_by_gt16_pct": round(float((d > 16).mean() * 100), 2),
            "identical": bool((d == 0).all())}


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("scenes", nargs="*", default=SCENES, metavar="SCENE", help=", ".join(SCENES))
    p.add_argument("--renderers", default=",".join(RENDERERS),
                   help="comma-separated, from " + ", ".join(RENDERERS))
    p.add_argument("--repeats", type=int, default=15, help="timed frames per scene (15)")
    p.add_argument("--budget", type=float, default=5.0,
                   help="seconds of timed frames a peer may take per scene; fewer repeats then (5)")
    p.add_argument("--png", metavar="DIR", help="save each renderer's last frame as DIR/SCENE-RENDERER.png")
    p.add_argument("--table", action="store_true", help="print a markdown table of each run at its end")
    p.add_argument("--rounds", type=int, default=1, help="run the whole comparison this many times (1)")
    p.add_argument("--paired", action="store_true",
                   help="instead: d3d9emu and each peer in one process, frames alternating")
    p.add_argument("--worker", help=argparse.SUPPRESS)
    p.add_argument("--threads", type=int, default=1, help=argparse.SUPPRESS)
    p.add_argument("--scene", help=argparse.SUPPRESS)
    p.add_argument("--frame-out", help=argparse.SUPPRESS)
    p.add_argument("--probe", action="store_true", help=argparse.SUPPRESS)
    args = p.parse_args(argv)

    if args.worker:                                   # in a child process
        spec = RENDERERS[args.worker]
        if args.probe:
            res = probe(args.worker)
        elif args.paired:
            res = paired_worker(args.worker, args.scene, args.threads, args.repeats, args.budget)
        elif spec["kind"] == "d3d9emu":
            res = d3d9emu_worker(args.scene, spec["threads"], args.repeats, args.frame_out)
        else:
            res = gl_worker(args.worker, args.scene, args.repeats, args.budget, args.frame_out)
        print(json.dumps(res), flush=True)
        return 0

    for s in args.scenes:
        if s not in SCENES:
            p.error("unknown scene %r (%s)" % (s, ", ".join(SCENES)))
    names = [n.strip() for n in args.renderers.split(",") if n.strip()]
    for n in names:
        if n not in RENDERERS:
            p.error("unknown renderer %r" % n)
    peers = [n for n in names if RENDERERS[n]["kind"] == "gl"]
    probes = [run_child(n, ["--probe"]) for n in peers]
    ok = [r["renderer"] for r in probes if "gl_renderer" in r]
    if peers and not ok:
        why = probes[0].get("skipped") or probes[0].get("error")
        print("peers.py: skipped, no Mesa peer (%s); install them with apt-get install -y libosmesa6 "
              "and pip install PyOpenGL" % why, flush=True)
        return 0
    for r in probes:
        print(json.dumps(r if "gl_renderer" in r else
                         {"renderer": r["renderer"], "skipped": r.get("skipped") or r.get("error")}), flush=True)
    names = [n for n in names if RENDERERS[n]["kind"] == "d3d9emu" or n in ok]

    if args.png:
        os.makedirs(args.png, exist_ok=True)
    for k in range(1, args.rounds + 1):
        (paired_run if args.paired else one_run)(args, names, k)
    return 0


def paired_run(args, names, round_no):
    tag = {"round": round_no}
    print(json.dumps({**tag, "run": "start", "mode": "paired", "loadavg": [round(x, 2) for x in os.getloadavg()],
                      "cpus": os.cpu_count()}), flush=True)
    emus = [n for n in names if RENDERERS[n]["kind"] == "d3d9emu"]
    peers = [n for n in names if RENDERERS[n]["kind"] == "gl"]
    table = {}
    for scene in args.scenes:
        for d in emus:
            for q in peers:
                r = run_child(q, ["--paired", "--scene", scene, "--threads", str(RENDERERS[d]["threads"]),
                                  "--repeats", str(args.repeats), "--budget", str(args.budget)])
                r = {**tag, "scene": scene, **r}
                print(json.dumps(r), flush=True)
                if "ratio" in r:
                    table[(scene, d, q)] = r
    print(json.dumps({**tag, "run": "end", "loadavg": [round(x, 2) for x in os.getloadavg()]}), flush=True)
    if args.table and table:
        cols = [(d, q) for d in emus for q in peers]
        print("\nround %d, paired: d3d9emu ms / peer ms = ratio (medians of alternating frames)\n" % round_no)
        print("| scene | " + " | ".join("%s / %s" % c for c in cols) + " |")
        print("|---|" + "---:|" * len(cols))
        for s in args.scenes:
            cells = ["%.2f / %.2f = %.2f" % (table[(s,) + c]["d3d9emu_ms"], table[(s,) + c]["peer_ms"],
                                             table[(s,) + c]["ratio"]) if (s,) + c in table else "-"
                     for c in cols]
            print("| %s | " % s + " | ".join(cells) + " |", flush=True)


def one_run(args, names, round_no):
    """Every scene through every renderer; the ratios and checks of each scene."""
    import numpy as np
    tag = {"round": round_no}
    print(json.dumps({**tag, "run": "start", "loadavg": [round(x, 2) for x in os.getloadavg()],
                      "cpus": os.cpu_count()}), flush=True)
    tmp = tempfile.mkdtemp(prefix="peers-")
    table = {}
    for scene in args.scenes:
        results, frames = {}, {}
        for n in names:
            out = os.path.join(tmp, "%s-%s.npy" % (scene, n))
            r = run_child(n, ["--scene", scene, "--repeats", str(args.repeats), "--budget",
                              str(args.budget), "--frame-out", out])
            r = {**tag, "scene": scene, **r}
            print(json.dumps(r), flush=True)
            if "frame_ms" in r:
                results[n] = r
                table[(scene, n)] = r["frame_ms"]
            if os.path.exists(out):
                frames[n] = np.load(out)
                os.remove(out)
                if args.png:
                    try:
                        from PIL import Image
                        Image.fromarray(frames[n]).save(os.path.join(args.png, "%s-%s.png" % (scene, n)))
                    except ImportError:
                        pass
        for d in [n for n in results if RENDERERS[n]["kind"] == "d3d9emu"]:
            ratios = {peer: round(results[d]["frame_ms"] / results[peer]["frame_ms"], 3)
                      for peer in results if RENDERERS[peer]["kind"] == "gl"}
            if ratios:
                table[(scene, d + "/")] = ratios
                print(json.dumps({**tag, "scene": scene, "ratio": d + "/peer", **ratios}), flush=True)
        if BASELINE in frames:
            for n, f in frames.items():
                if n != BASELINE:
                    print(json.dumps({**tag, "scene": scene, "check": n + " vs " + BASELINE,
                                      **compare(scene, frames[BASELINE], f)}), flush=True)
    os.rmdir(tmp)
    print(json.dumps({**tag, "run": "end", "loadavg": [round(x, 2) for x in os.getloadavg()]}), flush=True)
    if args.table and table:
        cols = [n for n in names if any((s, n) in table for s in args.scenes)]
        peers = [n for n in cols if RENDERERS[n]["kind"] == "gl"]
        emus = [n for n in cols if RENDERERS[n]["kind"] == "d3d9emu"]
        ratio_cols = [(d, q) for d in emus for q in peers]
        print("\nround %d: frame times in ms (medians); d3d9emu/peer ratios (< 1: d3d9emu faster)\n" % round_no)
        print("| scene | " + " | ".join(cols) + "".join(" | %s / %s" % (d, q) for d, q in ratio_cols) + " |")
        print("|---|" + "---:|" * (len(cols) + len(ratio_cols)))
        for s in args.scenes:
            cells = ["%.2f" % table[(s, n)] if (s, n) in table else "-" for n in cols]
            cells += ["%.2f" % table[(s, d + "/")][q] if q in table.get((s, d + "/"), {}) else "-"
                      for d, q in ratio_cols]
            print("| %s | " % s + " | ".join(cells) + " |", flush=True)

if __name__ == "__main__":
    sys.exit(main())
