"""ns per fragment (per vertex) of the shader VM on the lecture's shaders, native and portable
instantiations, 16 lanes per block: the Phong Shading Demo's PhongPS (hand-lowered, and lowered
from ps_2_0 bytecode) and the Point Light Demo's PointLightVS (lowered from vs_2_0 bytecode).

    python bench/vm_shaders.py [--blocks N] [--rounds R]

Prints one JSON line per configuration: "exec" runs the body on one register file
(d3d9emu_vm_bench: the interpreter alone), "run" goes through d3d9emu_vm_run (inputs copied
in, outputs out; the span loops will interpolate into the registers instead). Times are medians
of rounds that alternate native and portable, so the ratio between them is measured in one
window; "cpu" is the process's CPU time (the 2-core development machine is shared: wall time
there includes waiting for a core), "wall" the elapsed time.
"""
import argparse
import json
import time

import numpy as np

from d3d9emu._ffi import ffi, lib
from d3d9emu.vm import Program, native_width

# PhongPS after hoisting: every product of constants is in the prologue. Constants:
# c0 gEyePosW, c1 gLightVecW, c2 gDiffuseMtrl, c3 gDiffuseLight, c4 gAmbientMtrl,
# c5 gAmbientLight, c6 gSpecularMtrl, c7 gSpecularLight, c8.x gSpecularPower.
PHONG_PS = """
    ldc r0, c0.x
    ldc r1, c0.y
    ldc r2, c0.z
    ldc r3, c1.x
    ldc r4, c1.y
    ldc r5, c1.z
    neg r6, r3
    neg r7, r4
    neg r8, r5
    ldc r9, c2.x
    ldc r10, c2.y
    ldc r11, c2.z
    ldc r12, c3.x
    ldc r13, c3.y
    ldc r14, c3.z
    mul r15, r9, r12
    mul r16, r10, r13
    mul r17, r11, r14
    ldc r21, c4.x
    ldc r22, c4.y
    ldc r23, c4.z
    ldc r24, c5.x
    ldc r25, c5.y
    ldc r26, c5.z
    mul r18, r21, r24
    mul r19, r22, r25
    mul r20, r23, r26
    ldc r21, c6.x
    ldc r22, c6.y
    ldc r23, c6.z
    ldc r24, c7.x
    ldc r25, c7.y
    ldc r26, c7.z
    mul r27, r21, r24
    mul r28, r22, r25
    mul r29, r23, r26
    ldc r30, c8.x
    ldc r31, c2.w
    movi r32, 0.0
.body
    nrm3 r46, r47, r48, r40, r41, r42          ; normalW = normalize(normalW)
    sub r49, r0, r43                            ; toEye = normalize(gEyePosW - posW)
    sub r50, r1, r44
    sub r51, r2, r45
    nrm3 r52, r53, r54, r49, r50, r51
    dp3 r55, r3, r4, r5, r46, r47, r48          ; d = dot(gLightVecW, normalW)
    add r56, r55, r55                           ; r = reflect(-L, n) = 2 d n - L
    mad r57, r56, r46, r6
    mad r58, r56, r47, r7
    mad r59, r56, r48, r8
    dp3 r60, r57, r58, r59, r52, r53, r54       ; t = pow(max(dot(r, toEye), 0), power)
    max r61, r60, r32
    pow r62, r61, r30
    max r63, r55, r32                           ; s = max(d, 0)
    mad r64, r63, r15, r18                      ; ambient + s diffuse + t spec
    mad r65, r63, r16, r19
    mad r66, r63, r17, r20
    mad r67, r62, r27, r64
    mad r68, r62, r28, r65
    mad r69, r62, r29, r66
    end
"""
# The same shader as fxc would compile it for ps_2_0 (t0 = normalW, t1 = posW), lowered from
# bytecode by d3d9emu.vm.lower: the lowering should find the hand-written body above.
PHONG_PS_2_0 = """ps_2_0
dcl t0.xyz
dcl t1.xyz
nrm r0.xyz, t0
add r1.xyz, c0, -t1
nrm r2.xyz, r1
dp3 r3.x, c1, r0
add r3.y, r3.x, r3.x
mad r1.xyz, r3.y, r0, -c1
dp3 r1.x, r1, r2
max r1.x, r1.x, c8.y
pow r1.w, r1.x, c8.x
max r3.x, r3.x, c8.y
mov r4, c6
mul r4, r4, c7
mov r5, c2
mul r5, r5, c3
mov r6, c4
mul r6, r6, c5
mad r5.xyz, r3.x, r5, r6
mad r5.xyz, r1.w, r4, r5
mov r5.w, c2.w
mov oC0, r5
"""
# PointLightVS as fxc would compile it for vs_2_0. c0-c2 gWorldInvTrans, c4-c6 gWorld, c8-c11
# gWVP (the columns, as D3DX uploads row-major matrices for mul(v, M)), c12 gLightPosW,
# c13 gEyePosW, c14/c15 gAmbientMtrl/Light, c16/c17 diffuse, c18/c19 specular, c20.x
# gSpecPower, c21 gAttenuation012.
POINT_LIGHT_VS_2_0 = """vs_2_0
dcl_position v0
dcl_normal v1
def c23, 0, 1, 0, 0
m3x3 r0.xyz, v1, c0
nrm r1.xyz, r0
mov r2.xyz, v0
mov r2.w, c23.y
m4x3 r3.xyz, r2, c4
add r4.xyz, -r3, c12
dp3 r4.w, r4, r4
rsq r5.w, r4.w
mul r5.xyz, r4, r5.w
rcp r6.x, r5.w
dp3 r6.y, r1, r5
max r6.z, r6.y, c23.x
add r7.xyz, -r3, c13
nrm r8.xyz, r7
add r6.w, r6.y, r6.y
mad r9.xyz, r6.w, r1, -r5
dp3 r9.w, r9, r8
max r9.w, r9.w, c23.x
pow r9.w, r9.w, c20.x
mov r10.xyz, c16
mul r10.xyz, r10, c17
mov r11.xyz, c18
mul r11.xyz, r11, c19
mul r11.xyz, r9.w, r11
mad r10.xyz, r6.z, r10, r11
mul r7.x, r6.x, c21.z
add r7.x, r7.x, c21.y
mad r7.x, r7.x, r6.x, c21.x
rcp r7.x, r7.x
mov r4.xyz, c14
mul r4.xyz, r4, c15
mad oD0.xyz, r10, r7.x, r4
mov oD0.w, c16.w
m4x4 oPos, r2, c8
"""


