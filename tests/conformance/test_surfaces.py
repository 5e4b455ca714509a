"""Frames out: LockRect, to_rgba, D3DXSaveSurfaceToFile (PNG, BMP), Jupyter, capture."""
import io
import os

import numpy as np
import pytest
from PIL import Image

from helpers import clear, draw_tl, make_device, tl_vertices
from d3d9emu import *


def scene(dev):
    clear(dev, 0xFF102030)
    draw_tl(dev, D3DPT_TRIANGLESTRIP, tl_vertices([(2, 2), (6, 2), (2, 6), (6, 6)], 0xFFFF8000))


def test_lockrect_is_zero_copy(device):
    scene(device)
    s = device.GetBackBuffer(0, 0, D3DBACKBUFFER_TYPE_MONO)
    lr = s.LockRect(None, D3DLOCK_READONLY)
    assert lr.Pitch == 64 * 4 and lr.pBits.shape == (64, 256)
    px = lr.pBits.view(np.uint32)
    assert px[3, 3] == 0xFFFF8000 and px[0, 0] == 0xFF102030
    lr.pBits.view(np.uint32)[0, 0] = 0xFF00FF00           # writes go straight to the surface
    s.UnlockRect()
    assert tuple(s.to_rgba()[0, 0]) == (0, 255, 0, 255)
    r = RECT()
    r.left, r.top, r.right, r.bottom = 2, 2, 6, 6
    lr = s.LockRect(r, 0)
    assert lr.pBits.shape == (4, 16) and (lr.pBits.view(np.uint32) == 0xFFFF8000).all()
    s.UnlockRect()


@pytest.mark.parametrize("fmt,order,opaque", [
    (D3DFMT_A8R8G8B8, [2, 1, 0, 3], False), (D3DFMT_X8R8G8B8, [2, 1, 0, 3], True),
    (D3DFMT_A8B8G8R8, [0, 1, 2, 3], False), (D3DFMT_X8B8G8R8, [0, 1, 2, 3], True)])
def test_to_rgba_32bit_formats(device, fmt, order, opaque):
    # 37 pixels: rows padded to the 64-byte pitch; alpha kept except in the X8 formats
    s = device.CreateOffscreenPlainSurface(37, 5, fmt, D3DPOOL_SYSTEMMEM)
    lr = s.LockRect(None, 0)
    lr.pBits[:] = np.random.default_rng(5).integers(0, 256, lr.pBits.shape, dtype=np.uint8)
    want = lr.pBits[:, :37 * 4].reshape(5, 37, 4)[:, :, order].copy()
    s.UnlockRect()
    if opaque:
        want[..., 3] = 255
    got = s.to_rgba()
    assert got.shape == (5, 37, 4) and got.dtype == np.uint8 and got.flags.c_contiguous
    assert np.array_equal(got, want)


def test_to_rgba_refuses_depth_surfaces(device):
    with pytest.raises(D3DError):
        device.GetDepthStencilSurface().to_rgba()


@pytest.mark.parametrize("fmt,ext", [(D3DXIFF_PNG, "png"), (D3DXIFF_BMP, "bmp")])
def test_save_surface(tmp_path, fmt, ext):
    dev = make_device(16, 8)
    scene(dev)
    s = dev.GetBackBuffer(0, 0, D3DBACKBUFFER_TYPE_MONO)
    path = tmp_path / ("f." + ext)
    D3DXSaveSurfaceToFile(str(path), fmt, s, None, None)
    img = np.asarray(Image.open(path).convert("RGBA"))
    assert img.shape == (8, 16, 4)
    assert tuple(img[3, 3]) == (0xFF, 0x80, 0x00, 0xFF) and tuple(img[0, 0]) == (0x10, 0x20, 0x30, 0xFF)
    r = RECT()
    r.left, r.top, r.right, r.bottom = 2, 2, 6, 6
    D3DXSaveSurfaceToFile(str(path), fmt, s, None, r)
    assert Image.open(path).size == (4, 4)
    with pytest.raises(D3DError):
        D3DXSaveSurfaceToFile(str(path), D3DXIFF_DDS, s, None, None)


