"""Probe tests of the reference device's sampler against an independent float64 model
(texmodel.py): screen-aligned textured quads, where each pixel's coordinates and derivatives
are known in closed form, for every address mode at negative and huge coordinates, the border
colour, point / bilinear magnification and minification, mip selection (point, linear = tri-
linear, MAXMIPLEVEL, MIPMAPLODBIAS) and anisotropic filtering."""
import math

import numpy as np
import pytest

from d3d9emu import *
from d3d9emu.testing import frame, hal_samples_textures, make_device as new_device
from d3d9emu.testing.plugin import textures_ref_only

pytestmark = textures_ref_only()

import texmodel

FVF = D3DFVF_XYZRHW | D3DFVF_DIFFUSE | D3DFVF_TEX1
DT = np.dtype([("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("rhw", "<f4"), ("c", "<u4"), ("u", "<f4"), ("v", "<f4")])
W, H = 24, 16
_ADDR = {"wrap": D3DTADDRESS_WRAP, "mirror": D3DTADDRESS_MIRROR, "clamp": D3DTADDRESS_CLAMP,
         "border": D3DTADDRESS_BORDER, "mirroronce": D3DTADDRESS_MIRRORONCE}
_FILT = {"point": D3DTEXF_POINT, "linear": D3DTEXF_LINEAR, "anisotropic": D3DTEXF_ANISOTROPIC, "none": D3DTEXF_NONE}


def random_texture(dev, size, levels, seed):
    """A texture whose levels hold independent random texels; returns it and the model's levels."""
    rng = np.random.default_rng(seed)
    tex = dev.CreateTexture(size[0], size[1], levels, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED, None)
    model = []
    for lv in range(tex.GetLevelCount()):
        d = tex.GetLevelDesc(lv)
        bgra = rng.integers(0, 256, (d.Height, d.Width, 4), dtype=np.uint8)
        lr = tex.LockRect(lv, None, 0)
        lr.pBits[:d.Height, :4 * d.Width] = bgra.reshape(d.Height, 4 * d.Width)
        tex.UnlockRect(lv)
        model.append((bgra[..., [2, 1, 0, 3]].astype(np.float64) / 255.0).tolist())
    return tex, model


def draw_quad(dev, u0, u1, v0, v1):
    """A quad whose edges lie on pixel edges (-1/2 .. W - 1/2), so pixel (x, y) samples
    u = u0 + (x + 1/2) (u1 - u0) / W exactly in closed form."""
    v = np.zeros(4, DT)
    v["x"] = [-0.5, W - 0.5, -0.5, W - 0.5]
    v["y"] = [-0.5, -0.5, H - 0.5, H - 0.5]
    v["z"], v["rhw"], v["c"] = 0.5, 1.0, 0xFFFFFFFF
    v["u"] = [u0, u1, u0, u1]
    v["v"] = [v0, v0, v1, v1]
    dev.SetFVF(FVF)
    dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0xFF000000, 1.0, 0)
    dev.DrawPrimitiveUP(D3DPT_TRIANGLESTRIP, 2, v, DT.itemsize)
    return v


def compare(dev, model, v, tol, boundary_guard):
    u0, u1 = float(v["u"][0]), float(v["u"][1])
    v0, v1 = float(v["v"][0]), float(v["v"][2])
    dudx, dvdy = (u1 - u0) / W, (v1 - v0) / H
    got = frame(dev)
    sizes = [(len(lv[0]), len(lv)) for lv in model.levels]
    checked = 0
    for y in range(H):
        for x in range(W):
            u, vv = u0 + (x + 0.5) * dudx, v0 + (y + 0.5) * dvdy
            if boundary_guard:
                # skip pixels whose sample point is within 1e-6 texel of a texel edge (point
                # sampling flips there on the last bit of the interpolation)
                near = False
                for w, h in sizes:
                    for t in (u * w, vv * h, u * w - 0.5, vv * h - 0.5):
                        if abs(t - round(t)) < 1e-6:
                            near = True
                if near:
                    continue
            want = model.sample(u, vv, dudx, 0.0, 0.0, dvdy)
            q = [math.floor(min(max(c, 0.0), 1.0) * 255.0 + 0.5) for c in want]
            diff = np.abs(got[y, x].astype(int) - np.array(q))
            assert diff.max() <= tol, (x, y, u, vv, got[y, x], q)
            checked += 1
    assert checked > W * H // 2
    return checked


@pytest.mark.parametrize("mode", list(_ADDR))
@pytest.mark.parametrize("filt", ["point", "linear"])
@pytest.mark.parametrize("coords", ["negative", "huge", "magnified"])
def test_address_modes_and_filters(make_device, mode, filt, coords):
    dev = make_device(W, H)
    tex, levels = random_texture(dev, (8, 4), 1, seed=len(mode) * 7 + len(filt))
    dev.SetTexture(0, tex)
    dev.SetSamplerState(0, D3DSAMP_ADDRESSU, _ADDR[mode])
    dev.SetSamplerState(0, D3DSAMP_ADDRESSV, _ADDR[mode])
    dev.SetSamplerState(0, D3DSAMP_BORDERCOLOR, 0x8040C0FF)
    dev.SetSamplerState(0, D3DSAMP_MINFILTER, _FILT[filt])
    dev.SetSamplerState(0, D3DSAMP_MAGFILTER, _FILT[filt])
    uv = {"negative": (-2.3, 3.1, -1.7, 2.2), "huge": (100000.3, 100003.7, -5000.6, -4998.1),
          "magnified": (-0.7, 1.45, -0.4, 1.3)}[coords]
    v = draw_quad(dev, *uv)
    model = texmodel.Model(levels, address=(_ADDR[mode], _ADDR[mode]),
                           border=(0x40 / 255, 0xC0 / 255, 0xFF / 255, 0x80 / 255), mag=filt, min=filt)
    compare(dev, model, v, tol=0 if filt == "point" else 1, boundary_guard=filt == "point")


@pytest.mark.parametrize("mip,max_mip,bias", [("point", 0, 0.0), ("linear", 0, 0.0), ("linear", 0, -0.6),
                                              ("point", 2, 0.0), ("none", 3, 0.0), ("linear", 3, 0.4)])
@pytest.mark.parametrize("filt", ["point", "linear"])
def test_mip_selection_and_trilinear(make_device, mip, max_mip, bias, filt):
    dev = make_device(W, H)
    tex, levels = random_texture(dev, (64, 32), 0, seed=11)
    dev.SetTexture(0, tex)
    for s, val in ((D3DSAMP_MINFILTER, _FILT[filt]), (D3DSAMP_MAGFILTER, _FILT[filt]), (D3DSAMP_MIPFILTER, _FILT[mip]),
                   (D3DSAMP_MAXMIPLEVEL, max_mip), (D3DSAMP_MIPMAPLODBIAS, bias)):
        dev.SetSamplerState(0, s, val)
    # 64 texels over 24 pixels: lambda = log2(64 * 1.1 / 24) = 1.55
    v = draw_quad(dev, 0.05, 1.15, 0.1, 0.1 + 1.1 * 16 / 24 * 64 / 32 / 2)
    model = texmodel.Model(levels, mag=filt, min=filt, mip=mip, max_mip=max_mip, bias=float(np.float32(bias)))
    compare(dev, model, v, tol=0 if (filt, mip) == ("point", "point") or (filt, mip) == ("point", "none") else 1,
            boundary_guard=filt == "point")


def test_anisotropic_minification(make_device):
    dev = make_device(W, H)
    tex, levels = random_texture(dev, (64, 64), 0, seed=5)
    dev.SetTexture(0, tex)
    dev.SetSamplerState(0, D3DSAMP_MINFILTER, D3DTEXF_ANISOTROPIC)
    dev.SetSamplerState(0, D3DSAMP_MAGFILTER, D3DTEXF_LINEAR)
    dev.SetSamplerState(0, D3DSAMP_MIPFILTER, D3DTEXF_LINEAR)
    dev.SetSamplerState(0, D3DSAMP_MAXANISOTROPY, 4)
    # u runs 3 x faster than v: 3 taps along u
    v = draw_quad(dev, 0.0, 3.0, 0.0, 16 / 24)
    model = texmodel.Model(levels, min="anisotropic", mag="linear", mip="linear", max_aniso=4)
    compare(dev, model, v, tol=1, boundary_guard=False)


@pytest.mark.skipif(hal_samples_textures(), reason="the C device samples textures")
def test_the_hal_refuses_to_draw_untextured():
    dev = new_device(W, H)
    tex, _ = random_texture(dev, (4, 4), 1, seed=1)
    dev.SetTexture(0, tex)
    with pytest.raises(D3DError) as e:
        draw_quad(dev, 0, 1, 0, 1)
    assert e.value.hr == E_NOTIMPL and "does not sample textures yet" in str(e.value)
    dev.SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_SELECTARG2)      # reads only the diffuse colour
    dev.SetTextureStageState(0, D3DTSS_ALPHAOP, D3DTOP_SELECTARG2)
    draw_quad(dev, 0, 1, 0, 1)
    assert tuple(frame(dev)[3, 3]) == (255, 255, 255, 255)


@pytest.mark.parametrize("mip", ["point", "linear"])
def test_perspective_quads_give_each_pixel_its_own_level(make_device, mip):
    """rhw falls from 1 to 1/8 across the quad, so u and v are projective functions of the
    screen position, each triangle its own (its corners' u/w, v/w and 1/w planes); the level of
    detail comes from the differences across the 2x2 quad, the triangle's planes extended to
    the quad's pixels outside it (docs/behaviour.md §13.3), and changes along the rows."""
    dev = make_device(W, H)
    tex, levels = random_texture(dev, (64, 64), 0, seed=8)
    dev.SetTexture(0, tex)
    dev.SetSamplerState(0, D3DSAMP_MINFILTER, D3DTEXF_LINEAR)
    dev.SetSamplerState(0, D3DSAMP_MAGFILTER, D3DTEXF_LINEAR)
    dev.SetSamplerState(0, D3DSAMP_MIPFILTER, _FILT[mip])
    v = np.zeros(4, DT)
    v["x"] = [-0.5, W - 0.5, -0.5, W - 0.5]
    v["y"] = [-0.5, -0.5, H - 0.5, H - 0.5]
    v["z"], v["c"] = 0.5, 0xFFFFFFFF
    v["rhw"] = [1.0, 0.125, 1.0, 0.125]
    v["u"], v["v"] = [0.0, 4.0, 0.0, 4.0], [0.0, 0.0, 0.5, 0.5]
    dev.SetFVF(FVF)
    dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0xFF000000, 1.0, 0)
    dev.DrawPrimitiveUP(D3DPT_TRIANGLESTRIP, 2, v, DT.itemsize)
    got = frame(dev)
    model = texmodel.Model(levels, mag="linear", min="linear", mip=mip)
    corners = [[float(c) for c in (v["x"][k], v["y"][k], v["rhw"][k], v["u"][k], v["v"][k])] for k in range(4)]

    def at(tri, px, py):
        """(u, v) at pixel centre (px, py) from a triangle's planes (screen barycentrics,
        then the perspective weights l_k rhw_k)."""
        (x0, y0, *_), (x1, y1, *_), (x2, y2, *_) = tri
        area = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0)
        l1 = ((px - x0) * (y2 - y0) - (x2 - x0) * (py - y0)) / area
        l2 = ((x1 - x0) * (py - y0) - (px - x0) * (y1 - y0)) / area
        ls = (1 - l1 - l2, l1, l2)
        den = sum(l * c[2] for l, c in zip(ls, tri))
        return tuple(sum(l * c[2] * c[k] for l, c in zip(ls, tri)) / den for k in (3, 4))
    first, second = [corners[0], corners[1], corners[2]], [corners[1], corners[3], corners[2]]
    levels_seen = set()
    for y in range(H):
        for x in range(W):
            tri = first if (x + 0.5) / W + (y + 0.5) / H < 1 else second
            x0, y0 = x & ~1, y & ~1
            (ua, va), (ub, vb), (uc, vc) = at(tri, x0, y), at(tri, x0 + 1, y), at(tri, x, y0 + 1)
            ud, vd = at(tri, x, y0)
            dudx, dvdx, dudy, dvdy = ub - ua, vb - va, uc - ud, vc - vd
            u, vv = at(tri, x, y)
            want = model.sample(u, vv, dudx, dvdx, dudy, dvdy)
            levels_seen.add(round(math.log2(max(math.hypot(dudx, dvdx), math.hypot(dudy, dvdy)) * 64)))
            q = [math.floor(min(max(c, 0.0), 1.0) * 255.0 + 0.5) for c in want]
            assert np.abs(got[y, x].astype(int) - q).max() <= 1, (x, y, got[y, x], q)
    assert len(levels_seen) >= 3                      # the level really changes along the rows


def test_compare_refuses_to_capture_textured_draws():
    from d3d9emu.compare.capture import capture
    dev = new_device(W, H, devtype=D3DDEVTYPE_REF)
    tex, _ = random_texture(dev, (4, 4), 1, seed=2)
    dev.SetTexture(0, tex)
    with pytest.raises(D3DError, match="cannot capture textured draws"):
        capture(lambda: draw_quad(dev, 0, 1, 0, 1), "textured")
