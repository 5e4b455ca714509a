"""IDirect3DTexture9, SetTexture / GetTexture, sampler and texture-stage states: the API rules
(docs/behaviour.md §13.1-13.2), with the evidence each rule has."""
import numpy as np
import pytest

from d3d9emu import *
from d3d9emu.testing import make_device


@pytest.fixture
def dev():
    return make_device(8, 8)


def test_levels_zero_is_the_full_chain(dev):
    t = dev.CreateTexture(64, 16, 0, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED, None)
    assert t.GetLevelCount() == 7                          # 64, 32, 16, 8, 4, 2, 1
    sizes = [(t.GetLevelDesc(i).Width, t.GetLevelDesc(i).Height) for i in range(7)]
    assert sizes == [(64, 16), (32, 8), (16, 4), (8, 2), (4, 1), (2, 1), (1, 1)]
    d = t.GetLevelDesc(3)
    assert (d.Format, d.Type, d.Pool) == (D3DFMT_A8R8G8B8, D3DRTYPE_SURFACE, D3DPOOL_MANAGED)
    assert dev.CreateTexture(32, 32, 3, 0, D3DFMT_X8R8G8B8, D3DPOOL_MANAGED, None).GetLevelCount() == 3


def test_lock_rect_is_a_zero_copy_view_of_the_level(dev):
    t = dev.CreateTexture(4, 4, 2, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED, None)
    lr = t.LockRect(1, None, 0)
    assert lr.Pitch >= 2 * 4
    lr.pBits[1, 4:8] = [0x10, 0x20, 0x30, 0x40]            # texel (1, 1) of the 2x2 level: B, G, R, A
    t.UnlockRect(1)
    rgba = t.GetSurfaceLevel(1).to_rgba()
    assert tuple(rgba[1, 1]) == (0x30, 0x20, 0x10, 0x40)
    again = t.LockRect(1, None, D3DLOCK_READONLY)
    assert again.pBits[1, 6] == 0x30
    t.UnlockRect(1)


def test_lock_rules(dev):
    t = dev.CreateTexture(8, 8, 0, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED, None)
    t.LockRect(0, None, 0)
    with pytest.raises(D3DError) as e:
        t.LockRect(0, None, 0)
    assert e.value.hr == D3DERR_INVALIDCALL and "already locked" in str(e.value)
    t.LockRect(1, None, 0)                                 # another level locks on its own
    t.UnlockRect(1)
    t.UnlockRect(0)
    with pytest.raises(D3DError, match="not locked"):
        t.UnlockRect(0)
    with pytest.raises(D3DError, match="level 4 of a texture with 4 levels"):
        t.LockRect(4, None, 0)
    with pytest.raises(D3DError, match="outside"):
        t.LockRect(0, RECT(0, 0, 9, 4), 0)
    default = dev.CreateTexture(8, 8, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_DEFAULT, None)
    with pytest.raises(D3DError, match="DYNAMIC"):
        default.LockRect(0, None, 0)


def test_bad_creation(dev):
    with pytest.raises(D3DError) as e:
        dev.CreateTexture(8, 8, 1, 0, D3DFMT_D24S8, D3DPOOL_MANAGED, None)
    assert e.value.hr == D3DERR_NOTAVAILABLE and "not a texture format" in str(e.value)
    caps = dev.GetDeviceCaps()
    with pytest.raises(D3DError, match="MaxTextureWidth"):
        dev.CreateTexture(caps.MaxTextureWidth + 1, 8, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED, None)
    with pytest.raises(D3DError, match="at most 4"):
        dev.CreateTexture(8, 8, 5, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED, None)
    with pytest.raises(D3DError, match="D3DPOOL_DEFAULT"):
        dev.CreateTexture(8, 8, 1, D3DUSAGE_RENDERTARGET, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED, None)
    # Wine device.c test_mipmap_gen (on Windows): autogen with more than one level fails
    with pytest.raises(D3DError, match="AUTOGENMIPMAP"):
        dev.CreateTexture(8, 8, 2, D3DUSAGE_AUTOGENMIPMAP, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED, None)


