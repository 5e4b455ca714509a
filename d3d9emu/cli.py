"""The ``d3d9emu`` command (also ``python -m d3d9emu``): the samples, HAL against REF, the bench.

    d3d9emu list                                    # the textbook samples
    d3d9emu run point_light --out x.png --frames 60 # run one headless, save the last frame
    d3d9emu run point_light --window                # in a window (the window extra)
    d3d9emu run lit_pyramid --frames 120 --capture frames   # every frame as frames/frame_NNNNN.png
    d3d9emu compare --samples --jobs 2              # python -m d3d9emu.compare
    d3d9emu bench fill point_light                  # bench/run.py of a source checkout
    d3d9emu --version

Every command takes --help (``d3d9emu run NAME --help`` lists the sample's own options).
"""
import argparse
import os
import subprocess
import sys

from ._version import __version__

EPILOG = "d3d9emu COMMAND --help shows a command's options; d3d9emu run NAME --help a sample's."


def _parser():
    p = argparse.ArgumentParser(prog="d3d9emu", description="d3d9emu %s: the Direct3D 9 device in Python, "
                                "drawing into a C software rasterizer." % __version__, epilog=EPILOG)
    p.add_argument("--version", action="version", version="d3d9emu " + __version__)
    sub = p.add_subparsers(dest="command", metavar="COMMAND")
    sub.add_parser("list", help="list the textbook samples", description="List the textbook samples "
                   "(d3d9emu.samples) with their source.")
    r = sub.add_parser("run", help="run a sample and save its last frame",
                       description="Run a textbook sample. Options after the name are the sample's own: "
                       "--out FILE (.png or .bmp, default NAME.png; '' for none), --frames N, --dt SECONDS, "
                       "--ref (the reference device), --window (a live window), --capture DIR (every frame as "
                       "DIR/frame_NNNNN.png), and any of its own.",
                       epilog="samples: " + ", ".join(_sample_names()))
    r.add_argument("name", help="the sample (d3d9emu list names them)")
    r.add_argument("args", nargs=argparse.REMAINDER, help="the sample's options (d3d9emu run NAME --help)")
    c = sub.add_parser("compare", help="HAL against REF (python -m d3d9emu.compare)", add_help=False,
                       description="HAL against REF; d3d9emu compare --help lists its options.")
    c.add_argument("args", nargs=argparse.REMAINDER)
    b = sub.add_parser("bench", help="the benchmarks (bench/run.py of a source checkout)", add_help=False,
                       description="bench/run.py of a source checkout; d3d9emu bench --help lists its options.")
    b.add_argument("args", nargs=argparse.REMAINDER)
    return p


def _sample_names():
    from . import samples
    return samples.names()


def _list():
    from . import samples
    names = samples.names()
    width = max(len(n) for n in names)
    for n in names:
        print("%-*s  %s" % (width, n, samples.summary(n)))
    print("\nd3d9emu run NAME [--out FILE] [--frames N] [--window] ... (d3d9emu run NAME --help)")
    return 0


def _run(a):
    from . import samples
    from .live import WindowUnavailable
    if a.name not in samples.names():
        print("d3d9emu run: no sample %r; the samples are %s" % (a.name, ", ".join(samples.names())),
              file=sys.stderr)
        return 2
    args = list(a.args)
    if args[:1] == ["--"]:
        args = args[1:]
    from . import app
    module = samples.load(a.name)
    app.SAMPLE_PROG = "d3d9emu run " + a.name
    try:
        module.main(args)
    except WindowUnavailable as e:
        print("d3d9emu run: %s" % e, file=sys.stderr)
        return 2
    finally:
        app.SAMPLE_PROG = None
    out, capture = _option(args, "--out", a.name + ".png"), _option(args, "--capture", None)
    if out:
        print("wrote %s" % out)
    if capture:
        print("frames in %s" % capture)
    return 0


def _option(args, flag, default):
    """The value the sample's command line gave an option (the last one), or default."""
    value = default
    for i, arg in enumerate(args):
        if arg == flag and i + 1 < len(args):
            value = args[i + 1]
        elif arg.startswith(flag + "="):
            value = arg[len(flag) + 1:]
    return value


def _compare(args):
    from .compare.cli import main
    return main(args, prog="d3d9emu compare")


def bench_script():
    """bench/run.py of the source checkout this package is installed from (editable), or None."""
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    path = os.path.join(root, "bench", "run.py")
    return path if os.path.isfile(path) and os.path.isfile(os.path.join(root, "pyproject.toml")) else None


def _bench(args):
    script = bench_script()
    if script is None:
        print("d3d9emu bench: the benchmarks are scripts of the source checkout (bench/run.py) and are not "
              "installed with the package; in a checkout, install it with python -m pip install -e . and run "
              "d3d9emu bench there", file=sys.stderr)
        return 2
    return subprocess.call([sys.executable, script] + list(args))


def main(argv=None):
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv[:1] == ["compare"]:            # everything after the command is the tool's own
        return _compare(argv[1:])
    if argv[:1] == ["bench"]:
        return _bench(argv[1:])
    p = _parser()
    a = p.parse_args(argv)
    if a.command is None:
        p.print_help()
        return 0
    if a.command == "list":
        return _list()
    if a.command == "run":
        return _run(a)
    if a.command == "compare":
        return _compare(a.args)
    return _bench(a.args)


if __name__ == "__main__":
    sys.exit(main())
