"""Lowering D3D9 bytecode to the VM (d3d9emu.vm.lower): shaders from Wine's d3d9 conformance
tests (visual.c; their expected colours were recorded on Windows drivers) written as assembly,
plus the lowering's own mechanics - swizzles, write masks, modifiers, reads of a register the
same instruction writes, calls, predication, flow control, relative addressing, hoisting - each
against values worked out by hand. Every run goes through both VM instantiations."""
import os
import sys

import numpy as np
import pytest

from d3d9emu import D3DXAssembleShader
from d3d9emu._ffi import lib as R
import d3d9emu.shader as S
from d3d9emu.vm.lower import lower
sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "bench"))
from vm_shaders import PHONG_PS_2_0, POINT_LIGHT_VS_2_0, point_light_constants  # noqa: E402
from vmkit import FLT_MAX, INF, NAN, assert_equal_f32, same_bits

V, T, RAST, ATTR, TEXOUT, COLOR, DEPTH = (R.D3DSPR_INPUT, R.D3DSPR_TEXTURE, R.D3DSPR_RASTOUT,
                                          R.D3DSPR_ATTROUT, R.D3DSPR_TEXCRDOUT, R.D3DSPR_COLOROUT,
                                          R.D3DSPR_DEPTHOUT)


def assemble(src):
    buf, _ = D3DXAssembleShader(src, len(src), None, None, 0)
    return S.load(buf)


def shade(src, inputs=None, n=None, f=None, i=None, b=None):
    """Lower and run on both instantiations (bit-identical); {output key: values}, kill."""
    low = lower(assemble(src))
    inputs = inputs or {}
    out, kill = low.run(inputs, f=f, i=i, b=b, n=n)
    out2, kill2 = low.run(inputs, f=f, i=i, b=b, n=n, portable=True)
    for k in out:
        assert same_bits(out[k], out2[k])
    assert np.array_equal(kill, kill2)
    return out, kill, low


def reg(out, rt, index, n=1):
    """Components 0..3 of an output register (NaN where the shader did not write one)."""
    return np.array([out.get((rt, index, c), np.full(n, np.nan))[:n] for c in range(4)])


def vec_inputs(rt, index, values, n=None):
    values = np.asarray(values, np.float32)
    if values.ndim == 1:
        values = values[:, None]
    return {(rt, index, c): values[c] for c in range(values.shape[0])}


def body_ops(low):
    from d3d9emu.vm import OP_NAMES, OPS
    words, pc, ops = low.program.words, low.program.body, []
    while pc < len(words):
        name = OP_NAMES[int(words[pc]) & 0xFF]
        ops.append(name)
        pc += 1 + len(OPS[name][1])
    return ops


# ---- Wine visual.c shaders with the results Windows gave ----

def test_mova_like_wine():
    # test_mova: a0 = c7.x, then oD0 = c[a0.x + 3]; vs_1_1's mov floors, vs_2_0's mova rounds
    colors = np.array([[1, 0, 0, 1], [1, 1, 0, 1], [0, 1, 0, 1], [0, 1, 1, 1], [0, 0, 1, 1],
                       [1, 0, 1, 1], [1, 1, 1, 1]], np.float32)
    vs11 = "vs_1_1\ndcl_position v0\nmov a0.x, c7.x\nmov oD0, c[a0.x + 3]\nmov oPos, v0\n"
    vs20 = "vs_2_0\ndcl_position v0\nmova a0.x, c7.x\nmov oD0, c[a0.x + 3]\nmov oPos, v0\n"
    ins = [-2.4, -1.6, -0.4, 0.4, 1.6, 2.4]
    want11 = [0, 1, 2, 3, 4, 5]         # colours red, yellow, green, cyan, blue, magenta
    want20 = [1, 1, 3, 3, 5, 5]
    for src, want in ((vs11, want11), (vs20, want20)):
        for x, k in zip(ins, want):
            f = np.zeros((8, 4), np.float32)
            f[:7] = colors
            f[7, 0] = x
            out, _, _ = shade(src, vec_inputs(V, 0, [0, 0, 0, 1]), f=f)
            assert_equal_f32(reg(out, ATTR, 0)[:, 0], colors[k])