def test_set_texture_does_not_add_a_reference_get_texture_does(dev):
    # Wine device.c test_refcount (run on Windows): "SetTexture should not increase refcounts"
    t = dev.CreateTexture(4, 4, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED, None)
    assert t.AddRef() == 2 and t.Release() == 1
    dev.SetTexture(0, t)
    assert t.AddRef() == 2 and t.Release() == 1
    got = dev.GetTexture(0)
    assert got is t and t.Release() == 1
    dev.SetTexture(0, None)
    assert dev.GetTexture(0) is None
    with pytest.raises(D3DError, match="sampler 16 is not"):
        dev.SetTexture(16, t)
    dev.SetTexture(D3DVERTEXTEXTURESAMPLER0, t)
    assert dev.GetTexture(D3DVERTEXTEXTURESAMPLER0) is t
    t.Release()
    with pytest.raises(D3DError, match="needs a texture"):
        dev.SetTexture(0, dev.GetBackBuffer(0, 0, 0))


def test_surface_level_shares_the_texture_count(dev):
    t = dev.CreateTexture(4, 4, 2, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED, None)
    s = t.GetSurfaceLevel(1)
    assert t.AddRef() == 3 and t.Release() == 2            # GetSurfaceLevel added one to the texture
    assert s.Release() == 1
    assert s.GetContainer() is t and t.Release() == 1


def test_sampler_state_defaults_and_round_trips(dev):
    # the D3D9 defaults (docs' D3DSAMPLERSTATETYPE page; Wine init_default_sampler_states)
    expect = {D3DSAMP_ADDRESSU: D3DTADDRESS_WRAP, D3DSAMP_ADDRESSV: D3DTADDRESS_WRAP,
              D3DSAMP_ADDRESSW: D3DTADDRESS_WRAP, D3DSAMP_BORDERCOLOR: 0, D3DSAMP_MAGFILTER: D3DTEXF_POINT,
              D3DSAMP_MINFILTER: D3DTEXF_POINT, D3DSAMP_MIPFILTER: D3DTEXF_NONE, D3DSAMP_MIPMAPLODBIAS: 0,
              D3DSAMP_MAXMIPLEVEL: 0, D3DSAMP_MAXANISOTROPY: 1, D3DSAMP_SRGBTEXTURE: 0, D3DSAMP_ELEMENTINDEX: 0,
              D3DSAMP_DMAPOFFSET: 0}
    for s in (0, 15, D3DDMAPSAMPLER, D3DVERTEXTEXTURESAMPLER3):
        for t, v in expect.items():
            assert dev.GetSamplerState(s, t) == v
    dev.SetSamplerState(3, D3DSAMP_ADDRESSU, D3DTADDRESS_MIRRORONCE)
    dev.SetSamplerState(3, D3DSAMP_BORDERCOLOR, 0x80FF0000)
    dev.SetSamplerState(3, D3DSAMP_MIPMAPLODBIAS, -0.5)
    assert dev.GetSamplerState(3, D3DSAMP_ADDRESSU) == D3DTADDRESS_MIRRORONCE
    assert dev.GetSamplerState(3, D3DSAMP_BORDERCOLOR) == 0x80FF0000
    assert dev.GetSamplerState(3, D3DSAMP_MIPMAPLODBIAS) == 0xBF000000
    assert dev.GetSamplerState(2, D3DSAMP_ADDRESSU) == D3DTADDRESS_WRAP
    with pytest.raises(D3DError, match="ADDRESSU"):
        dev.SetSamplerState(0, D3DSAMP_ADDRESSU, 6)
    with pytest.raises(D3DError, match="D3DSAMP_MINFILTER"):
        dev.SetSamplerState(0, D3DSAMP_MINFILTER, D3DTEXF_GAUSSIANQUAD)
    with pytest.raises(D3DError, match="not a D3DSAMPLERSTATETYPE"):
        dev.SetSamplerState(0, 14, 0)
    with pytest.raises(TypeError):
        dev.SetSamplerState(0, D3DSAMP_ADDRESSU, 1.0)


