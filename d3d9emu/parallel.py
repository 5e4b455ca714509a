"""Many frames on many cores and machines: render an animation's frames, or a list of scenes,
through any ``concurrent.futures.Executor`` (a process pool by default).

    from d3d9emu import *
    from d3d9emu.parallel import render_frames

    def setup(dev):                       # once per worker process: resources, fixed state
        return D3DXCreateTeapot(dev, None, None)

    def draw(dev, t, teapot):             # one frame at time t, from t alone
        ...
        dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0xFF000000, 1.0, 0)
        dev.BeginScene()
        teapot.DrawSubset(0)
        dev.EndScene()

    frames = render_frames(draw, 240, dt=1 / 60, setup=setup, width=640, height=480)
    # a list of 240 (H, W, 4) uint8 RGBA arrays, in order

Each worker makes its own device (``d3d9emu.testing.make_device`` with the keywords given)
and calls ``setup`` on it once per call of render_frames; every frame must follow from its
time alone (a frame does not see the previous one), which is what lets them run anywhere.
Frames come back in order whatever the order they finish in. ``executor=`` takes any
Executor: a ``ProcessPoolExecutor``, a ``ThreadPoolExecutor``, or dask.distributed's
``Client.get_executor()`` to spread the frames over a cluster's machines. Functions given to
a process pool must be importable by the workers (defined at the top of a module); dask
pickles them with cloudpickle, so functions of a script or notebook work there too.

Frames (numpy arrays) and surfaces (IDirect3DSurface9 pickles as a copy that belongs to no
device) travel between processes; with ``out_dir`` each worker writes its frames as PNG files
there instead and only the paths come back (on a cluster: paths on the worker's machine).
"""
import concurrent.futures as cf
import multiprocessing
import os
import threading
import uuid

from .progress import Progress

_DEFAULT = object()
_local = threading.local()
_chunks_rendered = 0                # chunks this process has rendered (the tests ask the workers)          # one cached worker device per thread: (job token, device, state)


def default_executor(jobs=None):
    """A process pool of ``jobs`` workers (default: one per core). The workers start from a
    fresh interpreter (forkserver where the platform has it, else spawn), never by forking
    a process whose rasterizer threads are running."""
    methods = multiprocessing.get_all_start_methods()
    ctx = multiprocessing.get_context("forkserver" if "forkserver" in methods else "spawn")
    return cf.ProcessPoolExecutor(max_workers=jobs or os.cpu_count() or 1, mp_context=ctx)


def _workers(executor, jobs):
    n = getattr(executor, "_max_workers", None)
    if n is None:
        client = getattr(executor, "_client", None)       # dask's ClientExecutor
        try:
            n = sum(w.get("nthreads", 1) for w in client.scheduler_info()["workers"].values())
        except Exception:
            n = None
    return max(1, int(n or jobs or os.cpu_count() or 1))


def imap(fn, items, executor=None, jobs=None, desc="", progress=None):
    """Yield fn(item) for each item, in order, computed on the executor (default: a process
    pool of ``jobs`` workers, shut down afterwards). A bar shows the progress on a terminal
    (``progress=False`` hides it, True shows it anywhere)."""
    items = list(items)
    own = executor is None
    if own:
        executor = default_executor(jobs)
    futures = []
    try:
        futures = [executor.submit(fn, item) for item in items]
        with Progress(len(futures), desc, enabled=progress) as bar:
            done = set()
            pending = iter(futures)
            nxt = next(pending, None)
            for f in cf.as_completed(futures):
                done.add(f)
                bar.update()
                while nxt is not None and nxt in done:
                    bar.clear()             # the caller may print a line for this result
                    yield nxt.result()
                    nxt = next(pending, None)
    finally:
        for f in futures:
            f.cancel()
        if own:
            executor.shutdown(wait=True, cancel_futures=True)


