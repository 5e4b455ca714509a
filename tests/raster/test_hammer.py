"""One device used from several Python threads (issue 14, finding 4): two threads deadlocked it
12 times out of 12 (two worker pools), and under ASan freed each other's scratch. With the device
lock every call is serialised: no hang, no corrupted pixel, the frame one thread draws."""
import threading

import numpy as np
import pytest

from d3d9emu import *
from d3d9emu.testing import make_device
from d3d9emu.testing.hammer import Hammer


@pytest.mark.parametrize("multithreaded", [False, True], ids=["plain", "MULTITHREADED"])
def test_four_threads_hammer_one_device(multithreaded):
    r = Hammer(multithreaded=multithreaded).run(threads=4, seconds=3.0, seed=1)
    assert not r["hung"], r
    assert not r["errors"], r
    assert r["bad_frames"] == 0, r
    assert r["frame_matches"], r
    assert r["calls"] > 200, r


def test_two_threads_drawing_without_multithreaded_do_not_hang():
    # the deadlock: the first large draws of two threads raced to create the pool
    for attempt in range(6):
        dev = make_device(128, 128, flags=D3DCREATE_HARDWARE_VERTEXPROCESSING)
        dev.SetFVF(D3DFVF_XYZRHW | D3DFVF_DIFFUSE)
        dev.SetRenderState(D3DRS_CULLMODE, D3DCULL_NONE)
        v = np.zeros(3 * 5000, [("p", "<f4", 4), ("c", "<u4")])
        v["p"][:, :2] = np.random.default_rng(attempt).uniform(0, 128, (len(v), 2))
        v["p"][:, 2:] = (0.5, 1.0)
        v["c"] = 0xFFFFFFFF
        errors = []

        def draw():
            try:
                for _ in range(20):
                    dev.DrawPrimitiveUP(D3DPT_TRIANGLELIST, 5000, v, 20)
            except Exception as e:       # noqa: BLE001
                errors.append(e)
        ts = [threading.Thread(target=draw, daemon=True) for _ in range(2)]
        for t in ts:
            t.start()
        for t in ts:
            t.join(60)
        assert not any(t.is_alive() for t in ts), "hung"
        assert not errors, errors
