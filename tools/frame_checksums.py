"""Checksums of every frame the HAL device draws for the bench scenes, the samples and the
comparison tool's hard-case and random scenes, in every rasterizer configuration.

A refactor of the C rasterizer must not move a pixel. Run this before the change and after it,
and compare the two outputs (``--compare OLD.json`` does it and exits 1 on any difference):

    python tools/frame_checksums.py > /tmp/before.json
    ... change csrc/ and rebuild ...
    python tools/frame_checksums.py --compare /tmp/before.json

Each frame is rendered on 1 and 2 threads, with and without D3D9EMU_OPT_FORCE_GENERIC and with
and without D3D9EMU_OPT_NO_SIMD (the portable twins of the SIMD loops): eight configurations.
The output is one JSON object, name -> sha256 of the colour bytes followed by the depth bytes
(the surfaces' own formats, row by row). Names read ``kind/scene[#k]@t<threads>[+generic]
[+nosimd]``; ``#k`` counts the frames a scene produces (a bench scene that times several
functions, a sample's presented frames). The eight configurations of one frame must agree with
each other as well (frames are bit-identical whatever the path): ``--compare`` and a run without
it report any frame whose configurations differ on stderr, and exit 1.

    python tools/frame_checksums.py --only bench/fill    # names starting with a prefix
"""
import argparse
import contextlib
import hashlib
import importlib
import json
import os
import sys

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path[:0] = [ROOT, os.path.join(ROOT, "bench"), os.path.join(ROOT, "samples")]

import numpy as np  # noqa: E402

from d3d9emu._ffi import lib  # noqa: E402
from d3d9emu.device import IDirect3DDevice9  # noqa: E402

SAMPLES = [("color_triangle", []), ("color_cube", []), ("lit_pyramid", []), ("directional_light", []),
           ("point_light", []), ("spot_light", []), ("point_light_grid", ["--shade", "both"]),
           ("point_light_grid", ["--shade", "gouraud"]), ("point_light_grid", ["--shade", "phong"])]
RANDOM_SEEDS = range(40)
CONFIGS = [(threads, generic, nosimd) for threads in (1, 2) for generic in (0, 1) for nosimd in (0, 1)]


def config_name(threads, generic, nosimd):
    return "@t%d%s%s" % (threads, "+generic" if generic else "", "+nosimd" if nosimd else "")


class Options:
    """Every device created while active gets the configuration's threads and option bits."""

    def __init__(self, threads, generic, nosimd):
        self.threads = threads
        self.bits = (lib.D3D9EMU_OPT_FORCE_GENERIC if generic else 0) | (lib.D3D9EMU_OPT_NO_SIMD if nosimd else 0)
        self.devices = []

    def apply(self, dev):
        dev.set_threads(self.threads)
        generic, nosimd = bool(self.bits & lib.D3D9EMU_OPT_FORCE_GENERIC), bool(self.bits & lib.D3D9EMU_OPT_NO_SIMD)
        if hasattr(dev, "set_options"):
            dev.set_options(force_generic=generic, simd=not nosimd)
        else:       # trees older than set_options
            dev._state.options = (dev._state.options & ~(lib.D3D9EMU_OPT_FORCE_GENERIC | lib.D3D9EMU_OPT_NO_SIMD)) \
                | self.bits

    @contextlib.contextmanager
    def active(self):
        init = IDirect3DDevice9.__init__
        opts = self

        def patched(dev, *a, **k):
            init(dev, *a, **k)
            opts.apply(dev)
            opts.devices.append(dev)
        IDirect3DDevice9.__init__ = patched
        try:
            yield self
        finally:
            IDirect3DDevice9.__init__ = init


def frame_hash(dev):
    """sha256 of a device's back buffer bytes, then its depth surface's (when it has one)."""
    h = hashlib.sha256()
    h.update(np.ascontiguousarray(dev._back_buffers[0].pixels()).tobytes())
    if dev._depth is not None:
        h.update(np.ascontiguousarray(dev._depth.pixels()).tobytes())
    return h.hexdigest()


def value_hash(value):
    """sha256 of the arrays a timed function returned (lit_vertices' process_vertices)."""
    h = hashlib.sha256()
    if isinstance(value, dict):
        items = [value[k] for k in sorted(value)]
    else:
        items = value if isinstance(value, (tuple, list)) else [value]
    for v in items:
        h.update(np.ascontiguousarray(v).tobytes())
    return h.hexdigest()


# ------------------------------------------------------------------------------ bench scenes
def bench_frames(opts):
    """bench/run.py's scenes: every function a scene times is run three times (the two-thread
    split learns from the first runs) and the devices' frames hashed after it. The scene
    functions live in bench/scenes.py (or in run.py itself in older trees), which builds each
    device with its THREADS and times with its timed."""
    import run
    out = {}
    for scene in run.SCENES:
        count = [0]
        module = sys.modules[run.SCENES[scene].__module__]

        def timed(frame, repeats, warmup=run.WARMUP, scene=scene):
            for _ in range(3):
                value = frame()
            key = "bench/%s#%d" % (scene, count[0])
            count[0] += 1
            if value is not None:
                out[key + "/value"] = value_hash(value)
            for k, dev in enumerate(opts.devices):
                if not dev.released:
                    out["%s/dev%d" % (key, k)] = frame_hash(dev)
            return 1.0
        saved = module.timed, module.THREADS
        module.timed, module.THREADS = timed, opts.threads
        opts.devices.clear()
        try:
            run.SCENES[scene](1)
        finally:
            module.timed, module.THREADS = saved
    return out


