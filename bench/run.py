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
from report import EFFECT_SCENES, write_effects_section, write_report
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


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("scenes", nargs="*", default=list(SCENES))
    p.add_argument("--repeats", type=int, default=15)
    p.add_argument("--threads", default="1,2", help="rasterizer thread counts to run (default 1,2)")
    p.add_argument("--rounds", type=int, default=3,
                   help="times each scene runs per thread count, the counts alternating (default 3)")
    p.add_argument("--report", action="store_true",
                   help="also write bench/REPORT.md and bench/report.png from this run")
    p.add_argument("--effects-report", action="store_true",
                   help="run fx_compile, effect_overhead and effect_demos on one thread and rewrite only "
                        "the effects section of bench/REPORT.md")
    args = p.parse_args(argv)
    if args.effects_report:
        if args.scenes == list(SCENES):
            args.scenes = list(EFFECT_SCENES)
        args.threads = "1"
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
    elif args.effects_report:
        write_effects_section(lines)


if __name__ == "__main__":
    main()