def test_x8r8g8b8_saves_rgb():
    dev = make_device(8, 8, fmt=D3DFMT_X8R8G8B8)
    scene(dev)
    buf = dev.GetBackBuffer(0, 0, D3DBACKBUFFER_TYPE_MONO)._repr_png_()
    img = Image.open(io.BytesIO(buf))
    assert img.size == (8, 8) and np.asarray(img)[3, 3, :3].tolist() == [255, 128, 0]


def test_render_target_data_and_front_buffer(device):
    scene(device)
    rt = device.GetRenderTarget(0)
    dst = device.CreateOffscreenPlainSurface(64, 64, D3DFMT_A8R8G8B8, D3DPOOL_SYSTEMMEM)
    device.GetRenderTargetData(rt, dst)
    assert np.array_equal(dst.to_rgba(), rt.to_rgba())
    small = device.CreateOffscreenPlainSurface(32, 32, D3DFMT_A8R8G8B8, D3DPOOL_SYSTEMMEM)
    with pytest.raises(D3DError):
        device.GetRenderTargetData(rt, small)
    device.Present(None, None, None, None)
    clear(device, 0xFF000000)                      # the front buffer keeps the presented frame
    front = device.CreateOffscreenPlainSurface(64, 64, D3DFMT_A8R8G8B8, D3DPOOL_SYSTEMMEM)
    device.GetFrontBufferData(0, front)
    assert tuple(front.to_rgba()[3, 3]) == (255, 128, 0, 255)


def test_present_counts_and_captures(tmp_path, monkeypatch):
    monkeypatch.setenv("D3D9EMU_CAPTURE_DIR", str(tmp_path / "cap"))
    dev = make_device(8, 8)
    for k in range(3):
        clear(dev, 0xFF000000 | (k * 40))
        dev.Present(None, None, None, None)
    assert dev.frame_count == 3
    files = sorted(os.listdir(tmp_path / "cap"))
    assert files == ["frame_00001.png", "frame_00002.png", "frame_00003.png"]
    assert np.asarray(Image.open(tmp_path / "cap" / files[2]))[0, 0, 2] == 80
    dev.capture_frames(None)
    dev.Present(None, None, None, None)
    assert len(os.listdir(tmp_path / "cap")) == 3


def test_render_to_another_target(device):
    rt = device.CreateRenderTarget(32, 16, D3DFMT_A8R8G8B8, D3DMULTISAMPLE_NONE, 0, False)
    device.SetRenderTarget(0, rt)
    assert device.GetViewport().Width == 32            # SetRenderTarget resets the viewport
    device.SetDepthStencilSurface(None)
    device.Clear(0, None, D3DCLEAR_TARGET, 0xFF0000FF, 1.0, 0)
    draw_tl(device, D3DPT_TRIANGLESTRIP, tl_vertices([(0, 0), (4, 0), (0, 4), (4, 4)], 0xFFFFFFFF))
    img = rt.to_rgba()
    assert tuple(img[1, 1]) == (255, 255, 255, 255) and tuple(img[10, 10]) == (0, 0, 255, 255)


def test_render_target_larger_than_depth_surface_is_safe(device):
    # D3D9 leaves this undefined; d3d9emu never writes past the smaller depth surface
    big = device.CreateRenderTarget(128, 128, D3DFMT_A8R8G8B8, D3DMULTISAMPLE_NONE, 0, False)
    device.SetRenderTarget(0, big)           # the 64x64 auto depth surface stays bound
    device.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0xFF000000, 1.0, 0)
    draw_tl(device, D3DPT_TRIANGLESTRIP, tl_vertices([(0, 0), (128, 0), (0, 128), (128, 128)], 0xFFFFFFFF))
    img = big.to_rgba()
    assert img[10, 10, 0] == 255 and img[100, 100, 0] == 0
