"""R27, the instruction budget: a lane executes at most 65535 D3D9 instructions and stops before
the next, keeping what it wrote. The lowering counts only when a program's worst case exceeds the
budget (then every D3D9 register write is masked); the VM's per-lane counts must stop each lane
exactly where the reference executor stops it: loops of different lengths per lane (breakc),
passes through endrep/endloop, ifs, calls and rets, a stop inside a branch or a subroutine."""
import numpy as np
import pytest

from d3d9emu._ffi import lib as R
from d3d9emu.caps import MAX_INSTRUCTIONS_EXECUTED
from d3d9emu.vm.lower import MAX_EXECUTED
from refkit import compare, v_inputs
from test_lower import body_ops

N = 16


def budget_ops(low):
    return body_ops(low).count("budget")


def test_the_budget_is_the_caps_value():
    assert MAX_EXECUTED == MAX_INSTRUCTIONS_EXECUTED == 65535


def test_the_rule_table_example():
    # tests/shader/test_rules.py: oC0 holds 85 * 255 + 112
    src = ("ps_3_0\ndefi i0, 255, 0, 0, 0\nmov r0, c0\nrep i0\nrep i0\nadd r0, r0, c1\nmov oC0, r0\n"
           "endrep\nendrep\n")
    ref, runs = compare(src, {}, 2, f=[[0] * 4, [1] * 4])
    assert list(ref.outputs[(R.D3DSPR_COLOROUT, 0)][:, 0]) == [85 * 255 + 112] * 2
    assert budget_ops(runs["native"][2]) > 0


def test_programs_within_the_budget_do_not_count():
    src = ("vs_3_0\ndcl_position v0\ndcl_texcoord o0\ndefi i0, 255, 0, 0, 0\nmov r0, v0\nrep i0\n"
           "add r0, r0, c0\nmul r0, r0, c1\nendrep\nmov o0, r0\n")
    ref, runs = compare(src, v_inputs(np.arange(4 * N), N), N, f=[[1] * 4, [0.5] * 4])
    assert budget_ops(runs["native"][2]) == 0
    # an int constant from the device could be 255: 255 * 255 passes might run - counted
    src2 = src.replace("defi i0, 255, 0, 0, 0\n", "").replace("rep i0\n", "rep i0\nrep i1\n", 1).replace(
        "endrep\n", "endrep\nendrep\n", 1)
    # whether it is decides each draw: the uncounted program, and a counted variant for the
    # draws whose int constants could pass the budget
    ref, runs = compare(src2, v_inputs(np.arange(4 * N), N), N, f=[[1] * 4, [0.5] * 4], i=[[3, 0, 0, 0], [2, 0, 0, 0]])
    low = runs["native"][2]
    assert not low.counts and budget_ops(low) == 0
    assert low.counted.counts and budget_ops(low.counted) > 0
    assert low.for_constants([[3, 0, 0, 0], [2, 0, 0, 0]]) is low
    assert low.for_constants([[255, 0, 0, 0], [100, 0, 0, 0]]) is low.counted
    assert low.for_constants([[255, 0, 0, 0], [80, 0, 0, 0]]) is low     # 255 * (80 * 3 + 3) + 3 passes
    ref, runs = compare(src2, v_inputs(np.arange(4 * N), N), N, f=[[1] * 4, [0.5] * 4], i=[[255, 0, 0, 0], [255, 0, 0, 0]])
    assert (R.D3DSPR_OUTPUT, 0) not in ref.outputs      # the lanes stopped inside the loops


NESTED = """vs_3_0
dcl_position v0
dcl_texcoord o0
dcl_texcoord1 o1
defi i0, 255, 0, 0, 0
def c0, 0, 1, 0, 0
mov r0, c0.x
mov r1, c0.x
mov r2, c0.x
rep i0
  mov r0.x, c0.x
  rep i0
    add r0.x, r0.x, c0.y
    add r2.x, r2.x, c0.y
    break_ge r0.x, v0.x
    mov o0.x, r2.x
  endrep
  add r1.x, r1.x, c0.y
  mov o0.y, r1.x
  if_lt r1.x, v0.y
    mov o1.x, r1.x
  else
    add r2.y, r2.y, c0.y
    mov o1.y, r2.y
  endif
endrep
mov o0.w, c0.y
"""


@pytest.mark.parametrize("seed", range(2))
def test_lanes_stop_at_different_points(seed):
    # v0.x: the inner loop's length per lane (breakc), v0.y: where the if switches sides; the
    # lanes reach the budget in different loops, passes and branches
    rng = np.random.default_rng(seed)
    v = np.zeros((N, 4), np.float32)
    v[:, 0] = rng.integers(1, 60, N)
    v[:, 1] = rng.integers(0, 300, N)
    ref, runs = compare(NESTED, v_inputs(v, N), N)
    finished = ref.written[(R.D3DSPR_OUTPUT, 0)][:, 3]
    assert 0 < finished.sum() < N             # some lanes ran to the end, the others stopped


SUBROUTINES = """vs_3_0
dcl_position v0
dcl_texcoord o0
defi i0, 255, 0, 0, 0
defi i1, 200, 0, 0, 0
def c0, 0, 1, 0, 0
defb b0, true
mov r0, c0.x
mov r1, c0.x
loop aL, i0
  rep i1
    call l1
    callnz l2, b0
    setp_lt p0.x, r0.x, v0.x
    callnz l3, p0.x
  endrep
endloop
mov o0.w, c0.y
ret
label l1
add r0.x, r0.x, c0.y
mov o0.x, r0.x
ret
label l2
add r1.x, r1.x, c0.y
ret
label l3
mov o0.y, r1.x
mov o0.z, r0.x
ret
"""


