"""The device's shader API: CreateVertexShader / CreatePixelShader, the shader objects, binding,
the constant registers and their limits, caps, state blocks, D3DXGetShader*Semantics.

The facts come from Wine's d3d9 tests, which were run on Windows: device.c test_refcount,
test_get_set_vertex_shader / _pixel_shader, test_vertex_shader_constant /
test_pixel_shader_constant, test_unsupported_shaders, test_shader_constant_apply; visual.c
test_mvp_software_vertex_shaders; d3dx9_36 shader.c test_shader_semantics. The shaders are
written here in assembler (with registers renumbered where the assembler refuses them)."""
import ctypes

import numpy as np
import pytest

from d3d9emu import (D3DCREATE_HARDWARE_VERTEXPROCESSING, D3DCREATE_MIXED_VERTEXPROCESSING,
                     D3DCREATE_SOFTWARE_VERTEXPROCESSING, D3DERR_INVALIDCALL, D3DSBT_ALL, D3DSBT_PIXELSTATE,
                     D3DSBT_VERTEXSTATE, D3DXSHADER_SKIPVALIDATION, D3DError, D3DXGetShaderInputSemantics,
                     D3DXGetShaderOutputSemantics, D3DXMATRIX, D3DXVECTOR4, IDirect3DPixelShader9,
                     IDirect3DVertexShader9, D3DXERR_INVALIDDATA, ID3DXBuffer)
from d3d9emu._ffi import lib
from d3d9emu.testing import make_device
from shader_helpers import asm, renumbered

SIMPLE_VS = "vs_1_1\ndcl_position v0\ndp4 oPos.x, v0, c0\ndp4 oPos.y, v0, c1\ndp4 oPos.z, v0, c2\n" \
            "dp4 oPos.w, v0, c3\n"
SIMPLE_PS = "ps_2_0\ndcl v0\nmov oC0, v0\n"
FLAGS_HW, FLAGS_SW, FLAGS_MIXED = (D3DCREATE_HARDWARE_VERTEXPROCESSING, D3DCREATE_SOFTWARE_VERTEXPROCESSING,
                                   D3DCREATE_MIXED_VERTEXPROCESSING)


def refcount(obj):
    obj.AddRef()
    return obj.Release()


# ---------------------------------------------------------------- creation and the objects
@pytest.mark.parametrize("form", ["list", "bytes", "numpy", "ctypes", "buffer"])
def test_create_vertex_shader_takes_every_bytecode_form(device, form):
    tokens = asm(SIMPLE_VS)
    data = {"list": list(tokens), "bytes": np.array(tokens, np.uint32).tobytes(),
            "numpy": np.array(tokens, np.uint32), "ctypes": (ctypes.c_uint32 * len(tokens))(*tokens),
            "buffer": ID3DXBuffer(np.array(tokens, np.uint32).tobytes())}[form]
    vs = device.CreateVertexShader(data)
    assert isinstance(vs, IDirect3DVertexShader9)
    assert vs.GetFunction() == np.array(tokens, np.uint32).tobytes()
    assert vs.GetDevice() is device
    device.Release()


def test_get_function_stops_at_the_end_token(device):
    tokens = asm(SIMPLE_PS)
    ps = device.CreatePixelShader(list(tokens))
    assert isinstance(ps, IDirect3DPixelShader9)
    assert len(ps.GetFunction()) == 4 * len(tokens)
    assert ps.GetFunction()[-4:] == b"\xff\xff\x00\x00"


