"""A/B two builds of d3d9emu (or two thread counts) in one time window (not a test).

On a shared machine whose speed swings from one minute to the next, timing tree A and then
tree B compares two moments more than two builds. Here two renderer processes take turns, a
batch of frames each (A B, B A, A B, ...), and the ratio of each adjacent pair is kept: the
median of those ratios, with its quartiles, is the comparison.

    python bench/ab.py point_light --a /tmp/old --b . --threads 2
    python bench/ab.py point_light --b . --threads-a 1 --threads-b 2      # the 2-thread speed-up

Each tree must be built (`python setup.py build_ext --inplace` in it).
"""
import argparse
import os
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))


def capture_frame(run, scene, threads):
    """The frame function of bench/run.py's scene (`run`: that module, of whichever tree), on a
    device with the given rasterizer thread count, warmed up."""
    frames = []
    make_device, timed = run.make_device, run.timed

    def make_device_threads(*a, **k):
        dev = make_device(*a, **k)
        dev.set_threads(threads)
        return dev
    run.make_device = make_device_threads
    run.timed = lambda frame, repeats, warmup=2: (frames.append(frame), 1.0)[1]
    try:
        run.SCENES[scene](1)
    finally:
        run.make_device, run.timed = make_device, timed
    for _ in range(20):                  # warm caches and the learned thread split
        frames[0]()
    return frames[0]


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


def child(tree, scene, threads, batch):
    """Render batches of the scene's frames on request: one line in, one median (ms) out."""
    sys.path[:0] = [tree, os.path.join(tree, "bench")]
    import run
    frame = capture_frame(run, scene, threads)
    for _ in sys.stdin:
        print("%.6f" % batch_median(frame, batch), flush=True)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("scene")
    p.add_argument("--a", default=os.path.dirname(HERE), help="tree A (default: this one)")
    p.add_argument("--b", default=os.path.dirname(HERE), help="tree B (default: this one)")
    p.add_argument("--threads", type=int, default=None, help="thread count for both")
    p.add_argument("--threads-a", type=int, default=1)
    p.add_argument("--threads-b", type=int, default=1)
    p.add_argument("--pairs", type=int, default=40)
    p.add_argument("--batch", type=int, default=15, help="frames per turn")
    p.add_argument("--child", nargs=4, help=argparse.SUPPRESS)
    args = p.parse_args()
    if args.child:
        tree, scene, threads, batch = args.child
        child(tree, scene, int(threads), int(batch))
        return
    ta = tb = args.threads
    if ta is None:
        ta, tb = args.threads_a, args.threads_b
    procs = [subprocess.Popen([sys.executable, __file__, args.scene, "--child", os.path.abspath(tree),
                               args.scene, str(th), str(args.batch)],
                              stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
             for tree, th in ((args.a, ta), (args.b, tb))]

    def turn(proc):
        proc.stdin.write("go\n")
        proc.stdin.flush()
        return float(proc.stdout.readline())
    a, b, (q1, med, q3) = alternate(lambda: turn(procs[0]), lambda: turn(procs[1]), args.pairs)
    for proc in procs:
        proc.stdin.close()
        proc.wait()
    print("%s  A %s (%d threads) %.3f ms  B %s (%d threads) %.3f ms  B/A %.3f (quartiles %.3f %.3f)  "
          "A/B %.3f" % (args.scene, args.a, ta, statistics.median(a), args.b, tb, statistics.median(b),
                        med, q1, q3, 1.0 / med))


if __name__ == "__main__":
    main()
