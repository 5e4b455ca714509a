"""A short seeded run of the compiler fuzzer (tools/hlsl_fuzz.py; its docstring says what it
generates and how the numpy evaluation bounds its error): every generated program that fits
its profile compiles and computes, on every decided lane, what the numpy float64 evaluation of
its tree gives, on REF's executor and on the C shader VM. The long run is the tool: ``python tools/hlsl_fuzz.py --seeds 0:5000``."""
import os
import sys

import pytest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
                                "tools"))
import hlsl_fuzz  # noqa: E402

SEEDS = range(40)


@pytest.mark.parametrize("profile", hlsl_fuzz.PROFILES)
def test_generated_programs_compute_their_source(profile):
    counts = {"ok": 0, "budget": 0, "temps": 0, "fail": 0}
    failures = []
    for seed in SEEDS:
        status, msg = hlsl_fuzz.run_seed(seed, profile)
        counts[status] += 1
        if status == "fail":
            failures.append("seed %d: %s" % (seed, msg))
    assert not failures, "\n\n".join(failures[:2])
    # most programs fit (the rest exceed the profile, or this compiler's temporaries)
    assert counts["ok"] >= 0.85 * len(SEEDS), counts


def test_the_fuzzer_sees_a_wrong_answer(monkeypatch):
    """The comparison can fail: with the evaluator's sin 0.1 % off, some programs disagree."""
    true_sin = hlsl_fuzz.CALLS["sin"]

    def off(e, a):
        v = true_sin(e, a)
        return hlsl_fuzz.Val(v.v * 1.001, v.e, v.ok)
    monkeypatch.setitem(hlsl_fuzz.CALLS, "sin", off)
    statuses = [hlsl_fuzz.run_seed(seed, "vs_2_0")[0] for seed in range(40)]
    assert statuses.count("fail") >= 2
