from setuptools import find_packages, setup

# samples/ stays at the top of the checkout (python samples/x.py) and installs as the
# subpackage d3d9emu.samples, with its effect files, so `d3d9emu run NAME` works anywhere.
setup(
    packages=find_packages(include=["d3d9emu", "d3d9emu.*"]) + ["d3d9emu.samples"],
    package_dir={"d3d9emu.samples": "samples"},
    # py.typed and the stub: the type information of `from d3d9emu import *` (tools/gen_stubs.py)
    package_data={"d3d9emu": ["py.typed", "*.pyi"], "d3d9emu.samples": ["fx/*.fx"]},
    cffi_modules=["d3d9emu/_build.py:ffibuilder"],
)
