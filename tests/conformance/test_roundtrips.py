"""Set/Get round trips, D3DXCOLOR where a D3DCOLOR goes, FVF <-> declaration conversion."""
import numpy as np
import pytest

from helpers import make_device
from d3d9emu import *


def test_render_state_roundtrip_and_conversions(device):
    device.SetRenderState(D3DRS_AMBIENT, 0x12345678)
    assert device.GetRenderState(D3DRS_AMBIENT) == 0x12345678
    device.SetRenderState(D3DRS_LIGHTING, False)
    assert device.GetRenderState(D3DRS_LIGHTING) == 0
    device.SetRenderState(D3DRS_POINTSIZE, 2.5)          # a float state takes a float
    assert device.GetRenderState(D3DRS_POINTSIZE) == FtoDW(2.5) == 0x40200000
    device.SetRenderState(D3DRS_STENCILREF, -1)          # negative ints wrap like DWORDs
    assert device.GetRenderState(D3DRS_STENCILREF) == 0xFFFFFFFF


@pytest.mark.parametrize("state", [0, 1, 6, 10, 210, 255, 300, 9999, -1])
def test_unknown_render_states_are_invalid_both_ways(device, state):
    # Set and Get agree, by the one table (csrc/render_states.h): a value that is not a
    # D3DRENDERSTATETYPE is bad input to both, as the debug runtime reports it
    with pytest.raises(D3DError) as e:
        device.SetRenderState(state, 5)
    assert e.value.hr == D3DERR_INVALIDCALL and "D3DRENDERSTATETYPE" in str(e.value)
    with pytest.raises(D3DError) as e:
        device.GetRenderState(state)
    assert e.value.hr == D3DERR_INVALIDCALL


def test_render_state_table_matches_the_constants():
    import d3d9emu
    from d3d9emu._ffi import ffi, lib
    names = {getattr(d3d9emu, n): n for n in dir(d3d9emu) if n.startswith("D3DRS_")}
    known = [s for s in range(lib.D3D9EMU_RENDER_STATE_SLOTS) if lib.d3d9emu_render_state_info(s)]
    assert sorted(names) == known                       # the table holds exactly the D3DRS_ values
    for s in known:
        assert ffi.string(lib.d3d9emu_render_state_name(s)).decode() == names[s]
    floats = {n for s, n in names.items() if lib.d3d9emu_render_state_info(s) & lib.D3D9EMU_RS_FLOAT}
    assert floats == {"D3DRS_FOGSTART", "D3DRS_FOGEND", "D3DRS_FOGDENSITY", "D3DRS_POINTSIZE", "D3DRS_POINTSIZE_MIN",
                      "D3DRS_POINTSCALE_A", "D3DRS_POINTSCALE_B", "D3DRS_POINTSCALE_C", "D3DRS_POINTSIZE_MAX",
                      "D3DRS_TWEENFACTOR", "D3DRS_SLOPESCALEDEPTHBIAS", "D3DRS_MINTESSELLATIONLEVEL",
                      "D3DRS_MAXTESSELLATIONLEVEL", "D3DRS_ADAPTIVETESS_X", "D3DRS_ADAPTIVETESS_Y",
                      "D3DRS_ADAPTIVETESS_Z", "D3DRS_ADAPTIVETESS_W", "D3DRS_DEPTHBIAS"}
    assert lib.d3d9emu_render_state_name(9999) == ffi.NULL


def test_a_float_for_a_dword_state_is_a_type_error(device):
    with pytest.raises(TypeError, match="D3DRS_ZFUNC"):
        device.SetRenderState(D3DRS_ZFUNC, 4.0)


def test_transform_roundtrip_and_multiply(device):
    m = np.arange(16, dtype=np.float32).reshape(4, 4)
    device.SetTransform(D3DTS_VIEW, m)
    assert np.array_equal(np.array(device.GetTransform(D3DTS_VIEW).m), m)
    t = np.eye(4, dtype=np.float32)
    t[3, :3] = (1, 2, 3)
    device.SetTransform(D3DTS_WORLD, t)
    s = np.diag(np.array([2, 2, 2, 1], np.float32))
    device.MultiplyTransform(D3DTS_WORLD, s)             # new = s x current (s first)
    assert np.allclose(np.array(device.GetTransform(D3DTS_WORLD).m), s @ t)
    device.SetTransform(D3DTS_WORLDMATRIX(1), m)
    assert np.array_equal(np.array(device.GetTransform(257).m), m)
    with pytest.raises(D3DError):
        device.SetTransform(99, m)


