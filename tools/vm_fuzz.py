"""The long run of the shader VM's random-program checks (the suite runs a short seeded part).

    python tools/vm_fuzz.py [--seeds 2000] [--first 0]

For each seed, a random vs_3_0 and a random ps_3_0 program (tests/vm/test_lower_random.py's
generator) must give (1) the same bits through the optimised and the plain lowering, and
(2) for the exactly-rounded instruction set, the same bits as the one-lane-at-a-time oracle
(tests/vm/lane_interp.py); and (3) d3d9emu.shader.generate's program of every version the same
bits through both lowerings and both VM instantiations, and (4) its exactly-rounded programs the
bits of the reference executor (tests/vm/test_vs_ref.py). Prints the failing seeds and exits 1 if
there are any.
"""
import argparse
import os
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "vm"))

from test_lower_oracle import test_vm_matches_the_lane_oracle  # noqa: E402
from test_lower_generated import VERSIONS, test_generated_programs_lower_and_agree  # noqa: E402
from test_lower_random import test_optimised_lowering_computes_the_plain_lowering_bits  # noqa: E402
from test_vs_ref import test_generated_programs_match_the_reference  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=2000)
    ap.add_argument("--first", type=int, default=0)
    args = ap.parse_args()
    failed = []
    t0 = time.time()
    for seed in range(args.first, args.first + args.seeds):
        for version in sorted(VERSIONS):
            try:
                test_generated_programs_lower_and_agree(version, seed)
            except Exception as e:          # noqa: BLE001
                failed.append((seed, version, "generated"))
                print("FAIL seed %d %s generated: %r" % (seed, version, e))
            try:
                test_generated_programs_match_the_reference(version, seed)
            except Exception as e:          # noqa: BLE001
                failed.append((seed, version, "ref"))
                print("FAIL seed %d %s ref: %s" % (seed, version, str(e)[:300]))
        for ps in (False, True):
            for name, check in (("plain", test_optimised_lowering_computes_the_plain_lowering_bits),
                                ("oracle", test_vm_matches_the_lane_oracle)):
                try:
                    check(seed, ps)
                except AssertionError as e:
                    failed.append((seed, "ps" if ps else "vs", name))
                    print("FAIL seed %d %s %s: %s" % (seed, "ps_3_0" if ps else "vs_3_0", name, str(e)[:200]))
                except Exception as e:          # noqa: BLE001 - a skip (invalid program) or a crash
                    if type(e).__name__ != "Skipped":
                        failed.append((seed, "ps" if ps else "vs", name))
                        print("ERROR seed %d %s %s: %r" % (seed, "ps_3_0" if ps else "vs_3_0", name, e))
    print("%d seeds, %d failures, %.0f s" % (args.seeds, len(failed), time.time() - t0))
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
