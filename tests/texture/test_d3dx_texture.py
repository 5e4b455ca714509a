"""The D3DX texture functions: loading image files through Pillow (and DDS), the D3DX size,
level and format rules (Wine d3dx9 texture.c tests, run against native D3DX), filtering mip
chains, filling, saving, and clear errors for files that are not images."""
import numpy as np
import pytest
from PIL import Image

from d3d9emu import *
from d3d9emu.testing import make_device


@pytest.fixture
def dev():
    return make_device(8, 8)


def write_png(path, rgba):
    Image.fromarray(np.asarray(rgba, np.uint8), "RGBA").save(path)
    return str(path)


def test_create_from_png_rounds_up_to_powers_of_two_with_a_full_chain(dev, tmp_path):
    rng = np.random.default_rng(0)
    img = rng.integers(0, 256, (5, 3, 4), dtype=np.uint8)
    tex = D3DXCreateTextureFromFile(dev, write_png(tmp_path / "a.png", img))
    d = tex.GetLevelDesc(0)
    assert (d.Width, d.Height, d.Format, d.Pool) == (4, 8, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    assert tex.GetLevelCount() == 4                         # 4x8, 2x4, 1x2, 1x1


def test_create_from_file_ex_keeps_the_size_and_the_texels(dev, tmp_path):
    rng = np.random.default_rng(1)
    img = rng.integers(0, 256, (5, 3, 4), dtype=np.uint8)
    info = D3DXIMAGE_INFO()
    tex = D3DXCreateTextureFromFileEx(dev, write_png(tmp_path / "b.png", img), D3DX_DEFAULT_NONPOW2,
                                      D3DX_DEFAULT_NONPOW2, 1, 0, D3DFMT_UNKNOWN, D3DPOOL_MANAGED, D3DX_FILTER_NONE,
                                      D3DX_DEFAULT, 0, info, None)
    assert (info.Width, info.Height, info.ImageFileFormat) == (3, 5, D3DXIFF_PNG)
    assert tex.GetLevelCount() == 1
    assert np.array_equal(tex.GetSurfaceLevel(0).to_rgba(), img)


def test_colour_key_makes_matching_texels_transparent_black(dev, tmp_path):
    img = np.zeros((2, 2, 4), np.uint8)
    img[..., 3] = 255
    img[0, 0, :3] = (255, 0, 255)
    img[1, 1, :3] = (10, 20, 30)
    tex = D3DXCreateTextureFromFileEx(dev, write_png(tmp_path / "k.png", img), 2, 2, 1, 0, D3DFMT_UNKNOWN,
                                      D3DPOOL_MANAGED, D3DX_FILTER_NONE, D3DX_DEFAULT, 0xFFFF00FF, None, None)
    out = tex.GetSurfaceLevel(0).to_rgba()
    assert tuple(out[0, 0]) == (0, 0, 0, 0) and tuple(out[1, 1]) == (10, 20, 30, 255)


def test_files_that_are_not_images_are_invalid_data(dev, tmp_path):
    bad = tmp_path / "not.png"
    bad.write_bytes(b"this is not an image")
    with pytest.raises(D3DError) as e:
        D3DXCreateTextureFromFile(dev, str(bad))
    assert e.value.hr == D3DXERR_INVALIDDATA and "not an image" in str(e.value)
    with pytest.raises(D3DError) as e:
        D3DXCreateTextureFromFile(dev, str(tmp_path / "missing.png"))
    assert e.value.hr == D3DXERR_INVALIDDATA and "cannot read" in str(e.value)
    trunc = tmp_path / "trunc.dds"
    trunc.write_bytes(b"DDS " + b"\0" * 20)
    with pytest.raises(D3DError) as e:
        D3DXCreateTextureFromFile(dev, str(trunc))
    assert e.value.hr == D3DXERR_INVALIDDATA


def test_filter_texture_builds_the_box_chain(dev):
    tex = D3DXCreateTexture(dev, 4, 4, 0, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    assert tex.GetLevelCount() == 3
    rng = np.random.default_rng(4)
    bgra = rng.integers(0, 256, (4, 4, 4), dtype=np.uint8)
    lr = tex.LockRect(0, None, 0)
    lr.pBits[:4, :16] = bgra.reshape(4, 16)
    tex.UnlockRect(0)
    D3DXFilterTexture(tex, None, 0, D3DX_DEFAULT)
    lv1 = tex.LockRect(1, None, D3DLOCK_READONLY).pBits[:2, :8].reshape(2, 2, 4).astype(np.float64)
    tex.UnlockRect(1)
    b = bgra.astype(np.float64)
    mean = (b[0::2, 0::2] + b[1::2, 0::2] + b[0::2, 1::2] + b[1::2, 1::2]) / 4
    assert np.abs(lv1 - mean).max() <= 0.5 + 1e-9
    with pytest.raises(D3DError, match="SrcLevel 3"):
        D3DXFilterTexture(tex, None, 3, D3DX_DEFAULT)


def test_fill_texture_calls_back_at_texel_centres(dev):
    tex = D3DXCreateTexture(dev, 4, 2, 1, 0, D3DFMT_A8R8G8B8, D3DPOOL_MANAGED)
    seen = []

    def fn(out, coord, size, data):
        seen.append((coord.x, coord.y, size.x, size.y))
        out.x, out.y, out.z, out.w = coord.x, coord.y, 0.0, 1.0
    D3DXFillTexture(tex, fn, None)
    assert (0.125, 0.25, 0.25, 0.5) in seen and len(seen) == 8
    rgba = tex.GetSurfaceLevel(0).to_rgba()
    assert tuple(rgba[1, 3]) == (223, 191, 0, 255)          # (0.875, 0.75) to 8 bits


def test_save_dds_round_trips_every_level(dev, tmp_path):
    tex = D3DXCreateTexture(dev, 8, 8, 0, 0, D3DFMT_R5G6B5, D3DPOOL_MANAGED)
    rng = np.random.default_rng(9)
    for lv in range(tex.GetLevelCount()):
        d = tex.GetLevelDesc(lv)
        lr = tex.LockRect(lv, None, 0)
        lr.pBits[:d.Height, :2 * d.Width] = rng.integers(0, 256, (d.Height, 2 * d.Width), dtype=np.uint8)
        tex.UnlockRect(lv)
    path = str(tmp_path / "t.dds")
    D3DXSaveTextureToFile(path, D3DXIFF_DDS, tex, None)
    back = D3DXCreateTextureFromFileEx(dev, path, D3DX_DEFAULT, D3DX_DEFAULT, D3DX_FROM_FILE, 0, D3DFMT_FROM_FILE,
                                       D3DPOOL_MANAGED, D3DX_DEFAULT, D3DX_DEFAULT, 0, None, None)
    assert back.GetLevelDesc(0).Format == D3DFMT_R5G6B5 and back.GetLevelCount() == tex.GetLevelCount()
    for lv in range(tex.GetLevelCount()):
        a, b = tex.GetSurfaceLevel(lv), back.GetSurfaceLevel(lv)
        assert np.array_equal(a.raw(), b.raw())
        a.Release()
        b.Release()


@pytest.mark.parametrize("ext,pil,exact", [("bmp", "BMP", True), ("tga", "TGA", True), ("jpg", "JPEG", False)])
def test_rgb_files_become_x8r8g8b8(dev, tmp_path, ext, pil, exact):
    rng = np.random.default_rng(7)
    img = np.repeat(np.repeat(rng.integers(0, 256, (2, 2, 3), dtype=np.uint8), 4, axis=0), 4, axis=1)
    if not exact:
        img[...] = (200, 120, 40)                 # a flat colour: JPEG keeps it within a few steps
    path = str(tmp_path / ("rgb." + ext))
    Image.fromarray(img, "RGB").save(path, pil, **({"quality": 95} if pil == "JPEG" else {}))
    tex = D3DXCreateTextureFromFile(dev, path)
    assert tex.GetLevelDesc(0).Format == D3DFMT_X8R8G8B8 and tex.GetLevelCount() == 4
    got = tex.GetSurfaceLevel(0).to_rgba()
    assert (got[..., 3] == 255).all()
    diff = np.abs(got[..., :3].astype(int) - img).max()
    assert diff == 0 if exact else diff <= 4
    info = D3DXGetImageInfoFromFile(path)
    assert (info.Width, info.Height) == (8, 8)
