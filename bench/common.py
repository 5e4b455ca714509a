"""What the benchmark scripts share that needs no d3d9emu: timing, interleaved A/B turns, and
capturing one scene's frame function.

Nothing here imports d3d9emu: bench/ab.py imports this module before its child process has
put the tree under test first on sys.path, and that tree's d3d9emu is the one to measure.
"""
import os
import statistics
import sys
import time

WARMUP = 8


def timed(frame, repeats, warmup=WARMUP):
    """The median time of `repeats` frames after `warmup` untimed ones: enough for caches and
    for the two-thread split, which learns each draw's shares from the threads' measured
    speeds over the first few frames."""
    for _ in range(warmup):
        frame()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        frame()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def batch_median(frame, batch):
    times = []
    for _ in range(batch):
        t0 = time.perf_counter()
        frame()
        times.append(time.perf_counter() - t0)
    return statistics.median(times) * 1e3


def alternate(turn_a, turn_b, pairs):
    """Batch times (ms) of A and B taking turns (A B, B A, ...), and the quartiles of the
    ratios of adjacent batches, B over A."""
    a, b = [], []
    for i in range(pairs):
        for turn, out in ((turn_a, a), (turn_b, b)) if i % 2 == 0 else ((turn_b, b), (turn_a, a)):
            time.sleep(0.003)            # the other's worker thread goes back to polling
            out.append(turn())
    ratios = sorted(y / x for x, y in zip(a, b))
    q = len(ratios) // 4
    return a, b, (ratios[q], statistics.median(ratios), ratios[-q - 1])


def capture_frame(run, scene, threads):
    """The frame function of a bench scene, on a device with the given rasterizer thread
    count, warmed up. `run`: bench/run.py of whichever tree (its SCENES); the scene function's
    own module (bench/scenes.py, or run.py itself in trees older than bench/scenes.py) builds
    its device through that module's make_device and times through its timed, which are
    replaced while the scene is set up."""
    frames = []
    module = sys.modules[run.SCENES[scene].__module__]
    make_device, timed_ = module.make_device, module.timed

    def make_device_threads(*a, **k):
        dev = make_device(*a, **k)
        dev.set_threads(threads)
        return dev
    module.make_device = make_device_threads
    module.timed = lambda frame, repeats, warmup=2: (frames.append(frame), 1.0)[1]
    try:
        run.SCENES[scene](1)
    finally:
        module.make_device, module.timed = make_device, timed_
    for _ in range(20):                  # warm caches and the learned thread split
        frames[0]()
    return frames[0]


def checkout_paths(root):
    """[root] when the checkout at root has its C extension built (then that tree is measured),
    else [] (the installed d3d9emu is: a checkout installed with `pip install .` has no build of
    its own, and importing it would fail)."""
    import glob
    return [root] if glob.glob(os.path.join(root, "d3d9emu", "_native*")) else []
