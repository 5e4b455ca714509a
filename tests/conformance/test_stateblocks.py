"""IDirect3DStateBlock9: the rules Wine's dlls/d3d9/tests/stateblock.c and device.c check on
Windows (which states each block type holds, what recording does, Capture of recorded blocks,
the stream-offset quirk, return codes, refcounts), on the HAL and the REF device.

The chains below follow the test's event sequences; the state values are our own choices of
valid non-default values, and the vertex/pixel membership lists are typed here from the Windows
test (states_vertex / states_pixel), not taken from d3d9emu.
"""
import struct

import numpy as np
import pytest

from d3d9emu import *
from helpers import make_device, tl_vertices


def fbits(f):
    return struct.unpack("<I", struct.pack("<f", f))[0]


DEVTYPES = [D3DDEVTYPE_HAL, D3DDEVTYPE_REF]

# (state, default, test value); the defaults are D3D9's (render_state_default_data_init)
RENDER_STATES = [
    (D3DRS_ZENABLE, D3DZB_TRUE, D3DZB_FALSE), (D3DRS_FILLMODE, D3DFILL_SOLID, D3DFILL_WIREFRAME),
    (D3DRS_SHADEMODE, D3DSHADE_GOURAUD, D3DSHADE_FLAT), (D3DRS_ZWRITEENABLE, 1, 0),
    (D3DRS_ALPHATESTENABLE, 0, 1), (D3DRS_LASTPIXEL, 1, 0), (D3DRS_SRCBLEND, D3DBLEND_ONE, D3DBLEND_SRCALPHA),
    (D3DRS_DESTBLEND, D3DBLEND_ZERO, D3DBLEND_INVSRCALPHA), (D3DRS_CULLMODE, D3DCULL_CCW, D3DCULL_CW),
    (D3DRS_ZFUNC, D3DCMP_LESSEQUAL, D3DCMP_NOTEQUAL), (D3DRS_ALPHAREF, 0, 10),
    (D3DRS_ALPHAFUNC, D3DCMP_ALWAYS, D3DCMP_GREATER), (D3DRS_DITHERENABLE, 0, 1),
    (D3DRS_ALPHABLENDENABLE, 0, 1), (D3DRS_FOGENABLE, 0, 1), (D3DRS_SPECULARENABLE, 0, 1),
    (D3DRS_FOGCOLOR, 0, 0x80000000), (D3DRS_FOGTABLEMODE, D3DFOG_NONE, D3DFOG_EXP),
    (D3DRS_FOGSTART, fbits(0.0), fbits(0.1)), (D3DRS_FOGEND, fbits(1.0), fbits(0.8)),
    (D3DRS_FOGDENSITY, fbits(1.0), fbits(0.5)), (D3DRS_RANGEFOGENABLE, 0, 1), (D3DRS_STENCILENABLE, 0, 1),
    (D3DRS_STENCILFAIL, D3DSTENCILOP_KEEP, D3DSTENCILOP_INCRSAT),
    (D3DRS_STENCILZFAIL, D3DSTENCILOP_KEEP, D3DSTENCILOP_REPLACE),
    (D3DRS_STENCILPASS, D3DSTENCILOP_KEEP, D3DSTENCILOP_INVERT), (D3DRS_STENCILFUNC, D3DCMP_ALWAYS, D3DCMP_LESS),
    (D3DRS_STENCILREF, 0, 10), (D3DRS_STENCILMASK, 0xFFFFFFFF, 0xFF00FF00),
    (D3DRS_STENCILWRITEMASK, 0xFFFFFFFF, 0x00FF00FF), (D3DRS_TEXTUREFACTOR, 0xFFFFFFFF, 0xF0F0F0F0),
    (D3DRS_WRAP0, 0, 5), (D3DRS_WRAP7, 0, 7), (D3DRS_CLIPPING, 1, 0), (D3DRS_LIGHTING, 1, 0),
    (D3DRS_AMBIENT, 0, 255 << 16), (D3DRS_FOGVERTEXMODE, D3DFOG_NONE, D3DFOG_EXP2), (D3DRS_COLORVERTEX, 1, 0),
    (D3DRS_LOCALVIEWER, 1, 0), (D3DRS_NORMALIZENORMALS, 0, 1),
    (D3DRS_DIFFUSEMATERIALSOURCE, D3DMCS_COLOR1, D3DMCS_COLOR2),
    (D3DRS_SPECULARMATERIALSOURCE, D3DMCS_COLOR2, D3DMCS_MATERIAL),
    (D3DRS_AMBIENTMATERIALSOURCE, D3DMCS_MATERIAL, D3DMCS_COLOR1),
    (D3DRS_EMISSIVEMATERIALSOURCE, D3DMCS_MATERIAL, D3DMCS_COLOR2), (D3DRS_VERTEXBLEND, 0, 3),
    (D3DRS_CLIPPLANEENABLE, 0, 0x3), (D3DRS_POINTSIZE_MIN, fbits(1.0), fbits(0.7)),
    (D3DRS_POINTSPRITEENABLE, 0, 1), (D3DRS_POINTSCALEENABLE, 0, 1), (D3DRS_POINTSCALE_A, fbits(1.0), fbits(0.7)),
    (D3DRS_POINTSCALE_B, fbits(0.0), fbits(0.5)), (D3DRS_POINTSCALE_C, fbits(0.0), fbits(0.4)),
    (D3DRS_MULTISAMPLEANTIALIAS, 1, 0), (D3DRS_MULTISAMPLEMASK, 0xFFFFFFFF, 0xABCDDBCA),
    (D3DRS_PATCHEDGESTYLE, 0, 1), (D3DRS_INDEXEDVERTEXBLENDENABLE, 0, 1),
    (D3DRS_COLORWRITEENABLE, 0xF, 0x9), (D3DRS_TWEENFACTOR, fbits(0.0), fbits(0.2)),
    (D3DRS_BLENDOP, D3DBLENDOP_ADD, D3DBLENDOP_REVSUBTRACT), (D3DRS_POSITIONDEGREE, 3, 1),
    (D3DRS_NORMALDEGREE, 1, 3), (D3DRS_SCISSORTESTENABLE, 0, 1), (D3DRS_SLOPESCALEDEPTHBIAS, 0, fbits(0.33)),
    (D3DRS_ANTIALIASEDLINEENABLE, 0, 1), (D3DRS_MINTESSELLATIONLEVEL, fbits(1.0), fbits(0.8)),
    (D3DRS_MAXTESSELLATIONLEVEL, fbits(1.0), fbits(0.8)), (D3DRS_ADAPTIVETESS_X, fbits(0.0), fbits(0.2)),
    (D3DRS_ADAPTIVETESS_Z, fbits(1.0), fbits(0.6)), (D3DRS_ENABLEADAPTIVETESSELLATION, 0, 1),
    (D3DRS_TWOSIDEDSTENCILMODE, 0, 1), (D3DRS_CCW_STENCILFAIL, D3DSTENCILOP_KEEP, D3DSTENCILOP_ZERO),
    (D3DRS_CCW_STENCILZFAIL, D3DSTENCILOP_KEEP, D3DSTENCILOP_DECR),
    (D3DRS_CCW_STENCILPASS, D3DSTENCILOP_KEEP, D3DSTENCILOP_INCR), (D3DRS_COLORWRITEENABLE1, 0xF, 0x7),
    (D3DRS_BLENDFACTOR, 0xFFFFFFFF, 0xF0F1F2F3), (D3DRS_SRGBWRITEENABLE, 0, 1), (D3DRS_DEPTHBIAS, 0, fbits(0.3)),
    (D3DRS_WRAP15, 0, 15), (D3DRS_SEPARATEALPHABLENDENABLE, 0, 1),
    (D3DRS_SRCBLENDALPHA, D3DBLEND_ONE, D3DBLEND_ZERO), (D3DRS_DESTBLENDALPHA, D3DBLEND_ZERO, D3DBLEND_ONE),
    (D3DRS_BLENDOPALPHA, D3DBLENDOP_ADD, D3DBLENDOP_SUBTRACT),
]
# Wine stateblock.c render_state_test_init, checked on Windows
VERTEX_STATES = {
    D3DRS_ADAPTIVETESS_W, D3DRS_ADAPTIVETESS_X, D3DRS_ADAPTIVETESS_Y, D3DRS_ADAPTIVETESS_Z, D3DRS_AMBIENT,
    D3DRS_AMBIENTMATERIALSOURCE, D3DRS_CLIPPING, D3DRS_CLIPPLANEENABLE, D3DRS_COLORVERTEX, D3DRS_CULLMODE,
    D3DRS_DIFFUSEMATERIALSOURCE, D3DRS_EMISSIVEMATERIALSOURCE, D3DRS_ENABLEADAPTIVETESSELLATION,
    D3DRS_FOGCOLOR, D3DRS_FOGDENSITY, D3DRS_FOGENABLE, D3DRS_FOGEND, D3DRS_FOGSTART, D3DRS_FOGTABLEMODE,
    D3DRS_FOGVERTEXMODE, D3DRS_INDEXEDVERTEXBLENDENABLE, D3DRS_LIGHTING, D3DRS_LOCALVIEWER,
    D3DRS_MAXTESSELLATIONLEVEL, D3DRS_MINTESSELLATIONLEVEL, D3DRS_MULTISAMPLEANTIALIAS, D3DRS_MULTISAMPLEMASK,
    D3DRS_NORMALDEGREE, D3DRS_NORMALIZENORMALS, D3DRS_PATCHEDGESTYLE, D3DRS_POINTSCALE_A, D3DRS_POINTSCALE_B,
    D3DRS_POINTSCALE_C, D3DRS_POINTSCALEENABLE, D3DRS_POINTSIZE, D3DRS_POINTSIZE_MAX, D3DRS_POINTSIZE_MIN,
    D3DRS_POINTSPRITEENABLE, D3DRS_POSITIONDEGREE, D3DRS_RANGEFOGENABLE, D3DRS_SHADEMODE, D3DRS_SPECULARENABLE,
    D3DRS_SPECULARMATERIALSOURCE, D3DRS_TWEENFACTOR, D3DRS_VERTEXBLEND,
}
PIXEL_STATES = {
    D3DRS_ALPHABLENDENABLE, D3DRS_ALPHAFUNC, D3DRS_ALPHAREF, D3DRS_ALPHATESTENABLE, D3DRS_ANTIALIASEDLINEENABLE,
    D3DRS_BLENDFACTOR, D3DRS_BLENDOP, D3DRS_BLENDOPALPHA, D3DRS_CCW_STENCILFAIL, D3DRS_CCW_STENCILPASS,
    D3DRS_CCW_STENCILZFAIL, D3DRS_COLORWRITEENABLE, D3DRS_COLORWRITEENABLE1, D3DRS_COLORWRITEENABLE2,
    D3DRS_COLORWRITEENABLE3, D3DRS_DEPTHBIAS, D3DRS_DESTBLEND, D3DRS_DESTBLENDALPHA, D3DRS_DITHERENABLE,
    D3DRS_FILLMODE, D3DRS_FOGDENSITY, D3DRS_FOGEND, D3DRS_FOGSTART, D3DRS_LASTPIXEL, D3DRS_SCISSORTESTENABLE,
    D3DRS_SEPARATEALPHABLENDENABLE, D3DRS_SHADEMODE, D3DRS_SLOPESCALEDEPTHBIAS, D3DRS_SRCBLEND,
    D3DRS_SRCBLENDALPHA, D3DRS_SRGBWRITEENABLE, D3DRS_STENCILENABLE, D3DRS_STENCILFAIL, D3DRS_STENCILFUNC,
    D3DRS_STENCILMASK, D3DRS_STENCILPASS, D3DRS_STENCILREF, D3DRS_STENCILWRITEMASK, D3DRS_STENCILZFAIL,
    D3DRS_TEXTUREFACTOR, D3DRS_TWOSIDEDSTENCILMODE, D3DRS_WRAP0, D3DRS_WRAP1, D3DRS_WRAP10, D3DRS_WRAP11,
    D3DRS_WRAP12, D3DRS_WRAP13, D3DRS_WRAP14, D3DRS_WRAP15, D3DRS_WRAP2, D3DRS_WRAP3, D3DRS_WRAP4, D3DRS_WRAP5,
    D3DRS_WRAP6, D3DRS_WRAP7, D3DRS_WRAP8, D3DRS_WRAP9, D3DRS_ZENABLE, D3DRS_ZFUNC, D3DRS_ZWRITEENABLE,
}
TRANSFORMS = [D3DTS_VIEW, D3DTS_PROJECTION, D3DTS_TEXTURE0, D3DTS_TEXTURE7, D3DTS_WORLD, D3DTS_WORLDMATRIX(255)]


