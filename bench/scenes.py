"""The benchmark scenes of bench/run.py (and bench/peers.py, bench/ab.py), one function each.

A scene function builds its device through ``make_device`` (``THREADS`` rasterizer threads),
times its frame with common.timed and reads frames back with ``readback``; bench/ab.py and
bench/peers.py replace those three names in this module to capture a scene's frame function.
A frame is Clear + draws + EndScene + the back buffer read into numpy (to_rgba).
"""
import os
import sys

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")   # numpy's BLAS threads spin on the other core
import numpy as np  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from common import checkout_paths  # noqa: E402
# this checkout's package (when built here) and samples first; else the installed package
sys.path[:0] = checkout_paths(os.path.dirname(HERE)) + [os.path.join(os.path.dirname(HERE), "samples")]

from d3d9emu import *  # noqa: E402,F401,F403
from d3d9emu._ffi import ffi as _ffi, lib as _lib  # noqa: E402  (draw_overhead's C-only loop)
from d3d9emu import testing  # noqa: E402

from common import WARMUP, batch_median, timed  # noqa: E402,F401

THREADS = 1      # the rasterizer threads of every scene's device (run.py sets it per run)


def make_device(width, height, devtype=None):
    """The benchmarks' device: an X8R8G8B8 back buffer with a D24S8 depth buffer, THREADS
    rasterizer threads."""
    return testing.make_device(width, height, D3DFMT_X8R8G8B8, devtype=devtype or D3DDEVTYPE_HAL,
                               threads=THREADS)


readback = testing.frame      # the frame as a user gets it: an (H, W, 4) RGBA copy of the back buffer


# ---------------------------------------------------------------- scene data
# (bench/peers.py draws the same arrays through GL)
SCREEN_VERTEX = np.dtype([("p", "<f4", 4), ("c", "<u4")])     # XYZRHW | DIFFUSE


def fill_quads(w, h):
    """fill's 10 full-screen quads as triangle strips, (10, 4) SCREEN_VERTEX, back to front."""
    q = np.zeros((10, 4), SCREEN_VERTEX)
    for k in range(10):
        z = 0.95 - 0.09 * k        # back to front: every quad passes the depth test
        q["p"][k] = [(0, 0, z, 1), (w, 0, z, 1), (0, h, z, 1), (w, h, z, 1)]
        q["c"][k] = [0xFFFF0000, 0xFF00FF00, 0xFF0000FF, 0xFFFFFFFF]
    return q


def tiny_tris_vertices(w, h, n=100_000):
    """tiny_tris' triangle list: n clockwise triangles of 10 px^2 at random places, depths and
    colours (seeded), 3 n SCREEN_VERTEX."""
    rng = np.random.default_rng(1)
    centre = rng.uniform([5, 5], [w - 5, h - 5], (n, 2))
    ang = rng.uniform(0, 2 * np.pi, n)
    # an equilateral-ish triangle of area 10 px^2: side s with s^2 sqrt(3)/4 = 10
    s = np.sqrt(40 / np.sqrt(3))
    pts = np.zeros((n, 3, 2))
    for k in range(3):
        a = ang + k * 2 * np.pi / 3     # increasing angle in y-down coordinates: clockwise
        pts[:, k, 0] = centre[:, 0] + s / np.sqrt(3) * np.cos(a)
        pts[:, k, 1] = centre[:, 1] + s / np.sqrt(3) * np.sin(a)
    v = np.zeros((n, 3), SCREEN_VERTEX)
    v["p"][..., :2] = pts
    v["p"][..., 2] = rng.uniform(0, 1, (n, 1))
    v["p"][..., 3] = 1.0
    v["c"] = rng.integers(0, 2**32, (n, 3), dtype=np.uint32) | 0xFF000000
    return v.ravel()


# ---------------------------------------------------------------- scenes
def scene_color_cube(repeats):
    import color_cube as s
    s.Device = make_device(s.Width, s.Height)
    s.Setup()

    def frame():
        s.Display(0.0)
        readback(s.Device)
    t = timed(frame, repeats)
    return {"scene": "color_cube", "size": "800x600", "frame_ms": round(t * 1e3, 3)}