def test_wrong_kind_and_bad_streams_are_invalid_calls(device):
    # Wine test_unsupported_shaders: a pixel shader to CreateVertexShader and the reverse fail
    with pytest.raises(D3DError) as e:
        device.CreateVertexShader(asm(SIMPLE_PS))
    assert e.value.hr == D3DERR_INVALIDCALL and "vs_" in e.value.message
    with pytest.raises(D3DError) as e:
        device.CreatePixelShader(asm(SIMPLE_VS))
    assert e.value.hr == D3DERR_INVALIDCALL
    # a Direct3D 10 container ("DXBC") is not D3D9 bytecode
    with pytest.raises(D3DError) as e:
        device.CreatePixelShader([0x43425844, 0x12345678, 0, 0, 0, 1, 0x1AC])
    assert e.value.hr == D3DERR_INVALIDCALL
    with pytest.raises(D3DError):
        device.CreateVertexShader(None)
    with pytest.raises(TypeError):
        device.CreateVertexShader("vs_1_1")
    with pytest.raises(D3DError) as e:
        device.CreateVertexShader(list(asm(SIMPLE_VS))[:-1])       # no end token
    assert e.value.hr == D3DERR_INVALIDCALL


def test_texture_sampling_is_refused_until_textures_exist(device):
    src = "ps_2_0\ndcl t0\ndcl_2d s0\ntexld r0, t0, s0\nmov oC0, r0\n"
    with pytest.raises(D3DError) as e:
        device.CreatePixelShader(asm(src))
    assert e.value.hr == D3DERR_INVALIDCALL and "not supported yet" in e.value.message


def test_refcounts_as_windows_reports_them(device):
    # Wine device.c test_refcount: each shader holds a reference on its device
    base = refcount(device)
    vs = device.CreateVertexShader(asm(SIMPLE_VS))
    ps = device.CreatePixelShader(asm(SIMPLE_PS))
    assert refcount(device) == base + 2
    assert refcount(vs) == 1
    # test_get_set_vertex_shader: SetVertexShader leaves the count, GetVertexShader adds one
    device.SetVertexShader(vs)
    assert refcount(vs) == 1
    got = device.GetVertexShader()
    assert got is vs and refcount(vs) == 2
    assert got.Release() == 1
    device.SetPixelShader(ps)
    assert refcount(ps) == 1
    assert device.GetPixelShader() is ps and refcount(ps) == 2
    ps.Release()
    assert ps.Release() == 0
    assert refcount(device) == base + 1
    assert vs.Release() == 0
    assert refcount(device) == base
    with pytest.raises(D3DError):
        vs.GetFunction()
    # the device still holds the bound shader: getting it back is a new public reference
    again = device.GetVertexShader()
    assert again is vs and refcount(vs) == 1 and refcount(device) == base + 1
    device.SetVertexShader(None)
    device.SetPixelShader(None)
    assert device.GetVertexShader() is None and device.GetPixelShader() is None


def test_set_shader_checks_the_type(device):
    vs = device.CreateVertexShader(asm(SIMPLE_VS))
    with pytest.raises(D3DError):
        device.SetPixelShader(vs)
    with pytest.raises(D3DError):
        device.SetVertexShader(object())


def test_reset_unbinds_shaders_and_clears_constants(device):
    from d3d9emu.types import D3DPRESENT_PARAMETERS
    device.SetVertexShader(device.CreateVertexShader(asm(SIMPLE_VS)))
    device.SetVertexShaderConstantF(3, [1, 2, 3, 4], 1)
    pp = D3DPRESENT_PARAMETERS.from_buffer_copy(device._pp)
    device.Reset(pp)
    assert device.GetVertexShader() is None
    assert list(device.GetVertexShaderConstantF(3, 1)) == [0, 0, 0, 0]


# ---------------------------------------------------------------- validation with the device's limits
VS_1_C255 = "vs_1_1\ndcl_position v0\ndef c255, 1, 1, 1, 1\nadd r0, v0, c255\nmov oPos, r0\n"
VS_3_C255 = "vs_3_0\ndcl_position v0\ndcl_position o0\ndef c255, 1, 1, 1, 1\nadd r0, v0, c255\nmov o0, r0\n"
VS_3_I15 = "vs_3_0\ndcl_position v0\ndcl_position o0\ndefi i15, 1, 1, 1, 1\nmov r0, v0\nrep i15\n" \
           "add r0, r0, v0\nendrep\nmov o0, r0\n"