def matrix(seed):
    m = D3DXMATRIX()
    for i in range(4):
        for j in range(4):
            m.m[i][j] = seed + 1.25 * i - 0.5 * j
    return m


def default_light():
    l = D3DLIGHT9()
    l.Type = D3DLIGHT_DIRECTIONAL
    l.Diffuse = (1.0, 1.0, 1.0, 0.0)
    l.Direction = (0.0, 0.0, 1.0)
    return l


def sample_light():
    # Wine light_test_data_in (a point light; Windows reports the enable as 128)
    l = D3DLIGHT9()
    l.Type = D3DLIGHT_POINT
    l.Diffuse, l.Specular, l.Ambient = (2.0, 2.0, 2.0, 2.0), (3.0, 3.0, 3.0, 3.0), (4.0, 4.0, 4.0, 4.0)
    l.Position, l.Direction = (5.0, 5.0, 5.0), (6.0, 6.0, 6.0)
    l.Range, l.Falloff, l.Attenuation0, l.Attenuation1, l.Attenuation2, l.Theta, l.Phi = 7, 8, 9, 10, 11, 12, 13
    return l


class World:
    """The state kinds of the chains: apply a data set, read the device back."""

    def __init__(self, dev):
        self.dev = dev
        self.decl = dev.CreateVertexDeclaration([
            D3DVERTEXELEMENT9(0, 0, D3DDECLTYPE_FLOAT3, D3DDECLMETHOD_DEFAULT, D3DDECLUSAGE_POSITION, 0),
            D3DVERTEXELEMENT9(0, 12, D3DDECLTYPE_D3DCOLOR, D3DDECLMETHOD_DEFAULT, D3DDECLUSAGE_COLOR, 0),
            D3DDECL_END()])
        self.ib = dev.CreateIndexBuffer(64, D3DUSAGE_DYNAMIC, D3DFMT_INDEX32, D3DPOOL_DEFAULT)
        self.vbs = [dev.CreateVertexBuffer(64, D3DUSAGE_DYNAMIC, 0, D3DPOOL_DEFAULT) for _ in range(16)]
        self.mtrl = D3DMATERIAL9()
        self.mtrl.Diffuse = (0.25, 0.5, 0.75, 1.0)
        self.mtrl.Power = 9.0

    def data(self, which):
        """'default', 'all', 'vertex', 'pixel': the device state a check expects."""
        vertex = which in ("all", "vertex")
        rs = {}
        for s, d, v in RENDER_STATES:
            member = which == "all" or (which == "vertex" and s in VERTEX_STATES) or \
                (which == "pixel" and s in PIXEL_STATES)
            rs[s] = v if member else d
        ident = D3DXMATRIX()
        D3DXMatrixIdentity(ident)
        all_only = which == "all"
        return {
            "rs": rs,
            "transforms": {s: (matrix(k) if all_only else ident) for k, s in enumerate(TRANSFORMS)},
            "light": (sample_light() if vertex else default_light(), 128 if vertex else 0),
            "decl": self.decl if vertex else None,
            "ib": self.ib if all_only else None,
            "streams": [((vb, 4, 64) if all_only else (None, 0, 0)) for vb in self.vbs],
            "material": self.mtrl if all_only else D3DMATERIAL9(),
            "clip": (1.0, 2.0, 3.0, 4.0) if all_only else (0.0, 0.0, 0.0, 0.0),
            "scissor": (1, 2, 30, 40) if all_only else (0, 0, 64, 64),
            "viewport": (2, 3, 40, 50, 0.25, 0.75) if all_only else (0, 0, 64, 64, 0.0, 1.0),
        }

    def apply(self, which):
        d = self.data(which)
        dev = self.dev
        for s, v in d["rs"].items():
            dev.SetRenderState(s, v)
        for s, m in d["transforms"].items():
            dev.SetTransform(s, m)
        light, on = d["light"]
        dev.SetLight(0, light)
        dev.LightEnable(0, bool(on))
        dev.SetVertexDeclaration(d["decl"])
        dev.SetIndices(d["ib"])
        for i, (vb, off, stride) in enumerate(d["streams"]):
            dev.SetStreamSource(i, vb, off, stride)
        dev.SetMaterial(d["material"])
        dev.SetClipPlane(0, d["clip"])
        dev.SetScissorRect(RECT(*d["scissor"]))
        dev.SetViewport(D3DVIEWPORT9(*d["viewport"]))

    def check(self, which, stream_offset=None):
        d = self.data(which)
        dev = self.dev
        got_rs = {s: dev.GetRenderState(s) for s in d["rs"]}
        bad = {s: (got_rs[s], v) for s, v in d["rs"].items() if got_rs[s] != v}
        assert not bad, "render states (got, expected): %r" % bad
        for s, m in d["transforms"].items():
            assert list(dev.GetTransform(s).m[0]) + list(dev.GetTransform(s).m[3]) == \
                list(m.m[0]) + list(m.m[3]), "transform %d" % s
        light, on = d["light"]
        got = dev.GetLight(0)
        assert bytes(got) == bytes(light)
        assert dev.GetLightEnable(0) == on
        assert dev.GetVertexDeclaration() is d["decl"]
        assert dev.GetIndices() is d["ib"]
        for i, (vb, off, stride) in enumerate(d["streams"]):
            if stream_offset is not None and vb is not None:
                off = stream_offset
            got = dev.GetStreamSource(i)
            assert (got[0] is vb, got[1], got[2]) == (True, off, stride), "stream %d: %r" % (i, got)
        assert bytes(dev.GetMaterial()) == bytes(d["material"])
        assert tuple(dev.GetClipPlane(0)) == d["clip"]
        r = dev.GetScissorRect()
        assert (r.left, r.top, r.right, r.bottom) == d["scissor"]
        v = dev.GetViewport()
        assert (v.X, v.Y, v.Width, v.Height, v.MinZ, v.MaxZ) == d["viewport"]