def scene_fill(repeats):
    """10 full-screen quads, per-vertex colours, back to front, depth test LESS (4.8 M fragments)."""
    w, h = 800, 600
    dev = make_device(w, h)
    dev.SetRenderState(D3DRS_ZFUNC, D3DCMP_LESS)
    quads = fill_quads(w, h)
    dt = SCREEN_VERTEX
    dev.SetFVF(D3DFVF_XYZRHW | D3DFVF_DIFFUSE)

    def frame():
        dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0, 1.0, 0)
        dev.BeginScene()
        for q in quads:
            dev.DrawPrimitiveUP(D3DPT_TRIANGLESTRIP, 2, q, dt.itemsize)
        dev.EndScene()
        readback(dev)
    t = timed(frame, repeats)
    pixels = 10 * w * h
    return {"scene": "fill", "size": "800x600", "frame_ms": round(t * 1e3, 3),
            "mpix_per_s": round(pixels / t / 1e6, 1)}


# The shaders of point_light_vs / point_light_ps (bench/vm_shaders.py has their sources).
PASS_PS_2_0 = "ps_2_0\ndcl v0\nmov oC0, v0\n"
# posW and normalW for PhongPS: oT0 the world normal (world inverse transpose, c0-c2), oT1 the
# world position (c4-c6), oPos by WVP (c8-c11)
PHONG_VS_2_0 = """vs_2_0
dcl_position v0
dcl_normal v1
m4x4 oPos, v0, c8
m3x3 oT0.xyz, v1, c0
m4x3 oT1.xyz, v0, c4
"""


def _assembled(src):
    return D3DXAssembleShader(src, len(src), None, None, 0)[0]


def _columns(m, rows):
    """The first ``rows`` columns of a row-vector matrix as float4 constants (mul(v, M))."""
    return np.ascontiguousarray(np.array(m.numpy(), np.float32).T[:rows]).ravel()


