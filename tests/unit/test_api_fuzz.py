"""A short seeded run of the project's fuzzer (tools/fuzz.py; the long runs are documented in
docs/reliability.md): every call must end as ok, a D3DError or a clear TypeError/ValueError -
no other exception, no crash, no hang, and the known frame right after every batch."""
import importlib.util
import os

HERE = os.path.dirname(os.path.abspath(__file__))


def _fuzz_module():
    path = os.path.join(HERE, "..", "..", "tools", "fuzz.py")
    spec = importlib.util.spec_from_file_location("d3d9emu_fuzz", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_short_seeded_fuzz_run(tmp_path, capsys):
    fuzz = _fuzz_module()
    stats = tmp_path / "stats.json"
    rc = fuzz.main(["--calls", "3000", "--batch", "750", "--seed", "20261101", "--jobs", "2", "--timeout", "120",
                    "--out", str(tmp_path), "--stats", str(stats)])
    out = capsys.readouterr().out
    assert rc == 0, out
    import json
    summary = json.loads(out.strip().splitlines()[-1])
    counts = summary["counts"]
    assert counts["other"] == counts["crash"] == counts["hang"] == counts["frame"] == 0, summary
    assert counts["ok"] > 500 and counts["d3derror"] > 100 and counts["typeerror"] > 50, counts
    # the shader, HLSL and effect entry points are reached, and the effect API past its first checks
    per = json.loads(stats.read_text())

    def total(prefix, result=None):
        return sum(n for k, v in per.items() if k.startswith(prefix) for r, n in v.items() if result in (None, r))
    for name in ("fn.D3DXCreateEffect", "fn.D3DXCompileShader", "fn.D3DXAssembleShader", "device.CreateVertexShader",
                 "device.CreatePixelShader", "effect.BeginPass", "effect.SetMatrix", "ctab.SetMatrix"):
        assert total(name) > 0, name
    assert total("effect.", "ok") > 100 and total("ctab.", "ok") > 30, per


def test_classification_of_type_errors():
    fuzz = _fuzz_module()
    assert fuzz._clear_type_error(TypeError("OffsetInBytes must be an integer, not float"), ["OffsetInBytes"])
    assert not fuzz._clear_type_error(TypeError("'int' object is not iterable"), ["pRects"])
    assert not fuzz._clear_type_error(AttributeError("'str' object has no attribute '__index__'"), ["Value"])


def test_shrink_keeps_the_failure(monkeypatch):
    """Delta debugging cuts a batch down to the calls that still fail the same way."""
    fuzz = _fuzz_module()
    desc = {"seed": 0, "device": {}, "calls": [["fn", "c%d" % i, []] for i in range(40)]}

    def fake_run(d, timeout, env=None):
        names = [c[1] for c in d["calls"]]
        bad = "c7" in names and "c31" in names          # the failure needs both calls
        return {}, [("other", len(names) - 1, "ValueError: x")] if bad else []
    monkeypatch.setattr(fuzz, "run_batch", fake_run)
    small = fuzz.shrink(desc, ("other", 39, "ValueError: x"), 1.0, budget=200)
    assert [c[1] for c in small["calls"]] == ["c7", "c31"]
