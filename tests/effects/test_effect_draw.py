"""The textbook's effects drawn: the lecture's equations on screen, what CommitChanges sends, what
End restores. The draws run on the reference device (shaders run there; the HAL joins when the
C shader VM does). Expected pixels are the lecture's equations evaluated in numpy float64 at
each pixel's centre (D3D9 samples pixel (i, j) at screen (i, j)), the vertex outputs
interpolated linearly (the quads have w = 1, so perspective does not change that)."""
import os

import numpy as np
import pytest

from d3d9emu import (D3DCLEAR_TARGET, D3DCLEAR_ZBUFFER, D3DCULL_NONE, D3DFILL_SOLID, D3DFILL_WIREFRAME,
                     D3DFVF_DIFFUSE, D3DFVF_NORMAL, D3DFVF_XYZ, D3DFVF_XYZRHW, D3DPT_TRIANGLELIST,
                     D3DRS_CULLMODE, D3DRS_FILLMODE, D3DRS_LIGHTING, D3DXCreateEffectFromFile, D3DXMATRIX)
from d3d9emu.testing import frame


FX = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "samples", "fx")
W, H = 40, 32
CLEAR = 0xFF102030

PN = np.dtype([("p", "<f4", 3), ("n", "<f4", 3)])
# a screen-filling quad at z = 0.5 (gWVP = identity: clip = position), normals leaning apart
QUAD_P = np.array([[-1, -1, 0.5], [-1, 1, 0.5], [1, 1, 0.5], [1, -1, 0.5]], np.float64)
QUAD_N = np.array([[0.3, 0.2, -1], [-0.4, 0.3, -1], [0.2, -0.5, -1], [-0.1, -0.2, -1]], np.float64)
TRIS = [(0, 1, 2), (0, 2, 3)]

WORLD = np.array([[1.5, 0.2, 0, 0], [-0.1, 1.2, 0.3, 0], [0.2, 0, 0.9, 0], [0.5, -0.3, 2.0, 1]], np.float64)
EYE = np.array([0.2, 0.4, -4.0])


def effect(dev, name):
    fx, _ = D3DXCreateEffectFromFile(dev, os.path.join(FX, name), None, None, 0, None)
    return fx


def mat(m):
    return D3DXMATRIX(*np.asarray(m, np.float32).ravel())


def quad_vertices():
    v = np.zeros(6, PN)
    order = [i for t in TRIS for i in t]
    v["p"] = QUAD_P[order]
    v["n"] = QUAD_N[order]
    return v