VS_3_B15 = "vs_3_0\ndcl_position v0\ndcl_position o0\ndefb b15, true\nmov r0, v0\nif b15\nadd r0, r0, v0\n" \
           "endif\nmov o0, r0\n"


def test_unsupported_shaders_on_a_hardware_device():
    # Wine device.c test_unsupported_shaders (an SM3 device): c255 is fine, c256, i16, b16 are not
    dev = make_device(flags=FLAGS_HW)
    dev.CreateVertexShader(asm(VS_1_C255)).Release()
    for tokens in (renumbered(asm(VS_1_C255), lib.D3DSPR_CONST, 255, 256),
                   renumbered(asm(VS_3_C255), lib.D3DSPR_CONST, 255, 256),
                   renumbered(asm(VS_3_I15), lib.D3DSPR_CONSTINT, 15, 16),
                   renumbered(asm(VS_3_B15), lib.D3DSPR_CONSTBOOL, 15, 16)):
        with pytest.raises(D3DError) as e:
            dev.CreateVertexShader(tokens)
        assert e.value.hr == D3DERR_INVALIDCALL
    ps_1 = renumbered(asm("ps_1_1\ndef c7, 1, 1, 1, 1\nadd r0, v0, c7\n"), lib.D3DSPR_CONST, 7, 8)
    ps_2 = renumbered(asm("ps_2_0\ndcl v0\ndef c31, 1, 1, 1, 1\nadd oC0, v0, c31\n"), lib.D3DSPR_CONST, 31, 32)
    ps_3 = renumbered(asm("ps_3_0\ndcl_color0 v0\ndef c223, 1, 1, 1, 1\nadd oC0, v0, c223\n"),
                      lib.D3DSPR_CONST, 223, 224)
    # ps_2_0 has no bool or int constants, rep or if
    ps_boolint = asm("ps_2_0\ndcl v0\ndefb b0, true\ndefi i0, 1, 1, 1, 1\nrep i0\nif b0\nadd r0, r0, v0\n"
                     "endif\nendrep\nmov oC0, r0\n".replace("ps_2_0", "ps_2_x"), D3DXSHADER_SKIPVALIDATION)
    ps_boolint = (0xFFFF0200,) + tuple(ps_boolint[1:])
    for tokens in (ps_1, ps_2, ps_3, ps_boolint):
        with pytest.raises(D3DError) as e:
            dev.CreatePixelShader(tokens)
        assert e.value.hr == D3DERR_INVALIDCALL


@pytest.mark.parametrize("flags", [FLAGS_SW, FLAGS_MIXED])
def test_software_and_mixed_devices_take_the_software_files(flags):
    # test_unsupported_shaders: c256 shaders are created on SWVP and on mixed devices, the latter
    # even with SetSoftwareVertexProcessing(FALSE)
    dev = make_device(flags=flags)
    dev.SetSoftwareVertexProcessing(False)
    dev.CreateVertexShader(renumbered(asm(VS_1_C255), lib.D3DSPR_CONST, 255, 256)).Release()
    dev.CreateVertexShader(renumbered(asm(VS_3_C255), lib.D3DSPR_CONST, 255, 8191)).Release()
    dev.CreateVertexShader(renumbered(asm(VS_3_I15), lib.D3DSPR_CONSTINT, 15, 2047)).Release()
    # (c8191 and i2047 are the last registers bytecode can name at all)
    with pytest.raises(D3DError):
        make_device(flags=FLAGS_HW).CreateVertexShader(renumbered(asm(VS_3_C255), lib.D3DSPR_CONST, 255, 8191))


