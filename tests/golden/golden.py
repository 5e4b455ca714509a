"""The samples for the golden-image tests: rendered headless, the last frame returned (the
comparison itself is d3d9emu.testing's assert_frame fixture, see conftest.py)."""
from d3d9emu import samples


def load_sample(name):
    return samples.load(name)


def render_sample(name, *args):
    return load_sample(name).main(["--out", ""] + list(args))