def build_point_light_scene(dev, shade=None, shader=None):
    """The issue's point-light scene: a 100x100-vertex grid over 100x100 units, 10 cylinders
    and 10 spheres in two rows, one point light at (0, 10, 0); 800x600. shader: None (fixed
    function), "vs" (the lecture's PointLightVS as vs_2_0 bytecode, lighting per vertex with
    the same light and materials, and a pass-through ps_2_0) or "ps" (the lecture's PhongPS as
    ps_2_0, a directional light per pixel, fed the world position and normal by a small
    vs_2_0)."""
    n = 100
    span = 100.0
    xs = np.linspace(-span / 2, span / 2, n, dtype=np.float32)
    gx, gz = np.meshgrid(xs, xs[::-1])
    verts = np.zeros((n * n, 6), np.float32)
    verts[:, 0], verts[:, 2], verts[:, 4] = gx.ravel(), gz.ravel(), 1.0
    idx = []
    for i in range(n - 1):
        for j in range(n - 1):
            a, b, c, d = i * n + j, i * n + j + 1, (i + 1) * n + j, (i + 1) * n + j + 1
            idx += [a, b, c, c, b, d]
    idx = np.array(idx, np.uint16)
    vb = dev.CreateVertexBuffer(verts.nbytes, D3DUSAGE_WRITEONLY, 0, D3DPOOL_MANAGED)
    vb.Lock(0, 0, 0, np.float32)[:] = verts.ravel()
    vb.Unlock()
    ib = dev.CreateIndexBuffer(idx.nbytes, D3DUSAGE_WRITEONLY, D3DFMT_INDEX16, D3DPOOL_MANAGED)
    ib.Lock(0, 0, 0)[:] = idx
    ib.Unlock()
    decl = dev.CreateVertexDeclaration([
        D3DVERTEXELEMENT9(0, 0, D3DDECLTYPE_FLOAT3, 0, D3DDECLUSAGE_POSITION, 0),
        D3DVERTEXELEMENT9(0, 12, D3DDECLTYPE_FLOAT3, 0, D3DDECLUSAGE_NORMAL, 0), D3DDECL_END()])
    cyl = D3DXCreateCylinder(dev, 1, 1, 6, 20, 20)
    sph = D3DXCreateSphere(dev, 1, 20, 20)

    def mtrl(a, d, s, p):
        m = D3DMATERIAL9()
        m.Ambient, m.Diffuse, m.Specular, m.Power = a, d, s, p
        return m
    blue, red, green, white = (D3DXCOLOR(0, 0, 1, 1), D3DXCOLOR(1, 0, 0, 1), D3DXCOLOR(0, 1, 0, 1),
                               D3DXCOLOR(1, 1, 1, 1))
    grid_m, cyl_m, sph_m = mtrl(blue, blue, white, 16), mtrl(red, red, white, 16), mtrl(green, green, white, 16)
    light = D3DLIGHT9()
    light.Type = D3DLIGHT_POINT
    light.Ambient = D3DXCOLOR(0.4, 0.4, 0.4, 1)
    light.Diffuse = white
    light.Specular = D3DXCOLOR(0.6, 0.6, 0.6, 1)
    light.Position = D3DXVECTOR3(0, 10, 0)
    light.Range = 1000
    light.Attenuation1 = 0.1
    dev.SetLight(0, light)
    dev.LightEnable(0, TRUE)
    dev.SetRenderState(D3DRS_SPECULARENABLE, TRUE)
    if shade:
        dev.SetRenderState(D3DRS_SHADEMODE, shade)
    view = D3DXMatrixLookAtLH(None, D3DXVECTOR3(0, 40, -40), D3DXVECTOR3(0, 0, 0), D3DXVECTOR3(0, 1, 0))
    proj = D3DXMatrixPerspectiveFovLH(None, D3DX_PI / 4, 800 / 600, 1, 1000)
    dev.SetTransform(D3DTS_VIEW, view)
    dev.SetTransform(D3DTS_PROJECTION, proj)
    rot = D3DXMatrixRotationX(None, D3DX_PI * 0.5)
    cyl_worlds = [rot * D3DXMatrixTranslation(None, x, 3, z) for x in (-10, 10) for z in range(-20, 21, 10)]
    sph_worlds = [D3DXMatrixTranslation(None, x, 7, z) for x in (-10, 10) for z in range(-20, 21, 10)]
    ident = D3DXMatrixIdentity(None)
    if shader is not None:
        return _shader_draw(dev, shader, vb, ib, decl, n, len(idx) // 3, cyl, sph, cyl_worlds, sph_worlds,
                            view * proj, (grid_m, cyl_m, sph_m))

    def draw():
        dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0xFFFFFFFF, 1.0, 0)
        dev.BeginScene()
        dev.SetTransform(D3DTS_WORLD, ident)
        dev.SetMaterial(grid_m)
        dev.SetStreamSource(0, vb, 0, 24)
        dev.SetIndices(ib)
        dev.SetVertexDeclaration(decl)
        dev.DrawIndexedPrimitive(D3DPT_TRIANGLELIST, 0, 0, n * n, 0, len(idx) // 3)
        dev.SetMaterial(cyl_m)
        for w in cyl_worlds:
            dev.SetTransform(D3DTS_WORLD, w)
            cyl.DrawSubset(0)
        dev.SetMaterial(sph_m)
        for w in sph_worlds:
            dev.SetTransform(D3DTS_WORLD, w)
            sph.DrawSubset(0)
        dev.EndScene()
    return draw


def _shader_draw(dev, shader, vb, ib, decl, n, tris, cyl, sph, cyl_worlds, sph_worlds, view_proj, mtrls):
    """The draw function of build_point_light_scene's shader views."""
    from vm_shaders import PHONG_PS_2_0, POINT_LIGHT_VS_2_0
    eye = (0.0, 40.0, -40.0, 1.0)
    if shader == "vs":
        vs = dev.CreateVertexShader(_assembled(POINT_LIGHT_VS_2_0))
        ps = dev.CreatePixelShader(_assembled(PASS_PS_2_0))
        # the fixed-function light's values: position, ambient 0.4, diffuse 1, specular 0.6,
        # attenuation (0, 0.1, 0)
        dev.SetVertexShaderConstantF(12, [0, 10, 0, 1] + list(eye), 2)
        dev.SetVertexShaderConstantF(21, [0, 0.1, 0, 0], 1)
    else:
        vs = dev.CreateVertexShader(_assembled(PHONG_VS_2_0))
        ps = dev.CreatePixelShader(_assembled(PHONG_PS_2_0))
        light = np.array([0.0, 1.0, -1.0], np.float32) / np.sqrt(np.float32(2.0))
        dev.SetPixelShaderConstantF(0, list(eye) + list(light) + [0], 2)
    light_cols = ((0.4, 0.4, 0.4, 1), (1, 1, 1, 1), (0.6, 0.6, 0.6, 1))    # ambient, diffuse, specular

    def material(m):
        a, d, s = ([c.r, c.g, c.b, c.a] for c in (m.Ambient, m.Diffuse, m.Specular))
        if shader == "vs":     # c14-c19: ambient, diffuse, specular of material and light; c20.x power
            dev.SetVertexShaderConstantF(14, a + list(light_cols[0]) + d + list(light_cols[1]) + s +
                                         list(light_cols[2]) + [m.Power, 0, 0, 0], 7)
        else:                  # c2-c7: diffuse, ambient, specular of material and light; c8 (power, 0)
            dev.SetPixelShaderConstantF(2, d + list(light_cols[1]) + a + list(light_cols[0]) + s +
                                        list(light_cols[2]) + [m.Power, 0, 0, 0], 7)

    def world(w):
        inv = D3DXMatrixInverse(None, None, w)
        dev.SetVertexShaderConstantF(0, np.ascontiguousarray(np.array(inv.numpy(), np.float32)[:3]).ravel(), 3)
        dev.SetVertexShaderConstantF(4, _columns(w, 3), 3)
        dev.SetVertexShaderConstantF(8, _columns(w * view_proj, 4), 4)

    def draw():
        dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0xFFFFFFFF, 1.0, 0)
        dev.BeginScene()
        dev.SetVertexShader(vs)
        dev.SetPixelShader(ps)
        world(D3DXMatrixIdentity(None))
        material(mtrls[0])
        dev.SetStreamSource(0, vb, 0, 24)
        dev.SetIndices(ib)
        dev.SetVertexDeclaration(decl)
        dev.DrawIndexedPrimitive(D3DPT_TRIANGLELIST, 0, 0, n * n, 0, tris)
        material(mtrls[1])
        for w in cyl_worlds:
            world(w)
            cyl.DrawSubset(0)
        material(mtrls[2])
        for w in sph_worlds:
            world(w)
            sph.DrawSubset(0)
        dev.EndScene()
    return draw


