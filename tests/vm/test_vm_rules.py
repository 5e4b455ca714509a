"""docs/shader-arithmetic.md, rule by rule: one focused check of each rule R1-R26 on the VM
(through bytecode where the rule is about the D3D9 instruction, on VM instructions where it is
about arithmetic), with the values worked out by hand. The other test files cover each rule more
widely (test_ops.py: every instruction over special values; test_lower.py: Wine's shaders)."""
import numpy as np

from d3d9emu._ffi import lib as R
from test_lower import ATTR, COLOR, RAST, TEXOUT, V, reg, shade, vec_inputs
from vmkit import FLT_MAX, INF, NAN, assert_equal_f32, bits, op, run

POS = vec_inputs(V, 0, [0, 0, 0, 1])


def vs(body, f=None, i=None, b=None, inputs=None, version="vs_2_x"):
    src = "%s\ndcl_position v0\ndcl_texcoord0 v1\n%s\nmov oPos, v0\n" % (version, body)
    out, kill, low = shade(src, {**POS, **(inputs or {})}, f=f, i=i, b=b)
    return reg(out, TEXOUT, 0), low


def test_r1_denormals_become_signed_zeros():
    # inputs, constants, literals and results
    out, _ = run(".body\n ldc r1, c0.x\n movi r2, -1e-40\n mul r3, r4, r5\n mov r6, r0\n end",
                 {0: [-1e-40], 4: [1e-20], 5: [-1e-20]}, [1, 2, 3, 6], f=[[1e-39, 0, 0, 0]])
    assert list(bits(out[:, 0])) == [0, 0x80000000, 0x80000000, 0x80000000]


def test_r2_legacy_multiply_in_every_instruction_that_multiplies():
    f = [[0, 0, 0, 0], [INF, NAN, -INF, INF], [1, 1, 1, 1]]
    got, _ = vs("mov r1, c1\nmul r0, c0, r1\nmov oT0, r0", f=f)
    assert_equal_f32(got[:, 0], [0, 0, 0, 0])
    body = ("mov r1, c1\nmov r2, c2\nmad r0.x, c0.x, r1.x, r2.x\ndp3 r0.y, c0, r1\ndp4 r0.z, c0, r1\n"
            "lrp r0.w, c0.x, r1.x, r2.x\nmov oT0, r0")
    got, _ = vs(body, f=f)
    assert_equal_f32(got[:, 0], [1, 0, 0, 1])
    got, _ = vs("mov r1, c1\nnrm r0.xyz, c0\ncrs r2.xyz, c0, r1\nadd r0.w, r2.x, r2.y\nmov oT0, r0", f=f)
    assert_equal_f32(got[:, 0], [0, 0, 0, 0])
    got, _ = vs("mov r1, c1\nmov r3, c0\ndst r0, r3, r1\nm4x4 r2, r3, c1\nmov r0.x, r2.y\nmov oT0, r0",
                f=[[0, 0, 0, 0], [INF, NAN, -INF, INF], [1, 1, 1, 1], [2, 2, 2, 2], [3, 3, 3, 3]])
    assert_equal_f32(got[:, 0], [0, 0, 0, INF])         # dst.y = 0 (x) NaN = 0; m4x4 row 1 of zeros


def test_r3_order_and_no_fused_multiply_add():
    # (1e30 (x) 1 + 1 (x) 1) + -1e30 (x) 1 = 0 left to right; an FMA would not change mad's
    # 0.1 * 10 - 1 = 0 in float32 when fused (it gives 1.49e-8)
    assert_equal_f32(op("dp3", [1e30], [1], [-1e30], [1], [1], [1]), [0.0])
    assert_equal_f32(op("mad", [0.1], [10.0], [-1.0]), [0.0])


def test_r4_r5_rcp_and_rsq_of_zero():
    assert_equal_f32(op("rcp", [0.0, -0.0, 1.0, INF]), [FLT_MAX, FLT_MAX, 1.0, 0.0])
    assert_equal_f32(op("rsq", [0.0, -0.0, 1.0, -4.0, INF]), [FLT_MAX, FLT_MAX, 1.0, 0.5, 0.0])