def point_light_constants():
    """Plausible values: world = a translation, WVP a perspective-like matrix, one light."""
    c = np.zeros((24, 4), np.float32)
    world = np.eye(4, dtype=np.float32)
    world[3, :3] = (1, 2, 3)
    inv_t = np.linalg.inv(world).T
    wvp = np.array([[1.2, 0, 0, 0], [0, 1.6, 0, 0], [0, 0, 1.0, 1], [0, 0, -0.1, 0]], np.float32)
    wvp = world @ wvp
    c[0:3] = inv_t.T[0:3]          # columns of the row-major matrices: M^T rows
    c[4:7] = world.T[0:3]
    c[8:12] = wvp.T
    c[12] = (0, 5, 0, 1)
    c[13] = (0, 2, -10, 1)
    c[14], c[15] = (0.4, 0.4, 0.4, 1), (0.4, 0.4, 0.4, 1)
    c[16], c[17] = (0.0, 0.0, 1.0, 1), (1, 1, 1, 1)
    c[18], c[19] = (0.8, 0.8, 0.8, 1), (1, 1, 1, 1)
    c[20, 0] = 8
    c[21] = (0, 0.1, 0, 0)
    return c


INPUTS = [40, 41, 42, 43, 44, 45]
OUTPUTS = [67, 68, 69, 31]
CONSTANTS = np.array([[0, 5, -10, 0], [0.577, 0.577, -0.577, 0], [1, 0, 0, 1], [0.8, 0.8, 0.8, 1],
                      [1, 0, 0, 1], [0.2, 0.2, 0.2, 1], [1, 1, 1, 1], [0.6, 0.6, 0.6, 1], [8, 0, 0, 0]],
                     dtype=np.float32)


def lowered(src):
    from d3d9emu import D3DXAssembleShader
    from d3d9emu.shader import load
    from d3d9emu.vm.lower import lower
    buf, _ = D3DXAssembleShader(src, len(src), None, None, 0)
    return lower(load(buf))


def lowered_phong():
    return lowered(PHONG_PS_2_0)