def scene_point_light(repeats, shade=None, name="point_light", shader=None):
    dev = make_device(800, 600)
    draw = build_point_light_scene(dev, shade, shader)
    before = dict(dev.stats)

    def frame():
        draw()
        readback(dev)
    t = timed(frame, repeats)
    after = dev.stats
    frames = repeats + WARMUP
    tris = (after["triangles"] - before["triangles"]) // frames
    frags = (after["fragments"] - before["fragments"]) // frames
    return {"scene": name, "size": "800x600", "frame_ms": round(t * 1e3, 3), "triangles": tris,
            "fragments": frags}


def scene_point_light_phong(repeats):
    return scene_point_light(repeats, D3DSHADE_PHONG, "point_light_phong")


def scene_point_light_vs(repeats):
    """point_light with the lecture's PointLightVS (vs_2_0) and a pass-through ps_2_0."""
    return scene_point_light(repeats, name="point_light_vs", shader="vs")


def scene_point_light_ps(repeats):
    """point_light's geometry lit per pixel by the lecture's PhongPS (ps_2_0)."""
    return scene_point_light(repeats, name="point_light_ps", shader="ps")


def scene_tiny_tris(repeats):
    """100,000 random front-facing triangles of 10 px^2, random depth, per-vertex colours."""
    w, h = 800, 600
    dev = make_device(w, h)
    v = tiny_tris_vertices(w, h)
    n, dt = len(v) // 3, SCREEN_VERTEX
    dev.SetFVF(D3DFVF_XYZRHW | D3DFVF_DIFFUSE)

    def frame():
        dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0, 1.0, 0)
        dev.BeginScene()
        dev.DrawPrimitiveUP(D3DPT_TRIANGLELIST, n, v, dt.itemsize)
        dev.EndScene()
        readback(dev)
    before = dev.stats["triangles_rasterized"]
    t = timed(frame, repeats)
    drawn = (dev.stats["triangles_rasterized"] - before) // (repeats + WARMUP)
    return {"scene": "tiny_tris", "size": "800x600", "frame_ms": round(t * 1e3, 3),
            "mtri_per_s": round(n / t / 1e6, 2), "rasterized": drawn}


