"""Type information (issue 15): the package ships py.typed and d3d9emu/__init__.pyi, generated
from the package and its D3D9 prototypes (tools/gen_stubs.py), so an IDE completes a port and
mypy checks it; and help() of every public method and function starts with its D3D9 prototype
and its Python form."""
import importlib.util
import os
import subprocess
import sys
import textwrap

import pytest

import d3d9emu

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def _tool():
    spec = importlib.util.spec_from_file_location("gen_stubs", os.path.join(ROOT, "tools", "gen_stubs.py"))
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_stub_is_what_the_package_gives():
    assert os.path.exists(os.path.join(ROOT, "d3d9emu", "py.typed"))
    assert _tool().main(["--check"]) == 0, "run python tools/gen_stubs.py"


def test_every_public_method_and_function_has_its_d3d9_prototype():
    missing = []
    for name in d3d9emu.__all__:
        obj = getattr(d3d9emu, name)
        if isinstance(obj, type) and not issubclass(obj, BaseException):
            for m in dir(obj):
                f = getattr(obj, m)
                if not m.startswith("_") and callable(f) and not isinstance(f, type) and \
                        not (f.__doc__ or "").startswith(("D3D9: ", "d3d9emu extension")):
                    missing.append("%s.%s" % (name, m))
        elif callable(obj) and not isinstance(obj, type) and \
                not (obj.__doc__ or "").startswith(("D3D9: ", "d3d9emu extension")):
            missing.append(name)
    assert not missing, missing
    doc = d3d9emu.IDirect3DDevice9.GetStreamSource.__doc__
    assert "HRESULT GetStreamSource(UINT StreamNumber, [out] IDirect3DVertexBuffer9** ppStreamData" in doc
    assert "Python: GetStreamSource(StreamNumber) -> (IDirect3DVertexBuffer9, int, int)" in doc


def _mypy(tmp_path, files):
    pytest.importorskip("mypy", reason="mypy is in the test extra: pip install -e '.[test]'")
    env = dict(os.environ, MYPYPATH=ROOT)    # an editable install hides the package from mypy
    p = subprocess.run([sys.executable, "-m", "mypy", "--follow-imports=silent", "--no-error-summary",
                        "--cache-dir", str(tmp_path / ".mypy_cache")] + [str(f) for f in files],
                       capture_output=True, text=True, cwd=tmp_path, env=env, timeout=600)
    return p.returncode, p.stdout + p.stderr


def test_mypy_checks_a_sample_port(tmp_path):
    samples = [os.path.join(ROOT, "samples", s) for s in ("color_triangle.py", "lit_pyramid.py")]
    code, out = _mypy(tmp_path, samples)
    assert code == 0, out
    bad = tmp_path / "bad_port.py"
    bad.write_text(textwrap.dedent("""
        from d3d9emu import *
        d3d = Direct3DCreate9(D3D_SDK_VERSION)
        pp = D3DPRESENT_PARAMETERS()
        dev = d3d.CreateDevice(0, D3DDEVTYPE_HAL, None, D3DCREATE_HARDWARE_VERTEXPROCESSING, pp)
        dev.SetRenderStat(D3DRS_LIGHTING, FALSE)
        dev.SetTransform(D3DTS_WORLD, "identity")
        dev.DrawPrimitive(D3DPT_TRIANGLELIST, 0.5, 1)
        vb, offset, stride = dev.GetStreamSource(0)
        offset.upper()
    """))
    code, out = _mypy(tmp_path, [bad])
    assert code != 0
    for words in ('has no attribute "SetRenderStat"', 'incompatible type "str"', 'incompatible type "float"',
                  '"int" has no attribute "upper"'):
        assert words in out, out


def test_a_built_package_ships_its_type_information(tmp_path):
    """setup.py's package data puts py.typed and the stub into the wheel (an installed d3d9emu
    is then typed for mypy and IDEs)."""
    build = tmp_path / "build"
    p = subprocess.run([sys.executable, "setup.py", "-q", "build_py", "-d", str(build)], cwd=ROOT,
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    assert (build / "d3d9emu" / "py.typed").exists() and (build / "d3d9emu" / "__init__.pyi").exists()
