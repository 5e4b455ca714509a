"""A/B two builds of d3d9emu (or two thread counts) in one time window (not a test).

On a shared machine whose speed swings from one minute to the next, timing tree A and then
tree B compares two moments more than two builds. Here two renderer processes take turns, a
batch of frames each (A B, B A, A B, ...), and the ratio of each adjacent pair is kept: the
median of those ratios, with its quartiles, is the comparison.

    python bench/ab.py point_light --a /tmp/old --b . --threads 2
    python bench/ab.py point_light --b . --threads-a 1 --threads-b 2      # the 2-thread speed-up
    python bench/ab.py point_light --scene-b point_light_vs               # two scenes of one tree

Each tree must be built (`python setup.py build_ext --inplace` in it).
"""
import argparse
import os
import statistics
import subprocess
import sys

from common import alternate, batch_median, capture_frame

HERE = os.path.dirname(os.path.abspath(__file__))


def child(tree, scene, threads, batch):
    """Render batches of the scene's frames on request: one line in, one median (ms) out."""
    sys.path[:0] = [tree, os.path.join(tree, "bench")]
    import run               # the tree's bench/run.py, and through it the tree's d3d9emu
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
    p.add_argument("--scene-b", default=None,
                   help="the scene B renders (default: the same as A), e.g. a shader view against the "
                        "fixed-function frame")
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
    scene_b = args.scene_b or args.scene
    procs = [subprocess.Popen([sys.executable, __file__, scene, "--child", os.path.abspath(tree),
                               scene, str(th), str(args.batch)],
                              stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
             for tree, th, scene in ((args.a, ta, args.scene), (args.b, tb, scene_b))]

    def turn(proc):
        proc.stdin.write("go\n")
        proc.stdin.flush()
        return float(proc.stdout.readline())
    a, b, (q1, med, q3) = alternate(lambda: turn(procs[0]), lambda: turn(procs[1]), args.pairs)
    for proc in procs:
        proc.stdin.close()
        proc.wait()
    print("%s  A %s (%d threads) %.3f ms  B %s (%d threads) %.3f ms  B/A %.3f (quartiles %.3f %.3f)  "
          "A/B %.3f" % (args.scene if scene_b == args.scene else "%s vs %s" % (args.scene, scene_b),
                        args.a, ta, statistics.median(a), args.b, tb, statistics.median(b), med, q1, q3, 1.0 / med))


if __name__ == "__main__":
    main()
