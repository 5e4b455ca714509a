"""The compile cache (d3d9emu/hlsl/api.py): front ends by their preprocessed tokens and flags,
entry points by front end, entry, profile, flags and arguments. A hit gives the same program
and the same diagnostics; a change anywhere the compiler reads (source, an included file, a
define, the flags) compiles anew. And the lecture's effects are created within the issue's
100 ms each, uncached."""
import os
import time

import pytest

from d3d9emu import (D3DXCompileShader, D3DXCompileShaderFromFile, D3DXCreateEffect, D3DXCreateEffectFromFile,
                     D3DXMACRO, D3DXSHADER_SKIPOPTIMIZATION)
from d3d9emu.hlsl import api
from d3d9emu.shader import decode
from d3d9emu.testing import make_device

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
FX = os.path.join(ROOT, "samples", "fx")


def code_of(buf):
    return [(i.name, str(i)) for i in decode(buf.GetBufferPointer()).code]


def counting(monkeypatch):
    """How many times the parser and the code generator really run."""
    calls = {"parse": 0, "entry": 0}
    real_parse, real_entry = api.parse, api._compile_entry

    def parse(*a, **k):
        calls["parse"] += 1
        return real_parse(*a, **k)

    def entry(*a, **k):
        calls["entry"] += 1
        return real_entry(*a, **k)
    monkeypatch.setattr(api, "parse", parse)
    monkeypatch.setattr(api, "_compile_entry", entry)
    return calls


def test_a_hit_skips_parsing_and_code_generation_and_replays_warnings(monkeypatch):
    calls = counting(monkeypatch)
    src = "float4 c;\nfloat4 main(float4 p : POSITION, out float3 col : COLOR0) : POSITION { col = c; return p; }"
    first = D3DXCompileShader(src, len(src), None, None, "main", "vs_2_0", 0)
    second = D3DXCompileShader(src, len(src), None, None, "main", "vs_2_0", 0)
    assert calls == {"parse": 1, "entry": 1}
    assert first[0].GetBufferPointer() == second[0].GetBufferPointer()
    assert "memory(2,72-78): warning X3206: implicit truncation of vector type" in str(second[1])
    assert str(first[1]) == str(second[1])
    # each call gets its own constant table
    assert first[2] is not second[2] and first[2].GetDesc().Constants == second[2].GetDesc().Constants == 1


@pytest.mark.parametrize("change", ["source", "define", "flags", "entry", "profile"])
def test_what_the_compiler_reads_is_in_the_key(monkeypatch, change):
    calls = counting(monkeypatch)
    src = "float4 main(float4 p : POSITION) : POSITION { return p * S + 1.0f * 2.0f; }\n" \
          "float4 other(float4 p : POSITION) : POSITION { return -p; }"
    args = dict(src=src, defines=[D3DXMACRO("S", "2.0")], entry="main", profile="vs_2_0", flags=0)
    base = D3DXCompileShader(args["src"], None, args["defines"], None, args["entry"], args["profile"], args["flags"])
    args.update({"source": dict(src=src.replace("2.0f;", "3.0f;")), "define": dict(defines=[D3DXMACRO("S", "4.0")]),
                 "flags": dict(flags=D3DXSHADER_SKIPOPTIMIZATION), "entry": dict(entry="other"),
                 "profile": dict(profile="vs_3_0")}[change])
    new = D3DXCompileShader(args["src"], None, args["defines"], None, args["entry"], args["profile"], args["flags"])
    assert calls["entry"] == 2
    assert calls["parse"] == (2 if change in ("source", "define", "flags") else 1)
    assert new[0].GetBufferPointer() != base[0].GetBufferPointer()


def test_an_included_file_that_changed_is_read_again(tmp_path):
    (tmp_path / "k.fxh").write_text("static const float K = 2.0f;\n")
    main = tmp_path / "main.hlsl"
    main.write_text('#include "k.fxh"\nfloat4 main(float4 p : POSITION) : POSITION { return p * K; }\n')
    a = D3DXCompileShaderFromFile(str(main), None, None, "main", "vs_2_0", 0)[0]
    (tmp_path / "k.fxh").write_text("static const float K = 5.0f;\n")
    b = D3DXCompileShaderFromFile(str(main), None, None, "main", "vs_2_0", 0)[0]
    defs = [[tuple(i.values) for i in decode(x.GetBufferPointer()).instructions if i.name == "def"] for x in (a, b)]
    assert any(2.0 in d for d in defs[0]) and not any(2.0 in d for d in defs[1])
    assert any(5.0 in d for d in defs[1])


def test_sources_with_errors_are_not_cached_and_report_every_time(monkeypatch):
    calls = counting(monkeypatch)
    src = "float4 main(float4 p : POSITION) : POSITION { return post; }"
    msgs = []
    for _ in range(2):
        with pytest.raises(Exception) as e:
            D3DXCompileShader(src, len(src), None, None, "main", "vs_2_0", 0)
        msgs.append(str(e.value))
    assert calls["parse"] == 2
    assert msgs[0] == msgs[1] and "error X3004: undeclared identifier 'post'" in msgs[0]


def test_effects_share_compiled_programs_and_keep_their_own_values(monkeypatch):
    dev = make_device(16, 16)
    path = os.path.join(FX, "pointlight.fx")
    calls = counting(monkeypatch)
    a, _ = D3DXCreateEffectFromFile(dev, path, None, None, 0, None)
    b, _ = D3DXCreateEffectFromFile(dev, path, None, None, 0, None)
    assert calls["parse"] == 1 and calls["entry"] == 2          # PointLightVS and its pixel shader once
    pa, pb = (fx.GetPassDesc(fx.GetPass("PointLightTech", 0)) for fx in (a, b))
    assert pa.pVertexShaderFunction == pb.pVertexShaderFunction
    a.SetFloat("gSpecPower", 3.0)
    assert b.GetFloat("gSpecPower") != 3.0
    a.Release()
    b.Release()
    with open(path, "rb") as f:
        src = f.read()
    # the same text in memory is another file name in the diagnostics: parsed again
    c, _ = D3DXCreateEffect(dev, src, len(src), None, None, 0, None)
    assert calls["parse"] == 2
    c.Release()


@pytest.mark.parametrize("name", ["pointlight", "spotlight", "phong"])
def test_each_demo_effect_is_created_within_100_ms_uncached(name):
    """Issue 12's target: each demo's .fx (parsed, analysed, every pass compiled) in 100 ms.
    Measured in process CPU time (a busy shared machine stretches wall time, not this), the
    best of three uncached creations; typically 10-25 ms."""
    dev = make_device(16, 16)
    best = float("inf")
    for _ in range(3):
        api.clear_cache()
        t = time.process_time()
        fx, _ = D3DXCreateEffectFromFile(dev, os.path.join(FX, name + ".fx"), None, None, 0, None)
        best = min(best, time.process_time() - t)
        fx.Release()
    assert best < 0.100, "%s.fx took %.1f ms" % (name, best * 1e3)
