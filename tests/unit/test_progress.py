"""d3d9emu.progress: a bar on terminals, nothing anywhere else."""
import io

from d3d9emu.progress import Progress, progress


class Terminal(io.StringIO):
    def isatty(self):
        return True


def test_no_output_when_not_a_terminal(monkeypatch):
    monkeypatch.delenv("D3D9EMU_PROGRESS", raising=False)
    out = io.StringIO()
    assert list(progress(range(5), desc="x", stream=out, delay=0)) == [0, 1, 2, 3, 4]
    assert out.getvalue() == ""


def test_bar_on_a_terminal(monkeypatch):
    monkeypatch.delenv("D3D9EMU_PROGRESS", raising=False)
    out = Terminal()
    assert list(progress(range(3), desc="frames", stream=out, delay=0)) == [0, 1, 2]
    text = out.getvalue()
    assert "frames [" in text and "3/3" in text and text.endswith("\n") and "\x1b[K" in text


def test_delay_hides_short_work_and_env_overrides(monkeypatch):
    monkeypatch.delenv("D3D9EMU_PROGRESS", raising=False)
    out = Terminal()
    list(progress(range(3), stream=out, delay=60))
    assert out.getvalue() == ""                       # done before the delay: nothing drawn
    monkeypatch.setenv("D3D9EMU_PROGRESS", "0")
    out = Terminal()
    list(progress(range(3), stream=out, delay=0))
    assert out.getvalue() == ""
    monkeypatch.setenv("D3D9EMU_PROGRESS", "1")
    out = io.StringIO()
    list(progress(range(2), stream=out, delay=0))
    assert "2/2" in out.getvalue()


def test_line_and_clear():
    bar = Progress(40, "compare", stream=Terminal(), enabled=True, delay=0)
    bar.done = 10
    line = bar.line(now=bar._start + 5.0)
    assert line == "compare [######------------------] 10/40 2.0/s 15s left"
    bar.update()
    bar.clear()
    assert bar.stream.getvalue().endswith("\r\x1b[K")
    assert Progress(None, "n", enabled=True).line(now=None).startswith("n 0 ")