def test_sgn_like_wine():
    src = """vs_2_0
dcl_position v0
def c0, -0.5, 0.0, 0.5, 12.0
def c1, 1.5, 0.0, 0.0, 0.0
mov oPos, v0
sgn r0, c0, r1, r2
add oD0, r0, c1
"""
    out, _, low = shade(src, vec_inputs(V, 0, [0, 0, 0, 1]))
    assert_equal_f32(reg(out, ATTR, 0)[:, 0], [0.5, 0, 1, 1])        # Windows: 0x008000ff
    assert low.body_instructions == 0                                # all of it is uniform


def test_loop_index_like_wine():
    src = """vs_2_0
dcl_position v0
mov r0, c0
loop aL, i0
add r0, r0, c[aL + 1]
endloop
mov oPos, v0
mov oD0, r0
"""
    f = np.ones((12, 4), np.float32)
    f[0] = 0
    f[8] = (1, 1, 0, 0)
    f[11] = (-1, 0, 0, 0)
    out, _, low = shade(src, vec_inputs(V, 0, [0, 0, 0, 1]), f=f, i=[[2, 10, -3, 0]])
    assert_equal_f32(reg(out, ATTR, 0)[:, 0], [0, 1, 0, 0])           # Windows: green
    assert low.relative_consts and low.int_consts == (0,)


def test_nested_loops_like_wine():
    src = """ps_3_0
def c0, 0, 0, 0, 1
def c1, 0.03125, 0, 0, 0
defi i0, 4, 0, 2, 0
mov r0, c0
loop aL, i0
loop aL, i0
add r0, r0, c1
endloop
endloop
mov oC0, r0
"""
    out, _, low = shade(src, n=20)
    assert_equal_f32(reg(out, COLOR, 0, 20)[:, 7], [0.5, 0, 0, 1])     # Windows: 0x00800000
    assert low.defis == {0: (4, 0, 2, 0)}


def test_constant_clamp_vs_like_wine():
    # vertex shader constants are not clamped (R26): 1.25 - 0.5 = 0.75
    for version in ("vs_1_1", "vs_2_0"):
        src = version + """
dcl_position v0
def c1, 1.25, -0.5, -1.5, 1.0
def c2, -0.5, 1.25, 2.0, 1.0
mov r1, c1
add oD0, r1, c2
mov oPos, v0
"""
        out, _, _ = shade(src, vec_inputs(V, 0, [0, 0, 0, 1]))
        assert_equal_f32(reg(out, ATTR, 0)[:, 0], [0.75, 0.75, 0.5, 2])


def test_compare_instructions_like_wine():
    f = np.array([[0.8, 0.2, 0.2, 0.2], [0.2, 0.8, 0.2, 0.2]], np.float32)
    body = {"sge vec": ("sge oD0, r0, c1", [1, 0, 1, 1]),
            "slt vec": ("slt oD0, r0, c1", [0, 1, 0, 0]),
            "sge scalar": ("sge oD0.x, r0.x, c1.y\nsge oD0.y, r0.y, c1.z\nsge oD0.z, r0.z, c1.x", [1, 1, 1]),
            "slt scalar": ("slt oD0.x, r0.x, c1.z\nslt oD0.y, r0.y, c1.x\nslt oD0.z, r0.z, c1.y", [0, 0, 1])}
    for name, (code, want) in body.items():
        src = "vs_1_1\ndcl_position v0\nmov oPos, v0\nmov r0, c0\n" + code + "\n"
        out, _, _ = shade(src, vec_inputs(V, 0, [0, 0, 0, 1]), f=f)
        assert_equal_f32(reg(out, ATTR, 0)[:len(want), 0], want), name


