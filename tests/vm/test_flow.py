"""Flow control in the VM: per-lane if/else, loops with aL, rep, breaks, uniform jumps,
predicated writes, texkill, relative addressing through aL and a0 - each against results worked
out by hand or in numpy, on both VM instantiations (vmkit.run)."""
import numpy as np

from vmkit import NAN, assert_equal_f32, run


def test_dynamic_if_else_nested():
    prog = """
    .body
        movi r1, 0.0
        movi r10, 1.0
        movi r11, 2.0
        movi r12, 3.0
        movi r13, -5.0
        movi r3, 9.0
        setgt r2, r0, r1
        if r2, else1
        mov.m r3, r10
    else1: else end1
        mov.m r3, r11
        setlt r4, r0, r13
        if r4, end2
        mov.m r3, r12
    end2: endif
    end1: endif
        add r5, r3, r10
        end
    """
    x = np.array([1, -1, -6, 0, NAN, 5, -5, -5.5] * 3, dtype=np.float32)
    out, _ = run(prog, {0: x}, [3, 5])
    want = np.where(x > 0, 1, np.where(x < -5, 3, 2)).astype(np.float32)
    assert_equal_f32(out[0], want)
    assert_equal_f32(out[1], want + 1)          # after endif every lane runs again


def test_ifn_and_all_lanes_false_skips():
    prog = """
    .body
        movi r1, 0.0
        movi r3, 7.0
        setgt r2, r0, r1
        ifn r2, e1
        movi.m r3, 1.0
    e1: endif
        if r2, e2                   ; no lane is positive: the body is jumped over
        movi.m r3, 100.0
    e2: endif
        end
    """
    x = np.array([-1, -2, 0, NAN], dtype=np.float32)
    out, _ = run(prog, {0: x}, [3])
    assert_equal_f32(out[0], [1, 1, 1, 1])


# Wine loop_index_test: loop aL, i0 with i0 = (2, 10, -3): aL = 10 then 7; c[aL + 1] summed
LOOP_INDEX = """
.body
    movi r0, 0.0
    movi r1, 0.0
    loop i0, after
body:
    ldcl r4, 1, 0
    add r0, r0, r4
    ldcl r4, 1, 1
    add r1, r1, r4
    endloop body
after:
    end
"""


def test_loop_index_like_wine():
    f = np.ones((12, 4), dtype=np.float32)
    f[0] = 0
    f[8] = (1, 1, 0, 0)
    f[11] = (-1, 0, 0, 0)
    out, _ = run(LOOP_INDEX, outputs=[0, 1], f=f, i=[[2, 10, -3, 0]])
    assert_equal_f32(out[:, 0], [0, 1])          # (c11 + c8).xy: green in Wine's test


def test_loop_counts_are_clamped():
    # R21: count to [0, 255], start to [0, 255], step to [-128, 127]
    f = np.arange(256 * 4, dtype=np.float32).reshape(256, 4) / 4      # c[k].x = k
    prog = """
    .body
        movi r0, 0.0
        movi r2, 0.0
        movi r3, 1.0
        loop i0, after
    body:
        ldcl r4, 0, 0
        add r0, r0, r4
        add r2, r2, r3
        endloop body
    after:
        end
    """
    def go(i0):
        out, _ = run(prog, outputs=[0, 2], f=f, i=[i0], n=16)
        return out[:, 0]
    assert_equal_f32(go([3, 5, 2, 0]), [5 + 7 + 9, 3])
    assert_equal_f32(go([1000, 0, 0, 0]), [0, 255])               # count 255
    assert_equal_f32(go([-4, 0, 1, 0]), [0, 0])                   # no iteration
    assert_equal_f32(go([2, 300, -1, 0]), [255 + 254, 2])          # start 255
    assert_equal_f32(go([3, 0, 500, 0]), [0 + 127 + 254, 3])       # step 127; aL 254 still in range
    assert_equal_f32(go([3, 0, -500, 0]), [0 + 0 + 0, 3])          # step -128: aL -128, -256 read 0 (R20)
    out, _ = run(prog, outputs=[2], f=f, n=16)                     # i0 not given: reads 0
    assert_equal_f32(out[0, :1], [0])


def test_nested_loops_like_wine():
    # Wine nested_loop_test: two loop aL, i0 with i0 = (4, 0, 2): 16 additions of 1/32
    prog = """
    .body
        movi r0, 0.0
        movi r1, 0.03125
        loop i0, outer_end
    outer:
        loop i0, inner_end
    inner:
        add r0, r0, r1
        endloop inner
    inner_end:
        endloop outer
    outer_end:
        end
    """
    out, _ = run(prog, outputs=[0], i=[[4, 0, 2, 0]])
    assert_equal_f32(out[0], np.full(16, 0.5, np.float32))