def test_r6_exp_and_vs_1_1_expp():
    assert_equal_f32(op("exp", [3.0, 128.0, -126.5, -INF]), [8.0, INF, 0.0, 0.0])
    got, _ = vs("def c0, 2.5, 0, 0, 0\nexpp r0, c0.x\nmov oT0, r0", version="vs_1_1")
    assert_equal_f32(got[:2, 0], [4.0, 0.5])
    assert abs(got[2, 0] - 2 ** 2.5) < 1e-5 and got[3, 0] == 1.0


def test_r7_log_of_zero_and_of_negatives():
    assert_equal_f32(op("log", [0.0, -8.0, 0.25, INF]), [-FLT_MAX, 3.0, -2.0, INF])


def test_r8_pow():
    assert_equal_f32(op("pow", [0, 0, 0, -2, NAN, 1], [0, 3, -3, 2, 0, NAN]), [1, 0, INF, 4, 1, 1])


def test_r9_max_min_operand_order():
    assert_equal_f32(op("max", [NAN, 0.0], [0.0, NAN]), [0.0, NAN])
    assert_equal_f32(op("min", [NAN, 0.0], [0.0, NAN]), [0.0, NAN])


def test_r10_comparisons():
    assert_equal_f32(op("slt", [NAN, 1], [1, 2]), [0, 1])
    assert_equal_f32(op("sge", [NAN, 2], [1, 2]), [0, 1])
    assert_equal_f32(op("cmp", [NAN, -0.0, -1], [1, 1, 1], [2, 2, 2]), [2, 1, 2])
    assert_equal_f32(op("cnd", [NAN, 0.5, 0.6], [1, 1, 1], [2, 2, 2]), [2, 2, 1])
    assert_equal_f32(op("sgn", [0.0, -0.0, NAN, -3]), [0, 0, 0, -1])
    assert list(op("setne", [NAN], [NAN]).view(np.int32)) == [-1]
    assert list(op("seteq", [NAN], [NAN]).view(np.int32)) == [0]


def test_r11_saturate_nan():
    # FLT_MAX, -0 (x) ... = 0, inf - inf = NaN -> 0, -FLT_MAX -> 0
    src = ("ps_2_0\ndef c0, 0, 0, 0, 0\ndef c1, 1e38, 1e38, 0, 0\nrcp r1.x, c0.x\nmul r1.y, r1.x, -c0.x\n"
           "mov r2, c1\nmul r2.x, r2.x, c1.y\nadd r1.z, r2.x, -r2.x\nlog r1.w, c0.x\nmov_sat oC0, r1\n")
    out, _, _ = shade(src)
    assert_equal_f32(reg(out, COLOR, 0)[:, 0], [1, 0, 0, 0])


def test_r12_frc():
    assert_equal_f32(op("frc", [-0.25, 2.75, -1e-9, INF]), [0.75, 0.75, 1.0, NAN])


def test_r13_sincos():
    c, s = op("sincos", [0.0, np.pi / 2, np.pi, INF], nout=2)
    assert np.allclose(c[:3], [1, 0, -1], atol=3e-7) and np.allclose(s[:3], [0, 1, 0], atol=3e-7)
    assert np.isnan(c[3]) and np.isnan(s[3])


def test_r14_nrm_of_zero_and_its_w():
    # (a source swizzle is indexed by the destination component: r1.xxzw gives z <- z, w <- w)
    got, _ = vs("def c0, 0, 0, 0, 0\ndef c1, 0, 3, 4, 10\nnrm r0, c0\nnrm r1, c1\nmov r0.zw, r1.xxzw\nmov oT0, r0")
    assert_equal_f32(got[:, 0], [0, 0, 0.8, 2.0])


def test_r15_lit():
    got, _ = vs("def c0, 0.5, 0.5, 0, 2\nlit r0, c0\nmov oT0, r0")
    assert_equal_f32(got[:, 0], [1, 0.5, 0.25, 1])
    got, _ = vs("def c0, -0.5, 0.5, 0, 2\nlit r0, c0\nmov oT0, r0")
    assert_equal_f32(got[:, 0], [1, 0, 0, 1])


def test_r16_dst():
    got, _ = vs("def c0, 9, 2, 3, 9\ndef c1, 9, 5, 9, 7\nmov r1, c1\ndst r0, c0, r1\nmov oT0, r0")
    assert_equal_f32(got[:, 0], [1, 10, 3, 7])


