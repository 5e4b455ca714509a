"""Every shader the compiler produces in these tests goes through the D3D9 validator
(d3d9emu.shader.validate, the bytecode helper's rules): a stream the validator rejects fails
the test that compiled it."""
import pytest

from d3d9emu.hlsl import api
from d3d9emu.shader.validate import load

_real_compile_entry = api.compile_entry


def _validated_compile_entry(*args, **kwargs):
    shader = _real_compile_entry(*args, **kwargs)
    if shader is not None:
        load(shader.tokens)          # raises D3DError naming the rule broken
    return shader


@pytest.fixture(autouse=True)
def validate_every_shader(monkeypatch):
    monkeypatch.setattr(api, "compile_entry", _validated_compile_entry)
    api.clear_cache()