@pytest.mark.parametrize("c0,code,want", [
    ((0, 0, 0, 0), "nrm r0, c0\nmov r0.z, r0.w", (0, 0, 0)),
    ((2, 0, 0, 0.5), "nrm r0, c0\nmov r0.z, r0.w", (1, 0, 0.25)),
    ((1, 1, 1, 1), "nrm r0, c0\nmov r0.z, r0.w", (0.57735026, 0.57735026, 0.57735026)),
    ((1, 1, 0, 2), "nrm r0, c0.yzwx", (0.4472136, 0, 0.8944272)),
])
def test_nrm_like_wine(c0, code, want):
    # test_nrm_instruction (ps_3_0): the w component is scaled by the xyz length too (R14)
    src = "ps_3_0\n" + code + "\nmov oC0, r0\n"
    out, _, _ = shade(src, f=[c0])
    got = reg(out, COLOR, 0)[:3, 0]
    assert np.allclose(got, want, atol=1e-7)


def test_fp_specials_like_wine():
    # fp_special_test's vertex shader bodies on a zero input (R4, R5, R7, R8, R14, R15)
    cases = {"log r0.x, v1.x": -FLT_MAX, "pow r0.x, v1.x, v1.x": 1.0, "rcp r0.x, v1.x": FLT_MAX,
             "rcp r0.x, -v1.x": FLT_MAX, "rsq r0.x, v1.x": FLT_MAX, "rsq r0.x, -v1.x": FLT_MAX,
             "nrm r0.xyz, v1.x": 0.0}
    for code, want in cases.items():
        src = "vs_2_0\ndcl_position v0\ndcl_texcoord0 v1\n" + code + "\nmov oT0.x, r0.x\nmov oPos, v0\n"
        out, _, _ = shade(src, {**vec_inputs(V, 0, [0, 0, 0, 1]), **vec_inputs(V, 1, [0, 0, 0, 0])})
        assert_equal_f32(out[(TEXOUT, 0, 0)], [want]), code
    src = "vs_2_0\ndcl_position v0\ndcl_texcoord0 v1\nlit r0, v1.xxxx\nmov oT0, r0\nmov oPos, v0\n"
    out, _, _ = shade(src, {**vec_inputs(V, 0, [0, 0, 0, 1]), **vec_inputs(V, 1, [0, 0, 0, 0])})
    assert_equal_f32(reg(out, TEXOUT, 0)[:, 0], [1, 0, 0, 1])


def test_texkill_checks_four_components_in_ps_2_0():
    # Wine texkill_test: ps_2_0 compares x, y, z and w; ps_1_x x, y, z (R24)
    t0 = np.array([[-0.1, 0.9, 0.9, 0.9, 0.5], [0.9, -0.1, 0.9, 0.9, 0.5],
                   [0.9, 0.9, -0.1, 0.9, 0.5], [0.9, 0.9, 0.9, -0.1, 0.5]], np.float32)
    src = "ps_2_0\ndcl t0\ndef c0, 0, 0, 1, 1\ntexkill t0\nmov oC0, c0\n"
    _, kill, low = shade(src, vec_inputs(T, 0, t0))
    assert list(kill) == [True, True, True, True, False] and low.kills
    src = "ps_1_1\ndef c0, 1, 0, 0, 1\ntexkill t0\nmov r0, c0\n"
    out, kill, _ = shade(src, vec_inputs(T, 0, t0))
    assert list(kill) == [True, True, True, False, False]
    assert_equal_f32(reg(out, COLOR, 0)[:, 0], [1, 0, 0, 1])          # ps_1_x's colour is r0


# ---- the lowering's own mechanics ----