def test_al_is_the_innermost_loop_and_rep_keeps_it():
    f = np.arange(64 * 4, dtype=np.float32).reshape(64, 4) / 4      # c[k].x = k
    prog = """
    .body
        movi r0, 0.0
        movi r5, 100.0
        loop i0, a_end              ; aL = 1, 2
    a:
        rep i2, r_end               ; twice, aL still the loop's
    r:
        ldcl r4, 0, 0
        add r0, r0, r4
        endloop r
    r_end:
        loop i1, b_end              ; aL = 10, 20
    b:
        ldcl r4, 0, 0
        add r0, r0, r4
        endloop b
    b_end:
        ldcl r4, 0, 0               ; the outer aL again
        mul r4, r4, r5
        add r0, r0, r4
        endloop a
    a_end:
        end
    """
    out, _ = run(prog, outputs=[0], f=f, i=[[2, 1, 1, 0], [2, 10, 10, 0], [2, 0, 0, 0]])
    # per outer iteration: 2 aL (rep) + 10 + 20 + 100 aL
    assert out[0, 0] == (2 * 1 + 30 + 100) + (2 * 2 + 30 + 200)


def test_per_lane_breakc():
    # count up to min(ceil(x), 10) per lane: breakc when r1 >= x
    prog = """
    .body
        movi r1, 0.0
        movi r2, 1.0
        loop i0, after
    body:
        add.m r1, r1, r2
        setge r3, r1, r0
        brkc r3
        endloop body
    after:
        add r4, r1, r2
        end
    """
    x = np.array([0.5, 3, 2.5, 20, -1, 7, 10, 11, NAN, 1, 2, 3, 4, 5, 6, 9], dtype=np.float32)
    out, _ = run(prog, {0: x}, [1, 4], i=[[10, 0, 1, 0]])
    want = np.minimum(np.maximum(np.ceil(np.nan_to_num(x, nan=100)), 1), 10).astype(np.float32)
    assert_equal_f32(out[0], want)
    assert_equal_f32(out[1], want + 1)


def test_break_inside_if_leaves_the_loop_early():
    # every lane breaks in its 3rd iteration, from inside an if: the VM leaves the loop with
    # the if's mask stack unwound; code after the loop runs on every lane again
    prog = """
    .body
        movi r1, 0.0
        movi r2, 1.0
        movi r6, 3.0
        movi r9, 0.0
        loop i0, after
    body:
        add r1, r1, r2
        setge r3, r1, r6
        if r3, skip
        setge r7, r0, r9
        if r7, inner
        brk
    inner: else inner_end
        brk
    inner_end: endif
    skip: endif
        endloop body
    after:
        add r4, r1, r2
        end
    """
    x = np.linspace(-3, 3, 13).astype(np.float32)
    out, _ = run(prog, {0: x}, [1, 4], i=[[255, 0, 1, 0]])
    assert_equal_f32(out[0], np.full(13, 3, np.float32))
    assert_equal_f32(out[1], np.full(13, 4, np.float32))


def test_uniform_jumps_from_bool_constants():
    prog = """
        ldb r0, b0
        ldb r1, b1
    .body
        movi r2, 1.0
        jmz r0, no_b0               ; if b0
        movi r2, 2.0
    no_b0:
        jmz r1, no_b1               ; if b1
        movi r3, 5.0
        add r2, r2, r3
        jmp done
    no_b1:
        movi r3, 0.5
        mul r2, r2, r3
    done:
        end
    """
    for b, want in [((0, 0), 0.5), ((1, 0), 1.0), ((0, 7), 6.0), ((1, 1), 7.0)]:
        out, _ = run(prog, outputs=[2], b=b)
        assert_equal_f32(out[0], np.full(16, want, np.float32))
    out, _ = run(prog, outputs=[2])                                 # no bool constants: false
    assert out[0, 0] == 0.5


def test_predicated_write_is_a_select():
    # (p0.x) add r0, r1, r2 lowers to add t, r1, r2; sel r0, p0.x, t, r0 (R23)
    prog = """
    .body
        movi r9, 0.0
        setgt r5, r1, r9
        add r6, r1, r2
        sel r0, r5, r6, r0
        mnot r7, r5
        sel r8, r7, r6, r0          ; (!p0.x)
        end
    """
    a = np.array([1, -1, 2, -2, NAN], dtype=np.float32)
    out, _ = run(prog, {0: [10] * 5, 1: a, 2: [100] * 5}, [0, 8])
    assert_equal_f32(out[0], [101, 10, 102, 10, 10])
    assert_equal_f32(out[1], [101, 99, 102, 98, NAN])