def test_a_software_shader_does_not_draw_in_hardware_mode():
    # visual.c test_mvp_software_vertex_shaders: on a mixed device in hardware mode, a draw with
    # a shader that defines c256 is D3DERR_INVALIDCALL
    from d3d9emu import D3DFVF_XYZ, D3DPT_TRIANGLELIST
    dev = make_device(flags=FLAGS_MIXED)
    src = "vs_2_0\ndcl_position v0\ndef c255, 1, 1, 1, 1\nmov oD0, c255\nmov oPos, v0\n"
    vs = dev.CreateVertexShader(renumbered(asm(src), lib.D3DSPR_CONST, 255, 256))
    dev.SetVertexShader(vs)
    dev.SetFVF(D3DFVF_XYZ)
    tri = np.zeros((3, 3), np.float32)
    dev.SetSoftwareVertexProcessing(False)
    with pytest.raises(D3DError) as e:
        dev.DrawPrimitiveUP(D3DPT_TRIANGLELIST, 1, tri, 12)
    assert e.value.hr == D3DERR_INVALIDCALL and "SetSoftwareVertexProcessing" in e.value.message


# ---------------------------------------------------------------- constants
def test_vertex_constant_limits_hardware():
    # Wine test_vertex_shader_constant: MAX - 1 is fine; MAX, MAX + 1, 4 from MAX - 1 and -1 fail
    dev = make_device(flags=FLAGS_HW)
    caps = dev.GetDeviceCaps()
    n = caps.MaxVertexShaderConst
    assert n == 256
    c = [0.0] * 4
    dev.SetVertexShaderConstantF(0, c, 1)
    dev.SetVertexShaderConstantF(n - 1, c, 1)
    for start, count in ((n, 1), (n + 1, 1), (n - 1, 4), (-1, 1)):
        with pytest.raises(D3DError) as e:
            dev.SetVertexShaderConstantF(start, [0.0] * 16, count)
        assert e.value.hr == D3DERR_INVALIDCALL
    dev.SetVertexShaderConstantI(15, [0] * 4, 1)
    dev.SetVertexShaderConstantB(15, [0], 1)
    for call, data in ((dev.SetVertexShaderConstantI, [0] * 4), (dev.SetVertexShaderConstantB, [0])):
        with pytest.raises(D3DError):
            call(16, data, 1)


def test_vertex_constant_limits_software_and_mixed():
    dev = make_device(flags=FLAGS_SW)
    assert dev.GetDeviceCaps().MaxVertexShaderConst == 8192
    c = [0.0] * 16
    for start, count in ((256, 1), (257, 1), (255, 4), (8191, 1)):
        dev.SetVertexShaderConstantF(start, c, count)
    with pytest.raises(D3DError):
        dev.SetVertexShaderConstantF(8192, c, 1)
    dev.SetVertexShaderConstantI(2047, [1, 2, 3, 4], 1)
    dev.SetVertexShaderConstantB(2047, [1], 1)
    with pytest.raises(D3DError):
        dev.SetVertexShaderConstantI(2048, [1, 2, 3, 4], 1)
    # a mixed device reports the hardware count and takes all 8192 in both modes
    dev = make_device(flags=FLAGS_MIXED)
    assert dev.GetDeviceCaps().MaxVertexShaderConst == 256
    for sw in (False, True):
        dev.SetSoftwareVertexProcessing(sw)
        dev.SetVertexShaderConstantF(256, c, 1)
        dev.SetVertexShaderConstantF(8191, c, 1)


def test_pixel_constant_limits(device):
    # Wine test_pixel_shader_constant: the last register that takes a value, then 4 from it fail
    c = [0.0] * 16
    n = 0
    while True:
        try:
            device.SetPixelShaderConstantF(n, c, 1)
        except D3DError:
            break
        n += 1
    assert n == 224
    with pytest.raises(D3DError):
        device.SetPixelShaderConstantF(n - 1, c, 4)
    with pytest.raises(D3DError):
        device.SetPixelShaderConstantF(-1, c, 1)
    device.SetPixelShaderConstantI(15, [0] * 4, 1)
    device.SetPixelShaderConstantB(15, [1], 1)
    with pytest.raises(D3DError):
        device.SetPixelShaderConstantI(16, [0] * 4, 1)
    with pytest.raises(D3DError):
        device.SetPixelShaderConstantB(16, [1], 1)


