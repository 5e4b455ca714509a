"""d3d9emu benchmarks (not tests): one JSON line per scene and configuration.

A frame is Clear + draws + EndScene + the back buffer read into numpy (to_rgba). Times are medians
over repeated frames in this process; compare configurations by the ratios of one run, since
the machines are shared and noisy. The scenes are bench/scenes.py's.

    python bench/run.py                 # every scene
    python bench/run.py fill color_cube # some
"""
import argparse
import json
import os
import statistics
import sys

import scenes
from common import WARMUP, alternate, batch_median, capture_frame, timed  # noqa: F401
from report import shader_markdown, write_report, write_shader_section
from scenes import SCENES, make_device, readback  # noqa: F401  (the names older tools use)
import speed_error

HERE = os.path.dirname(os.path.abspath(__file__))


def run_scenes(names, repeats, threads):
    """Yield the result lines of the scenes with the given rasterizer thread count."""
    scenes.THREADS = threads
    for name in names:
        result = SCENES[name](repeats)
        for line in result if isinstance(result, list) else [result]:
            line["threads"] = threads
            yield line


# The scenes whose two-thread speed-up the report also measures interleaved (a target each).
INTERLEAVED = ("point_light", "fill")


def interleaved_speedup(name, pairs=30, batch=10):
    """The two-thread speed-up of a scene measured as bench/ab.py measures two builds: one
    device per thread count in this process, batches of frames taking turns, the median and
    quartiles of the ratios of adjacent batches (steadier on a machine whose speed drifts
    than whole runs one after the other)."""
    this = sys.modules[__name__]
    one, two = capture_frame(this, name, 1), capture_frame(this, name, 2)
    a, b, (q1, med, q3) = alternate(lambda: batch_median(one, batch), lambda: batch_median(two, batch), pairs)
    return {"scene": name, "interleaved_pairs": pairs, "batch": batch,
            "frame_ms_1": round(statistics.median(a), 3), "frame_ms_2": round(statistics.median(b), 3),
            "speedup": round(1.0 / med, 3), "speedup_quartiles": [round(1.0 / q3, 3), round(1.0 / q1, 3)]}


# The shader scenes and their targets against the fixed-function Gouraud frame (issue 11).
SHADER_TARGETS = (("point_light_vs", 1.3), ("point_light_ps", 2.5), ("point_light_phong", 2.5))


def shader_ratio(name, target, pairs=20, batch=5):
    """A shader scene's frame time over point_light's (fixed function, Gouraud), one thread,
    interleaved in this process as interleaved_speedup does."""
    this = sys.modules[__name__]
    ff, other = capture_frame(this, "point_light", 1), capture_frame(this, name, 1)
    a, b, (q1, med, q3) = alternate(lambda: batch_median(ff, batch), lambda: batch_median(other, batch), pairs)
    return {"scene": name, "pairs": pairs, "batch": batch, "gouraud_ms": round(statistics.median(a), 3),
            "frame_ms": round(statistics.median(b), 3), "ratio": round(med, 3),
            "ratio_quartiles": [round(q1, 3), round(q3, 3)], "target": target}


def shader_error(name):
    """The C device's frame of a shader scene against the reference device's."""
    import numpy as np
    frames = []
    for devtype in (scenes.D3DDEVTYPE_HAL, scenes.D3DDEVTYPE_REF):
        dev = scenes.make_device(800, 600, devtype)
        shade = scenes.D3DSHADE_PHONG if name == "point_light_phong" else None
        shader = {"point_light_vs": "vs", "point_light_ps": "ps"}.get(name)
        scenes.build_point_light_scene(dev, shade, shader)()
        frames.append(scenes.readback(dev)[..., :3].astype(np.int64))
    d = np.abs(frames[0] - frames[1])
    return {"scene": name, "max_error": int(d.max()), "mean_error": float(d.mean()),
            "differing_share": float((d.max(axis=-1) > 0).mean())}


def shader_report():
    """Measure the shader section of bench/REPORT.md; returns (lines, markdown)."""
    ratios = [shader_ratio(name, target) for name, target in SHADER_TARGETS]
    speedups = [interleaved_speedup(name) for name, _ in SHADER_TARGETS]
    errors = [shader_error(name) for name, _ in SHADER_TARGETS]
    return ratios + speedups + errors, shader_markdown(ratios, speedups, errors)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("scenes", nargs="*", default=list(SCENES))
    p.add_argument("--repeats", type=int, default=15)
    p.add_argument("--threads", default="1,2", help="rasterizer thread counts to run (default 1,2)")
    p.add_argument("--rounds", type=int, default=3,
                   help="times each scene runs per thread count, the counts alternating (default 3)")
    p.add_argument("--report", action="store_true",
                   help="also write bench/REPORT.md and bench/report.png from this run")
    p.add_argument("--shaders", action="store_true",
                   help="only measure the shader scenes against the Gouraud frame (ratios, two threads, "
                        "error against REF) and rewrite REPORT.md's shader section")
    args = p.parse_args(argv)
    if args.shaders:
        lines, text = shader_report()
        for line in lines:
            print(json.dumps(line), flush=True)
        write_shader_section(text)
        return
    from d3d9emu.progress import Progress       # a bar on stderr when it is a terminal
    lines = []
    threads = [int(x) for x in args.threads.split(",")]
    bar = Progress(len(args.scenes) * args.rounds * len(threads), "bench")
    # thread counts alternating per scene, round after round, so a burst of load on the shared
    # machine hits both sides of a ratio alike; the report takes medians over the rounds
    for name in args.scenes:
        for r in range(args.rounds):
            for t in threads:
                for line in run_scenes([name], args.repeats, t):
                    line["round"] = r
                    bar.clear()
                    print(json.dumps(line), flush=True)
                    lines.append(line)
                bar.update()
    bar.close()
    if args.report:
        speedups = [interleaved_speedup(name) for name in INTERLEAVED if name in args.scenes]
        config_lines = speed_error.configurations()
        sweep_lines = speed_error.sweep()
        for line in speedups + config_lines + sweep_lines:
            print(json.dumps(line), flush=True)
        speed_error.plot(sweep_lines, os.path.join(HERE, "speed_error.png"))
        write_report(lines, speed_error.markdown(config_lines, sweep_lines), speedups)


if __name__ == "__main__":
    main()