def draw_quad(dev, v=None):
    v = quad_vertices() if v is None else v
    dev.SetFVF(D3DFVF_XYZ | D3DFVF_NORMAL)
    dev.DrawPrimitiveUP(D3DPT_TRIANGLELIST, len(v) // 3, v, v.dtype.itemsize)


def pixel_ndc():
    """(H, W, 2) normalised device coordinates of the pixel centres."""
    j, i = np.mgrid[0:H, 0:W].astype(np.float64)
    return np.stack([2 * i / W - 1, 1 - 2 * j / H], axis=-1)


def interpolate(per_vertex):
    """(H, W, k): per-vertex values (4, k) interpolated over the quad's two triangles at every
    pixel centre, linearly in screen space (w = 1)."""
    xy = pixel_ndc()
    out = np.zeros(xy.shape[:2] + (per_vertex.shape[1],))
    done = np.zeros(xy.shape[:2], bool)
    for t in TRIS:
        a, b, c = QUAD_P[list(t), :2]
        m = np.array([[b[0] - a[0], c[0] - a[0]], [b[1] - a[1], c[1] - a[1]]])
        uv = np.einsum("ij,hwj->hwi", np.linalg.inv(m), xy - a)
        w0 = 1 - uv[..., 0] - uv[..., 1]
        inside = (w0 >= -1e-12) & (uv[..., 0] >= -1e-12) & (uv[..., 1] >= -1e-12) & ~done
        vals = w0[..., None] * per_vertex[t[0]] + uv[..., :1] * per_vertex[t[1]] + uv[..., 1:] * per_vertex[t[2]]
        out[inside] = vals[inside]
        done |= inside
    return out


def normalize(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def reflect(i, n):
    return i - 2 * np.sum(i * n, axis=-1, keepdims=True) * n


def to8(c):
    return np.floor(np.clip(c, 0, 1) * 255 + 0.5)


def rgb(img):
    return img[..., :3].astype(np.int64)


def lit_setup(dev, fx, names):
    """The lecture's material and light values, set through the effect."""
    world_inv_t = np.linalg.inv(WORLD).T
    values = {"gWorld": mat(WORLD), "gWorldInvTrans": mat(world_inv_t), "gWorldInverseTranspose": mat(world_inv_t),
              "gWVP": mat(np.eye(4))}
    for n, m in values.items():
        if fx.GetParameterByName(None, n) is not None:
            fx.SetMatrix(n, m)
    for n, v in names.items():
        if fx.GetParameterByName(None, n) is None:
            continue                            # the two effects name the specular colours differently
        if isinstance(v, float):
            fx.SetFloat(n, v)
        else:
            fx.SetValue(n, np.float32(v), 4 * len(v))
    dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
    return world_inv_t


MATERIAL = {"gAmbientMtrl": [0.3, 0.2, 0.5, 1.0], "gDiffuseMtrl": [0.9, 0.6, 0.3, 1.0],
            "gAmbientLight": [0.4, 0.4, 0.4, 1.0], "gDiffuseLight": [1.0, 0.9, 0.8, 1.0],
            "gSpecLight": [0.8, 0.8, 0.8, 1.0], "gSpecularLight": [0.8, 0.8, 0.8, 1.0],
            "gSpecMtrl": [0.7, 0.7, 0.7, 1.0], "gSpecularMtrl": [0.7, 0.7, 0.7, 1.0],
            "gEyePosW": list(EYE)}


def vertex_outputs(world_inv_t):
    normal_w = normalize((np.c_[QUAD_N, np.zeros(4)] @ world_inv_t)[:, :3])
    pos_w = (np.c_[QUAD_P, np.ones(4)] @ WORLD)[:, :3]
    return normal_w, pos_w


def test_phong_fx_is_the_lecture_per_pixel_equation(make_device):
    """phong.fx: ambient + max(L.N, 0) diffuse + max(R.V, 0)^p specular at every pixel, from the
    interpolated world normal (renormalised) and position (the lecture's Phong shading demo)."""
    dev = make_device(W, H)
    fx = effect(dev, "phong.fx")
    light = normalize(np.array([0.3, 0.5, -0.8]))
    power = 12.0
    wit = lit_setup(dev, fx, dict(MATERIAL, gLightVecW=list(light), gSpecularPower=power))
    dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, CLEAR, 1.0, 0)
    assert fx.Begin(0) == 1
    fx.BeginPass(0)
    draw_quad(dev)
    fx.EndPass()
    fx.End()
    img = frame(dev)

    normal_w, pos_w = vertex_outputs(wit)
    n = normalize(interpolate(normal_w))
    p = interpolate(pos_w)
    to_eye = normalize(EYE - p)
    r = reflect(-light, n)
    t = np.maximum(np.sum(r * to_eye, axis=-1), 0) ** power
    s = np.maximum(np.sum(light * n, axis=-1), 0)
    m = {k: np.array(v[:3]) for k, v in MATERIAL.items()}
    colour = (m["gAmbientMtrl"] * m["gAmbientLight"] + s[..., None] * m["gDiffuseMtrl"] * m["gDiffuseLight"]
              + t[..., None] * m["gSpecularMtrl"] * m["gSpecularLight"])
    want = to8(colour)
    got = rgb(img)
    inner = (slice(1, H - 1), slice(1, W - 1))
    diff = np.abs(got[inner] - want[inner])
    assert diff.max() <= 1 and diff.mean() < 0.05          # float32 registers: a level at rounding edges
    assert len(np.unique(got[inner].reshape(-1, 3), axis=0)) > 50     # it is not flat


def test_pointlight_fx_is_the_lecture_per_vertex_equation(make_device):
    """pointlight.fx: the lecture's point light with attenuation a0 + a1 d + a2 d^2, evaluated per
    vertex, the colours (clamped to [0, 1] as COLOR outputs are) interpolated across the quad."""
    dev = make_device(W, H)
    fx = effect(dev, "pointlight.fx")
    light_pos = np.array([0.5, 1.5, -1.0])
    att = np.array([0.2, 0.3, 0.05])
    power = 8.0
    wit = lit_setup(dev, fx, dict(MATERIAL, gLightPosW=list(light_pos), gAttenuation012=list(att),
                                  gSpecPower=power))
    dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, CLEAR, 1.0, 0)
    fx.Begin(0)
    fx.BeginPass(0)
    draw_quad(dev)
    fx.EndPass()
    fx.End()
    got = rgb(frame(dev))

    n, p = vertex_outputs(wit)
    m = {k: np.array(v[:3]) for k, v in MATERIAL.items()}
    light_vec = normalize(light_pos - p)
    s = np.maximum(np.sum(n * light_vec, axis=-1), 0)
    to_eye = normalize(EYE - p)
    t = np.maximum(np.sum(reflect(-light_vec, n) * to_eye, axis=-1), 0) ** power
    d = np.linalg.norm(light_pos - p, axis=-1)
    a = att[0] + att[1] * d + att[2] * d * d
    diffuse = s[:, None] * m["gDiffuseMtrl"] * m["gDiffuseLight"]
    spec = t[:, None] * m["gSpecMtrl"] * m["gSpecLight"]
    colour = m["gAmbientMtrl"] * m["gAmbientLight"] + (diffuse + spec) / a[:, None]
    want = to8(interpolate(np.clip(colour, 0, 1)))
    inner = (slice(1, H - 1), slice(1, W - 1))
    diff = np.abs(got[inner] - want[inner])
    assert diff.max() <= 1 and diff.mean() < 0.05