def test_constant_data_forms(device):
    m = D3DXMATRIX()
    for i in range(4):
        for j in range(4):
            m.m[i][j] = 4 * i + j + 0.5
    want = np.arange(16, dtype=np.float32) + 0.5
    forms = [m, list(want), tuple(want), want.astype(np.float64), want.reshape(4, 4),
             want.tobytes(), bytearray(want.tobytes()), (ctypes.c_float * 16)(*want),
             [D3DXVECTOR4(*want[k:k + 4]) for k in range(0, 16, 4)]]
    for data in forms:
        device.SetVertexShaderConstantF(10, data, 4)
        got = device.GetVertexShaderConstantF(10, 4)
        assert got.dtype == np.float32 and got.shape == (16,)
        assert np.array_equal(got, want), type(data)
    # a longer buffer: the first 4 * count values
    device.SetPixelShaderConstantF(0, list(range(12)), 2)
    assert list(device.GetPixelShaderConstantF(0, 3)) == list(range(8)) + [0, 0, 0, 0]
    # the result is a copy
    got = device.GetPixelShaderConstantF(0, 1)
    got[:] = 99
    assert device.GetPixelShaderConstantF(0, 1)[0] == 0
    # NaN and infinities are stored as given
    device.SetVertexShaderConstantF(0, [np.nan, np.inf, -np.inf, -0.0], 1)
    got = device.GetVertexShaderConstantF(0, 1)
    assert np.isnan(got[0]) and got[1] == np.inf and got[2] == -np.inf and np.signbit(got[3])


def test_integer_and_bool_constants(device):
    device.SetVertexShaderConstantI(2, [1, -2, 3, 255, 7, 8, 9, 10], 2)
    got = device.GetVertexShaderConstantI(2, 2)
    assert got.dtype == np.int32 and list(got) == [1, -2, 3, 255, 7, 8, 9, 10]
    device.SetVertexShaderConstantI(0, np.array([1, 2, 3, 4], np.int32).tobytes(), 1)
    assert list(device.GetVertexShaderConstantI(0, 1)) == [1, 2, 3, 4]
    device.SetPixelShaderConstantB(3, [True, False, 5], 3)
    assert list(device.GetPixelShaderConstantB(3, 3)) == [1, 0, 5]
    with pytest.raises(TypeError):
        device.SetVertexShaderConstantI(0, [0.5, 1, 2, 3], 1)
    with pytest.raises(TypeError):
        device.SetVertexShaderConstantF(0, ["a", "b", "c", "d"], 1)
    with pytest.raises(D3DError) as e:
        device.SetVertexShaderConstantF(0, [1.0, 2.0, 3.0], 1)        # too few values
    assert e.value.hr == D3DERR_INVALIDCALL
    with pytest.raises(D3DError):
        device.SetVertexShaderConstantF(0, None, 1)
    device.SetVertexShaderConstantF(0, None, 0)                      # nothing to write