@pytest.fixture(params=DEVTYPES, ids=["hal", "ref"])
def world(request):
    dev = make_device(devtype=request.param)
    w = World(dev)
    w.apply("default")
    return w


def test_initial_light_is_unset():
    dev = make_device()
    with pytest.raises(D3DError) as e:
        dev.GetLight(0)
    assert e.value.hr == D3DERR_INVALIDCALL


def test_write_read(world):
    world.apply("all")
    world.check("all")


def test_recording_does_not_apply_and_released_block_changes_nothing(world):
    dev = world.dev
    assert dev.BeginStateBlock() == D3D_OK
    world.apply("all")
    world.check("default")                 # getters return the device's own state while recording
    sb = dev.EndStateBlock()
    world.check("default")
    assert sb.Release() == 0
    world.check("default")


def test_apply_recorded_block(world):
    dev = world.dev
    dev.BeginStateBlock()
    world.apply("all")
    sb = dev.EndStateBlock()
    assert sb.Apply() == D3D_OK
    world.check("all")


def test_capture_of_a_recorded_block_recaptures_the_recorded_states(world):
    dev = world.dev
    dev.BeginStateBlock()
    world.apply("all")
    sb = dev.EndStateBlock()
    world.apply("default")
    assert sb.Capture() == D3D_OK
    world.check("default")
    world.apply("all")
    sb.Capture()
    world.check("all")
    world.apply("default")
    sb.Apply()
    world.check("all")


