"""d3d9emu benchmarks (not tests): one JSON line per scene and configuration.

A frame is Clear + draws + EndScene + a copy of the back buffer to numpy. Times are medians
over repeated frames in this process; compare configurations by the ratios of one run, since
the machines are shared and noisy.

    python bench/run.py                 # every scene
    python bench/run.py fill color_cube # some
"""
import argparse
import json
import os
import statistics
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "samples"))

from d3d9emu import *  # noqa: E402,F401,F403


def make_device(width, height, devtype=None):
    d3d = Direct3DCreate9(D3D_SDK_VERSION)
    pp = D3DPRESENT_PARAMETERS()
    pp.BackBufferWidth, pp.BackBufferHeight = width, height
    pp.BackBufferFormat = D3DFMT_X8R8G8B8
    pp.SwapEffect = D3DSWAPEFFECT_DISCARD
    pp.Windowed = True
    pp.EnableAutoDepthStencil = True
    pp.AutoDepthStencilFormat = D3DFMT_D24S8
    return d3d.CreateDevice(0, devtype or D3DDEVTYPE_HAL, None, D3DCREATE_HARDWARE_VERTEXPROCESSING, pp)


def timed(frame, repeats, warmup=2):
    for _ in range(warmup):
        frame()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        frame()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def readback(dev):
    return dev.GetBackBuffer(0, 0, D3DBACKBUFFER_TYPE_MONO).pixels().copy()


# ---------------------------------------------------------------- scenes
def scene_color_cube(repeats):
    import color_cube as s
    s.Device = make_device(s.Width, s.Height)
    s.Setup()

    def frame():
        s.Display(0.0)
        readback(s.Device)
    t = timed(frame, repeats)
    return {"scene": "color_cube", "size": "800x600", "frame_ms": round(t * 1e3, 3)}


def scene_fill(repeats):
    """10 full-screen quads, per-vertex colours, back to front, depth test LESS (4.8 M fragments)."""
    w, h = 800, 600
    dev = make_device(w, h)
    dev.SetRenderState(D3DRS_ZFUNC, D3DCMP_LESS)
    dt = np.dtype([("p", "<f4", 4), ("c", "<u4")])
    quads = []
    for k in range(10):
        z = 0.95 - 0.09 * k        # back to front: every quad passes the depth test
        q = np.zeros(4, dt)
        q["p"] = [(0, 0, z, 1), (w, 0, z, 1), (0, h, z, 1), (w, h, z, 1)]
        q["c"] = [0xFFFF0000, 0xFF00FF00, 0xFF0000FF, 0xFFFFFFFF]
        quads.append(q)
    dev.SetFVF(D3DFVF_XYZRHW | D3DFVF_DIFFUSE)

    def frame():
        dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0, 1.0, 0)
        dev.BeginScene()
        for q in quads:
            dev.DrawPrimitiveUP(D3DPT_TRIANGLESTRIP, 2, q, dt.itemsize)
        dev.EndScene()
        readback(dev)
    t = timed(frame, repeats)
    pixels = 10 * w * h
    return {"scene": "fill", "size": "800x600", "frame_ms": round(t * 1e3, 3),
            "mpix_per_s": round(pixels / t / 1e6, 1)}


SCENES = {"color_cube": scene_color_cube, "fill": scene_fill}


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("scenes", nargs="*", default=list(SCENES))
    p.add_argument("--repeats", type=int, default=15)
    args = p.parse_args(argv)
    for name in args.scenes:
        print(json.dumps(SCENES[name](args.repeats)), flush=True)


if __name__ == "__main__":
    main()