def test_reads_see_the_values_before_the_instruction_writes():
    # mov r0, r0.yxzw swaps; a mad whose destination is a source; co-issue reads old values
    src = """vs_2_0
dcl_position v0
mov r0, v0
mov r0, r0.yxwz
mad r0.xy, r0.yx, r0.yy, r0.x
mov oT0, r0
mov oPos, v0
"""
    out, _, _ = shade(src, vec_inputs(V, 0, [1, 2, 3, 4]))
    # after the swap r0 = (2, 1, 4, 3); mad: x = r0.y * r0.y + r0.x = 1 + 2, y = r0.x * r0.y + r0.x = 2 + 2
    assert_equal_f32(reg(out, TEXOUT, 0)[:, 0], [3, 4, 4, 3])


def test_swaps_inside_blocks_read_the_old_values():
    # inside a block writes go to home registers one by one: mov r0.xyw, r0.wxyx (x = w,
    # y = x, w = x) must still read r0 as it was (found by the lane oracle, test_lower_oracle.py)
    src = """vs_2_x
dcl_position v0
def c0, 0, 0, 0, 0
mov r0, v0
if_gt v0.x, c0.x
  mov r0.xyw, r0.wxyx
  dst r1, r0, r0.wzyx
endif
mov oT0, r0
mov oT1, r1
mov oPos, v0
"""
    out, _, _ = shade(src, vec_inputs(V, 0, [[1, -1], [2, 2], [3, 3], [4, 4]]))
    assert_equal_f32(reg(out, TEXOUT, 0, 2).T, [[4, 1, 3, 1], [-1, 2, 3, 4]])
    # dst of (4, 1, 3, 1) and its reverse (1, 3, 1, 4): (1, 1 * 3, 3, 4)
    assert_equal_f32(reg(out, TEXOUT, 1, 2)[:, 0], [1, 3, 3, 4])


def test_inputs_straight_to_outputs_with_an_empty_body():
    # found with the bytecode generator: every output a uniform or an input, no instruction
    # left per block - the inputs must still have registers
    src = "vs_1_1\ndcl_position v0\ndcl_normal v1\nmov r1, v1\nmov oPos, r1.yyzy\nmov oD0, c3\n"
    out, _, low = shade(src, {**vec_inputs(V, 0, [0, 0, 0, 1]), **vec_inputs(V, 1, [5, 6, 7, 8])},
                        f=np.arange(16, dtype=np.float32).reshape(4, 4))
    assert low.body_instructions == 0
    assert_equal_f32(reg(out, RAST, 0)[:, 0], [6, 6, 7, 6])
    assert_equal_f32(reg(out, ATTR, 0)[:, 0], [12, 13, 14, 15])


def test_folds_keep_values_the_stage_reads():
    # found by tools/vm_fuzz.py: add r2.y, r1.z, v2.x with r1.z = -v2.z became sub and the
    # negation vanished, but the stage still reads r1.z through o1.z
    src = """vs_3_0
dcl_position v0
dcl_texcoord1 v2
dcl_position o0
dcl_texcoord0 o1
mov r1.yz, -v2
add r2, r1.yzyx, v2.xxwz
mov o1, r1
mov o0, r2
"""
    out, _, _ = shade(src, {**vec_inputs(V, 0, [0, 0, 0, 1]), **vec_inputs(V, 2, [1, 2, 3, 4])})
    assert_equal_f32(reg(out, TEXOUT, 1)[1:3, 0], [-2, -3])
    assert_equal_f32(reg(out, TEXOUT, 0)[:, 0], [-2 + 1, -3 + 1, -2 + 4, 0 + 3])


def test_coissue_pairs_read_before_either_writes():
    src = "ps_1_4\ndef c0, 0.25, 0.5, 0.75, 1\nmov r0, c0\nmov r0.xyz, r0.w\n+ mov r0.w, r0.x\n"
    out, _, _ = shade(src)
    assert_equal_f32(reg(out, COLOR, 0)[:, 0], [1, 1, 1, 0.25])