def test_capture_captures_only_the_recorded_states(world):
    dev = world.dev
    dev.BeginStateBlock()
    dev.SetRenderState(D3DRS_FILLMODE, D3DFILL_WIREFRAME)
    sb = dev.EndStateBlock()
    assert sb.state_keys() == {"render_state": [D3DRS_FILLMODE]}
    dev.SetRenderState(D3DRS_FILLMODE, D3DFILL_POINT)
    dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
    sb.Capture()
    dev.SetRenderState(D3DRS_FILLMODE, D3DFILL_SOLID)
    dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_CW)
    sb.Apply()
    assert dev.GetRenderState(D3DRS_FILLMODE) == D3DFILL_POINT
    assert dev.GetRenderState(D3DRS_CULLMODE) == D3DCULL_CW


@pytest.mark.parametrize("sbt,which", [(D3DSBT_ALL, "all"), (D3DSBT_VERTEXSTATE, "vertex"),
                                       (D3DSBT_PIXELSTATE, "pixel")])
def test_create_capture_apply(world, sbt, which):
    dev = world.dev
    sb = dev.CreateStateBlock(sbt)
    world.check("default")
    world.apply("all")
    sb.Capture()
    world.check("all")
    world.apply("default")
    sb.Apply()
    # Windows: Capture does not update the stream offsets (Wine SB_QUIRK_STREAM_OFFSET_NOT_UPDATED)
    world.check(which, stream_offset=0)


