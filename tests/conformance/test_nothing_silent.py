"""Nothing silent: a draw relying on a render state d3d9emu does not emulate is reported (a
D3D9EmuWarning once per state, D3DERR_NOTAVAILABLE in strict mode), and strict mode applies
the Windows rules the default mode relaxes (docs/behaviour.md §14)."""
import warnings

import numpy as np
import pytest

from helpers import draw_tl, tl_vertices
from d3d9emu import *
from d3d9emu._ffi import lib
from d3d9emu.testing import make_device

TRI = tl_vertices([(0, 0), (8, 0), (0, 8)])


def unmodelled_states():
    """Every render state the table in csrc/render_states.h marks as stored, not emulated."""
    out = []
    for s in range(lib.D3D9EMU_RENDER_STATE_SLOTS):
        info = lib.d3d9emu_render_state_info(s)
        if info and not info & (lib.D3D9EMU_RS_USED | lib.D3D9EMU_RS_NO_EFFECT):
            out.append(s)
    return out


def test_the_table_has_unmodelled_states():
    assert D3DRS_FOGENABLE in unmodelled_states()
    assert D3DRS_LIGHTING not in unmodelled_states() and D3DRS_DITHERENABLE not in unmodelled_states()


@pytest.mark.parametrize("state", unmodelled_states())
def test_every_unmodelled_state_is_reported(state, device):
    """Set away from its default, each such state makes the next draw warn, naming it, once."""
    default = device.GetRenderState(state)
    info = lib.d3d9emu_render_state_info(state)
    value = 2.5 if info & lib.D3D9EMU_RS_FLOAT else (default ^ 1)
    device.SetRenderState(state, value)
    name = ffi_name(state)
    with pytest.warns(D3D9EmuWarning, match=name):
        draw_tl(device, D3DPT_TRIANGLELIST, TRI)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        draw_tl(device, D3DPT_TRIANGLELIST, TRI)           # once per state and device
    device.SetRenderState(D3DRS_CLIPPING, FALSE)             # NO_EFFECT states are not reported


def ffi_name(state):
    from d3d9emu._ffi import ffi
    return ffi.string(lib.d3d9emu_render_state_name(state)).decode()


def test_back_at_default_is_not_reported(device):
    device.SetRenderState(D3DRS_FOGENABLE, TRUE)
    device.SetRenderState(D3DRS_FOGENABLE, FALSE)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        draw_tl(device, D3DPT_TRIANGLELIST, TRI)


def test_strict_mode_refuses_unmodelled_states(device):
    device.set_options(strict=True)
    device.SetRenderState(D3DRS_FOGENABLE, TRUE)             # setting is fine, as on Windows
    device.BeginScene()
    with pytest.raises(D3DError) as e:
        draw_tl(device, D3DPT_TRIANGLELIST, TRI)
    assert e.value.hr == D3DERR_NOTAVAILABLE and "D3DRS_FOGENABLE" in str(e.value)


def test_strict_mode_from_the_environment(monkeypatch):
    monkeypatch.setenv("D3D9EMU_STRICT", "1")
    dev = make_device(8, 8)
    with pytest.raises(D3DError) as e:
        draw_tl(dev, D3DPT_TRIANGLELIST, TRI)                # outside BeginScene
    assert e.value.hr == D3DERR_INVALIDCALL and "BeginScene" in str(e.value)
    monkeypatch.setenv("D3D9EMU_STRICT", "0")
    draw_tl(make_device(8, 8), D3DPT_TRIANGLELIST, TRI)     # the default mode allows it


def test_strict_draws_need_a_scene(device):
    draw_tl(device, D3DPT_TRIANGLELIST, TRI)                 # lenient by default
    device.set_options(strict=True)
    with pytest.raises(D3DError, match="BeginScene"):
        draw_tl(device, D3DPT_TRIANGLELIST, TRI)
    device.BeginScene()
    draw_tl(device, D3DPT_TRIANGLELIST, TRI)
    device.EndScene()


def test_strict_draw_from_a_locked_buffer(device):
    vb = device.CreateVertexBuffer(3 * 20, 0, D3DFVF_XYZRHW | D3DFVF_DIFFUSE, D3DPOOL_MANAGED)
    vb.Lock(0, 0, 0)[:] = np.frombuffer(TRI.tobytes(), np.uint8)
    device.SetFVF(D3DFVF_XYZRHW | D3DFVF_DIFFUSE)
    device.SetStreamSource(0, vb, 0, 20)
    device.BeginScene()
    device.DrawPrimitive(D3DPT_TRIANGLELIST, 0, 1)           # still locked: lenient by default
    device.set_options(strict=True)
    with pytest.raises(D3DError, match="still locked"):
        device.DrawPrimitive(D3DPT_TRIANGLELIST, 0, 1)
    vb.Unlock()
    device.DrawPrimitive(D3DPT_TRIANGLELIST, 0, 1)
    ib = device.CreateIndexBuffer(6, 0, D3DFMT_INDEX16, D3DPOOL_MANAGED)
    ib.Lock(0, 0, 0)[:] = [0, 1, 2]
    device.SetIndices(ib)
    with pytest.raises(D3DError, match="index buffer that is still locked"):
        device.DrawIndexedPrimitive(D3DPT_TRIANGLELIST, 0, 0, 3, 0, 1)
    ib.Unlock()
    device.DrawIndexedPrimitive(D3DPT_TRIANGLELIST, 0, 0, 3, 0, 1)
    device.EndScene()


@pytest.mark.parametrize("flags", [0, D3DPRESENTFLAG_LOCKABLE_BACKBUFFER])
def test_strict_back_buffer_lock(flags):
    """Windows refuses LockRect on a back buffer created without LOCKABLE_BACKBUFFER; the
    default mode allows it (headless capture), strict mode refuses it."""
    d3d = Direct3DCreate9(D3D_SDK_VERSION)
    pp = D3DPRESENT_PARAMETERS()
    pp.BackBufferWidth = pp.BackBufferHeight = 8
    pp.BackBufferFormat, pp.SwapEffect, pp.Windowed, pp.Flags = D3DFMT_X8R8G8B8, D3DSWAPEFFECT_DISCARD, True, flags
    dev = d3d.CreateDevice(0, D3DDEVTYPE_HAL, None, D3DCREATE_HARDWARE_VERTEXPROCESSING, pp)
    bb = dev.GetBackBuffer(0, 0, D3DBACKBUFFER_TYPE_MONO)
    bb.LockRect(None, 0)
    bb.UnlockRect()
    dev.set_options(strict=True)
    if flags:
        bb.LockRect(None, 0)
        bb.UnlockRect()
    else:
        with pytest.raises(D3DError) as e:
            bb.LockRect(None, 0)
        assert e.value.hr == D3DERR_INVALIDCALL
    bb.to_rgba()                                             # d3d9emu's own read-back still works