def test_kill_under_flow_control():
    prog = """
    .body
        movi r9, 0.0
        kill r0                     ; x < 0
        setgt r2, r1, r9
        if r2, e
        kill r1                     ; never: r1 > 0 here
        kill r0                     ; already killed lanes stay killed
    e: else e2
        kill r1                     ; y < 0 in the else lanes only
    e2: endif
        end
    """
    x = np.array([1, -1, 1, -1, NAN, 0, -0.0, 2], dtype=np.float32)
    y = np.array([1, 1, -1, -1, 1, -0.5, 3, NAN], dtype=np.float32)
    _, kill = run(prog, {0: x, 1: y})
    assert list(kill) == [False, True, True, True, False, True, False, False]


def test_relative_constants_through_a0():
    # R20: c[a0.x + 2] per lane; outside [0, nf) reads 0 (Wine: "c[256] is 0 most of the time")
    f = np.arange(8 * 4, dtype=np.float32).reshape(8, 4) + 1
    prog = """
    .body
        mova r1, r0
        ldcr r2, r1, 2, 1
        movaf r3, r0
        ldcr r4, r3, 2, 3
        end
    """
    x = np.array([0, 1, -2, 5, 5.6, 6, -3, 1e9, NAN, -2.4, 2.5, -0.5], dtype=np.float32)
    out, _ = run(prog, {0: x}, [2, 4], f=f)
    idx = np.where(np.isnan(x), -99, np.sign(x) * np.floor(np.abs(x.astype(np.float64)) + 0.5)) + 2
    want = np.where((idx >= 0) & (idx < 8), 4 * idx + 2, 0).astype(np.float32)
    assert_equal_f32(out[0], want)
    idx = np.where(np.isnan(x), -99, np.floor(x.astype(np.float64))) + 2
    want = np.where((idx >= 0) & (idx < 8), 4 * idx + 4, 0).astype(np.float32)
    assert_equal_f32(out[1], want)


def test_register_arrays_through_al():
    # vs_3_0 o[aL] writes and ps_3_0 v[aL] reads: rst / rld on a register array of 3
    # elements (registers 10, 14, 18 for component x); outside it: reads 0, writes dropped
    prog = """
    .body
        movi r10, 0.0
        movi r14, 0.0
        movi r18, 0.0
        movi r1, 0.0
        movi r2, 1.0
        loop i0, after
    body:
        add r1, r1, r2
        rst 10, 3, 0, r1
        rld r3, 10, 3, 0
        rld r4, 10, 3, -1
        add r5, r3, r4
        rst 10, 3, 0, r5
        endloop body
    after:
        end
    """
    out, _ = run(prog, outputs=[10, 14, 18], i=[[5, -1, 1, 0]], nregs=24)
    # aL = -1 (clamped start 0!) -> start is clamped to 0: aL = 0, 1, 2, 3, 4
    assert_equal_f32(out[:, 0], [1, 2 + 1, 3 + 3])


def test_loop_in_an_empty_branch_is_skipped():
    prog = """
    .body
        movi r1, 0.0
        movi r2, 1.0
        setgt r3, r0, r1
        if r3, e
        loop i0, after
    body:
        add.m r1, r1, r2
        endloop body
    after:
    e: endif
        end
    """
    out, _ = run(prog, {0: np.array([-1, 2, -3, 4], np.float32)}, [1], i=[[3, 0, 1, 0]])
    assert_equal_f32(out[0], [0, 3, 0, 3])


def test_partial_blocks_and_many_blocks():
    # n not a multiple of 16: the dead lanes of the last block must not keep a loop going
    prog = """
    .body
        movi r1, 0.0
        movi r2, 1.0
        loop i0, after
    body:
        add.m r1, r1, r2
        setge r3, r1, r0
        brkc r3
        endloop body
    after:
        end
    """
    x = (np.arange(37) % 7 + 1).astype(np.float32)
    out, _ = run(prog, {0: x}, [1], i=[[255, 0, 1, 0]])
    assert_equal_f32(out[0], x)


def test_prologue_runs_once_and_feeds_every_block():
    prog = """
        ldc r0, c1.z
        movi r1, 3.0
        mul r2, r0, r1
    .body
        add r4, r3, r2
        end
    """
    f = np.zeros((2, 4), np.float32)
    f[1, 2] = 2.5
    x = np.arange(40, dtype=np.float32)
    out, _ = run(prog, {3: x}, [4], f=f)
    assert_equal_f32(out[0], x + 7.5)
