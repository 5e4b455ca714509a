"""d3d9emu.parallel: frames of an animation and lists of scenes rendered through Executors — a
process pool, a thread pool, dask.distributed's executor on a local cluster — agree bit for
bit with rendering them one after the other in this process; frames and surfaces pickle."""
import concurrent.futures as cf
import os
import pickle

import numpy as np
import pytest
from PIL import Image

import animation
from d3d9emu import *
from d3d9emu import parallel
from d3d9emu.compare import hard_cases
from d3d9emu.compare.scene import render
from d3d9emu.testing import make_device


def serial_frames(n, dt, width, height):
    dev = make_device(width, height, threads=1)
    teapot = animation.setup(dev)
    out = []
    for i in range(n):
        animation.draw(dev, i * dt, teapot)
        out.append(dev.GetBackBuffer(0, 0).to_rgba())
    return out


def test_process_pool_frames_equal_serial_frames():
    expected = serial_frames(6, 0.1, 96, 72)
    assert len({f.tobytes() for f in expected}) == 6          # every frame differs from the others
    here = parallel._chunks_rendered
    with parallel.default_executor(2) as pool:
        got = parallel.render_frames(animation.draw, 6, dt=0.1, setup=animation.setup, width=96, height=72,
                                     executor=pool)
    assert len(got) == 6 and all((a == b).all() for a, b in zip(got, expected))
    assert parallel._chunks_rendered == here              # the pool's processes drew them, not this one


def test_default_executor_times_and_out_dir(tmp_path):
    paths = parallel.render_frames(animation.draw_clear, times=[1.0, 2.5, 9.0], width=8, height=4, jobs=2,
                                   out_dir=tmp_path, depth=None)
    assert [os.path.basename(p) for p in paths] == ["frame_00000.png", "frame_00001.png", "frame_00002.png"]
    reds = [np.asarray(Image.open(p))[0, 0].tolist() for p in paths]
    assert reds == [[10, 7, 9], [25, 7, 9], [90, 7, 9]]


def test_thread_pool_and_argument_errors():
    with cf.ThreadPoolExecutor(2) as ex:
        got = parallel.render_frames(animation.draw_clear, 5, dt=3.0, executor=ex, width=4, height=4,
                                     chunks_per_worker=1)
    assert [int(f[0, 0, 0]) for f in got] == [0, 30, 60, 90, 120]
    with pytest.raises(TypeError, match="frame count or a list of times"):
        parallel.render_frames(animation.draw_clear, 3, times=[0.0])


def test_scenes_render_on_a_process_pool():
    scenes = [hard_cases.hard_case("slivers"), hard_cases.random_scene(3), hard_cases.hard_case("blend_modes")]
    frames = parallel.render_scenes(scenes, jobs=2)
    for scene, f in zip(scenes, frames):
        here = render(scene, D3DDEVTYPE_HAL)
        assert (f.rgba == here.rgba).all() and (f.depth == here.depth).all() and f.stats == here.stats
    ref = parallel.render_scenes(scenes[:1], devtype=D3DDEVTYPE_REF, executor=cf.ThreadPoolExecutor(1))
    assert (ref[0].rgba == render(scenes[0], D3DDEVTYPE_REF).rgba).all()


def test_imap_keeps_order_and_raises_the_workers_errors():
    with cf.ThreadPoolExecutor(3) as ex:
        assert list(parallel.imap(abs, [-3, 2, -1, 0], ex)) == [3, 2, 1, 0]
        with pytest.raises(TypeError):
            list(parallel.imap(abs, [1, "x"], ex))


def test_surfaces_and_frames_pickle():
    dev = make_device(20, 10)
    dev.Clear(0, None, D3DCLEAR_TARGET | D3DCLEAR_ZBUFFER, 0x80123456, 0.25, 0)
    bb = dev.GetBackBuffer(0, 0)
    copy = pickle.loads(pickle.dumps(bb))
    assert isinstance(copy, IDirect3DSurface9) and copy.GetDesc().Width == 20 and copy.format == bb.format
    assert (copy.to_rgba() == bb.to_rgba()).all()
    depth = pickle.loads(pickle.dumps(dev.GetDepthStencilSurface()))
    assert abs(depth.to_depth()[3, 3] - 0.25) < 1e-6
    with pytest.raises(D3DError, match="belongs to no device"):
        copy.GetDevice()
    lr = copy.LockRect(None, 0)                       # the copy's own memory: writable
    lr.pBits[0, :4] = 0
    copy.UnlockRect()
    assert tuple(copy.to_rgba()[0, 0]) == (0, 0, 0, 0) and tuple(bb.to_rgba()[0, 0]) == (0x12, 0x34, 0x56, 0x80)
    rgba = bb.to_rgba()
    assert (pickle.loads(pickle.dumps(rgba)) == rgba).all()


def test_dask_local_cluster():
    if _required():                                      # CI installs it: no skipping there
        import distributed
    else:
        distributed = pytest.importorskip("distributed", reason='dask.distributed is not installed: '
                                          'pip install "d3d9emu[dask]" (an optional test extra)')
    import cloudpickle
    cloudpickle.register_pickle_by_value(animation)      # the workers cannot import tests/parallel
    expected = serial_frames(6, 0.1, 96, 72)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                                  host="127.0.0.1", silence_logs=40) as cluster, \
            distributed.Client(cluster) as client:
        got = parallel.render_frames(animation.draw, 6, dt=0.1, setup=animation.setup, width=96, height=72,
                                     executor=client.get_executor())
        counts = client.run(_chunks_here)
    assert len(got) == 6 and all((a == b).all() for a, b in zip(got, expected))
    assert sum(counts.values()) >= 2 and all(v > 0 for v in counts.values()), counts   # both workers drew


def _chunks_here():
    return parallel._chunks_rendered


def _required():
    return "dask" in os.environ.get("D3D9EMU_REQUIRE_OPTIONAL", "").replace(",", " ").split()