@pytest.mark.parametrize("sbt,which", [(D3DSBT_ALL, "all"), (D3DSBT_VERTEXSTATE, "vertex"),
                                       (D3DSBT_PIXELSTATE, "pixel")])
def test_create_apply(world, sbt, which):
    dev = world.dev
    world.apply("all")
    sb = dev.CreateStateBlock(sbt)
    world.check("all")
    world.apply("default")
    sb.Apply()
    world.check(which)


def test_render_target_switch_while_recording(world):
    dev = world.dev
    rt = dev.CreateRenderTarget(64, 64, D3DFMT_A8R8G8B8)
    old = dev.GetRenderTarget(0)
    dev.BeginStateBlock()
    world.apply("all")
    dev.SetRenderTarget(0, rt)
    world.check("default")
    sb = dev.EndStateBlock()
    dev.SetRenderTarget(0, old)
    sb.Apply()
    world.check("all")


def test_state_survives_a_render_target_switch(world):
    dev = world.dev
    world.apply("all")
    dev.SetRenderTarget(0, dev.CreateRenderTarget(64, 64, D3DFMT_A8R8G8B8))
    rs = {s: dev.GetRenderState(s) for s, _, _ in RENDER_STATES}
    assert rs == {s: v for s, _, v in RENDER_STATES}


