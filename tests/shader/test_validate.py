"""Malformed bytecode and broken validation rules: a D3DError naming the rule, never a crash."""
import ctypes

import numpy as np
import pytest

from d3d9emu import D3DERR_INVALIDCALL, D3DXSHADER_SKIPVALIDATION, D3DError
from d3d9emu.shader import Limits, decode, encode, load
from d3d9emu.shader.asm import assemble

VS20 = 0xFFFE0200
END = 0x0000FFFF
MOV_R0_R1 = [0x02000001, 0x800F0000, 0x80E40001]


def raises(tokens, *fragments, **kw):
    with pytest.raises(D3DError) as e:
        load(tokens, **kw)
    assert e.value.hr == D3DERR_INVALIDCALL
    for f in fragments:
        assert f in e.value.message, e.value.message
    return e.value.message


def asm(src):
    return list(assemble(src, D3DXSHADER_SKIPVALIDATION, operand_checks=False)[0])


# --- the stream itself ------------------------------------------------------------------------
def test_structure():
    raises([], "empty")
    raises([0x12345678, END], "not a version token")
    raises([0xFFFE0400, END], "unsupported shader version vs_4_0")
    raises([0xFFFE0100, END], "unsupported shader version vs_1_0")
    raises([0xFFFE02FF, END], "unsupported shader version")  # vs_2_sw
    raises([VS20] + MOV_R0_R1, "without an end token")
    raises([VS20] + MOV_R0_R1[:2], "runs past the end")
    raises([VS20, 0x02000001, 0x800F0000], "runs past the end")
    raises([VS20] + MOV_R0_R1 + [END, 0], "1 token(s) after the end token")
    raises([VS20, 0x8000FFFF], "malformed end token")
    raises([VS20, 0x03000001, 0x800F0000, 0x80E40001, 0x80E40002, END], "length field says 3")
    raises([VS20, 0x01000001, 0x800F0000, END], "leaves room for 0 of its 1 sources")
    raises([VS20, 0x02000001, 0x000F0000, 0x80E40001, END], "bit 31")
    raises([VS20, 0x02000001, 0x800FC000, 0x80E40001, END], "reserved bits 14-15")
    raises([VS20, 0x02000077, 0x800F0000, 0x80E40001, END], "unknown opcode 119")
    raises([VS20, 0x02000042, 0x800F0000, 0x80E40001, END], "tex is not an instruction of vs_2_0")
    raises([VS20, 0x02010001, 0x800F0000, 0x80E40001, END], "control bits")
    raises([VS20, 0x00FF0000 | 0xFFFE, END], "comment of 255 DWORDs runs past the end")
    raises([VS20, 0x02000001, 0x800F0000, 0x80E40001 | 0x0F000000, END], "unknown source modifier 15")
    raises([VS20, 0x02000001, 0x8F0F0000 & ~0x0F000000 | 0x00800000, 0x80E40001, END], "unknown result modifier")
    raises([VS20, 0x02000001, 0x800F0000, 0x80E40001 | 0x00001800 | 0x70000000, END], "unknown register type 31")
    raises([VS20, 0x22000001, 0x800F0000, 0x80E40001, END], "reserved bit 29")
    raises([0xFFFE0101, 0x0000002E, 0xB0010000, 0xA0000000, END], "mova is not an instruction of vs_1_1")


def test_comments_are_kept_and_skipped():
    ctab = b"CTAB" + b"\x01\x02\x03\x04"
    tokens = [VS20, 0x0002FFFE] + list(np.frombuffer(ctab, "<u4")) + [0x0200001F, 0x80000000, 0x900F0000] + \
        [0x02000001, 0xC00F0000, 0x90E40000, END]
    p = load(tokens)
    assert p.ctab == ctab
    assert p.comments[0].before == 0
    assert encode(p) == tuple(tokens)


def test_every_container_decodes_alike():
    tokens = asm("vs_2_0\ndcl_position v0\nmov oPos, v0\n")
    ref = load(tokens)
    arr = (ctypes.c_uint32 * len(tokens))(*tokens)
    for form in (tokens, tuple(tokens), np.array(tokens, dtype=np.uint32), np.array(tokens, dtype=np.uint32).view(np.int32),
                 np.array(tokens, dtype="<u4").tobytes(), bytearray(np.array(tokens, dtype="<u4").tobytes()), arr):
        assert load(form) == ref
    with pytest.raises(TypeError):
        load("vs_2_0")
    with pytest.raises(TypeError):
        load(np.array(tokens, dtype=np.float32))
    with pytest.raises(TypeError):
        load([1.5, 2])
    with pytest.raises(D3DError):
        load(b"\x00\x02\xfe")  # not whole DWORDs
    with pytest.raises(D3DError):
        load([-1, END])


