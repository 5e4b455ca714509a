"""The d3d9emu command: list, run, compare, bench, --help and --version."""
import os
import subprocess
import sys

import numpy as np
import pytest
from PIL import Image

from d3d9emu import __version__, cli, samples


def test_version_and_help(capsys):
    with pytest.raises(SystemExit) as e:
        cli.main(["--version"])
    assert e.value.code == 0 and capsys.readouterr().out.strip() == "d3d9emu " + __version__
    assert cli.main([]) == 0
    out = capsys.readouterr().out
    for command in ("list", "run", "compare", "bench"):
        assert command in out


@pytest.mark.parametrize("argv, expect", [
    (["run", "--help"], "usage: d3d9emu run"),
    (["run", "point_light", "--help"], "usage: d3d9emu run point_light"),
    (["compare", "--help"], "usage: d3d9emu compare"),
    (["list", "--help"], "usage: d3d9emu list"),
])
def test_help_everywhere(argv, expect, capsys):
    with pytest.raises(SystemExit) as e:
        cli.main(argv)
    out = capsys.readouterr().out
    assert e.value.code == 0 and out.startswith(expect)
    if argv[:2] == ["run", "point_light"]:
        assert "--window" in out and "--capture" in out and "--frames" in out


def test_list_names_every_sample(capsys):
    assert cli.main(["list"]) == 0
    out = capsys.readouterr().out
    assert samples.names() == ["ambient_diffuse_demo", "color_cube", "color_triangle", "colored_cube_demo",
                               "colored_waves_demo", "diffuse_demo", "directional_light", "lit_pyramid", "phong_demo",
                               "planar_shadow", "point_light", "point_light_demo", "point_light_grid", "specular_demo",
                               "spot_light", "spot_light_demo", "stencil_mirror"]
    for n in samples.names():
        assert n in out
    assert "Point Light (Luna, Introduction to 3D Game Programming with DirectX 9.0, chapter 5, pointLight.cpp)" in out


def test_run_writes_the_frame_and_captures(tmp_path, capsys):
    out = tmp_path / "x.png"
    assert cli.main(["run", "lit_pyramid", "--out", str(out), "--frames", "3", "--capture", str(tmp_path / "f")]) == 0
    assert capsys.readouterr().out.splitlines() == ["wrote %s" % out, "frames in %s" % (tmp_path / "f")]
    assert sorted(os.listdir(tmp_path / "f")) == ["frame_00001.png", "frame_00002.png", "frame_00003.png"]
    img = np.asarray(Image.open(out))
    assert (img == np.asarray(Image.open(tmp_path / "f" / "frame_00003.png"))[..., :3]).all()
    # the frame the sample module renders itself, run the same way
    again = samples.load("lit_pyramid").main(["--out", "", "--frames", "3"])
    assert (img == again[..., :3]).all()


def test_run_errors(capsys):
    assert cli.main(["run", "nope"]) == 2
    assert "no sample 'nope'" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        cli.main(["run", "point_light", "--frames", "x"])


def test_compare_runs_python_m_d3d9emu_compare(capsys):
    assert cli.main(["compare", "slivers", "--random", "1"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith("scene") and lines[1].startswith("slivers ") and lines[2].startswith("random_0")
    with pytest.raises(SystemExit):
        cli.main(["compare", "no_such_case"])


def test_compare_jobs_matches_one_process(capsys):
    assert cli.main(["compare", "--random", "3", "--json"]) == 0
    one = capsys.readouterr().out
    assert cli.main(["compare", "--random", "3", "--json", "--jobs", "2"]) == 0
    two = capsys.readouterr().out
    strip = lambda text: [l.split('"hal_seconds"')[0] for l in text.splitlines()]   # noqa: E731
    assert strip(one) == strip(two) and len(strip(one)) == 3


def test_bench_runs_the_checkouts_script(capsys, monkeypatch):
    assert cli.bench_script().endswith(os.path.join("bench", "run.py"))
    monkeypatch.setattr(cli, "bench_script", lambda: None)
    assert cli.main(["bench"]) == 2
    assert "source checkout" in capsys.readouterr().err


def test_python_m_and_the_console_script():
    r = subprocess.run([sys.executable, "-m", "d3d9emu", "--version"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0 and r.stdout.strip() == "d3d9emu " + __version__
    script = os.path.join(os.path.dirname(sys.executable), "d3d9emu")
    if not os.path.exists(script):
        pytest.skip("no d3d9emu script next to %s (d3d9emu not pip-installed into this environment)" % sys.executable)
    r = subprocess.run([script, "list"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0 and "spot_light" in r.stdout
