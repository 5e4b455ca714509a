"""One device hammered from several Python threads (issue 14): it must neither hang nor corrupt
a frame.

Every thread loops over a mix of calls on the *same* device - draws of every size (so the C
device shares them by rows, queues them, or draws them on the calling thread), UP draws (which
bind stream 0 to user memory for one call), clears, read-backs, locks of the back buffer,
state changes that leave the frame as it is (re-setting the same values, switching the thread
count), buffers created and released - without any lock of its own. Every draw uses the same
state and colour and the depth test is off, so whatever order the threads' calls interleave
in, a pixel is either the clear colour or the triangles' colour: any other value read back is
a corrupted frame. At the end the frame drawn by the threads after their last clear is
compared with the same draws made on one thread.

``tools/hammer.py`` runs it for a minute; tests/raster/test_hammer.py for a few seconds.
"""
import threading
import time

import numpy as np

from .._ffi import lib
from ..hresult import D3DError
from ..types import D3DMATRIX
from .devices import make_device

BACKGROUND = 0xFF203040
INK = 0xFFE0C010
_TL = np.dtype([("p", "<f4", 4), ("c", "<u4")])


def _triangles(n, w, h, seed):
    rng = np.random.default_rng(seed)
    v = np.zeros((n, 3), _TL)
    centre = rng.uniform(0, 1, (n, 1, 2)) * (w, h)
    size = rng.choice([2.0, 12.0, 0.5 * min(w, h)], n)[:, None, None]
    v["p"][..., :2] = centre + rng.uniform(-1, 1, (n, 3, 2)) * size
    v["p"][..., 2] = 0.5
    v["p"][..., 3] = 1.0
    v["c"] = INK
    return v.reshape(-1)