def small_quad(x0, x1):
    v = np.zeros(6, PN)
    corners = np.array([[x0, -0.5, 0.5], [x0, 0.5, 0.5], [x1, 0.5, 0.5], [x1, -0.5, 0.5]])
    v["p"] = corners[[i for t in TRIS for i in t]]
    return v


def covered(img):
    return np.any(img[..., :3] != [0x10, 0x20, 0x30], axis=-1)


def test_setmatrix_without_commitchanges_draws_with_the_old_matrix(make_device):
    """test_effect_commitchanges' point on screen: inside a pass SetMatrix changes the effect's
    copy only; the draw uses the registers BeginPass wrote until CommitChanges sends the new one."""
    dev = make_device(W, H)
    fx = effect(dev, "transform.fx")            # black, wireframe by its pass
    dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
    left, right = np.eye(4), np.eye(4)
    left[3, 0], right[3, 0] = -0.5, 0.5         # moves the quad by -0.5 / +0.5 in x
    fx.SetMatrix("gWVP", mat(left))
    quad = small_quad(-0.3, 0.3)
    fx.Begin(0)
    fx.BeginPass(0)
    frames = []
    for commit in (False, True):
        dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, CLEAR, 1.0, 0)
        fx.SetMatrix("gWVP", mat(right))
        if commit:
            fx.CommitChanges()
        draw_quad(dev, quad)
        frames.append(covered(frame(dev)))
    fx.EndPass()
    fx.End()
    cols = [np.nonzero(f.any(axis=0))[0] for f in frames]
    # x from -0.8 to -0.2 (columns 4..16) without CommitChanges, 0.2 to 0.8 (24..36) with it
    assert cols[0].min() >= 3 and cols[0].max() <= 17
    assert cols[1].min() >= 23 and cols[1].max() <= 37