# ---------------------------------------------------------------- caps
def test_caps_report_the_shader_models_and_limits(device):
    c = device.GetDeviceCaps()
    assert c.VertexShaderVersion == 0xFFFE0300 and c.PixelShaderVersion == 0xFFFF0300
    assert c.VS20Caps.Caps == lib.D3DVS20CAPS_PREDICATION
    assert (c.VS20Caps.DynamicFlowControlDepth, c.VS20Caps.NumTemps, c.VS20Caps.StaticFlowControlDepth) == (24, 32, 4)
    assert (c.PS20Caps.DynamicFlowControlDepth, c.PS20Caps.NumTemps, c.PS20Caps.StaticFlowControlDepth,
            c.PS20Caps.NumInstructionSlots) == (24, 32, 4, 512)
    assert c.PS20Caps.Caps & lib.D3DPS20CAPS_ARBITRARYSWIZZLE
    assert not c.PS20Caps.Caps & lib.D3DPS20CAPS_GRADIENTINSTRUCTIONS     # dsx/dsy need textures
    assert c.MaxVShaderInstructionsExecuted >= 65535 and c.MaxPShaderInstructionsExecuted >= 65535
    assert c.MaxVertexShader30InstructionSlots == c.MaxPixelShader30InstructionSlots == 32768
    assert c.PixelShader1xMaxValue >= 8.0


def test_caps_agree_with_the_validator(device):
    # 32 temporaries in vs_2_x and 24 nested ifs are accepted, one more is not
    device.CreateVertexShader(asm("vs_2_x\ndcl_position v0\nmov r31, v0\nmov oPos, r31\n"))
    with pytest.raises(D3DError):
        device.CreateVertexShader(asm("vs_2_x\ndcl_position v0\nmov r32, v0\nmov oPos, r32\n",
                                      D3DXSHADER_SKIPVALIDATION))
    body = "if b0\n" * 24 + "mov r0, v0\n" + "endif\n" * 24
    device.CreateVertexShader(asm("vs_2_x\ndcl_position v0\n" + body + "mov oPos, v0\n"))
    body = "if b0\n" * 25 + "mov r0, v0\n" + "endif\n" * 25
    with pytest.raises(D3DError):
        device.CreateVertexShader(asm("vs_2_x\ndcl_position v0\n" + body + "mov oPos, v0\n",
                                      D3DXSHADER_SKIPVALIDATION))


# ---------------------------------------------------------------- draws with shaders, both devices
def test_draws_mix_shaders_and_fixed_function(device):
    from d3d9emu import (D3DCLEAR_TARGET, D3DCLEAR_ZBUFFER, D3DCULL_NONE, D3DFVF_DIFFUSE, D3DRS_CULLMODE, D3DFVF_XYZ, D3DFVF_XYZRHW, D3DPT_TRIANGLELIST,
                         D3DRS_LIGHTING)
    from d3d9emu.testing import frame
    # a vertex shader that never writes oD0 feeds the fixed-function pixel stage white (its
    # stage default); c0..c3 the identity, so oPos is the position as given (clip space)
    device.SetFVF(D3DFVF_XYZ)
    device.SetRenderState(D3DRS_LIGHTING, 0)
    device.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
    tri = np.array([[-1, -1, .5], [-1, 3, .5], [3, -1, .5]], np.float32)
    device.SetVertexShader(device.CreateVertexShader(asm(SIMPLE_VS)))
    device.SetVertexShaderConstantF(0, np.eye(4, dtype=np.float32).ravel(), 4)
    device.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0xFF000000, 1.0, 0)
    device.DrawPrimitiveUP(D3DPT_TRIANGLELIST, 1, tri, 12)
    assert (frame(device)[..., :3] == 255).all()
    # pretransformed vertices bypass the vertex shader (Wine wined3d use_vs()): fixed function
    device.SetFVF(D3DFVF_XYZRHW | D3DFVF_DIFFUSE)
    v = np.zeros(3, [("p", "<f4", 4), ("c", "<u4")])
    v["p"] = [[0, 0, 0, 1], [128, 0, 0, 1], [0, 128, 0, 1]]
    v["c"] = 0xFF00FF00
    device.DrawPrimitiveUP(D3DPT_TRIANGLELIST, 1, v, 20)
    assert tuple(frame(device)[2, 2]) == (0, 255, 0, 255)
    # ... and feed a pixel shader: a constant colour, then one computed from v0
    device.SetPixelShader(device.CreatePixelShader(asm("ps_2_0\ndef c0, 1, 0, 0.5, 1\nmov oC0, c0\n")))
    device.DrawPrimitiveUP(D3DPT_TRIANGLELIST, 1, v, 20)
    assert tuple(frame(device)[2, 2]) == (255, 0, 128, 255)
    device.SetPixelShader(device.CreatePixelShader(asm("ps_2_0\ndcl v0\ndef c0, 1, 0, 0, 0\n"
                                                       "add r0, v0.yzxw, c0\nmov oC0, r0\n")))
    device.DrawPrimitiveUP(D3DPT_TRIANGLELIST, 1, v, 20)
    assert tuple(frame(device)[2, 2]) == (255, 0, 0, 255)