# ---------------------------------------------------------------- return codes and refcounts
def hr_of(call, *args):
    try:
        call(*args)
    except D3DError as e:
        return e.hr
    return D3D_OK


def test_begin_end_return_codes():
    # Wine test_begin_end_state_block
    dev = make_device()
    assert dev.BeginStateBlock() == D3D_OK
    assert hr_of(dev.BeginStateBlock) == D3DERR_INVALIDCALL
    sb = dev.EndStateBlock()
    assert isinstance(sb, IDirect3DStateBlock9)
    assert hr_of(dev.EndStateBlock) == D3DERR_INVALIDCALL


def test_calls_forbidden_while_recording():
    dev = make_device()
    sb = dev.CreateStateBlock(D3DSBT_ALL)
    dev.BeginStateBlock()
    assert hr_of(dev.CreateStateBlock, D3DSBT_ALL) == D3DERR_INVALIDCALL
    assert hr_of(sb.Capture) == D3DERR_INVALIDCALL        # Wine d3d9_stateblock_Capture
    assert hr_of(sb.Apply) == D3DERR_INVALIDCALL          # Wine d3d9_stateblock_Apply
    dev.EndStateBlock()
    assert sb.Capture() == D3D_OK and sb.Apply() == D3D_OK


@pytest.mark.parametrize("bad", [0, 4, 0x7FFFFFFF])
def test_create_with_a_bad_type(bad):
    assert hr_of(make_device().CreateStateBlock, bad) == D3DERR_INVALIDCALL