def test_viewport_roundtrip_and_validation(device):
    device.SetViewport(D3DVIEWPORT9(4, 8, 16, 20, 0.25, 0.75))
    vp = device.GetViewport()
    assert (vp.X, vp.Y, vp.Width, vp.Height, vp.MinZ, vp.MaxZ) == (4, 8, 16, 20, 0.25, 0.75)
    device.SetViewport(D3DVIEWPORT9(60, 0, 16, 16, 0, 1))   # past the target: valid in D3D9 (§1.5)
    assert device.GetViewport().X == 60
    for bad in (D3DVIEWPORT9(0, 0, 0, 16, 0, 1), D3DVIEWPORT9(1 << 24, 0, 16, 16, 0, 1)):
        with pytest.raises(D3DError) as e:
            device.SetViewport(bad)
        assert e.value.hr == D3DERR_INVALIDCALL


def test_material_roundtrip(device):
    m = D3DMATERIAL9()
    m.Diffuse = (1, 0.5, 0.25, 1)
    m.Power = -3.0                           # accepted and returned unchanged (docs/behaviour.md §3.7)
    device.SetMaterial(m)
    g = device.GetMaterial()
    assert (g.Diffuse.r, g.Diffuse.g, g.Diffuse.b, g.Power) == (1, 0.5, 0.25, -3.0)
    with pytest.raises(D3DError):
        device.SetMaterial(None)


def test_lights_sparse_default_and_enable_quirk(device):
    l = D3DLIGHT9()
    l.Type = D3DLIGHT_POINT
    l.Diffuse = (1, 0, 0, 1)
    l.Range = 10
    l.Attenuation0 = 1
    device.SetLight(1000, l)
    assert device.GetLight(1000).Range == 10
    assert device.GetLightEnable(1000) == 0
    device.LightEnable(1000, TRUE)
    assert device.GetLightEnable(1000) == 128           # DXVK quirk: 128, not TRUE
    # LightEnable on an index never set creates the default light (docs/behaviour.md §3.7)
    device.LightEnable(7, TRUE)
    d = device.GetLight(7)
    assert d.Type == D3DLIGHT_DIRECTIONAL
    assert (d.Diffuse.r, d.Diffuse.g, d.Diffuse.b, d.Diffuse.a) == (1, 1, 1, 0)
    assert (d.Direction.x, d.Direction.y, d.Direction.z) == (0, 0, 1)
    assert d.Range == 0 and d.Specular.r == 0
    with pytest.raises(D3DError):
        device.GetLightEnable(3)
    bad = D3DLIGHT9()
    bad.Type = 9
    with pytest.raises(D3DError):
        device.SetLight(0, bad)
    with pytest.raises(D3DError):
        device.SetLight(0, None)


def test_only_first_eight_enabled_lights_are_active(device):
    for i in (12, 3, 40, 5, 1, 7, 8, 30, 2, 9):
        device.LightEnable(i, TRUE)
    assert device._state.num_lights == 8