# ---------------------------------------------------------------- state blocks
def test_state_blocks_hold_the_shader_state(device):
    sb_keys = {t: device.CreateStateBlock(t).state_keys() for t in (D3DSBT_ALL, D3DSBT_VERTEXSTATE,
                                                                     D3DSBT_PIXELSTATE)}
    vs_groups = {"vertex_shader", "vs_const_f", "vs_const_i", "vs_const_b"}
    ps_groups = {"pixel_shader", "ps_const_f", "ps_const_i", "ps_const_b"}
    assert vs_groups | ps_groups <= set(sb_keys[D3DSBT_ALL])
    assert vs_groups <= set(sb_keys[D3DSBT_VERTEXSTATE]) and not ps_groups & set(sb_keys[D3DSBT_VERTEXSTATE])
    assert ps_groups <= set(sb_keys[D3DSBT_PIXELSTATE]) and not vs_groups & set(sb_keys[D3DSBT_PIXELSTATE])
    assert len(sb_keys[D3DSBT_ALL]["vs_const_f"]) == 256 and len(sb_keys[D3DSBT_ALL]["ps_const_f"]) == 224
    vs = device.CreateVertexShader(asm(SIMPLE_VS))
    device.SetVertexShader(vs)
    device.SetVertexShaderConstantF(7, [1, 2, 3, 4], 1)
    device.SetPixelShaderConstantB(2, [1], 1)
    block = device.CreateStateBlock(D3DSBT_ALL)
    device.SetVertexShader(None)
    device.SetVertexShaderConstantF(7, [0, 0, 0, 0], 1)
    device.SetPixelShaderConstantB(2, [0], 1)
    block.Apply()
    assert device.GetVertexShader() is vs
    assert list(device.GetVertexShaderConstantF(7, 1)) == [1, 2, 3, 4]
    assert list(device.GetPixelShaderConstantB(2, 1)) == [1]
    # a vertex-state block does not restore pixel constants
    vblock = device.CreateStateBlock(D3DSBT_VERTEXSTATE)
    device.SetPixelShaderConstantB(2, [0], 1)
    vblock.Apply()
    assert list(device.GetPixelShaderConstantB(2, 1)) == [0]


def test_recorded_constants_apply_only_the_registers_set(device):
    # Wine test_shader_constant_apply
    vs_const, ps_const, zero = [1.0, 2.0, 3.0, 4.0], [5.0, 6.0, 7.0, 8.0], [0.0] * 4
    for k in (0, 1):
        device.SetVertexShaderConstantF(k, zero, 1)
        device.SetPixelShaderConstantF(k, zero, 1)
    device.SetVertexShaderConstantF(0, vs_const, 1)
    device.SetPixelShaderConstantF(0, ps_const, 1)
    device.BeginStateBlock()
    device.SetVertexShaderConstantF(1, vs_const, 1)
    device.SetPixelShaderConstantF(1, ps_const, 1)
    block = device.EndStateBlock()
    assert list(device.GetVertexShaderConstantF(1, 1)) == zero          # recorded, not applied
    assert list(device.GetPixelShaderConstantF(1, 1)) == zero
    block.Apply()
    assert list(device.GetVertexShaderConstantF(0, 2)) == vs_const * 2
    assert list(device.GetPixelShaderConstantF(0, 2)) == ps_const * 2
    assert block.state_keys() == {"vs_const_f": [1], "ps_const_f": [1]}