# ------------------------------------------------------------------------------ samples
def sample_frames(opts):
    """Every sample's main() with its default settings; each Present hashes the frame."""
    out = {}
    present = IDirect3DDevice9.Present
    for name, argv in SAMPLES:
        label = "sample/" + name + ("-" + argv[1] if argv else "")
        count = [0]

        def hooked(dev, *a, label=label, count=count, **k):
            out["%s#%d" % (label, count[0])] = frame_hash(dev)
            count[0] += 1
            return present(dev, *a, **k)
        IDirect3DDevice9.Present = hooked
        try:
            module = importlib.reload(importlib.import_module(name))
            module.main(argv + ["--out", ""])
        finally:
            IDirect3DDevice9.Present = present
    return out


# ------------------------------------------------------------------------------ compare scenes
def compare_scenes():
    """The comparison tool's hard cases and random scenes, wherever this tree keeps them."""
    for path in ("d3d9emu.compare.hard_cases", "d3d9emu.ref.scenes"):
        try:
            scenes = importlib.import_module(path)
            break
        except ImportError:
            continue
    else:
        raise SystemExit("no hard-case scenes found (d3d9emu.compare.hard_cases or d3d9emu.ref.scenes)")
    out = [("hard/" + name, lambda fn=fn: fn()) for name, (fn, _doc) in sorted(scenes.HARD_CASES.items())]
    out += [("random/%d" % seed, lambda seed=seed: scenes.random_scene(seed)) for seed in RANDOM_SEEDS]
    # the shader scenes, in trees whose C device runs shaders
    out += [("shader/" + name, lambda fn=fn: fn()) for name, (fn, _doc) in sorted(getattr(scenes, "SHADER_CASES", {}).items())]
    if hasattr(scenes, "random_shader_scene"):
        out += [("random_ps/%d" % seed, lambda seed=seed: scenes.random_shader_scene(seed)) for seed in range(12)]
    return out


def replay_frames(opts):
    compare = importlib.import_module("d3d9emu.compare")
    if hasattr(compare, "create_device"):        # trees older than d3d9emu.testing
        def create(s):
            return compare.create_device(lib.D3DDEVTYPE_HAL, s.width, s.height, s.format, s.depth)
    else:
        from d3d9emu.testing import make_device

        def create(s):
            return make_device(s.width, s.height, s.format, s.depth, devtype=lib.D3DDEVTYPE_HAL)
    out = {}
    for name, make in compare_scenes():
        scene = make()
        dev = create(scene)
        compare.replay(dev, scene)
        out[name] = frame_hash(dev)
    return out


# ------------------------------------------------------------------------------ main
def checksums(only=None):
    result = {}
    for threads, generic, nosimd in CONFIGS:
        opts = Options(threads, generic, nosimd)
        suffix = config_name(threads, generic, nosimd)
        with opts.active():
            for part in (bench_frames, sample_frames, replay_frames):
                for name, digest in part(opts).items():
                    if only is None or name.startswith(only):
                        result[name + suffix] = digest
        print("done %s" % suffix, file=sys.stderr, flush=True)
    return result


def inconsistent(result):
    """Frames whose configurations disagree with each other."""
    by_frame = {}
    for key, digest in result.items():
        by_frame.setdefault(key.split("@")[0], set()).add(digest)
    return sorted(name for name, digests in by_frame.items() if len(digests) > 1)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--compare", metavar="OLD.json", help="compare with an earlier output; exit 1 on a difference")
    p.add_argument("--only", metavar="PREFIX", help="only frames whose name starts with PREFIX")
    args = p.parse_args(argv)
    result = checksums(args.only)
    bad = inconsistent(result)
    for name in bad:
        print("configurations disagree: %s" % name, file=sys.stderr)
    if args.compare:
        with open(args.compare) as f:
            old = json.load(f)
        if args.only:
            old = {k: v for k, v in old.items() if k.startswith(args.only)}
        missing = sorted(set(old) - set(result))
        new = sorted(set(result) - set(old))
        changed = sorted(k for k in set(old) & set(result) if old[k] != result[k])
        for k in changed:
            print("changed: %s" % k)
        for k in missing:
            print("missing: %s" % k)
        for k in new:
            print("new: %s" % k)
        print("%d frames compared, %d changed, %d missing, %d new" % (len(set(old) & set(result)), len(changed),
                                                                      len(missing), len(new)))
        return 1 if changed or missing or bad else 0
    json.dump(result, sys.stdout, indent=0, sort_keys=True)
    print()
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