def test_swizzles_masks_modifiers_shift_saturate():
    src = """ps_2_x
def c0, 0.25, -0.5, 0.75, 1.0
def c1, 0.5, 0.5, 0.5, 0.5
mov r1, c0
add r0.xy, r1.wzyx, -c1
mov_sat r0.z, -r1.y
abs r0.w, r1.y
mov oC0, r0
"""
    out, _, _ = shade(src)
    assert_equal_f32(reg(out, COLOR, 0)[:, 0], [0.5, 0.25, 0.5, 0.5])
    # ps_1_x source modifiers and result shifts (R17, R18)
    src = """ps_1_4
def c0, 0.25, -0.5, 0.75, 1.0
def c1, 0.5, 0.5, 0.5, 0.5
mov r1, c0
add_x2 r0.x, r1, -c1
mov_sat r0.y, r1_bx2.b
mov r0.z, 1-r1.r
mov_d2 r0.w, r1.a
"""
    out, _, _ = shade(src)
    assert_equal_f32(reg(out, COLOR, 0)[:, 0], [-0.5, 0.5, 0.75, 0.5])


def test_ps_1_x_reads_constants_clamped():
    src = "ps_1_4\ndef c0, 2.0, -3.0, 0.5, 1.0\nmov r0, c0\n"
    out, _, _ = shade(src)
    assert_equal_f32(reg(out, COLOR, 0)[:, 0], [1, -1, 0.5, 1])       # R26


def test_matrix_macros_and_legacy_multiply():
    # a column of the matrix is infinite; the vertex's zero component keeps dp4 finite (R2)
    src = "vs_2_0\ndcl_position v0\nm4x4 oPos, v0, c0\nm3x2 oT0.xy, v0, c0\n"
    f = np.array([[1, 2, 3, 4], [INF, 1, 0, 0], [0, 0, 1, 0], [5, 6, 7, 8]], np.float32)
    out, _, _ = shade(src, vec_inputs(V, 0, [2, 0, 3, 1]), f=f)
    assert_equal_f32(reg(out, RAST, 0)[:, 0], [2 + 0 + 9 + 4, 2 * INF, 3, 2 * 5 + 7 * 3 + 8])
    assert_equal_f32(reg(out, TEXOUT, 0)[:2, 0], [2 + 9, 2 * INF])


def test_static_flow_control_and_calls():
    src = """vs_2_x
dcl_position v0
def c0, 1, 2, 3, 4
mov r0, c0.x
if b0
  add r0, r0, c0.y
else
  call l1
endif
callnz l2, b1
mov oT0, r0
mov oPos, v0
ret
label l1
  mul r0, r0, c0.w
  ret
label l2
  add r0, r0, c0.z
  call l1
  ret
"""
    for b, want in (((0, 0), 4), ((1, 0), 3), ((0, 1), (4 + 3) * 4), ((1, 1), (3 + 3) * 4)):
        out, _, low = shade(src, vec_inputs(V, 0, [0, 0, 0, 1]), b=b)
        assert_equal_f32(out[(TEXOUT, 0, 0)], [want])
    assert low.bool_consts == (0, 1)


def test_dynamic_if_predication_and_breaks():
    src = """vs_2_x
dcl_position v0
def c0, 0, 1, 10, 0.5
defi i0, 255, 0, 1, 0
mov r0, c0.x
mov r1, c0.x
rep i0
  add r0.x, r0.x, c0.y
  break_ge r0.x, v0.x
  setp_lt p0.x, r0.x, v0.y
  (p0.x) add r1.x, r1.x, c0.y
  (!p0.x) add r1.y, r1.y, c0.w
endrep
if_gt v0.z, c0.x
  mov r0.w, c0.z
else
  mov r0.w, -c0.z
endif
mov oT0, r0
mov oT1, r1
mov oPos, v0
"""
    x = np.array([1, 3, 5, 8, 0, 2.5], np.float32)
    y = np.array([2, 2, 10, 3, 5, 0], np.float32)
    z = np.array([1, -1, 0, 5, -5, 1], np.float32)
    out, _, _ = shade(src, {(V, 0, 0): x, (V, 0, 1): y, (V, 0, 2): z, (V, 0, 3): np.ones(6)})
    iters = np.maximum(np.ceil(x), 1)                         # r0.x counts 1, 2, ... until >= x
    assert_equal_f32(out[(TEXOUT, 0, 0)], iters)
    # setp and the predicated adds run in the iterations before the one that breaks
    k = np.arange(1, 256)[None, :] < iters[:, None]
    below = (np.arange(1, 256)[None, :] < y[:, None]) & k      # r0.x < y when setp ran
    assert_equal_f32(out[(TEXOUT, 1, 0)], below.sum(1))
    assert_equal_f32(out[(TEXOUT, 1, 1)], (k & ~below).sum(1) * 0.5)
    assert_equal_f32(out[(TEXOUT, 0, 3)], np.where(z > 0, 10, -10))


