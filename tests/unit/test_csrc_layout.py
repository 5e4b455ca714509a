"""The C rasterizer's layering (docs/architecture.md): the stage files see the pipeline's
types and owns_row(), never the scheduler or the context."""
import os
import re

CSRC = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "csrc")
STAGES = ["fetch.c", "vertex.c", "light.c", "clip.c", "setup.c", "fragment.c", "fragment_avx512.c", "stencil.c", "lines.c",
          "vertex_shader.c", "pixel_shader.c"]
STAGE_HEADERS = {"internal.h", "pixel.h", "d3d9emu.h", "d3d9types.h", "shader_vm.h", "shader_vm_internal.h"}


def includes(name):
    with open(os.path.join(CSRC, name)) as f:
        return set(re.findall(r'^#include "([^"]+)"', f.read(), re.M))


def closure(name):
    seen, todo = set(), [name]
    while todo:
        for inc in includes(todo.pop()):
            if inc not in seen:
                seen.add(inc)
                todo.append(inc)
    return seen


def test_stage_files_do_not_see_the_scheduler():
    for stage in STAGES:
        assert closure(stage) <= STAGE_HEADERS, stage