def test_fvf_and_declaration_replace_each_other(device):
    device.SetFVF(D3DFVF_XYZ | D3DFVF_DIFFUSE)
    decl = device.GetVertexDeclaration()
    elems = decl.GetDeclaration()
    assert [(e.Offset, e.Type, e.Usage) for e in elems[:-1]] == [
        (0, D3DDECLTYPE_FLOAT3, D3DDECLUSAGE_POSITION), (12, D3DDECLTYPE_D3DCOLOR, D3DDECLUSAGE_COLOR)]
    own = device.CreateVertexDeclaration([
        D3DVERTEXELEMENT9(0, 0, D3DDECLTYPE_FLOAT3, D3DDECLMETHOD_DEFAULT, D3DDECLUSAGE_POSITION, 0),
        D3DVERTEXELEMENT9(0, 12, D3DDECLTYPE_FLOAT3, D3DDECLMETHOD_DEFAULT, D3DDECLUSAGE_NORMAL, 0),
        D3DDECL_END()])
    device.SetVertexDeclaration(own)
    assert device.GetFVF() == D3DFVF_XYZ | D3DFVF_NORMAL    # expressible as an FVF
    odd = device.CreateVertexDeclaration([
        D3DVERTEXELEMENT9(0, 0, D3DDECLTYPE_FLOAT3, D3DDECLMETHOD_DEFAULT, D3DDECLUSAGE_POSITION, 0),
        D3DVERTEXELEMENT9(1, 0, D3DDECLTYPE_D3DCOLOR, D3DDECLMETHOD_DEFAULT, D3DDECLUSAGE_COLOR, 0),
        D3DDECL_END()])
    device.SetVertexDeclaration(odd)
    assert device.GetFVF() == 0                            # two streams: no FVF equivalent
    device.SetFVF(D3DFVF_XYZRHW)
    assert device.GetVertexDeclaration().GetDeclaration()[0].Usage == D3DDECLUSAGE_POSITIONT


@pytest.mark.parametrize("fvf,size", [
    (D3DFVF_XYZ | D3DFVF_DIFFUSE, 16), (D3DFVF_XYZ | D3DFVF_NORMAL, 24),
    (D3DFVF_XYZRHW | D3DFVF_DIFFUSE, 20), (D3DFVF_XYZ | D3DFVF_NORMAL | D3DFVF_TEX1, 32),
    (D3DFVF_XYZB3 | D3DFVF_NORMAL, 36), (D3DFVF_XYZ | D3DFVF_TEX2 | D3DFVF_TEXCOORDSIZE3(1), 12 + 8 + 12),
    (D3DFVF_XYZW | D3DFVF_PSIZE | D3DFVF_SPECULAR, 24),
])
def test_fvf_vertex_size(fvf, size):
    # sizes from docs/behaviour.md §6.4
    assert D3DXGetFVFVertexSize(fvf) == size


def test_stream_source_roundtrip_and_addref(device):
    vb = device.CreateVertexBuffer(64, D3DUSAGE_WRITEONLY, 0, D3DPOOL_MANAGED)
    device.SetStreamSource(3, vb, 16, 12)
    got, off, stride = device.GetStreamSource(3)
    assert got is vb and (off, stride) == (16, 12)
    assert vb.Release() == 1          # GetStreamSource added a reference
    assert vb.Release() == 0


def test_clear_color_accepts_d3dxcolor_like_objects(device):
    class Color:
        def __index__(self):
            return 0xFF336699
    device.Clear(0, None, D3DCLEAR_TARGET, Color(), 1.0, 0)
    assert tuple(device.GetBackBuffer(0, 0, D3DBACKBUFFER_TYPE_MONO).to_rgba()[0, 0]) == (0x33, 0x66, 0x99, 0xFF)


def test_clear_rects_and_viewport(device):
    device.Clear(0, None, D3DCLEAR_TARGET, 0xFF000000, 1.0, 0)
    device.SetViewport(D3DVIEWPORT9(0, 0, 32, 32, 0, 1))
    rects = (D3DRECT * 2)(D3DRECT(4, 4, 8, 8), D3DRECT(20, 20, 40, 40))
    device.Clear(2, rects, D3DCLEAR_TARGET, 0xFFFFFFFF, 1.0, 0)
    img = device.GetBackBuffer(0, 0, D3DBACKBUFFER_TYPE_MONO).to_rgba()[..., 0]
    assert (img > 0).sum() == 16 + 144        # the second rect is clipped to the viewport
    device.Clear(0, rects, D3DCLEAR_TARGET, 0xFF00FF00, 1.0, 0)   # Count 0 with rects: nothing
    assert (device.GetBackBuffer(0, 0, 0).to_rgba()[..., 1] > 0).sum() == 16 + 144
