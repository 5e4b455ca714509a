"""The command line of ``python -m d3d9emu.compare`` (see the package docstring)."""
import argparse
import json
import math

from .._ffi import lib
from ..hresult import D3DError
from ..progress import progress
from . import hard_cases
from .capture import sample_names, sample_scene
from .metrics import compare_scene, save_images
from ..testing import hal_runs_shaders
from .scene import render, uses_shaders

DESCRIPTION = "HAL against REF: render one scene on both devices and measure how far apart they are."


def format_row(c):
    psnr = "inf" if c.psnr == math.inf else "%.1f" % c.psnr
    x, y, hv, rv = c.worst
    return ("%-28s %6d %5d %7d %5s %s %8.4f%% %7s  (%d,%d) %s/%s" % (
        c.name, c.coverage_mismatches, getattr(c, "coverage_vs_ulp", 0), c.covered_pixels, c.max_channel_error,
        " ".join("%.3f" % v for v in c.mean_error), 100.0 * c.differing_share, psnr, x, y,
        "".join("%02x" % v for v in hv), "".join("%02x" % v for v in rv)))


# covvs: coverage differences where the two devices' float32 vertex shader positions differ
HEADER = "%-28s %6s %5s %7s %5s %s %9s %7s  %s" % ("scene", "covmis", "covvs", "covered", "max", "mean err r g b (a)",
                                              "differ", "PSNR", "worst pixel hal/ref")


def _scene(spec):
    kind, name = spec
    if kind == "sample":
        return sample_scene(name)
    if kind == "shader":
        return hard_cases.shader_case(name)
    if kind == "random":
        return hard_cases.random_scene(name)
    return hard_cases.hard_case(name)


def compare_spec(task):
    """One scene of the command, from its spec: its Comparison, or its name when it uses
    shaders and the C device cannot run them (the reference frame is still rendered). A
    module-level function of picklable arguments, so ``--jobs`` can run it in other processes."""
    spec, generic, images = task
    scene = _scene(spec)
    if uses_shaders(scene) and not hal_runs_shaders():
        render(scene, lib.D3DDEVTYPE_REF)
        return scene.name
    return compare_scene(scene, generic=generic, images=images)


def main(argv=None, prog="python -m d3d9emu.compare"):
    p = argparse.ArgumentParser(prog=prog, description=DESCRIPTION)
    p.add_argument("names", nargs="*", help="hard cases to run (default: all)")
    p.add_argument("--list", action="store_true", help="list the hard cases and exit")
    p.add_argument("--random", type=int, default=0, metavar="N", help="also N random scenes")
    p.add_argument("--samples", action="store_true", help="also the textbook samples (captured)")
    p.add_argument("--shaders", action="store_true", help="also the shader scenes (hard_cases.SHADER_CASES)")
    p.add_argument("--seed", type=int, default=0, help="first seed of the random scenes")
    p.add_argument("--generic", action="store_true", help="force the HAL's generic span functions")
    p.add_argument("--out", metavar="DIR", help="write HAL | REF | diff | coverage images here")
    p.add_argument("--json", action="store_true", help="one JSON line per scene instead of the table")
    p.add_argument("--jobs", type=int, default=1, metavar="N",
                   help="compare on N processes (0: one per core; default 1, this process)")
    a = p.parse_args(argv)
    if a.list:
        for name, (fn, doc) in list(hard_cases.HARD_CASES.items()) + list(hard_cases.SHADER_CASES.items()):
            print("%-28s %s" % (name, doc))
        return 0
    names = a.names or (list(hard_cases.HARD_CASES) if not (a.random or a.samples or a.shaders) else [])
    if a.shaders:
        names += [n for n in hard_cases.SHADER_CASES if n not in names]
    for n in names:
        if not (n.startswith("sample_") or n in hard_cases.SHADER_CASES or n in hard_cases.HARD_CASES):
            p.error("no scene %r (--list names them)" % n)
    specs = [("sample", n[7:]) if n.startswith("sample_") else ("shader", n) if n in hard_cases.SHADER_CASES
             else ("hard", n) for n in names]
    specs += [("random", s) for s in range(a.seed, a.seed + a.random)]
    if a.samples:
        specs += [("sample", n) for n in sample_names()]
    tasks = [(spec, a.generic, bool(a.out)) for spec in specs]
    if a.jobs == 1:
        results = progress((compare_spec(t) for t in tasks), total=len(tasks), desc="compare")
    else:
        from ..parallel import imap
        results = imap(compare_spec, tasks, jobs=a.jobs or None, desc="compare")
    if not a.json:
        print(HEADER)
    bad = 0
    for c in results:
        if isinstance(c, str):
            # reported, not compared: the reference frame was rendered, the C device has no VM yet
            print("%-28s REF only: the C device does not run shaders yet" % c)
            continue
        bad += not c.ok
        if a.out:
            save_images(c, a.out)
        if a.json:
            print(json.dumps(c.as_dict()))
        else:
            print(format_row(c) + ("" if c.ok else "   <-- over tolerance %d" % c.tolerance))
    return 1 if bad else 0
