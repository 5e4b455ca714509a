"""Shared fixtures: d3d9emu.testing's plugin gives every test that asks for ``device``,
``make_device`` or ``devtype`` a fresh headless device of each type, HAL and REF (see
d3d9emu/testing/plugin.py), checked clean on teardown."""
import os
import sys

sys.path.insert(0, os.path.dirname(__file__))      # helpers.py

pytest_plugins = ["d3d9emu.testing.plugin", "pytester"]