def body_instructions(program):
    count, pc = 0, program.body
    from d3d9emu.vm import OPS, OP_NAMES
    while pc < len(program.words):
        name = OP_NAMES[int(program.words[pc]) & 0xFF]
        if name != "end":
            count += 1
        pc += 1 + len(OPS[name][1])
    return count


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--blocks", type=int, default=20000)
    ap.add_argument("--rounds", type=int, default=15)
    args = ap.parse_args()
    prog = Program.from_text(PHONG_PS)
    fc = np.ascontiguousarray(CONSTANTS)
    u = ffi.new("struct d3d9emu_vm_uniforms *")
    keep = ffi.from_buffer("float[]", fc)
    u.f, u.nf = keep, len(fc)
    vs = lowered(POINT_LIGHT_VS_2_0)
    vs_f, _, _ = vs.uniforms(point_light_constants())
    vs_u = ffi.new("struct d3d9emu_vm_uniforms *")
    vs_keep = ffi.from_buffer("float[]", np.ascontiguousarray(vs_f))
    vs_u.f, vs_u.nf = vs_keep, len(vs_f)
    # scene, mode -> (program, uniforms)
    configs = {("vm_phong_ps", "exec"): (prog, u), ("vm_phong_ps", "exec_lowered"): (lowered_phong().program, u),
               ("vm_point_light_vs", "exec_lowered"): (vs.program, vs_u)}
    n = args.blocks * 16
    rng = np.random.default_rng(1)
    normal = rng.normal(size=(3, n)).astype(np.float32)
    pos = rng.uniform(-20, 20, size=(3, n)).astype(np.float32)
    inputs = {r: v for r, v in zip(INPUTS, list(normal) + list(pos))}
    in_regs = np.array(INPUTS, dtype=np.uint32)
    in_data = np.ascontiguousarray(np.concatenate([normal, pos])[:, :min(n, 1024 * 16)], dtype=np.float32)
    out_regs = np.array(OUTPUTS, dtype=np.uint32)
    out = np.zeros((len(OUTPUTS), in_data.shape[1]), dtype=np.float32)
    cbuf = [ffi.from_buffer("float[]", in_data), ffi.from_buffer("uint32_t[]", in_regs),
            ffi.from_buffer("float[]", out), ffi.from_buffer("uint32_t[]", out_regs)]
    prog.run({r: v[:16] for r, v in inputs.items()}, OUTPUTS, f=fc)      # warm up, and validate the inputs

    # run: 1,024 blocks at a time, so the inputs and outputs stay in the cache as the span
    # loops' would (a frame's worth streamed from memory measures the memory instead)
    chunk = min(n, 1024 * 16)

    def run_c(opt):
        for _ in range(n // chunk):
            lib.d3d9emu_vm_run(prog._vm, u, cbuf[0], len(INPUTS), cbuf[1], cbuf[2], len(OUTPUTS), cbuf[3], chunk,
                               ffi.NULL, opt)

    def bencher(p, uu):
        return lambda opt: lib.d3d9emu_vm_bench(p._vm, uu, args.blocks, opt)

    runs = [(key, bencher(*pu)) for key, pu in configs.items()] + [(("vm_phong_ps", "run"), run_c)]
    body = {key: body_instructions(pu[0]) for key, pu in configs.items()}
    body["vm_phong_ps", "run"] = body["vm_phong_ps", "exec"]
    times = {}
    for _ in range(args.rounds):
        for portable in (False, True):
            opt = lib.D3D9EMU_VM_RUN_PORTABLE if portable else 0
            for key, fn in runs:
                w0, c0 = time.perf_counter(), time.process_time()
                fn(opt)
                w1, c1 = time.perf_counter(), time.process_time()
                times.setdefault(key + (portable,), []).append(((w1 - w0) / n * 1e9, (c1 - c0) / n * 1e9))
    for (scene, mode, portable), ts in times.items():
        ts = np.array(ts)
        unit = "vertex" if scene.endswith("_vs") else "fragment"
        print(json.dumps({"scene": scene, "mode": mode, "build": "portable" if portable else "native",
                          "width": lib.d3d9emu_vm_width(lib.D3D9EMU_VM_RUN_PORTABLE if portable else 0),
                          "body_instructions": body[scene, mode],
                          "ns_per_%s_wall" % unit: round(float(np.median(ts[:, 0])), 2),
                          "ns_per_%s_cpu" % unit: round(float(np.median(ts[:, 1])), 2)}))
    for key, _ in runs:
        ratio = np.median(np.array(times[key + (True,)])[:, 1] / np.array(times[key + (False,)])[:, 1])
        print(json.dumps({"scene": key[0], "mode": key[1], "portable_over_native_cpu": round(float(ratio), 2),
                          "native_width": native_width()}))


if __name__ == "__main__":
    main()
