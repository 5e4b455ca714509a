"""The package as a user installs it: a wheel built from this tree (the C compiled at -O0, to
keep the test short), installed into a folder of its own and run from elsewhere — the samples
ship inside it, the command runs them, and the metadata names the licence and entry points."""
import os
import shutil
import subprocess
import sys
import zipfile

import numpy as np
import pytest
from PIL import Image

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    base = tmp_path_factory.mktemp("wheel")
    src = base / "src"
    shutil.copytree(ROOT, src, ignore=shutil.ignore_patterns(
        ".git", "build", "*.egg-info", "*.so", "__pycache__", ".pytest_cache", ".hypothesis", "frame-diffs",
        "_output", "tests", "bench", "docs"))
    env = dict(os.environ, D3D9EMU_CFLAGS="-O0 -std=c11 -ffp-contract=off -fno-math-errno")
    r = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w",
                        str(base / "dist"), str(src)], env=env, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr[-3000:]
    wheel = next((base / "dist").glob("d3d9emu-*.whl"))
    target = base / "site"
    r = subprocess.run([sys.executable, "-m", "pip", "install", "--no-deps", "-q", "--target", str(target),
                        str(wheel)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr[-3000:]
    work = base / "work"
    work.mkdir()
    run_env = dict(os.environ, PYTHONPATH=str(target))
    run_env.pop("D3D9EMU_CAPTURE_DIR", None)

    def run(*args):
        return subprocess.run([sys.executable] + list(args), cwd=work, env=run_env, capture_output=True, text=True,
                              timeout=300)
    return wheel, target, work, run


def test_the_installed_copy_is_the_one_imported(installed):
    wheel, target, work, run = installed
    r = run("-c", "import d3d9emu, d3d9emu.samples; print(d3d9emu.__file__); print(d3d9emu.samples.__file__)")
    assert r.returncode == 0, r.stderr
    for line in r.stdout.split():
        assert line.startswith(str(target)), line


def test_samples_run_from_the_installed_package(installed):
    wheel, target, work, run = installed
    r = run("-m", "d3d9emu", "list")
    assert r.returncode == 0 and "point_light_grid" in r.stdout, r.stderr
    r = run("-m", "d3d9emu", "run", "color_triangle", "--out", "tri.png")
    assert r.returncode == 0 and r.stdout.strip() == "wrote tri.png", r.stderr
    img = np.asarray(Image.open(work / "tri.png").convert("RGB")).astype(int)
    golden = np.asarray(Image.open(os.path.join(ROOT, "tests", "golden", "expected", "color_triangle.png"))
                        .convert("RGB")).astype(int)
    assert np.abs(img - golden).max() <= 2
    r = run("-c", "import importlib.resources as r; print(sorted(f.name for f in "
                  "r.files('d3d9emu.samples').joinpath('fx').iterdir()))")
    assert "pointlight.fx" in r.stdout and "spotlight.fx" in r.stdout


def test_wheel_metadata(installed):
    wheel = installed[0]
    with zipfile.ZipFile(wheel) as z:
        names = z.namelist()
        info = next(n for n in names if n.endswith(".dist-info/METADATA"))
        meta = z.read(info).decode()
        entry = z.read(next(n for n in names if n.endswith(".dist-info/entry_points.txt"))).decode()
    assert any(n.endswith(".dist-info/licenses/LICENSE") or n.endswith(".dist-info/LICENSE") for n in names)
    assert "d3d9emu/samples/point_light.py" in names and "d3d9emu/samples/fx/phong.fx" in names
    assert "License: MIT" in meta or "License-Expression: MIT" in meta
    assert "Classifier: License :: OSI Approved :: MIT License" in meta
    assert 'Requires-Dist: pygame-ce>=2.4; extra == "window"' in meta
    assert "d3d9emu = d3d9emu.cli:main" in entry
    assert "d3d9emu.testing.plugin = d3d9emu.testing.plugin" in entry
    with open(os.path.join(ROOT, "LICENSE")) as f:
        assert f.readline().strip() == "MIT License"