# ---------------------------------------------------------------- animations
def _chunks(pairs, n):
    size = max(1, -(-len(pairs) // n))
    return [pairs[k:k + size] for k in range(0, len(pairs), size)]


def _render_chunk(task):
    """Worker side: the frames of one chunk on this thread's device for the job."""
    token, draw, setup, device_kwargs, pairs, out_dir = task
    cached = getattr(_local, "job", None)
    if cached is None or cached[0] != token:
        from .testing import make_device
        _local.job = None                      # drop the previous job's device first
        dev = make_device(**device_kwargs)
        state = setup(dev) if setup is not None else None
        cached = _local.job = (token, dev, state)
    _, dev, state = cached
    global _chunks_rendered
    _chunks_rendered += 1
    out = []
    for index, t in pairs:
        if setup is not None:
            draw(dev, t, state)
        else:
            draw(dev, t)
        rgba = dev.GetBackBuffer(0, 0).to_rgba()
        if out_dir is None:
            out.append(rgba)
        else:
            from PIL import Image
            path = os.path.join(out_dir, "frame_%05d.png" % index)
            Image.fromarray(rgba[..., :3].copy(), "RGB").save(path)
            out.append(path)
    return out


def render_frames(draw, frames=None, *, times=None, dt=1 / 60, setup=None, width=640, height=480,
                  fmt=None, depth=_DEFAULT, devtype=None, threads=1, executor=None, jobs=None,
                  chunks_per_worker=4, out_dir=None, progress=None):
    """Render frames ``0 .. frames-1`` at times ``i * dt`` (or at the given ``times``) with
    ``draw(device, t)`` — ``draw(device, t, state)`` when ``setup(device)`` returns the
    state — and return them in order: (H, W, 4) uint8 RGBA arrays, or with ``out_dir`` the
    paths of the PNG files ``out_dir/frame_NNNNN.png`` the workers wrote (opaque RGB).

    The device of each worker: width x height, back buffer ``fmt`` (default A8R8G8B8),
    depth ``depth`` (default D24S8; None for none), ``devtype`` (default HAL), ``threads``
    rasterizer threads (1: the processes are the parallelism). ``executor``: any
    concurrent.futures.Executor (default: a process pool of ``jobs`` workers). The frames
    are split into about ``chunks_per_worker`` chunks per worker, each rendered in order on
    one device."""
    from ._ffi import lib
    if (frames is None) == (times is None):
        raise TypeError("render_frames takes a frame count or a list of times (one of them)")
    times = [i * dt for i in range(int(frames))] if times is None else [float(t) for t in times]
    if out_dir is not None:
        out_dir = os.path.abspath(os.fspath(out_dir))
        os.makedirs(out_dir, exist_ok=True)
    device_kwargs = dict(width=int(width), height=int(height),
                         fmt=lib.D3DFMT_A8R8G8B8 if fmt is None else fmt,
                         depth=lib.D3DFMT_D24S8 if depth is _DEFAULT else depth,
                         devtype=lib.D3DDEVTYPE_HAL if devtype is None else devtype, threads=threads)
    own = executor is None
    if own:
        executor = default_executor(jobs)
    try:
        n = _workers(executor, jobs) * max(1, int(chunks_per_worker))
        token = uuid.uuid4().hex
        tasks = [(token, draw, setup, device_kwargs, chunk, out_dir) for chunk in _chunks(list(enumerate(times)), n)]
        out = []
        with Progress(len(times), "frames", enabled=progress) as bar:
            for result in imap(_render_chunk, tasks, executor, progress=False):
                out.extend(result)
                bar.update(len(result))
        return out
    finally:
        if own:
            executor.shutdown(wait=True, cancel_futures=True)


# ---------------------------------------------------------------- scenes
def _render_scene(task):
    scene, devtype = task
    from .compare.scene import render
    return render(scene, devtype)


def render_scenes(scenes, devtype=None, executor=None, jobs=None, progress=None):
    """Render each d3d9emu.compare ``Scene`` (scenes are data, so they pickle) on a new device
    of ``devtype`` (default HAL) on the executor; returns their ``Frame`` objects (rgba,
    depth, seconds, stats) in order."""
    from ._ffi import lib
    devtype = lib.D3DDEVTYPE_HAL if devtype is None else devtype
    return list(imap(_render_scene, [(s, devtype) for s in scenes], executor, jobs, "scenes", progress))