# --- version rules ------------------------------------------------------------------------------
RULES = [
    ("vs_2_0\nmov r12, c0\n", "r12 is out of range (vs_2_0 has 12)"),
    ("vs_2_x\nmov r32, c0\n", "out of range"),
    ("vs_2_0\nmov r0, c256\n", "c256 is out of range"),
    ("ps_2_0\nmov r0, c32\nmov oC0, r0\n", "c32 is out of range"),
    ("ps_3_0\nmov r0, c224\n", "c224 is out of range"),
    ("vs_2_0\ndcl_position v0\nmov r0, v16\n", "v16"),
    ("vs_2_0\nmov r0, v0\n", "v0 is read but not declared"),
    ("ps_2_0\nmov r0, t0\nmov oC0, r0\n", "t0 is read but not declared"),
    ("ps_3_0\nmov r0, vFace\n", "vFace is read but not declared"),
    ("vs_2_0\nmov oT8, c0\n", "oT8"),
    ("vs_2_0\nmov a0.x, c0.x\n", "a0 is written by mova"),
    ("vs_2_0\nrcp r0, c0\n", "replicate swizzle"),
    ("vs_2_0\npow r0, c0.x, r1\n", "pow sources need replicate"),
    ("vs_2_0\nmov_sat r0, c0\n", "_sat needs vs_3_0"),
    ("ps_2_0\nmov r0, c0.yxzw\nmov oC0, r0\n", "no arbitrary swizzle"),
    ("ps_2_0\nmov r0, c0_abs\n", "source modifier 11"),
    ("vs_2_0\nmov r0, -c0\nadd r0, c0, c1\n", "read port"),
    ("vs_2_0\ndcl_position v0\ndcl_normal v1\nadd r0, v0, v1\n", "read port"),
    ("vs_2_0\nm4x4 r0, r1, c254\n", "runs past the register file"),
    ("vs_2_0\nm4x4 r0.xyz, r1, c0\n", "m4x4 writes .xyzw"),
    ("vs_2_0\nm3x3 r1.xyz, r1, c0\n", "cannot be a source"),
    ("vs_2_0\ncrs r0, r1, r2\n", "crs writes only x, y and z"),
    ("vs_2_0\ncrs r1.xyz, r1, r2\n", "cannot be a source"),
    ("vs_2_0\nsincos r0.xyz, r1.x, c0, c1\n", "sincos writes .x, .y or .xy"),
    ("vs_2_0\nsincos r0.xy, r1.x, r2, c1\n", "must be a constant"),
    ("vs_3_0\nsincos r0.xy, r1\n", "replicate"),
    ("ps_1_3\nmov r0.xy, r1\n", ".rgba, .rgb or .a"),
    ("ps_1_3\nadd r0, r1, r0\ntex t0\n", "texture instructions must come before"),
    ("ps_1_4\ntexld r0, r1\n", "after phase"),
    ("ps_1_4\nphase\nphase\n", "one phase"),
    ("ps_1_1\nadd r0.rgb, r0, r1\n+add r0.rgb, r0, r1\n", ".rgb and .a"),
    ("ps_2_0\ndcl t0\ndcl t0\n", "declared twice"),
    ("vs_2_0\ndcl_position v0\ndcl_position v1\n", "semantic position0 is declared twice"),
    ("vs_3_0\ndcl_texcoord0 o1.xy\ndcl_texcoord1 o1.yz\n", "overlapping"),
    ("vs_3_0\nmov o0, c0\n", "o0 is written but not declared"),
    ("vs_2_0\nmov r0, c0\ndcl_position v0\n", "dcl must come before"),
    ("ps_1_3\nmov r0, c0\ndef c1, 1, 2, 3, 4\n", "def must come before"),
    ("ps_2_0\ndcl t0\ndcl_2d s0\nmov r0, c0\ntexld r0, t0, s1\n", "s1 is not declared"),
    # flow control
    ("vs_2_0\nif b0\n", "if is never closed"),
    ("vs_2_0\nendif\n", "endif without if"),
    ("vs_2_0\nif b0\nelse\nelse\nendif\n", "second else"),
    ("vs_2_0\nrep i0\nendloop\n", "endloop without loop"),
    ("vs_2_0\nloop aL, i0\nendrep\n", "endrep without rep"),
    ("vs_2_x\nbreak\n", "break outside rep/loop"),
    ("vs_2_0\nmov r0, c[aL]\n", "aL is used outside"),
    ("vs_2_0\n" + "rep i0\n" * 5 + "endrep\n" * 5, "nested deeper than 4"),
    ("vs_2_x\n" + "if b0\n" * 25 + "endif\n" * 25, "nested deeper than 24"),
    ("vs_2_0\ndefi i0, 256, 0, 1, 0\nrep i0\nendrep\n", "iteration count must be 0..255"),
    ("vs_2_0\ndefi i0, 1, 0, 200, 0\nloop aL, i0\nendloop\n", "step -128..127"),
    ("vs_2_0\ncall l1\n", "never defined"),
    ("vs_2_0\ncall l0\nret\nlabel l0\ncall l0\nret\n", "recursive"),
    ("vs_2_0\ncall l0\nret\nlabel l0\ncall l1\nret\nlabel l1\nret\n", "nested deeper than 1"),
    ("vs_2_0\ncall l0\nlabel l0\nret\n", "must end with ret before the first label"),
    ("vs_2_0\nret\nmov r0, c0\n", "must start with a label"),
    ("vs_2_0\ncall l0\nret\nlabel l0\nmov r0, c0\n", "does not end with ret"),
    ("vs_2_0\ncall l0\nret\nlabel l0\nret\nlabel l0\nret\n", "defined twice"),
    ("vs_2_0\nif b0\nret\nendif\n", "ret inside an open if"),
    ("vs_2_x\nsetp_gt p0, r0, r1\n(p0) rep i0\nendrep\n", "cannot be predicated"),
    ("vs_2_x\nif_gt r0, r1.xy\nendif\n", "replicate swizzle"),
    ("vs_2_0\nmov r0, b0\n", "read only by flow control"),
    ("vs_2_x\nmov r0, p0\n", "p0 is read only"),
]


