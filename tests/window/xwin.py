"""What the Xvfb tests use to look at and type into windows: xdotool finds a program's window
and sends input through XTEST (as a keyboard and mouse would), xwd reads the window's pixels."""
import struct
import subprocess
import time

import numpy as np


def run(args, env, **kw):
    return subprocess.run(args, env=env, check=True, capture_output=True, text=True, timeout=30, **kw)


def window_of(pid, env, timeout=20.0):
    """The X window id of the process's (first) mapped window."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        out = subprocess.run(["xdotool", "search", "--onlyvisible", "--pid", str(pid)], env=env,
                             capture_output=True, text=True, timeout=30).stdout.split()
        if out:
            return int(out[0])
        time.sleep(0.1)
    raise AssertionError("no window of process %d appeared within %.0f s" % (pid, timeout))


def parse_xwd(data):
    """An XWD dump (the X Window Dump format xwd writes: a header of big-endian 32-bit fields,
    the window name, the colour map, then the pixels) of a 24/32-bit TrueColor window as
    (H, W, 3) uint8 RGB."""
    fields = struct.unpack(">25I", data[:100])
    (header_size, version, pixmap_format, depth, width, height, _xoff, byte_order, _unit, _bit_order,
     _pad, bits_per_pixel, bytes_per_line, _visual_class, red_mask, green_mask, blue_mask, _bits_rgb,
     _cmap_entries, ncolors) = fields[:20]
    assert version == 7 and pixmap_format == 2 and bits_per_pixel == 32, fields[:12]   # ZPixmap, 32 bpp
    start = header_size + 12 * ncolors
    rows = np.frombuffer(data, np.uint8, height * bytes_per_line, start).reshape(height, bytes_per_line)
    px = rows[:, :4 * width].copy().view("<u4" if byte_order == 0 else ">u4").reshape(height, width)
    out = np.empty((height, width, 3), np.uint8)
    for i, mask in enumerate((red_mask, green_mask, blue_mask)):
        shift = (mask & -mask).bit_length() - 1
        out[..., i] = (px & mask) >> shift
    return out


def screenshot(window, env):
    """The window's pixels as the X server has them."""
    data = subprocess.run(["xwd", "-silent", "-id", str(window)], env=env, check=True, capture_output=True,
                          timeout=30).stdout
    return parse_xwd(data)


def focus(window, env):
    run(["xdotool", "windowfocus", "--sync", str(window)], env)


def xdotool(env, *args):
    run(["xdotool"] + [str(a) for a in args], env)


class Program:
    """A Python program run on the X server, whose stdout lines the test waits for."""

    def __init__(self, args, env, cwd=None):
        import queue
        import sys
        import threading
        self.proc = subprocess.Popen([sys.executable] + [str(a) for a in args], env=env, cwd=cwd, text=True,
                                     stdout=subprocess.PIPE, stderr=subprocess.PIPE, bufsize=1)
        self.lines = queue.Queue()
        self.seen = []
        threading.Thread(target=self._read, daemon=True).start()

    def _read(self):
        for line in self.proc.stdout:
            self.lines.put(line.rstrip("\n"))
        self.lines.put(None)

    def expect(self, prefix, timeout=20.0):
        """The next line starting with prefix (earlier lines are kept in self.seen)."""
        import queue
        end = time.monotonic() + timeout
        while True:
            try:
                line = self.lines.get(timeout=max(0.01, end - time.monotonic()))
            except queue.Empty:
                line = False
            if line is None or line is False:
                self.kill()
                raise AssertionError("%r not printed (%s); printed %r; stderr: %s" % (
                    prefix, "timed out" if line is False else "exited %s" % self.proc.poll(), self.seen,
                    self.proc.stderr.read()[-3000:]))
            self.seen.append(line)
            if line.startswith(prefix):
                return line

    def wait(self, timeout=20.0):
        try:
            rc = self.proc.wait(timeout)
        except subprocess.TimeoutExpired:
            self.kill()
            raise AssertionError("the program did not exit; printed %r" % (self.seen,))
        return rc

    def kill(self):
        if self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait(10)