def refcount(obj):
    obj.AddRef()
    return obj.Release()


def test_refcounts():
    # Wine test_refcount: CreateStateBlock and EndStateBlock add a device reference,
    # BeginStateBlock does not; releasing the block gives it back
    dev = make_device()
    n = refcount(dev)
    sb = dev.CreateStateBlock(D3DSBT_ALL)
    assert refcount(dev) == n + 1
    dev.BeginStateBlock()
    assert refcount(dev) == n + 1
    sb1 = dev.EndStateBlock()
    assert refcount(dev) == n + 2
    assert sb.GetDevice() is dev and refcount(dev) == n + 3
    dev.Release()
    assert refcount(sb) == 1
    # binding resources is not a reference (SetStreamSource does not AddRef), nor is capturing them
    vb = dev.CreateVertexBuffer(64, 0, 0, D3DPOOL_MANAGED)
    dev.SetStreamSource(0, vb, 0, 16)
    sb2 = dev.CreateStateBlock(D3DSBT_ALL)
    assert refcount(vb) == 1
    assert sb.Release() == 0 and sb1.Release() == 0 and sb2.Release() == 0
    assert refcount(dev) == n
    with pytest.raises(D3DError):
        sb.Apply()


# ---------------------------------------------------------------- lights, transforms, resources
def test_recorded_light_enable_of_an_unset_light():
    dev = make_device()
    dev.BeginStateBlock()
    dev.LightEnable(3, True)
    sb = dev.EndStateBlock()
    assert hr_of(dev.GetLight, 3) == D3DERR_INVALIDCALL       # not applied while recording
    sb.Apply()
    assert bytes(dev.GetLight(3)) == bytes(default_light()) and dev.GetLightEnable(3) == 128


def test_recorded_set_light_alone_keeps_the_enable():
    dev = make_device()
    dev.SetLight(1, default_light())
    dev.LightEnable(1, True)
    dev.BeginStateBlock()
    dev.SetLight(1, sample_light())
    sb = dev.EndStateBlock()
    dev.LightEnable(1, False)
    sb.Apply()
    assert bytes(dev.GetLight(1)) == bytes(sample_light())
    assert dev.GetLightEnable(1) == 0


def test_capture_of_a_recorded_light_the_device_lacks():
    # Wine wined3d_state_record_lights: the light becomes disabled and is not applied
    dev = make_device()
    dev.BeginStateBlock()
    dev.SetLight(2, sample_light())
    dev.LightEnable(2, True)
    sb = dev.EndStateBlock()
    sb.Capture()
    sb.Apply()
    assert hr_of(dev.GetLight, 2) == D3DERR_INVALIDCALL


def test_all_block_leaves_lights_created_later_alone():
    dev = make_device()
    dev.SetLight(0, sample_light())
    sb = dev.CreateStateBlock(D3DSBT_ALL)
    dev.SetLight(5, sample_light())
    dev.LightEnable(5, True)
    dev.LightEnable(0, True)
    sb.Apply()
    assert dev.GetLightEnable(0) == 0 and dev.GetLightEnable(5) == 128


def test_active_lights_follow_apply():
    """The lights the pipeline uses (the C state) change with Apply, not only the getters."""
    dev = make_device()
    dev.SetLight(0, default_light())
    dev.LightEnable(0, True)
    sb = dev.CreateStateBlock(D3DSBT_VERTEXSTATE)
    dev.LightEnable(0, False)
    assert dev._state.num_lights == 0
    sb.Apply()
    assert dev._state.num_lights == 1