def test_uniform_conditions_become_jumps_and_hoist():
    # ifc on two constants is decided once per draw; the products of constants are prologue
    src = """vs_2_x
dcl_position v0
mov r1, c1
mul r0, c0, r1
if_lt c2.x, c2.y
  add r0, r0, c3
endif
add oT0, r0, v0
mov oPos, v0
"""
    f = np.array([[1, 2, 3, 4], [2, 2, 2, 2], [0, 1, 0, 0], [10, 20, 30, 40]], np.float32)
    out, _, low = shade(src, vec_inputs(V, 0, [1, 1, 1, 1]), f=f)
    assert_equal_f32(reg(out, TEXOUT, 0)[:, 0], [13, 25, 37, 49])
    f[2] = (1, 0, 0, 0)
    out, _, _ = shade(src, vec_inputs(V, 0, [1, 1, 1, 1]), f=f)
    assert_equal_f32(reg(out, TEXOUT, 0)[:, 0], [3, 5, 7, 9])
    body = body_ops(low)
    assert "mul" not in body and "if" not in body and "jmz" in body


def test_relative_addressing_out_of_range_reads_zero():
    src = """vs_2_0
dcl_position v0
dcl_texcoord0 v1
mova a0.x, v1.x
mov oT0, c[a0.x + 2]
mov oPos, v0
"""
    f = (np.arange(6 * 4, dtype=np.float32).reshape(6, 4) + 1)
    x = np.array([-3, -2, 0, 3, 4, 100, np.nan], np.float32)
    out, _, low = shade(src, {**vec_inputs(V, 0, [0, 0, 0, 1]), (V, 1, 0): x}, f=f)
    idx = np.where(np.isnan(x), -1, x + 2)
    want = np.where((idx >= 0) & (idx < 6), 4 * idx + 1, 0)
    assert_equal_f32(out[(TEXOUT, 0, 0)], want)
    assert low.relative_consts


def test_ps_3_0_input_array_and_vs_3_0_output_array():
    ps = """ps_3_0
dcl_texcoord0 v0
dcl_texcoord1 v1
dcl_texcoord2 v2
defi i0, 3, 0, 1, 0
def c0, 0, 0, 0, 0
mov r0, c0
loop aL, i0
  add r0, r0, v[aL]
endloop
mov oC0, r0
"""
    inputs = {}
    for j in range(3):
        inputs.update(vec_inputs(V, j, [j + 1, 10 * (j + 1), 0, 1]))
    out, _, low = shade(ps, inputs)
    assert_equal_f32(reg(out, COLOR, 0)[:, 0], [6, 60, 0, 3])
    assert low.input_semantics[(R.D3DDECLUSAGE_TEXCOORD, 2)] == 2
    vs = """vs_3_0
dcl_position v0
dcl_position o0
dcl_texcoord0 o1
dcl_texcoord1 o2
defi i0, 2, 1, 1, 0
def c0, 7, 8, 9, 10
mov o0, v0
loop aL, i0
  mov o[aL], c0
endloop
"""
    out, _, low = shade(vs, vec_inputs(V, 0, [1, 2, 3, 4]))
    assert_equal_f32(reg(out, TEXOUT, 0)[:, 0], [1, 2, 3, 4])
    assert_equal_f32(reg(out, TEXOUT, 1)[:, 0], [7, 8, 9, 10])
    assert_equal_f32(reg(out, TEXOUT, 2)[:, 0], [7, 8, 9, 10])
    assert low.output_semantics[(R.D3DDECLUSAGE_TEXCOORD, 1)] == 2