@pytest.mark.parametrize("seed", range(3))
def test_calls_and_rets_count(seed):
    rng = np.random.default_rng(seed)
    v = np.zeros((N, 4), np.float32)
    v[:, 0] = rng.integers(0, 20000, N)
    ref, runs = compare(SUBROUTINES, v_inputs(v, N), N)
    assert budget_ops(runs["native"][2]) > 0


def test_a_lane_stopping_inside_a_branch_keeps_its_writes():
    # per-lane budget end inside a dynamic if: the else branch and the code after stay unrun
    src = """vs_3_0
dcl_position v0
dcl_texcoord o0
defi i0, 255, 0, 0, 0
def c0, 0, 1, 2, 0
mov r0, c0.x
rep i0
  rep i0
    add r0.x, r0.x, c0.y
    if_lt r0.x, v0.x
      mov o0.x, r0.x
      mov o0.y, c0.z
    else
      mov o0.z, r0.x
    endif
  endrep
endrep
mov o0.w, c0.y
"""
    v = np.zeros((N, 4), np.float32)
    v[:, 0] = np.linspace(0, 30000, N).astype(np.int32)
    compare(src, v_inputs(v, N), N)


def test_lanes_that_finish_early_are_not_affected():
    # lanes that leave the outer loop at once run on to the end; the others stop
    src = NESTED.replace("  mov r0.x, c0.x\n", "  mov r0.x, c0.x\n  break_lt v0.z, c0.y\n")
    v = np.zeros((N, 4), np.float32)
    v[:, 0] = 255
    v[:, 1] = 100
    v[::2, 2] = 0.0
    v[1::2, 2] = 5.0
    ref, runs = compare(src, v_inputs(v, N), N)
    w = ref.written[(R.D3DSPR_OUTPUT, 0)][:, 3]
    assert list(w) == [True, False] * (N // 2)


OFFSET = """mov r3, c0.x
rep i0
  break_ge r3.x, v0.y
  add r3.x, r3.x, c0.y
endrep
mov r4, c0.x
rep i0
  break_ge r4.x, v0.z
  add r4.x, r4.x, c0.y
  mov r5, r4
endrep
"""
# lanes run v0.y passes of the first loop (3 instructions each) and v0.z of the second (4
# each) before the loops that reach the budget: so it ends at a different place in them for
# each lane, at every position of their bodies (3a + 4b takes every residue)


def offsets():
    v = np.zeros((N, 4), np.float32)
    v[:, 1] = np.arange(N) % 2
    v[:, 2] = np.arange(N) // 2 % 3
    return v


def last_kill_test(a, b, body, pos):
    """r0.x at the last texkill a lane with offsets a, b executes before the budget: the main
    loops (rep 255 / rep 255, a body of ``body`` instructions with the add of r0 first and the
    texkill at ``pos``) after the offset loops. Counted as R27 says."""
    count = 1 + (1 + 3 * a + 1) + 1 + (1 + 4 * b + 1) + 1    # movs, loops, the outer rep
    r0 = last = 0
    for _outer in range(255):
        count += 1                                          # the inner rep
        for _inner in range(255):
            for k in range(body + 1):                       # the body, then endrep
                count += 1
                if count > 65535:
                    return last
                if k == 0:
                    r0 += 1
                if k == pos:
                    last = r0
        count += 1                                          # the outer endrep
        if count > 65535:
            return last
    return last


def test_kill_near_the_budget():
    # texkill is an effect a stopped lane must not have - nor may the instructions after it in
    # its group hide it: each lane's threshold is r0 at the last texkill it executes, so it is
    # killed exactly when that texkill runs
    src = """ps_3_0
dcl_texcoord v0
defi i0, 255, 0, 0, 0
def c0, 0, 1, -1, 0
mov r0, c0.x
""" + OFFSET + """rep i0
  rep i0
    add r0.x, r0.x, c0.y
    add r1, v0.x, -r0.x
    texkill r1
    add r2, r1, c0.y
    mul r2, r2, r1
  endrep
endrep
mov oC0, r0
"""
    v = offsets()
    v[:, 0] = [last_kill_test(int(a), int(b), 5, 2) - 1 for a, b in zip(v[:, 1], v[:, 2])]
    v[::2, 0] += 1                          # even lanes: their last texkill does not kill
    ref, runs = compare(src, v_inputs(v, N), N)
    assert list(ref.killed) == [False, True] * (N // 2)


def test_relative_output_writes_near_the_budget():
    # vs_3_0 o[aL] writes (register arrays) stop with the lane too
    src = """vs_3_0
dcl_position v0
dcl_texcoord0 o0
dcl_texcoord1 o1
dcl_texcoord2 o2
dcl_texcoord3 o3
defi i0, 4, 0, 1, 0
defi i1, 255, 0, 0, 0
def c0, 0, 1, 0, 0
mov r0, c0.x
""" + OFFSET.replace("rep i0", "rep i1") + """rep i1
  rep i1
    loop aL, i0
      add r0.x, r0.x, c0.y
      mov o[aL].x, r0.x
      add r2, r0, c0.y
      mul r2, r2, r0
    endloop
  endrep
endrep
"""
    ref, runs = compare(src, v_inputs(offsets(), N), N)
    assert runs["native"][2].counted is None and runs["native"][2].counts
    o = [ref.outputs[(R.D3DSPR_OUTPUT, k)][:, 0] for k in range(4)]
    assert len({tuple(x) for x in zip(*o)}) >= 3    # the lanes stopped in different places