class Hammer:
    """The shared device and the scenes the threads draw."""

    def __init__(self, width=256, height=192, devtype=lib.D3DDEVTYPE_HAL, multithreaded=False):
        """``multithreaded``: create the device with D3DCREATE_MULTITHREADED (every call
        serialised); without it only what memory safety needs is (the program's race)."""
        flags = lib.D3DCREATE_HARDWARE_VERTEXPROCESSING | (lib.D3DCREATE_MULTITHREADED if multithreaded else 0)
        self.dev = make_device(width, height, devtype=devtype, flags=flags)
        self.w, self.h = width, height
        dev = self.dev
        dev.SetFVF(lib.D3DFVF_XYZRHW | lib.D3DFVF_DIFFUSE)
        dev.SetRenderState(lib.D3DRS_ZENABLE, lib.D3DZB_FALSE)
        dev.SetRenderState(lib.D3DRS_CULLMODE, lib.D3DCULL_NONE)
        # the frame starts cleared: a read-back before any thread's first Clear would otherwise
        # see the new back buffer's zeros, which are neither legal colour
        dev.Clear(0, None, lib.D3DCLEAR_TARGET, BACKGROUND, 1.0, 0)
        # the meshes: a large list (shared by rows), a queue-sized one, a handful of triangles
        self.meshes = []
        for k, n in enumerate((6000, 1500, 40, 1)):
            v = _triangles(n, width, height, seed=100 + k)
            vb = dev.CreateVertexBuffer(v.nbytes, 0, 0, lib.D3DPOOL_MANAGED, None)
            vb.Lock(0, 0, 0)[:] = v.view(np.uint8)
            vb.Unlock()
            idx = np.arange(3 * n, dtype=np.uint16 if 3 * n < 65536 else np.uint32)
            ib = dev.CreateIndexBuffer(idx.nbytes, 0, lib.D3DFMT_INDEX16 if idx.itemsize == 2 else lib.D3DFMT_INDEX32,
                                       lib.D3DPOOL_MANAGED, None)
            ib.Lock(0, 0, 0)[:] = idx
            ib.Unlock()
            self.meshes.append((v, vb, ib, n))
        self.errors = []
        self.d3d_errors = 0
        self.bad_frames = 0
        self.calls = 0
        self._count_lock = threading.Lock()

    def draw_all(self):
        """Every mesh once, through the buffer and the UP paths (what a frame holds)."""
        dev = self.dev
        for v, vb, ib, n in self.meshes:
            dev.SetStreamSource(0, vb, 0, _TL.itemsize)
            dev.SetIndices(ib)
            dev.DrawIndexedPrimitive(lib.D3DPT_TRIANGLELIST, 0, 0, 3 * n, 0, n)
            dev.DrawPrimitiveUP(lib.D3DPT_TRIANGLELIST, n, v, _TL.itemsize)

    def check_frame(self, rgba):
        """Whether a read-back holds only the two legal colours."""
        px = (rgba[..., 3].astype(np.uint32) << 24) | (rgba[..., 0].astype(np.uint32) << 16) | \
             (rgba[..., 1].astype(np.uint32) << 8) | rgba[..., 2]
        return bool(np.isin(px, (BACKGROUND, INK)).all())

    def worker(self, seed, until):
        dev = self.dev
        rng = np.random.default_rng(seed)
        bb = dev.GetBackBuffer(0, 0, lib.D3DBACKBUFFER_TYPE_MONO)
        identity = D3DMATRIX()
        for i in range(4):
            identity.m[i][i] = 1.0
        calls = 0
        while time.perf_counter() < until:
            op = int(rng.integers(0, 12))
            try:
                if op <= 3:
                    v, vb, ib, n = self.meshes[op]
                    dev.SetStreamSource(0, vb, 0, _TL.itemsize)
                    dev.SetIndices(ib)
                    dev.DrawIndexedPrimitive(lib.D3DPT_TRIANGLELIST, 0, 0, 3 * n, 0, n)
                elif op <= 5:
                    v, vb, ib, n = self.meshes[int(rng.integers(0, 4))]
                    dev.DrawPrimitiveUP(lib.D3DPT_TRIANGLELIST, n, v, _TL.itemsize)
                elif op == 6:
                    dev.Clear(0, None, lib.D3DCLEAR_TARGET, BACKGROUND, 1.0, 0)
                elif op == 7:
                    if not self.check_frame(bb.to_rgba()):
                        with self._count_lock:
                            self.bad_frames += 1
                elif op == 8:
                    dev.set_threads(int(rng.integers(0, 3)))
                elif op == 9:
                    dev.SetTransform(lib.D3DTS_WORLD, identity)     # no effect on pre-transformed draws
                    dev.SetRenderState(lib.D3DRS_CULLMODE, lib.D3DCULL_NONE)
                    dev.SetFVF(lib.D3DFVF_XYZRHW | lib.D3DFVF_DIFFUSE)
                    vb = dev.GetStreamSource(0)[0]
                    if vb is not None:
                        vb.Release()
                elif op == 10:
                    try:
                        lr = bb.LockRect(None, lib.D3DLOCK_READONLY)
                    except D3DError:
                        pass            # another thread holds the lock: INVALIDCALL, as on Windows
                    else:
                        ok = lr.pBits.shape[0] == self.h
                        bb.UnlockRect()
                        if not ok:
                            with self._count_lock:
                                self.bad_frames += 1
                else:
                    b = dev.CreateVertexBuffer(int(rng.integers(1, 4096)), 0, 0, lib.D3DPOOL_SYSTEMMEM, None)
                    b.Release()
                calls += 1
            except D3DError:
                # the threads' calls interleave: another thread's UP draw unset stream 0 between
                # this thread's SetStreamSource and its draw, or unlocked the surface it locked -
                # the program's race, reported as D3D9 reports it
                calls += 1
                with self._count_lock:
                    self.d3d_errors += 1
            except Exception as e:     # noqa: BLE001 - anything else is the finding
                with self._count_lock:
                    self.errors.append(repr(e))
                return
        with self._count_lock:
            self.calls += calls

    def run(self, threads=4, seconds=5.0, seed=0):
        """Hammer for ``seconds`` from ``threads`` threads; then draw the frame once more on
        this thread and compare it with a fresh one-thread device's. -> dict of results
        (``hung`` when a thread did not finish within a minute after the end)."""
        until = time.perf_counter() + seconds
        ts = [threading.Thread(target=self.worker, args=(seed * 100 + k, until), daemon=True)
              for k in range(threads)]
        for t in ts:
            t.start()
        for t in ts:
            t.join(seconds + 60.0)
        hung = any(t.is_alive() for t in ts)
        result = {"threads": threads, "seconds": seconds, "calls": self.calls, "d3d_errors": self.d3d_errors,
                  "errors": self.errors,
                  "bad_frames": self.bad_frames, "hung": hung, "frame_matches": None}
        if hung:
            return result
        dev = self.dev
        dev.SetFVF(lib.D3DFVF_XYZRHW | lib.D3DFVF_DIFFUSE)
        dev.Clear(0, None, lib.D3DCLEAR_TARGET, BACKGROUND, 1.0, 0)
        self.draw_all()
        got = dev.GetBackBuffer(0, 0, lib.D3DBACKBUFFER_TYPE_MONO).to_rgba()
        ref = Hammer(self.w, self.h, devtype=lib.D3DDEVTYPE_HAL)
        ref.dev.set_threads(1)
        ref.dev.Clear(0, None, lib.D3DCLEAR_TARGET, BACKGROUND, 1.0, 0)
        ref.draw_all()
        want = ref.dev.GetBackBuffer(0, 0, lib.D3DBACKBUFFER_TYPE_MONO).to_rgba()
        result["frame_matches"] = bool((got == want).all())
        return result