def test_unwritten_temporaries_read_zero_in_every_block():
    # r1 is read in a loop before any write (R25); the register must be 0 again for the next
    # block, not the last block's value
    src = """vs_2_0
dcl_position v0
defi i0, 2, 0, 0, 0
def c0, 1, 1, 1, 1
rep i0
  add r1, r1, c0
endrep
mov oT0, r1
mov oPos, v0
"""
    out, _, _ = shade(src, vec_inputs(V, 0, [0, 0, 0, 1]), n=40)
    assert_equal_f32(out[(TEXOUT, 0, 0)], np.full(40, 2, np.float32))


def test_phong_ps_lowers_to_a_short_body():
    # the lecture's PhongPS as fxc would compile it for ps_2_0 (directional light): after
    # hoisting the per-pixel work is the two normalisations, the reflection, two dot
    # products, pow and the colour sums
    src = PHONG_PS_2_0
    f = np.array([[0, 5, -10, 0], [0.577, 0.577, -0.577, 0], [1, 0, 0, 1], [0.8, 0.8, 0.8, 1],
                  [1, 0, 0, 1], [0.2, 0.2, 0.2, 1], [1, 1, 1, 1], [0.6, 0.6, 0.6, 1], [8, 0, 0, 0]], np.float32)
    rng = np.random.default_rng(4)
    nrm = rng.standard_normal((3, 50)).astype(np.float32)
    pos = rng.uniform(-5, 5, (3, 50)).astype(np.float32)
    inputs = {**{(T, 0, c): nrm[c] for c in range(3)}, **{(T, 1, c): pos[c] for c in range(3)}}
    out, _, low = shade(src, inputs, f=f)
    n = nrm / np.linalg.norm(nrm, axis=0)
    e = f[0, :3, None] - pos
    e = e / np.linalg.norm(e, axis=0)
    L = f[1, :3, None]
    d = (L * n).sum(0)
    r = 2 * d * n - L
    t = np.maximum((r * e).sum(0), 0) ** 8
    s = np.maximum(d, 0)
    want = (f[4, :3] * f[5, :3])[:, None] + s * (f[2, :3] * f[3, :3])[:, None] + t * (f[6, :3] * f[7, :3])[:, None]
    got = reg(out, COLOR, 0, 50)
    assert np.allclose(got[:3], want, rtol=1e-4, atol=1e-5)
    assert_equal_f32(got[3], np.ones(50))
    assert low.body_instructions <= 22, low.body_instructions
    assert set(low.inputs) == {(T, 0, 0), (T, 0, 1), (T, 0, 2), (T, 1, 0), (T, 1, 1), (T, 1, 2)}