@pytest.mark.parametrize("src,fragment", RULES, ids=[r[1][:40] for r in RULES])
def test_rule(src, fragment):
    tokens = asm(src)
    msg = raises(tokens, fragment, allow_textures=True)
    assert "token " in msg or "shader bytecode:" in msg


def test_predicated_instructions_need_2x():
    # the predicated bit in a 1_x instruction token
    raises([0xFFFE0101, 0x10000001, 0x800F0000, 0xB0E41000, 0x80E40001, END], "predication needs")


def test_sampling_instructions_the_reference_device_does_not_run_are_refused():
    # texld and friends run (d3d9emu/ref/shader.py); texbem & co. are refused at creation
    assert load(asm("ps_2_0\ndcl t0\ndcl_2d s0\ntexld r0, t0, s0\nmov oC0, r0\n")).version.name == "ps_2_0"
    load(asm("ps_2_x\ndsx r0, r1\nmov oC0, r0\n"))
    load(asm("ps_1_3\ntex t0\nmov r0, t0\n"))
    load(asm("vs_3_0\ndcl_position v0\ndcl_position o0\ndcl_2d s0\ntexldl r0, c0, s0\nmov o0, r0\n"))
    tokens = asm("ps_1_3\ntex t0\ntexbem t1, t0\nmov r0, t1\n")
    msg = raises(tokens, "texture sampling (texbem) is not supported yet")
    assert load(tokens, allow_textures=True).version.name == "ps_1_3"
    # texkill, texcoord and sampler declarations are not sampling
    load(asm("ps_2_0\ndcl t0\ntexkill t0\nmov oC0, t0\n"))
    load(asm("ps_1_3\ntexcoord t0\nmov r0, t0\n"))
    load(asm("ps_2_0\ndcl_2d s0\nmov oC0, c0\n"))
    assert "texld" in msg


def test_software_vertex_processing_limits():
    tokens = asm("vs_2_0\nmov r0, c8000\n")
    raises(tokens, "c8000 is out of range (vs_2_0 has 256)")
    p = load(tokens, Limits.software())
    assert p.code[0].srcs[0].index == 8000
    assert decode(encode(p)) == p  # c8000 travels as D3DSPR_CONST4
    assert encode(p)[3] >> 28 & 7 == 13 & 7 and encode(p)[3] & 0x1800 == (13 >> 3) << 11


def test_a_valid_program_per_version():
    for src in ["vs_1_1\ndcl_position v0\nm4x4 oPos, v0, c0\nmov oD0, c4\n",
                "vs_2_0\ndcl_position v0\ndefi i0, 3, 0, 1, 0\nmova a0.x, c4.x\nloop aL, i0\nadd r0, r0, c[aL + 5]\n"
                "endloop\nmov oPos, c[a0.x]\n",
                "vs_2_x\nsetp_lt p0.x, c0.x, r1.x\n(p0.x) mov r0, c2\nif_ne c0.x, r1.y\nendif\nmov oPos, r0\n",
                "vs_3_0\ndcl_position v0\ndcl_position o0\ndcl_texcoord0 o1.xy\ndcl_texcoord1 o1.zw\nmov o0, v0\n"
                "mov o1, c0\nmov_sat r0, -c1_abs\n",
                "ps_1_1\ndef c0, 1, 0, 0, 1\ntex t0\nmul r0, t0, c0\n",
                "ps_1_4\ntexcrd r0.xyz, t0\nphase\ntexld r1, r0\nadd r0, r1, r0\n",
                "ps_2_0\ndcl t0.xy\ndcl v0\nmul r0, t0, v0\nmov oC0, r0\n",
                "ps_2_x\ndefb b0, true\nif b0\nmov r0, c0\nelse\nmov r0, c1\nendif\nmov oC0, r0\n",
                "ps_3_0\ndcl_texcoord0 v0\ndcl vPos.xy\ndefi i0, 2, 0, 1, 0\nloop aL, i0\nadd r0, r0, v[aL]\nendloop\n"
                "mov oC0, r0\nmov oDepth, vPos.x\n"]:
        p = load(asm(src), allow_textures=True)
        assert encode(p) == tuple(asm(src))
