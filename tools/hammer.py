"""One device hammered from several Python threads (issue 14); not a test - the suite runs a few
seconds of it in tests/raster/test_hammer.py.

    python tools/hammer.py [--threads 4] [--seconds 60] [--seed 0] [--ref] [--multithreaded]

Prints the calls made, errors, corrupted read-backs, whether a thread hung and whether the final
frame matches one thread's; exits 1 unless all is well. What each thread does:
d3d9emu/testing/hammer.py.
"""
import argparse
import json
import sys

from d3d9emu import D3DDEVTYPE_HAL, D3DDEVTYPE_REF
from d3d9emu.testing.hammer import Hammer


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--threads", type=int, default=4)
    ap.add_argument("--seconds", type=float, default=60.0)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--ref", action="store_true", help="hammer the reference device instead")
    ap.add_argument("--multithreaded", action="store_true", help="create the device with D3DCREATE_MULTITHREADED")
    args = ap.parse_args()
    h = Hammer(devtype=D3DDEVTYPE_REF if args.ref else D3DDEVTYPE_HAL, multithreaded=args.multithreaded)
    r = h.run(args.threads, args.seconds, args.seed)
    print(json.dumps(r))
    ok = not r["errors"] and not r["bad_frames"] and not r["hung"] and r["frame_matches"]
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