def test_r17_r18_modifiers_and_shifts():
    src = "ps_1_4\ndef c0, 0.75, 0.5, 0.25, 1\nmov r1, c0\nadd_x4 r0.x, r1_bias, c0.b\nmov_d8 r0.y, -r1.a\nmov r0.z, r1_bx2.r\nmov r0.w, 1-r1.g\n"
    out, _, _ = shade(src)
    assert_equal_f32(reg(out, COLOR, 0)[:, 0], [(0.25 + 0.25) * 4, -0.125, 0.5, 0.5])


def test_r19_address_register_rounding():
    assert list(op("mova", [1.5, -1.5, 0.4999]).view(np.int32)) == [2, -2, 0]
    assert list(op("movaf", [1.5, -1.5]).view(np.int32)) == [1, -2]


def test_r20_relative_addressing_outside_reads_zero():
    f = np.ones((4, 4), np.float32)
    got, _ = vs("def c10, 20, -1, 0, 0\nmova a0.xy, c10\nmov r0.x, c[a0.x + 0].x\nmov r0.y, c[a0.y + 0].x\n"
                "mov r0.zw, c[a0.y + 1].x\nmov oT0, r0", f=f)
    # the constant array has 11 registers (the device's 4, the def at c10): c[20] and c[-1]
    # read 0; c[0] is 1
    assert_equal_f32(got[:, 0], [0, 0, 1, 1])


def test_r21_loop_counts_clamped():
    got, _ = vs("def c0, 1, 0, 0, 0\nmov r0, c0.y\nrep i0\nadd r0.x, r0.x, c0.x\nendrep\nmov oT0, r0",
                i=[[100000, 0, 0, 0]])
    assert got[0, 0] == 255


def test_r22_bool_constants_nonzero_true():
    got, _ = vs("def c0, 1, 2, 0, 0\nmov r0, c0.z\nif b3\nmov r0.x, c0.y\nendif\nmov oT0, r0", b=[0, 0, 0, 7])
    assert got[0, 0] == 2


def test_r23_predicated_write():
    got, _ = vs("def c0, 1, -1, 1, -1\ndef c1, 0, 0, 0, 0\ndef c2, 5, 5, 5, 5\nmov r1, c1\nsetp_gt p0, c0, r1\n"
                "mov r0, c1\n(p0.wzyx) mov r0, c2\nmov oT0, r0")
    # p0 = (T, F, T, F); .wzyx gives x <- p0.w (F), y <- p0.z (T), z <- p0.y (F), w <- p0.x (T)
    assert_equal_f32(got[:, 0], [0, 5, 0, 5])


def test_r24_texkill_components():
    t = {(R.D3DSPR_TEXTURE, 0, c): np.array([1, 1, 1, -1], np.float32)[[c]] for c in range(4)}
    _, kill, _ = shade("ps_2_0\ndcl t0\ntexkill t0\nmov oC0, t0\n", t)
    assert list(kill) == [True]
    _, kill, _ = shade("ps_1_1\ntexkill t0\nmov r0, t0\n", t)
    assert list(kill) == [False]


def test_r25_unwritten_registers_read_zero():
    got, _ = vs("add r0, r5, r7\nmov oT0, r0")
    assert_equal_f32(got[:, 0], [0, 0, 0, 0])


def test_r26_constant_clamping_only_in_ps_1_x():
    got, _ = vs("def c0, 3, -3, 0.5, 0\nmov oT0, c0", version="vs_1_1")
    assert_equal_f32(got[:, 0], [3, -3, 0.5, 0])
    out, _, _ = shade("ps_1_1\ndef c0, 3, -3, 0.5, 0\nmov r0, c0\n")
    assert_equal_f32(reg(out, COLOR, 0)[:, 0], [1, -1, 0.5, 0])


def test_stage_outputs_are_the_registers_written():
    # what the vertex stage reads: oPos, oD0, oT0 (the colour saturation is the stage's, later)
    _, low = vs("def c0, 2, 0, 0, 1\nmov oD0, c0\nmov oT0, c0")
    assert set(k[:2] for k in low.outputs) == {(RAST, 0), (ATTR, 0), (TEXOUT, 0)}