def test_texture_stage_state_defaults_and_round_trips(dev):
    assert dev.GetTextureStageState(0, D3DTSS_COLOROP) == D3DTOP_MODULATE
    assert dev.GetTextureStageState(0, D3DTSS_ALPHAOP) == D3DTOP_SELECTARG1
    for k in range(1, 8):
        assert dev.GetTextureStageState(k, D3DTSS_COLOROP) == D3DTOP_DISABLE
        assert dev.GetTextureStageState(k, D3DTSS_ALPHAOP) == D3DTOP_DISABLE
        assert dev.GetTextureStageState(k, D3DTSS_TEXCOORDINDEX) == k
    assert dev.GetTextureStageState(5, D3DTSS_COLORARG1) == D3DTA_TEXTURE
    assert dev.GetTextureStageState(5, D3DTSS_COLORARG2) == D3DTA_CURRENT
    assert dev.GetTextureStageState(5, D3DTSS_RESULTARG) == D3DTA_CURRENT
    dev.SetTextureStageState(1, D3DTSS_COLORARG1, D3DTA_TFACTOR | D3DTA_COMPLEMENT)
    assert dev.GetTextureStageState(1, D3DTSS_COLORARG1) == D3DTA_TFACTOR | D3DTA_COMPLEMENT
    dev.SetTextureStageState(1, D3DTSS_TEXCOORDINDEX, D3DTSS_TCI_CAMERASPACENORMAL | 2)
    dev.SetTextureStageState(1, D3DTSS_BUMPENVMAT00, 0.5)
    assert dev.GetTextureStageState(1, D3DTSS_BUMPENVMAT00) == 0x3F000000
    with pytest.raises(D3DError, match="stage 8"):
        dev.SetTextureStageState(8, D3DTSS_COLOROP, D3DTOP_DISABLE)
    with pytest.raises(D3DError, match="COLOROP"):
        dev.SetTextureStageState(0, D3DTSS_COLOROP, 27)
    with pytest.raises(D3DError, match="RESULTARG"):
        dev.SetTextureStageState(0, D3DTSS_RESULTARG, D3DTA_TEXTURE)
    with pytest.raises(TypeError):
        dev.SetTextureStageState(0, D3DTSS_COLOROP, 1.0)


def test_autogen_texture_shows_one_level_and_builds_the_box_chain(dev):
    t = dev.CreateTexture(4, 4, 0, D3DUSAGE_AUTOGENMIPMAP, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED, None)
    assert t.GetLevelCount() == 1
    with pytest.raises(D3DError):
        t.GetSurfaceLevel(1)
    rng = np.random.default_rng(3)
    texels = rng.integers(0, 256, (4, 4, 4), dtype=np.uint8)
    lr = t.LockRect(0, None, 0)
    lr.pBits[:4, :16] = texels.reshape(4, 16)
    t.UnlockRect(0)
    t.GenerateMipSubLevels()
    hidden = t.sampling_levels()
    assert len(hidden) == 3
    # independently: each texel of level 1 is the mean of its 2x2 block of level 0, rounded to
    # nearest (a tie may go either way in float arithmetic)
    lv0 = texels.astype(np.float64)
    mean = (lv0[0::2, 0::2] + lv0[1::2, 0::2] + lv0[0::2, 1::2] + lv0[1::2, 1::2]) / 4.0
    bgra1 = np.asarray(hidden[1].raw()).reshape(2, 2, 4).astype(np.float64)
    assert np.abs(bgra1 - mean).max() <= 0.5 + 1e-9
    lv1 = bgra1
    assert abs(float(np.asarray(hidden[2].raw()).reshape(4)[0]) - lv1[..., 0].mean()) <= 0.5 + 1e-9