def test_recorded_multiply_transform_records_the_product():
    dev = make_device()
    a, b = matrix(1.0), matrix(-2.0)
    dev.SetTransform(D3DTS_WORLD, a)
    dev.BeginStateBlock()
    dev.MultiplyTransform(D3DTS_WORLD, b)
    assert list(dev.GetTransform(D3DTS_WORLD).m[1]) == list(a.m[1])
    sb = dev.EndStateBlock()
    sb.Apply()
    expect = np.array(b.m, np.float32) @ np.array(a.m, np.float32)
    assert np.allclose(np.array(dev.GetTransform(D3DTS_WORLD).m), expect, rtol=1e-6)


def test_recorded_fvf():
    dev = make_device()
    dev.BeginStateBlock()
    dev.SetFVF(D3DFVF_XYZ | D3DFVF_DIFFUSE)
    sb = dev.EndStateBlock()
    assert dev.GetFVF() == 0
    sb.Apply()
    assert dev.GetFVF() == D3DFVF_XYZ | D3DFVF_DIFFUSE


def test_bad_calls_while_recording_raise_and_record_nothing():
    dev = make_device()
    dev.BeginStateBlock()
    assert hr_of(dev.SetLight, 0, None) == D3DERR_INVALIDCALL
    assert hr_of(dev.SetStreamSource, 99, None, 0, 0) == D3DERR_INVALIDCALL
    with pytest.raises(TypeError):
        dev.SetRenderState(D3DRS_ZENABLE)
    sb = dev.EndStateBlock()
    assert sb.state_keys() == {}


def test_apply_with_a_released_buffer_changes_nothing():
    dev = make_device()
    vb = dev.CreateVertexBuffer(64, 0, 0, D3DPOOL_MANAGED)
    dev.BeginStateBlock()
    dev.SetRenderState(D3DRS_LIGHTING, False)
    dev.SetStreamSource(0, vb, 0, 16)
    sb = dev.EndStateBlock()
    vb.Release()
    assert hr_of(sb.Apply) == D3DERR_INVALIDCALL
    assert dev.GetRenderState(D3DRS_LIGHTING) == 1


def test_apply_of_a_viewport_larger_than_the_target():
    """Viewports larger than the target are valid in D3D9 (Wine visual.c test_viewport), so a
    block captured on a larger target applies its viewport to a smaller one."""
    dev = make_device(64, 64)
    sb = dev.CreateStateBlock(D3DSBT_ALL)
    dev.SetRenderTarget(0, dev.CreateRenderTarget(32, 32, D3DFMT_A8R8G8B8))
    assert dev.GetViewport().Width == 32
    sb.Apply()
    vp = dev.GetViewport()
    assert (vp.Width, vp.Height) == (64, 64)


@pytest.mark.parametrize("devtype", DEVTYPES, ids=["hal", "ref"])
def test_applied_state_reaches_the_rasterizer(devtype):
    """A block that restores COLORWRITEENABLE = 0 stops a draw from writing pixels."""
    dev = make_device(32, 32, devtype=devtype)
    dev.SetRenderState(D3DRS_COLORWRITEENABLE, 0)
    sb = dev.CreateStateBlock(D3DSBT_PIXELSTATE)
    dev.SetRenderState(D3DRS_COLORWRITEENABLE, 0xF)
    dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0xFF000000, 1.0, 0)
    dev.SetFVF(D3DFVF_XYZRHW | D3DFVF_DIFFUSE)
    quad = tl_vertices([(0, 0), (32, 0), (0, 32), (32, 32)], 0xFFFFFFFF)
    sb.Apply()
    dev.DrawPrimitiveUP(D3DPT_TRIANGLESTRIP, 2, quad, quad.itemsize)
    assert (dev.GetBackBuffer(0, 0, 0).to_rgba()[..., :3] == 0).all()
    dev.SetRenderState(D3DRS_COLORWRITEENABLE, 0xF)
    dev.DrawPrimitiveUP(D3DPT_TRIANGLESTRIP, 2, quad, quad.itemsize)
    assert (dev.GetBackBuffer(0, 0, 0).to_rgba()[..., :3] == 255).all()
