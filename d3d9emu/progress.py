"""A progress bar for long work (many frames, many scenes, benchmarks), drawn on a terminal only.

    from d3d9emu.progress import progress
    for scene in progress(scenes, desc="compare"):
        ...

The bar goes to stderr and only when stderr is a terminal, so logs, pipes and CI output get no
control characters (``clear()`` erases it before the caller prints a line of its own); it appears after ``delay`` seconds (short work shows nothing) and redraws at
most ten times a second. ``D3D9EMU_PROGRESS=0`` turns it off, ``=1`` forces it on.
"""
import os
import sys
import time

WIDTH = 24


def _wanted(stream):
    env = os.environ.get("D3D9EMU_PROGRESS")
    if env is not None and env != "":
        return env not in ("0", "false", "no", "off")
    isatty = getattr(stream, "isatty", None)
    try:
        return bool(isatty and isatty())
    except ValueError:                     # a closed stream
        return False


class Progress:
    """``total`` steps (None: unknown), advanced by update(n); close() ends the line."""

    def __init__(self, total=None, desc="", stream=None, delay=0.5, enabled=None):
        self.total = None if total is None else int(total)
        self.desc = desc
        self.stream = sys.stderr if stream is None else stream
        self.enabled = _wanted(self.stream) if enabled is None else bool(enabled)
        self.delay = float(delay)
        self.done = 0
        self._start = time.perf_counter()
        self._last_draw = None
        self._drawn = False

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def update(self, n=1):
        self.done += int(n)
        if not self.enabled:
            return
        now = time.perf_counter()
        if now - self._start < self.delay:
            return
        if self._last_draw is not None and now - self._last_draw < 0.1 and self.done != self.total:
            return
        self._draw(now)

    def line(self, now=None):
        """The bar's text: ``desc [#####-----] 12/40 3.1/s 9s left``."""
        now = time.perf_counter() if now is None else now
        elapsed = max(now - self._start, 1e-9)
        rate = self.done / elapsed
        head = (self.desc + " ") if self.desc else ""
        if self.total:
            filled = min(WIDTH, int(WIDTH * self.done / self.total))
            bar = "[" + "#" * filled + "-" * (WIDTH - filled) + "] "
            left = (self.total - self.done) / rate if rate > 0 else float("inf")
            tail = " %s left" % _seconds(left) if self.done < self.total else " %s" % _seconds(elapsed)
            return "%s%s%d/%d %.1f/s%s" % (head, bar, self.done, self.total, rate, tail)
        return "%s%d %.1f/s %s" % (head, self.done, rate, _seconds(elapsed))

    def _draw(self, now):
        self._last_draw = now
        self._drawn = True
        self.stream.write("\r" + self.line(now) + "\x1b[K")
        self.stream.flush()

    def clear(self):
        """Erase the bar so the caller can print a line; the next update draws it again."""
        if self.enabled and self._drawn:
            self.stream.write("\r\x1b[K")
            self.stream.flush()
            self._last_draw = None

    def close(self):
        if self.enabled and self._drawn:
            self._draw(time.perf_counter())
            self.stream.write("\n")
            self.stream.flush()
        self.enabled = False


def _seconds(s):
    if s == float("inf"):
        return "?"
    s = int(round(s))
    return "%d:%02d" % divmod(s, 60) if s >= 60 else "%ds" % s


def progress(iterable, total=None, desc="", **kwargs):
    """Yield from ``iterable``, showing a bar on a terminal (``total`` defaults to len())."""
    if total is None:
        try:
            total = len(iterable)
        except TypeError:
            total = None
    with Progress(total, desc, **kwargs) as bar:
        for item in iterable:
            bar.clear()             # the caller may print a line for this item
            yield item
            bar.update()