def test_formats_decode_by_their_definitions(dev):
    cases = [
        (D3DFMT_R5G6B5, np.array([0xF800 | 0x0001], "<u2"), (1.0, 0.0, 1 / 31, 1.0)),
        (D3DFMT_L8, np.array([51], np.uint8), (0.2, 0.2, 0.2, 1.0)),
        (D3DFMT_A8, np.array([102], np.uint8), (0.0, 0.0, 0.0, 0.4)),
        (D3DFMT_A8L8, np.array([0x3366], "<u2"), (0x66 / 255, 0x66 / 255, 0x66 / 255, 0x33 / 255)),
        (D3DFMT_A1R5G5B5, np.array([0x8000 | (31 << 10)], "<u2"), (1.0, 0.0, 0.0, 1.0)),
        (D3DFMT_A4R4G4B4, np.array([0x5F00], "<u2"), (1.0, 0.0, 0.0, 5 / 15)),
    ]
    for fmt, raw, expect in cases:
        t = dev.CreateTexture(1, 1, 1, 0, fmt, D3DPOOL_MANAGED, None)
        lr = t.LockRect(0, None, 0)
        lr.pBits[0, :raw.nbytes] = raw.view(np.uint8)
        t.UnlockRect(0)
        got = t.GetSurfaceLevel(0).to_float()[0, 0]
        assert np.allclose(got, expect), (fmt, got, expect)


def test_dxt1_block_decodes_by_the_s3tc_rules(dev):
    t = dev.CreateTexture(4, 4, 1, 0, D3DFMT_DXT1, D3DPOOL_MANAGED, None)
    # c0 = pure red (0xF800) > c1 = pure blue (0x001F): four colours; texel k uses index k % 4
    idx = sum((k % 4) << (2 * k) for k in range(16))
    block = np.array([0xF800, 0x001F], "<u2").tobytes() + np.array([idx], "<u4").tobytes()
    lr = t.LockRect(0, None, 0)
    lr.pBits[0, :8] = np.frombuffer(block, np.uint8)
    t.UnlockRect(0)
    img = t.GetSurfaceLevel(0).to_float()
    assert np.allclose(img[0, 0], (1, 0, 0, 1)) and np.allclose(img[0, 1], (0, 0, 1, 1))
    assert np.allclose(img[0, 2], (2 / 3, 0, 1 / 3, 1)) and np.allclose(img[3, 3], (1 / 3, 0, 2 / 3, 1))
    with pytest.raises(D3DError, match="4x4 blocks"):
        t.LockRect(0, RECT(1, 0, 4, 4), 0)


def test_state_blocks_hold_textures_and_texture_states(dev):
    # Wine stateblock.c (on Windows): ALL holds the textures, PIXELSTATE the pixel
    # texture-stage / sampler states, VERTEXSTATE TEXCOORDINDEX and DMAPOFFSET
    t = dev.CreateTexture(2, 2, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED, None)
    all_ = dev.CreateStateBlock(D3DSBT_ALL)
    pixel = dev.CreateStateBlock(D3DSBT_PIXELSTATE)
    vertex = dev.CreateStateBlock(D3DSBT_VERTEXSTATE)
    dev.SetTexture(0, t)
    dev.SetSamplerState(2, D3DSAMP_ADDRESSU, D3DTADDRESS_CLAMP)
    dev.SetTextureStageState(1, D3DTSS_COLOROP, D3DTOP_ADD)
    dev.SetTextureStageState(1, D3DTSS_TEXCOORDINDEX, 3)
    vertex.Apply()
    assert dev.GetTextureStageState(1, D3DTSS_TEXCOORDINDEX) == 1
    assert dev.GetTextureStageState(1, D3DTSS_COLOROP) == D3DTOP_ADD
    pixel.Apply()
    assert dev.GetTextureStageState(1, D3DTSS_COLOROP) == D3DTOP_DISABLE
    assert dev.GetSamplerState(2, D3DSAMP_ADDRESSU) == D3DTADDRESS_WRAP
    assert dev.GetTexture(0) is t and t.Release() == 1           # textures are in ALL only
    all_.Apply()
    assert dev.GetTexture(0) is None
    dev.BeginStateBlock()
    dev.SetSamplerState(2, D3DSAMP_MAGFILTER, D3DTEXF_LINEAR)
    rec = dev.EndStateBlock()
    assert dev.GetSamplerState(2, D3DSAMP_MAGFILTER) == D3DTEXF_POINT   # recorded, not applied
    rec.Apply()
    assert dev.GetSamplerState(2, D3DSAMP_MAGFILTER) == D3DTEXF_LINEAR