def test_recorded_shader_binding(device):
    vs = device.CreateVertexShader(asm(SIMPLE_VS))
    device.BeginStateBlock()
    device.SetVertexShader(vs)
    block = device.EndStateBlock()
    assert device.GetVertexShader() is None
    block.Apply()
    assert device.GetVertexShader() is vs


# ---------------------------------------------------------------- D3DXGetShader*Semantics
def _sem(lst):
    return [(s.Usage, s.UsageIndex) for s in lst]


P, N, C, T, F, S, D = (lib.D3DDECLUSAGE_POSITION, lib.D3DDECLUSAGE_NORMAL, lib.D3DDECLUSAGE_COLOR,
                       lib.D3DDECLUSAGE_TEXCOORD, lib.D3DDECLUSAGE_FOG, lib.D3DDECLUSAGE_PSIZE, lib.D3DDECLUSAGE_DEPTH)


@pytest.mark.parametrize("src,inputs,outputs", [
    ("vs_1_1\ndcl_position v0\ndcl_normal v1\ndcl_color1 v2\ndcl_texcoord0 v3\nmov oPos, v0\nmov oD1, v2\n"
     "mov oT0.xyz, v1\nmov oFog, v2.w\nmov oPts, v1.w\n",
     [(P, 0), (N, 0), (C, 1), (T, 0)], [(T, 0), (C, 1), (P, 0), (F, 0), (S, 0)]),
    ("vs_3_0\ndcl_position v0\ndcl_normal v1\ndcl_color1 v2\ndcl_texcoord0 v3\ndcl_position o0\n"
     "dcl_color1 o1\ndcl_texcoord0 o2\ndcl_fog o3\ndcl_psize o4\nmov o0, v0\nmov o1, v2\nmov o2.xyz, v3\n"
     "mov o3, v2.w\nmov o4, v1.w\n",
     [(P, 0), (N, 0), (C, 1), (T, 0)], [(P, 0), (C, 1), (T, 0), (F, 0), (S, 0)]),
    ("ps_1_1\ntexcoord t0\nadd r0, v0, t0\n", [(T, 0), (C, 0)], [(C, 0)]),
    ("ps_2_0\ndcl v0\ndcl t0\nmov oC0, v0\n", [(C, 0), (T, 0)], [(C, 0)]),
    ("ps_3_0\ndcl_color1 v0\ndcl_normal v1\ndcl_texcoord0 v2\ndcl_fog v3\ndcl vPos.xy\ndcl vFace\n"
     "def c0, 0, 0, 0, 0\nmov r0, v0\nadd oC0, r0, v3\nmov r1, v1\nmul oC1, r1, v2\nmov oC2, vPos.xyxy\n"
     "cmp oC3, vFace, v0, c0\nmov oDepth, v1.w\n",
     [(C, 1), (N, 0), (T, 0), (F, 0)], [(C, 0), (C, 1), (C, 2), (C, 3), (D, 0)]),
])
def test_shader_semantics(src, inputs, outputs):
    # the lists Windows gives (Wine d3dx9_36 tests/shader.c test_shader_semantics)
    tokens = asm(src)
    assert _sem(D3DXGetShaderInputSemantics(tokens)) == inputs
    assert _sem(D3DXGetShaderOutputSemantics(tokens)) == outputs


def test_shader_semantics_of_non_shaders():
    with pytest.raises(D3DError) as e:
        D3DXGetShaderInputSemantics([0x00000200])
    assert e.value.hr == D3DXERR_INVALIDDATA
    assert D3DXGetShaderInputSemantics([0xFFFE0400]) == []
