"""cffi builder: compiles csrc/ into d3d9emu._native (API mode, out of line).

The cdef is csrc/d3d9types.h + csrc/d3d9emu.h with preprocessor guard and include lines
dropped, so every constant and layout is written once, in C.
Environment: D3D9EMU_CFLAGS replaces the optimisation flags (e.g. "-O1 -g -fsanitize=address").
"""
import os
import re
import shlex
import sysconfig

from cffi import FFI

HERE = os.path.dirname(os.path.abspath(__file__))
CSRC = os.path.join(os.path.dirname(HERE), "csrc")
HEADERS = ["d3d9types.h", "d3d9emu.h", "shader_vm.h", "sampler.h"]
SOURCES = ["context.c", "state.c", "derive.c", "fetch.c", "vertex.c", "light.c", "clip.c", "setup.c",
           "fragment.c", "fragment_avx512.c", "stencil.c", "lines.c", "draw.c", "schedule.c", "threads.c", "surface.c",
           "queue.c", "vertex_shader.c", "pixel_shader.c", "shader_vm.c", "shader_vm_native.c", "shader_vm_portable.c",
           "sampler.c", "effect_upload.c"]


def cdef_text():
    out = []
    for name in HEADERS:
        with open(os.path.join(CSRC, name)) as f:
            for line in f:
                if re.match(r"\s*#\s*(ifndef|endif|include|if|else)\b", line):
                    continue
                if re.match(r"\s*#\s*define\s+D3D9EMU(_D3D9TYPES|_SHADER_VM|_SAMPLER)?_H\b", line):
                    continue
                out.append(line)
    text = "".join(out)
    return re.sub(r"/\*.*?\*/", "", text, flags=re.S)


def compile_args():
    env = os.environ.get("D3D9EMU_CFLAGS")
    if env is not None:
        return shlex.split(env)
    # -ffp-contract=off keeps every float operation as written, so fast paths and their
    # generic twins (and the reference device's float64 position math) round identically.
    args = ["-O3", "-std=c11", "-ffp-contract=off", "-fno-math-errno", "-Wall"]
    if sysconfig.get_platform().endswith(("x86_64", "amd64")) and not os.environ.get("D3D9EMU_PORTABLE"):
        # The wheel is built on the machine that runs it; where AVX-512 exists, 512-bit
        # vectors run the fused span loops about 25 % faster than gcc's default 256.
        args += ["-march=native", "-mprefer-vector-width=512"]
    return args


ffibuilder = FFI()
ffibuilder.cdef(cdef_text())
ffibuilder.set_source(
    "d3d9emu._native",
    '#include "d3d9emu.h"\n#include "shader_vm.h"\n#include "sampler.h"',
    sources=[os.path.relpath(os.path.join(CSRC, s)) for s in SOURCES],
    include_dirs=[os.path.relpath(CSRC)],
    extra_compile_args=compile_args(),
    extra_link_args=shlex.split(os.environ.get("D3D9EMU_LDFLAGS", "")),
    libraries=["m", "pthread"],
)

if __name__ == "__main__":
    ffibuilder.compile(verbose=True)
