from setuptools import setup

setup(cffi_modules=["d3d9emu/_build.py:ffibuilder"])