def scene_draw_overhead(repeats):
    """1,000 x (SetTransform + SetMaterial + DrawSubset of a 12-triangle box): the Python cost
    per draw call beyond the C work (the same draws issued straight to the C entry point)."""
    dev = make_device(800, 600)
    box = D3DXCreateBox(dev, 1, 1, 1)
    dev.SetTransform(D3DTS_VIEW, D3DXMatrixLookAtLH(None, D3DXVECTOR3(0, 0, -30), D3DXVECTOR3(0, 0, 0),
                                                    D3DXVECTOR3(0, 1, 0)))
    dev.SetTransform(D3DTS_PROJECTION, D3DXMatrixPerspectiveFovLH(None, D3DX_PI / 4, 4 / 3, 1, 100))
    worlds = [D3DXMatrixTranslation(None, (k % 40) - 20, (k // 40) - 12, 0) for k in range(1000)]
    m = D3DMATERIAL9()
    m.Diffuse = D3DXCOLOR(1, 1, 1, 1)
    dev.LightEnable(0, TRUE)

    def api():
        for w in worlds:
            dev.SetTransform(D3DTS_WORLD, w)
            dev.SetMaterial(m)
            box.DrawSubset(0)
    t_api = timed(api, repeats)
    dev.set_threads(0)                      # what a program gets that never chooses
    t_default = timed(api, repeats)
    dev.set_threads(THREADS)
    box.DrawSubset(0)                       # leaves the box's declaration, stream and indices bound
    ctx, desc = dev._ctx, dev._desc
    world_slot = dev._matrix_slots[D3DTS_WORLD]

    def c_only():
        for w in worlds:
            _ffi.memmove(world_slot, w, 64)
            _lib.d3d9emu_draw(ctx, desc)
    t_c = timed(c_only, repeats)
    return {"scene": "draw_overhead", "draws": 1000, "us_per_draw": round(t_api / 1000 * 1e6, 2),
            "c_us_per_draw": round(t_c / 1000 * 1e6, 2),
            "python_us_per_draw": round((t_api - t_c) / 1000 * 1e6, 2),
            "us_per_draw_default_threads": round(t_default / 1000 * 1e6, 2)}


def scene_lit_vertices(repeats):
    """Lit vertices per second through the vertex stage alone (ProcessVertices' path), for 0,
    1, 3 and 8 point lights with specular, and 1 directional light without."""
    dev = make_device(64, 64)
    n = 100_000
    rng = np.random.default_rng(2)
    v = np.zeros((n, 6), np.float32)
    v[:, :3] = rng.uniform(-10, 10, (n, 3))
    nrm = rng.normal(size=(n, 3))
    v[:, 3:] = nrm / np.linalg.norm(nrm, axis=1, keepdims=True)
    vb = dev.CreateVertexBuffer(v.nbytes, 0, 0, D3DPOOL_MANAGED)
    vb.Lock(0, 0, 0, np.float32)[:] = v.ravel()
    vb.Unlock()
    dev.SetFVF(D3DFVF_XYZ | D3DFVF_NORMAL)
    dev.SetStreamSource(0, vb, 0, 24)
    m = D3DMATERIAL9()
    m.Diffuse = m.Ambient = m.Specular = D3DXCOLOR(0.8, 0.6, 0.4, 1)
    m.Power = 16
    dev.SetMaterial(m)
    dev.SetTransform(D3DTS_VIEW, D3DXMatrixLookAtLH(None, D3DXVECTOR3(0, 10, -30), D3DXVECTOR3(0, 0, 0),
                                                    D3DXVECTOR3(0, 1, 0)))
    out = []
    for lights, kind, spec in ((0, D3DLIGHT_POINT, True), (1, D3DLIGHT_POINT, True), (3, D3DLIGHT_POINT, True),
                               (8, D3DLIGHT_POINT, True), (1, D3DLIGHT_DIRECTIONAL, False)):
        for i in range(8):
            dev.LightEnable(i, FALSE)
        for i in range(lights):
            l = D3DLIGHT9()
            l.Type = kind
            l.Diffuse = l.Specular = l.Ambient = D3DXCOLOR(0.5, 0.5, 0.5, 1)
            l.Position = D3DXVECTOR3(i * 3 - 10, 5, -5)
            l.Direction = D3DXVECTOR3(1, -1, 1)
            l.Range = 1000
            l.Attenuation0 = 1
            l.Attenuation1 = 0.01
            dev.SetLight(i, l)
            dev.LightEnable(i, TRUE)
        dev.SetRenderState(D3DRS_SPECULARENABLE, spec)
        t = timed(lambda: dev.process_vertices(0, n), repeats)
        out.append({"scene": "lit_vertices", "lights": lights,
                    "type": "point" if kind == D3DLIGHT_POINT else "directional", "specular": spec,
                    "mvert_per_s": round(n / t / 1e6, 2)})
    return out


def scene_point_light_grid(repeats):
    """The lecture's point-light grid sample (samples/point_light_grid.py), one 800x600 view."""
    import point_light_grid as s
    out = []
    for shade in ("gouraud", "phong"):
        s.Shade = shade
        s.Device = make_device(s.Width, s.Height)
        s.Setup()

        def frame():
            s.Display(0.0)
            readback(s.Device)
        t = timed(frame, repeats)
        s.Cleanup()
        out.append({"scene": "point_light_grid", "shade": shade, "size": "800x600",
                    "frame_ms": round(t * 1e3, 3)})
    return out


def scene_effect_overhead(repeats):
    """1,000 x (SetMatrix + 4 x SetValue + CommitChanges + DrawSubset) inside a pass of the
    textbook's pointlight.fx (book 2's per-object effect loop): the ID3DXEffect's Python cost
    per object (effect_us: the setters and CommitChanges writing the changed constants) plus
    the draw's. While the device cannot draw with a shader, the draw part is DrawSubset's
    Python overhead measured with the fixed-function pipeline (draw_python_us, as
    draw_overhead measures it) and shader_draw is false."""
    dev = make_device(800, 600)
    box = D3DXCreateBox(dev, 1, 1, 1)
    fx, _ = D3DXCreateEffectFromFile(dev, os.path.join(os.path.dirname(HERE), "samples", "fx", "pointlight.fx"),
                                     None, None, 0, None)
    h_wvp, h_world, h_amb, h_dif, h_spec = (fx.GetParameterByName(None, n) for n in (
        "gWVP", "gWorld", "gAmbientMtrl", "gDiffuseMtrl", "gSpecMtrl"))
    vp = D3DXMatrixLookAtLH(None, D3DXVECTOR3(0, 0, -30), D3DXVECTOR3(0, 0, 0), D3DXVECTOR3(0, 1, 0)) * \
        D3DXMatrixPerspectiveFovLH(None, D3DX_PI / 4, 4 / 3, 1, 100)
    worlds = [D3DXMatrixTranslation(None, (k % 40) - 20, (k // 40) - 12, 0) for k in range(1000)]
    objects = [(w, w * vp, D3DXCOLOR(k / 1000, 0.5, 0.25, 1)) for k, w in enumerate(worlds)]

    def effect_only():
        for w, wvp, c in objects:
            fx.SetMatrix(h_wvp, wvp)
            fx.SetValue(h_amb, c, 16)
            fx.SetValue(h_dif, c, 16)
            fx.SetValue(h_spec, c, 16)
            fx.SetValue(h_world, w, 64)
            fx.CommitChanges()

    def full():
        for w, wvp, c in objects:
            fx.SetMatrix(h_wvp, wvp)
            fx.SetValue(h_amb, c, 16)
            fx.SetValue(h_dif, c, 16)
            fx.SetValue(h_spec, c, 16)
            fx.SetValue(h_world, w, 64)
            fx.CommitChanges()
            box.DrawSubset(0)

    fx.Begin(0)
    fx.BeginPass(0)
    t_fx = timed(effect_only, repeats)
    try:
        box.DrawSubset(0)
        shader_draw = True
    except D3DError:
        shader_draw = False
    t_full = timed(full, repeats) if shader_draw else None
    fx.EndPass()
    fx.End()
    line = {"scene": "effect_overhead", "draws": 1000, "shader_draw": shader_draw,
            "effect_us": round(t_fx / 1000 * 1e6, 2)}
    if shader_draw:
        line["us_per_draw"] = round(t_full / 1000 * 1e6, 2)
    else:
        dev.SetTransform(D3DTS_VIEW, D3DXMatrixLookAtLH(None, D3DXVECTOR3(0, 0, -30), D3DXVECTOR3(0, 0, 0),
                                                        D3DXVECTOR3(0, 1, 0)))
        dev.SetTransform(D3DTS_PROJECTION, D3DXMatrixPerspectiveFovLH(None, D3DX_PI / 4, 4 / 3, 1, 100))

        def draws():
            for w in worlds:
                box.DrawSubset(0)
        t_api = timed(draws, repeats)
        ctx, desc = dev._ctx, dev._desc

        def c_only():
            for w in worlds:
                _lib.d3d9emu_draw(ctx, desc)
        t_c = timed(c_only, repeats)
        line["draw_python_us"] = round((t_api - t_c) / 1000 * 1e6, 2)
        line["us_per_draw"] = round(line["effect_us"] + line["draw_python_us"], 2)
    fx.Release()
    return line


FX_DIR = os.path.join(os.path.dirname(HERE), "samples", "fx")


def scene_fx_compile(repeats):
    """D3DXCreateEffectFromFile of the lecture's three effects (every pass's shaders compiled;
    nothing cached between creations): the first creation in the process and the median."""
    import time
    dev = make_device(64, 64)
    out = []
    for name in ("pointlight", "spotlight", "phong"):
        times = []
        for _ in range(max(repeats, 3)):
            t0 = time.perf_counter()
            fx, _ = D3DXCreateEffectFromFile(dev, os.path.join(FX_DIR, name + ".fx"), None, None, D3DXSHADER_DEBUG,
                                             None)
            times.append(time.perf_counter() - t0)
            fx.Release()
        out.append({"scene": "fx_compile", "effect": name + ".fx", "first_ms": round(times[0] * 1e3, 2),
                    "median_ms": round(sorted(times)[len(times) // 2] * 1e3, 2)})
    return out


def _demo(name, cls):
    """A book 2 demo (samples/NAME.py) made as its WinMain makes it, on the C device, its
    first frame's updateScene done; returns (device, frame function). GfxStats' text is left
    out of the frame (the fixed-function frames it is compared with have none)."""
    from d3d9emu import app, samples
    app.gd3dApp = app.gd3dDevice = app.gDInput = None
    mod = samples.load(name)
    demo = getattr(mod, cls)(None, name, D3DDEVTYPE_HAL, D3DCREATE_HARDWARE_VERTEXPROCESSING)
    app.gd3dApp = demo
    app.gDInput = app.DirectInput(DISCL_NONEXCLUSIVE | DISCL_FOREGROUND, DISCL_NONEXCLUSIVE | DISCL_FOREGROUND)
    dev = app.gd3dDevice
    dev.set_threads(THREADS)
    demo.mGfxStats.display = lambda: None
    demo.updateScene(0.0)

    def frame():
        demo.drawScene()
        readback(dev)
    return demo, frame


def _fixed_function_teapot():
    """specular_demo's teapot, camera and values through the fixed-function pipeline (a
    directional light, Gouraud): the frame the per-pixel Phong demo is compared with."""
    dev = make_device(800, 600)
    teapot = D3DXCreateTeapot(dev)
    light = D3DLIGHT9()
    light.Type = D3DLIGHT_DIRECTIONAL
    light.Ambient, light.Diffuse, light.Specular = D3DXCOLOR(.4, .4, .4, 1), D3DXCOLOR(1, 1, 1, 1), D3DXCOLOR(1, 1, 1, 1)
    light.Direction = D3DXVECTOR3(0, 0, 1)
    dev.SetLight(0, light)
    dev.LightEnable(0, TRUE)
    m = D3DMATERIAL9()
    m.Ambient = m.Diffuse = D3DXCOLOR(0, 0, 1, 1)
    m.Specular, m.Power = D3DXCOLOR(.8, .8, .8, 1), 8.0
    dev.SetMaterial(m)
    dev.SetRenderState(D3DRS_SPECULARENABLE, TRUE)
    eye = D3DXVECTOR3(6 * np.cos(1.2 * np.pi), 3, 6 * np.sin(1.2 * np.pi))
    dev.SetTransform(D3DTS_VIEW, D3DXMatrixLookAtLH(None, eye, D3DXVECTOR3(0, 0, 0), D3DXVECTOR3(0, 1, 0)))
    dev.SetTransform(D3DTS_PROJECTION, D3DXMatrixPerspectiveFovLH(None, D3DX_PI / 4, 800 / 600, 1, 5000))

    def frame():
        dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0xFFEEEEEE, 1.0, 0)
        dev.BeginScene()
        teapot.DrawSubset(0)
        dev.EndScene()
        readback(dev)
    return dev, frame


def _fixed_function_grid():
    """samples/point_light_grid.py's Gouraud view: the demos' grid, pillars and balls through
    the fixed-function point light."""
    import point_light_grid as s
    s.Shade = "gouraud"
    s.Device = make_device(s.Width, s.Height)
    s.Setup()

    def frame():
        s.Display(0.0)
        readback(s.Device)
    return s.Device, frame


def scene_effect_demos(repeats):
    """The lecture's Point Light, Spot Light and Phong demos (samples/*_demo.py, one frame
    each, 800x600, the C device) against the fixed-function Gouraud frame of the same geometry
    (point_light_grid's Gouraud view for the first two, the teapot lit per vertex for Phong),
    timed in turns (batches of 5 frames, 10 pairs, the median ratio and its quartiles as
    bench/ab.py measures two builds). The targets: 1.3 (point, spot), 2.5 (Phong)."""
    from common import alternate
    if not testing.hal_runs_shaders():
        return {"scene": "effect_demos", "skipped": "the C device does not run shaders yet"}
    out = []
    ff_grid = _fixed_function_grid()[1]
    ff_teapot = _fixed_function_teapot()[1]
    for name, cls, ff, target in (("point_light_demo", "PointLightDemo", ff_grid, 1.3),
                                  ("spot_light_demo", "SpotlightDemo", ff_grid, 1.3),
                                  ("phong_demo", "PhongDemo", ff_teapot, 2.5)):
        demo, frame = _demo(name, cls)
        for f in (frame, ff):
            for _ in range(WARMUP):
                f()
        a, b, (q1, med, q3) = alternate(lambda: batch_median(ff, 5), lambda: batch_median(frame, 5), 10)
        out.append({"scene": "effect_demos", "demo": name, "size": "800x600",
                    "frame_ms": round(sorted(b)[len(b) // 2], 3), "fixed_function_ms": round(sorted(a)[len(a) // 2], 3),
                    "ratio": round(med, 3), "ratio_quartiles": [round(q1, 3), round(q3, 3)], "target": target})
        demo.Release()
    return out


SCENES = {"color_cube": scene_color_cube, "fill": scene_fill, "point_light": scene_point_light,
          "point_light_phong": scene_point_light_phong, "point_light_vs": scene_point_light_vs,
          "point_light_ps": scene_point_light_ps, "tiny_tris": scene_tiny_tris,
          "draw_overhead": scene_draw_overhead, "lit_vertices": scene_lit_vertices,
          "point_light_grid": scene_point_light_grid, "effect_overhead": scene_effect_overhead,
          "fx_compile": scene_fx_compile, "effect_demos": scene_effect_demos}