def test_heightcolor_wireframe_pass_is_undone_by_end(make_device):
    """heightcolor.fx's pass sets FillMode = WireFrame: its draw covers only the quad's edges; End
    restores the solid fill mode the program had, so the next draw fills."""
    dev = make_device(W, H)
    fx = effect(dev, "heightcolor.fx")
    dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
    # the grid lies in y = 0 (the waves displace y); look at it from above: clip (x, z) = (x, -z)
    top = np.array([[1, 0, 0, 0], [0, 0, 0.01, 0], [0, -1, 0, 0], [0, 0, 0.5, 1]], np.float64)
    fx.SetMatrix("gWVP", mat(top))
    fx.SetFloat("gTime", 0.0)
    v = np.zeros(6, PN)
    corners = np.array([[-0.6, 0, -0.625], [-0.6, 0, 0.625], [0.6, 0, 0.625], [0.6, 0, -0.625]])
    v["p"] = corners[[i for t in TRIS for i in t]]
    assert dev.GetRenderState(D3DRS_FILLMODE) == D3DFILL_SOLID
    dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, CLEAR, 1.0, 0)
    fx.Begin(0)
    fx.BeginPass(0)
    assert dev.GetRenderState(D3DRS_FILLMODE) == D3DFILL_WIREFRAME
    draw_quad(dev, v)
    fx.EndPass()
    fx.End()
    wire = covered(frame(dev))
    assert dev.GetRenderState(D3DRS_FILLMODE) == D3DFILL_SOLID
    assert dev.GetVertexShader() is None and dev.GetPixelShader() is None     # End put them back too
    # the quad spans columns 8..32 and rows 6..26: its edges and diagonal are drawn, not its inside
    assert wire[16, 8] and wire[16, 32] and wire[6, 20] and wire[26, 20]
    assert not wire[16, 12] and not wire[16, 28]
    xyzrhw = np.zeros(6, np.dtype([("p", "<f4", 4), ("c", "<u4")]))
    xyzrhw["p"] = [[8, 6, 0.5, 1], [32, 6, 0.5, 1], [32, 26, 0.5, 1], [8, 6, 0.5, 1], [32, 26, 0.5, 1],
                   [8, 26, 0.5, 1]]
    xyzrhw["c"] = 0xFFFFFFFF
    dev.SetFVF(D3DFVF_XYZRHW | D3DFVF_DIFFUSE)
    dev.SetRenderState(D3DRS_LIGHTING, 0)
    dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, CLEAR, 1.0, 0)
    dev.DrawPrimitiveUP(D3DPT_TRIANGLELIST, 2, xyzrhw, xyzrhw.dtype.itemsize)
    solid = covered(frame(dev))
    assert solid[16, 12] and solid[16, 28] and solid[7:26, 9:32].all()


def test_color_fx_without_a_colour_element_reads_zero(make_device):
    """color.fx passes COLOR0 through. Drawn from a declaration with no COLOR0 element, the
    vertex shader's colour input reads (0, 0, 0, 0): what newer Windows drivers give (Wine
    visual.c test_vshader_input, "no color attribute": AMD and Nvidia return zero; the older
    r500 and WARP kept an earlier draw's colour), and what docs/shaders.md says REF does."""
    dev = make_device(W, H)
    fx = effect(dev, "color.fx")
    fx.SetMatrix("gWVP", mat(np.eye(4)))
    dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
    dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, CLEAR, 1.0, 0)
    for i in range(fx.Begin(0)):
        fx.BeginPass(i)
        draw_quad(dev)                       # XYZ | NORMAL: no colour
        fx.EndPass()
    fx.End()
    img = frame(dev)
    assert (img == 0).all()                  # every channel, alpha too (the clear was 0xFF102030)
