"""The package version, read by setuptools (pyproject.toml) and exported as d3d9emu.__version__."""
__version__ = "0.1.0"
