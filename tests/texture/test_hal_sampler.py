"""The C sampler (csrc/sampler.c through d3d9emu/hal_sampler.py) against the reference
device's (d3d9emu/ref/sampler.py) over random coordinates, derivatives and states: within
1/255 everywhere (the C blends float32 texels; the reference float64)."""
import numpy as np
import pytest

from d3d9emu import *
from d3d9emu import hal_sampler
from d3d9emu._ffi import lib
from d3d9emu.ref import sampler as ref_sampler
from d3d9emu.testing import make_device

ADDR = [D3DTADDRESS_WRAP, D3DTADDRESS_MIRROR, D3DTADDRESS_CLAMP, D3DTADDRESS_BORDER, D3DTADDRESS_MIRRORONCE]


def states(**kw):
    st = np.zeros(14, np.uint32)
    st[D3DSAMP_ADDRESSU] = st[D3DSAMP_ADDRESSV] = D3DTADDRESS_WRAP
    st[D3DSAMP_MAGFILTER] = st[D3DSAMP_MINFILTER] = D3DTEXF_POINT
    st[D3DSAMP_MAXANISOTROPY] = 1
    for k, v in kw.items():
        st[getattr(lib, "D3DSAMP_" + k.upper())] = v
    return st


def random_texture(seed, w=16, h=8, levels=0, fmt=D3DFMT_A8R8G8B8):
    dev = make_device(4, 4)
    rng = np.random.default_rng(seed)
    tex = dev.CreateTexture(w, h, levels, 0, fmt, D3DPOOL_MANAGED, None)
    for lv in range(tex.GetLevelCount()):
        d = tex.GetLevelDesc(lv)
        lr = tex.LockRect(lv, None, 0)
        row = lr.pBits.shape[1] if fmt != D3DFMT_A8R8G8B8 else 4 * d.Width
        lr.pBits[:d.Height, :row] = rng.integers(0, 256, (d.Height, row), dtype=np.uint8)
        tex.UnlockRect(lv)
    return tex


@pytest.mark.parametrize("seed", range(12))
def test_c_sampler_matches_the_reference_within_one_step(seed):
    rng = np.random.default_rng(100 + seed)
    tex = random_texture(seed, *[(16, 8), (5, 7), (32, 32)][seed % 3])
    filt = [D3DTEXF_POINT, D3DTEXF_LINEAR, D3DTEXF_ANISOTROPIC][seed % 3]
    st = states(addressu=ADDR[seed % 5], addressv=ADDR[(seed + 2) % 5], bordercolor=0x80FF4020,
                magfilter=[D3DTEXF_POINT, D3DTEXF_LINEAR][seed % 2], minfilter=filt,
                mipfilter=[D3DTEXF_NONE, D3DTEXF_POINT, D3DTEXF_LINEAR][(seed // 2) % 3],
                maxmiplevel=seed % 2, maxanisotropy=1 + seed % 8, srgbtexture=int(seed == 7))
    n = 3000
    scale = 10.0 ** rng.integers(0, 4, n)                      # up to 1000: far outside [0, 1]
    uv = (rng.uniform(-1, 1, (n, 2)) * scale[:, None]).astype(np.float32)
    d = (rng.standard_normal((n, 4)) * 10.0 ** rng.uniform(-3, 0, (n, 1))).astype(np.float32)
    desc = hal_sampler.SamplerDesc(tex, st)
    c = hal_sampler.sample(desc, uv, d)
    r = ref_sampler.sample(tex, st, uv.astype(np.float64), d[:, :2].astype(np.float64), d[:, 2:].astype(np.float64))
    err = np.abs(c.astype(np.float64) - r)
    # the C sampler computes in double like the reference, so the two agree to the float32
    # rounding of the result (measured: 6e-8 at most over these 36,000 samples) - far inside
    # the 1/255 the HAL is allowed
    assert err.max() < 1e-6, err.max()


def test_explicit_lod_and_bias():
    tex = random_texture(3, 32, 32)
    st = states(minfilter=D3DTEXF_LINEAR, magfilter=D3DTEXF_LINEAR, mipfilter=D3DTEXF_LINEAR, mipmaplodbias=0x3F000000)
    uv = np.random.default_rng(1).uniform(0, 1, (500, 2)).astype(np.float32)
    lod = np.linspace(-1, 6, 500).astype(np.float32)
    desc = hal_sampler.SamplerDesc(tex, st)
    c = hal_sampler.sample(desc, uv, lod=lod)
    r = ref_sampler.sample(tex, st, uv, np.zeros((500, 2)), np.zeros((500, 2)), lod=lod)
    assert np.abs(c - r).max() < 1e-5
    zeros = np.zeros((500, 4), np.float32)
    bias = np.full(500, 2.5, np.float32)
    c = hal_sampler.sample(desc, uv, zeros + [0.03, 0, 0, 0.03], bias=bias)
    r = ref_sampler.sample(tex, st, uv, zeros[:, :2] + [0.03, 0], zeros[:, :2] + [0, 0.03], bias=bias)
    assert np.abs(c - r).max() < 1e-5


def test_descriptors_are_validated():
    tex = random_texture(0)
    with pytest.raises(D3DError, match="address mode"):
        hal_sampler.SamplerDesc(tex, states(addressu=9))
    desc = hal_sampler.SamplerDesc(tex, states())
    desc.c.level_count = 0                                      # a broken descriptor: C refuses it
    with pytest.raises(D3DError, match="refused"):
        hal_sampler.sample(desc, np.zeros((1, 2)), np.zeros((1, 4)))
    with pytest.raises(ValueError):
        hal_sampler.sample(hal_sampler.SamplerDesc(tex, states()), np.zeros((2, 2)), np.zeros((1, 4)))
