"""The shader scenes of d3d9emu.compare (hard_cases.SHADER_CASES) render on the reference
device and show what their names say; ``python -m d3d9emu.compare --shaders`` lists them and,
until the C device runs shaders, reports them as REF only instead of comparing."""
import numpy as np
import pytest

from d3d9emu._ffi import lib
from d3d9emu.compare import cli
from d3d9emu.compare.hard_cases import SHADER_CASES, shader_case
from d3d9emu.compare.scene import render, uses_shaders


@pytest.mark.parametrize("name", sorted(SHADER_CASES))
def test_shader_scene_renders_on_ref(name):
    scene = shader_case(name)
    assert uses_shaders(scene)
    frame = render(scene, lib.D3DDEVTYPE_REF)
    colours = np.unique(frame.rgba.reshape(-1, 4), axis=0)
    assert len(colours) >= 2, name                     # something was drawn over the clear colour
    again = render(scene, lib.D3DDEVTYPE_REF)
    assert np.array_equal(frame.rgba, again.rgba)      # deterministic


@pytest.mark.parametrize("name", sorted(SHADER_CASES))
def test_shader_scene_same_bits_in_every_hal_configuration(name):
    # one or two threads, the native (AVX2 / AVX-512) or the portable shader VM and loops,
    # the fast or the generic spans: the same colour and depth bits
    scene = shader_case(name)
    frames = [render(scene, lib.D3DDEVTYPE_HAL, generic=g, threads=t, simd=s)
              for t, s, g in ((1, True, False), (2, True, False), (1, False, False), (2, False, True))]
    for f in frames[1:]:
        assert np.array_equal(f.rgba, frames[0].rgba)
        assert f.depth is None or np.array_equal(f.depth, frames[0].depth)
    assert frames[0].stats["shaded_vertices"] + frames[0].stats["shaded_fragments"] > 0


def test_compare_cli_reports_shader_scenes(capsys):
    assert cli.main(["--shaders", "docs_fill_rule"]) == 0
    out = capsys.readouterr().out
    for name in SHADER_CASES:
        assert name in out
    if not cli.hal_runs_shaders():
        assert "REF only: the C device does not run shaders yet" in out


def test_capture_records_shaders_and_their_constants():
    # a program drawing with a vertex shader that reads a TEXCOORD1 element is captured (all
    # elements as float4, the shader, the constants) and replays to the same frame
    from d3d9emu import (D3DCLEAR_TARGET, D3DCLEAR_ZBUFFER, D3DCULL_NONE, D3DDECL_END, D3DDECLTYPE_FLOAT2,
                         D3DDECLTYPE_FLOAT3, D3DDECLUSAGE_POSITION, D3DDECLUSAGE_TEXCOORD, D3DPT_TRIANGLELIST,
                         D3DRS_CULLMODE, D3DVERTEXELEMENT9, D3DXAssembleShader)
    from d3d9emu.compare import capture
    from d3d9emu.testing import frame, make_device
    src = "vs_2_0\ndcl_position v0\ndcl_texcoord1 v1\nmov oPos, v0\nmul oD0, v1, c3\n"
    ps_src = "ps_2_0\ndcl v0\nmul oC0, v0, c1\n"
    got = {}

    def program():
        dev = make_device(32, 32, devtype=lib.D3DDEVTYPE_REF)
        dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
        dev.SetVertexShader(dev.CreateVertexShader(D3DXAssembleShader(src, len(src), None, None, 0)[0]))
        dev.SetPixelShader(dev.CreatePixelShader(D3DXAssembleShader(ps_src, len(ps_src), None, None, 0)[0]))
        dev.SetVertexShaderConstantF(3, [1, 0.5, 0.25, 1], 1)
        dev.SetPixelShaderConstantF(1, [0.5, 1, 1, 1], 1)
        dev.SetVertexDeclaration(dev.CreateVertexDeclaration(
            [D3DVERTEXELEMENT9(0, 0, D3DDECLTYPE_FLOAT3, 0, D3DDECLUSAGE_POSITION, 0),
             D3DVERTEXELEMENT9(0, 12, D3DDECLTYPE_FLOAT2, 0, D3DDECLUSAGE_TEXCOORD, 1), D3DDECL_END()]))
        v = np.array([[-1, -1, .5, 1, 0], [-1, 1, .5, 0, 1], [1, -1, .5, 1, 1]], np.float32)
        dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0, 1, 0)
        dev.DrawPrimitiveUP(D3DPT_TRIANGLELIST, 1, v, 20)
        got["frame"] = frame(dev)
    scene = capture(program, "shader_program")
    assert uses_shaders(scene)
    replayed = render(scene, lib.D3DDEVTYPE_REF)
    assert np.array_equal(replayed.rgba, got["frame"])
    assert len(np.unique(got["frame"].reshape(-1, 4), axis=0)) > 50


@pytest.mark.parametrize("name", ["point_light_demo", "phong_demo", "colored_waves_demo"])
def test_demo_same_bits_on_one_and_two_threads_and_both_vms(name):
    # the lecture's demos, large enough to be shared between the two threads (vertex shader
    # chunks on both, rows split): the same bits as one thread, and as the portable VM
    from d3d9emu.compare import sample_scene
    scene = sample_scene(name)
    one = render(scene, lib.D3DDEVTYPE_HAL, threads=1)
    two = render(scene, lib.D3DDEVTYPE_HAL, threads=2)
    portable = render(scene, lib.D3DDEVTYPE_HAL, threads=2, simd=False)
    assert two.stats["threaded_draws"] + two.stats["queued_draws"] > 0
    assert one.stats["shaded_vertices"] > 0
    for f in (two, portable):
        assert np.array_equal(f.rgba, one.rgba) and np.array_equal(f.depth, one.depth)