def test_point_light_vs_against_numpy():
    # the lecture's PointLightVS (vs_2_0) lowered, against its equations in float64
    c = point_light_constants()
    rng = np.random.default_rng(8)
    p = rng.uniform(-3, 3, (3, 40)).astype(np.float32)
    nrm = rng.standard_normal((3, 40)).astype(np.float32)
    inputs = {**{(V, 0, k): p[k] for k in range(3)}, **{(V, 1, k): nrm[k] for k in range(3)}}
    out, _, low = shade(POINT_LIGHT_VS_2_0, inputs, f=c)
    P = np.vstack([p, np.ones(40)]).astype(np.float64)
    inv_t = c[0:3, :3].astype(np.float64)          # columns of the row-major matrices
    world = c[4:7].astype(np.float64)
    n = inv_t @ nrm
    n /= np.linalg.norm(n, axis=0)
    pos = world @ P
    L = c[12, :3, None] - pos
    d = np.linalg.norm(L, axis=0)
    L /= d
    ndl = (n * L).sum(0)
    e = c[13, :3, None] - pos
    e /= np.linalg.norm(e, axis=0)
    r = 2 * ndl * n - L
    t = np.maximum((r * e).sum(0), 0) ** c[20, 0]
    diffuse = np.maximum(ndl, 0) * (c[16, :3] * c[17, :3])[:, None]
    spec = t * (c[18, :3] * c[19, :3])[:, None]
    A = c[21, 0] + c[21, 1] * d + c[21, 2] * d * d
    color = (c[14, :3] * c[15, :3])[:, None] + (diffuse + spec) / A
    got = reg(out, ATTR, 0, 40)
    assert np.allclose(got[:3], color, rtol=2e-4, atol=1e-5)
    assert_equal_f32(got[3], np.full(40, c[16, 3], np.float32))
    clip = c[8:12].astype(np.float64) @ P
    assert np.allclose(reg(out, RAST, 0, 40), clip, rtol=1e-6, atol=1e-5)
    assert low.body_instructions <= 46


def test_texture_sampling_is_refused_for_now():
    src = "ps_2_0\ndcl t0.xy\ndcl_2d s0\ntexld r0, t0, s0\nmov oC0, r0\n"
    buf, _ = D3DXAssembleShader(src, len(src), None, None, 0)
    prog = S.load(buf, allow_textures=True)
    with pytest.raises(Exception, match="texture sampling is not supported"):
        lower(prog)


# ---------------------------------------------------------------- stage defaults
def test_outputs_some_lanes_leave_unwritten_hold_the_stage_defaults():
    # vs_2_0: oD0 (1, 1, 1, 1), oD1 0, oT#.w 1, oPts the point size (an input the stage gives)
    src = """vs_2_x
dcl_position v0
def c0, 0.25, 0.5, 0, 0
setp_gt p0.x, v0.x, c0.x
if p0.x
mov oD0, c0
mov oD1, c0
mov oT0, c0
mov oPts, c0.y
mov oFog, c0.y
endif
mov oPos, v0
"""
    x = np.array([0.0, 1.0, 0.0, 1.0], np.float32)
    inputs = vec_inputs(V, 0, [x, x, x, x])
    low = lower(assemble(src))
    pts_key = (RAST, R.D3DSRO_POINT_SIZE, 0)
    assert pts_key in low.inputs
    inputs[pts_key] = np.full(4, 7.0, np.float32)
    out, kill, low = shade(src, inputs, n=4)
    written = [False, True, False, True]
    def expect(w, default):
        return [w if k else default for k in written]
    assert list(reg(out, ATTR, 0, 4)[0]) == expect(0.25, 1.0)
    assert list(reg(out, ATTR, 0, 4)[3]) == expect(0.0, 1.0)
    assert list(reg(out, ATTR, 1, 4)[1]) == expect(0.5, 0.0)
    assert list(reg(out, TEXOUT, 0, 4)[0]) == expect(0.25, 0.0)
    assert list(reg(out, TEXOUT, 0, 4)[3]) == expect(0.0, 1.0)
    assert list(out[pts_key]) == expect(0.5, 7.0)
    assert list(out[(RAST, R.D3DSRO_FOG, 0)]) == expect(0.5, 0.0)
    # vs_3_0 outputs start at 0
    src3 = """vs_3_0
dcl_position v0
dcl_position o0
dcl_color o1
def c0, 0.25, 0.5, 0, 0
setp_gt p0.x, v0.x, c0.x
if p0.x
mov o1, c0
endif
mov o0, v0
"""
    out, kill, low = shade(src3, vec_inputs(V, 0, [x, x, x, x]), n=4)
    assert list(reg(out, TEXOUT, 1, 4)[0]) == expect(0.25, 0.0)
    assert list(reg(out, TEXOUT, 1, 4)[3]) == expect(0.0, 0.0)
    assert not any(k[0] == RAST for k in low.inputs)
